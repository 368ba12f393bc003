// The verifier (core/src/verifier.cpp) on the real Panda model (robots/panda/panda.urdf +
// panda.limits.yaml, limits from [FD]): hand-built constant-jerk trajectories that break exactly one
// limit each must be reported with the right quantity, joint, time and value; the expected
// figures are closed forms of the hand-built segments (position/velocity extrema, segment
// boundaries), the rotation of joint 1 about the vertical base axis (tool speed = |qd| times the
// tool's distance from that axis), or a fine independent torque scan (RNEA at 1e-5 s steps).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "throwkit/robot_model.hpp"
#include "throwkit/trajectory.hpp"
#include "throwkit/verifier.hpp"
#include "verify_every_sample.hpp"

using namespace throwkit;

namespace {

const RobotModel& panda() {
  static const RobotModel m = load_robot_model(THROWKIT_SOURCE_DIR "/robots/panda/panda.urdf",
                                               THROWKIT_SOURCE_DIR "/robots/panda/panda.limits.yaml");
  return m;
}

// Panda "ready" pose, well inside the position limits.
const double kReady[7] = {0, -0.785, 0, -2.356, 0, 1.571, 0.785};

struct Piece {
  double j, dt;
};

/// A trajectory: DoF i starts at `start[i]` = (p, v, a) and follows `pieces[i]`; every DoF is
/// padded with a zero-jerk segment to the common end time (only used for DoFs that end at rest or
/// at constant velocity).
Trajectory build(const std::vector<std::array<double, 3>>& start, const std::vector<std::vector<Piece>>& pieces) {
  const int n = static_cast<int>(start.size());
  Trajectory t(n);
  t.resize(n);
  double T = 0;
  for (int i = 0; i < n; ++i) {
    double d = 0;
    for (const Piece& p : pieces[i]) d += p.dt;
    T = std::max(T, d);
  }
  for (int i = 0; i < n; ++i) {
    double p = start[i][0], v = start[i][1], a = start[i][2], t0 = 0;
    std::vector<Piece> ps = pieces[i];
    double d = 0;
    for (const Piece& q : ps) d += q.dt;
    if (T - d > 0) ps.push_back({0, T - d});
    for (const Piece& q : ps) {
      t.append(i, JerkSegment{t0, q.dt, p, v, a, q.j});
      p += q.dt * (v + q.dt * (0.5 * a + q.dt * q.j / 6));
      v += q.dt * (a + 0.5 * q.j * q.dt);
      a += q.j * q.dt;
      t0 += q.dt;
    }
  }
  t.set_times(T, T);
  return t;
}

/// All joints at rest in `q` except those given pieces.
struct Builder {
  std::vector<std::array<double, 3>> start;
  std::vector<std::vector<Piece>> pieces;
  explicit Builder(const double* q, double hold) {
    for (int i = 0; i < 7; ++i) {
      start.push_back({q[i], 0, 0});
      pieces.push_back({{0, hold}});
    }
  }
  Builder& joint(int i, std::array<double, 3> s, std::vector<Piece> p) {
    start[i] = s;
    pieces[i] = std::move(p);
    return *this;
  }
  Trajectory make() const { return build(start, pieces); }
};

using Uniform = std::uniform_real_distribution<double>;

/// A seeded random motion from the ready pose: every joint starts at rest with a random
/// acceleration A and follows `pieces` constant-jerk pieces (jerk J, duration D), then holds.
Trajectory random_motion(std::mt19937& rng, double hold, int pieces, Uniform& J, Uniform& A, Uniform& D) {
  Builder b(kReady, hold);
  for (int i = 0; i < 7; ++i) {
    std::vector<Piece> ps;
    for (int k = 0; k < pieces; ++k) ps.push_back({J(rng), D(rng)});
    b.joint(i, {kReady[i], 0, A(rng)}, ps);
  }
  return b.make();
}

}  // namespace

