// Tests of the jerk-limited OTG (throwkit_otg/otg.hpp, throwkit_otg/otg_trajectory.hpp).
//
// Random soak: the default run checks 2e4 seeded 7-DoF inputs; the full 1e6 run is
//   THROWKIT_OTG_COUNT=1000000 build/tests/test_otg --gtest_filter='OtgRandom.*'
// (or configure with -DTHROWKIT_SOAK_TESTS=ON and run `ctest -L soak`). Starts outside the
// limits (recovery): 2e4 by default, the 1e6 run is
//   THROWKIT_OTG_RECOVERY_COUNT=1000000 build/tests/test_otg --gtest_filter='OtgRecovery.Random*'
#include <glpk.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <random>

#include "throwkit_otg/otg.hpp"
#include "throwkit_otg/otg_trajectory.hpp"
#include "throwkit/verifier.hpp"

using namespace throwkit;
using namespace throwkit::otg;

namespace {

double min_time_of(State s, State g, Limits l) {
  MinTimeResult r;
  EXPECT_TRUE(min_time(s, g, l, r));
  return r.t_min();
}

/// A random state within limits whose braking (forward for a start, backward for a target)
/// stays within the velocity limit; other states cannot be kept within the limits at all.
State random_state(std::mt19937_64& rng, const Limits& l, bool target, double pos_range) {
  std::uniform_real_distribution<double> U(-1, 1);
  for (;;) {
    State x{pos_range * U(rng), l.v * U(rng), l.a * U(rng)};
    const double vb = x.v + (target ? -1 : 1) * x.a * std::abs(x.a) / (2 * l.j);
    if (std::abs(vb) <= l.v) return x;
  }
}

Limits random_limits(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> U(-1, 1);
  return {std::exp(2 * U(rng)), std::exp(2 * U(rng)), std::exp(2 * U(rng))};
}

// ---- independent oracle: discretised feasibility LP (GLPK) -------------------------------
// N piecewise-constant jerk intervals of length h = T/N; exact integration of the constant-jerk
// steps (linear in the jerks); |j| <= J, |a_k| <= A, |v_k| <= V at every grid point; terminal
// (p, v, a) equalities. Feasible <=> some piecewise-constant-jerk trajectory on that grid exists.
bool lp_feasible(const State& s, const State& g, const Limits& l, double T, int N) {
  const double h = T / N;
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_cols(lp, N);
  for (int k = 1; k <= N; ++k) glp_set_col_bnds(lp, k, GLP_DB, -l.j, l.j);
  // state after step m is affine in the jerks: a_m = a0 + h sum u, etc.
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0};
  int row = 0;
  auto add_row = [&](const std::vector<double>& coef, double c0, int type, double lo, double hi) {
    ++row;
    glp_add_rows(lp, 1);
    glp_set_row_bnds(lp, row, type, lo - c0, hi - c0);
    for (int k = 0; k < N; ++k)
      if (coef[k] != 0) {
        ia.push_back(row);
        ja.push_back(k + 1);
        ar.push_back(coef[k]);
      }
  };
  std::vector<double> ca(N, 0), cv(N, 0), cp(N, 0);
  double a0 = s.a, v0 = s.v, p0 = s.p;
  for (int m = 0; m < N; ++m) {
    // step m with jerk u_m: p += v h + a h^2/2 + u h^3/6; v += a h + u h^2/2; a += u h
    for (int k = 0; k < N; ++k) {
      cp[k] += cv[k] * h + ca[k] * h * h / 2;
      cv[k] += ca[k] * h;
    }
    p0 += v0 * h + a0 * h * h / 2;
    v0 += a0 * h;
    cp[m] += h * h * h / 6;
    cv[m] += h * h / 2;
    ca[m] += h;
    if (m < N - 1) {
      add_row(ca, a0, GLP_DB, -l.a, l.a);
      add_row(cv, v0, GLP_DB, -l.v, l.v);
    }
  }
  add_row(ca, a0, GLP_FX, g.a, g.a);
  add_row(cv, v0, GLP_FX, g.v, g.v);
  add_row(cp, p0, GLP_FX, g.p, g.p);
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &parm);
  const bool ok = glp_get_status(lp) == GLP_OPT || glp_get_status(lp) == GLP_FEAS;
  glp_delete_prob(lp);
  return ok;
}

/// The synchronised profiles as a trajectory (each DoF's segments as the OTG made them: the last
/// ends within the builder's tolerance of o.duration).
Trajectory to_trajectory(const Otg::Output& o) {
  TrajectoryBuilder t(o.dofs);
  for (int i = 0; i < o.dofs; ++i) append_profile(t, i, o.profiles[i], 0);
  t.set_times(o.duration, o.duration);
  return t.build();
}

}  // namespace

