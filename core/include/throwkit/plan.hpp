#pragma once
// ThrowPlan: the planner's result (Planner::plan), JSON-serialisable (plan_json in plan_json.hpp).
// Times are on the plan trajectory's clock (s, 0 = the query's start state), positions and
// velocities in the world frame (m, m/s).
#include <Eigen/Core>
#include <cmath>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "throwkit/status.hpp"
#include "throwkit/trajectory.hpp"
#include "throwkit/types.hpp"

namespace throwkit {

/// The nominal release: when, the joint state then, and the object centre's state it produces.
struct ReleaseInfo {
  double time = 0;  ///< trajectory time of release (s)
  Eigen::VectorXd q, qd;  ///< joint state at `time` (arm [+ base x, y]; rad, rad/s, m, m/s)
  Eigen::Vector3d position = Eigen::Vector3d::Zero(), velocity = Eigen::Vector3d::Zero();  ///< object centre
  /// Release instants the plan tolerates [earliest, latest] (s): every release in it, flown
  /// forward from the tool state the trajectory has then, lands in the box opening.
  double window_begin = 0, window_end = 0;
  /// Release instants the effector's delay window implies: command time + [delay_min, delay_max].
  double required_begin = 0, required_end = 0;
  /// Largest distance between landing points of releases across the required window (m).
  double landing_spread = 0;
  bool gravity_following = false;  ///< the tool follows the object's free-flight arc around release
  /// Time the start state is held before the motion (s): the release command has to precede the
  /// motion otherwise (opening delay longer than the time to the throw). Included in `time`.
  double hold = 0;
};

/// What the end effector must be told, and when.
struct ReleaseCommand {
  std::string kind;            ///< "finger_open", "pneumatic_push"
  double command_time = 0;     ///< when to send it (trajectory time, s)
  double expected_delay = 0;   ///< nominal command-to-release delay (s)
  double delay_min = 0, delay_max = 0;
  // pneumatic
  double pressure_bar = 0, valve_ms = 0;
  Eigen::VectorXd tool_pose;   ///< x, y, z, roll, pitch, yaw of the static tool (pneumatic)
};

/// Wall-clock time of each planning stage (ms). A stage the query did not reach is NaN (and left
/// out of the plan JSON's "timing_ms").
struct PlanTimings {
  double proposals = NAN;     ///< the proposing feasibility plugins
  double filters = NAN;       ///< release-state filters before any trajectory
  double poses = NAN;         ///< static release: candidate tool poses
  double launch = NAN;        ///< static release: launch solutions (pressure, valve time)
  double ik = NAN;            ///< static release: inverse kinematics
  double trajectories = NAN;  ///< trajectory generation (incl. the delay-robust construction)
  double verification = NAN;  ///< the verifier
  double checks = NAN;        ///< the checking plugins (e.g. collisions)
  double total = NAN;         ///< the whole query
  /// Calls f(name, ms) for each stage that ran, in name order (the JSON keys).
  template <class F>
  void for_each(F&& f) const {
    const std::pair<const char*, double> all[] = {{"checks", checks}, {"filters", filters},
                                                  {"ik", ik}, {"launch", launch},
                                                  {"poses", poses}, {"proposals", proposals},
                                                  {"total", total}, {"trajectories", trajectories},
                                                  {"verification", verification}};
    for (const auto& [name, ms] : all)
      if (!std::isnan(ms)) f(std::string_view(name), ms);
  }
};

/// How many candidates were rejected for one reason (stage, source, quantity, motion part), and
/// the first of them.
struct RejectionCount {
  Rejection first;
  int count = 0;
};

struct ThrowPlan {
  PlanStatus status = PlanStatus::no_candidate;  ///< how the query ended (ok: a verified throw)
  bool feasible = false;  ///< status == PlanStatus::ok
  std::string reason;  ///< human-readable detail of the status; never parsed
  /// Why candidates were dropped, one entry per (stage, source, quantity, part) in the order each
  /// first occurred (empty when there were no candidates).
  std::vector<RejectionCount> rejections;
  TargetBox box;  ///< the query's target box
  // The throw (meaningful when feasible):
  ThrowCandidate candidate;
  ReleaseInfo release;
  ReleaseCommand command;
  Eigen::Vector3d predicted_landing = Eigen::Vector3d::Zero();  ///< where the nominal release lands (m)
  Trajectory trajectory;  ///< from the query's start state through the release to rest
  // What the query cost:
  int candidates = 0;  ///< how many candidates the proposers gave
  int trajectories = 0;  ///< how many trajectories were computed
  PlanTimings timing;
  double dt = 0.001;  ///< sampling step of the JSON trajectory (s)
};

}  // namespace throwkit