TEST(VerifierPanda, ValidTrajectoryPasses) {
  const RobotModel& m = panda();
  const KinematicLimits lim = kinematic_limits(m);
  ASSERT_EQ(lim.dofs(), 7);
  // Rest-to-rest moves of three joints at 80 % of their jerk limit, accelerations below A,
  // cruising at 0.6 of V: inside every limit.
  Builder b(kReady, 1.0);
  for (int i : {0, 3, 5}) {
    const double J = 0.8 * lim.qddd_max[i];
    const double tj = 0.7 * lim.qdd_max[i] / J;  // peak a = 0.7 A
    const double tc = (0.6 * lim.qd_max[i] - J * tj * tj) / (J * tj);  // plateau to 0.6 V
    ASSERT_GT(tc, 0);
    const double cruise = 0.1;
    b.joint(i, {kReady[i], 0, 0},
            {{J, tj}, {0, tc}, {-J, tj}, {0, cruise}, {-J, tj}, {0, tc}, {J, tj}});
  }
  const Trajectory t = b.make();
  EXPECT_FALSE(verify_kinematics(t, lim).has_value());
  const auto v = verify(t, m);
  EXPECT_FALSE(v.has_value()) << v->message();
}

TEST(VerifierPanda, PositionExtremumInsideSegment) {
  const RobotModel& m = panda();
  const KinematicLimits lim = kinematic_limits(m);
  // Joint 6: starts 0.01 below q_max moving up at 0.4 rad/s, decelerating at 4 rad/s^2: the peak
  // p0 + v0^2 / (2 |a|) = q_max + 0.01 is at t = 0.1 s; both segment ends are inside the limits.
  const int i = 6;
  const double p0 = lim.q_max[i] - 0.01, v0 = 0.4, a0 = -4;
  Builder b(kReady, 0.2);
  b.start[i] = {p0, v0, a0};
  const auto v = verify(b.make(), m);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->quantity, Quantity::position);
  EXPECT_EQ(v->dof, i);
  EXPECT_NEAR(v->time, v0 / -a0, 1e-12);
  EXPECT_NEAR(v->value, p0 + v0 * v0 / (2 * -a0), 1e-12);
  EXPECT_DOUBLE_EQ(v->limit, lim.q_max[i]);
}

TEST(VerifierPanda, VelocityPeakBetweenDenseSamples) {
  const RobotModel& m = panda();
  const KinematicLimits lim = kinematic_limits(m);
  // Joint 0, one segment of 3 ms with jerk -0.9 J: v(t) = Vp - j/2 (t - t*)^2 peaks at
  // t* = 1.5 ms at Vp = V + 5e-4, half-way between the 1 ms dense samples, where v is below V.
  const int i = 0;
  const double V = lim.qd_max[i], j = 0.9 * lim.qddd_max[i], ts = 1.5e-3, Vp = V + 5e-4;
  const double a0 = j * ts, v0 = Vp - 0.5 * j * ts * ts;
  ASSERT_LT(a0, lim.qdd_max[i]);
  Builder b(kReady, 3e-3);
  b.joint(i, {0.0, v0, a0}, {{-j, 3e-3}});
  const Trajectory t = b.make();
  VerifyOptions opt;
  opt.dt = 1e-3;
  for (double s = 0; s <= 3e-3 + 1e-15; s += opt.dt) {
    Eigen::VectorXd q(7), qd(7), qdd(7);
    t.sample(s, q, qd, qdd);
    ASSERT_LT(std::abs(qd[i]), V) << "the dense samples must not see the peak (t = " << s << ")";
  }
  const auto v = verify(t, m, opt);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->quantity, Quantity::velocity);
  EXPECT_EQ(v->dof, i);
  EXPECT_NEAR(v->time, ts, 1e-12);
  EXPECT_NEAR(v->value, Vp, 1e-12);
  EXPECT_DOUBLE_EQ(v->limit, V);
  // Messages number joints from 1 (the URDF's panda_joint1 is index 0) and name them.
  EXPECT_EQ(v->message().rfind("velocity of joint 1 at t = ", 0), 0u) << v->message();
  EXPECT_EQ(v->message(m).rfind("velocity of joint 1 (" + m.joint_names[0] + ") at t = ", 0), 0u)
      << v->message(m);
}

TEST(VerifierPanda, AccelerationPeakAtSegmentBoundary) {
  const RobotModel& m = panda();
  const KinematicLimits lim = kinematic_limits(m);
  // Joint 2: +0.8 J then -0.8 J for d each; the acceleration peaks at A + 0.3 at t = d.
  const int i = 2;
  const double A = lim.qdd_max[i], j = 0.8 * lim.qddd_max[i], d = (A + 0.3) / j;
  Builder b(kReady, 0.05);
  b.joint(i, {kReady[i], 0, 0}, {{j, d}, {-j, d}});
  const auto v = verify(b.make(), m);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->quantity, Quantity::acceleration);
  EXPECT_EQ(v->dof, i);
  EXPECT_NEAR(v->time, d, 1e-12);
  EXPECT_NEAR(v->value, A + 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(v->limit, A);
}

