// The joint EKF for the range-bearing model, instantiated here once for every file that includes the
// header; one file per model, so that the two cores of a build share the two instantiations.
#include "slam/joint_ekf.h"

namespace explora {

template class JointEkf<RangeBearingModel>;

}  // namespace explora
