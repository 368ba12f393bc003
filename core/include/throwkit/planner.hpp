#pragma once
// Planner: box in, verified throw out (D4.5 section 2.4, Figure 6). Planner::plan runs, in order
// (core/src/planner/):
//   proposals     every feasibility plugin that proposes gives release candidates (q, qd)
//   prefilter     release state within the joint position and velocity limits; each candidate's
//                 duration lower bound (duration_lower_bound); the search order (by that bound,
//                 or by speed margin for cost: margin)
//   search        per candidate: its motion (the configured generator with a braking tail, or,
//                 robust, the gravity-following release), the release flown forward into the box
//                 (check_landing), full verification (verify: every limit, torque, Cartesian
//                 speed), the checking plugins (e.g. FCL along the whole trajectory); best-first by
//                 duration (stop when no candidate left can beat the best verified one), or in
//                 order with every candidate evaluated (exhaustive, margin, robust)
//   finalise      the selected candidate's release, effector command and tolerated window
// It never returns an unverified plan: an infeasible query returns status != ok (feasible =
// false) with a reason and the rejection records. A static release (effector capability
// static_release, e.g. the pneumatic tool) is planned by plan_pneumatic instead.
//
// A Planner keeps the setup's offline data (BRT, hedgehog) loaded: construct once, query often.
// Thread-safety: plan() and reachable_distance_range() use the Planner's own scratch workspace
// and plugins' state; they are not safe to call concurrently on one Planner (although const).
// Use one Planner per thread; they may share a Setup only if its plugins are safe to share (see
// each plugin interface).
#include <limits>
#include <memory>
#include <string>

#include "throwkit/plan.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/verifier.hpp"

