#include "throwkit/planner.hpp"

#include <Eigen/QR>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

PlannerOptions load_planner_options(const Config& config) {
  PlannerOptions o;
  YamlReader r(config.planner, config.file, "planner");
  const std::string cost = r.get_string("cost", "duration");
  if (cost == "duration") o.cost = PlannerOptions::Cost::ShortestDuration;
  else if (cost == "margin") o.cost = PlannerOptions::Cost::LargestMargin;
  else r.fail("cost", "unknown cost '" + cost + "'; expected duration or margin");
  o.exhaustive = r.get_bool("exhaustive", o.exhaustive);
  o.max_trajectories = r.get_int("max_trajectories", o.max_trajectories, 1, 1000000);
  o.dt = r.get_double_in("dt", o.dt, 1e-4, 0.1);
  o.cartesian_limit = r.get_bool("cartesian_limit", o.cartesian_limit);
  o.retime_for_cartesian = r.get_bool("retime_for_cartesian", o.retime_for_cartesian);
  o.robust = r.get_bool("robust", o.robust);
  o.window_step = r.get_double_in("window_step", o.window_step, 1e-4, 0.05);
  o.landing_tolerance = r.get_double_in("landing_tolerance", o.landing_tolerance, 0.0, 0.5);
  o.verify.dt = r.get_double_in("verify_dt", o.verify.dt, 1e-5, 0.05);
  r.finish();
  return o;
}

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

ThrowQuery checked_query(const RobotModel& m, const ThrowQuery& query) {
  const int n = m.total_dof();
  require_finite(query.box.center, "target");
  if (query.current.q.size() != n)
    throw Error("current state has " + std::to_string(query.current.q.size()) + " joint positions, the robot has " +
                std::to_string(n) + " DoFs");
  ThrowQuery q = query;
  JointState& current = q.current;
  if (current.qd.size() == 0) current.qd = Eigen::VectorXd::Zero(n);
  if (current.qdd.size() == 0) current.qdd = Eigen::VectorXd::Zero(n);
  if (current.qd.size() != n || current.qdd.size() != n)
    throw Error("current state velocity/acceleration must have " + std::to_string(n) + " entries");
  require_finite(current.q, "current q");
  require_finite(current.qd, "current qd");
  require_finite(current.qdd, "current qdd");
  check_joint_positions(m, current.q.head(m.dof()), "current state");
  return q;
}

double min_time_double_integrator(double x0, double v0, double x1, double v1, double V, double A) {
  if (!(V > 0) || !(A > 0) || !(std::abs(v0) <= V) || !(std::abs(v1) <= V)) return 0;
  // Profiles "up then down" (s = +1) and its mirror (s = -1): accelerate at s A to the peak
  // velocity s vp, cruise there if |vp| would pass V, decelerate to v1. In the mirrored frame
  // (d, v0, v1 times s) the peak vp solves vp^2 = A d + (v0^2 + v1^2) / 2 with vp >= max(v0, v1).
  double best = std::numeric_limits<double>::infinity();
  for (double s : {1.0, -1.0}) {
    const double d = s * (x1 - x0), a = s * v0, b = s * v1;
    const double r2 = A * d + 0.5 * (a * a + b * b);
    if (r2 < 0) continue;
    const double r = std::sqrt(r2), lo = std::max(a, b);
    for (double vp : {-r, r}) {
      if (vp < lo) continue;
      double T;
      if (vp <= V) T = (2 * vp - a - b) / A;
      else T = (2 * V - a - b) / A + (d - (2 * V * V - a * a - b * b) / (2 * A)) / V;
      best = std::min(best, T);
    }
  }
  return std::isfinite(best) ? best : 0.0;
}

double duration_lower_bound(const JointState& start, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd, const KinematicLimits& lim) {
  double lb = 0;
  for (int i = 0; i < lim.dofs(); ++i) {
    lb = std::max(lb, std::abs(q[i] - start.q[i]) / lim.qd_max[i]);
    lb = std::max(lb, std::abs(qd[i] - start.qd[i]) / lim.qdd_max[i]);
    lb = std::max(lb, min_time_double_integrator(start.q[i], start.qd[i], q[i], qd[i], lim.qd_max[i], lim.qdd_max[i]));
  }
  // rounding: never above the exact minimum
  return std::max(0.0, lb * (1 - 1e-9) - 1e-12);
}

