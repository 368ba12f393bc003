#include "throwkit_apps/sim_trials.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "throwkit/error.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"

namespace throwkit::experiments {

PerturbationModel PerturbationModel::for_plan(const ThrowPlan& plan, double default_min,
                                              double default_max) {
  PerturbationModel m;
  const auto& c = plan.command;
  if (c.delay_max > 0 && c.delay_max >= c.delay_min) {
    m.delay_min = c.delay_min;
    m.delay_max = c.delay_max;
  } else {
    m.delay_min = default_min;
    m.delay_max = default_max;
  }
  return m;
}

SimPerturbation PerturbationModel::sample(std::uint64_t seed, int index) const {
  SimPerturbation p;
  if (!enabled) return p;
  if (!(delay_min >= 0 && delay_max >= delay_min) || !(box_sigma >= 0) || !(mass_rel >= 0 && mass_rel < 1) ||
      !(drag_rel >= 0 && drag_rel <= 1))
    throw Error("perturbation model: need 0 <= delay_min <= delay_max, box_sigma >= 0, 0 <= mass_rel < 1, "
                "0 <= drag_rel <= 1");
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(seq);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  p.release_delay = delay_min + (delay_max - delay_min) * u(rng);
  p.box_offset = Eigen::Vector3d(box_sigma * n(rng), box_sigma * n(rng), 0.0);
  p.mass_scale = 1.0 + mass_rel * (2 * u(rng) - 1);
  p.drag_scale = 1.0 + drag_rel * (2 * u(rng) - 1);
  return p;
}

TrialSummary run_trials(const Simulator& sim, const ThrowPlan& plan, const PerturbationModel& model,
                        int trials, std::uint64_t seed, bool progress) {
  if (trials < 1) throw Error("trials must be >= 1, got " + std::to_string(trials));
  TrialSummary s;
  s.trials = trials;
  Progress bar("simulating", static_cast<std::size_t>(trials), progress);
  for (int i = 0; i < trials; ++i) {
    TrialResult r;
    r.perturbation = model.sample(seed, i);
    r.outcome = sim.simulate(plan, r.perturbation);
    if (r.outcome.ok) {
      s.landing_errors.push_back(r.outcome.landing_error);
      if (r.outcome.in_box) ++s.successes;
    } else {
      ++s.failures_unstable;
    }
    s.results.push_back(std::move(r));
    bar.add();
  }
  bar.finish();
  s.success_rate = static_cast<double>(s.successes) / trials;
  if (!s.landing_errors.empty()) {
    double sum = 0, sq = 0;
    for (double e : s.landing_errors) sum += e;
    s.landing_error_mean = sum / s.landing_errors.size();
    for (double e : s.landing_errors) sq += (e - s.landing_error_mean) * (e - s.landing_error_mean);
    s.landing_error_std = s.landing_errors.size() > 1 ? std::sqrt(sq / (s.landing_errors.size() - 1)) : 0.0;
    s.landing_error_min = *std::min_element(s.landing_errors.begin(), s.landing_errors.end());
    s.landing_error_max = *std::max_element(s.landing_errors.begin(), s.landing_errors.end());
  }
  return s;
}

std::shared_ptr<const Simulator> simulator_for(const Setup& setup) {
  if (setup.simulator) return setup.simulator;
  auto sim = PluginRegistry::instance().create_first<Simulator>();
  sim->configure(setup.ctx, YamlReader(YAML::Node(), setup.config.file, "plugins.simulator.params"));
  return sim;
}

}  // namespace throwkit::experiments
