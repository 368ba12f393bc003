// Rejection records -> the infeasible reason and status (see stages.hpp).
#include <map>
#include <sstream>

#include "stages.hpp"

namespace throwkit::planning {

namespace {
// The name of a rejection's kind in the reason ("landing check", "verifier [torque in the
// window]", a checking plugin's alias, ...). Several records may share one name (the verifier's
// quantities of a plain motion, a generator's quantities): the reason counts them together.
std::string rejection_label(const Rejection& r) {
  switch (r.stage) {
    case Stage::filter:
      return r.quantity == Quantity::size       ? "size check"
             : r.quantity == Quantity::position ? "joint position limits"
                                                : "joint velocity limits";
    case Stage::trajectory: {
      if (r.part == MotionPart::none) return "trajectory generation";
      std::string part(to_string(r.part));
      if (r.part == MotionPart::window)
        part += r.quantity == Quantity::cartesian_speed ? " cartesian speed"
                : r.quantity == Quantity::acceleration  ? " acceleration"
                : r.quantity == Quantity::position      ? " position limits"
                                                        : " velocity limits";
      return "trajectory generation [" + part + "]";
    }
    case Stage::landing: return r.quantity == Quantity::mounting_surface ? "landing check [mounting surface]" : "landing check";
    case Stage::verification:
      if (r.part == MotionPart::none) return "verifier";
      return "verifier [" + std::string(to_string(r.quantity)) + " in the " + std::string(to_string(r.part)) + "]";
    default: return r.source;
  }
}
}  // namespace

std::string rejection_reason(const std::vector<RejectionCount>& rejections) {
  // per name: the total count and the detail of the first record (records are in order of
  // first occurrence)
  std::map<std::string, std::pair<int, const std::string*>> by_label;
  for (const RejectionCount& r : rejections) {
    auto it = by_label.try_emplace(rejection_label(r.first), 0, &r.first.detail).first;
    it->second.first += r.count;
  }
  std::ostringstream os;
  bool first = true;
  for (const auto& [label, e] : by_label) {
    os << (first ? "" : "; ") << e.first << " rejected by " << label << " (first: " << *e.second << ")";
    first = false;
  }
  return os.str();
}

PlanStatus none_verified_status(const std::vector<RejectionCount>& rejections, bool budget_hit) {
  if (budget_hit) return PlanStatus::budget_exhausted;
  bool check = false, limits = false, landing = false;
  for (const RejectionCount& r : rejections) {
    check |= r.first.stage == Stage::check;
    limits |= r.first.stage == Stage::trajectory || r.first.stage == Stage::verification;
    landing |= r.first.stage == Stage::landing;
  }
  if (check) return PlanStatus::none_collision_free;
  if (limits) return PlanStatus::none_within_limits;
  if (landing) return PlanStatus::none_landing;
  return PlanStatus::none_within_limits;
}

}  // namespace throwkit::planning
