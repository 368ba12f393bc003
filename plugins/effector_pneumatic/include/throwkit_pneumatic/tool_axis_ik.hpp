#pragma once
// Inverse kinematics for a static pneumatic tool pose: a point on the tool axis at a given place,
// the axis along a given direction, the rotation about the axis free.
#include <Eigen/Core>

#include "throwkit/robot_model.hpp"

namespace throwkit {

struct ToolAxisIk {
  bool ok = false;   ///< position error < 1e-5 m and axis error < 1e-4 rad
  Eigen::VectorXd q;  ///< arm joints (model.dof()), within the position limits
  double position_error = 0, angle_error = 0;  ///< m, rad
  int iterations = 0;
};

/// Damped least-squares IK (damping in m, step capped at 0.2 rad per joint): the point `offset`
/// metres along tool z must be at `point` (arm base frame, m) and tool z must point along `axis`
/// (normalised here). Uses `ws` as scratch. Throws throwkit::Error when the seed
/// has fewer than model.dof() entries, the target is not finite or the axis is zero.
ToolAxisIk solve_tool_axis_ik(const RobotModel& model, RobotWorkspace& ws, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& axis, double offset, const Eigen::VectorXd& seed,
                              int max_iterations = 200, double damping = 0.05);

}  // namespace throwkit
