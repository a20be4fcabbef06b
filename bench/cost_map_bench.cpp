// The cost map's search where no target can be reached: what robots that wait for a frontier pay
// at every replanning on a whole floor. The grid is the whole Willow Garage floor as the truth
// has it (walls occupied, the rest free, 0.1 m cells), the targets lie inside walls, and N robots
// spread over the floor ask in turn, as the waiting robots of one step do; between iterations
// one cell in a corner changes, so that nothing is carried over from the last step's grid.
// check:0 searches every time (what the planner did before the reachability check), check:1 is
// the default. Run: build/bench/cost_map_bench  (figures in docs/benchmarks.md)
#include <benchmark/benchmark.h>

#include "explora/config.h"
#include "explora/cost_map.h"
#include "explora/scenario.h"
#include "explora/world.h"

namespace {

using namespace explora;

struct Floor {
  OccupancyGrid grid;
  std::vector<std::uint8_t> targets;
  std::vector<int> starts;  // spread over the reachable floor
  double clearance;
};

Floor& willow_floor() {
  static Floor floor = [] {
    const Scenario scenario = load_scenario(EXPLORA_SOURCE_DIR "/scenarios/maps/willow_garage_full.yaml");
    const TrialConfig config;
    const World world(scenario, config.grid.resolution, config.grid.margin);
    const GridGeometry& g = world.geometry();
    OccupancyGrid grid(g, config.grid);
    for (int c = 0; c < g.size(); ++c)
      grid.set_state(c, world.occupied()[static_cast<std::size_t>(c)] != 0 ? CellState::kOccupied : CellState::kFree);
    std::vector<std::uint8_t> targets(static_cast<std::size_t>(g.size()), 0);
    int marked = 0;
    for (int c = 0; c < g.size() && marked < 20; c += 997)
      if (world.occupied()[static_cast<std::size_t>(c)] != 0) {
        targets[static_cast<std::size_t>(c)] = 1;
        ++marked;
      }
    // the starts: cells of the largest place a robot can get to, every 1/8 of it in index order
    const double clearance = config.robot.passage_radius();
    const std::vector<std::uint8_t> passable = world.passable(clearance);
    CostMap map;
    map.set_clearance(clearance);
    std::vector<int> best;
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(g.size()), 0);
    for (int c = 0; c < g.size(); c += 101) {
      if (passable[static_cast<std::size_t>(c)] == 0 || seen[static_cast<std::size_t>(c)] != 0) continue;
      map.compute(grid, c, PathCostConfig{});
      std::vector<int> reached;
      for (int d = 0; d < g.size(); ++d)
        if (map.reachable(d)) {
          seen[static_cast<std::size_t>(d)] = 1;
          if (passable[static_cast<std::size_t>(d)] != 0) reached.push_back(d);
        }
      if (reached.size() > best.size()) best = std::move(reached);
    }
    std::vector<int> starts;
    for (int i = 0; i < 8; ++i) starts.push_back(best[best.size() * static_cast<std::size_t>(i) / 8]);
    return Floor{std::move(grid), std::move(targets), std::move(starts), clearance};
  }();
  return floor;
}

void BM_CostMapNoTargetReachable(benchmark::State& state) {
  Floor& floor = willow_floor();
  const bool check = state.range(0) != 0;
  const auto robots = static_cast<std::size_t>(state.range(1));
  CostMap map;
  map.set_clearance(floor.clearance);
  map.set_reachability_check(check);
  long reached = 0, settled = 0;
  bool flip = false;
  for (auto _ : state) {
    state.PauseTiming();
    floor.grid.set_state(0, (flip = !flip) ? CellState::kUnknown : CellState::kOccupied);
    state.ResumeTiming();
    for (std::size_t r = 0; r < robots; ++r) {
      map.compute(floor.grid, floor.starts[r], PathCostConfig{}, floor.targets, 1);
      settled += static_cast<long>(map.settled_targets().size());
    }
  }
  // what the last search could reach (its costs computed now where they were skipped)
  for (int c = 0; c < floor.grid.geometry().size(); ++c) reached += map.reachable(c);
  state.counters["reachable_cells"] = static_cast<double>(reached);
  state.counters["settled"] = static_cast<double>(settled);
  state.counters["searches_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * static_cast<long>(robots)), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CostMapNoTargetReachable)->ArgNames({"check", "robots"})->ArgsProduct({{0, 1}, {1, 8}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
