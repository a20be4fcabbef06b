// The simulated laser and its integration into the grid on a whole real floor: what every robot
// pays at every step. The world is the whole Willow Garage floor (its map's pixel faces as
// walls); the scans are taken from 64 poses spread over the cells a robot can reach, headings
// spread over the circle, with the default laser (300 beams over 240 degrees, 6 m).
// BM_WillowScan: simulate_laser alone; BM_WillowScanIntegrated: the scan and its integration
// at the same pose (what a trial with the true pose does). Run: build/bench/laser_bench
// (figures in docs/benchmarks.md)
#include <benchmark/benchmark.h>

#include <cmath>

#include "explora/config.h"
#include "explora/laser.h"
#include "explora/occupancy_grid.h"
#include "explora/rng.h"
#include "explora/scenario.h"
#include "explora/world.h"

namespace {

using namespace explora;

struct Floor {
  Scenario scenario;
  TrialConfig config;
  World world;
  std::vector<Pose2> poses;

  Floor()
      : scenario(load_scenario(EXPLORA_SOURCE_DIR "/scenarios/maps/willow_garage_full.yaml")),
        world(scenario, config.grid.resolution, config.grid.margin) {
    const GridGeometry& g = world.geometry();
    const std::vector<std::uint8_t> passable = world.passable(config.robot.passage_radius());
    std::vector<int> cells;
    for (int c = 0; c < g.size(); ++c)
      if (passable[static_cast<std::size_t>(c)] != 0) cells.push_back(c);
    for (int i = 0; i < 64; ++i) {
      const int c = cells[cells.size() * static_cast<std::size_t>(i) / 64];
      const Eigen::Vector2d p = g.cell_center(c);
      poses.push_back({p.x(), p.y(), -kPi + 2.0 * kPi * i / 64.0 + 0.1});
    }
  }
};

Floor& willow() {
  static Floor floor;
  return floor;
}

void BM_WillowScan(benchmark::State& state) {
  Floor& f = willow();
  Rng rng(1);
  LaserScan scan;
  std::size_t i = 0;
  long hits = 0;
  for (auto _ : state) {
    simulate_laser(f.world, f.poses[i++ % f.poses.size()], f.config.laser, rng, scan);
    for (bool h : scan.hit) hits += h;
    benchmark::DoNotOptimize(scan.ranges.data());
  }
  state.counters["hits_per_scan"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  state.counters["beams_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * f.config.laser.beams),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WillowScan);

void BM_WillowScanIntegrated(benchmark::State& state) {
  Floor& f = willow();
  Rng rng(1);
  LaserScan scan;
  OccupancyGrid grid(f.world.geometry(), f.config.grid);
  std::size_t i = 0;
  for (auto _ : state) {
    simulate_laser(f.world, f.poses[i++ % f.poses.size()], f.config.laser, rng, scan);
    grid.integrate(scan, f.config.laser);
    benchmark::DoNotOptimize(grid.states().data());
  }
  state.counters["beams_per_s"] = benchmark::Counter(static_cast<double>(state.iterations() * f.config.laser.beams),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_WillowScanIntegrated);

}  // namespace

BENCHMARK_MAIN();
