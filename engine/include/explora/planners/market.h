// Configuration of the market strategy (reference 2.5, after Zlot et al. 2002): each robot keeps a
// list of frontier targets and heads to the one of highest profit U - lambda C; frontiers it finds
// are auctioned to the team (AUCTION, BID, WINNER messages) over a closing window, won targets
// move to the winner's list, and targets of too little utility are dropped.
#pragma once

#include "explora/validator.h"

namespace explora {

struct MarketConfig {
  double utility_weight = 1.0;   // 1, weight of the utility U(a) in the profit; typically 1
  double cost_weight = 0.5;      // 1, weight of the normalised path cost C(a); typically 0.5
  double utility_radius = 8.0;   // m, radius of the visible region U(a) counts; typically 8
  int auction_steps = 5;         // steps an auction stays open for bids; typically 5
  double min_utility = 0.0011;   // 1, targets with U(a) at or below this are dropped; typically 0.0011
  // m, two target cells this close are the same frontier (beyond the original tool, which matched
  // exact cells: a frontier's representative shifts a little each time the map grows)
  double match_radius = 1.0;

  template <class V> void visit(V& v) {
    v.field("utility_weight", utility_weight, "1", "weight of the utility U in the profit");
    v.field("cost_weight", cost_weight, "1", "weight of the normalised path cost C in the profit");
    v.field("utility_radius", utility_radius, "m", "radius of the ray-cast region U counts");
    v.field("auction_steps", auction_steps, "steps", "steps an auction stays open for bids");
    v.field("min_utility", min_utility, "1", "targets with utility at or below this are dropped");
    v.field("match_radius", match_radius, "m", "target cells this close are the same frontier");
  }
  void validate(Validator& check) const;
};

}  // namespace explora