// Golden durations, derived by hand:
//  * rest-to-rest over d = 1 with V = A = J = 1: no limit is reached by the pure-jerk profile
//    +J,-J,-J,+J with phases t = (d / 2J)^(1/3); T = 4 t = 4 / 2^(1/3) = 3.1748021039 s (peak
//    a = J t = 0.79 < A, peak v = J t^2 = 0.63 < V).
//  * same with J = 2: the acceleration limit is reached (t_j = A/J = 0.5 s, plateau x): the
//    displacement is v_peak * T / 2 = A (t_j + x)(2 t_j + x) = 1 -> x = (-1.5 + sqrt(4.25)) / 2,
//    T = 2 (2 t_j + x) = (1 + sqrt(17)) / 2 = 2.5615528128 s.
//  * d = 10, V = A = J = 1: reaching V takes 2 s (+J 1 s to a = 1, -J 1 s) covering 1 m; same to
//    stop; the remaining 8 m cruise at 1 m/s: T = 12 s.
//  * start v = V = 1 (a = 0), target 2 m further at the same velocity: nothing is faster than
//    cruising at the limit: T = 2 s.
//  * start a = A = 1, v = 0, J = 1; target (1/3, 0.5, 0): bringing a from 1 to 0 takes at least
//    A/J = 1 s, and the -J ramp does exactly that (v = 1 - 1/2, p = 1/2 - 1/6): T = 1 s.
TEST(OtgGolden, HandDerivedDurations) {
  EXPECT_NEAR(min_time_of({0, 0, 0}, {1, 0, 0}, {1, 1, 1}), 3.1748021039, 1e-9);
  EXPECT_NEAR(min_time_of({0, 0, 0}, {1, 0, 0}, {1, 1, 2}), 2.5615528128, 1e-9);
  EXPECT_NEAR(min_time_of({0, 0, 0}, {1, 0, 0}, {1, 1, 2}), (1 + std::sqrt(17.0)) / 2, 1e-12);
  EXPECT_NEAR(min_time_of({0, 0, 0}, {10, 0, 0}, {1, 1, 1}), 12.0, 1e-9);
  EXPECT_NEAR(min_time_of({0, 1, 0}, {2, 1, 0}, {1, 1, 1}), 2.0, 1e-9);
  EXPECT_NEAR(min_time_of({0, 0, 1}, {1.0 / 3, 0.5, 0}, {5, 1, 1}), 1.0, 1e-9);
  // mirror symmetry: moving the other way takes the same time
  EXPECT_NEAR(min_time_of({0, 0, 0}, {-1, 0, 0}, {1, 1, 2}), 2.5615528128, 1e-9);
}

TEST(OtgRandom, SevenDofSynchronisedWithinLimits) {
  const char* env = std::getenv("THROWKIT_OTG_COUNT");
  const long count = env ? std::atol(env) : 20000;
  std::mt19937_64 rng(20240605);
  Otg otg;
  long failures = 0, searches = 0;
  double worst_err = 0;
  for (long k = 0; k < count; ++k) {
    const int n = 7;
    State s[n], g[n];
    Limits l[n];
    for (int i = 0; i < n; ++i) {
      l[i] = random_limits(rng);
      s[i] = random_state(rng, l[i], false, 3.0);
      g[i] = random_state(rng, l[i], true, 3.0);
    }
    const auto& o = otg.calculate(n, s, g, l);
    searches += o.searches;
    auto dump = [&]() {
      std::string m;
      char buf[300];
      for (int i = 0; i < n; ++i) {
        std::snprintf(buf, sizeof buf, "\n  dof %d: start (%.17g, %.17g, %.17g) target (%.17g, %.17g, %.17g) limits (%.17g, %.17g, %.17g)", i,
                      s[i].p, s[i].v, s[i].a, g[i].p, g[i].v, g[i].a, l[i].v, l[i].a, l[i].j);
        m += buf;
      }
      return m;
    };
    if (o.status != Otg::Status::Ok) {
      ADD_FAILURE() << "input " << k << ": status " << static_cast<int>(o.status) << " dof " << o.failing_dof << dump();
      if (++failures > 5) break;
      continue;
    }
    KinematicLimits kl;
    kl.qd_max.resize(n);
    kl.qdd_max.resize(n);
    kl.qddd_max.resize(n);
    for (int i = 0; i < n; ++i) {
      kl.qd_max[i] = l[i].v;
      kl.qdd_max[i] = l[i].a;
      kl.qddd_max[i] = l[i].j;
      const State e = o.profiles[i].end();
      const double err = std::max({std::abs(e.p - g[i].p), std::abs(e.v - g[i].v), std::abs(e.a - g[i].a)});
      worst_err = std::max(worst_err, err);
      if (err > 1e-8 || std::abs(o.profiles[i].duration() - o.duration) > 1e-9) {
        ADD_FAILURE() << "input " << k << " dof " << i << ": endpoint error " << err << ", duration "
                      << o.profiles[i].duration() << " vs " << o.duration << dump();
        ++failures;
      }
    }
    if (auto v = verify_kinematics(to_trajectory(o), kl, VerifyOptions{})) {
      ADD_FAILURE() << "input " << k << ": " << v->message() << dump();
      ++failures;
    }
    if (failures > 5) break;
  }
  // searches: inputs where the bisection safety net had to find a blocked interval's end (an
  // extremal duration missed by the root isolation) -- allowed, but reported.
  std::printf("OtgRandom: %ld inputs, %ld failures, worst endpoint error %.3g, safety-net searches %ld\n",
              count, failures, worst_err, searches);
  EXPECT_EQ(failures, 0);
}

