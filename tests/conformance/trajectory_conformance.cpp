// TrajectoryGenerator conformance suite (every trajectory plugin; the interface-level checks --
// NaN start, target beyond the position limit, zero jerk limit, size mismatch, declared
// capabilities -- are in interface_conformance.cpp). On seeded throw-like requests in the spec's
// robot (start at rest or moving, target with a non-zero velocity, every DoF moving):
//   * the start and the target state are reached (1e-6);
//   * every limit the generator claims is respected, judged by the independent verifier
//     (positions, velocity, acceleration, jerk always; torque with the object as payload when
//     the generator declares torque_limits); a braking tail ends at rest;
//   * position, velocity and acceleration are continuous: each segment starts where the cubic of
//     the previous one ends (checked here, independently of the verifier), segments are
//     contiguous in time from 0 to duration();
//   * the output is deterministic (same request twice, and on a second instance: identical);
//   * results are typed: ok == (status == ok), failing_dof is -1 or a DoF index, an ok result
//     names no failing DoF or quantity; a target whose braking tail must leave the joint range
//     ends with position_limits naming that DoF (generators with a braking tail);
//   * invalid requests are rejected with an Error naming the offending DoF.
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "spec.hpp"
#include "throwkit/error.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/trajectory.hpp"
#include "throwkit/verifier.hpp"

namespace throwkit::conformance {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr int kRequests = 4;

std::string vec(const Eigen::VectorXd& v) {
  std::ostringstream o;
  o.precision(17);
  o << v.transpose();
  return o.str();
}

std::string describe(const TrajectoryRequest& r) {
  return "start q (" + vec(r.start.q) + ") qd (" + vec(r.start.qd) + ") qdd (" + vec(r.start.qdd) +
         ") target q (" + vec(r.target.q) + ") qd (" + vec(r.target.qd) + ")";
}

/// Seeded throw-like requests: positions in the middle half of each joint's range, target
/// velocities 10-30 % of the limit, the even requests start moving (qd up to 10 %, qdd up to 5 %
/// of the limits), the others at rest.
std::vector<TrajectoryRequest> requests(const KinematicLimits& lim) {
  std::mt19937_64 rng(5150);
  std::uniform_real_distribution<double> U(-1, 1), P(0.1, 0.3);
  const int n = lim.dofs();
  std::vector<TrajectoryRequest> out;
  for (int k = 0; k < kRequests; ++k) {
    TrajectoryRequest r;
    r.start = JointState::zeros(n);
    r.target = JointState::zeros(n);
    for (int i = 0; i < n; ++i) {
      const bool bounded = std::isfinite(lim.q_min[i]) && std::isfinite(lim.q_max[i]);
      const double mid = bounded ? 0.5 * (lim.q_min[i] + lim.q_max[i]) : 0.0;
      const double half = bounded ? 0.25 * (lim.q_max[i] - lim.q_min[i]) : 0.5;
      r.start.q[i] = mid + half * U(rng);
      r.target.q[i] = mid + half * U(rng);
      r.target.qd[i] = (U(rng) < 0 ? -1 : 1) * P(rng) * lim.qd_max[i];
      if (k % 2 == 0) {
        r.start.qd[i] = 0.1 * lim.qd_max[i] * U(rng);
        r.start.qdd[i] = 0.05 * lim.qdd_max[i] * U(rng);
      }
    }
    out.push_back(r);
  }
  return out;
}

struct GenRuns {
  std::vector<TrajectoryRequest> req;
  std::vector<TrajectoryResult> res;
  KinematicLimits lim;
  TrajectoryCapabilities caps;
};

/// The requests' results for a spec, generated once per run (the MPC generator is slow).
const GenRuns& run_for(const Spec& spec) {
  static std::map<std::string, GenRuns> cache;
  auto it = cache.find(spec.name);
  if (it != cache.end()) return it->second;
  GenRuns r;
  auto g = make_under_test<TrajectoryGenerator>(spec);
  throwkit::Setup& s = setup_for(spec, false);
  r.lim = kinematic_limits(s.robot);
  r.caps = g->capabilities();
  r.req = requests(r.lim);
  for (auto& q : r.req) {
    q.braking = r.caps.braking;
    r.res.push_back(g->generate(q, r.lim));
  }
  return cache.emplace(spec.name, std::move(r)).first->second;
}

double rel(double a, double b) { return std::abs(a - b) / (1 + std::abs(b)); }

}  // namespace

