// The strategies that ship with the library, registered on first use of the registry.
#pragma once

#include <vector>

#include "explora/planner.h"

namespace explora {

std::vector<PlannerRegistration> builtin_planners();
PlannerRegistration nearest_frontier_registration();
PlannerRegistration cost_utility_registration();
PlannerRegistration coordinated_registration();
PlannerRegistration market_registration();
PlannerRegistration reactive_registration();
PlannerRegistration integrated_registration();
PlannerRegistration hybrid_registration();

}  // namespace explora
