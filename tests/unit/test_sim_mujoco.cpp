// sim/mujoco: the world against independent references. Free flight without drag against the
// ballistic closed form; hand-built throws (Jacobian-chosen release, jerk-limited trajectory,
// closed-form landing) land in the box; MuJoCo's robot kinematics agree with throwkit's FK; the
// weld holds the object at tool * grasp; perturbations move the landing; pneumatic push.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <random>

#ifndef THROWKIT_NO_MUJOCO
#include "mujoco_world.hpp"
#include "robot_test_util.hpp"
#include "sim_test_util.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/simulator.hpp"

using namespace throwkit;
using namespace throwkit::mujoco_sim;
using throwkit_test::make_hand_throw;

namespace {

struct World {
  Config config;
  RobotModel robot;
  ObjectModel object;
  std::unique_ptr<MujocoWorld> world;
};

World make_world(const std::string& object_file = "", MujocoParams params = {}) {
  World w;
  w.config = load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml");
  w.robot = load_robot_model(w.config.robot_urdf, w.config.robot_limits, w.config.tool_link);
  w.object = load_object_model(object_file.empty()
                                   ? w.config.object_file
                                   : std::string(THROWKIT_SOURCE_DIR) + "/objects/" + object_file);
  w.world = std::make_unique<MujocoWorld>(w.robot, w.object, w.config.env, params);
  return w;
}

std::string v3(const Eigen::Vector3d& v) {
  std::ostringstream o;
  o.precision(6);
  o << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return o.str();
}

// Outward and up (about 45 deg) from the Panda release configuration, as fast as the joint
// velocity limits allow (90 %), from 3 m/s down.
throwkit_test::HandThrow panda_throw(const World& w) {
  const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.2, 1.0).normalized();
  throwkit_test::HandThrow h;
  for (double s = 3.0; s > 1.0; s *= 0.95) {
    h = make_hand_throw(w.robot, w.object, w.config.env, throwkit_test::panda_start_q(),
                        throwkit_test::panda_release_q(), s * dir, -0.2,
                        w.object.release_delay_nominal);
    if (h.error.empty()) {
      std::printf("hand throw: %.2f m/s from (%.3f %.3f %.3f), closed-form landing (%.3f %.3f %.3f)\n", s,
                  h.release_p.x(), h.release_p.y(), h.release_p.z(), h.landing.x(), h.landing.y(),
                  h.landing.z());
      return h;
    }
  }
  return h;
}

}  // namespace

TEST(SimMujoco, FreeFlightWithoutDragMatchesClosedForm) {
  World w = make_world();
  const double g = w.config.env.gravity;
  // Seeded set of launches: the centre crosses the opening height where the closed form says.
  std::mt19937_64 rng(8);
  for (int k = 0; k < 4; ++k) {
    ObjectState s0;
    s0.p = Eigen::Vector3d(std::uniform_real_distribution<>(0.2, 0.5)(rng), 0.1,
                           std::uniform_real_distribution<>(0.3, 0.6)(rng));
    s0.v = Eigen::Vector3d(std::uniform_real_distribution<>(1.0, 3.0)(rng),
                           std::uniform_real_distribution<>(-0.5, 0.5)(rng),
                           std::uniform_real_distribution<>(0.5, 3.0)(rng));
    const double zc = -0.2;
    const double t = throwkit_test::ballistic_time(s0.p.z(), s0.v.z(), g, zc);
    const Eigen::Vector3d land = s0.p + s0.v * t + 0.5 * Eigen::Vector3d(0, 0, -g) * t * t;
    TargetBox box = w.config.env.box;
    box.center = land;
    SimPerturbation p;
    p.drag_scale = 0;
    RunReport r = w.world->run_free_flight(s0, box, t + 1.5, p);
    ASSERT_TRUE(r.outcome.ok) << r.outcome.reason;
    ASSERT_TRUE(r.landed) << "launch p " << v3(s0.p) << " v " << v3(s0.v);
    EXPECT_LT((r.outcome.landing - land).norm(), 0.01)
        << "launch p " << v3(s0.p) << " v " << v3(s0.v) << ": MuJoCo " << v3(r.outcome.landing)
        << " closed form " << v3(land);
    EXPECT_TRUE(r.outcome.in_box) << r.outcome.reason << " rest " << v3(r.outcome.rest);
    std::printf("free flight %d: |landing - closed form| = %.2f mm, rest %s\n", k,
                1e3 * (r.outcome.landing - land).norm(), v3(r.outcome.rest).c_str());
  }
}

