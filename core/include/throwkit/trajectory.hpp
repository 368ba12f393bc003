#pragma once
// Trajectory: per-DoF piecewise constant-jerk motion (each segment a cubic in time), sampled in
// closed form at any t; times in s, positions in the DoF's unit (rad, or m for base axes). The
// throw (target) state is reached at target_time(); a braking tail may follow until duration().
// Made by TrajectoryBuilder, which checks it (segments contiguous from 0 to duration(), finite
// values, target_time() <= duration()); at most kMaxDofs DoFs.
//
// TrajectoryGenerator: from the current joint state to a target state within limits, with a
// typed result (TrajectoryStatus, failing DoF, quantity) beside a human-readable reason.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "throwkit/dof.hpp"
#include "throwkit/plugin.hpp"
#include "throwkit/status.hpp"
#include "throwkit/types.hpp"

namespace throwkit {

struct RobotModel;

/// One constant-jerk piece: on [t0, t0 + duration], p(t) = p0 + v0 τ + a0 τ²/2 + j τ³/6.
struct JerkSegment {
  double t0 = 0, duration = 0;
  double p0 = 0, v0 = 0, a0 = 0, j = 0;
};

/// Built by TrajectoryBuilder and immutable from then on (the mutating members below are for
/// callers not yet migrated). Thread-safety: the const methods are safe to call concurrently.
class Trajectory {
 public:
  Trajectory() = default;
  /// `dofs` DoFs without segments, times 0.
  explicit Trajectory(int dofs) : dofs_(dofs) {}

  int dofs() const { return static_cast<int>(dofs_.size()); }
  /// Time at which the target (throw) state is reached (s).
  double target_time() const { return target_time_; }
  /// End of the trajectory including any braking tail (s).
  double duration() const { return duration_; }

  /// Position, velocity, acceleration (and jerk) of every DoF at time t. Outside [0, duration()]
  /// t is clamped (the end state is held; a tail that ends at rest is the caller's job).
  void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
              Eigen::Ref<Eigen::VectorXd> qdd) const;
  void sample(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
              Eigen::Ref<Eigen::VectorXd> qdd, Eigen::Ref<Eigen::VectorXd> jerk) const;
  JointState state_at(double t) const;
  /// sample() for increasing times: `hint` (dofs() entries, start at 0) keeps each DoF's segment
  /// index between calls, so the search walks forward instead of bisecting. Any t is allowed (a
  /// t before a hint's segment restarts that DoF's search); the result is sample()'s.
  void sample_hinted(double t, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> qd,
                     Eigen::Ref<Eigen::VectorXd> qdd, int* hint) const;

  /// Segments of DoF i, contiguous from t = 0 to duration().
  const std::vector<JerkSegment>& segments(int i) const { return dofs_[i]; }

  // Mutating members, unchecked: to be removed once every caller uses TrajectoryBuilder.
  std::vector<JerkSegment>& segments(int i) { return dofs_[i]; }
  void resize(int dofs) { dofs_.assign(dofs, {}); }
  /// Appends a segment to DoF i starting where the previous one ended (continuity is by the
  /// caller's p0, v0, a0).
  void append(int i, const JerkSegment& s) { dofs_[i].push_back(s); }
  void set_times(double target_time, double duration) {
    target_time_ = target_time;
    duration_ = duration;
  }
  /// Appends another trajectory (e.g. braking) that starts at this one's duration().
  void append_trajectory(const Trajectory& tail);

 private:
  friend class TrajectoryBuilder;
  Trajectory(std::vector<std::vector<JerkSegment>> dofs, double target_time, double duration)
      : dofs_(std::move(dofs)), target_time_(target_time), duration_(duration) {}

  std::vector<std::vector<JerkSegment>> dofs_;
  double target_time_ = 0, duration_ = 0;
};

/// Builds a Trajectory from per-DoF segments and checks it. Use: append segments (and tails),
/// set the times, build(). Not thread-safe (one builder per thread); each Trajectory it returns
/// is independent of it.
class TrajectoryBuilder {
 public:
  /// Tolerance of the contiguity checks: kTimeTolerance * (1 + duration()) s.
  static constexpr double kTimeTolerance = 1e-9;

  /// An empty trajectory of `dofs` DoFs (0..kMaxDofs; throws throwkit::Error otherwise), times 0.
  explicit TrajectoryBuilder(int dofs);
  /// Continues `head`: its segments and times, to append more to (e.g. a braking tail).
  explicit TrajectoryBuilder(Trajectory head);

  int dofs() const { return static_cast<int>(dofs_.size()); }
  double target_time() const { return target_time_; }
  double duration() const { return duration_; }

