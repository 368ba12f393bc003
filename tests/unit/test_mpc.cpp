// trajectory/mpc (throwkit_mpc/mpc.hpp). Every returned trajectory is checked
// independently of the solver: by throwkit::verify (kinematics at the analytic extrema, torque
// and Cartesian speed densely), by our own dense torque sweep with inverse_dynamics every 0.5 ms
// and at every segment end, by the endpoint state, and by the height sweep. Requests are seeded
// random high-speed Panda throws (throwkit_mpc/throw_state_sampler.hpp); the cases where the jerk-limited
// trajectory violates a torque limit are found by searching that seeded stream.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "throwkit_mpc/mpc.hpp"
#include "throwkit_otg/otg_trajectory.hpp"
#include "throwkit_mpc/throw_state_sampler.hpp"
#include "throwkit/config.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/verifier.hpp"

using namespace throwkit;

namespace {

struct Panda {
  Config cfg = load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml");
  RobotModel robot = load_robot_model(cfg.robot_urdf, cfg.robot_limits, cfg.tool_link);
  ObjectModel object = load_object_model(cfg.object_file);
  KinematicLimits lim = kinematic_limits(robot);
  mpc::Problem prob() const {
    mpc::Problem p;
    p.robot = &robot;
    p.payload_mass = object.mass;
    p.min_height = cfg.env.mounting.height + cfg.env.mounting.clearance;
    return p;
  }
};
const Panda& panda() {
  static Panda p;
  return p;
}

std::string str(const TrajectoryRequest& r) {
  std::ostringstream o;
  o.precision(17);
  auto v = [&](const Eigen::VectorXd& x) {
    for (int i = 0; i < x.size(); ++i) o << (i ? "," : "") << x[i];
  };
  o << "start q [";
  v(r.start.q);
  o << "] target q [";
  v(r.target.q);
  o << "] qd [";
  v(r.target.qd);
  o << "]";
  return o.str();
}

/// Largest |tau_i| / tau_max_i over a 0.5 ms grid and every segment end (our own sweep).
double worst_torque_ratio(const Trajectory& t, const RobotModel& robot, double payload) {
  RobotWorkspace ws(robot);
  const int n = t.dofs();
  Eigen::VectorXd q(n), qd(n), qdd(n), tau(robot.dof());
  std::vector<double> times;
  for (double s = 0; s <= t.duration(); s += 5e-4) times.push_back(s);
  for (int i = 0; i < n; ++i)
    for (const auto& s : t.segments(i)) times.push_back(std::min(t.duration(), s.t0 + s.duration));
  double worst = 0;
  for (double s : times) {
    t.sample(s, q, qd, qdd);
    inverse_dynamics(robot, ws, q, qd, qdd, tau, payload);
    for (int i = 0; i < robot.dof(); ++i) worst = std::max(worst, std::abs(tau[i]) / robot.limits.tau_max[i]);
  }
  return worst;
}

/// Everything the MPC promises, judged without the solver.
void expect_valid(const Trajectory& t, const TrajectoryRequest& r, const Panda& p, const std::string& ctx,
                  bool braking = true) {
  VerifyOptions vo;
  vo.payload_mass = p.object.mass;
  auto v = verify(t, p.robot, vo);
  EXPECT_FALSE(v.has_value()) << ctx << ": " << v->message();
  EXPECT_LE(worst_torque_ratio(t, p.robot, p.object.mass), 1.0 + 1e-7) << ctx;
  EXPECT_EQ(mpc::check_height(t, p.robot, p.prob().min_height, 5e-4), "") << ctx;
  JointState at = t.state_at(t.target_time());
  EXPECT_LT((at.q - r.target.q).cwiseAbs().maxCoeff(), 1e-8) << ctx;
  EXPECT_LT((at.qd - r.target.qd).cwiseAbs().maxCoeff(), 1e-8) << ctx;
  EXPECT_LT((at.qdd - r.target.qdd).cwiseAbs().maxCoeff(), 1e-7) << ctx;
  if (!braking) return;
  JointState end = t.state_at(t.duration());
  EXPECT_LT(end.qd.cwiseAbs().maxCoeff(), 1e-9) << ctx << ": braking tail must end at rest";
}

/// The OTG violates `quantity` before the target (a violation only in its braking tail is fixed by
/// the MPC's scaled braking alone and does not need the optimiser).
bool otg_violates(const Trajectory& t, const Panda& p, Quantity quantity) {
  VerifyOptions vo;
  vo.payload_mass = p.object.mass;
  vo.t_end = t.target_time();
  auto v = verify(t, p.robot, vo);
  return v && v->quantity == quantity;
}

}  // namespace