TEST(SimMujoco, KinematicsAndWeldAgreeWithThrowkitFk) {
  // The object (cardboard box, grasp rotated 90 deg about x) is held at tool * grasp: compare
  // MuJoCo's pose at release with throwkit's forward kinematics at the same q.
  World w = make_world("cardboard_box.yaml");
  std::mt19937_64 rng(3);
  RobotWorkspace ws(w.robot);
  for (int k = 0; k < 5; ++k) {
    Eigen::VectorXd q = throwkit_test::random_q(rng);
    q = 0.8 * q + 0.2 * 0.5 * (w.robot.limits.q_min + w.robot.limits.q_max);  // away from limits
    Trajectory hold(7);
    for (int i = 0; i < 7; ++i) hold.append(i, JerkSegment{0, 0.3, q[i], 0, 0, 0});
    hold.set_times(0.3, 0.3);
    ThrowPlan plan;
    plan.feasible = true;
    plan.trajectory = hold;
    plan.box = w.config.env.box;
    plan.box.center = Eigen::Vector3d(0.9, 0.3, -0.2);
    plan.command.kind = "finger_open";
    plan.command.command_time = 0.25;  // held 0.25 s while the controller holds q
    plan.command.expected_delay = 0.0;
    RunReport r = w.world->run_plan(plan, {});
    ASSERT_TRUE(r.outcome.ok) << r.outcome.reason;
    const Eigen::Isometry3d T = forward_kinematics(w.robot, ws, q) * w.object.grasp;
    EXPECT_LT((r.release_position - T.translation()).norm(), 2e-3)
        << "q " << throwkit_test::str(q) << ": MuJoCo " << v3(r.release_position) << " FK "
        << v3(T.translation());
    const double ang = Eigen::AngleAxisd(r.release_orientation.toRotationMatrix().transpose() *
                                         T.rotation()).angle();
    EXPECT_LT(ang, 0.01) << "q " << throwkit_test::str(q);
    EXPECT_LT(r.outcome.max_tracking_error, 5e-3) << "holding still, q " << throwkit_test::str(q);
  }
}

class HandThrowTest : public ::testing::TestWithParam<const char*> {};

TEST_P(HandThrowTest, LandsInTheBox) {
  World w = make_world(GetParam());
  auto h = panda_throw(w);
  ASSERT_TRUE(h.error.empty()) << h.error;
  // Without drag the object must land at the closed form within the tracking error's effect.
  SimPerturbation nodrag;
  nodrag.drag_scale = 0;
  auto t0 = std::chrono::steady_clock::now();
  RunReport r0 = w.world->run_plan(h.plan, nodrag);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(r0.outcome.ok) << r0.outcome.reason;
  EXPECT_TRUE(r0.outcome.in_box) << r0.outcome.reason << " rest " << v3(r0.outcome.rest);
  EXPECT_LT((r0.release_velocity - h.release_v).norm(), 0.05)
      << "MuJoCo " << v3(r0.release_velocity) << " planned " << v3(h.release_v);
  EXPECT_LT((r0.release_position - h.release_p).norm(), 0.005)
      << "MuJoCo " << v3(r0.release_position) << " planned " << v3(h.release_p);
  EXPECT_LT(r0.outcome.landing_error, 0.02) << "landing " << v3(r0.outcome.landing);
  std::printf("%s no drag: landing error %.2f mm, |dv_release| %.2f mm/s, tracking %.3g rad, "
              "%.0f ms wall for %.2f s simulated\n",
              GetParam(), 1e3 * r0.outcome.landing_error,
              1e3 * (r0.release_velocity - h.release_v).norm(), r0.outcome.max_tracking_error,
              1e3 * secs, r0.end_time);
  // With drag it lands short of the gravity-only point but still in the box.
  RunReport r1 = w.world->run_plan(h.plan, {});
  ASSERT_TRUE(r1.outcome.ok) << r1.outcome.reason;
  EXPECT_TRUE(r1.outcome.in_box) << r1.outcome.reason << " rest " << v3(r1.outcome.rest);
  const double short_by = (h.landing - h.release_p).head<2>().norm() -
                          (r1.outcome.landing - h.release_p).head<2>().norm();
  EXPECT_GT(short_by, 0.0) << "drag must shorten the throw";
  std::printf("%s with drag: landing error %.2f mm (short by %.2f mm)\n", GetParam(),
              1e3 * r1.outcome.landing_error, 1e3 * short_by);
}