namespace throwkit {

namespace planning {
struct PlannerWorkspace;
}

struct PlannerOptions {
  /// What selection optimises: the earliest release (duration), or the largest in-box landing
  /// margin (margin; candidates are tried by decreasing speed margin and the first verified one
  /// wins, or, robust, every candidate is evaluated).
  enum class Cost { ShortestDuration, LargestMargin };
  Cost cost = Cost::ShortestDuration;
  bool exhaustive = false;       ///< compute every candidate's trajectory (for tests/bench)
  /// Trajectory computations per query (not exhaustive); a search it stops before any candidate
  /// is verified ends with PlanStatus::budget_exhausted.
  int max_trajectories = 64;
  double dt = 0.002;             ///< sampling step of the plan's JSON trajectory (s)
  bool cartesian_limit = true;   ///< verify the tool's Cartesian speed limit (robot limits YAML)
  /// A time-optimal approach (joints synchronised in joint space) can pass the tool's Cartesian
  /// speed cap on its way to a release that is within it. When verification finds that, retry
  /// the candidate with the joint velocity limits scaled by 0.75, 0.55, 0.4 (never below the
  /// release or start velocities) before giving it up (not robust mode: it has its own).
  bool retime_for_cartesian = true;
  /// Delay-robust finger throws: around the release the tool follows the object's own free-flight
  /// arc (tool acceleration = gravity, as in Liu & Billard's "tube acceleration"), so a release
  /// anywhere in the effector's delay window leaves the object on the same flight; selection
  /// maximises the covered share of that window, then minimises the duration (cost: duration) or
  /// maximises the least in-box margin of the releases across the window (cost: margin; every
  /// candidate is evaluated).
  /// The release joint velocity is re-chosen in the null space of the 3 x n point Jacobian (same
  /// tool velocity) so the window's joint accelerations, velocities and positions stay within
  /// the limits; where the exact arc needs more acceleration than the joints give, the tool
  /// deviates from it along the iso-landing direction (landing unchanged to first order), and
  /// the window is measured by flying releases across it (release.window_begin/end).
  bool robust = false;
  double window_step = 0.002;    ///< sampling step when measuring the tolerated window (s)
  double landing_tolerance = 0.0;  ///< extra shrink of the box opening for the landing check (m)
  VerifyOptions verify;          ///< verifier settings (dense step, tolerances)
};

/// Reads the config's `planner:` section strictly (defaults shown):
///   planner: {cost: duration|margin, exhaustive: false, max_trajectories: 64, dt: 0.002,
///             cartesian_limit: true, retime_for_cartesian: true, robust: false,
///             window_step: 0.002, landing_tolerance: 0.0, verify_dt: 0.001}
/// Throws throwkit::Error naming the file and key for an unknown key or a value out of range.
PlannerOptions load_planner_options(const Config& config);

/// Where a flown release state crosses the box opening height, and by how much it clears the rim.
struct LandingCheck {
  bool in_box = false;     ///< lands in the opening (and, with a surface, flies clear of it)
  Eigen::Vector3d landing = Eigen::Vector3d::Zero();
  double margin = 0;       ///< distance to the nearest (shrunk) edge of the opening, < 0 outside (m)
  double flight_time = 0;  ///< s
  /// With a mounting surface: the first time (s after release) at which the object's bounding
  /// sphere touches the surface on its way to the opening, NaN when it flies clear.
  double surface_contact = NAN;
  Eigen::Vector3d contact_point = Eigen::Vector3d::Zero();  ///< object centre then (world frame, m)
};

/// Flies the object centre's state (p in m, v in m/s, world frame) with the flight model to the
/// box opening height and checks it against the opening shrunk by the object's half size and
/// `tolerance` (m). A state that never descends through that height gives in_box = false and
/// margin = -infinity. With `surface` (its frame shifted by `surface_origin` in the world, the
/// mobile base's position), a flight that lands in the opening is also checked, from release to the opening, against
/// it: the object's bounding sphere (ObjectModel::bounding_radius), sampled at most
/// kFlightCheckStep m apart, must stay outside the surface's solid; a flight that touches it
/// gives in_box = false with surface_contact set.
LandingCheck check_landing(const FlightModel& flight, const ObjectModel& object, const TargetBox& box,
                           const Eigen::Vector3d& p, const Eigen::Vector3d& v, double tolerance = 0,
                           const MountingSurface* surface = nullptr,
                           const Eigen::Vector3d& surface_origin = Eigen::Vector3d::Zero());
/// Largest distance (m) between consecutive flight samples of the surface check.
inline constexpr double kFlightCheckStep = 0.005;

/// Release state of a trajectory at time t (s): the object centre's position (m) and velocity
/// (m/s) in the world frame (the arm base frame plus the mobile base's x, y). Allocation-free;
/// overwrites `ws`. Throws throwkit::Error for more than kMaxDofs DoFs.
void release_state_at(const Setup& setup, RobotWorkspace& ws, const Trajectory& traj, double t,
                      Eigen::Vector3d& p, Eigen::Vector3d& v);

/// The release window a trajectory tolerates (all times in s, on the trajectory's clock).
struct WindowResult {
  double begin = 0, end = 0, spread = 0;
  /// least in-box margin (m, negative: outside) of the releases sampled across the required window
  double min_margin = -std::numeric_limits<double>::infinity();
  bool covers(double b, double e) const { return begin <= b + 1e-12 && end >= e - 1e-12; }
};
/// [begin, end]: the largest interval around t_rel in which every release, sampled every `step`
/// s and searched up to twice the required window's extent (plus a step) either side, lands in
/// the box (check_landing with `tolerance`); begin = end = t_rel when t_rel itself misses. spread
/// (m): the largest distance between the landing points of releases sampled across
/// [req_begin, req_end]; min_margin: their least in-box margin.
WindowResult tolerated_window(const Setup& setup, const Trajectory& traj, const TargetBox& box, double t_rel,
                              double req_begin, double req_end, double step, double tolerance = 0);

/// Largest side (m) of a target box opening a query may give.
inline constexpr double kMaxBoxOpening = 10.0;
/// Largest distance (m) of a target from the arm base (horizontally and vertically).
inline constexpr double kMaxTargetDistance = 100.0;

/// The query with its current state checked (sizes, finite values, joint position limits; the box
/// opening in (0, kMaxBoxOpening], the target within kMaxTargetDistance) and missing
/// velocities/accelerations filled with zeros. Throws throwkit::Error on malformed input.
ThrowQuery checked_query(const RobotModel& robot, const ThrowQuery& query);

/// Least time for one DoF from (x0, v0) to (x1, v1) with |velocity| <= V and |acceleration| <= A
/// (bang-bang, with a cruise at V when needed): no trajectory within those limits is faster,
/// whatever its jerk. 0 when |v0| or |v1| exceeds V (no bound).
double min_time_double_integrator(double x0, double v0, double x1, double v1, double V, double A);

/// Cheap lower bound on the time from `start` to the target (q, qd): no trajectory within the
/// limits can be faster (per DoF, min_time_double_integrator; the largest over the DoFs).
double duration_lower_bound(const JointState& start, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd, const KinematicLimits& limits);

class Planner {
 public:
  /// Shares ownership of `setup` (several Planners, e.g. one per thread, may share one). Throws
  /// throwkit::Error when the setup is null or lacks a flight, trajectory or effector plugin, or
  /// (moving release) a proposer.
  Planner(std::shared_ptr<const Setup> setup, PlannerOptions options);
  ~Planner();
  Planner(const Planner&) = delete;
  Planner& operator=(const Planner&) = delete;

  /// Plans a throw. Throws throwkit::Error on malformed queries (wrong sizes, NaN, start outside
  /// the joint limits); otherwise returns the plan with its status (ok: a verified throw).
  /// Not safe to call concurrently on one Planner (see above).
  ThrowPlan plan(const ThrowQuery& query) const;

  /// A query for a target with the robot at `start` (empty: config start_q or limits midpoint).
  ThrowQuery make_query(const Eigen::Vector3d& target, const Eigen::VectorXd& start = {}) const;

  /// Distances (m, from the arm base, on the grid 0.2, 0.25, ..., 3.0 m) along the target's
  /// azimuth at the target's height for which a proposer finds candidates: [min, max], or
  /// {-1, -1} when none (the no_candidate reason quotes it).
  std::pair<double, double> reachable_distance_range(const ThrowQuery& query) const;

  const PlannerOptions& options() const { return opt_; }
  const Setup& setup() const { return setup_; }

 private:
  std::shared_ptr<const Setup> owner_;
  const Setup& setup_;  ///< *owner_
  PlannerOptions opt_;
  KinematicLimits limits_;
  std::unique_ptr<planning::PlannerWorkspace> ws_;  ///< scratch memory of plan() (one call at a time)
};

}  // namespace throwkit
