// The particle filter's two instantiations, compiled here once for every file that includes the
// header.
#include "slam/particle_filter.h"

namespace explora {

template class FastSlam<StereoModel>;
template class FastSlam<RangeBearingModel>;

}  // namespace explora