TEST(VerifierPanda, JerkSegment) {
  const RobotModel& m = panda();
  const KinematicLimits lim = kinematic_limits(m);
  // Joint 4 holds still for 10 ms, then 1 ms at +1.2 J (a reaches 9 < A) and 1 ms at -1.2 J.
  const int i = 4;
  const double J = lim.qddd_max[i];
  ASSERT_LT(1.2 * J * 1e-3, lim.qdd_max[i]);
  Builder b(kReady, 0.05);
  b.joint(i, {kReady[i], 0, 0}, {{0, 0.01}, {1.2 * J, 1e-3}, {-1.2 * J, 1e-3}});
  const auto v = verify(b.make(), m);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->quantity, Quantity::jerk);
  EXPECT_EQ(v->dof, i);
  EXPECT_NEAR(v->time, 0.01, 1e-12);
  EXPECT_DOUBLE_EQ(v->value, 1.2 * J);
  EXPECT_DOUBLE_EQ(v->limit, J);
}

TEST(VerifierPanda, TorqueFirstCrossing) {
  const RobotModel& m = panda();
  // Joint 1 (shoulder) tilts forward at a constant 0.8 rad/s from the ready pose with a 12 kg
  // payload: the gravity torque grows until some joint exceeds its torque limit. Reference: the
  // first crossing on a 1e-5 s scan of the RNEA torques; the verifier (1 ms dense samples) must
  // report that joint within one sample after it.
  const int i = 1;
  const double w = 0.8, T = 2.2;
  ASSERT_LT(kReady[i] + w * T, m.limits.q_max[i]);
  Builder b(kReady, T);
  b.joint(i, {kReady[i], w, 0}, {{0, T}});
  const Trajectory t = b.make();
  VerifyOptions opt;
  opt.payload_mass = 12;
  opt.check_cartesian = false;
  RobotWorkspace ws(m);
  Eigen::VectorXd q(7), qd(7), qdd(7), tau(7);
  double t_ref = -1;
  int j_ref = -1;
  for (int k = 0; k * 1e-5 <= T && t_ref < 0; ++k) {
    t.sample(k * 1e-5, q, qd, qdd);
    inverse_dynamics(m, ws, q, qd, qdd, tau, opt.payload_mass);
    for (int j = 0; j < 7 && t_ref < 0; ++j)
      if (std::abs(tau[j]) > m.limits.tau_max[j] + opt.torque_tolerance) {
        t_ref = k * 1e-5;
        j_ref = j;
      }
  }
  ASSERT_GT(t_ref, 0.05) << "the scenario must start within the torque limits and cross later";
  const auto v = verify(t, m, opt);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->quantity, Quantity::torque);
  EXPECT_EQ(v->dof, j_ref);
  EXPECT_GE(v->time, t_ref - 1e-5);
  EXPECT_LE(v->time, t_ref + opt.dt + 1e-9);
  EXPECT_GT(std::abs(v->value), v->limit);
  EXPECT_DOUBLE_EQ(v->limit, m.limits.tau_max[j_ref]);
}

TEST(VerifierPanda, CartesianSpeedFirstCrossing) {
  const RobotModel& m = panda();
  const KinematicLimits lim = kinematic_limits(m);
  // Arm stretched forward; joint 1 accelerates about the vertical base axis at a0 from rest, so
  // the tool speed is qd1(t) * r with r the tool's distance from that axis (from FK). It crosses
  // the Cartesian limit at t_c = vmax / (r a0), before joint 1 reaches its own velocity limit.
  const double q[7] = {0, 1.3, 0, -0.15, 0, 1.6, 0};
  RobotWorkspace ws(m);
  Eigen::VectorXd qv = Eigen::Map<const Eigen::VectorXd>(q, 7);
  const Eigen::Isometry3d& tool = forward_kinematics(m, ws, qv);
  const double r = tool.translation().head<2>().norm();
  const double vmax = m.cartesian.max_speed;
  ASSERT_GT(vmax, 0);
  ASSERT_GT(r * lim.qd_max[0], vmax * 1.02) << "tool too close to the axis (r = " << r << ")";
  const double a0 = 3.0, tc = vmax / (r * a0);
  const double T = std::min(1.03 * tc, 0.99 * lim.qd_max[0] / a0);
  ASSERT_GT(T, tc + 0.01);
  Builder b(q, T);
  b.joint(0, {0, 0, a0}, {{0, T}});
  const Trajectory t = b.make();
  VerifyOptions opt;
  opt.dt = 1e-3;
  const auto v = verify(t, m, opt);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->quantity, Quantity::cartesian_speed);
  EXPECT_EQ(v->dof, -1);
  EXPECT_GE(v->time, tc - 1e-9);
  EXPECT_LE(v->time, tc + opt.dt + 1e-9);
  EXPECT_NEAR(v->value, a0 * v->time * r, 1e-9);
  EXPECT_DOUBLE_EQ(v->limit, vmax);
}