INSTANTIATE_TEST_SUITE_P(Objects, HandThrowTest,
                         ::testing::Values("ball.yaml", "cardboard_box.yaml"),
                         [](const auto& info) {
                           std::string s = info.param;
                           return s.substr(0, s.find('.'));
                         });

TEST(SimMujoco, PerturbationsAreApplied) {
  World w = make_world();
  auto h = panda_throw(w);
  ASSERT_TRUE(h.error.empty()) << h.error;
  // A box 0.4 m away from the planned one: a miss, reported, with the landing error measured
  // from the true box.
  SimPerturbation far;
  far.box_offset = Eigen::Vector3d(0.4, 0, 0);
  RunReport miss = w.world->run_plan(h.plan, far);
  ASSERT_TRUE(miss.outcome.ok) << miss.outcome.reason;
  EXPECT_FALSE(miss.outcome.in_box);
  EXPECT_FALSE(miss.outcome.reason.empty());
  EXPECT_NEAR(miss.outcome.landing_error, 0.4, 0.05);
  // A later release (delay 140 ms instead of 90 ms): the arm brakes after the throw state, so
  // the object leaves from another point with another velocity.
  SimPerturbation late;
  late.release_delay = w.object.release_delay_max;
  RunReport rl = w.world->run_plan(h.plan, late);
  ASSERT_TRUE(rl.outcome.ok);
  EXPECT_NEAR(rl.release_time, h.plan.command.command_time + late.release_delay, 1.5e-3);
  EXPECT_GT((rl.release_velocity - h.release_v).norm(), 0.1);
  std::printf("late release (+50 ms): landing error %.1f mm, in box %d\n",
              1e3 * rl.outcome.landing_error, rl.outcome.in_box);
  // Drag x1 and x5: the landing matches the drag law a = g - s (rho C_d A / 2 m) |v| v integrated
  // here (RK4, 0.1 ms) from MuJoCo's own release state.
  const double k = w.config.env.air_density * w.object.drag_coefficient * w.object.reference_area /
                   (2 * w.object.mass);
  for (double scale : {1.0, 5.0}) {
    SimPerturbation pd;
    pd.drag_scale = scale;
    RunReport r = w.world->run_plan(h.plan, pd);
    ASSERT_TRUE(r.outcome.ok && r.landed) << r.outcome.reason;
    auto f = [&](const Eigen::Matrix<double, 6, 1>& x) {
      Eigen::Matrix<double, 6, 1> dx;
      dx.head<3>() = x.tail<3>();
      dx.tail<3>() = Eigen::Vector3d(0, 0, -w.config.env.gravity) - scale * k * x.tail<3>().norm() * x.tail<3>();
      return dx;
    };
    Eigen::Matrix<double, 6, 1> x;
    x << r.release_position, r.release_velocity;
    const double zc = h.plan.box.center.z(), dt = 1e-4;
    Eigen::Vector3d land = Eigen::Vector3d::Zero();
    for (int i = 0; i < 100000; ++i) {
      auto k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
      Eigen::Matrix<double, 6, 1> xn = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      if (xn[2] <= zc && xn[5] < 0) {
        land = x.head<3>() + (x[2] - zc) / (x[2] - xn[2]) * (xn.head<3>() - x.head<3>());
        break;
      }
      x = xn;
    }
    EXPECT_LT((r.outcome.landing - land).norm(), 0.003)
        << "drag x" << scale << ": MuJoCo " << v3(r.outcome.landing) << " drag ODE " << v3(land);
    std::printf("drag x%.0f: |MuJoCo landing - drag ODE from MuJoCo's release state| = %.2f mm\n", scale,
                1e3 * (r.outcome.landing - land).norm());
  }
}

