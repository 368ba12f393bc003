#pragma once
// ThrowPlan -> JSON (the `throwkit plan` output) and the trajectory samples/CSV/SVG plot.
// Field-by-field description, units and precision: docs/output-format.md; JSON Schema:
// schema/plan.schema.json.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "throwkit/plan.hpp"
#include "throwkit/plan_plot.hpp"

namespace throwkit {

struct RobotModel;
struct Setup;
class FlightModel;

/// schema_version of the plan JSON, "MAJOR.MINOR". The major is bumped when a field is removed or
/// renamed or changes its meaning or unit (a reader written for 1.x may break); the minor when a
/// field is added (a 1.x reader keeps working). schema/plan.schema.json describes this version.
inline constexpr const char* kPlanSchemaVersion = "1.0";

/// Sampling step of the predicted flight in the plan JSON ("flight"), s.
inline constexpr double kFlightSampleStep = 0.01;

/// Names of the entries of a full joint vector: the robot's arm joints (URDF joint names), then
/// "base_x", "base_y" for a mobile base.
std::vector<std::string> joint_names(const RobotModel& robot);

/// Trajectory sampled every dt (including the braking tail): keys dt, duration, target_time, t,
/// q, qd, qdd (arm joints) and, with `release_time` >= 0, release_index (first sample at or after
/// release). For a mobile robot the base x, y positions and velocities are split into `base` and
/// `base_qd`. Times rounded to 1e-6 s, joint values to 1e-6 (rad, rad/s, rad/s^2, m, m/s).
nlohmann::json trajectory_json(const Trajectory& traj, double dt, int arm_dofs,
                               double release_time = -1);

/// The rejection summary: an array of {stage, source, quantity, count, detail} objects (the
/// names of the status.hpp enums), with `part`, `joint` (0-based) and `time` (s) when set.
nlohmann::json rejections_json(const std::vector<RejectionCount>& rejections);

/// The plan JSON (schema_version kPlanSchemaVersion): status (to_string of PlanStatus), feasible,
/// reason, rejections, joint_names, target, timing_ms, ...; for a feasible plan also release
/// {time, q, qd, position, velocity, window, ...}, predicted_landing, command, trajectory, the
/// predicted flight of the object from release to the landing (`flight`, flown with
/// setup.flight every kFlightSampleStep) and the tool path (`tool_path`, at the trajectory's
/// samples). Numbers are rounded (docs/output-format.md lists each field's precision).
nlohmann::json plan_json(const ThrowPlan& plan, const Setup& setup);

/// A plan read back from its JSON (plan_from_json): the ThrowPlan and what only the JSON holds.
/// The trajectory is rebuilt from the samples, one constant-jerk piece per sample interval: it
/// gives the JSON's values at the sample times (to the printed digit) and is an interpolation
/// between them (base DoFs: their accelerations are not in the JSON, so they are differences of
/// the sampled velocities). The box yaw is not in the JSON and reads as 0.
struct PlanDocument {
  ThrowPlan plan;
  std::string schema_version;
  std::vector<std::string> joint_names;
  int arm_dofs = 0;        ///< joint_names without base_x, base_y
  nlohmann::json source;   ///< the document as read
};

/// Reads a plan JSON (schema_version 1.x, as plan_json writes it; implemented in
/// plan_json_read.cpp). Throws throwkit::Error naming `where` and the key path (e.g.
/// "release.window[1]") for malformed JSON, a missing key, a wrong type or length, an unknown
/// status/stage/quantity name, values that contradict each other, or another major version.
PlanDocument plan_from_json(const std::string& text, const std::string& where = "plan JSON");

/// The plan JSON of a document read back, written by plan_json(doc.plan, setup), with the fields
/// that were computed from unrounded values taken from the document (tool_path, flight,
/// release.speed, release.window_covers_required, trajectory.release_index): recomputing them
/// from the rounded values read can move their last digit. Throws if the setup's joints are not
/// the document's.
nlohmann::json plan_json(const PlanDocument& doc, const Setup& setup);

/// Writes the sampled trajectory (every plan.dt) as CSV with a header row: t, then one position
/// column per joint named as joint_names(robot), then one velocity column per joint named
/// "<joint>_qd". Throws throwkit::Error if the file cannot be written (written via tmp + rename).
void write_trajectory_csv(const ThrowPlan& plan, const RobotModel& robot, const std::string& file);

// write_plan_svg (the plan plot) is declared in throwkit/plan_plot.hpp.

}  // namespace throwkit