// Time-optimality against the independent LP oracle: the LP (piecewise-constant jerk on a
// 120-interval grid) must be infeasible 3 % below the OTG's minimum time and feasible 3 % above.
TEST(OtgOptimality, MatchesDiscretisedLp) {
  std::mt19937_64 rng(7);
  for (int k = 0; k < 25; ++k) {
    Limits l = random_limits(rng);
    State s = random_state(rng, l, false, 2.0), g = random_state(rng, l, true, 2.0);
    MinTimeResult r;
    ASSERT_TRUE(min_time(s, g, l, r));
    const double T = r.t_min();
    SCOPED_TRACE(testing::Message() << "case " << k << " T " << T << " start (" << s.p << "," << s.v << "," << s.a
                                    << ") target (" << g.p << "," << g.v << "," << g.a << ") limits (" << l.v
                                    << "," << l.a << "," << l.j << ")");
    EXPECT_FALSE(lp_feasible(s, g, l, 0.97 * T, 120));
    EXPECT_TRUE(lp_feasible(s, g, l, 1.03 * T, 120));
  }
}

// Synchronisation: every DoF ends together, and no shorter common duration exists: for durations
// between the largest minimum time and the chosen one, some DoF is infeasible by the LP oracle
// (checked on a grid of durations, away from the boundaries by 3 %).
TEST(OtgSync, DurationIsSmallestUnblocked) {
  std::mt19937_64 rng(11);
  Otg otg;
  int with_gap = 0;
  for (int k = 0; k < 400 && with_gap < 6; ++k) {
    const int n = 3;
    State s[n], g[n];
    Limits l[n];
    for (int i = 0; i < n; ++i) {
      l[i] = random_limits(rng);
      s[i] = random_state(rng, l[i], false, 1.0);
      g[i] = random_state(rng, l[i], true, 1.0);
    }
    const auto& o = otg.calculate(n, s, g, l);
    ASSERT_EQ(o.status, Otg::Status::Ok);
    double tmax = 0;
    for (int i = 0; i < n; ++i) {
      EXPECT_NEAR(o.profiles[i].duration(), o.duration, 1e-9);
      tmax = std::max(tmax, o.t_min[i]);
    }
    if (o.duration <= tmax * 1.08) continue;  // no blocked interval was hit
    ++with_gap;
    for (int m = 1; m < 6; ++m) {
      const double T = tmax * 1.03 + (o.duration * 0.97 - tmax * 1.03) * m / 6;
      bool some_infeasible = false;
      for (int i = 0; i < n && !some_infeasible; ++i)
        some_infeasible = !lp_feasible(s[i], g[i], l[i], T, 150);
      EXPECT_TRUE(some_infeasible) << "case " << k << ": T = " << T << " in (" << tmax << ", "
                                   << o.duration << ") is feasible for every DoF";
    }
  }
  std::printf("OtgSync: %d cases with a blocked minimum time checked\n", with_gap);
  EXPECT_GT(with_gap, 0);
}

TEST(OtgBrake, StopsWithinLimits) {
  std::mt19937_64 rng(3);
  for (int k = 0; k < 2000; ++k) {
    Limits l = random_limits(rng);
    State s = random_state(rng, l, false, 1.0);
    Profile b;
    brake(s, l, b);
    State e = b.end();
    EXPECT_NEAR(e.v, 0, 1e-9);
    EXPECT_NEAR(e.a, 0, 1e-9);
    // time-optimal: the LP cannot stop (v = a = 0 at any position) 3 % faster -- checked on a few
    if (k < 10 && b.duration() > 1e-3) {
      // position free: use the OTG's own end position as target (the optimum over positions)
      EXPECT_FALSE(lp_feasible(s, {e.p, 0, 0}, l, 0.97 * b.duration(), 120));
    }
  }
}

