// Simulator conformance: what every sim plugin must do, checked through the Simulator interface
// only, in the spec's config (robot, object, environment). References are independent of the
// plugin: a hand-built throw (release state from the robot Jacobian, trajectory from
// trajectory/jerk_limited, box at the gravity-only closed-form landing point).
#include <cmath>
#include <limits>

#include "../unit/sim_test_util.hpp"
#include "spec.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/simulator.hpp"

namespace throwkit::conformance {
namespace {

class SimulatorConformance : public SpecTest {
 protected:
  throwkit_test::HandThrow hand_throw(const throwkit::Setup& s) {
    const double box_z = s.config.default_target ? s.config.default_target->z() : -0.2;
    return throwkit_test::make_generic_throw(s.robot, s.object, s.config.env, box_z);
  }
};

TEST_P(SimulatorConformance, RejectsBadPerturbations) {
  auto sim = make_under_test<Simulator>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  auto h = hand_throw(s);
  ASSERT_TRUE(h.error.empty()) << h.error;
  SimPerturbation p;
  p.mass_scale = 0;
  EXPECT_THROW(sim->simulate(h.plan, p), Error);
  p = {};
  p.drag_scale = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(sim->simulate(h.plan, p), Error);
  p = {};
  p.box_offset.x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(sim->simulate(h.plan, p), Error);
}

TEST_P(SimulatorConformance, HandBuiltThrowLandsInTheBox) {
  auto sim = make_under_test<Simulator>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  if (!sim->capabilities().finger_release) GTEST_SKIP() << "plugin declares no finger release";
  auto h = hand_throw(s);
  ASSERT_TRUE(h.error.empty()) << h.error;
  SimOutcome o = sim->simulate(h.plan);
  ASSERT_TRUE(o.ok) << o.reason;
  EXPECT_TRUE(o.in_box) << o.reason << "; rest (" << o.rest.transpose() << "), box centre ("
                        << h.plan.box.center.transpose() << ")";
  // The landing is measured at the opening height: within a few cm of the gravity-only point
  // (drag shortens the throw a little; tracking errors move the release).
  EXPECT_LT(o.landing_error, 0.05) << "landing (" << o.landing.transpose() << ")";
  EXPECT_GE(o.max_tracking_error, 0.0);
  EXPECT_LT(o.max_tracking_error, 0.05) << "the arm must follow the plan";
}

TEST_P(SimulatorConformance, IsDeterministic) {
  auto sim = make_under_test<Simulator>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  auto h = hand_throw(s);
  ASSERT_TRUE(h.error.empty()) << h.error;
  SimOutcome a = sim->simulate(h.plan), b = sim->simulate(h.plan);
  EXPECT_EQ(a.in_box, b.in_box);
  EXPECT_LT((a.rest - b.rest).norm(), 1e-9);
  EXPECT_LT((a.landing - b.landing).norm(), 1e-9);
}

TEST_P(SimulatorConformance, PerturbationsHonoured) {
  auto sim = make_under_test<Simulator>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  if (!sim->capabilities().perturbations) GTEST_SKIP() << "plugin declares no perturbations";
  auto h = hand_throw(s);
  ASSERT_TRUE(h.error.empty()) << h.error;
  SimOutcome nominal = sim->simulate(h.plan);
  ASSERT_TRUE(nominal.ok) << nominal.reason;
  // The true box 1 m away: a miss, with the landing error measured from the true box.
  SimPerturbation far;
  far.box_offset = Eigen::Vector3d(1.0, 0.0, 0.0);
  SimOutcome miss = sim->simulate(h.plan, far);
  ASSERT_TRUE(miss.ok) << miss.reason;
  EXPECT_FALSE(miss.in_box);
  EXPECT_FALSE(miss.reason.empty()) << "a miss must say why";
  EXPECT_GT(miss.landing_error, 0.8);
  // A much later release changes where the object lands.
  SimPerturbation late;
  late.release_delay = h.plan.command.expected_delay + 0.05;
  SimOutcome l = sim->simulate(h.plan, late);
  ASSERT_TRUE(l.ok) << l.reason;
  EXPECT_GT((l.landing - nominal.landing).norm(), 0.005) << "release_delay was ignored";
  // More drag shortens the throw.
  SimPerturbation drag;
  drag.drag_scale = 4.0;
  SimOutcome d = sim->simulate(h.plan, drag);
  ASSERT_TRUE(d.ok) << d.reason;
  const Eigen::Vector2d from = h.release_p.head<2>();
  EXPECT_LT((d.landing.head<2>() - from).norm(), (nominal.landing.head<2>() - from).norm())
      << "drag_scale was ignored";
}

TEST_P(SimulatorConformance, RejectsMalformedPlans) {
  auto sim = make_under_test<Simulator>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  auto h = hand_throw(s);
  ASSERT_TRUE(h.error.empty()) << h.error;
  ThrowPlan bad = h.plan;
  bad.trajectory = Trajectory(1);
  EXPECT_THROW(sim->simulate(bad), Error) << "trajectory with the wrong number of DoFs";
  bad = h.plan;
  bad.command.kind = "teleport";
  EXPECT_THROW(sim->simulate(bad), Error) << "unknown release command kind";
}

// The recording (SimRecordOptions) follows the run: it does not change the outcome, starts at the
// plan's start state, samples at the period, tracks the plan's trajectory, carries the object with
// the tool (robot-model forward kinematics, independent of the simulator) until the release, and
// ends where the outcome says the object came to rest.
TEST_P(SimulatorConformance, RecordingFollowsTheRun) {
  auto sim = make_under_test<Simulator>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  auto h = hand_throw(s);
  ASSERT_TRUE(h.error.empty()) << h.error;
  EXPECT_THROW(sim->simulate(h.plan, {}, SimRecordOptions{-0.01}), Error) << "negative record period";
  if (!sim->capabilities().recording) {
    EXPECT_THROW(sim->simulate(h.plan, {}, SimRecordOptions{0.01}), Error) << "recording without the capability";
    GTEST_SKIP() << "plugin declares no recording";
  }
  const double period = 0.01;
  SimPerturbation p;
  p.box_offset = Eigen::Vector3d(0.02, -0.01, 0);
  const SimOutcome plain = sim->simulate(h.plan, p), o = sim->simulate(h.plan, p, SimRecordOptions{period});
  ASSERT_TRUE(o.ok) << o.reason;
  EXPECT_TRUE(plain.recording.t.empty()) << "recorded although not asked to";
  EXPECT_LT((o.rest - plain.rest).norm(), 1e-9) << "recording changed the run";
  const SimRecording& r = o.recording;
  ASSERT_GE(r.t.size(), 10u);
  ASSERT_EQ(r.q.size(), r.t.size());
  ASSERT_EQ(r.object_position.size(), r.t.size());
  ASSERT_EQ(r.object_orientation.size(), r.t.size());
  ASSERT_EQ(r.released.size(), r.t.size());
  EXPECT_DOUBLE_EQ(r.period, period);
  EXPECT_LT((r.box.center - (h.plan.box.center + p.box_offset)).norm(), 1e-12);
  EXPECT_NEAR(r.release_time, h.plan.command.command_time + h.plan.command.expected_delay, 0.005);
  const Trajectory& tr = h.plan.trajectory;
  Eigen::VectorXd q(tr.dofs()), qd(tr.dofs()), qdd(tr.dofs());
  RobotWorkspace ws(s.robot);
  const int na = s.robot.dof();
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    SCOPED_TRACE("sample " + std::to_string(k) + " at t = " + std::to_string(r.t[k]) + " s");
    ASSERT_EQ(r.q[k].size(), tr.dofs());
    if (k == 0) {
      EXPECT_EQ(r.t[k], 0.0);
    }
    if (k > 0 && k + 1 < r.t.size()) {
      EXPECT_NEAR(r.t[k] - r.t[k - 1], period, 0.0021);
    }
    EXPECT_EQ(r.released[k] != 0, r.t[k] >= r.release_time - 1e-9);
    if (r.t[k] > tr.duration()) continue;
    tr.sample(r.t[k], q, qd, qdd);
    EXPECT_LT((r.q[k] - q).cwiseAbs().maxCoeff(), o.max_tracking_error + 0.01) << "the recorded arm left the plan";
    if (!r.released[k] && r.t[k] < r.release_time - 0.005) {
      const Eigen::Isometry3d& T = forward_kinematics(s.robot, ws, r.q[k].head(na));
      Eigen::Vector3d held = T * s.object.grasp.translation();
      if (tr.dofs() >= na + 2) held.head<2>() += r.q[k].segment<2>(na);  // mobile base
      EXPECT_LT((r.object_position[k] - held).norm(), 0.01) << "the held object is not at the tool";
    }
  }
  EXPECT_LT((r.object_position.back() - o.rest).norm(), 1e-9) << "the last sample is not the rest position";
}

THROWKIT_CONFORMANCE_SUITE(SimulatorConformance, "sim");

}  // namespace
}  // namespace throwkit::conformance