TEST(SimMujoco, PneumaticPushAddsTheExitVelocity) {
  World w = make_world();
  Eigen::VectorXd q = throwkit_test::panda_release_q();
  Trajectory hold(7);
  for (int i = 0; i < 7; ++i) hold.append(i, JerkSegment{0, 0.5, q[i], 0, 0, 0});
  hold.set_times(0.5, 0.5);
  ThrowPlan plan;
  plan.feasible = true;
  plan.trajectory = hold;
  plan.box = w.config.env.box;
  plan.box.center = Eigen::Vector3d(1.2, 0.0, -0.2);
  plan.command.kind = "pneumatic_push";
  plan.command.command_time = 0.2;
  plan.command.expected_delay = 0.03;
  plan.release.q = q;
  plan.release.qd = Eigen::VectorXd::Zero(7);
  plan.release.velocity = Eigen::Vector3d(2.0, 0.0, 1.5);
  // The object sits on a cup 0.15 m along tool z (offset from the tool axis by 1 cm): the world
  // holds it where the plan releases it, not at the world object's finger grasp.
  RobotWorkspace ws(w.robot);
  const Eigen::Isometry3d T = forward_kinematics(w.robot, ws, q);
  plan.release.position = T * Eigen::Vector3d(0.01, 0.0, 0.15);
  SimPerturbation p;
  p.drag_scale = 0;
  RunReport r = w.world->run_plan(plan, p);
  ASSERT_TRUE(r.outcome.ok) << r.outcome.reason;
  EXPECT_LT((r.release_velocity - plan.release.velocity).norm(), 0.02) << v3(r.release_velocity);
  EXPECT_LT((r.release_position - plan.release.position).norm(), 2e-3)
      << v3(r.release_position) << " vs planned " << v3(plan.release.position);
  // A release position nowhere near the tool is an inconsistent plan, not silently used.
  ThrowPlan far = plan;
  far.release.position = T * Eigen::Vector3d(0.0, 0.0, 1.0);
  EXPECT_THROW(w.world->run_plan(far, p), Error);
  EXPECT_NEAR(r.release_time, 0.23, 1.5e-3);
  p.mass_scale = 1.25;  // same impulse, heavier object: exit speed / 1.25
  RunReport heavy = w.world->run_plan(plan, p);
  EXPECT_NEAR(heavy.release_velocity.norm(), plan.release.velocity.norm() / 1.25, 0.03);
}

TEST(SimMujoco, PluginRegistersAndRejectsBadInput) {
  World w = make_world();
  auto sim = PluginRegistry::instance().create<Simulator>("sim/mujoco");
  PluginContext ctx;
  ctx.robot = &w.robot;
  ctx.object = &w.object;
  ctx.env = &w.config.env;
  YAML::Node bad;
  bad["no_such_key"] = 1;
  EXPECT_THROW(sim->configure(ctx, YamlReader(bad, "test.yaml", "params")), Error);
  YAML::Node unstable;
  unstable["contact_timeconst"] = 0.002;  // * dampratio(0.3) < 3 * timestep
  EXPECT_THROW(sim->configure(ctx, YamlReader(unstable, "test.yaml", "params")), Error);
  sim->configure(ctx, YamlReader(YAML::Node(), "test.yaml", "params"));
  EXPECT_TRUE(sim->capabilities().finger_release);
  ThrowPlan p;
  EXPECT_THROW(sim->simulate(p), Error);  // infeasible
  p.feasible = true;
  p.trajectory = Trajectory(3);  // wrong size
  p.command.kind = "finger_open";
  EXPECT_THROW(sim->simulate(p), Error);
}
#else
TEST(SimMujoco, Skipped) { GTEST_SKIP() << "MuJoCo (libmujoco-dev) was not found at configure time"; }
#endif
