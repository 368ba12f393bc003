// `throwkit bench perturbations`: what each perturbation of the Table 1 harness costs. For each
// config, N seeded targets are drawn exactly as `throwkit bench table1` draws them (same seed ->
// same targets), each feasible target is planned once and thrown in the simulator once per row:
// nominal (opening delay = the plan's nominal delay, nothing else perturbed), then each
// perturbation of sim_trials.hpp alone (opening delay within the window, box pose error, mass,
// drag), then all of them together. The rows of one target share the perturbation draw (paired
// comparison), so a row's difference from the nominal row is that perturbation's cost.
//
// Writes <out>/perturbations.json, <out>/perturbations.md and <out>/<stem>_perturbations.svg (mean
// and max landing error per row).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/sim_trials.hpp"

namespace throwkit::cli {
namespace {

namespace fs = std::filesystem;

struct AblationArgs {
  std::vector<std::string> configs = {"configs/panda_ball.yaml", "configs/panda_ball_robust.yaml"};
  int targets = 40;
  std::uint64_t seed = 1;
  std::string out = "results/perturbations";
  bool json = false;
};

struct Row {
  std::string name;
  bool delay = false, box = false, mass = false, drag = false;
};
const std::vector<Row>& rows() {
  static const std::vector<Row> r = {{"nominal", false, false, false, false},
                                     {"opening delay", true, false, false, false},
                                     {"box pose", false, true, false, false},
                                     {"mass", false, false, true, false},
                                     {"drag", false, false, false, true},
                                     {"all", true, true, true, true}};
  return r;
}

struct RowStats {
  int thrown = 0, unstable = 0, in_box = 0;
  std::vector<double> errors;
  double mean = NAN, std = NAN, max = NAN;
};

struct ConfigAblation {
  std::string file, stem;
  int targets = 0, feasible = 0;
  std::vector<RowStats> rows;
};

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}

void finish_stats(RowStats& s) {
  if (s.errors.empty()) return;
  double sum = 0, sq = 0;
  for (double e : s.errors) sum += e;
  s.mean = sum / s.errors.size();
  for (double e : s.errors) sq += (e - s.mean) * (e - s.mean);
  s.std = s.errors.size() > 1 ? std::sqrt(sq / (s.errors.size() - 1)) : 0.0;
  s.max = *std::max_element(s.errors.begin(), s.errors.end());
}

ConfigAblation run_config(const std::string& file, const AblationArgs& a) {
  ConfigAblation res;
  Config cfg = load_config(file);
  res.file = file;
  res.stem = fs::path(file).stem().string();
  if (cfg.effector.alias == "effector/pneumatic")
    throw Error(file + ": bench perturbations draws finger-throw targets over the D4.5 experiment range; "
                       "use bench table1 --nominal for the pneumatic configs");
  auto setup = make_setup(cfg, SetupOptions{.progress = !a.json});
  std::shared_ptr<Simulator> sim = setup->simulator;
  if (!sim) {
    sim = PluginRegistry::instance().create<Simulator>("sim/mujoco");
    sim->configure(setup->ctx, YamlReader(YAML::Node(), cfg.file, "plugins.simulator.params"));
  }
  Planner planner(*setup, load_planner_options(cfg));
  res.targets = a.targets;
  res.rows.assign(rows().size(), RowStats{});
  Progress bar("perturbations " + res.stem, static_cast<std::size_t>(a.targets), !a.json);
  for (int i = 0; i < a.targets; ++i) {
    // The draw of `throwkit bench table1` (cmd_table1.cpp): target i depends only on (seed, i).
    std::seed_seq seq{static_cast<std::uint32_t>(a.seed), static_cast<std::uint32_t>(a.seed >> 32),
                      static_cast<std::uint32_t>(i), 0x7ab1e1u};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double dist = 0.6 + 0.7 * u(rng);
    const double az = -M_PI + 2 * M_PI * u(rng);
    const double h = -0.3 + 0.25 * u(rng);
    const Eigen::Vector3d target(dist * std::cos(az), dist * std::sin(az), h);
    ThrowPlan plan = planner.plan(planner.make_query(target));
    bar.add();
    if (!plan.feasible) continue;
    ++res.feasible;
    const PerturbationModel full =
        PerturbationModel::for_plan(plan, setup->object.release_delay_min, setup->object.release_delay_max);
    const SimPerturbation drawn = full.sample(a.seed, i);
    for (std::size_t r = 0; r < rows().size(); ++r) {
      const Row& row = rows()[r];
      SimPerturbation p;  // defaults: nominal delay, no offset, unit scales
      if (row.delay) p.release_delay = drawn.release_delay;
      if (row.box) p.box_offset = drawn.box_offset;
      if (row.mass) p.mass_scale = drawn.mass_scale;
      if (row.drag) p.drag_scale = drawn.drag_scale;
      SimOutcome o;
      try {
        o = sim->simulate(plan, p);
      } catch (const Error& e) {
        o.ok = false;
        o.reason = e.what();
      }
      RowStats& s = res.rows[r];
      ++s.thrown;
      if (!o.ok) {
        ++s.unstable;
        continue;
      }
      s.errors.push_back(o.landing_error);
      if (o.in_box) ++s.in_box;
    }
  }
  bar.finish();
  for (auto& s : res.rows) finish_stats(s);
  return res;
}

std::string svg(const ConfigAblation& c) {
  const int W = 560, rowh = 34, pad = 150, H = 60 + rowh * static_cast<int>(rows().size());
  double vmax = 0.01;
  for (const auto& s : c.rows)
    if (std::isfinite(s.max)) vmax = std::max(vmax, s.max * 100);
  const double scale = (W - pad - 30) / vmax;
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
    << "<text x='10' y='18' font-weight='bold'>" << c.stem << ": landing error per perturbation (cm; bar = mean, "
    << "tick = max)</text>\n";
  for (std::size_t r = 0; r < rows().size(); ++r) {
    const RowStats& s = c.rows[r];
    const double y = 36 + rowh * r;
    o << "<text x='10' y='" << y + 16 << "'>" << rows()[r].name << " (" << s.in_box << "/" << s.thrown << ")</text>\n";
    if (std::isfinite(s.mean))
      o << "<rect x='" << pad << "' y='" << y + 4 << "' width='" << s.mean * 100 * scale << "' height='18' fill='#4a7'/>\n"
        << "<line x1='" << pad + s.max * 100 * scale << "' x2='" << pad + s.max * 100 * scale << "' y1='" << y
        << "' y2='" << y + 26 << "' stroke='#c33' stroke-width='2'/>\n"
        << "<text x='" << pad + s.mean * 100 * scale + 4 << "' y='" << y + 18 << "'>" << fmt(s.mean * 100, 2)
        << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

void write_file(const fs::path& p, const std::string& text) {
  const fs::path tmp = p.string() + ".tmp";
  {
    std::ofstream f(tmp);
    if (!f) throw Error("bench perturbations: cannot write " + tmp.string() + " (check --out and its permissions)");
    f << text;
    if (!f) throw Error("bench perturbations: writing " + tmp.string() + " failed");
  }
  fs::rename(tmp, p);
}

CommandRegistration reg_perturbations(82, [](CLI::App& app) {
  auto* bench = get_or_add_subcommand(app, "bench", "Benchmarks");
  auto a = std::make_shared<AblationArgs>();
  auto* cmd = bench->add_subcommand(
      "perturbations", "Cost of each Table 1 perturbation alone (same targets and draws as bench table1)");
  cmd->add_option("--configs", a->configs, "Finger-release config YAMLs")->capture_default_str();
  cmd->add_option("--targets", a->targets, "Seeded targets per config")->capture_default_str()->check(
      CLI::Range(1, 100000));
  cmd->add_option("--seed", a->seed, "Seed (the same as bench table1's gives the same targets)")->capture_default_str();
  cmd->add_option("--out", a->out, "Results folder")->capture_default_str();
  cmd->add_flag("--json", a->json, "Print the JSON summary, no progress bar");
  cmd->callback([a] {
    if (a->configs.empty()) throw Error("bench perturbations: --configs needs at least one config YAML");
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec) throw Error("bench perturbations: cannot create --out " + a->out + ": " + ec.message());
    nlohmann::json j = {{"command", "throwkit bench perturbations"},
                        {"targets_per_config", a->targets},
                        {"seed", a->seed},
                        {"configs", nlohmann::json::array()}};
    std::ostringstream md;
    md << "# Cost of each perturbation\n\n`throwkit bench perturbations --targets " << a->targets << " --seed "
       << a->seed << "`. The targets are the first " << a->targets
       << " of `throwkit bench table1` with the same seed; each feasible one is planned once and thrown once per "
          "row with only that perturbation (the draw shared by the rows). Landing error: horizontal distance of "
          "the crossing of the opening plane from the true box centre.\n\n"
       << "| config | perturbation | thrown | in box | unstable | landing error mean ± std (cm) | max (cm) |\n"
       << "|---|---|---|---|---|---|---|\n";
    for (const auto& file : a->configs) {
      ConfigAblation c = run_config(file, *a);
      nlohmann::json jc = {{"config", c.file}, {"targets", c.targets}, {"feasible", c.feasible},
                           {"rows", nlohmann::json::array()}};
      for (std::size_t r = 0; r < rows().size(); ++r) {
        const RowStats& s = c.rows[r];
        auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
        jc["rows"].push_back({{"perturbation", rows()[r].name}, {"thrown", s.thrown}, {"in_box", s.in_box},
                              {"unstable", s.unstable},
                              {"success_rate", s.thrown ? nlohmann::json(double(s.in_box) / s.thrown) : nullptr},
                              {"landing_error_mean", num(s.mean)}, {"landing_error_std", num(s.std)},
                              {"landing_error_max", num(s.max)}, {"landing_errors", s.errors}});
        md << "| " << c.stem << " | " << rows()[r].name << " | " << s.thrown << " | " << s.in_box << " ("
           << (s.thrown ? fmt(100.0 * s.in_box / s.thrown, 1) : "n/a") << " %) | " << s.unstable << " | "
           << fmt(s.mean * 100, 2) << " ± " << fmt(s.std * 100, 2) << " | " << fmt(s.max * 100, 2) << " |\n";
      }
      j["configs"].push_back(jc);
      write_file(fs::path(a->out) / (c.stem + "_perturbations.svg"), svg(c));
      md << "| " << c.stem << " | (" << c.feasible << " of " << c.targets << " targets feasible) | | | | | |\n";
    }
    write_file(fs::path(a->out) / "perturbations.json", j.dump(2) + "\n");
    write_file(fs::path(a->out) / "perturbations.md", md.str());
    if (a->json) {
      for (auto& c : j["configs"])
        for (auto& r : c["rows"]) r.erase("landing_errors");
      print_json(j);
    } else {
      std::cout << md.str();
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
