// The joint EKF's two instantiations, compiled here once for every file that includes the header.
#include "slam/joint_ekf.h"

namespace explora {

template class JointEkf<StereoModel>;
template class JointEkf<RangeBearingModel>;

}  // namespace explora