// Fixed-duration step against the independent LP oracle: for single DoFs with several extremal
// durations, the midpoint of every gap between consecutive extremal durations is either realised
// by fixed_time (profile checked: duration, end state, limits by the verifier) or reported
// blocked -- and then the discretised LP (an inner approximation: feasible => truly feasible)
// must be infeasible too, i.e. no feasible duration is reported blocked.
TEST(OtgFixedTime, BlockedMeansInfeasible) {
  std::mt19937_64 rng(99);
  int blocked = 0, realised = 0;
  for (int k = 0; k < 4000 && blocked < 12; ++k) {
    Limits l = random_limits(rng);
    State s = random_state(rng, l, false, 1.0), g = random_state(rng, l, true, 1.0);
    MinTimeResult r;
    ASSERT_TRUE(min_time(s, g, l, r));
    if (r.n_extremal < 2) continue;
    for (int e = 0; e + 1 < r.n_extremal; ++e) {
      const double T = 0.5 * (r.durations[e] + r.durations[e + 1]);
      SCOPED_TRACE(testing::Message() << "case " << k << " T " << T << " start (" << s.p << "," << s.v << ","
                                      << s.a << ") target (" << g.p << "," << g.v << "," << g.a << ") limits ("
                                      << l.v << "," << l.a << "," << l.j << ")");
      Profile p;
      if (fixed_time(s, g, l, T, r, p)) {
        ++realised;
        EXPECT_NEAR(p.duration(), T, 1e-9 * (1 + T));
        const State e2 = p.end();
        EXPECT_NEAR(e2.p, g.p, 1e-8);
        EXPECT_NEAR(e2.v, g.v, 1e-8);
        EXPECT_NEAR(e2.a, g.a, 1e-8);
        TrajectoryBuilder tb(1);
        append_profile(tb, 0, p, 0);
        tb.set_times(p.duration(), p.duration());  // T itself differs from it by rounding
        const Trajectory t = tb.build();
        KinematicLimits kl;
        kl.qd_max = Eigen::VectorXd::Constant(1, l.v);
        kl.qdd_max = Eigen::VectorXd::Constant(1, l.a);
        kl.qddd_max = Eigen::VectorXd::Constant(1, l.j);
        auto v = verify_kinematics(t, kl);
        EXPECT_FALSE(v.has_value()) << v->message();
      } else {
        ++blocked;
        EXPECT_FALSE(lp_feasible(s, g, l, T, 150)) << "reported blocked, but the LP finds a trajectory";
      }
    }
  }
  std::printf("OtgFixedTime: %d blocked gap midpoints (LP-confirmed), %d realised\n", blocked, realised);
  EXPECT_GT(blocked, 0);
}

// Wider stress: 9 DoFs (arm + mobile base), limits e^[-3, 3] (ratios up to 400 between DoFs and
// between V, A, J of one DoF), positions within +-5.
TEST(OtgRandom, NineDofWideLimitScales) {
  std::mt19937_64 rng(9090);
  std::uniform_real_distribution<double> U(-1, 1);
  Otg otg;
  int failures = 0;
  for (int k = 0; k < 5000 && failures < 5; ++k) {
    const int n = 9;
    State s[n], g[n];
    Limits l[n];
    for (int i = 0; i < n; ++i) {
      l[i] = {std::exp(3 * U(rng)), std::exp(3 * U(rng)), std::exp(3 * U(rng))};
      s[i] = random_state(rng, l[i], false, 5.0);
      g[i] = random_state(rng, l[i], true, 5.0);
    }
    const auto& o = otg.calculate(n, s, g, l);
    std::string in;
    for (int i = 0; i < n; ++i) {
      char buf[300];
      std::snprintf(buf, sizeof buf, "\n  dof %d: start (%.17g, %.17g, %.17g) target (%.17g, %.17g, %.17g) limits (%.17g, %.17g, %.17g)",
                    i, s[i].p, s[i].v, s[i].a, g[i].p, g[i].v, g[i].a, l[i].v, l[i].a, l[i].j);
      in += buf;
    }
    if (o.status != Otg::Status::Ok) {
      ADD_FAILURE() << "input " << k << ": status " << static_cast<int>(o.status) << in;
      ++failures;
      continue;
    }
    EXPECT_EQ(o.searches, 0) << "input " << k << in;
    KinematicLimits kl;
    kl.qd_max.resize(n);
    kl.qdd_max.resize(n);
    kl.qddd_max.resize(n);
    for (int i = 0; i < n; ++i) {
      kl.qd_max[i] = l[i].v;
      kl.qdd_max[i] = l[i].a;
      kl.qddd_max[i] = l[i].j;
      const State e = o.profiles[i].end();
      const double err = std::max({std::abs(e.p - g[i].p), std::abs(e.v - g[i].v), std::abs(e.a - g[i].a)});
      if (err > 1e-8 || std::abs(o.profiles[i].duration() - o.duration) > 1e-9 * (1 + o.duration)) {
        ADD_FAILURE() << "input " << k << " dof " << i << ": endpoint error " << err << in;
        ++failures;
      }
    }
    if (auto v = verify_kinematics(to_trajectory(o), kl, VerifyOptions{})) {
      ADD_FAILURE() << "input " << k << ": " << v->message() << in;
      ++failures;
    }
  }
  EXPECT_EQ(failures, 0);
}