// The Cartesian pre-test (no Jacobian where the chain-length bound is within the limit) and the
// span bounds against the every-sample reference (tests/reference/verifier), on random
// constant-jerk trajectories around the ready pose (fixed seed); some cross the Cartesian limit,
// some other limits, some none.
TEST(VerifierPanda, CartesianPrefilterSameOutcome) {
  const RobotModel& m = panda();
  std::mt19937 rng(42);
  Uniform J(-30.0, 30.0), A(-2.0, 2.0), D(0.05, 0.25);
  int cart = 0, none = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Trajectory t = random_motion(rng, 0.6, 3, J, A, D);
    VerifyOptions fast, plain;
    fast.payload_mass = plain.payload_mass = 0.06;
    const auto a = verify(t, m, fast), c = reference::verify_every_sample(t, m, plain);
    ASSERT_EQ(a.has_value(), c.has_value()) << "trial " << trial;
    if (!a) {
      ++none;
      continue;
    }
    EXPECT_EQ(a->quantity, c->quantity) << "trial " << trial;
    EXPECT_EQ(a->dof, c->dof) << "trial " << trial;
    EXPECT_EQ(a->time, c->time) << "trial " << trial;
    EXPECT_EQ(a->value, c->value) << "trial " << trial;
    cart += a->quantity == Quantity::cartesian_speed;
  }
  std::printf("cartesian_speed first: %d, no violation: %d of 300\n", cart, none);
  EXPECT_GT(cart, 0);
}

// First-found mode (the planner's: VerifyOptions::earliest = false, which probes the tool speed
// at a few grid samples before the full pass): the same verdict as the every-sample reference,
// and a Cartesian violation it reports is real: at a grid time k dt, the tool speed
// recomputed there from the sampled state and the Jacobian is the reported value, above the cap.
TEST(VerifierPanda, FirstFoundViolationsAreReal) {
  RobotModel m = panda();
  m.cartesian.max_speed = 0.8;  // m/s: these motions reach 0.5-1.2 m/s, so some break it
  std::mt19937 rng(43);
  int cart = 0, none = 0;
  RobotWorkspace ws(m);
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jac(6, 7);
  Eigen::VectorXd q(7), qd(7), qdd(7);
  const KinematicLimits lim = kinematic_limits(m);
  Uniform F(0.2, 0.95), U(0, 1);
  for (int trial = 0; trial < 300; ++trial) {
    // Within the kinematic limits (so the Cartesian speed is what can fail): every joint
    // accelerates from rest to a random fraction of its velocity limit (half its jerk limit,
    // 80 % of its acceleration limit at most), cruises briefly and brakes to rest.
    Builder b(kReady, 0.05 + 0.2 * U(rng));
    for (int i = 0; i < 7; ++i) {
      const double Jm = 0.5 * lim.qddd_max[i], v = F(rng) * lim.qd_max[i] * (U(rng) < 0.5 ? -1 : 1);
      const double t1 = std::min(0.8 * lim.qdd_max[i] / Jm, std::sqrt(std::abs(v) / Jm));
      const double t2 = std::abs(v) / (Jm * t1) - t1, j = v > 0 ? Jm : -Jm, cruise = 0.1 * U(rng);
      b.joint(i, {kReady[i], 0, 0}, {{j, t1}, {0, t2}, {-j, t1}, {0, cruise}, {-j, t1}, {0, t2}, {j, t1}});
    }
    const Trajectory t = b.make();
    ASSERT_FALSE(verify_kinematics(t, lim, VerifyOptions{}).has_value()) << "trial " << trial;
    VerifyOptions first, plain;
    first.payload_mass = plain.payload_mass = 0.06;
    first.earliest = false;
    const auto a = verify(t, m, first), c = reference::verify_every_sample(t, m, plain);
    ASSERT_EQ(a.has_value(), c.has_value()) << "trial " << trial;
    if (!a) {
      ++none;
      continue;
    }
    if (a->quantity != Quantity::cartesian_speed) continue;
    ++cart;
    const double k = std::round(a->time / first.dt);
    bool boundary = false;
    for (int i = 0; i < 7; ++i)
      for (const auto& sg : t.segments(i)) boundary |= sg.t0 == a->time;
    EXPECT_TRUE(a->time == k * first.dt || boundary || a->time == t.duration())
        << "trial " << trial << ": t = " << a->time << " is not a sample time";
    t.sample(a->time, q, qd, qdd);
    jacobian(m, ws, q, Jac);
    const double sp = (Jac.topRows<3>() * qd).norm();
    EXPECT_NEAR(sp, a->value, 1e-12) << "trial " << trial;
    EXPECT_GT(sp, m.cartesian.max_speed) << "trial " << trial;
  }
  std::printf("first found: cartesian_speed %d, no violation %d of 300\n", cart, none);
  EXPECT_GT(cart, 20);
  EXPECT_GT(none, 20);
}

