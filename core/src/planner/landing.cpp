// Landing: a release state flown to the box opening, the release state a trajectory produces, and
// the release window a trajectory tolerates (see planner.hpp).
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "throwkit/dof.hpp"
#include "throwkit/error.hpp"

#include "stages.hpp"

namespace throwkit {

namespace {
// The first time in [0, t_end] (s) at which the object's bounding sphere, flown from s0, touches
// the surface (shifted by `origin`), with the object centre then; NaN when it stays clear. The
// flight is stepped so consecutive samples are at most kFlightCheckStep apart (the distance
// flown, bounded by |v| t + g t^2 / 2 with g from the acceleration at release and 9.81 m/s^2).
double first_surface_contact(const FlightModel& flight, const ObjectModel& object, const MountingSurface& surface,
                             const Eigen::Vector3d& origin, const ObjectState& s0, double t_end,
                             Eigen::Vector3d& at) {
  const double r = object.bounding_radius();
  // The surface's solid lies below its top. A free flight's height rises, then falls (the
  // vertical velocity only decreases, with or without drag), so while it is above top + r before
  // its first descent through that height the sphere cannot touch the surface: step from there.
  const double top = surface.type == MountingSurface::Type::Plane
                         ? surface.height
                         : surface.box_center.z() + 0.5 * surface.box_size.z();
  double t0 = 0;
  ObjectState s = s0;
  if (s0.p.z() - origin.z() > top + r) {
    const double tc = flight.time_to_height(s0, origin.z() + top + r, t_end);
    if (!(tc > 0)) return NAN;  // never down to the surface's top before the opening height
    t0 = tc;
    s = flight.propagate(s0, t0);
  }
  const double span = t_end - t0;
  const double g = std::max(9.81, flight.acceleration(s).norm());
  const double path = s.v.norm() * span + 0.5 * g * span * span;
  const int steps = std::clamp(static_cast<int>(std::ceil(path / kFlightCheckStep)), 8, 100000);
  const double dt = span / steps;
  if (!flight.capabilities().closed_form) {
    // an integrated flight: one dense-output pass instead of `steps` integrations from rest
    std::vector<ObjectState> path_states(static_cast<std::size_t>(steps) + 1);
    flight.sample(s, dt, steps, path_states);
    for (int k = 0; k <= steps; ++k)
      if (surface_distance(surface, path_states[k].p - origin) < r) {
        at = path_states[k].p;
        return t0 + k * dt;
      }
    return NAN;
  }
  for (int k = 0; k <= steps; ++k) {
    if (k > 0) s = flight.propagate(s, dt);
    if (surface_distance(surface, s.p - origin) < r) {
      at = s.p;
      return t0 + k * dt;
    }
  }
  return NAN;
}
}  // namespace

LandingCheck check_landing(const FlightModel& flight, const ObjectModel& object, const TargetBox& box,
                           const Eigen::Vector3d& p, const Eigen::Vector3d& v, double tolerance,
                           const MountingSurface* surface, const Eigen::Vector3d& surface_origin) {
  LandingCheck c;
  c.margin = -std::numeric_limits<double>::infinity();
  const double t = flight.time_to_height({p, v}, box.center.z(), 10.0);
  if (!(t > 0)) return c;
  c.flight_time = t;
  c.landing = flight.propagate({p, v}, t).p;
  const Eigen::Vector2d d = c.landing.head<2>() - box.center.head<2>();
  const double cy = std::cos(box.yaw), sy = std::sin(box.yaw);
  const double dx = cy * d.x() + sy * d.y(), dy = -sy * d.x() + cy * d.y();  // box frame
  const double hx = 0.5 * box.size.x() - object.half_size() - tolerance;
  const double hy = 0.5 * box.size.y() - object.half_size() - tolerance;
  c.margin = std::min(hx - std::abs(dx), hy - std::abs(dy));
  c.in_box = c.margin >= 0;
  // Only a flight that would land in the box is flown against the surface: a miss is rejected
  // as a miss either way, and the tolerated-window search calls this for many releases that miss.
  if (surface && c.in_box) {
    c.surface_contact = first_surface_contact(flight, object, *surface, surface_origin, {p, v}, t, c.contact_point);
    if (!std::isnan(c.surface_contact)) c.in_box = false;
  }
  return c;
}

void release_state_at(const Setup& setup, RobotWorkspace& ws, const Trajectory& traj, double t,
                      Eigen::Vector3d& p, Eigen::Vector3d& v) {
  const RobotModel& m = setup.robot;
  const int na = m.dof(), n = traj.dofs();
  // fixed-capacity buffers (no allocation: the planner calls this per trajectory and per window sample)
  constexpr int kMax = kMaxDofs;
  if (n > kMax || na > kMax)
    throw Error("release_state_at: the trajectory has " + std::to_string(n) + " DoFs, more than kMaxDofs = " +
                std::to_string(kMax));
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1> q(n), qd(n), qdd(n);
  traj.sample(t, q, qd, qdd);
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, kMax> J(6, na);
  jacobian(m, ws, q.head(na), J);
  const Eigen::Vector3d off = ws.tool.linear() * setup.object.grasp.translation();
  p = ws.tool.translation() + off;
  v = J.topRows<3>() * qd.head(na) + (J.bottomRows<3>() * qd.head(na)).cross(off);
  if (m.base.present) {
    p.x() += q[na];
    p.y() += q[na + 1];
    v.x() += qd[na];
    v.y() += qd[na + 1];
  }
}

WindowResult tolerated_window(const Setup& setup, const Trajectory& traj, const TargetBox& box, double t_rel,
                              double req_begin, double req_end, double step, double tolerance) {
  RobotWorkspace ws(setup.robot);
  return planning::tolerated_window(setup, ws, traj, box, t_rel, req_begin, req_end, step, tolerance);
}

namespace planning {

int window_samples(double req_begin, double req_end, double step) {
  // 1e-9 below the ceiling: a window of exactly n steps has n + 1 samples whatever the rounding of
  // its ends (with the release time ~1 s, (t + w2) - (t - w1) is w1 + w2 only to ~1e-16, and the
  // plain ceiling turned 50 steps into 51 for some release times)
  return std::max(2, static_cast<int>(std::ceil((req_end - req_begin) / step - 1e-9)) + 1);
}

Eigen::Vector3d base_shift_at(const Setup& setup, const Trajectory& traj, double t) {
  const RobotModel& m = setup.robot;
  if (!m.base.present) return Eigen::Vector3d::Zero();
  constexpr int kMax = kMaxDofs;
  const int n = traj.dofs();
  if (n > kMax) throw Error("base_shift_at: the trajectory has " + std::to_string(n) + " DoFs, more than kMaxDofs");
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1> q(n), qd(n), qdd(n);
  traj.sample(t, q, qd, qdd);
  return {q[m.dof()], q[m.dof() + 1], 0.0};
}

WindowResult tolerated_window(const Setup& setup, RobotWorkspace& ws, const Trajectory& traj, const TargetBox& box,
                              double t_rel, double req_begin, double req_end, double step, double tolerance,
                              bool clamp_ends) {
  WindowResult w;
  Eigen::Vector3d p, v;
  double last_margin = -std::numeric_limits<double>::infinity();
  const double dur = traj.duration();
  auto inside = [&](double& t) {
    if (t >= 0 && t <= dur) return true;
    if (!clamp_ends || t < -1e-9 || t > dur + 1e-9) return false;
    t = std::clamp(t, 0.0, dur);
    return true;
  };
  // `surface`: whether in_box (the return value) must account for the mounting surface; the
  // landing point and margin do not depend on it
  auto lands = [&](double t, Eigen::Vector3d* at, bool surface = true) {
    if (!inside(t)) return false;
    release_state_at(setup, ws, traj, t, p, v);
    LandingCheck c = check_landing(*setup.flight, setup.object, box, p, v, tolerance,
                                   surface ? &setup.config.env.mounting : nullptr, base_shift_at(setup, traj, t));
    last_margin = c.margin;
    if (at) *at = c.landing;
    return c.in_box;
  };
  w.begin = w.end = t_rel;
  if (!lands(t_rel, nullptr)) return w;
  // search up to the required window plus as much again, so the report shows the real extent
  const double reach = std::max({t_rel - req_begin, req_end - t_rel, 0.0}) * 2 + step;
  for (double t = t_rel - step; t >= t_rel - reach - 1e-12 && lands(t, nullptr); t -= step) w.begin = t;
  for (double t = t_rel + step; t <= t_rel + reach + 1e-12 && lands(t, nullptr); t += step) w.end = t;
  // landing spread across the required window (whether or not it is tolerated)
  std::vector<Eigen::Vector3d> pts;
  const int k = window_samples(req_begin, req_end, step);
  for (int i = 0; i < k; ++i) {
    double t = req_begin + (req_end - req_begin) * i / (k - 1);
    if (!inside(t)) continue;
    Eigen::Vector3d at;
    lands(t, &at, false);  // only the landing point and margin are used here
    pts.push_back(at);
    w.min_margin = pts.size() == 1 ? last_margin : std::min(w.min_margin, last_margin);
  }
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j) w.spread = std::max(w.spread, (pts[i] - pts[j]).norm());
  return w;
}

bool window_margin_below(const Setup& setup, RobotWorkspace& ws, const Trajectory& traj, const TargetBox& box,
                         double req_begin, double req_end, double step, double tolerance, double threshold) {
  const double dur = traj.duration();
  const int k = window_samples(req_begin, req_end, step);
  Eigen::Vector3d p, v;
  auto below = [&](int i) {
    double t = req_begin + (req_end - req_begin) * i / (k - 1);
    if (t < -1e-9 || t > dur + 1e-9) return false;
    t = std::clamp(t, 0.0, dur);
    release_state_at(setup, ws, traj, t, p, v);
    // the margin does not depend on the surface (only in_box does)
    return check_landing(*setup.flight, setup.object, box, p, v, tolerance, nullptr, base_shift_at(setup, traj, t))
               .margin < threshold;
  };
  // the window's ends first: the landing drifts most there
  if (below(0) || below(k - 1)) return true;
  for (int i = 1; i < k - 1; ++i)
    if (below(i)) return true;
  return false;
}

}  // namespace planning
}  // namespace throwkit
