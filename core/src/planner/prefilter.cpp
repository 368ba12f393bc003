// Prefilter: cheap checks of the release state before any trajectory, the duration lower bound
// the best-first search orders by, and the search order (see stages.hpp, planner.hpp).
#include <algorithm>
#include <cmath>
#include <limits>

#include "stages.hpp"

namespace throwkit {

double min_time_double_integrator(double x0, double v0, double x1, double v1, double V, double A) {
  if (!(V > 0) || !(A > 0) || !(std::abs(v0) <= V) || !(std::abs(v1) <= V)) return 0;
  // Profiles "up then down" (s = +1) and its mirror (s = -1): accelerate at s A to the peak
  // velocity s vp, cruise there if |vp| would pass V, decelerate to v1. In the mirrored frame
  // (d, v0, v1 times s) the peak vp solves vp^2 = A d + (v0^2 + v1^2) / 2 with vp >= max(v0, v1).
  double best = std::numeric_limits<double>::infinity();
  for (double s : {1.0, -1.0}) {
    const double d = s * (x1 - x0), a = s * v0, b = s * v1;
    const double r2 = A * d + 0.5 * (a * a + b * b);
    if (r2 < 0) continue;
    const double r = std::sqrt(r2), lo = std::max(a, b);
    for (double vp : {-r, r}) {
      if (vp < lo) continue;
      double T;
      if (vp <= V) T = (2 * vp - a - b) / A;
      else T = (2 * V - a - b) / A + (d - (2 * V * V - a * a - b * b) / (2 * A)) / V;
      best = std::min(best, T);
    }
  }
  return std::isfinite(best) ? best : 0.0;
}

double duration_lower_bound(const JointState& start, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                            const KinematicLimits& lim) {
  double lb = 0;
  for (int i = 0; i < lim.dofs(); ++i) {
    lb = std::max(lb, std::abs(q[i] - start.q[i]) / lim.qd_max[i]);
    lb = std::max(lb, std::abs(qd[i] - start.qd[i]) / lim.qdd_max[i]);
    lb = std::max(lb, min_time_double_integrator(start.q[i], start.qd[i], q[i], qd[i], lim.qd_max[i], lim.qdd_max[i]));
  }
  // rounding: never above the exact minimum
  return std::max(0.0, lb * (1 - 1e-9) - 1e-12);
}

namespace planning {

std::vector<Scored> prefilter(const std::vector<ThrowCandidate>& cands, const JointState& current,
                              const KinematicLimits& limits, RejectionTally& tally) {
  const int n = limits.dofs();
  std::vector<Scored> order;
  for (std::size_t i = 0; i < cands.size(); ++i) {
    const ThrowCandidate& c = cands[i];
    if (c.q.size() != n || c.qd.size() != n) {
      tally.add(Stage::filter, Quantity::size, MotionPart::none, "planner", -1, NAN,
                [&] { return c.source + " gave " + std::to_string(c.q.size()) + " joints"; });
      continue;
    }
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      if (c.q[k] < limits.q_min[k] - 1e-9 || c.q[k] > limits.q_max[k] + 1e-9) {
        tally.add(Stage::filter, Quantity::position, MotionPart::none, "planner", k, NAN,
                  [&] { return "joint " + std::to_string(k + 1) + " = " + fmt(c.q[k]); });
        ok = false;
      } else if (std::abs(c.qd[k]) > limits.qd_max[k] + 1e-9) {
        tally.add(Stage::filter, Quantity::velocity, MotionPart::none, "planner", k, NAN,
                  [&] { return "joint " + std::to_string(k + 1) + " qd = " + fmt(c.qd[k]); });
        ok = false;
      }
    }
    if (ok) order.push_back({i, duration_lower_bound(current, c.q, c.qd, limits)});
  }
  return order;
}

void order_candidates(std::vector<Scored>& order, const std::vector<ThrowCandidate>& cands,
                      PlannerOptions::Cost cost) {
  if (cost == PlannerOptions::Cost::ShortestDuration)
    std::stable_sort(order.begin(), order.end(), [](const Scored& a, const Scored& b) { return a.bound < b.bound; });
  else
    std::stable_sort(order.begin(), order.end(), [&](const Scored& a, const Scored& b) {
      return cands[a.idx].speed_margin > cands[b.idx].speed_margin;
    });
}

}  // namespace planning
}  // namespace throwkit
