#pragma once
// Pose-to-pose planning with the request shape of DARKO D4.5 section 3.2 (`pose_plan.srv`: the
// current and the desired pose of the manipulator in, the sequence of intermediate poses that
// connect them out), for any door (the ROS node's ~pose_plan service, a ROS 2 adapter, a CLI).
//
// D4.5 answers it with UNIPI's human-like Cartesian planner (functional PCA of human arm motion);
// until throwkit has one (issue 23) the path is planned in joint space: 6-D IK of both poses
// (the sequence's damped least-squares IK, nearest collision-free solution), OMPL RRTConnect +
// simplification against the FCL scene of the config (robot links, self collisions, mounting
// surface), timed rest-to-rest through the waypoints by the config's trajectory generator,
// verified (every joint limit, Cartesian speed), and sampled into tool-frame poses.
//
// Also here: the pneumatic tool's command voltage for a pressure (the 0-10 V set-point of the
// pressure regulator [D4.5 3.1]), for doors that publish it next to the pressure.
//
// Library throwkit_sequence; OMPL and FCL stay out of this header. Thread-safety as
// plan_sequence (OMPL's random generator is process-wide; one plan at a time).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "throwkit/trajectory.hpp"

namespace throwkit {

struct Setup;

/// A tool-frame pose as a message carries it: position (m) and quaternion (x, y, z, w), in the
/// arm base frame.
struct PoseQuat {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d quaternion_xyzw{0, 0, 0, 1};
};

/// Largest accepted deviation of a quaternion's norm from 1 (a message's float rounding passes, a
/// zero or unnormalised quaternion does not).
inline constexpr double kQuaternionNormTolerance = 1e-3;

/// How a pose-to-pose request ended. to_string gives these names.
enum class PosePlanStatus {
  ok,             ///< poses planned and verified
  invalid_pose,   ///< a non-finite value, a quaternion whose norm is not 1, a start outside limits
  unreachable,    ///< no collision-free IK solution for the current or the desired pose
  no_path,        ///< RRTConnect found no collision-free joint path within the time budget
  timing_failed,  ///< the joint path could not be timed within the limits
};
const char* to_string(PosePlanStatus s);

struct PosePlanOptions {
  unsigned seed = 1;            ///< OMPL and IK seed (the first plan seeds OMPL's generator)
  double time_budget = 1.0;     ///< s of RRTConnect
  double resolution = 0.01;     ///< OMPL motion check step (fraction of the space extent)
  bool simplify = true;
  double sample_step = 0.05;    ///< s between returned poses (the last pose is the desired one)
};

struct PosePlanResult {
  PosePlanStatus status = PosePlanStatus::invalid_pose;
  std::string reason;                  ///< why, when status != ok (names the pose and the value)
  std::vector<double> times;           ///< s from the start of the motion, one per pose
  std::vector<Eigen::Isometry3d> poses;  ///< tool frame (arm base frame), current .. desired
  Eigen::VectorXd q_start, q_goal;     ///< IK solutions of the two poses (rad)
  Trajectory trajectory;               ///< the timed joint motion the poses are sampled from
  std::vector<Eigen::VectorXd> waypoints;  ///< joint path (rest at each)
  double plan_ms = 0;                  ///< wall time of the whole request
};

/// Checks a pose (finite, unit quaternion within kQuaternionNormTolerance); "" when fine, else
/// the reason naming `what` and the value.
std::string check_pose(const PoseQuat& p, const std::string& what);

/// Plans from the current tool pose to the desired one. `near` (optional, the robot's joint
/// state; empty: the config's start_q or the limits' midpoint) seeds the current pose's IK.
/// Never throws for bad poses (status invalid_pose); throws throwkit::Error only for a setup
/// without a trajectory generator or a mobile-base robot.
PosePlanResult plan_pose_path(const Setup& setup, const PoseQuat& current, const PoseQuat& desired,
                              const Eigen::VectorXd& near = {}, const PosePlanOptions& options = {});

/// Command voltage of the setup's pneumatic tool for a pressure (bar): the linear 0-10 V map of
/// its tool YAML (`voltage_range`, `max_pressure_bar`) [D4.5 3.1]. Throws throwkit::Error when the
/// setup has no pneumatic effector or the pressure is outside [0, max_pressure_bar].
double pneumatic_voltage_for(const Setup& setup, double pressure_bar);

}  // namespace throwkit
