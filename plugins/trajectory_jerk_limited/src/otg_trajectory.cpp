#include "throwkit_otg/otg_trajectory.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <string>

#include "throwkit/error.hpp"
#include "throwkit/verifier.hpp"

namespace throwkit::otg {

void append_profile(TrajectoryBuilder& traj, int i, const Profile& p, double t0) {
  State s = p.start;
  double t = t0;
  for (int k = 0; k < p.n; ++k) {
    traj.append(i, JerkSegment{t, p.dt[k], s.p, s.v, s.a, p.jerk[k]});
    s = step(s, p.jerk[k], p.dt[k]);
    t += p.dt[k];
  }
}

namespace {
std::string num(double v) {
  std::ostringstream o;
  o.precision(8);
  o << v;
  return o.str();
}

/// Pads DoF i with a zero-jerk segment up to time t_end (holding its end state's acceleration,
/// which is zero at rest).
void pad(TrajectoryBuilder& traj, int i, const State& end, double t_now, double t_end) {
  if (t_end - t_now > 1e-15) traj.append(i, JerkSegment{t_now, t_end - t_now, end.p, end.v, end.a, 0});
}

/// The OTG's per-DoF start, target and (scaled) limits. Returns false, with `res` set
/// (no_profile, the DoF, velocity or acceleration), if a start or target state is outside the
/// scaled limits.
bool otg_inputs(const TrajectoryRequest& request, const KinematicLimits& limits,
                const GenerateOptions& opt, State* s, State* g, Limits* l, TrajectoryResult& res) {
  for (int i = 0; i < limits.dofs(); ++i) {
    s[i] = {request.start.q[i], request.start.qd[i], request.start.qdd[i]};
    g[i] = {request.target.q[i], request.target.qd[i], request.target.qdd[i]};
    l[i] = {limits.qd_max[i] * opt.velocity_scale, limits.qdd_max[i] * opt.acceleration_scale,
            limits.qddd_max[i] * opt.jerk_scale};
    for (int k = 0; k < 2; ++k) {
      const State& x = k ? g[i] : s[i];
      const char* w = k ? "target" : "start";
      const bool v_out = std::abs(x.v) > l[i].v * (1 + 1e-12);
      if (v_out || std::abs(x.a) > l[i].a * (1 + 1e-12)) {
        res.status = TrajectoryStatus::no_profile;
        res.failing_dof = i;
        res.quantity = v_out ? Quantity::velocity : Quantity::acceleration;
        res.reason = std::string(w) + " state of joint " + std::to_string(i + 1) + " (v = " + num(x.v) +
                     ", a = " + num(x.a) + ") is outside the scaled limits (v " + num(l[i].v) +
                     ", a " + num(l[i].a) + ")";
        return false;
      }
    }
  }
  return true;
}

/// The result of a failed Otg::calculate: no synchronised profile within the kinematic limits.
void otg_failure(const Otg::Output& o, const State* s, const State* g, TrajectoryResult& res) {
  int i = o.failing_dof;
  if (o.status == Otg::Status::StartOutsideLimitsRecovered)
    for (int k = o.dofs - 1; k >= 0; --k)
      if (o.recovery[k] > 0) i = k;
  res.status = TrajectoryStatus::no_profile;
  res.failing_dof = i;
  res.quantity = o.status != Otg::Status::Unsynchronisable ? Quantity::velocity : Quantity::none;
  if (o.status == Otg::Status::StartOutsideLimitsRecovered)
    res.reason = "start state of joint " + std::to_string(i + 1) + " (v = " + num(s[i].v) + ", a = " +
                 num(s[i].a) + ") is outside the reachable set of the scaled limits: the velocity "
                 "limit is broken whatever the jerk does (start_outside_limits_recovered: the OTG's "
                 "recovery takes " + num(o.recovery[i]) + " s; this generator only returns "
                 "trajectories within every limit, use throwkit::otg::Otg for the recovery)";
  else if (o.status == Otg::Status::NoProfile)
    res.reason = "no jerk-limited profile for DoF " + std::to_string(i) +
                 " (the start or target state cannot be kept within the velocity limit: v " +
                 num(s[i].v) + ", a " + num(s[i].a) + " -> v " + num(g[i].v) + ", a " + num(g[i].a) + ")";
  else
    res.reason = "joint " + std::to_string(i + 1) + " cannot be synchronised with the others";
}

/// Each DoF's time-optimal braking from its target state g[i], padded at rest to the slowest.
Trajectory braking_tail(int n, const State* g, const Limits* l) {
  Profile b[kMaxDofs];
  double tb = 0;
  for (int i = 0; i < n; ++i) {
    State x = g[i];
    brake(x, l[i], b[i]);
    tb = std::max(tb, b[i].duration());
  }
  TrajectoryBuilder tail(n);
  for (int i = 0; i < n; ++i) {
    append_profile(tail, i, b[i], 0);
    State e = b[i].end();
    pad(tail, i, {e.p, 0, 0}, b[i].duration(), tb);
  }
  tail.set_times(tb, tb);
  return tail.build();
}

/// The synchronised profiles of `o` (each padded to the common duration T) and, if `braking`,
/// the braking tail from the targets g.
Trajectory assemble(const Otg::Output& o, const State* g, const Limits* l, bool braking) {
  const int n = o.dofs;
  const double T = o.duration;
  TrajectoryBuilder traj(n);
  for (int i = 0; i < n; ++i) {
    append_profile(traj, i, o.profiles[i], 0);
    pad(traj, i, o.profiles[i].end(), o.profiles[i].duration(), T);
  }
  traj.set_times(T, T);
  if (braking) {
    const Trajectory tail = braking_tail(n, g, l);
    traj.append_tail(tail);
    traj.set_times(T, T + tail.duration());
  }
  return traj.build();
}
}  // namespace

std::string verify_output(const Otg::Output& o, const State* start, const State* target,
                          const Limits* limits) {
  if (!o.ok()) return std::string("status ") + to_string(o.status);
  const int n = o.dofs;
  TrajectoryBuilder whole(n);
  KinematicLimits kl;
  kl.qd_max.resize(n);
  kl.qdd_max.resize(n);
  kl.qddd_max.resize(n);
  for (int i = 0; i < n; ++i) {
    const Profile& P = o.profiles[i];
    const Limits& l = limits[i];
    const State e = P.end();
    // position: relative to the positions involved (target, start, recovery entry) and to the
    // distance the motion could sweep (V T), the scale of its rounding
    const double pscale = 1 + std::abs(target[i].p) + std::abs(start[i].p) +
                          std::abs(P.at(o.recovery[i]).p) + 1e-2 * l.v * o.duration;
    const double err = std::max({std::abs(e.p - target[i].p) / pscale,
                                 std::abs(e.v - target[i].v) / (1 + std::abs(target[i].v)),
                                 std::abs(e.a - target[i].a) / (1 + std::abs(target[i].a))});
    if (!(err <= 1e-8)) return "DoF " + std::to_string(i) + ": end state off the target by " + num(err);
    if (!(std::abs(P.duration() - o.duration) <= 1e-9 * (1 + o.duration)))
      return "DoF " + std::to_string(i) + ": duration " + num(P.duration()) + " vs " + num(o.duration);
    if (!(P.start.p == start[i].p && P.start.v == start[i].v && P.start.a == start[i].a))
      return "DoF " + std::to_string(i) + ": profile does not begin at the start state";
    append_profile(whole, i, P, 0);
    const State& s = start[i];
    const double peak = std::max({l.v, std::abs(s.v), std::abs(s.v + s.a * std::abs(s.a) / (2 * l.j))});
    kl.qd_max[i] = o.recovery[i] > 0 ? peak * (1 + 1e-12) : l.v;
    kl.qdd_max[i] = l.a;
    kl.qddd_max[i] = l.j;
    if (o.recovery[i] > 0) {  // the part after the recovery, within every limit
      TrajectoryBuilder post(1);
      State x = s;
      double t = 0;
      for (int k = 0; k < P.n; ++k) {
        if (k >= o.recovery_segments[i]) {
          post.append(0, JerkSegment{t, P.dt[k], x.p, x.v, x.a, P.jerk[k]});
          t += P.dt[k];
        }
        x = step(x, P.jerk[k], P.dt[k]);
      }
      post.set_times(t, t);
      KinematicLimits k1;
      k1.qd_max = Eigen::VectorXd::Constant(1, l.v);
      k1.qdd_max = Eigen::VectorXd::Constant(1, l.a);
      k1.qddd_max = Eigen::VectorXd::Constant(1, l.j);
      if (auto v = verify_kinematics(post.build(), k1))
        return "DoF " + std::to_string(i) + " after its recovery (" + num(o.recovery[i]) + " s): " + v->message();
    }
  }
  whole.set_times(o.duration, o.duration);
  if (auto v = verify_kinematics(whole.build(), kl)) return "whole trajectory: " + v->message();
  return "";
}

TrajectoryResult generate_jerk_limited(const TrajectoryRequest& request,
                                       const KinematicLimits& limits, const GenerateOptions& opt) {
  const auto t_start = std::chrono::steady_clock::now();
  TrajectoryResult res;
  const int n = limits.dofs();
  if (n > kMaxDofs) throw Error("jerk-limited generator: " + std::to_string(n) + " DoFs, at most " + std::to_string(kMaxDofs));
  State s[kMaxDofs], g[kMaxDofs];
  Limits l[kMaxDofs];
  if (!otg_inputs(request, limits, opt, s, g, l, res)) return res;
  Otg otg;  // fixed arrays only, nothing cleared on construction: no allocation, no memset
  const Otg::Output& o = otg.calculate(n, s, g, l);
  if (o.status != Otg::Status::Ok) {
    otg_failure(o, s, g, res);
    return res;
  }
  const double T = o.duration;
  res.trajectory = assemble(o, g, l, opt.braking && request.braking);
  // positions: the OTG does not plan around them, so check the whole trajectory here
  KinematicLimits scaled = limits;
  for (int i = 0; i < n; ++i) {
    scaled.qd_max[i] = l[i].v;
    scaled.qdd_max[i] = l[i].a;
    scaled.qddd_max[i] = l[i].j;
  }
  if (auto v = verify_kinematics(res.trajectory, scaled)) {
    // the OTG plans within velocity, acceleration and jerk, not positions: a position violation
    // is the expected failure; any other one means the profile is not within the limits
    res.status = v->quantity == Quantity::position ? TrajectoryStatus::position_limits
                                                   : TrajectoryStatus::no_profile;
    res.failing_dof = v->dof;
    res.quantity = v->quantity;
    res.reason = v->message() + (v->time > T ? " (in the braking tail)" : " (before the target)");
    res.compute_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
    return res;
  }
  res.ok = true;
  res.status = TrajectoryStatus::ok;
  res.compute_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

}  // namespace throwkit::otg
