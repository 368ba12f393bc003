// bench_fcl: time of the feasibility/fcl trajectory check (robot + held object vs mounting
// surface, own base, self and the target box) per trajectory, one thread, in thread CPU time
// (clock_gettime(CLOCK_THREAD_CPUTIME_ID): the machine is shared).
//
//   bench_fcl [--config C] [--count N] [--seed S] [--reps R]
//     Random trajectories: trajectory/jerk_limited from the limits midpoint to random throw
//     states (targets within +-35 % of each joint range, |qd| <= 0.6 qd_max) with braking tail,
//     checked without a target box.
//   bench_fcl --planned [--config C] [--targets N] [--seed S] [--reps R]
//   --only-checker: time (a) alone (for profiling; no comparison)
//     The planner's own trajectories: the same N (default 200) targets as `throwkit bench plan`
//     (experiment_range.hpp, TargetStream(seed)), planned with the config's planner; every
//     feasible plan's trajectory is checked as the plugin checks it (check_trajectory with the
//     plan's target box and the config's box depth, the plugin's params from the config).
//
// Each figure is the median over R repetitions per trajectory, then median and p99 over the
// trajectories, for
//   (a) the checker (fcl_check::CollisionChecker),
//   (b) the reference checker fcl_check::v1 (tests/reference/fcl_v1), and
//   (c) every sample checked: check_configuration() at every grid sample of the same step
//       (surface and self only, no box: the every-sample reference of test_fcl),
// with the ratios against (a) from the same run, the samples evaluated per trajectory, and a
// dump-style comparison of (a) and (b): ok, time, distance, link, obstacle, reason and step
// must be identical for every trajectory (the count of differences is printed; exit code 3 if
// any).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "reference/fcl_v1/collision_checker_v1.hpp"
#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/trajectory.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_apps/experiment_range.hpp"
#include "throwkit_fcl/collision_checker.hpp"

using namespace throwkit;

namespace {
double pct(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5));
  return v[i];
}

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

// Median CPU time (ms) of `reps` calls of f.
double time_ms(int reps, const std::function<void()>& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const double c0 = cpu_ms();
    f();
    t.push_back(cpu_ms() - c0);
  }
  return pct(t, 0.5);
}

bool same(const fcl_check::Result& a, const fcl_check::Result& b) {
  return a.ok == b.ok && a.time == b.time && a.distance == b.distance && a.link == b.link &&
         a.obstacle == b.obstacle && a.reason == b.reason && a.step == b.step;
}

// Every sample of the checker's grid through check_configuration (test_fcl's reference).
fcl_check::Result every_sample(const fcl_check::CollisionChecker& ck, const Trajectory& tr, int& checked) {
  const double dt = ck.sampling_step(tr), T = tr.duration(), t_rel = tr.target_time();
  const long steps = static_cast<long>(std::ceil(T / dt - 1e-9));
  bool rel_done = !(t_rel > 0 && t_rel < T);
  checked = 0;
  auto one = [&](double t) {
    ++checked;
    return ck.check_configuration(tr.state_at(t).q, t <= t_rel, t);
  };
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(static_cast<double>(k) * dt, T);
    if (!rel_done && t > t_rel) {
      rel_done = true;
      fcl_check::Result r = one(t_rel);
      if (!r.ok) return r;
    }
    fcl_check::Result r = one(t);
    if (!r.ok) return r;
  }
  return {};
}

struct Case {
  Trajectory traj;
  bool box = false;
  TargetBox target;
};

