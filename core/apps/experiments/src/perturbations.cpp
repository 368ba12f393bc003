// The cost of each perturbation (see perturbations.hpp).
#include "throwkit_apps/perturbations.hpp"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/progress.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/svg_plot.hpp"
#include "throwkit_apps/experiment_range.hpp"
#include "throwkit_apps/sim_trials.hpp"

namespace throwkit::experiments {
namespace {

namespace fs = std::filesystem;

std::string fmt(double v, int prec) {
  return std::isfinite(v) ? fmt_fixed(v, prec) : "n/a";  // no "-0.00" for rounding noise
}

void finish_stats(PerturbationStats& s) {
  if (s.errors.empty()) return;
  double sum = 0, sq = 0;
  for (double e : s.errors) sum += e;
  s.mean = sum / s.errors.size();
  for (double e : s.errors) sq += (e - s.mean) * (e - s.mean);
  s.std = s.errors.size() > 1 ? std::sqrt(sq / (s.errors.size() - 1)) : 0.0;
  s.max = *std::max_element(s.errors.begin(), s.errors.end());
}

// One feasible plan thrown once per row, each row with its part of the shared draw.
void throw_rows(const Simulator& sim, const ThrowPlan& plan, const SimPerturbation& drawn, PerturbationsResult& res) {
  for (std::size_t r = 0; r < perturbation_rows().size(); ++r) {
    const PerturbationRow& row = perturbation_rows()[r];
    SimPerturbation p;  // defaults: nominal delay, no offset, unit scales
    if (row.delay) p.release_delay = drawn.release_delay;
    if (row.box) p.box_offset = drawn.box_offset;
    if (row.mass) p.mass_scale = drawn.mass_scale;
    if (row.drag) p.drag_scale = drawn.drag_scale;
    SimOutcome o;
    try {
      o = sim.simulate(plan, p);
    } catch (const Error& e) {
      o.ok = false;
      o.reason = e.what();
    }
    PerturbationStats& s = res.rows[r];
    ++s.thrown;
    if (!o.ok) {
      ++s.unstable;
      continue;
    }
    s.errors.push_back(o.landing_error);
    if (o.in_box) ++s.in_box;
  }
}

// Mean (bar) and largest (tick) landing error of every perturbation, one row each.
std::string svg(const PerturbationsResult& c) {
  const auto& rows = perturbation_rows();
  const double n = static_cast<double>(rows.size());
  double vmax = 1;
  for (const auto& st : c.rows)
    if (std::isfinite(st.max)) vmax = std::max(vmax, st.max * 100);
  const double ph = 34 * n;
  svg::Figure f(700, 150 + ph, c.stem + ": landing error per perturbation");
  svg::Axes& ax = f.axes(230, 50, 420, ph, 0, vmax * 1.45, 0, n, false, false);
  svg::nice_range(ax.xlo, ax.xhi);
  ax.y_ticks = false;
  ax.frame("", "landing error (cm)", "");
  std::vector<double> mx, my;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const PerturbationStats& st = c.rows[r];
    const double y = n - 0.5 - static_cast<double>(r);
    f.text(ax.x0 - 8, ax.py(y) + 4, rows[r].name + " (" + std::to_string(st.in_box) + "/" + std::to_string(st.thrown) + ")",
           11, "end");
    if (!std::isfinite(st.mean)) continue;
    ax.hbar(y, st.mean * 100, 0.6, "#4a9a77", r == 0 ? "mean" : "");
    mx.push_back(st.max * 100);
    my.push_back(y);
    const double right = std::isfinite(st.max) ? std::max(st.mean, st.max) : st.mean;
    ax.text(right * 100 + 0.015 * (ax.xhi - ax.xlo), y - 0.15,
            "mean " + fmt(st.mean * 100, 2) + ", max " + fmt(st.max * 100, 2), "start", 10);
  }
  ax.markers(mx, my, "#d62728", "square", 3, "largest");
  ax.legend(230, 100 + ph, 2);
  return f.str();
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

// The JSON of one config and its markdown table rows.
nlohmann::json config_json(const PerturbationsResult& c, std::ostringstream& md) {
  const auto& rows = perturbation_rows();
  nlohmann::json jc = {{"config", c.file}, {"targets", c.targets}, {"feasible", c.feasible},
                       {"rows", nlohmann::json::array()}};
  auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const PerturbationStats& s = c.rows[r];
    jc["rows"].push_back({{"perturbation", rows[r].name}, {"thrown", s.thrown}, {"in_box", s.in_box},
                          {"unstable", s.unstable},
                          {"success_rate", s.thrown ? nlohmann::json(double(s.in_box) / s.thrown) : nullptr},
                          {"landing_error_mean", num(s.mean)}, {"landing_error_std", num(s.std)},
                          {"landing_error_max", num(s.max)}, {"landing_errors", s.errors}});
    md << "| " << c.stem << " | " << rows[r].name << " | " << s.thrown << " | " << s.in_box << " ("
       << (s.thrown ? fmt(100.0 * s.in_box / s.thrown, 1) : "n/a") << " %) | " << s.unstable << " | "
       << fmt(s.mean * 100, 2) << " ± " << fmt(s.std * 100, 2) << " | " << fmt(s.max * 100, 2) << " |\n";
  }
  md << "| " << c.stem << " | (" << c.feasible << " of " << c.targets << " targets feasible) | | | | | |\n";
  return jc;
}

}  // namespace

