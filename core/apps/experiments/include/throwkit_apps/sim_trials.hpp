#pragma once
// Seeded simulation trials of one plan: the perturbation model of the experiments (opening delay
// within the object's window, box position error sigma 1 cm per horizontal axis, object mass
// +-10 %, drag +-20 %), the statistics `bench table1` and `throwkit simulate` report, and the
// simulator an experiment runs.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "throwkit/simulator.hpp"

namespace throwkit {
struct Setup;
}

namespace throwkit::experiments {

struct PerturbationModel {
  bool enabled = true;           ///< false: every trial is the nominal one
  double delay_min = 0.04, delay_max = 0.14;  ///< uniform opening delay (s)
  double box_sigma = 0.01;       ///< box position error, normal per horizontal axis (m)
  double mass_rel = 0.10;        ///< mass scale uniform in [1 - mass_rel, 1 + mass_rel]
  double drag_rel = 0.20;        ///< drag scale uniform in [1 - drag_rel, 1 + drag_rel]

  /// The delay window of a plan's command (its delay_min/max when set, else the given defaults).
  static PerturbationModel for_plan(const ThrowPlan& plan, double default_min, double default_max);
  /// Trial `index` of the run seeded with `seed` (independent of how many trials run before it).
  /// Throws throwkit::Error when the bounds are invalid (delay_min > delay_max, mass_rel >= 1, ...).
  SimPerturbation sample(std::uint64_t seed, int index) const;
};

struct TrialResult {
  SimPerturbation perturbation;
  SimOutcome outcome;
};

struct TrialSummary {
  int trials = 0, successes = 0, failures_unstable = 0;
  double success_rate = 0;
  std::vector<double> landing_errors;  ///< m, every trial that ran (ok)
  double landing_error_mean = 0, landing_error_std = 0, landing_error_min = 0,
         landing_error_max = 0;  ///< m
  std::vector<TrialResult> results;
};

/// Runs `trials` seeded trials of `plan` (progress bar on stderr when `progress`). Throws
/// throwkit::Error when trials < 1 or the model's bounds are invalid.
TrialSummary run_trials(const Simulator& sim, const ThrowPlan& plan, const PerturbationModel& model,
                        int trials, std::uint64_t seed, bool progress);

/// The setup's simulator (the config's plugins.simulator) or, when the config names none, the
/// first loaded simulator plugin, configured with empty parameters. Throws throwkit::Error when
/// no simulator plugin is loaded (the message lists the loaded plugins).
std::shared_ptr<const Simulator> simulator_for(const Setup& setup);

}  // namespace throwkit::experiments