class TrajectoryConformance : public SpecTest {};

TEST_P(TrajectoryConformance, EndpointsReached) {
  const GenRuns& r = run_for(GetParam());
  for (int k = 0; k < kRequests; ++k) {
    SCOPED_TRACE("request " + std::to_string(k) + ": " + describe(r.req[k]));
    ASSERT_TRUE(r.res[k].ok) << r.res[k].reason;
    const Trajectory& t = r.res[k].trajectory;
    ASSERT_EQ(t.dofs(), r.lim.dofs());
    ASSERT_GT(t.target_time(), 0);
    ASSERT_GE(t.duration(), t.target_time());
    const JointState s0 = t.state_at(0), s1 = t.state_at(t.target_time());
    for (int i = 0; i < t.dofs(); ++i) {
      EXPECT_LT(rel(s0.q[i], r.req[k].start.q[i]), 1e-9) << "start position of DoF " << i;
      EXPECT_LT(rel(s0.qd[i], r.req[k].start.qd[i]), 1e-9) << "start velocity of DoF " << i;
      EXPECT_LT(rel(s0.qdd[i], r.req[k].start.qdd[i]), 1e-9) << "start acceleration of DoF " << i;
      EXPECT_LT(rel(s1.q[i], r.req[k].target.q[i]), 1e-6) << "target position of DoF " << i;
      EXPECT_LT(rel(s1.qd[i], r.req[k].target.qd[i]), 1e-6) << "target velocity of DoF " << i;
      EXPECT_LT(std::abs(s1.qdd[i] - r.req[k].target.qdd[i]), 1e-6 * (1 + r.lim.qdd_max[i]))
          << "target acceleration of DoF " << i;
    }
    if (r.caps.braking) {
      const JointState e = t.state_at(t.duration());
      for (int i = 0; i < t.dofs(); ++i) {
        EXPECT_LT(std::abs(e.qd[i]), 1e-6 * (1 + r.lim.qd_max[i])) << "braking tail: DoF " << i << " not at rest";
        EXPECT_LT(std::abs(e.qdd[i]), 1e-6 * (1 + r.lim.qdd_max[i])) << "braking tail: DoF " << i << " not at rest";
      }
    }
  }
}

TEST_P(TrajectoryConformance, LimitsRespectedByVerifier) {
  const GenRuns& r = run_for(GetParam());
  throwkit::Setup& s = setup_for(GetParam(), false);
  for (int k = 0; k < kRequests; ++k) {
    SCOPED_TRACE("request " + std::to_string(k) + ": " + describe(r.req[k]));
    ASSERT_TRUE(r.res[k].ok) << r.res[k].reason;
    const Trajectory& t = r.res[k].trajectory;
    VerifyOptions opt;
    auto v = verify_kinematics(t, r.lim, opt);
    EXPECT_FALSE(v.has_value()) << v->message();
    if (r.caps.torque_limits) {
      opt.check_cartesian = false;  // no capability declares the Cartesian limit
      opt.payload_mass = s.object.mass;
      auto vt = verify(t, s.robot, opt);
      EXPECT_FALSE(vt.has_value()) << vt->message();
    }
  }
}

