#pragma once
// What each perturbation of the Table 1 experiment costs (`throwkit bench perturbations`). For each
// config, N targets are drawn exactly as Table 1 draws them (indexed_target, same seed -> same
// targets); each feasible target is planned once and thrown in the simulator once per row: nominal
// (opening delay = the plan's nominal delay, nothing else perturbed), then each perturbation of
// sim_trials.hpp alone (opening delay within the window, box position error, mass, drag), then all
// of them together. The rows of one target share the perturbation draw (paired comparison), so a
// row's difference from the nominal row is that perturbation's cost. Finger-release configs only.
//
// Reports: perturbations.json, perturbations.md and <stem>_perturbations.svg (mean and max landing
// error per row).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace throwkit::experiments {

struct PerturbationsOptions {
  int targets = 40;        ///< seeded targets per config (>= 1)
  std::uint64_t seed = 1;  ///< the same as bench table1's gives the same targets
  bool progress = true;    ///< progress bars on stderr
};

/// One row: which perturbations it applies.
struct PerturbationRow {
  std::string name;
  bool delay = false, box = false, mass = false, drag = false;
};
/// nominal, opening delay, box pose, mass, drag, all (in that order).
const std::vector<PerturbationRow>& perturbation_rows();

struct PerturbationStats {
  int thrown = 0, unstable = 0, in_box = 0;
  std::vector<double> errors;             ///< m, landing error of every stable throw
  double mean = NAN, std = NAN, max = NAN;  ///< m
};

/// One config: per row of perturbation_rows() its statistics.
struct PerturbationsResult {
  std::string file, stem;
  int targets = 0, feasible = 0;
  std::vector<PerturbationStats> rows;
};

/// Runs one config. Throws throwkit::Error for a malformed config, a config whose effector
/// releases from a still arm (EndEffectorCapabilities::static_release), or no simulator.
PerturbationsResult run_perturbations_config(const std::string& config_file, const PerturbationsOptions& options);

/// Writes perturbations.json, perturbations.md and <stem>_perturbations.svg into `out` (which must
/// exist) and returns the JSON of perturbations.json; the markdown in *markdown when given.
/// Throws throwkit::Error naming a file that cannot be written.
nlohmann::json write_perturbations(const std::filesystem::path& out, const std::vector<PerturbationsResult>& results,
                                   const PerturbationsOptions& options, std::string* markdown = nullptr);

}  // namespace throwkit::experiments
