#pragma once
// The sequence's 6-D tool-frame IK (damped least squares from one seed, sequence.cpp), shared
// with pose_plan.cpp. Internal to throwkit_sequence.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace throwkit {
struct RobotModel;
struct RobotWorkspace;
namespace sequence_detail {
/// Solves from `seed`; true when converged (position residual < 1e-5 m, angle < 1e-4 rad). `q`
/// gets the last iterate (within the joint limits), `pos_err` its position residual (m).
bool solve_pose_ik(const RobotModel& m, RobotWorkspace& ws, const Eigen::Isometry3d& target,
                   const Eigen::VectorXd& seed, Eigen::VectorXd& q, double& pos_err);
}  // namespace sequence_detail
}  // namespace throwkit
