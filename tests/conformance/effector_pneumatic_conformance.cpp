// EndEffector conformance, static-release part: what a plugin declaring
// capabilities().static_release must do. The generic EndEffector checks live in
// interface_conformance.cpp / effector_conformance.cpp; every test here skips for plugins that do
// not declare static_release.
//   - it does not also declare a moving release, and refuses a release command for a moving arm;
//   - plan_static_release() refuses malformed input with a throwkit::Error;
//   - the plan's status is ok exactly when it is feasible; a feasible plan is still at release,
//     its command leaves the object at the release time, and its trajectory passes the verifier;
//     an infeasible one has a reason.
// Checks that depend on a plugin's own launch model (effector/pneumatic's pressure, valve time and
// voltage ranges) are its unit tests' (tests/unit/test_pneumatic.cpp).
#include <Eigen/Geometry>
#include <cmath>

#include "spec.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/verifier.hpp"

namespace {
using namespace throwkit;
using namespace throwkit::conformance;

class EffectorStaticRelease : public SpecTest {
 protected:
  std::shared_ptr<EndEffector> e;
  const throwkit::Setup* s = nullptr;
  void SetUp() override {
    e = make_under_test<EndEffector>(GetParam());
    if (!e->capabilities().static_release) GTEST_SKIP() << GetParam().alias << " does not declare static_release";
    s = &setup_for(GetParam(), false);
  }
};

TEST_P(EffectorStaticRelease, ReleasesOnlyFromAStillArm) {
  EXPECT_FALSE(e->capabilities().moving_release) << "a static release does not release while moving";
  const RobotModel& m = s->robot;
  RobotWorkspace ws(m);
  ThrowCandidate c;
  c.q = Eigen::VectorXd::Zero(m.total_dof());
  c.q.head(m.dof()) = 0.5 * (m.limits.q_min + m.limits.q_max);
  c.qd = Eigen::VectorXd::Zero(m.total_dof());
  const Eigen::Isometry3d T = forward_kinematics(m, ws, c.q.head(m.dof()));
  c.release_position = T.translation();
  c.predicted_landing = Eigen::Vector3d(1.5, 0, -0.2);
  c.qd[0] = 0.2;
  EXPECT_THROW(e->release_command(1.0, c), Error) << "a static release must refuse a moving arm";
}

THROWKIT_CONFORMANCE_SUITE(EffectorStaticRelease, "effector");

// plan_static_release of a static-release effector, in the spec config's setup (flight and
// trajectory plugins of the config, no feasibility plugins).
class EffectorStaticReleasePlanning : public SpecTest {
 protected:
  std::shared_ptr<EndEffector> e;
  std::shared_ptr<throwkit::Setup> s;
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
  EXPECT_EQ(p.status == PlanStatus::ok, p.feasible) << "status " << to_string(p.status) << " with feasible = " << p.feasible;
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
