// Valve command schedules (throwkit_apps/valve_schedule.hpp).
#include "throwkit_apps/valve_schedule.hpp"

#include <algorithm>

namespace throwkit {

std::vector<SequenceCommand> valve_schedule(const SequenceResult& r) {
  std::vector<SequenceCommand> out;
  if (!r.feasible) return out;
  const SequenceCommand* push = nullptr;
  for (const auto& c : r.commands)
    if (c.kind == "push") push = &c;
  out = r.commands;
  if (push) {
    SequenceCommand p = *push;
    p.kind = "pressure";
    for (const auto& s : r.steps)
      if (s.name == "move_to_throw") {
        p.time = s.t_start;
        p.step = s.name;
        break;
      }
    // before the commands at the same time, so the set-point precedes a push at that instant
    const auto at = std::find_if(out.begin(), out.end(), [&](const SequenceCommand& c) { return c.time >= p.time; });
    out.insert(at, p);
  }
  std::stable_sort(out.begin(), out.end(), [](const SequenceCommand& a, const SequenceCommand& b) { return a.time < b.time; });
  return out;
}

std::vector<SequenceCommand> valve_schedule(const ThrowPlan& plan, double voltage) {
  if (!plan.feasible || plan.command.kind != "pneumatic_push") return {};
  const ReleaseCommand& c = plan.command;
  return {{"pressure", 0.0, "throw", c.pressure_bar, c.valve_ms, voltage},
          {"vacuum_off", c.command_time, "throw"},
          {"push", c.command_time, "throw", c.pressure_bar, c.valve_ms, voltage}};
}

}  // namespace throwkit
