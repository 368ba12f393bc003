#pragma once
// Table 1 over several seeds (`throwkit bench table1 --seeds N` or `--seed-list a,b,...`): the
// experiment of table1.hpp is run once per seed, each seed's results go to <out>/seed<S>/ (the
// single-seed table1.json, table1.md and plots), and every figure of every config row is reported
// as the mean over the seeds with a 95 % confidence interval: Student's t on the per-seed values,
// mean +- t_{0.975, n-1} * s / sqrt(n) (s the sample standard deviation over the n seeds). The
// interval is about the mean over seeds of a figure, with each seed's figure as one observation;
// it says nothing about single throws.
//
// The summary is computed from the per-seed summaries (the JSON write_table1 returns, as stored
// in <out>/seed<S>/table1.json), so it can be recomputed from those files alone.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "throwkit_apps/table1.hpp"

namespace throwkit::experiments {

/// The two-sided 95 % quantile of Student's t with `df` degrees of freedom (t_{0.975, df}):
/// tabulated to 6 digits for df 1..30, the Cornish-Fisher expansion about the normal quantile
/// beyond (error below 1e-5). Throws throwkit::Error for df < 1.
double student_t_975(int df);

/// Mean and 95 % Student-t interval of per-seed values; non-finite values (a seed where the
/// figure is undefined, e.g. no throw simulated) are left out and counted in `missing`.
struct SeedInterval {
  int n = 0, missing = 0;
  double mean = NAN, sd = NAN, half_width = NAN, lo = NAN, hi = NAN;  ///< half_width etc.: NaN when n < 2
};
SeedInterval seed_interval(const std::vector<double>& values);

/// The figures reported per config row, each with its key in a per-seed summary entry:
/// planned_share (feasible / targets), in_box_thrown, in_box_all, landing_error_mean_m,
/// landing_error_max_m.
std::vector<std::string> table1_seed_figures();
/// Figure `name` of one config entry of a per-seed summary (NaN when undefined there).
double table1_seed_figure(const nlohmann::json& config_entry, const std::string& name);

/// The over-seeds summary of per-seed summaries (one per seed, same configs in the same order;
/// throws throwkit::Error naming the seed and config otherwise): per config, per figure, the
/// per-seed values and their SeedInterval; plus the seeds, the options and the interval's method.
nlohmann::json table1_seeds_summary(const std::vector<nlohmann::json>& per_seed, const Table1Options& options);
/// The report: the summary table (mean +- half-width [lo, hi]) and the per-seed table.
std::string table1_seeds_markdown(const nlohmann::json& summary);

/// A per-seed summary stored in `dir`/table1.json that was made with these options (seed,
/// throws, perturbations) and these configs, as the summary write_table1 returns (per-throw
/// records dropped); an empty JSON when the file is missing, unreadable or made otherwise.
nlohmann::json reusable_table1_seed(const std::filesystem::path& dir, const Table1Options& options,
                                    const std::vector<std::string>& configs);

}  // namespace throwkit::experiments
