// The matcher's precomputed table (prepare_match, match) against the per-query reference form
// (reference::match_direct, tests/reference/matcher), which does forward kinematics, the gripper
// rule, the Jacobian and the zonotope support at the joint-1-rotated configuration for every
// visited entry. Same candidates in the same order, and
// every candidate independently closed: J_v(q) q_dot = v with FK recomputed here, |q_dot| within
// limits, and the release flown forward by this file's own gravity model reaching the box height
// at the box centre's distance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "reference/matcher/matcher_reference.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit_apps/experiment_range.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/matcher.hpp"

namespace {
using namespace throwkit;
using namespace throwkit::hedgehog;

// Vacuum flight, closed form; time_to_height is the FlightModel default (bracket + bisection).
class TestGravity : public FlightModel {
 public:
  void configure(const PluginContext&, const YamlReader&) override {}
  FlightCapabilities capabilities() const override { return {true, true, false, true}; }

 private:
  Eigen::Vector3d do_acceleration(const ObjectState&) const override { return {0, 0, -9.81}; }
  ObjectState do_propagate(const ObjectState& s, double t) const override {
    ObjectState o;
    o.p = s.p + s.v * t;
    o.p.z() -= 0.5 * 9.81 * t * t;
    o.v = s.v;
    o.v.z() -= 9.81 * t;
    return o;
  }
};

const RobotModel& panda() {
  static RobotModel m = load_robot_model(THROWKIT_SOURCE_DIR "/robots/panda/panda.urdf",
                                         THROWKIT_SOURCE_DIR "/robots/panda/panda.limits.yaml");
  return m;
}

TEST(HedgehogMatch, TableEqualsPerQueryForm) {
  const RobotModel& m = panda();
  HedgehogParams P;
  P.samples = 20000;
  P.threads = 2;
  auto hh = Hedgehog::build(m, P);
  TestGravity flight;
  MatcherParams mp;
  mp.max_candidates = 40;
  auto table = prepare_match(*hh, m, mp);
  RobotWorkspace ws(m);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.dof());
  int total = 0;
  // Fixed grid over the D4.5 experiment range (its bounds and the middle distance, any direction).
  const experiments::ExperimentRange R;
  for (double r : {R.distance_min, 0.9, R.distance_max})
    for (double z : {R.height_min, R.height_max})
      for (double az : {-2.5, -0.7, 0.4, 1.9}) {
        ThrowQuery q;
        q.box.center = Eigen::Vector3d(r * std::cos(az), r * std::sin(az), z);
        q.current = JointState::zeros(m.total_dof());
        q.current.q.head(m.dof()) = 0.5 * (m.limits.q_min + m.limits.q_max);
        SCOPED_TRACE("target r=" + std::to_string(r) + " z=" + std::to_string(z) +
                     " az=" + std::to_string(az));
        ProposalResult a = match(*hh, *table, m, flight, nullptr, mp, q, "t");
        ProposalResult b = reference::match_direct(*hh, m, flight, nullptr, mp, q, "t");
        ASSERT_EQ(a.candidates.size(), b.candidates.size()) << a.reason << " | " << b.reason;
        EXPECT_EQ(a.reason.empty(), b.reason.empty());  // tallies may be attributed in another order
        for (size_t i = 0; i < a.candidates.size(); ++i) {
          const ThrowCandidate &ca = a.candidates[i], &cb = b.candidates[i];
          EXPECT_LT((ca.q - cb.q).cwiseAbs().maxCoeff(), 1e-9) << "candidate " << i;
          EXPECT_LT((ca.release_velocity - cb.release_velocity).norm(), 1e-6) << "candidate " << i;
          EXPECT_LT((ca.release_position - cb.release_position).norm(), 1e-9) << "candidate " << i;
          EXPECT_NEAR(ca.speed_margin, cb.speed_margin, 1e-6) << "candidate " << i;
          // independent closure of the table form's candidate
          jacobian(m, ws, ca.q.head(m.dof()), J);
          EXPECT_LT((ws.tool.translation() - ca.release_position).norm(), 1e-9);
          EXPECT_LT((J.topRows<3>() * ca.qd.head(m.dof()) - ca.release_velocity).norm(), 1e-6);
          for (int k = 0; k < m.dof(); ++k)
            EXPECT_LE(std::abs(ca.qd[k]), m.limits.qd_max[k] * (1 + 1e-9));
          const ObjectState s{ca.release_position, ca.release_velocity};
          const double t = flight.time_to_height(s, z, 10.0);
          ASSERT_GT(t, 0);
          const Eigen::Vector3d land = flight.propagate(s, t).p;
          const Eigen::Vector2d e = (q.box.center.head<2>() - ca.release_position.head<2>()).normalized();
          const double along = (land.head<2>() - ca.release_position.head<2>()).dot(e);
          EXPECT_NEAR(along, (q.box.center.head<2>() - ca.release_position.head<2>()).norm(), 1e-4);
        }
        total += static_cast<int>(a.candidates.size());
      }
  std::printf("candidates compared: %d\n", total);
  EXPECT_GT(total, 0);
}

}  // namespace
