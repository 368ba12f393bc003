// The experiment range (core/apps/experiments, experiment_range.hpp): TargetStream gives the
// draws of std::uniform_real_distribution over D4.5's bounds in the order distance, azimuth,
// height (the plan benchmark's targets, bit for bit); indexed_target depends on (seed, index)
// only and stays inside the range; a range with one distance draws only that distance.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "throwkit_apps/experiment_range.hpp"

using namespace throwkit::experiments;

TEST(ExperimentRange, StreamIsTheUniformDistributionsDraws) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> dist(0.6, 1.3), height(-0.3, -0.05), az(-M_PI, M_PI);
  TargetStream stream(7);
  for (int i = 0; i < 1000; ++i) {
    const double r = dist(rng), th = az(rng), z = height(rng);
    const RangeTarget t = stream.next();
    ASSERT_EQ(t.distance, r) << "target " << i;
    ASSERT_EQ(t.azimuth, th) << "target " << i;
    ASSERT_EQ(t.height, z) << "target " << i;
    ASSERT_EQ(t.position, Eigen::Vector3d(r * std::cos(th), r * std::sin(th), z)) << "target " << i;
  }
}

TEST(ExperimentRange, IndexedTargetsDependOnSeedAndIndexOnlyAndStayInRange) {
  const ExperimentRange range;
  for (int i = 0; i < 500; ++i) {
    const RangeTarget a = indexed_target(range, 3, i), b = indexed_target(range, 3, i);
    ASSERT_EQ(a.position, b.position) << "target " << i;
    EXPECT_GE(a.distance, 0.6);
    EXPECT_LE(a.distance, 1.3);
    EXPECT_GE(a.height, -0.3);
    EXPECT_LE(a.height, -0.05);
    EXPECT_GE(a.azimuth, -M_PI);
    EXPECT_LT(a.azimuth, M_PI);
    EXPECT_NEAR(a.position.head<2>().norm(), a.distance, 1e-12);
  }
  EXPECT_NE(indexed_target(range, 3, 0).position, indexed_target(range, 4, 0).position);
  EXPECT_NE(indexed_target(range, 3, 0).position, indexed_target(range, 3, 1).position);
  ExperimentRange one = range;
  one.distance_min = one.distance_max = 2.15;
  for (int i = 0; i < 50; ++i) EXPECT_EQ(indexed_target(one, 1, i).distance, 2.15);
}
