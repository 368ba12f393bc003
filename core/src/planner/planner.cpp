// Planner: the query checked, then the stages of stages.hpp in order (see planner.hpp).
#include "throwkit/planner.hpp"

#include <cmath>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/yaml_reader.hpp"

#include "stages.hpp"

namespace throwkit {

namespace planning {
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

std::string fmt(double v, int prec) {
  std::ostringstream os;
  os.precision(prec);
  os << std::fixed << v;
  return os.str();
}
}  // namespace planning

using planning::Clock;
using planning::ms_since;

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

ThrowQuery checked_query(const RobotModel& m, const ThrowQuery& query) {
  const int n = m.total_dof();
  require_finite(query.box.center, "target");
  // the box opening: a typo of 1e9 m would make every landing check pass (and the BRT/window work
  // meaningless); at most kMaxBoxOpening per side
  const Eigen::Vector2d& size = query.box.size;
  if (!size.allFinite() || !(size.minCoeff() > 0) || size.maxCoeff() > kMaxBoxOpening || !std::isfinite(query.box.yaw))
    throw Error("target box: opening " + planning::fmt(size.x()) + " x " + planning::fmt(size.y()) + " m, yaw " +
                planning::fmt(query.box.yaw) + " rad: the sides must be in (0, " + planning::fmt(kMaxBoxOpening, 1) +
                "] m and the yaw finite (config target_box.size)");
  if (std::abs(query.box.center.z()) > kMaxTargetDistance || query.box.center.head<2>().norm() > kMaxTargetDistance)
    throw Error("target (" + planning::fmt(query.box.center.x()) + ", " + planning::fmt(query.box.center.y()) + ", " +
                planning::fmt(query.box.center.z()) + ") m is more than " + planning::fmt(kMaxTargetDistance, 0) +
                " m from the arm base");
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

namespace {
std::shared_ptr<const Setup> non_null(std::shared_ptr<const Setup> setup) {
  if (!setup) throw Error("planner: no setup (null pointer); build one with make_setup(config)");
  return setup;
}
}  // namespace

Planner::Planner(std::shared_ptr<const Setup> setup, PlannerOptions options)
    : owner_(non_null(std::move(setup))), setup_(*owner_), opt_(std::move(options)),
      limits_(kinematic_limits(setup_.robot)), ws_(std::make_unique<planning::PlannerWorkspace>(setup_.robot)) {
  if (!setup_.flight || !setup_.trajectory || !setup_.effector)
    throw Error("planner: the setup has no flight, trajectory or effector plugin loaded");
  bool proposes = false;
  for (const auto& f : setup_.feasibility) proposes |= f->capabilities().proposes;
  // A static (pneumatic) release plans its own pose; moving releases need proposals.
  if (!proposes && !setup_.effector->capabilities().static_release)
    throw Error(setup_.config.file + ": plugins.feasibility: no plugin that proposes candidates "
                "(add e.g. {alias: feasibility/hedgehog})");
}

Planner::~Planner() = default;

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
  // The grid 0.2, 0.25, ..., 3.0 m (accumulated, not multiplied); the range is its first and its
  // last reachable point. At a fixed height and azimuth the reachable distances form one interval
  // (a throw reaches every distance between two it reaches), so each end is found coarse to
  // fine: every 5th grid point from that end inwards until one is reachable, then the 4 points
  // before it (about 15 proposals instead of up to 57).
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

ThrowPlan Planner::plan(const ThrowQuery& query) const {
  const auto t_start = Clock::now();
  ThrowPlan plan;
  plan.box = query.box;
  plan.dt = opt_.dt;
  const ThrowQuery q = checked_query(setup_.robot, query);
  // A box that stands in the mounting surface cannot be thrown into (a mobile base's surface moves
  // with it: there the flight check of each candidate applies).
  if (!setup_.robot.base.present) {
    const std::string conflict = target_box_conflict(setup_.config.env.mounting, q.box, setup_.config.env.box_depth);
    if (!conflict.empty()) {
      plan.status = PlanStatus::invalid_query;
      plan.feasible = false;
      plan.reason = conflict;
      plan.timing.total = ms_since(t_start);
      return plan;
    }
  }
  // A static release (pneumatic tool) is planned by the effector's own planner.
  if (setup_.effector->capabilities().static_release) return setup_.effector->plan_static_release(setup_, q, opt_);

  auto t0 = Clock::now();
  const planning::Proposals proposals = planning::collect_proposals(setup_, q);
  const std::vector<ThrowCandidate>& cands = proposals.candidates;
  plan.timing.proposals = ms_since(t0);
  plan.candidates = static_cast<int>(cands.size());

  t0 = Clock::now();
  planning::RejectionTally tally(plan.rejections);
  std::vector<planning::Scored> order = planning::prefilter(cands, q.current, limits_, tally);
  plan.timing.filters = ms_since(t0);
  if (cands.empty()) {
    plan.status = PlanStatus::no_candidate;
    plan.feasible = false;
    plan.reason = planning::no_candidate_reason(q, proposals.reason, reachable_distance_range(q));
    plan.timing.total = ms_since(t_start);
    return plan;
  }
  planning::order_candidates(order, cands, opt_.cost);

  planning::SearchResult found = planning::search({setup_, opt_, limits_, q, cands, order, *ws_, tally});
  plan.trajectories = found.trajectories;
  plan.timing.trajectories = found.trajectories_ms;
  plan.timing.verification = found.verification_ms;
  plan.timing.checks = found.checks_ms;

  if (found.best < 0) {
    plan.status = planning::none_verified_status(plan.rejections, found.budget_hit);
    plan.feasible = false;
    plan.reason = std::to_string(cands.size()) + " candidates, none verified: " + planning::rejection_reason(plan.rejections);
  } else {
    planning::finalise_throw(plan, setup_, ws_->robot, opt_, q, cands[static_cast<std::size_t>(found.best)],
                             found.trajectory, found.landing);
  }
  plan.timing.total = ms_since(t_start);
  return plan;
}

}  // namespace throwkit