TEST_P(TrajectoryConformance, ContinuousPositionVelocityAcceleration) {
  const GenRuns& r = run_for(GetParam());
  for (int k = 0; k < kRequests; ++k) {
    SCOPED_TRACE("request " + std::to_string(k));
    ASSERT_TRUE(r.res[k].ok) << r.res[k].reason;
    const Trajectory& t = r.res[k].trajectory;
    for (int i = 0; i < t.dofs(); ++i) {
      const auto& segs = t.segments(i);
      ASSERT_FALSE(segs.empty()) << "DoF " << i;
      EXPECT_NEAR(segs.front().t0, 0, 1e-12) << "DoF " << i;
      for (size_t m = 0; m < segs.size(); ++m) {
        const JerkSegment& a = segs[m];
        EXPECT_GE(a.duration, 0) << "DoF " << i << " segment " << m;
        EXPECT_TRUE(std::isfinite(a.p0) && std::isfinite(a.v0) && std::isfinite(a.a0) && std::isfinite(a.j));
        if (m + 1 == segs.size()) {
          EXPECT_NEAR(a.t0 + a.duration, t.duration(), 1e-9 * (1 + t.duration())) << "DoF " << i;
          continue;
        }
        const JerkSegment& b = segs[m + 1];
        const double d = a.duration;
        const double p = a.p0 + d * (a.v0 + d * (0.5 * a.a0 + d * a.j / 6));
        const double v = a.v0 + d * (a.a0 + 0.5 * a.j * d);
        const double acc = a.a0 + a.j * d;
        EXPECT_NEAR(b.t0, a.t0 + d, 1e-9 * (1 + b.t0)) << "DoF " << i << " segment " << m;
        EXPECT_LT(rel(b.p0, p), 1e-9) << "position jump, DoF " << i << " at t = " << b.t0;
        EXPECT_LT(std::abs(b.v0 - v), 1e-9 * (1 + r.lim.qd_max[i])) << "velocity jump, DoF " << i << " at t = " << b.t0;
        EXPECT_LT(std::abs(b.a0 - acc), 1e-9 * (1 + r.lim.qdd_max[i])) << "acceleration jump, DoF " << i << " at t = " << b.t0;
      }
    }
  }
}

TEST_P(TrajectoryConformance, Deterministic) {
  const GenRuns& r = run_for(GetParam());
  auto g2 = make_under_test<TrajectoryGenerator>(GetParam());
  const int k = 0;  // one request (the MPC generator takes a while)
  ASSERT_TRUE(r.res[k].ok) << r.res[k].reason;
  for (int rep = 0; rep < 2; ++rep) {
    const TrajectoryResult again = g2->generate(r.req[k], r.lim);
    ASSERT_TRUE(again.ok) << again.reason;
    const Trajectory &a = r.res[k].trajectory, &b = again.trajectory;
    ASSERT_EQ(a.dofs(), b.dofs());
    EXPECT_EQ(a.target_time(), b.target_time());
    EXPECT_EQ(a.duration(), b.duration());
    for (int i = 0; i < a.dofs(); ++i) {
      ASSERT_EQ(a.segments(i).size(), b.segments(i).size()) << "DoF " << i;
      for (size_t m = 0; m < a.segments(i).size(); ++m) {
        const JerkSegment &x = a.segments(i)[m], &y = b.segments(i)[m];
        EXPECT_TRUE(x.t0 == y.t0 && x.duration == y.duration && x.p0 == y.p0 && x.v0 == y.v0 &&
                    x.a0 == y.a0 && x.j == y.j)
            << "DoF " << i << " segment " << m << " differs (repetition " << rep << ")";
      }
    }
  }
}

namespace {
/// The typed-result contract every result must meet, whatever its outcome.
void expect_typed(const TrajectoryResult& res, int dofs) {
  EXPECT_EQ(res.ok, res.status == TrajectoryStatus::ok)
      << "ok " << res.ok << " but status " << to_string(res.status) << ": " << res.reason;
  EXPECT_GE(res.failing_dof, -1) << res.reason;
  EXPECT_LT(res.failing_dof, dofs) << res.reason;
  if (res.ok) {
    EXPECT_EQ(res.failing_dof, -1) << "an ok result names a failing DoF";
    EXPECT_EQ(res.quantity, Quantity::none) << "an ok result names a quantity: " << to_string(res.quantity);
  }
}
}  // namespace

