// Configuration of the coordinated strategy (reference 2.4): each robot scores a frontier a by
// U(a)/N - lambda C(a), U(a) = N - sum over the other robots' goals t_r within d_l of
// (1 - d(a, t_r)/d_l), the decreasing influence of the original tool (as Burgard's P(d)).
// Goals are learnt from DEST broadcasts. `sequential` is Burgard et al.'s team assignment instead.
#pragma once

#include <string>

#include "explora/validator.h"

namespace explora {

struct CoordinatedConfig {
  double influence_radius = 8.0;  // m, d_l: goals closer than this repel each other; typically 8
  double cost_weight = 0.5;       // 1, weight of the normalised path cost C(a); typically 0.5
  // greedy: each robot against the others' broadcast goals (the original tool); sequential: the
  // whole team is assigned target by target each time a robot replans (Burgard et al. 2005)
  std::string assignment = "greedy";
  // greedy: a robot whose goal lies within d_l of a goal just broadcast by a lower-numbered robot
  // replans at once (beyond the original tool, whose robots ran in threads and so planned at
  // different instants; here robots starting together would otherwise pick the same frontier)
  bool replan_on_conflict = true;

  template <class V> void visit(V& v) {
    v.field("influence_radius", influence_radius, "m", "d_l: radius of a goal's influence on the others");
    v.field("cost_weight", cost_weight, "1", "weight of the normalised path cost C");
    v.field("assignment", assignment, "", "greedy (original tool) or sequential (Burgard team assignment)");
    v.field("replan_on_conflict", replan_on_conflict, "",
            "greedy: replan when a lower-numbered robot broadcasts a goal within d_l of ours");
  }
  void validate(Validator& check) const;
};

}  // namespace explora
