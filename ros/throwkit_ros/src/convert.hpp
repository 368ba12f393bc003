#pragma once
// Message <-> library conversions of throwkit_node (docs/ros.md). Each check returns "" when the
// input is fine, else the reason naming the field and the fix; nothing here throws on input.
#include <geometry_msgs/Point.h>
#include <geometry_msgs/Pose.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/time.h>
#include <sensor_msgs/JointState.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <Eigen/Core>
#include <string>
#include <vector>

#include "throwkit/plan.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/types.hpp"
#include "throwkit_apps/pose_plan.hpp"
#include "throwkit_ros/ThrowCommand.h"

namespace throwkit_ros {

/// Largest roll or pitch (rad) of a box pose: the box opening must face up.
inline constexpr double kMaxBoxTilt = 0.05;

/// "" when `frame` is `expected`, else the reason (`what` names the field).
std::string check_frame(const std::string& frame, const std::string& expected, const std::string& what);

/// The box target from a pose: position = opening centre, yaw from the quaternion (roll and pitch
/// at most kMaxBoxTilt). Fills `box` (its size from `size`) and returns "" or the reason.
std::string box_from_pose(const geometry_msgs::Pose& pose, const Eigen::Vector2d& size, throwkit::TargetBox& box);

/// "" when all three coordinates are finite, else the reason.
std::string check_point(const geometry_msgs::Point& p, const std::string& what);

/// The start state from a JointState whose names are the robot's joints (any order, extra names
/// refused). Empty name list -> `out` left empty (the caller uses the default). Velocities are
/// optional (empty or one per name); accelerations are zero.
std::string joint_state_from_msg(const sensor_msgs::JointState& js, const std::vector<std::string>& names,
                                 throwkit::JointState& out);

throwkit::PoseQuat pose_from_msg(const geometry_msgs::Pose& p);
geometry_msgs::Pose pose_to_msg(const Eigen::Isometry3d& T);

/// The plan's trajectory sampled every plan.dt exactly as `throwkit plan --json` prints it
/// (throwkit::trajectory_json: times and joint values rounded to 1e-6); header.stamp = `stamp`.
trajectory_msgs::JointTrajectory trajectory_to_msg(const throwkit::ThrowPlan& plan, int arm_dofs,
                                                   const std::vector<std::string>& names, const ros::Time& stamp,
                                                   const std::string& frame);

/// The effector command and release of a feasible plan (voltage: the pressure's set-point).
throwkit_ros::ThrowCommand command_to_msg(const throwkit::ThrowPlan& plan, double voltage, uint32_t plan_id,
                                          const ros::Time& stamp, const std::string& frame);

}  // namespace throwkit_ros
