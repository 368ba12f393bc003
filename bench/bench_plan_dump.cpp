// bench_plan_dump: the planner's output for seeded targets, one line per target, every float as
// a hex float (exact), for before/after comparisons of refactorings that must not change a plan.
//
//   build/bench/bench_plan_dump --config configs/panda_ball.yaml --targets 500 --seed 1 > a.txt
//   ... change the code, rebuild ...
//   build/bench/bench_plan_dump --config configs/panda_ball.yaml --targets 500 --seed 1 > b.txt
//   bench/compare_plan_dumps.py a.txt b.txt
//
// bench/plan_dump.sh runs it over every shipped config (the set the architecture acceptance
// names). Targets: 80 % uniform in the range given by --distance/--height (default: D4.5's
// experiment range, 0.6-1.3 m from the arm base, 0.05-0.3 m below it) at any azimuth, 20 % in a
// wider range (0.2-2.5 m, -0.5..0.3 m) so that infeasible outcomes are dumped too.
//
// Line format (tab-separated key=value fields; `reason` is last and may contain spaces):
//   i, target, status, feasible, candidates, trajectories, t_rel, q, qd, window, command, landing,
//   reason
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <random>
#include <sstream>
#include <string>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/setup.hpp"

namespace {

std::string hex(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}

std::string hex(const Eigen::VectorXd& v) {
  std::string s;
  for (int i = 0; i < v.size(); ++i) s += (i ? "," : "") + hex(v[i]);
  return s;
}

bool parse_pair(const std::string& s, double& a, double& b) {
  return std::sscanf(s.c_str(), "%lf,%lf", &a, &b) == 2 && std::isfinite(a) && std::isfinite(b) && a <= b;
}

int usage(const char* why) {
  std::fprintf(stderr,
               "%s\nusage: bench_plan_dump --config FILE [--targets N (500)] [--seed S (1)]\n"
               "       [--distance LO,HI (0.6,1.3)] [--height LO,HI (-0.3,-0.05)]\n",
               why);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  std::string config;
  long targets = 500;
  unsigned long seed = 1;
  double d_lo = 0.6, d_hi = 1.3, h_lo = -0.3, h_hi = -0.05;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (i + 1 >= argc) return usage(("missing value after " + a).c_str());
    const std::string v = argv[++i];
    char* end = nullptr;
    if (a == "--config") config = v;
    else if (a == "--targets") {
      targets = std::strtol(v.c_str(), &end, 10);
      if (*end || targets < 1 || targets > 1000000) return usage("--targets: expected 1..1000000");
    } else if (a == "--seed") {
      seed = std::strtoul(v.c_str(), &end, 10);
      if (*end) return usage("--seed: expected an unsigned integer");
    } else if (a == "--distance") {
      if (!parse_pair(v, d_lo, d_hi) || d_lo < 0) return usage("--distance: expected LO,HI with 0 <= LO <= HI (m)");
    } else if (a == "--height") {
      if (!parse_pair(v, h_lo, h_hi)) return usage("--height: expected LO,HI with LO <= HI (m)");
    } else {
      return usage(("unknown option " + a).c_str());
    }
  }
  if (config.empty()) return usage("--config is required");
  try {
    using namespace throwkit;
    Config cfg = load_config(config);
    auto setup = make_setup(cfg, SetupOptions{.progress = false});
    Planner planner(setup, load_planner_options(cfg));
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (long i = 0; i < targets; ++i) {
      const bool wide = u(rng) < 0.2;
      const double r = wide ? 0.2 + 2.3 * u(rng) : d_lo + (d_hi - d_lo) * u(rng);
      const double z = wide ? -0.5 + 0.8 * u(rng) : h_lo + (h_hi - h_lo) * u(rng);
      const double th = -M_PI + 2 * M_PI * u(rng);
      const Eigen::Vector3d t(r * std::cos(th), r * std::sin(th), z);
      const ThrowPlan p = planner.plan(planner.make_query(t));
      std::ostringstream os;
      os << "i=" << i << "\ttarget=" << hex(t[0]) << "," << hex(t[1]) << "," << hex(t[2]);
      os << "\tstatus=" << to_string(p.status);
      os << "\tfeasible=" << (p.feasible ? 1 : 0) << "\tcandidates=" << p.candidates
         << "\ttrajectories=" << p.trajectories;
      if (p.feasible) {
        os << "\tt_rel=" << hex(p.release.time) << "\tq=" << hex(p.release.q) << "\tqd=" << hex(p.release.qd)
           << "\twindow=" << hex(p.release.window_begin) << "," << hex(p.release.window_end) << ","
           << hex(p.release.landing_spread) << "\tcommand=" << p.command.kind << "," << hex(p.command.command_time)
           << "," << hex(p.command.pressure_bar) << "," << hex(p.command.valve_ms)
           << "\tlanding=" << hex(p.predicted_landing[0]) << "," << hex(p.predicted_landing[1]) << ","
           << hex(p.predicted_landing[2]) << "\tduration=" << hex(p.trajectory.duration());
      }
      os << "\treason=" << p.reason;
      std::printf("%s\n", os.str().c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_plan_dump: %s\n", e.what());
    return 1;
  }
  return 0;
}
