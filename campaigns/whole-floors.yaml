# Issue 18: whole building floors. Every strategy on the whole Willow Garage floor and the MIT
# Stata basement (real maps, read from ../shared/data beside the checkout), 3, 5 and 10 robots,
# seeds 1-5, with the true pose (7 x 2 x 3 x 5 = 210 trials): how much of the reachable space each
# explores before it says `done`. docs/results.md reports on it.
#   explora campaign run campaigns/whole-floors.yaml --db out/whole-floors.db --jobs 2
name: whole-floors
scenarios: [../scenarios/maps/willow_garage_full.yaml, ../scenarios/maps/mit_stata_basement.yaml]
planners: [nearest-frontier, cost-utility, reactive, coordinated, market, integrated, hybrid]
slam: [none]
robots: [3, 5, 10]
seeds: {count: 5}
