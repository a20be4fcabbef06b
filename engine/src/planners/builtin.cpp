#include "planners/builtin.h"

namespace explora {

std::vector<PlannerRegistration> builtin_planners() { return {nearest_frontier_registration()}; }

}  // namespace explora
