// EndEffector conformance, static-release part: what a plugin declaring
// capabilities().static_release must do for the planner's static path (plan_pneumatic). The
// generic EndEffector checks live in interface_conformance.cpp / effector_conformance.cpp; every
// test here skips for plugins that do not declare static_release.
//   - it implements throwkit::PneumaticEffector (the planner needs its tool and launch model);
//   - a still arm with an exit velocity along the tool axis gives a "pneumatic_push" whose
//     pressure, pushed back through the plugin's own launch model, reproduces the exit speed, with
//     the voltage map, valve time and delays inside the declared ranges;
//   - out-of-range requests (pressure above the maximum, a moving arm, a valve time outside the
//     range) are throwkit::Errors; the pressure error names the pressure it would need.
#include <Eigen/Geometry>
#include <cmath>

#include "spec.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"
#include "throwkit_pneumatic/pneumatic.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/verifier.hpp"

namespace {
using namespace throwkit;
using namespace throwkit::conformance;

class EffectorStaticRelease : public SpecTest {
 protected:
  std::shared_ptr<EndEffector> e;
  const PneumaticEffector* pe = nullptr;
  const throwkit::Setup* s = nullptr;
  void SetUp() override {
    e = make_under_test<EndEffector>(GetParam());
    if (!e->capabilities().static_release) GTEST_SKIP() << GetParam().alias << " does not declare static_release";
    s = &setup_for(GetParam(), false);
    pe = dynamic_cast<const PneumaticEffector*>(e.get());
  }
  // A still candidate at the limits midpoint with exit speed `v` along the tool axis.
  ThrowCandidate candidate(double v) const {
    const RobotModel& m = s->robot;
    RobotWorkspace ws(m);
    ThrowCandidate c;
    c.q = Eigen::VectorXd::Zero(m.total_dof());
    c.q.head(m.dof()) = 0.5 * (m.limits.q_min + m.limits.q_max);
    c.qd = Eigen::VectorXd::Zero(m.total_dof());
    const Eigen::Isometry3d T = forward_kinematics(m, ws, c.q.head(m.dof()));
    const Eigen::Vector3d z = T.linear().col(2);
    c.release_position = (T * Eigen::Translation3d(0, 0, pe->tool().length) * s->object.grasp).translation();
    c.release_velocity = v * z;
    c.predicted_landing = Eigen::Vector3d(1.5, 0, -0.2);
    c.gamma = std::atan2(z.z(), z.head<2>().norm());
    return c;
  }
  LaunchConditions conditions(const ThrowCandidate& c, double valve_ms) const {
    const Eigen::Vector3d z = c.release_velocity.normalized();
    RobotWorkspace ws(s->robot);
    const Eigen::Isometry3d T = forward_kinematics(s->robot, ws, c.q.head(s->robot.dof()));
    const Eigen::Vector3d cup = T.translation() + pe->tool().length * T.linear().col(2);
    return {valve_ms * 1e-3, cup.z() - c.predicted_landing.z(), std::atan2(z.z(), z.head<2>().norm()),
            s->object.mass};
  }
};

TEST_P(EffectorStaticRelease, ImplementsThePneumaticInterface) {
  ASSERT_NE(pe, nullptr) << GetParam().alias
                         << " declares static_release but is not a throwkit::PneumaticEffector";
  EXPECT_FALSE(e->capabilities().moving_release) << "a static release does not release while moving";
  const PneumaticTool& t = pe->tool();
  EXPECT_NO_THROW(t.validate("tool of " + GetParam().alias));
  double nom, lo, hi;
  e->delay_window(nom, lo, hi);
  EXPECT_DOUBLE_EQ(nom, t.delay_nominal);
  EXPECT_DOUBLE_EQ(lo, t.delay_min);
  EXPECT_DOUBLE_EQ(hi, t.delay_max);
}

TEST_P(EffectorStaticRelease, PushReproducesTheExitSpeedWithinRanges) {
  ASSERT_NE(pe, nullptr);
  const PneumaticTool& t = pe->tool();
  const LaunchModel& lm = pe->launch_model();
  for (double share : {0.1, 0.35, 0.6, 0.9}) {
    ThrowCandidate c = candidate(1.0);
    const double valve = t.valve_ms_nominal;
    const double v = lm.exit_speed(share * t.max_pressure_bar, conditions(c, valve));
    ASSERT_GT(v, 0) << "launch model gives no speed at " << share * t.max_pressure_bar << " bar";
    c.release_velocity *= v;
    const double t_rel = 2.0;
    const ReleaseCommand cmd = e->release_command(t_rel, c);
    EXPECT_EQ(cmd.kind, "pneumatic_push");
    EXPECT_NEAR(cmd.command_time + cmd.expected_delay, t_rel, 1e-12);
    EXPECT_GE(cmd.expected_delay, cmd.delay_min);
    EXPECT_LE(cmd.expected_delay, cmd.delay_max);
    EXPECT_GE(cmd.pressure_bar, 0);
    EXPECT_LE(cmd.pressure_bar, t.max_pressure_bar);
    EXPECT_DOUBLE_EQ(cmd.valve_ms, valve);
    EXPECT_NEAR(lm.exit_speed(cmd.pressure_bar, conditions(c, valve)), v, 1e-6 * std::max(1.0, v))
        << "share " << share;
    const double volt = t.voltage_for(cmd.pressure_bar);
    EXPECT_GE(volt, std::min(t.voltage_min, t.voltage_max) - 1e-12);
    EXPECT_LE(volt, std::max(t.voltage_min, t.voltage_max) + 1e-12);
    ASSERT_EQ(cmd.tool_pose.size(), 6);
    EXPECT_TRUE(cmd.tool_pose.allFinite());
    // Another valve time within the range: the same exit speed, consistent with the model.
    const double valve2 = 0.5 * (t.valve_ms_min + t.valve_ms_max);
    try {
      const ReleaseCommand c2 = pe->push_command(t_rel, c, valve2);
      EXPECT_DOUBLE_EQ(c2.valve_ms, valve2);
      EXPECT_NEAR(lm.exit_speed(c2.pressure_bar, conditions(c, valve2)), v, 1e-6 * std::max(1.0, v));
    } catch (const Error& err) {
      // Only allowed when that valve time needs an out-of-range pressure.
      EXPECT_NE(std::string(err.what()).find("bar"), std::string::npos) << err.what();
    }
  }
}

TEST_P(EffectorStaticRelease, RejectsOutOfRangeRequests) {
  ASSERT_NE(pe, nullptr);
  const PneumaticTool& t = pe->tool();
  ThrowCandidate c = candidate(1.0);
  const double v_max = pe->launch_model().exit_speed(t.max_pressure_bar, conditions(c, t.valve_ms_nominal));
  c.release_velocity *= 1.3 * v_max;
  try {
    e->release_command(1.0, c);
    ADD_FAILURE() << "an exit speed 1.3 x the maximum was accepted";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("bar"), std::string::npos) << "should name the pressure: " << err.what();
  }
  ThrowCandidate moving = candidate(0.5 * v_max);
  moving.qd[0] = 0.2;
  EXPECT_THROW(e->release_command(1.0, moving), Error) << "a static release must refuse a moving arm";
  ThrowCandidate ok = candidate(0.5 * v_max);
  EXPECT_THROW(pe->push_command(1.0, ok, t.valve_ms_max * 1.5 + 1), Error);
  EXPECT_THROW(pe->push_command(1.0, ok, t.valve_ms_min * 0.5), Error);
  EXPECT_THROW(pe->push_command(-1.0, ok, t.valve_ms_nominal), Error);
}

