// The independent trajectory verifier (see verifier.hpp). Kinematic limits are checked exactly:
// on a constant-jerk segment the acceleration is linear (extremes at the ends), the velocity is a
// quadratic (extremum where a = 0) and the position a cubic (extrema where v = 0), so the ends and
// those interior roots are all that has to be inspected. Torque (RNEA) and Cartesian tool speed
// have no closed-form extrema and are checked densely every opt.dt and at every segment boundary.
#include "throwkit/verifier.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/robot_model.hpp"

namespace throwkit {

std::string Violation::message() const {
  std::ostringstream o;
  o.precision(10);
  o << quantity;
  if (dof >= 0) o << " of joint " << dof;
  o << " at t = " << time << " s: " << value << " exceeds the limit " << limit;
  return o.str();
}

namespace {

struct Earliest {
  std::optional<Violation> v;
  void offer(const char* q, int dof, double t, double value, double limit) {
    if (!v || t < v->time) v = Violation{q, dof, t, value, limit};
  }
};

inline double pos(const JerkSegment& s, double t) {
  return s.p0 + t * (s.v0 + t * (0.5 * s.a0 + t * s.j / 6.0));
}
inline double vel(const JerkSegment& s, double t) { return s.v0 + t * (s.a0 + 0.5 * s.j * t); }
inline double acc(const JerkSegment& s, double t) { return s.a0 + s.j * t; }

}  // namespace

std::optional<Violation> verify_kinematics(const Trajectory& traj, const KinematicLimits& limits,
                                           const VerifyOptions& opt) {
  const int n = traj.dofs();
  if (limits.dofs() != n || limits.qdd_max.size() != n || limits.qddd_max.size() != n)
    throw Error("verify_kinematics: limits have " + std::to_string(limits.dofs()) +
                " DoFs, the trajectory " + std::to_string(n));
  const bool pos_ok = opt.check_positions && limits.q_min.size() == n && limits.q_max.size() == n;
  const double t_end = opt.t_end >= 0 ? std::min(opt.t_end, traj.duration()) : traj.duration();
  const double tol = opt.tolerance;
  Earliest e;
  for (int i = 0; i < n; ++i) {
    const auto& segs = traj.segments(i);
    const double V = limits.qd_max[i], A = limits.qdd_max[i], J = limits.qddd_max[i];
    double prev_end_t = 0, pp = 0, pv = 0, pa = 0;
    for (size_t k = 0; k < segs.size(); ++k) {
      const JerkSegment& s = segs[k];
      if (s.t0 > t_end) break;
      // continuity with the previous segment (time, position, velocity, acceleration)
      if (k > 0) {
        const double ct = 1e-9;
        if (std::abs(s.t0 - prev_end_t) > ct) e.offer("continuity", i, s.t0, s.t0, prev_end_t);
        if (std::abs(s.p0 - pp) > ct * (1 + std::abs(pp))) e.offer("continuity", i, s.t0, s.p0, pp);
        if (std::abs(s.v0 - pv) > ct * (1 + std::abs(pv))) e.offer("continuity", i, s.t0, s.v0, pv);
        if (std::abs(s.a0 - pa) > ct * (1 + std::abs(pa))) e.offer("continuity", i, s.t0, s.a0, pa);
      } else if (std::abs(s.t0) > 1e-12) {
        e.offer("continuity", i, s.t0, s.t0, 0);
      }
      const double d = std::max(0.0, std::min(s.duration, t_end - s.t0));
      if (std::abs(s.j) > J + tol) e.offer("jerk", i, s.t0, s.j, J);
      // acceleration: linear
      for (double t : {0.0, d}) {
        const double a = acc(s, t);
        if (std::abs(a) > A + tol) e.offer("acceleration", i, s.t0 + t, a, A);
      }
      // velocity: ends and the root of a(t)
      double vt[3] = {0, d, -1};
      if (s.j != 0) {
        const double tz = -s.a0 / s.j;
        if (tz > 0 && tz < d) vt[2] = tz;
      }
      for (double t : vt) {
        if (t < 0) continue;
        const double v = vel(s, t);
        if (std::abs(v) > V + tol) e.offer("velocity", i, s.t0 + t, v, V);
      }
      // position: ends and the roots of v(t)
      if (pos_ok) {
        double pt[4] = {0, d, -1, -1};
        const double qa = 0.5 * s.j, qb = s.a0, qc = s.v0;
        if (qa != 0) {
          const double disc = qb * qb - 4 * qa * qc;
          if (disc >= 0) {
            const double sq = std::sqrt(disc);
            pt[2] = (-qb - sq) / (2 * qa);
            pt[3] = (-qb + sq) / (2 * qa);
          }
        } else if (qb != 0) {
          pt[2] = -qc / qb;
        }
        for (double t : pt) {
          if (!(t >= 0 && t <= d)) continue;
          const double p = pos(s, t);
          if (p > limits.q_max[i] + tol) e.offer("position", i, s.t0 + t, p, limits.q_max[i]);
          if (p < limits.q_min[i] - tol) e.offer("position", i, s.t0 + t, p, limits.q_min[i]);
        }
      }
      prev_end_t = s.t0 + s.duration;
      pp = pos(s, s.duration);
      pv = vel(s, s.duration);
      pa = acc(s, s.duration);
    }
  }
  return e.v;
}

std::optional<Violation> verify(const Trajectory& traj, const RobotModel& model,
                                const VerifyOptions& opt) {
  const int na = model.dof();
  const int n = traj.dofs();
  if (n != na && n != model.total_dof())
    throw Error("verify: trajectory has " + std::to_string(n) + " DoFs; robot '" + model.name +
                "' has " + std::to_string(na) + " arm joints" +
                (model.base.present ? " (+2 base DoFs)" : ""));
  KinematicLimits lim = kinematic_limits(model);
  if (n != lim.dofs()) {
    lim.q_min.conservativeResize(n);
    lim.q_max.conservativeResize(n);
    lim.qd_max.conservativeResize(n);
    lim.qdd_max.conservativeResize(n);
    lim.qddd_max.conservativeResize(n);
  }
  Earliest e;
  if (auto v = verify_kinematics(traj, lim, opt)) e.v = v;
  if (e.v && !opt.earliest) return e.v;

  const bool torque = opt.check_torque && model.limits.tau_max.size() == na;
  const bool cart = opt.check_cartesian && model.cartesian.max_speed > 0;
  if (torque || cart) {
    const double t_end = opt.t_end >= 0 ? std::min(opt.t_end, traj.duration()) : traj.duration();
    const double c_end = opt.cartesian_until >= 0 ? std::min(opt.cartesian_until, t_end) : t_end;
    // sample times: a dense grid plus every segment boundary of every DoF (buffer reused on this
    // thread: no allocation once warm)
    thread_local std::vector<double> times;
    times.clear();
    if (!(opt.dt > 0)) throw Error("verify: VerifyOptions.dt must be > 0");
    for (double t = 0; t < t_end; t += opt.dt) times.push_back(t);
    times.push_back(t_end);
    for (int i = 0; i < n; ++i)
      for (const auto& s : traj.segments(i))
        if (s.t0 <= t_end) times.push_back(s.t0);
    std::sort(times.begin(), times.end());
    RobotWorkspace ws(model);
    Eigen::VectorXd q(n), qd(n), qdd(n), tau(na);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, na);
    // Cartesian pre-test: column i of J_v is z_i x (p_tool - p_i), no longer than reach[i], the
    // chain length from joint i to the tool, so |v| <= sum_i reach[i] |qd_i| (+ |base velocity|).
    // Where that sum is within the limit the sample cannot violate it and J is not formed; the
    // outcome is the same as computing it (tests compare both).
    Eigen::VectorXd reach = Eigen::VectorXd::Zero(na);
    {
      double s = model.tool_offset.translation().norm();
      for (int i = na - 1; i >= 0; --i) {
        reach[i] = s;
        s += model.bodies[static_cast<size_t>(i)].parent_to_joint.translation().norm();
      }
    }
    const double cart_skip = opt.cartesian_prefilter ? model.cartesian.max_speed + opt.tolerance : -1.0;
    // One sample: torque, then Cartesian speed; offers what it finds.
    auto at = [&](double t) {
      traj.sample(t, q, qd, qdd);
      if (torque) {
        inverse_dynamics(model, ws, q.head(na), qd.head(na), qdd.head(na), tau, opt.payload_mass);
        for (int i = 0; i < na; ++i) {
          const double lim_i = model.limits.tau_max[i];
          if (std::abs(tau[i]) > lim_i + opt.torque_tolerance) {
            e.offer("torque", i, t, tau[i], lim_i);
            break;
          }
        }
      }
      if (cart && t <= c_end) {
        double bound = 0;
        for (int i = 0; i < na; ++i) bound += reach[i] * std::abs(qd[i]);
        if (n == na + 2) bound += qd.tail<2>().norm();
        if (bound * (1 + 1e-12) + 1e-12 <= cart_skip) return;  // torque was checked above
        jacobian(model, ws, q.head(na), J);
        Eigen::Vector3d v = J.topRows<3>() * qd.head(na);
        if (n == na + 2) v.head<2>() += qd.tail<2>();  // base translation carries the arm
        const double sp = v.norm();
        if (sp > model.cartesian.max_speed + opt.tolerance)
          e.offer("cartesian_speed", -1, t, sp, model.cartesian.max_speed);
      }
    };
    if (opt.earliest) {
      for (double t : times) {
        if (e.v && t > e.v->time) break;
        at(t);
      }
    } else {
      // Any violation will do: every stride-th sample first (a violation lasting a few samples
      // shows up there), then the rest; the same samples in all, so the same verdict.
      const size_t stride = static_cast<size_t>(std::max(1, opt.coarse_stride));
      for (size_t k = 0; k < times.size() && !e.v; k += stride) at(times[k]);
      for (size_t k = 0; k < times.size() && !e.v; ++k)
        if (k % stride != 0) at(times[k]);
    }
  }
  return e.v;
}

}  // namespace throwkit