// The MPC result is exactly N constant-jerk intervals of one duration up to the target.
TEST(Mpc, ResultIsTheTranscribedGrid) {
  const Panda& p = panda();
  mpc::ThrowStateSampler sampler{p.robot, p.object.mass, p.prob().min_height};
  std::mt19937_64 rng(11);
  mpc::Options opt;
  opt.always_optimize = true;
  opt.braking = false;
  for (int c = 0; c < 20; ++c) {
    TrajectoryRequest r = sampler.draw(rng);
    mpc::Stats st;
    auto res = mpc::generate(p.prob(), r, p.lim, opt, &st);
    if (!res.ok || st.returned_warm) continue;
    const auto& segs = res.trajectory.segments(0);
    ASSERT_EQ(static_cast<int>(segs.size()), opt.intervals) << str(r);
    for (int i = 0; i < res.trajectory.dofs(); ++i)
      for (const auto& s : res.trajectory.segments(i)) EXPECT_NEAR(s.duration, segs[0].duration, 1e-15);
    EXPECT_NEAR(res.trajectory.target_time(), opt.intervals * segs[0].duration, 1e-12);
    expect_valid(res.trajectory, r, p, str(r), false);
    return;
  }
  FAIL() << "no optimised MPC result in 20 seeded requests";
}

// Seeded search for throws whose jerk-limited trajectory violates a torque limit; the MPC must
// repair them (every repaired trajectory independently valid, and not shorter than the OTG, which
// is time-optimal under the kinematic limits alone - a sanity bound on the solver).
TEST(Mpc, RepairsTorqueViolationsOfTheJerkLimitedTrajectory) {
  const Panda& p = panda();
  mpc::ThrowStateSampler sampler{p.robot, p.object.mass, p.prob().min_height};
  sampler.speed_lo = 0.8;
  std::mt19937_64 rng(2024);
  int found = 0, repaired = 0;
  std::string failures;
  for (int c = 0; c < 400 && found < 4; ++c) {
    TrajectoryRequest r = sampler.draw(rng);
    auto o = otg::generate_jerk_limited(r, p.lim);
    if (!o.ok || !otg_violates(o.trajectory, p, Quantity::torque)) continue;
    ++found;
    EXPECT_GT(worst_torque_ratio(o.trajectory, p.robot, p.object.mass), 1.0) << "the oracle agrees";
    mpc::Stats st;
    auto res = mpc::generate(p.prob(), r, p.lim, {}, &st);
    EXPECT_FALSE(st.warm_valid);
    if (!res.ok) {
      failures += "\n  " + str(r) + ": " + res.reason;
      continue;
    }
    ++repaired;
    expect_valid(res.trajectory, r, p, str(r));
    EXPECT_GE(res.trajectory.target_time(), o.trajectory.target_time() * (1 - 1e-9)) << str(r);
    EXPECT_FALSE(res.reason.empty()) << "a repair carries a note";
  }
  ASSERT_GT(found, 0) << "no torque-violating jerk-limited throw in 400 seeded requests";
  EXPECT_GE(repaired, (found + 1) / 2) << "repaired " << repaired << " of " << found << failures;
  std::printf("torque-violating OTG throws found: %d, repaired by the MPC: %d%s\n", found, repaired,
              failures.c_str());
}

