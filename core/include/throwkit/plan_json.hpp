#pragma once
// ThrowPlan -> JSON (the `throwkit plan` output) and the trajectory samples/CSV/SVG plot.
#include <nlohmann/json.hpp>
#include <string>

#include "throwkit/plan.hpp"

namespace throwkit {

struct RobotModel;
class FlightModel;

/// Trajectory sampled every dt (including the braking tail): keys dt, t, q, qd, qdd and, with
/// `release_time` >= 0, release_index (first sample at or after release). For a mobile robot the
/// base x, y columns are split into `base`.
nlohmann::json trajectory_json(const Trajectory& traj, double dt, int arm_dofs,
                               double release_time = -1);

/// The rejection summary: an array of {stage, source, quantity, count, detail} objects (the
/// names of the status.hpp enums), with `part`, `joint` (0-based) and `time` (s) when set.
nlohmann::json rejections_json(const std::vector<RejectionCount>& rejections);

/// The plan JSON: status (to_string of PlanStatus), feasible, reason, rejections,
/// release {time, q, qd, position, velocity, window}, predicted_landing, gripper_command_time,
/// candidates, timing_ms, trajectory, ...
nlohmann::json plan_json(const ThrowPlan& plan, const RobotModel& robot);

/// Writes t, q1..qn, qd1..qdn as CSV (throws throwkit::Error if the file cannot be written).
void write_trajectory_csv(const ThrowPlan& plan, const std::string& file);

/// SVG figure: joint positions and velocities over time (release marked) and the object's flight
/// in the throwing plane with the box.
void write_plan_svg(const ThrowPlan& plan, const RobotModel& robot, const FlightModel& flight,
                    const std::string& file);

}  // namespace throwkit
