// Landing: a release state flown to the box opening, the release state a trajectory produces, and
// the release window a trajectory tolerates (see planner.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "throwkit/dof.hpp"
#include "throwkit/error.hpp"

#include "stages.hpp"

namespace throwkit {

LandingCheck check_landing(const FlightModel& flight, const ObjectModel& object, const TargetBox& box,
                           const Eigen::Vector3d& p, const Eigen::Vector3d& v, double tolerance) {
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

WindowResult tolerated_window(const Setup& setup, RobotWorkspace& ws, const Trajectory& traj, const TargetBox& box,
                              double t_rel, double req_begin, double req_end, double step, double tolerance) {
  WindowResult w;
  Eigen::Vector3d p, v;
  double last_margin = -std::numeric_limits<double>::infinity();
  auto lands = [&](double t, Eigen::Vector3d* at) {
    if (t < 0 || t > traj.duration()) return false;
    release_state_at(setup, ws, traj, t, p, v);
    LandingCheck c = check_landing(*setup.flight, setup.object, box, p, v, tolerance);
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
  const int k = std::max(2, static_cast<int>(std::ceil((req_end - req_begin) / step)) + 1);
  for (int i = 0; i < k; ++i) {
    double t = req_begin + (req_end - req_begin) * i / (k - 1);
    if (t < 0 || t > traj.duration()) continue;
    Eigen::Vector3d at;
    lands(t, &at);
    pts.push_back(at);
    w.min_margin = pts.size() == 1 ? last_margin : std::min(w.min_margin, last_margin);
  }
  for (size_t i = 0; i < pts.size(); ++i)
    for (size_t j = i + 1; j < pts.size(); ++j) w.spread = std::max(w.spread, (pts[i] - pts[j]).norm());
  return w;
}

}  // namespace planning
}  // namespace throwkit