// When the jerk-limited trajectory is already valid, the MPC never returns anything longer.
TEST(Mpc, NeverLongerThanAValidWarmStart) {
  const Panda& p = panda();
  mpc::ThrowStateSampler sampler{p.robot, p.object.mass, p.prob().min_height};
  sampler.speed_lo = 0.2;
  sampler.speed_hi = 0.5;
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int c = 0; c < 40 && checked < 4; ++c) {
    TrajectoryRequest r = sampler.draw(rng);
    auto o = otg::generate_jerk_limited(r, p.lim);
    VerifyOptions vo;
    vo.payload_mass = p.object.mass;
    if (!o.ok || verify(o.trajectory, p.robot, vo) ||
        !mpc::check_height(o.trajectory, p.robot, p.prob().min_height, 1e-3).empty())
      continue;
    for (bool force : {false, true}) {
      mpc::Options opt;
      opt.always_optimize = force;
      mpc::Stats st;
      auto res = mpc::generate(p.prob(), r, p.lim, opt, &st);
      ASSERT_TRUE(res.ok) << str(r) << ": " << res.reason;
      EXPECT_EQ(res.status, TrajectoryStatus::ok);
      EXPECT_EQ(res.failing_dof, -1);
      EXPECT_TRUE(st.warm_valid);
      EXPECT_LE(res.trajectory.target_time(), o.trajectory.target_time() + 1e-12) << str(r);
      EXPECT_FALSE(res.reason.empty()) << "returning the warm start carries a note";
      expect_valid(res.trajectory, r, p, str(r));
      if (force && st.mpc_duration > 0) {
        EXPECT_GE(st.mpc_duration, o.trajectory.target_time() * (1 - 1e-9));
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 0);
}

// A raised mounting surface that the jerk-limited trajectory dips below: the MPC keeps the tool
// and the body origins above it (found by a seeded search; skipped if none is found).
TEST(Mpc, RepairsHeightViolations) {
  const Panda& p = panda();
  mpc::Problem prob = p.prob();
  prob.min_height = 0.25;
  mpc::ThrowStateSampler sampler{p.robot, p.object.mass, prob.min_height};
  sampler.speed_lo = 0.3;
  sampler.speed_hi = 0.6;
  std::mt19937_64 rng(77);
  for (int c = 0; c < 200; ++c) {
    TrajectoryRequest r = sampler.draw(rng);
    auto o = otg::generate_jerk_limited(r, p.lim);
    if (!o.ok || mpc::check_height(o.trajectory, p.robot, prob.min_height, 1e-3).empty()) continue;
    mpc::Stats st;
    auto res = mpc::generate(prob, r, p.lim, {}, &st);
    if (!res.ok) continue;  // not every such request is repairable; look for one that is
    EXPECT_EQ(mpc::check_height(res.trajectory, p.robot, prob.min_height, 5e-4), "") << str(r);
    VerifyOptions vo;
    vo.payload_mass = p.object.mass;
    auto v = verify(res.trajectory, p.robot, vo);
    EXPECT_FALSE(v.has_value()) << str(r) << ": " << v->message();
    return;
  }
  GTEST_SKIP() << "no repairable height-violating request in 200 seeded draws at min height 0.25 m";
}

// A target that no trajectory can reach within the torque limits (a 20 kg payload held at speed):
// the MPC says so instead of returning something.
TEST(Mpc, ReportsWhenItCannotRepair) {
  const Panda& p = panda();
  mpc::Problem prob = p.prob();
  prob.payload_mass = 20.0;
  TrajectoryRequest r;
  r.start = JointState::zeros(7);
  r.target = JointState::zeros(7);
  r.start.q << 0, -0.3, 0, -2.0, 0, 1.8, 0.8;
  r.target.q << 0.8, 0.6, 0, -1.0, 0, 1.8, 0.8;  // arm stretched out: static torque > 87 N m
  r.target.qd << 1.0, 0.5, 0, 0, 0, 0, 0;
  auto res = mpc::generate(prob, r, p.lim, {});
  EXPECT_FALSE(res.ok);
  EXPECT_NE(res.reason.find("could not repair"), std::string::npos) << res.reason;
  // typed (callers read these, not the text): the optimiser ends either at a torque violation
  // (dynamic_limits) or at a result that breaks another limit (solver_failed), and names it
  EXPECT_TRUE(res.status == TrajectoryStatus::dynamic_limits ||
              res.status == TrajectoryStatus::solver_failed)
      << to_string(res.status) << ": " << res.reason;
  EXPECT_NE(res.quantity, Quantity::none) << res.reason;
  EXPECT_GE(res.failing_dof, -1) << res.reason;
  EXPECT_LT(res.failing_dof, 7) << res.reason;
}
