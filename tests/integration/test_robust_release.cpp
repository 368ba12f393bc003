// Delay-robust finger throws: for the ball and the cardboard box over the experiment range, the
// plan's tolerated window covers the object's configured delay window, checked here by flying
// releases sampled across it with an independent integrator (closed form for gravity, RK4 on the
// drag ODE for the box) from the tool states the trajectory has at those instants.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/verifier.hpp"

using namespace throwkit;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

// Independent flight: RK4 with a 0.1 ms step on a = -g e_z - k |v| v (k = 0 for gravity only).
Eigen::Vector3d fly_to_height(Eigen::Vector3d p, Eigen::Vector3d v, double z, double g, double k) {
  // explicit return type: an auto lambda would return an Eigen expression that dangles
  auto acc = [&](const Eigen::Vector3d& vel) -> Eigen::Vector3d {
    return Eigen::Vector3d(0, 0, -g) - k * vel.norm() * vel;
  };
  const double h = 1e-4;
  for (int i = 0; i < 200000; ++i) {
    Eigen::Vector3d p0 = p, v0 = v;
    Eigen::Vector3d k1v = acc(v0), k1p = v0;
    Eigen::Vector3d k2v = acc(v0 + 0.5 * h * k1v), k2p = v0 + 0.5 * h * k1v;
    Eigen::Vector3d k3v = acc(v0 + 0.5 * h * k2v), k3p = v0 + 0.5 * h * k2v;
    Eigen::Vector3d k4v = acc(v0 + h * k3v), k4p = v0 + h * k3v;
    p = p0 + h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
    v = v0 + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (v.z() < 0 && p.z() <= z) {  // linear interpolation back to the crossing
      double s = (p0.z() - z) / (p0.z() - p.z());
      return p0 + s * (p - p0);
    }
  }
  return p;
}

void check_config(const std::string& cfg_name, double k_drag, int n_targets, unsigned seed) {
  Config cfg = load_config(kSrc + "/configs/" + cfg_name);
  auto setup = make_setup(cfg, SetupOptions{.progress = false});
  PlannerOptions opt = load_planner_options(cfg);
  ASSERT_TRUE(opt.robust);
  Planner planner(setup, opt);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> dist(0.6, 1.3), height(-0.3, -0.05), az(-M_PI, M_PI);
  int feasible = 0;
  RobotWorkspace ws(setup->robot);
  const double half = setup->object.half_size();
  for (int i = 0; i < n_targets; ++i) {
    const double r = dist(rng), th = az(rng);
    const Eigen::Vector3d target(r * std::cos(th), r * std::sin(th), height(rng));
    ThrowPlan p = planner.plan(planner.make_query(target));
    if (!p.feasible) continue;
    ++feasible;
    SCOPED_TRACE(cfg_name + " target " + std::to_string(target.x()) + "," + std::to_string(target.y()) + "," +
                 std::to_string(target.z()));
    EXPECT_TRUE(p.release.gravity_following);
    // the required window is the effector's: command + [delay_min, delay_max]
    EXPECT_NEAR(p.release.required_end - p.release.required_begin,
                setup->object.release_delay_max - setup->object.release_delay_min, 1e-9);
    EXPECT_LE(p.release.window_begin, p.release.required_begin + 1e-9);
    EXPECT_GE(p.release.window_end, p.release.required_end - 1e-9);
    EXPECT_FALSE(verify(p.trajectory, setup->robot, VerifyOptions{.payload_mass = setup->object.mass}).has_value());
    for (int k = 0; k <= 20; ++k) {
      const double t = p.release.required_begin + (p.release.required_end - p.release.required_begin) * k / 20.0;
      Eigen::Vector3d pos, vel;
      release_state_at(*setup, ws, p.trajectory, t, pos, vel);
      Eigen::Vector3d land = fly_to_height(pos, vel, target.z(), 9.81, k_drag);
      EXPECT_LE(std::abs(land.x() - target.x()), 0.5 * p.box.size.x() - half + 1e-3) << "release at t=" << t;
      EXPECT_LE(std::abs(land.y() - target.y()), 0.5 * p.box.size.y() - half + 1e-3) << "release at t=" << t;
    }
  }
  std::printf("%s: %d of %d targets feasible with a covering window\n", cfg_name.c_str(), feasible, n_targets);
  EXPECT_GT(feasible, n_targets / 4);
}
}  // namespace

TEST(RobustRelease, BallWindowCoversDelayWindow) { check_config("panda_ball_robust.yaml", 0.0, 16, 3); }

TEST(RobustRelease, CardboardBoxWithDragWindowCoversDelayWindow) {
  Config cfg = load_config(kSrc + "/configs/panda_box_robust.yaml");
  auto setup = make_setup(cfg, SetupOptions{.load_plugins = false});
  const auto& o = setup->object;
  const double k = cfg.env.air_density * o.drag_coefficient * o.reference_area / (2 * o.mass);
  check_config("panda_box_robust.yaml", k, 12, 5);
}

// The targets where the release-velocity search's null-space basis came out NaN (JacobiSVD's
// full V of a Jacobian whose last column is ~1e-17: the Panda's last joint does not move the
// object centre) and the jerk-limited generator threw "target position of DoF 0 is nan". Each
// query must end with a status; these two have verified delay-robust plans (checked as above).
TEST(RobustRelease, CardboardBoxTargetsWhereTheNullSpaceBasisWasNaN) {
  Config cfg = load_config(kSrc + "/configs/panda_box_robust.yaml");
  auto setup = make_setup(cfg, SetupOptions{.progress = false});
  Planner planner(setup, load_planner_options(cfg));
  for (const Eigen::Vector3d target : {Eigen::Vector3d(0.75, -0.3, -0.2), Eigen::Vector3d(0.9, 0, -0.1)}) {
    SCOPED_TRACE("target " + std::to_string(target.x()) + "," + std::to_string(target.y()) + "," +
                 std::to_string(target.z()));
    ThrowPlan p;
    ASSERT_NO_THROW(p = planner.plan(planner.make_query(target)));
    ASSERT_EQ(p.status, PlanStatus::ok) << p.reason;
    EXPECT_LE(p.release.window_begin, p.release.required_begin + 1e-9);
    EXPECT_GE(p.release.window_end, p.release.required_end - 1e-9);
    EXPECT_FALSE(verify(p.trajectory, setup->robot, VerifyOptions{.payload_mass = setup->object.mass}).has_value());
  }
}

TEST(RobustRelease, NonRobustPlanReportsItsNarrowWindow) {
  Config cfg = load_config(kSrc + "/configs/panda_ball.yaml");
  auto setup = make_setup(cfg, SetupOptions{.progress = false});
  Planner planner(setup, load_planner_options(cfg));
  ThrowPlan p = planner.plan(planner.make_query(*cfg.default_target));
  ASSERT_TRUE(p.feasible) << p.reason;
  EXPECT_FALSE(p.release.gravity_following);
  EXPECT_LE(p.release.window_begin, p.release.time);
  EXPECT_GE(p.release.window_end, p.release.time);
  std::printf("non-robust: tolerated [%.3f, %.3f] around %.3f, required [%.3f, %.3f], spread %.3f m\n",
              p.release.window_begin, p.release.window_end, p.release.time, p.release.required_begin,
              p.release.required_end, p.release.landing_spread);
}
