#pragma once
// The experiment range of DARKO D4.5 (Table 1, and the plan benchmark over it): box targets
// 0.6-1.3 m from the arm base (horizontal distance), 0.05-0.3 m below it, at any azimuth
// [D4.5 Table 1]; and the two seeded ways every experiment, benchmark and test draws targets in it.
//
// A target is the centre of the box opening in the arm base frame. Both draws map three unit
// draws u in [0, 1) to (distance, azimuth, height) with ExperimentRange::at, in that order.
#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <random>

namespace throwkit::experiments {

/// One drawn target: its position and the coordinates it was drawn at.
struct RangeTarget {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< m, arm base frame
  double distance = 0;  ///< m, horizontal distance from the arm base
  double azimuth = 0;   ///< rad, in [-pi, pi)
  double height = 0;    ///< m, relative to the arm base
};

/// Horizontal distance in [distance_min, distance_max], height in [height_min, height_max], any
/// azimuth. Defaults: D4.5's range. A range with distance_min == distance_max draws one distance
/// (the pneumatic rows of Table 1).
struct ExperimentRange {
  double distance_min = 0.6, distance_max = 1.3;  ///< m
  double height_min = -0.3, height_max = -0.05;   ///< m

  /// distance_min + (distance_max - distance_min) u, and likewise for the azimuth (-pi + 2 pi u)
  /// and the height.
  double distance_at(double u) const { return distance_min + (distance_max - distance_min) * u; }
  double height_at(double u) const { return height_min + (height_max - height_min) * u; }
  static double azimuth_at(double u) { return -M_PI + 2 * M_PI * u; }
  RangeTarget at(double u_distance, double u_azimuth, double u_height) const {
    RangeTarget t;
    t.distance = distance_at(u_distance);
    t.azimuth = azimuth_at(u_azimuth);
    t.height = height_at(u_height);
    t.position = Eigen::Vector3d(t.distance * std::cos(t.azimuth), t.distance * std::sin(t.azimuth), t.height);
    return t;
  }
};

/// Target `index` of the run seeded with `seed`. It depends on (seed, index) only, so every
/// config of an experiment, and every experiment (bench table1, bench perturbations), sees the
/// same targets whatever ran before. Draws: std::mt19937_64 seeded with the seed_seq {seed low
/// 32 bits, seed high 32 bits, index, 0x7ab1e1}, three uniform [0, 1) draws for distance,
/// azimuth and height.
RangeTarget indexed_target(const ExperimentRange& range, std::uint64_t seed, int index);

/// Targets drawn one after the other from std::mt19937(seed): per target three uniform [0, 1)
/// draws (std::uniform_real_distribution) for distance, azimuth and height. The targets of
/// `bench plan` and of the benchmarks and tests that reproduce its queries.
class TargetStream {
 public:
  explicit TargetStream(std::uint32_t seed, const ExperimentRange& range = {}) : rng_(seed), range_(range) {}
  RangeTarget next() {
    const double ud = u_(rng_), ua = u_(rng_), uh = u_(rng_);
    return range_.at(ud, ua, uh);
  }
  /// The next target's position.
  Eigen::Vector3d next_position() { return next().position; }

 private:
  std::mt19937 rng_;
  ExperimentRange range_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
};

}  // namespace throwkit::experiments
