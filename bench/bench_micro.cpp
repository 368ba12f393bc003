// Micro-benchmarks of the hot paths, one Google Benchmark binary:
//   build/bench/bench_micro [--benchmark_filter=...] [--benchmark_format=json]
// BRT build (gravity, drag), jerk-limited generation (7 DoF, random inputs), hedgehog matching
// (proposals for one target), and the full verified plan.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "throwkit/brt.hpp"
#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_apps/experiment_range.hpp"

using namespace throwkit;

namespace {
std::shared_ptr<Setup> shared_setup_of(const std::string& name) {
  static std::map<std::string, std::shared_ptr<Setup>> cache;
  auto& s = cache[name];
  if (!s) s = make_setup(load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/" + name), SetupOptions{.progress = false});
  return s;
}
Setup& setup_of(const std::string& name) { return *shared_setup_of(name); }

// n targets over the experiment range (TargetStream, seed 42).
std::vector<Eigen::Vector3d> targets(int n) {
  experiments::TargetStream stream(42);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) out.push_back(stream.next_position());
  return out;
}

void BM_BrtBuild(benchmark::State& st, const char* config) {
  Setup& s = setup_of(config);
  BrtParams params = load_brt_params(YamlReader(s.config.brt, s.config.file, "brt"), s.object, s.config.env);
  size_t states = 0;
  for (auto _ : st) {
    auto brt = Brt::build(*s.flight, params, nullptr);
    states = brt->size();
    benchmark::DoNotOptimize(brt);
  }
  st.counters["states"] = static_cast<double>(states);
  st.counters["landing_samples"] = params.landing.count();
}
BENCHMARK_CAPTURE(BM_BrtBuild, gravity, "panda_ball.yaml")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_BrtBuild, drag, "panda_box.yaml")->Unit(benchmark::kMillisecond);

void BM_JerkLimited7(benchmark::State& st) {
  Setup& s = setup_of("panda_ball.yaml");
  KinematicLimits lim = kinematic_limits(s.robot);
  std::mt19937 rng(7);
  std::vector<TrajectoryRequest> reqs;
  for (int k = 0; k < 256; ++k) {
    TrajectoryRequest r;
    r.start = JointState::zeros(7);
    r.target = JointState::zeros(7);
    for (int i = 0; i < 7; ++i) {
      std::uniform_real_distribution<double> q(lim.q_min[i] + 0.2, lim.q_max[i] - 0.2);
      std::uniform_real_distribution<double> v(-0.5 * lim.qd_max[i], 0.5 * lim.qd_max[i]);
      r.start.q[i] = q(rng);
      r.target.q[i] = q(rng);
      r.start.qd[i] = v(rng);
      r.target.qd[i] = v(rng);
    }
    r.braking = false;
    reqs.push_back(r);
  }
  size_t k = 0, ok = 0;
  for (auto _ : st) {
    auto res = s.trajectory->generate(reqs[k++ % reqs.size()], lim);
    ok += res.ok;
    benchmark::DoNotOptimize(res);
  }
  st.counters["success_rate"] = static_cast<double>(ok) / static_cast<double>(k);
}
BENCHMARK(BM_JerkLimited7)->Unit(benchmark::kMicrosecond);

void BM_Matching(benchmark::State& st) {
  Setup& s = setup_of("panda_ball.yaml");
  Planner planner(shared_setup_of("panda_ball.yaml"), PlannerOptions{});
  auto ts = targets(64);
  size_t k = 0, cands = 0;
  for (auto _ : st) {
    ThrowQuery q = planner.make_query(ts[k++ % ts.size()]);
    for (const auto& f : s.feasibility)
      if (f->capabilities().proposes) cands += f->propose(q).candidates.size();
  }
  st.counters["candidates_per_query"] = static_cast<double>(cands) / static_cast<double>(k);
}
BENCHMARK(BM_Matching)->Unit(benchmark::kMicrosecond);

void BM_Plan(benchmark::State& st, bool exhaustive) {
  Setup& s = setup_of("panda_ball.yaml");
  PlannerOptions o = load_planner_options(s.config);
  o.exhaustive = exhaustive;
  Planner planner(shared_setup_of("panda_ball.yaml"), o);
  auto ts = targets(64);
  size_t k = 0, feasible = 0;
  for (auto _ : st) {
    ThrowPlan p = planner.plan(planner.make_query(ts[k++ % ts.size()]));
    feasible += p.feasible;
  }
  st.counters["feasible_share"] = static_cast<double>(feasible) / static_cast<double>(k);
}
BENCHMARK_CAPTURE(BM_Plan, best_first, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Plan, exhaustive, true)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