TEST_P(TrajectoryConformance, ResultsAreTyped) {
  const GenRuns& r = run_for(GetParam());
  for (int k = 0; k < kRequests; ++k) {
    SCOPED_TRACE("request " + std::to_string(k) + ": " + describe(r.req[k]));
    expect_typed(r.res[k], r.lim.dofs());
  }
}

// Start at rest; target at rest except DoF i, just below its upper position limit and moving
// outward at 30 % of its velocity limit: the braking distance exceeds the room left, so no
// trajectory with a braking tail stays within the joint range.
TEST_P(TrajectoryConformance, BrakingBeyondTheRangeIsPositionLimits) {
  const GenRuns& r = run_for(GetParam());
  if (!r.caps.braking) GTEST_SKIP() << "no braking tail declared";
  auto g = make_under_test<TrajectoryGenerator>(GetParam());
  const int n = r.lim.dofs();
  const int i = n > 4 ? 4 : n - 1;
  ASSERT_TRUE(std::isfinite(r.lim.q_max[i])) << "DoF " << i << " needs a position limit";
  TrajectoryRequest q = r.req[1];
  q.start.qd.setZero();
  q.start.qdd.setZero();
  q.target.qd.setZero();
  q.target.qdd.setZero();
  q.target.q[i] = r.lim.q_max[i] - 0.005;
  q.target.qd[i] = 0.3 * r.lim.qd_max[i];
  q.braking = true;
  SCOPED_TRACE(describe(q));
  const double v = q.target.qd[i];
  ASSERT_GT(v * v / (2 * r.lim.qdd_max[i]), 0.005) << "the request must leave too little room to brake";
  const TrajectoryResult res = g->generate(q, r.lim);
  expect_typed(res, n);
  EXPECT_FALSE(res.ok);
  EXPECT_EQ(res.status, TrajectoryStatus::position_limits) << to_string(res.status) << ": " << res.reason;
  EXPECT_EQ(res.failing_dof, i) << res.reason;
  EXPECT_EQ(res.quantity, Quantity::position) << to_string(res.quantity) << ": " << res.reason;
  EXPECT_FALSE(res.reason.empty());
}

TEST_P(TrajectoryConformance, InvalidRequestsNameTheDof) {
  auto g = make_under_test<TrajectoryGenerator>(GetParam());
  const GenRuns& r = run_for(GetParam());
  const int n = r.lim.dofs();
  const int i = n > 4 ? 4 : n - 1;
  const std::string dof = "DoF " + std::to_string(i);
  auto expect_error = [&](const TrajectoryRequest& q, const KinematicLimits& l, const char* what) {
    try {
      (void)g->generate(q, l);
      ADD_FAILURE() << what << ": accepted";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(dof), std::string::npos) << what << ": " << e.what();
    }
  };
  TrajectoryRequest q = r.req[1];
  q.target.qd[i] = kNaN;
  expect_error(q, r.lim, "NaN target velocity");
  q = r.req[1];
  q.target.qd[i] = 1.5 * r.lim.qd_max[i];
  expect_error(q, r.lim, "target velocity beyond the limit");
  q = r.req[1];
  q.start.qdd[i] = -1.5 * r.lim.qdd_max[i];
  expect_error(q, r.lim, "start acceleration beyond the limit");
  q = r.req[1];
  q.start.q[i] = r.lim.q_min[i] - 0.1;
  expect_error(q, r.lim, "start below the position limit");
  KinematicLimits l = r.lim;
  l.qd_max[i] = 0;
  expect_error(r.req[1], l, "zero velocity limit");
  l = r.lim;
  l.qdd_max[i] = -1;
  expect_error(r.req[1], l, "negative acceleration limit");
  l = r.lim;
  l.qddd_max[i] = std::numeric_limits<double>::infinity();
  expect_error(r.req[1], l, "infinite jerk limit");
}

THROWKIT_CONFORMANCE_SUITE(TrajectoryConformance, "trajectory");

}  // namespace throwkit::conformance