// Typed results of generate_jerk_limited: each failure names its status, DoF and quantity (the
// reason text is for people; these fields are what callers decide on).
TEST(OtgTrajectory, FailuresAreTyped) {
  const int n = 3;
  KinematicLimits kl;
  kl.q_min = Eigen::VectorXd::Constant(n, -2.0);
  kl.q_max = Eigen::VectorXd::Constant(n, 2.0);
  kl.qd_max = Eigen::VectorXd::Constant(n, 1.0);
  kl.qdd_max = Eigen::VectorXd::Constant(n, 2.0);
  kl.qddd_max = Eigen::VectorXd::Constant(n, 20.0);
  TrajectoryRequest base;
  base.start = JointState::zeros(n);
  base.target = JointState::zeros(n);
  base.target.q << 0.5, -0.3, 0.2;
  {
    const TrajectoryResult r = generate_jerk_limited(base, kl);
    ASSERT_TRUE(r.ok) << r.reason;
    EXPECT_EQ(r.status, TrajectoryStatus::ok);
    EXPECT_EQ(r.failing_dof, -1);
    EXPECT_EQ(r.quantity, Quantity::none);
  }
  {  // start velocity beyond the scaled velocity limit
    TrajectoryRequest q = base;
    q.start.qd[1] = 0.8;
    GenerateOptions opt;
    opt.velocity_scale = 0.5;
    const TrajectoryResult r = generate_jerk_limited(q, kl, opt);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.status, TrajectoryStatus::no_profile) << r.reason;
    EXPECT_EQ(r.failing_dof, 1);
    EXPECT_EQ(r.quantity, Quantity::velocity);
  }
  {  // at the velocity limit and still accelerating: the velocity limit cannot be kept
    TrajectoryRequest q = base;
    q.start.qd[2] = 1.0;
    q.start.qdd[2] = 2.0;
    const TrajectoryResult r = generate_jerk_limited(q, kl);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.status, TrajectoryStatus::no_profile) << r.reason;
    EXPECT_EQ(r.failing_dof, 2);
    EXPECT_EQ(r.quantity, Quantity::velocity);
    EXPECT_NE(r.reason.find("start_outside_limits_recovered"), std::string::npos) << r.reason;
  }
  {  // braking tail beyond the upper position limit of DoF 0
    TrajectoryRequest q = base;
    q.target.q[0] = 1.99;
    q.target.qd[0] = 0.9;
    const TrajectoryResult r = generate_jerk_limited(q, kl);
    EXPECT_FALSE(r.ok);
    EXPECT_EQ(r.status, TrajectoryStatus::position_limits) << r.reason;
    EXPECT_EQ(r.failing_dof, 0);
    EXPECT_EQ(r.quantity, Quantity::position);
    EXPECT_NE(r.reason.find("braking tail"), std::string::npos) << r.reason;
  }
}

// ---- starts outside the limits' invariant set: time-optimal recovery -------------------------

