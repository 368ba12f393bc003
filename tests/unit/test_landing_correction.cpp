// Online landing correction (throwkit_apps/landing_correction.hpp): exact on an error that
// follows its model, and in MuJoCo (SYNTHETIC: planner with a wrong C_d and delay) it shrinks
// the landing error over 20 throws.
#include <gtest/gtest.h>

#include <cmath>

#include "throwkit/error.hpp"
#include "throwkit_apps/landing_correction.hpp"
#ifndef THROWKIT_NO_MUJOCO
#include "online_correction.hpp"
#endif

using namespace throwkit;
using namespace throwkit::learning;

// A thrower whose landing misses by (b0 + b1 range) along the throw and c0 across it: after a few
// noise-free throws the corrected aim lands on the target (up to the prior's small pull).
TEST(LandingCorrection, LearnsAnErrorOfItsOwnForm) {
  const double b0 = 0.03, b1 = 0.05, c0 = -0.02;
  auto throw_at = [&](const Eigen::Vector2d& rel, const Eigen::Vector2d& aim) {
    const Eigen::Vector2d d = aim - rel;
    const double r = d.norm();
    const Eigen::Vector2d u = d / r, n(-u.y(), u.x());
    return Eigen::Vector2d(aim + (b0 + b1 * r) * u + c0 * n);
  };
  LandingCorrector c(LandingCorrectionOptions{1.0, 10.0});
  const Eigen::Vector2d rel(0.4, 0.0);
  const Eigen::Vector2d targets[] = {{1.5, 0.3}, {2.2, -0.5}, {1.2, 0.9}, {2.6, 0.1}, {1.8, -1.0}, {2.0, 0.6}};
  for (const auto& t : targets) {
    const Eigen::Vector2d a = c.aim(rel, t);
    c.update(rel, a, throw_at(rel, a));
  }
  const Eigen::Vector2d t(1.7, 0.4);
  const Eigen::Vector2d landed = throw_at(rel, c.aim(rel, t));
  EXPECT_LT((landed - t).norm(), 1e-3) << "landed " << landed.transpose();
  EXPECT_NEAR(c.predicted_error(2.0)[0], b0 + 2.0 * b1, 1e-3);
  EXPECT_NEAR(c.predicted_error(2.0)[1], c0, 1e-3);
  EXPECT_EQ(c.observations(), 6);
}

TEST(LandingCorrection, RefusesBadInput) {
  EXPECT_THROW(LandingCorrector(LandingCorrectionOptions{0.2, 1.0}), Error);
  LandingCorrector c;
  EXPECT_THROW(c.update({0, 0}, {0, 0}, {1, 1}), Error);
  EXPECT_THROW(c.update({0, 0}, {1, 0}, {NAN, 1}), Error);
}

#ifndef THROWKIT_NO_MUJOCO
// Acceptance (issue 22 item 4): planned with C_d 0.47 and a delay 30 ms short, flown in MuJoCo
// with C_d 0.611: the corrected throws' mean error over 20 throws, and over the last 10, is below
// the uncorrected ones' (to the same targets).
TEST(LandingCorrection, ShrinksTheErrorOver20ThrowsInMujoco) {
  for (unsigned seed : {1u, 2u}) {
    OnlineCorrectionOptions o;
    o.seed = seed;
    const auto r = simulate_online_correction(o);
    ASSERT_EQ(r.size(), 20u);
    double plain = 0, corr = 0, plain_last = 0, corr_last = 0;
    for (size_t i = 0; i < r.size(); ++i) {
      plain += r[i].error_plain / 20;
      corr += r[i].error_corrected / 20;
      if (i >= 10) plain_last += r[i].error_plain / 10, corr_last += r[i].error_corrected / 10;
    }
    EXPECT_GT(plain, 0.05) << "seed " << seed << ": the wrong model should miss by centimetres";
    EXPECT_LT(corr, 0.5 * plain) << "seed " << seed;
    EXPECT_LT(corr_last, 0.2 * plain_last) << "seed " << seed << ": last 10 throws " << corr_last << " vs " << plain_last;
  }
}
#endif