  /// Appends segment `s` (absolute start time s.t0, s) to DoF `dof`; throws for a DoF out of
  /// range. Continuity of position, velocity and acceleration is the caller's (by s.p0, v0, a0).
  TrajectoryBuilder& append(int dof, const JerkSegment& s);
  /// Appends `tail` (same DoF count, else throws) starting at the current duration(): each of
  /// its segments' t0 is shifted by duration(), which then grows by tail.duration(). The target
  /// time is kept.
  TrajectoryBuilder& append_tail(const Trajectory& tail);
  /// Time at which the target state is reached and the end of the trajectory (s).
  TrajectoryBuilder& set_times(double target_time, double duration);

  /// Checks the trajectory and returns it; the builder is left empty (0 DoFs). Throws
  /// throwkit::Error naming the DoF, the segment and the value when
  ///  * a value is not finite or a segment duration is negative;
  ///  * a DoF's segments are not contiguous in time from 0 to duration(): the first starts at 0,
  ///    each one where the previous ends, the last ends at duration() (within kTimeTolerance);
  ///    a DoF may have no segments only when duration() is 0 (within the same tolerance);
  ///  * the times are not 0 <= target_time() <= duration().
  Trajectory build();

 private:
  std::vector<std::vector<JerkSegment>> dofs_;
  double target_time_ = 0, duration_ = 0;
};

/// Per-DoF kinematic limits as a generator uses them: symmetric velocity, acceleration and jerk
/// maxima (> 0; rad/s, rad/s^2, rad/s^3, or m/... for base axes) and the position range
/// [q_min, q_max] (+-inf allowed; both empty: no position limits).
struct KinematicLimits {
  Eigen::VectorXd q_min, q_max, qd_max, qdd_max, qddd_max;
  int dofs() const { return static_cast<int>(qd_max.size()); }
};

struct TrajectoryRequest {
  JointState start;   ///< current state (q, qd, qdd) of every DoF
  JointState target;  ///< throw state; qdd is usually zero
  bool braking = true;  ///< append a tail that brings every DoF to rest within limits
};

/// How a trajectory generation ended. Generators set exactly one value; code decides on it (and on
/// TrajectoryResult::failing_dof / quantity), never on the reason text.
enum class TrajectoryStatus {
  ok,
  no_profile,        ///< no motion within the kinematic (velocity, acceleration, jerk) limits
                     ///< reaches the target, the DoFs cannot be synchronised, or no braking tail
                     ///< exists (failing DoF set when one DoF is to blame)
  position_limits,   ///< the motion (or its braking tail) leaves a joint range (failing DoF set)
  dynamic_limits,    ///< torque, Cartesian speed or height cannot be kept (quantity set)
  solver_failed,     ///< the optimiser failed, or its result breaks a kinematic limit (quantity set
                     ///< when it does)
};
/// Stable lower-case name of a status ("ok", "no_profile", ...).
std::string_view to_string(TrajectoryStatus s);

struct TrajectoryResult {
  TrajectoryStatus status = TrajectoryStatus::no_profile;
  int failing_dof = -1;                 ///< 0-based DoF the failure is about, -1 if none (or ok)
  Quantity quantity = Quantity::none;   ///< the limit that failed, when known (none if ok)
  bool ok = false;     ///< status == TrajectoryStatus::ok
  std::string reason;  ///< why not, naming the DoF and time when there is one; for people only
  Trajectory trajectory;
  double compute_seconds = 0;  ///< wall time of the generation (s)
};

struct TrajectoryCapabilities {
  bool time_optimal = false;      ///< minimum-time within velocity/acceleration/jerk limits
  bool torque_limits = false;     ///< honours joint torque limits (RNEA)
  bool height_constraint = false; ///< keeps links above the mounting surface
  bool mobile_base = false;       ///< accepts the two base DoFs
  bool braking = false;           ///< can append a braking tail
};

/// Thread-safety: configure() once, then generate() (const) is safe to call concurrently on one
/// instance; implementations keep no per-call state in the instance.
class TrajectoryGenerator : public Plugin {
 public:
  virtual TrajectoryCapabilities capabilities() const = 0;

  /// Checks the request (sizes, finite values, positive limits, start/target within limits) and
  /// throws throwkit::Error naming what is wrong; otherwise returns the generator's result.
  TrajectoryResult generate(const TrajectoryRequest& request, const KinematicLimits& limits) const;

 private:
  virtual TrajectoryResult do_generate(const TrajectoryRequest& request,
                                       const KinematicLimits& limits) const = 0;
};

/// The limits a generator should use for a robot: the arm's from the model, then (mobile base)
/// the two base axes' velocity, acceleration and jerk with position limits -inf / +inf. Throws
/// throwkit::Error naming the limits file if a limit vector does not have one entry per joint.
KinematicLimits kinematic_limits(const RobotModel& model);

}  // namespace throwkit