int run(const std::vector<Case>& cases, const fcl_check::CollisionChecker& ck,
        const fcl_check::v1::CollisionChecker& ck1, double depth, int reps, const char* what, bool only) {
  if (only) {  // (a) alone, for profiling
    std::vector<double> t;
    for (const Case& c : cases)
      t.push_back(time_ms(reps, [&] { (void)(c.box ? ck.check_trajectory(c.traj, c.target, depth) : ck.check_trajectory(c.traj)); }));
    std::printf("%s: (a) checker alone: median %.4f ms, p99 %.4f ms\n", what, pct(t, 0.5), pct(t, 0.99));
    std::vector<size_t> idx(t.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::sort(idx.begin(), idx.end(), [&](size_t x, size_t y) { return t[x] > t[y]; });
    for (size_t i = 0; i < std::min<size_t>(5, idx.size()); ++i) {
      const Case& c = cases[idx[i]];
      const fcl_check::Result r = c.box ? ck.check_trajectory(c.traj, c.target, depth) : ck.check_trajectory(c.traj);
      std::printf("  slowest %zu: trajectory %zu, %.4f ms, %d samples, duration %.3f s\n", i, idx[i], t[idx[i]],
                  r.samples, c.traj.duration());
    }
    return 0;
  }
  std::vector<double> t_new, t_v1, t_every, s_new, s_v1, s_every, step;
  int rejected = 0, differ = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    fcl_check::Result r, r1, re;
    int checked = 0;
    auto f_new = [&] { r = c.box ? ck.check_trajectory(c.traj, c.target, depth) : ck.check_trajectory(c.traj); };
    auto f_v1 = [&] { r1 = c.box ? ck1.check_trajectory(c.traj, c.target, depth) : ck1.check_trajectory(c.traj); };
    auto f_every = [&] { re = every_sample(ck, c.traj, checked); };
    // interleaved, so that load changes on the shared machine hit all three alike
    t_new.push_back(time_ms(reps, f_new));
    t_v1.push_back(time_ms(reps, f_v1));
    t_every.push_back(time_ms(std::max(1, reps / 3), f_every));
    s_new.push_back(r.samples);
    s_v1.push_back(r1.samples);
    s_every.push_back(checked);
    step.push_back(r.step * 1e3);
    rejected += !r.ok;
    if (!same(r, r1)) {
      ++differ;
      std::printf("  DIFFERENT on %s trajectory %zu: new %s (t %.17g, d %.17g, %s / %s, step %.17g) | v1 %s "
                  "(t %.17g, d %.17g, %s / %s, step %.17g)\n",
                  what, i, r.ok ? "ok" : r.reason.c_str(), r.time, r.distance, r.link.c_str(),
                  r.obstacle.c_str(), r.step, r1.ok ? "ok" : r1.reason.c_str(), r1.time, r1.distance,
                  r1.link.c_str(), r1.obstacle.c_str(), r1.step);
    }
    if (!c.box && r.ok != re.ok)
      std::printf("  NOTE %s trajectory %zu: every-sample check %s, checker %s\n", what, i,
                  re.ok ? "passes" : re.reason.c_str(), r.ok ? "passes" : r.reason.c_str());
  }
  std::printf("%s: %zu trajectories, %d rejected by the checker; median step %.3f ms\n", what, cases.size(),
              rejected, pct(step, 0.5));
  std::printf("  (a) checker:            median %.4f ms, p99 %.4f ms CPU per trajectory; samples evaluated "
              "median %.0f, mean %.1f\n",
              pct(t_new, 0.5), pct(t_new, 0.99), pct(s_new, 0.5),
              s_new.empty() ? 0.0 : std::accumulate(s_new.begin(), s_new.end(), 0.0) / s_new.size());
  std::printf("  (b) v1 (previous):      median %.4f ms, p99 %.4f ms; samples median %.0f, mean %.1f; "
              "ratio (b)/(a) median %.2fx, p99 %.2fx\n",
              pct(t_v1, 0.5), pct(t_v1, 0.99), pct(s_v1, 0.5),
              s_v1.empty() ? 0.0 : std::accumulate(s_v1.begin(), s_v1.end(), 0.0) / s_v1.size(),
              pct(t_v1, 0.5) / pct(t_new, 0.5), pct(t_v1, 0.99) / pct(t_new, 0.99));
  std::printf("  (c) every sample:       median %.4f ms, p99 %.4f ms; samples median %.0f%s; ratio (c)/(a) "
              "median %.1fx\n",
              pct(t_every, 0.5), pct(t_every, 0.99), pct(s_every, 0.5),
              cases.empty() || !cases[0].box ? "" : " (no box tests)", pct(t_every, 0.5) / pct(t_new, 0.5));
  std::printf("  (a) vs (b) results (ok, time, distance, link, obstacle, reason, step): %d of %zu differ\n",
              differ, cases.size());
  return differ;
}
}  // namespace