namespace {

/// A start within |v| <= V, |a| <= A whose acceleration carries the velocity past its limit
/// whatever the jerk does (outside the invariant set); with beyond_v, |v| in (V, 1.5 V] instead.
State overshooting_state(std::mt19937_64& rng, const Limits& l, double pos_range, bool beyond_v) {
  std::uniform_real_distribution<double> U(-1, 1);
  for (;;) {
    State x{pos_range * U(rng), l.v * U(rng), l.a * U(rng)};
    if (beyond_v) x.v = (x.v >= 0 ? 1 : -1) * l.v * (1 + 0.5 * std::abs(U(rng)) + 1e-6);
    if (!within_limits(x, l)) return x;
  }
}

/// The documented unsupported starts (otg.hpp, recover()): beyond the velocity limit and with an
/// acceleration so strongly against it that the set's corner cannot be reached on that side
/// (a < alo and a^2 > alo^2 + 2 J (|v| - V), in the frame where the upper limit is at stake).
bool documented_unsupported(const State& x, const Limits& l) {
  if (std::abs(x.v) <= l.v) return false;
  const double sgn = x.v > 0 ? 1 : -1, v = sgn * x.v, a = sgn * x.a;
  const double alo = -std::min(l.a, 2 * std::sqrt(l.j * l.v));
  return a < alo && a * a > alo * alo + 2 * l.j * (v - l.v);
}

/// Closed-form recovery time of a start that overshoots +V (mirror for -V) when a single -J
/// segment ends the recovery (no -A hold, entry acceleration above -2 sqrt(J V)): v0 + a0 t -
/// J t^2 / 2 = V.
double single_segment_recovery(const State& x, const Limits& l, bool& applicable) {
  const bool upper = x.v > l.v || x.v + x.a * std::abs(x.a) / (2 * l.j) > l.v;
  const double v = upper ? x.v : -x.v, a = upper ? x.a : -x.a;
  const double t = (a + std::sqrt(a * a + 2 * l.j * (v - l.v))) / l.j;
  const double ar = a - l.j * t;
  applicable = ar > -l.a && ar * ar < 4 * l.j * l.v;
  return t;
}

/// Feasibility LP like lp_feasible, on a two-part grid: N1 intervals over [0, t1] and N2 over
/// [t1, T]; the velocity limit only from t1 on (slack vslack at t1), acceleration and jerk
/// everywhere.
bool lp_feasible_from(const State& s, const State& g, const Limits& l, double t1, int N1, double T, int N2,
                      double vslack) {
  const int N = N1 + N2;
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_cols(lp, N);
  for (int k = 1; k <= N; ++k) glp_set_col_bnds(lp, k, GLP_DB, -l.j, l.j);
  std::vector<int> ia{0}, ja{0};
  std::vector<double> ar{0};
  int row = 0;
  auto add_row = [&](const std::vector<double>& coef, double c0, int type, double lo, double hi) {
    ++row;
    glp_add_rows(lp, 1);
    glp_set_row_bnds(lp, row, type, lo - c0, hi - c0);
    for (int k = 0; k < N; ++k)
      if (coef[k] != 0) {
        ia.push_back(row);
        ja.push_back(k + 1);
        ar.push_back(coef[k]);
      }
  };
  std::vector<double> ca(N, 0), cv(N, 0), cp(N, 0);
  double a0 = s.a, v0 = s.v, p0 = s.p;
  for (int m = 0; m < N; ++m) {
    const double h = m < N1 ? t1 / N1 : (T - t1) / N2;
    for (int k = 0; k < N; ++k) {
      cp[k] += cv[k] * h + ca[k] * h * h / 2;
      cv[k] += ca[k] * h;
    }
    p0 += v0 * h + a0 * h * h / 2;
    v0 += a0 * h;
    cp[m] += h * h * h / 6;
    cv[m] += h * h / 2;
    ca[m] += h;
    if (m < N - 1) {
      add_row(ca, a0, GLP_DB, -l.a, l.a);
      if (m >= N1 - 1) {
        const double sl = m == N1 - 1 ? vslack : 0;
        add_row(cv, v0, GLP_DB, -l.v - sl, l.v + sl);
      }
    }
  }
  add_row(ca, a0, GLP_FX, g.a, g.a);
  add_row(cv, v0, GLP_FX, g.v, g.v);
  add_row(cp, p0, GLP_FX, g.p, g.p);
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  glp_simplex(lp, &parm);
  const bool ok = glp_get_status(lp) == GLP_OPT || glp_get_status(lp) == GLP_FEAS;
  glp_delete_prob(lp);
  return ok;
}

std::string dump_inputs(int n, const State* s, const State* g, const Limits* l) {
  std::string m;
  char buf[300];
  for (int i = 0; i < n; ++i) {
    std::snprintf(buf, sizeof buf,
                  "\n  dof %d: start (%.17g, %.17g, %.17g) target (%.17g, %.17g, %.17g) limits (%.17g, %.17g, %.17g)",
                  i, s[i].p, s[i].v, s[i].a, g[i].p, g[i].v, g[i].a, l[i].v, l[i].a, l[i].j);
    m += buf;
  }
  return m;
}

}  // namespace

