#pragma once
// The pneumatic circuit's command schedule (DARKO D4.5 section 3.2: std_msgs/Empty messages to
// the valve board switch the Venturi vacuum on and reverse the airflow; the pressure regulator
// takes a 0-10 V set-point [D4.5 3.1]) for a planned sequence or a single pneumatic throw, in the
// order a door publishes it. Library throwkit_sequence.
#include <vector>

#include "throwkit_apps/sequence.hpp"

namespace throwkit {

/// The sequence's gripper and valve commands plus one "pressure" set-point command (pressure_bar,
/// voltage of the push), sorted by time with ties in the sequence's order. The pressure is set
/// at the start of the move_to_throw step (the regulator settles while the arm moves; at the
/// push time when there is no such step). Empty for an infeasible result.
std::vector<SequenceCommand> valve_schedule(const SequenceResult& result);

/// For one pneumatic throw plan (command kind "pneumatic_push"): "pressure" at t = 0, then
/// "vacuum_off" and "push" at the plan's command time (trajectory time, s); `voltage` is the
/// pressure's set-point (pneumatic_voltage_for). Empty for another kind or an infeasible plan.
std::vector<SequenceCommand> valve_schedule(const ThrowPlan& plan, double voltage);

}  // namespace throwkit