// torque_enclosure against point RNEA: for seeded random boxes of (q, qd, qdd) around random
// configurations, every corner and 300 random points of the box give torques inside the
// enclosure; a box of zero width reproduces the point RNEA.
TEST(TorqueEnclosure, ContainsEveryPointOfRandomBoxes) {
  const RobotModel& m = panda();
  RobotWorkspace ws(m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  Eigen::VectorXd lo(7), hi(7), vlo(7), vhi(7), alo(7), ahi(7), tlo(7), thi(7), q(7), qd(7), qdd(7), tau(7);
  double rel_width = 0;
  for (int box = 0; box < 200; ++box) {
    const double wq = 0.3 * u(rng), wv = 1.0 * u(rng), wa = 5.0 * u(rng);
    for (int i = 0; i < 7; ++i) {
      const double c = m.limits.q_min[i] + (m.limits.q_max[i] - m.limits.q_min[i]) * u(rng);
      lo[i] = c - wq * u(rng), hi[i] = c + wq * u(rng);
      const double v = (2 * u(rng) - 1) * m.limits.qd_max[i];
      vlo[i] = v - wv * u(rng), vhi[i] = v + wv * u(rng);
      const double a = (2 * u(rng) - 1) * m.limits.qdd_max[i];
      alo[i] = a - wa * u(rng), ahi[i] = a + wa * u(rng);
    }
    ASSERT_TRUE(torque_enclosure(m, lo, hi, vlo, vhi, alo, ahi, tlo, thi, 0.06));
    for (int k = 0; k < 300 + 128; ++k) {
      for (int i = 0; i < 7; ++i) {
        if (k < 128) {  // corners (q, qd, qdd of each joint at one end, patterned)
          const int bit = (k >> (i % 7)) & 1;
          q[i] = bit ? hi[i] : lo[i], qd[i] = bit ? vlo[i] : vhi[i], qdd[i] = ((k + i) & 1) ? ahi[i] : alo[i];
        } else {
          q[i] = lo[i] + (hi[i] - lo[i]) * u(rng);
          qd[i] = vlo[i] + (vhi[i] - vlo[i]) * u(rng);
          qdd[i] = alo[i] + (ahi[i] - alo[i]) * u(rng);
        }
      }
      inverse_dynamics(m, ws, q, qd, qdd, tau, 0.06);
      for (int i = 0; i < 7; ++i)
        ASSERT_TRUE(tau[i] >= tlo[i] && tau[i] <= thi[i])
            << "box " << box << " point " << k << " joint " << i << ": tau " << tau[i] << " outside ["
            << tlo[i] << ", " << thi[i] << "]";
    }
    for (int i = 0; i < 7; ++i) rel_width += (thi[i] - tlo[i]) / m.limits.tau_max[i] / 1400;
  }
  std::printf("mean enclosure width: %.3f of the torque limit\n", rel_width);
  // zero width: the point value (to rounding)
  for (int i = 0; i < 7; ++i) q[i] = kReady[i], qd[i] = 0.3 * (i - 3), qdd[i] = 1.0 + i;
  ASSERT_TRUE(torque_enclosure(m, q, q, qd, qd, qdd, qdd, tlo, thi, 0.06));
  inverse_dynamics(m, ws, q, qd, qdd, tau, 0.06);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(tlo[i], tau[i], 1e-7) << "joint " << i;
    EXPECT_NEAR(thi[i], tau[i], 1e-7) << "joint " << i;
  }
  // what it cannot do, it says
  Eigen::VectorXd wide = hi;
  wide[2] = lo[2] + 1.5;
  EXPECT_FALSE(torque_enclosure(m, lo, wide, vlo, vhi, alo, ahi, tlo, thi, 0.06));
}