// (a) Seeded random starts outside the invariant set (1 DoF and 7 DoF, each DoF overshooting
// with probability 1/2, a quarter of those already beyond the velocity limit): every result is
// StartOutsideLimitsRecovered (or, for the documented unsupported class only, NoProfile) and
// passes verify_output (the project's verifier: continuity, a and j everywhere, v from each
// recovery's end on, the unavoidable peak during it, end state = target, common duration).
TEST(OtgRecovery, RandomOvershootingStartsVerified) {
  std::mt19937_64 rng(20261222);
  std::uniform_real_distribution<double> U01(0, 1);
  Otg otg;
  long failures = 0, recovered = 0, corner = 0, unsupported = 0, beyond = 0, long_sync = 0;
  const long count = 20000;
  const char* env = std::getenv("THROWKIT_OTG_RECOVERY_COUNT");
  const long count_env = env ? std::atol(env) : count;
  for (long k = 0; k < count_env; ++k) {
    const int n = k % 2 ? 7 : 1;
    State s[7], g[7];
    Limits l[7];
    bool any = false;
    for (int i = 0; i < n; ++i) {
      l[i] = random_limits(rng);
      const bool over = n == 1 || U01(rng) < 0.5 || (i == n - 1 && !any);
      const bool bv = over && U01(rng) < 0.25;
      s[i] = over ? overshooting_state(rng, l[i], 3.0, bv) : random_state(rng, l[i], false, 3.0);
      g[i] = random_state(rng, l[i], true, 3.0);
      any |= over;
      beyond += bv;
    }
    const auto& o = otg.calculate(n, s, g, l);
    if (o.status == Otg::Status::NoProfile && documented_unsupported(s[o.failing_dof], l[o.failing_dof])) {
      ++unsupported;
      continue;
    }
    if (o.status == Otg::Status::Unsynchronisable || o.status == Otg::Status::NoProfile) {
      // Long motions (docs/otg_recovery.md): a recovery can make the motion last more than
      // 1000 s (10^3 - 10^4 of a DoF's natural time scale), where double precision limits the
      // end-position accuracy; such failures (none since the tolerances scale with the motion)
      // are counted, printed and bounded. Lower bound of the duration: the minimum times
      // computed, and for the failing DoF its recovery plus the distance from its entry state
      // at full speed.
      const int f = o.failing_dof;
      double tmax = 0;
      for (int i = 0; i < (o.status == Otg::Status::Unsynchronisable ? n : f); ++i) tmax = std::max(tmax, o.t_min[i]);
      Profile rp;
      recover(s[f], l[f], rp);
      const State e = rp.n ? rp.end() : s[f];
      tmax = std::max(tmax, rp.duration() + std::abs(e.p - g[f].p) / l[f].v);
      if (tmax > 1000) {
        ++long_sync;
        std::printf("OtgRecovery: input %ld %s (dof %d), motion of at least %.4g s\n", k, to_string(o.status), f, tmax);
        continue;
      }
    }
    if (o.status != Otg::Status::StartOutsideLimitsRecovered) {
      if (++failures <= 5)
        ADD_FAILURE() << "input " << k << ": status " << to_string(o.status) << " dof " << o.failing_dof
                      << " (recovery " << o.recovery[o.failing_dof] << " s)" << dump_inputs(n, s, g, l);
      continue;
    }
    for (int i = 0; i < n; ++i) {
      EXPECT_EQ(o.recovery[i] > 0, !within_limits(s[i], l[i])) << "input " << k << " dof " << i;
      corner += o.recovery_segments[i] == 3;
    }
    recovered += o.recovered;
    const std::string why = verify_output(o, s, g, l);
    if (!why.empty()) {
      if (++failures <= 5) ADD_FAILURE() << "input " << k << ": " << why << dump_inputs(n, s, g, l);
    }
  }
  std::printf("OtgRecovery: %ld inputs, %ld recovered DoFs (%ld beyond-V starts, %ld corner entries), "
              "%ld documented-unsupported, %ld failed motions longer than 1000 s, %ld failures\n",
              count_env, recovered, beyond, corner, unsupported, long_sync, failures);
  EXPECT_EQ(failures, 0);
  EXPECT_LE(long_sync, count_env / 5000) << "the long-duration limit is hit more often than measured";
  EXPECT_GT(corner, 0);
}

// A start within |v| <= V, |a| <= A is never unsupported: the 0.67 % class of the issue.
TEST(OtgRecovery, EveryStartWithinVelocityLimitRecovered) {
  std::mt19937_64 rng(77);
  int n_over = 0;
  for (int k = 0; k < 20000; ++k) {
    const Limits l = random_limits(rng);
    const State s = overshooting_state(rng, l, 1.0, false);
    Profile r;
    const Recovery rc = recover(s, l, r);
    ASSERT_EQ(rc, Recovery::Recovered) << dump_inputs(1, &s, &s, &l);
    ++n_over;
  }
  EXPECT_EQ(n_over, 20000);
}

