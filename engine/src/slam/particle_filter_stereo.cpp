// The particle filter for the stereo model, instantiated here once for every file that includes
// the header; one file per model, so that the two cores of a build share the two instantiations.
#include "slam/particle_filter.h"

namespace explora {

template class FastSlam<StereoModel>;

}  // namespace explora