const std::vector<PerturbationRow>& perturbation_rows() {
  static const std::vector<PerturbationRow> r = {{"nominal", false, false, false, false},
                                                 {"opening delay", true, false, false, false},
                                                 {"box pose", false, true, false, false},
                                                 {"mass", false, false, true, false},
                                                 {"drag", false, false, false, true},
                                                 {"all", true, true, true, true}};
  return r;
}

PerturbationsResult run_perturbations_config(const std::string& file, const PerturbationsOptions& o) {
  PerturbationsResult res;
  Config cfg = load_config(file);
  res.file = file;
  res.stem = fs::path(file).stem().string();
  // The effector's declared capabilities (an unconfigured instance: cheap, before the setup).
  if (PluginRegistry::instance().create<EndEffector>(cfg.effector.alias)->capabilities().static_release)
    throw Error(file + ": bench perturbations draws finger-throw targets over the D4.5 experiment range; "
                       "use bench table1 --nominal for the pneumatic configs");
  auto setup = make_setup(cfg, SetupOptions{.progress = o.progress});
  const std::shared_ptr<const Simulator> sim = simulator_for(*setup);
  Planner planner(setup, load_planner_options(cfg));
  res.targets = o.targets;
  res.rows.assign(perturbation_rows().size(), PerturbationStats{});
  const ExperimentRange range;
  Progress bar("perturbations " + res.stem, static_cast<std::size_t>(o.targets), o.progress);
  for (int i = 0; i < o.targets; ++i) {
    const Eigen::Vector3d target = indexed_target(range, o.seed, i).position;  // bench table1's target i
    ThrowPlan plan = planner.plan(planner.make_query(target));
    bar.add();
    if (!plan.feasible) continue;
    ++res.feasible;
    const PerturbationModel full =
        PerturbationModel::for_plan(plan, setup->object.release_delay_min, setup->object.release_delay_max);
    throw_rows(*sim, plan, full.sample(o.seed, i), res);
  }
  bar.finish();
  for (auto& s : res.rows) finish_stats(s);
  return res;
}

nlohmann::json write_perturbations(const fs::path& out, const std::vector<PerturbationsResult>& results,
                                   const PerturbationsOptions& o, std::string* markdown) {
  nlohmann::json j = {{"schema_version", kOutputSchemaVersion},
                      {"command", "throwkit bench perturbations"},
                      {"targets_per_config", o.targets},
                      {"seed", o.seed},
                      {"configs", nlohmann::json::array()}};
  std::ostringstream md;
  md << "# Cost of each perturbation\n\n`throwkit bench perturbations --targets " << o.targets << " --seed " << o.seed
     << "`. The targets are the first " << o.targets
     << " of `throwkit bench table1` with the same seed; each feasible one is planned once and thrown once per "
        "row with only that perturbation (the draw shared by the rows). Landing error: horizontal distance of "
        "the crossing of the opening plane from the true box centre.\n\n"
     << "| config | perturbation | thrown | in box | unstable | landing error mean ± std (cm) | max (cm) |\n"
     << "|---|---|---|---|---|---|---|\n";
  for (const auto& c : results) {
    j["configs"].push_back(rounded(config_json(c, md)));
    write_file(out / (c.stem + "_perturbations.svg"), svg(c));
  }
  write_file(out / "perturbations.json", j.dump(2) + "\n");
  write_file(out / "perturbations.md", md.str());
  if (markdown) *markdown = md.str();
  return j;
}

}  // namespace throwkit::experiments