// Span clearing (interval bounds of torque and tool speed between segment boundaries) skips
// samples; it must not change what the verifier reports. Random constant-jerk motions with the
// torque limits scaled down (so that torque violations occur, first or after a Cartesian one),
// earliest and first-found modes, against the reference that evaluates every sample.
TEST(VerifierPanda, IntervalBoundsSameOutcome) {
  RobotModel m = panda();
  const Eigen::VectorXd tau_max = m.limits.tau_max;
  std::mt19937 rng(4242);
  Uniform J(-12.0, 12.0), A(-2.0, 2.0), D(0.05, 0.25), S(0.2, 0.4);
  int counts[3] = {0, 0, 0};  // torque first, other first, none
  for (int trial = 0; trial < 300; ++trial) {
    m.limits.tau_max = S(rng) * tau_max;  // per trial, so that some pass and some fail
    const Trajectory t = random_motion(rng, 0.8, 3, J, A, D);
    VerifyOptions fast, plain;
    fast.payload_mass = plain.payload_mass = 0.06;
    const auto a = verify(t, m, fast), c = reference::verify_every_sample(t, m, plain);
    ASSERT_EQ(a.has_value(), c.has_value()) << "trial " << trial;
    fast.earliest = false;
    EXPECT_EQ(verify(t, m, fast).has_value(), c.has_value()) << "trial " << trial << " (first found)";
    if (!a) {
      ++counts[2];
      continue;
    }
    EXPECT_EQ(a->quantity, c->quantity) << "trial " << trial;
    EXPECT_EQ(a->dof, c->dof) << "trial " << trial;
    EXPECT_EQ(a->time, c->time) << "trial " << trial;
    EXPECT_EQ(a->value, c->value) << "trial " << trial;
    ++counts[a->quantity == Quantity::torque ? 0 : 1];
  }
  std::printf("torque first: %d, other first: %d, no violation: %d of 300\n", counts[0], counts[1], counts[2]);
  EXPECT_GT(counts[0], 20);
  EXPECT_GT(counts[2], 20);
}

// Trajectory::sample_hinted (the verifier's sampler) against Trajectory::sample: the same values,
// bit for bit, for increasing times, a random order, and times outside [0, duration].
TEST(Trajectory, SampleHintedEqualsSample) {
  std::mt19937 rng(99);
  Uniform J(-30.0, 30.0), A(-2.0, 2.0), D(0.01, 0.3), U(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Trajectory t = random_motion(rng, 0.5, 1 + trial % 5, J, A, D);
    std::vector<double> times;
    for (double x = -0.01; x < t.duration() + 0.02; x += 7e-4) times.push_back(x);
    for (int k = 0; k < 300; ++k) times.push_back((1.2 * U(rng) - 0.1) * t.duration());
    std::vector<int> hint(7, 0);
    Eigen::VectorXd q(7), qd(7), qdd(7), q2(7), qd2(7), qdd2(7);
    for (double x : times) {
      t.sample(x, q, qd, qdd);
      t.sample_hinted(x, q2, qd2, qdd2, hint.data());
      for (int i = 0; i < 7; ++i) {
        ASSERT_EQ(q[i], q2[i]) << "trial " << trial << " t " << x << " dof " << i;
        ASSERT_EQ(qd[i], qd2[i]) << "trial " << trial << " t " << x << " dof " << i;
        ASSERT_EQ(qdd[i], qdd2[i]) << "trial " << trial << " t " << x << " dof " << i;
      }
    }
  }
}
