// Proposals: the candidates of every proposing feasibility plugin (see stages.hpp).
#include <sstream>

#include "stages.hpp"

namespace throwkit::planning {

Proposals collect_proposals(const Setup& setup, const ThrowQuery& query) {
  Proposals out;
  for (const auto& f : setup.feasibility) {
    if (!f->capabilities().proposes) continue;
    ProposalResult r = f->propose(query);
    for (auto& c : r.candidates) {
      c.source = f->alias();
      out.candidates.push_back(std::move(c));
    }
    if (r.candidates.empty() && !r.reason.empty())
      out.reason += (out.reason.empty() ? "" : "; ") + f->alias() + ": " + r.reason;
  }
  return out;
}

std::string no_candidate_reason(const ThrowQuery& q, const std::string& proposer_reason,
                                std::pair<double, double> range) {
  const double dist = q.box.center.head<2>().norm();
  std::ostringstream os;
  os << "no throw candidate for target (" << fmt(q.box.center.x()) << ", " << fmt(q.box.center.y()) << ", "
     << fmt(q.box.center.z()) << "), " << fmt(dist, 2) << " m from the base: "
     << (proposer_reason.empty() ? "the proposers found none" : proposer_reason) << ". ";
  if (range.first < 0) os << "No distance is reachable at this height (" << fmt(q.box.center.z(), 2) << " m).";
  else os << "Reachable distances at this height and azimuth: " << fmt(range.first, 2) << " to " << fmt(range.second, 2) << " m.";
  return os.str();
}

}  // namespace throwkit::planning
