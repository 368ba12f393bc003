#pragma once
// The plan plot (`throwkit plan --plot F.svg`): side view (the vertical plane through the release
// and the box centre) and top view of the flight with the box opening and the mounting surface to
// scale; joint positions, velocities and accelerations as shares of their limits (limit lines
// drawn); the tool speed against the Cartesian cap; the base path of a mobile robot. Drawn with
// throwkit/svg_plot.hpp.
#include <string>

#include "throwkit/plan.hpp"

namespace throwkit {

struct RobotModel;
struct Environment;
class FlightModel;

/// The figure as SVG text. Throws throwkit::Error for an infeasible plan. `env` (may be null)
/// adds the mounting surface and the box depth (default 0.15 m).
std::string plan_svg(const ThrowPlan& plan, const RobotModel& robot, const FlightModel& flight,
                     const Environment* env = nullptr);

/// plan_svg written to `file` (tmp + rename). Throws throwkit::Error if it cannot be written.
void write_plan_svg(const ThrowPlan& plan, const RobotModel& robot, const FlightModel& flight,
                    const std::string& file, const Environment* env = nullptr);

}  // namespace throwkit