int main(int argc, char** argv) {
  std::string config = std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml";
  int count = 300, targets = 200, reps = 5;
  unsigned seed = 1;
  bool planned = false, only = false;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--config" && i + 1 < argc) config = argv[++i];
    else if (a == "--count" && i + 1 < argc) count = std::atoi(argv[++i]);
    else if (a == "--targets" && i + 1 < argc) targets = std::atoi(argv[++i]);
    else if (a == "--seed" && i + 1 < argc) seed = static_cast<unsigned>(std::atoi(argv[++i]));
    else if (a == "--reps" && i + 1 < argc) reps = std::max(1, std::atoi(argv[++i]));
    else if (a == "--planned") planned = true;
    else if (a == "--only-checker") only = true;
    else {
      std::fprintf(stderr,
                   "usage: bench_fcl [--config C] [--count N] [--seed S] [--reps R]\n"
                   "       bench_fcl --planned [--config C] [--targets N] [--seed S] [--reps R]\n"
                   "       (either with --only-checker: the checker alone, for profiling)\n");
      return 1;
    }
  }
  try {
    Config cfg = load_config(config);
    auto s = make_setup(cfg, SetupOptions{.load_plugins = planned, .progress = false});
    // The plugin's parameters from the config (as feasibility/fcl reads them).
    fcl_check::Params p;
    for (const auto& spec : cfg.feasibility)
      if (spec.alias == "feasibility/fcl") p = fcl_check::Params::load(plugin_params(spec, cfg.file));
    fcl_check::CollisionChecker ck(s->robot, &s->object, s->config.env, p);
    fcl_check::v1::CollisionChecker ck1(s->robot, &s->object, s->config.env, p);
    std::vector<Case> cases;
    if (planned) {
      PlannerOptions opt = load_planner_options(cfg);
      Planner planner(s, opt);
      experiments::TargetStream stream(seed);
      int feasible = 0;
      for (int i = 0; i < targets; ++i) {
        const Eigen::Vector3d t = stream.next_position();
        ThrowPlan pl = planner.plan(planner.make_query(t));
        if (!pl.feasible) continue;
        ++feasible;
        cases.push_back(Case{pl.trajectory, p.check_target_box, pl.box});
      }
      std::printf("bench_fcl --planned: %d targets (seed %u, %s), %d feasible plans; reps %d\n", targets, seed,
                  config.c_str(), feasible, reps);
    } else {
      auto gen = PluginRegistry::instance().create<TrajectoryGenerator>("trajectory/jerk_limited");
      gen->configure(s->ctx, YamlReader(YAML::Node(), "bench", "params"));
      const KinematicLimits lim = kinematic_limits(s->robot);
      std::mt19937 rng(seed);
      const int n = s->robot.total_dof(), na = s->robot.dof();
      while (static_cast<int>(cases.size()) < count) {
        TrajectoryRequest rq;
        rq.start = JointState::zeros(n);
        rq.target = JointState::zeros(n);
        rq.start.q.head(na) = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
        rq.target.q = rq.start.q;
        for (int i = 0; i < na; ++i) {
          const double span = 0.35 * (s->robot.limits.q_max[i] - s->robot.limits.q_min[i]);
          rq.target.q[i] = std::clamp(rq.start.q[i] + std::uniform_real_distribution<double>(-span, span)(rng),
                                      s->robot.limits.q_min[i] + 0.05, s->robot.limits.q_max[i] - 0.05);
          rq.target.qd[i] = std::uniform_real_distribution<double>(-0.6, 0.6)(rng) * s->robot.limits.qd_max[i];
        }
        auto r = gen->generate(rq, lim);
        if (r.ok) cases.push_back(Case{std::move(r.trajectory), false, TargetBox{}});
      }
      std::printf("bench_fcl: %d random trajectories (seed %u, %s); reps %d\n", count, seed, config.c_str(), reps);
    }
    const int differ = run(cases, ck, ck1, s->config.env.box_depth, reps, planned ? "planned" : "random", only);
    return differ ? 3 : 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_fcl: error: %s\n", e.what());
    return 1;
  }
}
