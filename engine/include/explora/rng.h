// Deterministic random streams. One trial owns one root seed; every robot and every sensor draws
// from its own stream derived from (seed, stream id), so adding a robot or a sensor never shifts
// the noise of the others. No std:: distributions: their output differs between standard libraries.
#pragma once

#include <cstdint>

namespace explora {

/// Stream ids: kind * 1000 + robot index keeps them stable when robots are added.
enum class StreamKind : std::uint64_t {
  kPlacement = 1,
  kOdometry = 2,
  kLaser = 3,
  kCamera = 4,
  kSlam = 5,
  kPlanner = 6,
  kComms = 7,
  kLandmarks = 8,
  kAppearance = 9,       // the landmarks' descriptors and look-alikes
  kDescriptorNoise = 10, // per robot, the noise of the descriptors its camera reports
};

/// xoshiro256** seeded through splitmix64; fast, 256-bit state, identical on every platform.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);
  /// The stream of one kind for one robot (robot = 0 for team-wide streams).
  static Rng stream(std::uint64_t trial_seed, StreamKind kind, int robot);

  std::uint64_t next_u64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n).
  std::uint64_t uniform_index(std::uint64_t n);
  /// Standard normal (Box-Muller, both values used).
  double normal();
  double normal(double mean, double stddev) { return mean + stddev * normal(); }
  /// Normal truncated at +-k standard deviations by resampling.
  double truncated_normal(double mean, double stddev, double k);

 private:
  std::uint64_t s_[4];
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// 64-bit FNV-1a, for content hashes and stable ids.
std::uint64_t fnv1a64(const void* data, std::size_t size, std::uint64_t hash = 0xcbf29ce484222325ULL);

}  // namespace explora