void release_state_at(const Setup& setup, RobotWorkspace& ws, const Trajectory& traj, double t,
                      Eigen::Vector3d& p, Eigen::Vector3d& v) {
  const RobotModel& m = setup.robot;
  const int na = m.dof(), n = traj.dofs();
  // fixed-capacity buffers (no allocation: the planner calls this per trajectory and per window sample)
  constexpr int kMax = 32;
  if (n > kMax || na > kMax) throw Error("release_state_at: more than 32 DoFs");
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
  WindowResult w;
  RobotWorkspace ws(setup.robot);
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

Planner::Planner(const Setup& setup, PlannerOptions options)
    : setup_(setup), opt_(std::move(options)), limits_(kinematic_limits(setup.robot)) {
  if (!setup_.flight || !setup_.trajectory || !setup_.effector)
    throw Error("planner: the setup has no flight, trajectory or effector plugin loaded");
  bool proposes = false;
  for (const auto& f : setup_.feasibility) proposes |= f->capabilities().proposes;
  // A static (pneumatic) release plans its own pose; moving releases need proposals.
  if (!proposes && !setup_.effector->capabilities().static_release)
    throw Error(setup_.config.file + ": plugins.feasibility: no plugin that proposes candidates "
                "(add e.g. {alias: feasibility/hedgehog})");
}

ThrowQuery Planner::make_query(const Eigen::Vector3d& target, const Eigen::VectorXd& start) const {
  const RobotModel& m = setup_.robot;
  ThrowQuery q;
  q.box = setup_.config.env.box;
  q.box.center = target;
  q.current = JointState::zeros(m.total_dof());
  if (start.size()) {
    if (start.size() != m.dof() && start.size() != m.total_dof())
      throw Error("start state has " + std::to_string(start.size()) + " values, expected " +
                  std::to_string(m.dof()) + (m.base.present ? " or " + std::to_string(m.total_dof()) : ""));
    q.current.q.head(start.size()) = start;
  } else if (!setup_.config.start_q.empty()) {
    for (int i = 0; i < m.dof(); ++i) q.current.q[i] = setup_.config.start_q[i];
  } else {
    q.current.q.head(m.dof()) = 0.5 * (m.limits.q_min + m.limits.q_max);
  }
  if (m.base.present) q.base_pose = Eigen::Vector3d::Zero();
  return q;
}

std::pair<double, double> Planner::reachable_distance_range(const ThrowQuery& query) const {
  const double az = std::atan2(query.box.center.y(), query.box.center.x());
  // The grid 0.2, 0.25, ..., 3.0 m (accumulated as before, so the same values); the range is its
  // first and its last reachable point. At a fixed height and azimuth the reachable distances form
  // one interval (a throw reaches every distance between two it reaches), so each end is found
  // coarse to fine: every 5th grid point from that end inwards until one is reachable, then the
  // 4 points before it (about 15 proposals instead of up to 57).
  double grid[64];
  int ng = 0;
  for (double d = 0.2; d <= 3.0 + 1e-9 && ng < 64; d += 0.05) grid[ng++] = d;
  auto reachable = [&](double d) {
    ThrowQuery q = query;
    q.box.center = Eigen::Vector3d(d * std::cos(az), d * std::sin(az), query.box.center.z());
    for (const auto& f : setup_.feasibility) {
      if (!f->capabilities().proposes) continue;
      if (!f->propose(q).candidates.empty()) return true;
    }
    return false;
  };
  // first reachable index in [lo, hi] scanning in direction dir (+1 up, -1 down), -1 if none
  auto scan = [&](int from, int to, int dir) {
    const int coarse = 5;
    int prev = from - dir;  // last coarse point known unreachable
    for (int i = from; dir > 0 ? i <= to : i >= to; i += dir * coarse) {
      if (!reachable(grid[i])) {
        prev = i;
        continue;
      }
      for (int k = prev + dir; k != i; k += dir)  // refine between the last miss and this hit
        if (reachable(grid[k])) return k;
      return i;
    }
    // the points after the last coarse one
    for (int k = prev + dir; dir > 0 ? k <= to : k >= to; k += dir)
      if (reachable(grid[k])) return k;
    return -1;
  };
  const int first = scan(0, ng - 1, +1);
  if (first < 0) return {-1.0, -1.0};
  int last = first < ng - 1 ? scan(ng - 1, first + 1, -1) : -1;
  if (last < 0) last = first;
  return {grid[first], grid[last]};
}

namespace {
// Counts rejected candidates into ThrowPlan::rejections: one record per (stage, source, quantity,
// part), in order of first occurrence, holding the first rejection of its kind.
class RejectionTally {
 public:
  explicit RejectionTally(std::vector<RejectionCount>& out) : out_(out) {}
  /// Counts one rejection; `detail()` (returning the human-readable text) is only called for the
  /// first rejection of its kind.
  template <class F>
  void add(Stage stage, Quantity quantity, MotionPart part, std::string_view source, int joint, double time,
           F&& detail) {
    for (RejectionCount& r : out_)
      if (r.first.stage == stage && r.first.quantity == quantity && r.first.part == part && r.first.source == source) {
        ++r.count;
        return;
      }
    out_.push_back({Rejection{stage, quantity, part, joint, time, std::string(source), detail()}, 1});
  }

 private:
  std::vector<RejectionCount>& out_;
};

// The name of a rejection's kind in the infeasible reason ("landing check", "verifier [torque in
// the window]", a checking plugin's alias, ...).
std::string rejection_label(const Rejection& r) {
  switch (r.stage) {
    case Stage::filter:
      return r.quantity == Quantity::size       ? "size check"
             : r.quantity == Quantity::position ? "joint position limits"
                                                : "joint velocity limits";
    case Stage::trajectory: {
      if (r.part == MotionPart::none) return "trajectory generation";
      std::string part(to_string(r.part));
      if (r.part == MotionPart::window)
        part += r.quantity == Quantity::cartesian_speed ? " cartesian speed"
                : r.quantity == Quantity::acceleration  ? " acceleration"
                : r.quantity == Quantity::position      ? " position limits"
                                                        : " velocity limits";
      return "trajectory generation [" + part + "]";
    }
    case Stage::landing: return "landing check";
    case Stage::verification:
      if (r.part == MotionPart::none) return "verifier";
      return "verifier [" + std::string(to_string(r.quantity)) + " in the " + std::string(to_string(r.part)) + "]";
    default: return r.source;
  }
}

// "N rejected by <label> (first: <detail>)" per label, in label order, "; "-separated: the counts
// of every record with that label and the detail of the first of them.
std::string rejection_reason(const std::vector<RejectionCount>& rejections) {
  std::map<std::string, std::pair<int, const std::string*>> by_label;
  for (const RejectionCount& r : rejections) {
    auto [it, fresh] = by_label.try_emplace(rejection_label(r.first), 0, &r.first.detail);
    it->second.first += r.count;
  }
  std::ostringstream os;
  bool first = true;
  for (const auto& [label, e] : by_label) {
    os << (first ? "" : "; ") << e.first << " rejected by " << label << " (first: " << *e.second << ")";
    first = false;
  }
  return os.str();
}

// The status of a query whose candidates were all rejected: budget_exhausted when the trajectory
// budget left candidates untried, else the furthest stage a candidate reached (a checking plugin,
// then the limits of trajectory generation or verification, then the landing check; only the
// release-state filters: the limits).
PlanStatus none_verified_status(const std::vector<RejectionCount>& rejections, bool budget_hit) {
  if (budget_hit) return PlanStatus::budget_exhausted;
  bool check = false, limits = false, landing = false;
  for (const RejectionCount& r : rejections) {
    check |= r.first.stage == Stage::check;
    limits |= r.first.stage == Stage::trajectory || r.first.stage == Stage::verification;
    landing |= r.first.stage == Stage::landing;
  }
  if (check) return PlanStatus::none_collision_free;
  if (limits) return PlanStatus::none_within_limits;
  if (landing) return PlanStatus::none_landing;
  return PlanStatus::none_within_limits;
}

const std::string kGravityFollowing = "planner/gravity_following";  // source of window rejections

std::string fmt(double v, int prec = 3) {
  std::ostringstream os;
  os.precision(prec);
  os << std::fixed << v;
  return os.str();
}
}  // namespace

namespace {
// Delay-robust release: approach the state the object would have had `w1` before release if it
// had been flying, follow its free-flight arc through the release until `w2` after (tool point
// acceleration = gravity, from J qdd = a - Jdot qd), then brake. Every release in the window
// leaves the object on the same flight.
// The result: the motion, or the part whose construction failed with result.quantity and
// result.failing_dof naming what broke (the generator's own for the approach and the braking).
struct RobustMotion {
  TrajectoryResult result;
  MotionPart part = MotionPart::none;
};

RobustMotion fail_window(TrajectoryStatus status, Quantity quantity, int dof, std::string reason) {
  RobustMotion m;
  m.part = MotionPart::window;
  m.result.status = status;
  m.result.quantity = quantity;
  m.result.failing_dof = dof;
  m.result.reason = std::move(reason);
  return m;
}

RobustMotion gravity_following(const Setup& setup, const KinematicLimits& lim, const ThrowCandidate& c,
                               const JointState& start, double w1n, double w2n, double box_z) {
  RobustMotion out;
  const RobotModel& m = setup.robot;
  const int na = m.dof(), n = m.total_dof();
  RobotWorkspace ws(m);
  const Eigen::Vector3d off_tool = setup.object.grasp.translation();
  auto point_jacobian = [&](const Eigen::VectorXd& q) {
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, na);
    jacobian(m, ws, q, J);
    const Eigen::Vector3d off = ws.tool.linear() * off_tool;
    Eigen::Matrix<double, 3, Eigen::Dynamic> Jp = J.topRows<3>();
    for (int k = 0; k < na; ++k) Jp.col(k) += J.block<3, 1>(3, k).cross(off);
    return Jp;
  };
  const Eigen::VectorXd qa = c.q.head(na);
  const Eigen::Matrix<double, 3, Eigen::Dynamic> Jp = point_jacobian(qa);
  // The object's acceleration in flight at the release state (gravity, plus drag if the flight
  // model has it): the tool point follows it through the window.
  const Eigen::Vector3d p_rel = ws.tool.translation() + ws.tool.linear() * off_tool;
  const Eigen::Vector3d v_rel = Jp * c.qd.head(na);
  Eigen::Vector3d p_obj = p_rel, v_obj = v_rel;  // world: plus the mobile base's motion
  if (m.base.present) {
    p_obj.head<2>() += c.q.segment<2>(na);
    v_obj.head<2>() += c.qd.segment<2>(na);
  }
  const Eigen::Vector3d a_des = setup.flight->acceleration({p_obj, v_obj});
  // Window placement. The required window is [-w1n, w2n] around the nominal release, but any state
  // on the arc is as good a "release" as the candidate's: the window may sit at [s - w1n, s + w2n]
  // around the candidate state (nominal release at tau = s). The arc's speed |v + a tau| is convex
  // in tau, least at the apex tau* = -v.a/|a|^2; over a 100 ms window at g the vertical velocity
  // changes by 0.98 m/s, so a release rising at vz leaves the window start up to ~0.5 m/s faster.
  // When the peak at s = 0 would break the Cartesian speed cap (2 % margin: the approach's run-in
  // continues the arc backwards), centre the window on the apex, |s| <= 50 ms (the constant joint
  // acceleration drifts off the arc with the cube of the distance from the candidate state).
  const double cap = m.cartesian.max_speed > 0 ? 0.98 * m.cartesian.max_speed : std::numeric_limits<double>::infinity();
  auto arc_peak = [&](double s) {
    return std::max((v_rel + a_des * (s - w1n)).norm(), (v_rel + a_des * (s + w2n)).norm());
  };
  double shift = 0;
  if (arc_peak(0) > cap && a_des.squaredNorm() > 0)
    shift = std::clamp(-v_rel.dot(a_des) / a_des.squaredNorm() - 0.5 * (w2n - w1n), -0.05, 0.05);
  if (arc_peak(shift) > cap)
    return fail_window(TrajectoryStatus::dynamic_limits, Quantity::cartesian_speed, -1,
                       "window cartesian speed: the arc reaches " + std::to_string(arc_peak(shift)) +
                           " m/s in the window > 98 % of the cap " + std::to_string(m.cartesian.max_speed) + " m/s");
  const double w1 = w1n - shift, w2 = w2n + shift;  // the window around the candidate state
  // Joint motion through the window for a release joint velocity qd (Jp qd = v_rel): the least
  // acceleration relative to each joint's limit, qdd = D y with y the minimum-norm solution of
  // (Jp D) y = a - Jdot(qd) qd, D = diag(qdd_max) (the smallest sum of squared limit ratios).
  //
  // Where the exact arc needs more than the joints can give, the tool may deviate from it along
  // the iso-landing direction n: the landing point's derivative with respect to the release time
  // is L_p v + L_v a (L_p, L_v: landing Jacobians w.r.t. release position and velocity), which is
  // zero on the arc (a = a_des), so a = a_des + lambda n with L_v n = 0 keeps it zero to first
  // order. The tolerated window is then measured by flying releases, as for every plan.
  const Eigen::VectorXd dscale = lim.qdd_max.head(na);
  const Eigen::MatrixXd A7 = Jp * dscale.asDiagonal();
  Eigen::Vector3d n_iso = Eigen::Vector3d::Zero();
  {
    auto landing = [&](const Eigen::Vector3d& v, Eigen::Vector2d& xy) {
      const double t = setup.flight->time_to_height({p_obj, v}, box_z, 10.0);
      if (!(t > 0)) return false;
      xy = setup.flight->propagate({p_obj, v}, t).p.head<2>();
      return true;
    };
    Eigen::Matrix<double, 2, 3> Lv;
    Eigen::Vector2d l0 = Eigen::Vector2d::Zero(), l1 = Eigen::Vector2d::Zero();
    bool ok = landing(v_obj, l0);
    for (int k = 0; k < 3 && ok; ++k) {
      Eigen::Vector3d dv = v_obj;
      dv[k] += 1e-4;
      ok = landing(dv, l1);
      Lv.col(k) = (l1 - l0) / 1e-4;
    }
    if (ok) {
      const Eigen::Vector3d cr = Lv.row(0).transpose().cross(Lv.row(1).transpose());
      if (cr.norm() > 1e-12) n_iso = cr.normalized();
    }
  }
  const double lambda_ref = 10.0;  // m/s^2 of deviation counted like one joint at its limit
  Eigen::MatrixXd A8(3, na + 1);
  A8 << A7, -n_iso / lambda_ref;
  // min max_i |y_i| subject to A y = b (A: 3 x k), exactly: the LP's optimum lies at a vertex,
  // where at least k - 2 entries sit at +-t; enumerate the two free entries and the others' signs
  // (a 3x3 solve each) and keep the smallest feasible t. Falls back to the minimum 2-norm solution.
  auto minmax = [](const Eigen::MatrixXd& A, const Eigen::Vector3d& b) -> Eigen::VectorXd {
    const int k = static_cast<int>(A.cols());
    Eigen::VectorXd best = A.completeOrthogonalDecomposition().solve(b);
    double best_t = best.cwiseAbs().maxCoeff();
    Eigen::VectorXd y(k);
    for (int f1 = 0; f1 < k; ++f1)
      for (int f2 = f1 + 1; f2 < k; ++f2)
        for (int mask = 0; mask < (1 << (k - 2)); ++mask) {
          Eigen::Vector3d sum = Eigen::Vector3d::Zero();
          for (int i = 0, bit = 0; i < k; ++i) {
            if (i == f1 || i == f2) continue;
            sum += ((mask >> bit++) & 1 ? 1.0 : -1.0) * A.col(i);
          }
          Eigen::Matrix3d M;
          M << sum, A.col(f1), A.col(f2);
          const double det = M.determinant();
          if (std::abs(det) < 1e-12) continue;
          const Eigen::Vector3d x = M.inverse() * b;
          const double t = x[0];
          if (!(t >= 0) || t >= best_t || std::abs(x[1]) > t * (1 + 1e-9) || std::abs(x[2]) > t * (1 + 1e-9))
            continue;
          for (int i = 0, bit = 0; i < k; ++i) {
            if (i == f1) y[i] = x[1];
            else if (i == f2) y[i] = x[2];
            else y[i] = ((mask >> bit++) & 1 ? 1.0 : -1.0) * t;
          }
          if ((A * y - b).norm() > 1e-9 * (1 + b.norm())) continue;
          best = y;
          best_t = t;
        }
    return best;
  };
  const double h = 1e-6;
  // Least 2-norm of the limit ratios when that stays within the limits (smallest accelerations
  // overall); otherwise the least largest ratio on the exact arc, then with the iso-landing
  // deviation (`exact` = false: the cheap 2-norm forms, for the search below).
  const auto solve7 = A7.completeOrthogonalDecomposition();
  const auto solve8 = A8.completeOrthogonalDecomposition();
  auto accel_for = [&](const Eigen::VectorXd& qda, bool exact) -> Eigen::VectorXd {
    const Eigen::Vector3d jdot_qd =
        (point_jacobian(qa + h * qda) - point_jacobian(qa - h * qda)) / (2 * h) * qda;
    const Eigen::Vector3d b = a_des - jdot_qd;
    Eigen::VectorXd y = solve7.solve(b);
    const bool iso = n_iso.squaredNorm() > 0;
    if (y.cwiseAbs().maxCoeff() <= 1 || !exact) {
      if (y.cwiseAbs().maxCoeff() > 1 && iso) y = solve8.solve(b).head(na);
      return dscale.asDiagonal() * y;
    }
    // Exact: the interval of each joint's acceleration that keeps it, and the velocity and
    // position at both window ends, within the limits; centre c, half-width r; qdd = c + r x with
    // the least max |x_i| (<= 1: every bound holds).
    Eigen::VectorXd lo = -lim.qdd_max.head(na), hi = lim.qdd_max.head(na);
    bool empty = false;
    for (int i = 0; i < na; ++i) {
      const double q0 = c.q[i], v0 = qda[i], vm = lim.qd_max[i];
      if (w2 > 1e-9) {
        lo[i] = std::max({lo[i], (-vm - v0) / w2, 2 * (lim.q_min[i] - q0 - v0 * w2) / (w2 * w2)});
        hi[i] = std::min({hi[i], (vm - v0) / w2, 2 * (lim.q_max[i] - q0 - v0 * w2) / (w2 * w2)});
      }
      if (w1 > 1e-9) {
        lo[i] = std::max({lo[i], (v0 - vm) / w1, 2 * (lim.q_min[i] - q0 + v0 * w1) / (w1 * w1)});
        hi[i] = std::min({hi[i], (v0 + vm) / w1, 2 * (lim.q_max[i] - q0 + v0 * w1) / (w1 * w1)});
      }
      if (!(hi[i] - lo[i] > 1e-9)) empty = true;
    }
    if (empty) return dscale.asDiagonal() * minmax(A7, b);
    const Eigen::VectorXd cen = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    const Eigen::MatrixXd Ar = Jp * half.asDiagonal();
    const Eigen::Vector3d rhs = b - Jp * cen;
    Eigen::VectorXd x = minmax(Ar, rhs);
    if (x.cwiseAbs().maxCoeff() > 1 && iso) {
      Eigen::MatrixXd Ar8(3, na + 1);
      Ar8 << Ar, -n_iso / lambda_ref;
      x = minmax(Ar8, rhs).head(na);
    }
    return cen + half.cwiseProduct(x);
  };
  // Score of a release joint velocity: the largest ratio to its limit of the window's joint
  // accelerations and end velocities, and (penalised) how far the window, the run-up into it and
  // the braking after it (at full deceleration, 25 % allowance for the jerk ramp) leave the joint
  // ranges. <= 1 with no penalty: the window's limits hold.
  struct Motion {
    Eigen::VectorXd qd, qdd;
    double ratio = std::numeric_limits<double>::infinity(), pos = std::numeric_limits<double>::infinity();
    double score() const { return ratio + 20 * std::max(0.0, pos); }
  };
  auto evaluate = [&](const Eigen::VectorXd& qda, bool exact) {
    Motion mo;
    mo.qd = Eigen::VectorXd::Zero(n);
    mo.qd.head(na) = qda;
    if (n > na) mo.qd.tail(n - na) = c.qd.tail(n - na);
    mo.qdd = Eigen::VectorXd::Zero(n);
    mo.qdd.head(na) = accel_for(qda, exact);
    mo.ratio = 0;
    mo.pos = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < n; ++i) {
      const double dd = mo.qdd[i], a0 = mo.qd[i] - dd * w1, b0 = mo.qd[i] + dd * w2;
      mo.ratio = std::max({mo.ratio, std::abs(dd) / lim.qdd_max[i], std::abs(a0) / lim.qd_max[i],
                           std::abs(b0) / lim.qd_max[i]});
      const double qa0 = c.q[i] - mo.qd[i] * w1 + 0.5 * dd * w1 * w1;
      const double qb0 = c.q[i] + mo.qd[i] * w2 + 0.5 * dd * w2 * w2;
      double lo = std::min(qa0, qb0), hi = std::max(qa0, qb0);
      if (dd != 0) {
        const double tau = -mo.qd[i] / dd;
        if (tau > -w1 && tau < w2) {
          const double e = c.q[i] + mo.qd[i] * tau + 0.5 * dd * tau * tau;
          lo = std::min(lo, e);
          hi = std::max(hi, e);
        }
      }
      const double run = 1.25 * a0 * a0 / (2 * lim.qdd_max[i]), stop = 1.25 * b0 * b0 / (2 * lim.qdd_max[i]);
      lo = std::min({lo, a0 > 0 ? qa0 - run : qa0, b0 < 0 ? qb0 - stop : qb0});
      hi = std::max({hi, a0 < 0 ? qa0 + run : qa0, b0 > 0 ? qb0 + stop : qb0});
      mo.pos = std::max(mo.pos, std::max(lim.q_min[i] - lo, hi - lim.q_max[i]) / (lim.q_max[i] - lim.q_min[i]));
    }
    return mo;
  };
  // The release velocity fixes only Jp qd; its null space (na - 3 dimensions) is free. Search it
  // (compass search in joint velocities scaled by their limits) from the weighted minimum-norm
  // solution and from the proposer's qd (which sits on the velocity zonotope's facet, i.e. at the
  // joint velocity limits, and so tends to need large centripetal corrections), keep the best.
  const Eigen::VectorXd vscale = lim.qd_max.head(na);
  const Eigen::MatrixXd Jv = Jp * vscale.asDiagonal();
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(Jv, Eigen::ComputeFullV);
  const Eigen::MatrixXd null_basis = svd.matrixV().rightCols(na - 3);  // scaled coordinates
  const Eigen::VectorXd u_min = Jv.completeOrthogonalDecomposition().solve(v_rel);
  const Eigen::VectorXd u_cand = c.qd.head(na).cwiseQuotient(vscale);
  Motion best = evaluate(c.qd.head(na), true);
  for (const Eigen::VectorXd& u0 : {u_min, u_cand}) {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(na - 3);
    Motion cur = evaluate(vscale.asDiagonal() * (u0 + null_basis * z), false);
    for (double step = 0.25; step > 0.01; step *= 0.5) {
      bool improved = true;
      for (int it = 0; improved && it < 12; ++it) {
        improved = false;
        for (int k = 0; k < na - 3; ++k)
          for (double sgn : {1.0, -1.0}) {
            Eigen::VectorXd zt = z;
            zt[k] += sgn * step;
            Motion mt = evaluate(vscale.asDiagonal() * (u0 + null_basis * zt), false);
            if (mt.score() < cur.score() - 1e-9) {
              cur = std::move(mt);
              z = zt;
              improved = true;
            }
          }
      }
    }
    cur = evaluate(cur.qd.head(na), true);
    if (cur.score() < best.score()) best = std::move(cur);
  }
  const Eigen::VectorXd& qd_rel = best.qd;
  const Eigen::VectorXd& qdd = best.qdd;
  for (int i = 0; i < na; ++i)
    if (std::abs(qdd[i]) > lim.qdd_max[i])
      return fail_window(TrajectoryStatus::no_profile, Quantity::acceleration, i,
                         "window acceleration: joint " + std::to_string(i + 1) + " needs " + std::to_string(qdd[i]) +
                             " > limit " + std::to_string(lim.qdd_max[i]));
  auto state = [&](double tau) {
    JointState s;
    s.q = c.q + qd_rel * tau + 0.5 * qdd * tau * tau;
    s.qd = qd_rel + qdd * tau;
    s.qdd = qdd;
    return s;
  };
  const JointState sa = state(-w1), sb = state(w2);
  for (int i = 0; i < n; ++i) {
    double lo = std::min(sa.q[i], sb.q[i]), hi = std::max(sa.q[i], sb.q[i]);
    if (qdd[i] != 0) {
      const double tau = -qd_rel[i] / qdd[i];  // extremum of the quadratic
      if (tau > -w1 && tau < w2) {
        const double e = state(tau).q[i];
        lo = std::min(lo, e);
        hi = std::max(hi, e);
      }
    }
    if (lo < lim.q_min[i] || hi > lim.q_max[i] || std::abs(sa.qd[i]) > lim.qd_max[i] ||
        std::abs(sb.qd[i]) > lim.qd_max[i]) {
      const bool position = lo < lim.q_min[i] || hi > lim.q_max[i];
      return fail_window(position ? TrajectoryStatus::position_limits : TrajectoryStatus::no_profile,
                         position ? Quantity::position : Quantity::velocity, i,
                         std::string("window ") + (position ? "position" : "velocity") +
                             " limits: gravity-following window leaves the limits of joint " + std::to_string(i + 1));
    }
  }
  // The time-optimal joint approach can pass the tool's Cartesian speed cap mid-way (joints
  // synchronised in joint space, not along a Cartesian path); if it does, retry with lower joint
  // velocity limits (never below the window start's own velocities). The verifier checks the result.
  auto approach_peak = [&](const Trajectory& tr) {
    double peak = 0;
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, na);
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (double t = 0; t <= tr.duration(); t += 0.002) {
      tr.sample(t, q, qd, qdd);
      jacobian(m, ws, q.head(na), J);
      Eigen::Vector3d v = J.topRows<3>() * qd.head(na);
      if (n == na + 2) v.head<2>() += qd.tail<2>();
      peak = std::max(peak, v.norm());
    }
    return peak;
  };
  TrajectoryResult approach = setup.trajectory->generate({start, sa, false}, lim);
  if (approach.ok && m.cartesian.max_speed > 0) {
    for (double f : {0.75, 0.55, 0.4}) {
      if (approach_peak(approach.trajectory) <= 0.995 * m.cartesian.max_speed) break;
      KinematicLimits slow = lim;
      for (int i = 0; i < n; ++i) slow.qd_max[i] = std::max(f * lim.qd_max[i], 1.001 * std::abs(sa.qd[i]));
      TrajectoryResult r = setup.trajectory->generate({start, sa, false}, slow);
      if (!r.ok) break;
      r.compute_seconds += approach.compute_seconds;
      approach = std::move(r);
    }
  }
  if (!approach.ok) {
    out.result = std::move(approach);
    out.result.reason = "approach: to the window start: " + out.result.reason;
    out.part = MotionPart::approach;
    return out;
  }
  TrajectoryResult brake = setup.trajectory->generate({sb, sb, true}, lim);
  if (!brake.ok) {
    out.result = std::move(brake);
    out.result.reason = "braking: after the window: " + out.result.reason;
    out.part = MotionPart::braking;
    return out;
  }
  Trajectory window(n);
  for (int i = 0; i < n; ++i) window.append(i, JerkSegment{0.0, w1 + w2, sa.q[i], sa.qd[i], qdd[i], 0.0});
  window.set_times(w1n, w1 + w2);
  Trajectory t = approach.trajectory;
  const double t_rel = t.duration() + w1n;
  t.append_trajectory(window);
  t.append_trajectory(brake.trajectory);
  t.set_times(t_rel, t.duration());
  out.result.ok = true;
  out.result.status = TrajectoryStatus::ok;
  out.result.trajectory = std::move(t);
  out.result.compute_seconds = approach.compute_seconds + brake.compute_seconds;
  return out;
}
}  // namespace

