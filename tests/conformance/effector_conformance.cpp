// EndEffector suite: every effector plugin's release commands are consistent with the plan
// (the object leaves at the planned release time under the nominal delay), its delays lie in its
// declared window, out-of-range requests and parameters are rejected, and plan_static_release is
// refused by an effector that does not declare static_release.
#include <cmath>
#include <limits>

#include "spec.hpp"
#include "throwkit/end_effector.hpp"
#include "throwkit/planner.hpp"

namespace throwkit::conformance {
namespace {

class EffectorConformance : public SpecTest {};

TEST_P(EffectorConformance, CommandPlusDelayIsTheReleaseTime) {
  auto e = make_under_test<EndEffector>(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  ThrowCandidate c;
  c.q = 0.5 * (s.robot.limits.q_min + s.robot.limits.q_max);
  c.qd = Eigen::VectorXd::Zero(c.q.size());
  for (double t : {0.0, 0.04, 0.25, 0.731, 1.5, 12.0}) {
    const ReleaseCommand cmd = e->release_command(t, c);
    EXPECT_FALSE(cmd.kind.empty()) << "release time " << t;
    EXPECT_TRUE(std::isfinite(cmd.command_time) && std::isfinite(cmd.expected_delay));
    EXPECT_NEAR(cmd.command_time + cmd.expected_delay, t, 1e-12) << "release time " << t;
    if (e->capabilities().moving_release) {
      EXPECT_LE(cmd.command_time, t);
    }
  }
}

TEST_P(EffectorConformance, DelaysLieInTheDeclaredWindow) {
  auto e = make_under_test<EndEffector>(GetParam());
  double nom = -1, lo = -1, hi = -1;
  e->delay_window(nom, lo, hi);
  ASSERT_TRUE(std::isfinite(nom) && std::isfinite(lo) && std::isfinite(hi));
  ThrowCandidate c;
  const ReleaseCommand cmd = e->release_command(0.8, c);
  EXPECT_EQ(cmd.expected_delay, nom);
  EXPECT_EQ(cmd.delay_min, lo);
  EXPECT_EQ(cmd.delay_max, hi);
  EXPECT_LE(cmd.delay_min, cmd.expected_delay);
  EXPECT_LE(cmd.expected_delay, cmd.delay_max);
  if (e->capabilities().delay_window) {
    EXPECT_LT(lo, hi) << "declares a delay window but it is empty";
  }
}

TEST_P(EffectorConformance, OutOfRangeRequestsAreRejected) {
  auto e = make_under_test<EndEffector>(GetParam());
  ThrowCandidate c;
  for (double t : {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity(), -1e-9, -3.0})
    EXPECT_THROW(e->release_command(t, c), Error) << "release time " << t;
}

TEST_P(EffectorConformance, UnknownParametersAreRejected) {
  throwkit::Setup& s = setup_for(GetParam(), false);
  auto p = PluginRegistry::instance().create<EndEffector>(GetParam().alias);
  YAML::Node params = GetParam().params ? YAML::Clone(GetParam().params) : YAML::Node(YAML::NodeType::Map);
  params["no_such_parameter_xyz"] = 1.0;
  EXPECT_THROW(p->configure(s.ctx, YamlReader(params, GetParam().file, "params")), Error);
}

TEST_P(EffectorConformance, StaticReleasePlanningOnlyWhenDeclared) {
  auto e = make_under_test<EndEffector>(GetParam());
  if (e->capabilities().static_release) GTEST_SKIP() << "declares static_release (effector_pneumatic_conformance.cpp)";
  throwkit::Setup& s = setup_for(GetParam(), false);
  ThrowQuery q;
  q.box.center = Eigen::Vector3d(1.0, 0.0, -0.2);
  q.current = JointState::zeros(s.robot.total_dof());
  q.current.q = 0.5 * (s.robot.limits.q_min + s.robot.limits.q_max);
  EXPECT_THROW(e->plan_static_release(s, q, PlannerOptions{}), Error)
      << "an effector without static_release must refuse static-release planning";
}

THROWKIT_CONFORMANCE_SUITE(EffectorConformance, "effector");

}  // namespace
}  // namespace throwkit::conformance
