#pragma once
// FeasibilityChecker: proposes throw candidates for a query, and/or checks a candidate and its
// trajectory. A plugin declares which in its capabilities; the planner calls propose() on every
// proposing checker and check() on every checking one.
#include <memory>
#include <string>
#include <vector>

#include "throwkit/plugin.hpp"
#include "throwkit/types.hpp"

namespace throwkit {

class Trajectory;

struct FeasibilityCapabilities {
  bool proposes = false;  ///< implements propose()
  bool checks = false;    ///< implements check()
  bool mobile_base = false;  ///< handles robots with a mobile base
};

/// Why a proposer found nothing, for the planner's infeasibility reason.
struct ProposalResult {
  std::vector<ThrowCandidate> candidates;
  std::string reason;  ///< set when candidates is empty: what was missing (speed, reach, limits)
};

/// A proposer's precomputed table as plain data, for tools and bindings (the planner never reads
/// it). The Velocity Hedgehog's: axes z (m), phi, gamma (rad); per cell the fastest tool speed
/// along the cell direction (m/s, 0 when no sample reached the cell) and the configuration
/// reaching it (NaN when empty).
struct FeasibilityTable {
  std::string name;                       ///< e.g. "velocity_hedgehog"
  std::vector<std::string> axis_names;    ///< e.g. {"z", "phi", "gamma"}
  std::vector<std::vector<double>> axes;  ///< the grid values of each axis
  std::string value_name;                 ///< e.g. "max_speed"
  std::vector<double> value;              ///< one per cell, C order over the axes
  int dof = 0;
  std::vector<double> q;                  ///< dof per cell (cells x dof, C order)
};

class FeasibilityChecker : public Plugin {
 public:
  virtual FeasibilityCapabilities capabilities() const = 0;
  /// The plugin's precomputed table after configure(), or null when it has none (the default).
  virtual std::shared_ptr<const FeasibilityTable> table() const { return nullptr; }

  /// Throws if the plugin does not propose, or if the query is not finite.
  ProposalResult propose(const ThrowQuery& query) const;
  /// Checks a candidate with the trajectory that reaches it (may be null for a release-only check).
  /// Throws if the plugin does not check.
  CheckResult check(const ThrowQuery& query, const ThrowCandidate& candidate,
                    const Trajectory* trajectory) const;

 private:
  virtual ProposalResult do_propose(const ThrowQuery& query) const;
  virtual CheckResult do_check(const ThrowQuery& query, const ThrowCandidate& candidate,
                               const Trajectory* trajectory) const;
};

}  // namespace throwkit