// (b) Time-optimality, 1 DoF. (i) the recovery time equals the closed form when one -J segment
// ends it, and no profile "-J for tau, then +J" (the family that contains the optimum, see
// recover()) enters the invariant set earlier: dense search over tau (400 values) with the entry
// time found by fine time stepping. (ii) the whole duration: the discretised LP with the velocity
// limit enforced only from the recovery's end on is infeasible 3 % below the duration and
// feasible 3 % above (single-segment recoveries, which the LP grid represents exactly).
TEST(OtgRecovery, OneDofTimeOptimal) {
  std::mt19937_64 rng(4242);
  int closed = 0, lp_checked = 0;
  for (int k = 0; k < 60; ++k) {
    const Limits l = random_limits(rng);
    const State s = overshooting_state(rng, l, 1.0, k % 4 == 3);
    const State g = random_state(rng, l, true, 1.0);
    SCOPED_TRACE(testing::Message() << "case " << k << dump_inputs(1, &s, &g, &l));
    Otg otg;
    const auto& o = otg.calculate(1, &s, &g, &l);
    if (o.status == Otg::Status::NoProfile && documented_unsupported(s, l)) continue;
    ASSERT_EQ(o.status, Otg::Status::StartOutsideLimitsRecovered);
    const double tr = o.recovery[0];
    bool single = false;
    const double tc = single_segment_recovery(s, l, single);
    if (single) {
      EXPECT_NEAR(tr, tc, 1e-12 * (1 + tc));
      ++closed;
    }
    // dense search of the jerk switching time: -J (a clamped at -A) for tau, then +J (clamped
    // at +A); earliest entry into the set by stepping dt
    const bool upper = s.v > l.v || s.v + s.a * std::abs(s.a) / (2 * l.j) > l.v;
    const double sg = upper ? 1 : -1;
    const double horizon = 3 * tr, dt = tr / 2000;
    // strict: entry within 1e-9 (nothing may enter before the recovery ends); loose: within
    // 1e-6 (the simulated corner entry is a tangential touch that rounding can miss)
    double best = std::numeric_limits<double>::infinity(), best_loose = best;
    // the recovery's own switching time (end of its -J [hold] part) is one of the candidates
    double tau_r = 0;
    for (int q = 0; q < o.recovery_segments[0]; ++q)
      if (o.profiles[0].jerk[q] * sg <= 0) tau_r += o.profiles[0].dt[q];
    for (int m = 0; m <= 401; ++m) {
      const double tau = m == 401 ? tau_r : horizon * m / 400;
      State x = s;
      for (double t = 0; t < horizon && t < best; t += dt) {
        if (t < best_loose && within_limits(x, l, 1e-6)) best_loose = t;
        if (within_limits(x, l, 1e-9)) {
          best = t;
          break;
        }
        // exact: split the step at tau and where the acceleration reaches its limit
        double rem = dt, tt = t;
        while (rem > 0) {
          const double jj = (tt < tau ? -sg : sg) * l.j;
          double h = tt < tau ? std::min(rem, tau - tt) : rem;
          if ((jj < 0 && x.a <= -l.a) || (jj > 0 && x.a >= l.a)) {
            x = step(x, 0, h);
          } else {
            const double ta = ((jj < 0 ? -l.a : l.a) - x.a) / jj;
            h = std::min(h, std::max(ta, 0.0));
            if (h <= 0) h = std::min(rem, tt < tau ? tau - tt : rem);
            x = step(x, jj, h);
            if (std::abs(x.a) > l.a) x.a = std::clamp(x.a, -l.a, l.a);
          }
          rem -= h;
          tt += h;
        }
      }
    }
    EXPECT_GE(best, tr - 2 * dt) << "a switching time enters the set before the recovery ends";
    EXPECT_LE(best_loose, tr + 2 * dt + 1e-9) << "the dense search does not reach the recovery's entry";
    if (single && lp_checked < 12) {
      const double T = o.duration;
      const int N1 = 40, N2 = 120;
      if (T - tr > 1e-3 * T) {
        ++lp_checked;
        if (0.97 * T > 1.01 * tr)
          EXPECT_FALSE(lp_feasible_from(s, g, l, tr, N1, 0.97 * T, N2, 1e-7 * l.v)) << "LP reaches the target 3 % faster";
        EXPECT_TRUE(lp_feasible_from(s, g, l, tr, N1, 1.03 * T, N2, 1e-7 * l.v)) << "LP infeasible 3 % above";
      }
    }
  }
  std::printf("OtgRecovery optimality: %d closed-form recoveries, %d LP checks\n", closed, lp_checked);
  EXPECT_GT(closed, 10);
  EXPECT_GT(lp_checked, 5);
}

// Synchronisation with recovered DoFs: every DoF ends together, and for common durations between
// the largest per-DoF minimum time (recovery included) and the chosen one, some DoF cannot
// realise it from its recovery's entry state in the remaining time (discretised LP oracle).
TEST(OtgRecovery, SyncDurationIsSmallestUnblocked) {
  std::mt19937_64 rng(515);
  Otg otg;
  int with_gap = 0, cases = 0;
  for (int k = 0; k < 3000 && with_gap < 6; ++k) {
    const int n = 3;
    State s[n], g[n];
    Limits l[n];
    for (int i = 0; i < n; ++i) {
      l[i] = random_limits(rng);
      s[i] = i == 0 ? overshooting_state(rng, l[i], 1.0, false) : random_state(rng, l[i], false, 1.0);
      g[i] = random_state(rng, l[i], true, 1.0);
    }
    const auto& o = otg.calculate(n, s, g, l);
    ASSERT_EQ(o.status, Otg::Status::StartOutsideLimitsRecovered) << dump_inputs(n, s, g, l);
    ++cases;
    EXPECT_EQ(verify_output(o, s, g, l), "") << dump_inputs(n, s, g, l);
    double tmax = 0;
    for (int i = 0; i < n; ++i) tmax = std::max(tmax, o.t_min[i]);
    if (o.duration <= tmax * 1.08) continue;
    ++with_gap;
    for (int m = 1; m < 6; ++m) {
      const double T = tmax * 1.03 + (o.duration * 0.97 - tmax * 1.03) * m / 6;
      bool some_infeasible = false;
      for (int i = 0; i < n && !some_infeasible; ++i) {
        const State e = o.profiles[i].at(o.recovery[i]);
        some_infeasible = !lp_feasible(e, g[i], l[i], T - o.recovery[i], 150);
      }
      EXPECT_TRUE(some_infeasible) << "case " << k << ": T = " << T << " in (" << tmax << ", " << o.duration
                                   << ") is feasible for every DoF" << dump_inputs(n, s, g, l);
    }
  }
  std::printf("OtgRecovery sync: %d cases, %d with a blocked minimum time checked\n", cases, with_gap);
  EXPECT_GT(with_gap, 0);
}
