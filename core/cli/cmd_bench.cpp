// `throwkit bench plan`: plan latency over the D4.5 experiment range (experiment_range.hpp,
// TargetStream), one thread; the ratio to the exhaustive variant; the
// verified replanning rate for a moving box; the feasible share with and without the Cartesian
// speed limit.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <map>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/format.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/progress.hpp"
#include "throwkit_apps/experiment_range.hpp"

namespace throwkit::cli {
namespace {

// CPU time of the calling thread (ms): less disturbed than wall time by other processes on a
// shared machine (time spent descheduled does not count).
double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

struct BenchArgs {
  std::string config = "configs/panda_ball.yaml";
  int targets = 200, replan_steps = 200;
  unsigned seed = 1;
  bool json = false;
};

CommandRegistration reg_bench(80, [](CLI::App& app) {
  auto* bench = get_or_add_subcommand(app, "bench", "Benchmarks");
  auto a = std::make_shared<BenchArgs>();
  auto* cmd = bench->add_subcommand("plan", "Plan latency, exhaustive ratio, replanning rate and feasible share");
  cmd->add_option("--config", a->config, "Config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->capture_default_str();
  cmd->add_option("--targets", a->targets, "Random targets in the experiment range")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--replan-steps", a->replan_steps, "Steps of the moving-box replanning run")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", a->seed, "Random seed")->capture_default_str();
  cmd->add_flag("--json", a->json, "Print JSON");
  cmd->callback([a] {
    using Clock = std::chrono::steady_clock;
    Config cfg = load_config(a->config);
    auto setup = make_setup(cfg, SetupOptions{.progress = !a->json});
    PlannerOptions opt = load_planner_options(cfg);
    Planner planner(setup, opt);
    PlannerOptions ex_opt = opt;
    ex_opt.exhaustive = true;
    Planner exhaustive(setup, ex_opt);
    PlannerOptions nocap_opt = opt;
    nocap_opt.cartesian_limit = false;
    Planner nocap(setup, nocap_opt);

    experiments::TargetStream stream(a->seed);
    std::vector<Eigen::Vector3d> targets;
    for (int i = 0; i < a->targets; ++i) targets.push_back(stream.next_position());
    std::vector<double> lat, lat_ex, lat_feasible, cpu, cpu_ex;
    std::map<std::string, std::vector<double>> stages;  // timing_ms per stage, best-first planner
    int feasible = 0, feasible_nocap = 0, same_best = 0, both = 0;
    {
      Progress prog("bench plan", targets.size(), !a->json);
      for (const auto& t : targets) {
        ThrowQuery q = planner.make_query(t);
        double c0 = thread_cpu_ms();
        auto t0 = Clock::now();
        ThrowPlan p = planner.plan(q);
        double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
        cpu.push_back(thread_cpu_ms() - c0);
        lat.push_back(ms);
        p.timing.for_each([&](std::string_view k, double v) {
          if (k != "total") stages[std::string(k)].push_back(v);
        });
        c0 = thread_cpu_ms();
        t0 = Clock::now();
        ThrowPlan pe = exhaustive.plan(q);
        lat_ex.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
        cpu_ex.push_back(thread_cpu_ms() - c0);
        if (p.feasible) {
          ++feasible;
          lat_feasible.push_back(ms);
        }
        if (p.feasible && pe.feasible) {
          ++both;
          if (std::abs(p.release.time - pe.release.time) < 1e-9) ++same_best;
        }
        if (nocap.plan(q).feasible) ++feasible_nocap;
        prog.add();
      }
    }
    // Moving box: the target slides along an arc at 0.3 m/s; replan at every step from rest.
    double replan_total = 0;
    int replan_ok = 0;
    for (int k = 0; k < a->replan_steps; ++k) {
      double th = -0.6 + 1.2 * k / std::max(1, a->replan_steps - 1);
      Eigen::Vector3d t(0.95 * std::cos(th), 0.95 * std::sin(th), -0.15);
      auto t0 = Clock::now();
      ThrowPlan p = planner.plan(planner.make_query(t));
      replan_total += std::chrono::duration<double>(Clock::now() - t0).count();
      replan_ok += p.feasible;
    }
    nlohmann::json j = {
        {"schema_version", kOutputSchemaVersion},
        {"config", cfg.file},
        {"targets", targets.size()},
        {"median_ms", percentile(lat, 0.5)},
        {"p99_ms", percentile(lat, 0.99)},
        {"median_ms_feasible", percentile(lat_feasible, 0.5)},
        {"cpu_median_ms", percentile(cpu, 0.5)},
        {"cpu_p99_ms", percentile(cpu, 0.99)},
        {"exhaustive_cpu_median_ms", percentile(cpu_ex, 0.5)},
        {"exhaustive_median_ms", percentile(lat_ex, 0.5)},
        {"exhaustive_p99_ms", percentile(lat_ex, 0.99)},
        {"speedup_vs_exhaustive", percentile(lat_ex, 0.5) / percentile(lat, 0.5)},
        {"same_best_as_exhaustive", both ? static_cast<double>(same_best) / both : NAN},
        {"feasible_share", static_cast<double>(feasible) / targets.size()},
        {"feasible_share_without_cartesian_limit", static_cast<double>(feasible_nocap) / targets.size()},
        {"replan_hz", a->replan_steps / replan_total},
        {"replan_feasible_share", static_cast<double>(replan_ok) / a->replan_steps},
        {"threads", 1}};
    nlohmann::json st = nlohmann::json::object();
    for (const auto& [k, v] : stages) st[k] = {{"median_ms", percentile(v, 0.5)}, {"p99_ms", percentile(v, 0.99)}};
    j["stage_ms"] = st;
    j = rounded(j);
    if (a->json) {
      print_json(j);
    } else {
      auto f = [&](const char* key, int decimals) {
        return fmt_fixed(j[key].is_number() ? j[key].get<double>() : NAN, decimals);
      };
      std::cout << "plan latency over " << targets.size() << " targets: median " << f("median_ms", 3) << " ms, p99 "
                << f("p99_ms", 3) << " ms (exhaustive: median " << f("exhaustive_median_ms", 3) << " ms, x"
                << f("speedup_vs_exhaustive", 1) << ")\nfeasible share " << f("feasible_share", 3)
                << " (without the Cartesian limit: " << f("feasible_share_without_cartesian_limit", 3)
                << ")\nreplanning " << f("replan_hz", 1) << " Hz (moving box, " << a->replan_steps << " steps)\n";
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
