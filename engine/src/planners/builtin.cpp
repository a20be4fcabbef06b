#include "planners/builtin.h"

namespace explora {

std::vector<PlannerRegistration> builtin_planners() {
  return {
      nearest_frontier_registration(),
      cost_utility_registration(),
      coordinated_registration(),
      market_registration(),
      reactive_registration(),
      integrated_registration(),
      hybrid_registration(),
  };
}

}  // namespace explora