THROWKIT_CONFORMANCE_SUITE(EffectorStaticRelease, "effector");

// plan_static_release of a static-release effector, in the spec config's setup (flight and
// trajectory plugins of the config, no feasibility plugins).
class EffectorStaticReleasePlanning : public SpecTest {
 protected:
  std::shared_ptr<EndEffector> e;
  std::unique_ptr<throwkit::Setup> s;
  ThrowQuery q;
  void SetUp() override {
    e = make_under_test<EndEffector>(GetParam());
    if (!e->capabilities().static_release) GTEST_SKIP() << GetParam().alias << " does not declare static_release";
    const Config cfg = load_config(GetParam().config);
    s = make_setup(cfg, SetupOptions{.build_brt = false, .load_feasibility = false, .progress = false});
    q.box = cfg.env.box;
    q.box.center = cfg.default_target ? *cfg.default_target : Eigen::Vector3d(1.5, 0.0, -0.2);
    q.current = JointState::zeros(s->robot.total_dof());
    q.current.q.head(s->robot.dof()) = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
  }
};

TEST_P(EffectorStaticReleasePlanning, RefusesMalformedInput) {
  ThrowQuery bad = q;
  bad.box.center.y() = NAN;
  EXPECT_THROW(e->plan_static_release(*s, bad, PlannerOptions{}), Error) << "NaN target";
  bad = q;
  bad.box.size = Eigen::Vector2d(-0.1, 0.2);
  EXPECT_THROW(e->plan_static_release(*s, bad, PlannerOptions{}), Error) << "negative box size";
  bad = q;
  bad.current.q = Eigen::VectorXd::Zero(s->robot.total_dof() + 1);
  EXPECT_THROW(e->plan_static_release(*s, bad, PlannerOptions{}), Error) << "wrong DoF count";
  PlannerOptions o;
  o.dt = -1;
  EXPECT_THROW(e->plan_static_release(*s, q, o), Error) << "negative dt";
  o = PlannerOptions{};
  o.max_trajectories = 0;
  EXPECT_THROW(e->plan_static_release(*s, q, o), Error) << "no trajectory budget";
}

// A feasible plan is still at release, its command leaves the object at the release time, and
// its trajectory passes the verifier; an infeasible one says why.
TEST_P(EffectorStaticReleasePlanning, PlansAStillVerifiedRelease) {
  const ThrowPlan p = e->plan_static_release(*s, q, PlannerOptions{});
  if (!p.feasible) {
    EXPECT_FALSE(p.reason.empty()) << "an infeasible plan needs a reason";
    GTEST_SKIP() << "the config's target is infeasible for " << GetParam().alias << ": " << p.reason;
  }
  EXPECT_FALSE(p.command.kind.empty());
  EXPECT_NEAR(p.command.command_time + p.command.expected_delay, p.release.time, 1e-9);
  EXPECT_GE(p.command.command_time, 0.0) << "the command must not precede the trajectory";
  EXPECT_LE(p.trajectory.target_time(), p.release.time);
  EXPECT_GE(p.trajectory.duration(), p.release.time);
  const JointState at = p.trajectory.state_at(p.release.time);
  EXPECT_LT(at.qd.cwiseAbs().maxCoeff(), 1e-9) << "a static release needs a still arm";
  EXPECT_TRUE(p.release.velocity.allFinite() && p.release.velocity.norm() > 0);
  VerifyOptions vo;
  vo.payload_mass = s->object.mass;
  const auto viol = verify(p.trajectory, s->robot, vo);
  EXPECT_FALSE(viol) << (viol ? viol->message() : "");
}

THROWKIT_CONFORMANCE_SUITE(EffectorStaticReleasePlanning, "effector");

}  // namespace
