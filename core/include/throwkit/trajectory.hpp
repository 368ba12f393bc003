#pragma once
// Trajectory: per-DoF piecewise constant-jerk motion (each segment a cubic in time), sampled in
// closed form at any t. Both generators produce it: the jerk-limited generator exactly, the MPC
// generator by direct transcription over constant-jerk intervals. The throw (target) state is
// reached at target_time(); a braking tail may follow until duration().
//
// TrajectoryGenerator: from the current joint state to a target state within limits.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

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

/// Thread-safety: a Trajectory is not changed by its const methods; they are safe to call
/// concurrently.
class Trajectory {
 public:
  Trajectory() = default;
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
  std::vector<std::vector<JerkSegment>> dofs_;
  double target_time_ = 0, duration_ = 0;
};

/// Per-DoF kinematic limits as a generator uses them (velocity, acceleration, jerk, positions).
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
  double compute_seconds = 0;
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

/// The limits a generator should use for a robot: the arm's (and the base's) from the model.
KinematicLimits kinematic_limits(const RobotModel& model);

}  // namespace throwkit
