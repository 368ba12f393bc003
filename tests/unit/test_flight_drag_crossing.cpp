// flight/drag keeps the state it found at a height crossing (time_to_height) and returns it to
// propagate(s, t) with the same s and t instead of integrating again (the matcher's and the
// planner's landing pattern). Checked here against a fresh integration of the same flight and an
// independent RK4 integration of a = -g e_z - k |v| v, on seeded random release states.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "throwkit/config.hpp"
#include "throwkit/setup.hpp"

using namespace throwkit;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

// RK4, 0.05 ms step, to the descending crossing of z (cubic Hermite interpolation inside the step).
Eigen::Vector3d rk4_to_height(Eigen::Vector3d p, Eigen::Vector3d v, double z, double g, double k) {
  auto acc = [&](const Eigen::Vector3d& vel) -> Eigen::Vector3d {
    return Eigen::Vector3d(0, 0, -g) - k * vel.norm() * vel;
  };
  const double h = 5e-5;
  for (int i = 0; i < 400000; ++i) {
    const Eigen::Vector3d p0 = p, v0 = v;
    const Eigen::Vector3d k1v = acc(v0), k1p = v0;
    const Eigen::Vector3d k2v = acc(v0 + 0.5 * h * k1v), k2p = v0 + 0.5 * h * k1v;
    const Eigen::Vector3d k3v = acc(v0 + 0.5 * h * k2v), k3p = v0 + 0.5 * h * k2v;
    const Eigen::Vector3d k4v = acc(v0 + h * k3v), k4p = v0 + h * k3v;
    p = p0 + h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    v = v0 + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v.z() < 0 && p.z() <= z) {
      // Hermite position on [0, h] from (p0, v0) and (p, v); bisect its height for z
      auto at = [&](double s) -> Eigen::Vector3d {
        const double s2 = s * s, s3 = s2 * s;
        return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * h * v0 + (-2 * s3 + 3 * s2) * p + (s3 - s2) * h * v;
      };
      double lo = 0, hi = 1;
      for (int it = 0; it < 60; ++it) ((at(0.5 * (lo + hi)).z() > z) ? lo : hi) = 0.5 * (lo + hi);
      return at(0.5 * (lo + hi));
    }
  }
  return p;
}
}  // namespace

TEST(FlightDragCrossing, PropagateAfterTimeToHeightMatchesFreshAndIndependentIntegration) {
  Config cfg = load_config(kSrc + "/configs/panda_box.yaml");
  auto setup = make_setup(cfg);
  const FlightModel& flight = *setup->flight;
  ASSERT_TRUE(flight.capabilities().drag);
  const ObjectModel& obj = setup->object;
  const double k = cfg.env.air_density * obj.drag_coefficient * obj.reference_area / (2 * obj.mass);
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> px(-0.3, 0.6), pz(0.1, 0.9), speed(1.0, 4.0), ang(-0.3, 1.2), yaw(-1.5, 1.5);
  const double z = -0.2;
  int checked = 0;
  for (int i = 0; i < 200; ++i) {
    const double s = speed(rng), el = ang(rng), az = yaw(rng);
    const ObjectState st{Eigen::Vector3d(px(rng), px(rng), pz(rng)),
                         s * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el))};
    const double t = flight.time_to_height(st, z, 10.0);
    ASSERT_GT(t, 0) << "state " << i;
    const ObjectState kept = flight.propagate(st, t);  // the crossing's state
    // another flight in between replaces what was kept: this propagate integrates
    const ObjectState other{st.p, 1.01 * st.v};
    ASSERT_GT(flight.time_to_height(other, z, 10.0), 0);
    const ObjectState fresh = flight.propagate(st, t);
    const Eigen::Vector3d ref = rk4_to_height(st.p, st.v, z, cfg.env.gravity, k);
    EXPECT_LT((kept.p - fresh.p).norm(), 1e-9) << "state " << i << " t " << t;
    EXPECT_LT((kept.v - fresh.v).norm(), 1e-9) << "state " << i << " t " << t;
    EXPECT_NEAR(kept.p.z(), z, 1e-9) << "state " << i;
    EXPECT_LT((kept.p - ref).norm(), 1e-7) << "state " << i << " (independent RK4)";
    ++checked;
  }
  EXPECT_EQ(checked, 200);
}