ThrowPlan Planner::plan(const ThrowQuery& query) const {
  const auto t_start = Clock::now();
  const RobotModel& m = setup_.robot;
  const int n = m.total_dof();
  ThrowPlan plan;
  plan.box = query.box;
  plan.dt = opt_.dt;

  const ThrowQuery q = checked_query(m, query);
  const JointState& current = q.current;
  if (setup_.effector->capabilities().static_release) return setup_.effector->plan_static_release(setup_, q, opt_);

  // ---- proposals
  auto t0 = Clock::now();
  std::vector<ThrowCandidate> cands;
  std::string proposer_reason;
  for (const auto& f : setup_.feasibility) {
    if (!f->capabilities().proposes) continue;
    ProposalResult r = f->propose(q);
    for (auto& c : r.candidates) {
      c.source = f->alias();
      cands.push_back(std::move(c));
    }
    if (r.candidates.empty() && !r.reason.empty())
      proposer_reason += (proposer_reason.empty() ? "" : "; ") + f->alias() + ": " + r.reason;
  }
  plan.timing_ms["proposals"] = ms_since(t0);
  plan.candidates = static_cast<int>(cands.size());

  // ---- cheap filters: limits, sizes, landing in the box (the object's centre, flown forward)
  t0 = Clock::now();
  RejectionTally reasons(plan.rejections);
  bool budget_hit = false;  // max_trajectories left a candidate (or a re-timed variant) untried
  RobotWorkspace ws(m);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.dof());
  struct Scored {
    size_t idx;
    double bound, margin;
  };
  std::vector<Scored> order;
  for (size_t i = 0; i < cands.size(); ++i) {
    const auto& c = cands[i];
    if (c.q.size() != n || c.qd.size() != n) {
      reasons.add(Stage::filter, Quantity::size, MotionPart::none, "planner", -1, NAN,
                  [&] { return c.source + " gave " + std::to_string(c.q.size()) + " joints"; });
      continue;
    }
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      if (c.q[k] < limits_.q_min[k] - 1e-9 || c.q[k] > limits_.q_max[k] + 1e-9) {
        reasons.add(Stage::filter, Quantity::position, MotionPart::none, "planner", k, NAN,
                    [&] { return "joint " + std::to_string(k + 1) + " = " + fmt(c.q[k]); });
        ok = false;
      } else if (std::abs(c.qd[k]) > limits_.qd_max[k] + 1e-9) {
        reasons.add(Stage::filter, Quantity::velocity, MotionPart::none, "planner", k, NAN,
                    [&] { return "joint " + std::to_string(k + 1) + " qd = " + fmt(c.qd[k]); });
        ok = false;
      }
    }
    if (!ok) continue;
    order.push_back({i, duration_lower_bound(current, c.q, c.qd, limits_), 0.0});
  }
  plan.timing_ms["filters"] = ms_since(t0);

  if (order.empty() && cands.empty()) {
    plan.status = PlanStatus::no_candidate;
    plan.feasible = false;
    auto range = reachable_distance_range(q);
    const double dist = q.box.center.head<2>().norm();
    std::ostringstream os;
    os << "no throw candidate for target (" << fmt(q.box.center.x()) << ", " << fmt(q.box.center.y()) << ", "
       << fmt(q.box.center.z()) << "), " << fmt(dist, 2) << " m from the base: "
       << (proposer_reason.empty() ? "the proposers found none" : proposer_reason) << ". ";
    if (range.first < 0) os << "No distance is reachable at this height (" << fmt(q.box.center.z(), 2) << " m).";
    else os << "Reachable distances at this height and azimuth: " << fmt(range.first, 2) << " to " << fmt(range.second, 2) << " m.";
    plan.reason = os.str();
    plan.timing_ms["total"] = ms_since(t_start);
    return plan;
  }

  if (opt_.cost == PlannerOptions::Cost::ShortestDuration)
    std::stable_sort(order.begin(), order.end(), [](auto& a, auto& b) { return a.bound < b.bound; });
  else
    std::stable_sort(order.begin(), order.end(), [&](auto& a, auto& b) {
      return cands[a.idx].speed_margin > cands[b.idx].speed_margin;
    });

  // ---- trajectories, checks and verification, best-first
  double t_traj = 0, t_check = 0, t_verify = 0;
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  Trajectory best_traj;
  LandingCheck best_landing;
  // Required release window from the effector's delay window (command sent for the nominal delay).
  double d_nom = 0, d_min = 0, d_max = 0;
  setup_.effector->delay_window(d_nom, d_min, d_max);
  const double w1 = std::max(0.0, d_nom - d_min), w2 = std::max(0.0, d_max - d_nom);
  VerifyOptions vopt = opt_.verify;
  vopt.check_cartesian = opt_.cartesian_limit && m.cartesian.max_speed > 0;
  vopt.payload_mass = setup_.object.mass;
  vopt.earliest = false;  // the verdict is all the planner needs (and a true violation as the reason)
  // Full verification, then the checking plugins; rejections are tallied by stage.
  // `overshoot`: set to (tool speed found / cap) when the failure is the tool's Cartesian speed
  // before the release (what retime_for_cartesian retries), else 0.
  auto verify_and_check = [&](const ThrowCandidate& c, const Trajectory& traj, double t_rel,
                              double* overshoot = nullptr) -> bool {
    auto tt = Clock::now();
    auto viol = verify(traj, m, vopt);
    t_verify += ms_since(tt);
    if (overshoot)
      *overshoot = viol && viol->quantity == Quantity::cartesian_speed && viol->time < t_rel ? viol->value / viol->limit : 0.0;
    if (viol) {
      MotionPart part = MotionPart::none;
      if (opt_.robust)  // which part of the robust motion breaks the limit
        part = viol->time < t_rel - w1 - 1e-9   ? MotionPart::approach
               : viol->time > t_rel + w2 + 1e-9 ? MotionPart::braking
                                                : MotionPart::window;
      reasons.add(Stage::verification, viol->quantity, part, "verifier", viol->dof, viol->time,
                  [&] { return viol->message(); });
      return false;
    }
    tt = Clock::now();
    bool checks_ok = true;
    for (const auto& f : setup_.feasibility) {
      if (!f->capabilities().checks) continue;
      CheckResult cr = f->check(q, c, &traj);
      if (!cr.ok) {
        // checking plugins report collisions (CheckResult names no quantity)
        reasons.add(Stage::check, Quantity::collision, MotionPart::none, f->alias(), -1, cr.time,
                    [&] { return cr.reason; });
        checks_ok = false;
        break;
      }
    }
    t_check += ms_since(tt);
    return checks_ok;
  };
  // The candidate's trajectory (the configured generator; robust: the gravity-following window)
  // and its release state as the trajectory produces it, flown forward from the object's centre.
  // False, with the reason tallied, when either fails.
  // Re-timing for the Cartesian cap: level L scales the joint velocity limits by
  // retime_scale[L] (never below the candidate's release or the start velocities). After a
  // failure at level l with the tool at `overshoot` times the cap, the next level is the first
  // whose scale is within scale[l] / overshoot (tool speed roughly follows joint speed), else
  // the slowest; the exhaustive and the best-first loops use the same rule.
  const double retime_scale[4] = {1.0, 0.75, 0.55, 0.4};
  const int retime_levels = opt_.retime_for_cartesian && !opt_.robust && vopt.check_cartesian ? 3 : 0;
  auto next_level = [&](int level, double overshoot) {
    if (!(overshoot > 1) || level >= retime_levels) return -1;
    int L = level + 1;
    while (L < retime_levels && retime_scale[L] > retime_scale[level] / overshoot) ++L;
    return L;
  };
  auto level_limits = [&](const ThrowCandidate& c, int level) {
    KinematicLimits L = limits_;
    for (int i = 0; i < n; ++i)
      L.qd_max[i] = std::min(limits_.qd_max[i], std::max({retime_scale[level] * limits_.qd_max[i],
                                                          1.001 * std::abs(c.qd[i]), 1.001 * std::abs(current.qd[i])}));
    return L;
  };
  auto generate_and_land = [&](const ThrowCandidate& c, TrajectoryResult& res, LandingCheck& lc, int level = 0) -> bool {
    TrajectoryRequest req;
    req.start = current;
    req.target = {c.q, c.qd, Eigen::VectorXd::Zero(n)};
    req.braking = true;
    auto tt = Clock::now();
    MotionPart part = MotionPart::none;  // robust: the part of the construction that failed
    if (opt_.robust) {
      RobustMotion rm = gravity_following(setup_, limits_, c, current, w1, w2, q.box.center.z());
      res = std::move(rm.result);
      part = rm.part;
    } else {
      res = setup_.trajectory->generate(req, level ? level_limits(c, level) : limits_);
    }
    t_traj += ms_since(tt);
    ++plan.trajectories;
    if (!res.ok) {
      const std::string& source = part == MotionPart::window ? kGravityFollowing : setup_.trajectory->alias();
      reasons.add(Stage::trajectory, res.quantity, part, source, res.failing_dof, NAN, [&] { return res.reason; });
      return false;
    }
    Eigen::Vector3d p, v;
    release_state_at(setup_, ws, res.trajectory, res.trajectory.target_time(), p, v);
    lc = check_landing(*setup_.flight, setup_.object, q.box, p, v, opt_.landing_tolerance);
    if (!lc.in_box) {
      reasons.add(Stage::landing, Quantity::landing, MotionPart::none, "planner", -1, NAN, [&] {
        return "lands at (" + fmt(lc.landing.x()) + ", " + fmt(lc.landing.y()) + "), margin " + fmt(lc.margin) + " m";
      });
      return false;
    }
    return true;
  };
  // Best-first by duration (not exhaustive, not robust): trajectories are generated in order of
  // the duration lower bound and kept unverified in a queue by release time; the queue's shortest
  // one is verified once no candidate left can beat it (its bound is not below it). The first that
  // passes verification and the checks is the exhaustive planner's choice (least release time, the
  // first in candidate order among equal times), and only candidates that could win are verified.
  // A re-timed variant enters the queue ungenerated, keyed by a lower bound of its release time
  // (the failed variant's, or the duration bound under its slower limits), and is generated
  // when it reaches the front.
  const bool lazy = !opt_.exhaustive && !opt_.robust && opt_.cost == PlannerOptions::Cost::ShortestDuration;
  struct Generated {
    double t_rel;
    std::size_t pos, idx;
    Trajectory traj;
    LandingCheck lc;
    int level = 0;         // re-timing level
    bool pending = false;  // not generated yet: t_rel is a lower bound of its release time
  };
  auto later = [](const Generated& a, const Generated& b) {
    return a.t_rel != b.t_rel ? a.t_rel > b.t_rel : a.pos > b.pos;
  };
  std::vector<Generated> queue;
  for (std::size_t k = 0; lazy;) {
    const bool more = k < order.size() && plan.trajectories < opt_.max_trajectories;
    if (!queue.empty() && (!more || queue.front().t_rel <= order[k].bound)) {
      std::pop_heap(queue.begin(), queue.end(), later);
      Generated g = std::move(queue.back());
      queue.pop_back();
      if (g.pending) {  // a re-timed variant due: generate it now and queue it by its release time
        TrajectoryResult res;
        LandingCheck lc;
        budget_hit |= plan.trajectories >= opt_.max_trajectories;
        if (plan.trajectories < opt_.max_trajectories && generate_and_land(cands[g.idx], res, lc, g.level)) {
          const double t_rel = res.trajectory.target_time();
          queue.push_back({t_rel, g.pos, g.idx, std::move(res.trajectory), lc, g.level});
          std::push_heap(queue.begin(), queue.end(), later);
        }
        continue;
      }
      double overshoot = 0;
      if (!verify_and_check(cands[g.idx], g.traj, g.t_rel, &overshoot)) {
        // The slower variant's release time is not earlier (tighter limits): it waits in the
        // queue under this one's release time and is generated only if it comes to the front
        // (often a plan is found before).
        const int L = next_level(g.level, overshoot);
        if (L > 0) {
          const ThrowCandidate& c = cands[g.idx];
          const double key = std::max(g.t_rel, duration_lower_bound(current, c.q, c.qd, level_limits(c, L)));
          queue.push_back({key, g.pos, g.idx, Trajectory{}, LandingCheck{}, L, true});
          std::push_heap(queue.begin(), queue.end(), later);
        }
        continue;
      }
      best = static_cast<int>(g.idx);
      best_cost = g.t_rel;
      best_traj = std::move(g.traj);
      best_landing = g.lc;
      break;
    }
    if (!more) {
      budget_hit |= k < order.size();
      break;
    }
    const auto& s = order[k++];
    TrajectoryResult res;
    LandingCheck lc;
    if (!generate_and_land(cands[s.idx], res, lc)) continue;
    const double t_rel = res.trajectory.target_time();
    queue.push_back({t_rel, k - 1, s.idx, std::move(res.trajectory), lc});
    std::push_heap(queue.begin(), queue.end(), later);
  }
  // Otherwise (exhaustive, robust, or largest margin): candidates in order, each verified.
  for (const auto& s : order) {
    if (lazy) break;
    if (!opt_.exhaustive) {
      // robust by duration: best_cost = t_rel - 1e3 * covered, so this fires once the window is covered
      if (opt_.robust && opt_.cost == PlannerOptions::Cost::ShortestDuration && best >= 0 &&
          s.bound >= best_cost + 1e3)
        break;
      // largest margin: candidates come by speed margin, the first verified is taken; robust with
      // cost: margin compares every candidate (the least margin over the window)
      if (opt_.cost == PlannerOptions::Cost::LargestMargin && !opt_.robust && best >= 0) break;
      if (plan.trajectories >= opt_.max_trajectories) {
        budget_hit = true;
        break;
      }
    }
    const ThrowCandidate& c = cands[s.idx];
    TrajectoryResult res;
    LandingCheck lc;
    bool verified = false;
    for (int level = 0; level >= 0;) {
      if (level > 0 && !opt_.exhaustive && plan.trajectories >= opt_.max_trajectories) {
        budget_hit = true;
        break;
      }
      if (!generate_and_land(c, res, lc, level)) break;
      double overshoot = 0;
      verified = verify_and_check(c, res.trajectory, res.trajectory.target_time(), &overshoot);
      level = verified ? -1 : next_level(level, overshoot);
    }
    if (!verified) continue;
    const Trajectory& traj = res.trajectory;
    const double t_rel = traj.target_time();
    double cost = opt_.cost == PlannerOptions::Cost::ShortestDuration ? t_rel : -lc.margin;
    WindowResult win;
    if (opt_.robust) {
      // maximise the covered share of the required window; the duration breaks ties
      win = tolerated_window(setup_, traj, q.box, t_rel, t_rel - w1, t_rel + w2, opt_.window_step,
                             opt_.landing_tolerance);
      const double need = std::max(w1 + w2, 1e-9);
      const double covered = (std::min(win.end, t_rel + w2) - std::max(win.begin, t_rel - w1)) / need;
      // tie-break: the duration, or (cost: margin) the least in-box margin over the window's releases
      cost = -std::clamp(covered, 0.0, 1.0) * 1e3 +
             (opt_.cost == PlannerOptions::Cost::LargestMargin ? -win.min_margin : t_rel);
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = static_cast<int>(s.idx);
      best_traj = traj;
      best_landing = lc;
    }
  }
  plan.timing_ms["trajectories"] = t_traj;
  plan.timing_ms["verification"] = t_verify;
  plan.timing_ms["checks"] = t_check;

  if (best < 0) {
    plan.status = none_verified_status(plan.rejections, budget_hit);
    plan.feasible = false;
    plan.reason = std::to_string(cands.size()) + " candidates, none verified: " + rejection_reason(plan.rejections);
    plan.timing_ms["total"] = ms_since(t_start);
    return plan;
  }

  // ---- the plan
  plan.status = PlanStatus::ok;
  plan.feasible = true;
  plan.candidate = cands[best];
  plan.trajectory = best_traj;
  const double t_rel = best_traj.target_time();
  JointState rel = best_traj.state_at(t_rel);
  plan.release.time = t_rel;
  plan.release.q = rel.q;
  plan.release.qd = rel.qd;
  plan.release.window_begin = plan.release.window_end = t_rel;
  release_state_at(setup_, ws, best_traj, t_rel, plan.release.position, plan.release.velocity);
  plan.release.gravity_following = opt_.robust;
  plan.predicted_landing = best_landing.landing;
  plan.command = setup_.effector->release_command(t_rel, plan.candidate);
  if (plan.command.command_time < 0) {
    // The release command must go out before the motion could start. From rest, hold the start
    // state that long first (a valid trajectory piece); while moving, that is impossible.
    const double hold = -plan.command.command_time;
    if (current.qd.norm() > 0 || current.qdd.norm() > 0) {
      plan.status = PlanStatus::command_before_start;
      plan.feasible = false;
      plan.reason = "the release command must be sent " + fmt(hold) +
                    " s before the trajectory starts (opening delay " + fmt(plan.command.expected_delay) +
                    " s > time to the throw " + fmt(t_rel) + " s) and the robot is moving";
      plan.timing_ms["total"] = ms_since(t_start);
      return plan;
    }
    Trajectory shifted(n);
    for (int i = 0; i < n; ++i) {
      shifted.append(i, JerkSegment{0.0, hold, current.q[i], 0.0, 0.0, 0.0});
      for (JerkSegment seg : best_traj.segments(i)) {
        seg.t0 += hold;
        shifted.append(i, seg);
      }
    }
    shifted.set_times(best_traj.target_time() + hold, best_traj.duration() + hold);
    plan.trajectory = shifted;
    plan.release.time += hold;
    plan.release.window_begin += hold;
    plan.release.window_end += hold;
    plan.command = setup_.effector->release_command(plan.release.time, plan.candidate);
    plan.timing_ms["hold_s"] = hold;
  }
  // The window the plan tolerates, measured by flying releases across it, and the one the
  // effector's delay window requires.
  {
    const double tr = plan.release.time;
    plan.release.required_begin = plan.command.command_time + plan.command.delay_min;
    plan.release.required_end = plan.command.command_time + plan.command.delay_max;
    WindowResult win = tolerated_window(setup_, plan.trajectory, q.box, tr, plan.release.required_begin,
                                        plan.release.required_end, opt_.window_step, opt_.landing_tolerance);
    plan.release.window_begin = win.begin;
    plan.release.window_end = win.end;
    plan.release.landing_spread = win.spread;
  }
  plan.timing_ms["total"] = ms_since(t_start);
  return plan;
}

}  // namespace throwkit
