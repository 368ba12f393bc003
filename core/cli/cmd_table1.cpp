// `throwkit bench table1`: the experiment of DARKO D4.5 Table 1 in the simulator. For each config
// (object x release strategy) N seeded targets are drawn in the experiment range (box 33 x 23 cm,
// 0.6-1.3 m from the arm base, 0.05-0.3 m below it, random azimuth [D4.5 Table 1]); each target is
// planned and, when feasible, thrown once in the simulator (config plugins.simulator, default
// sim/mujoco) with seeded perturbations (opening delay uniform in the object's window, box
// position error sigma 1 cm per horizontal axis, mass +-10 %, drag +-20 %; see sim_trials.hpp).
// Infeasible targets are counted and reported on their own, never dropped. Pneumatic configs
// (effector/pneumatic) draw targets at the config's default distance (0.85 m beyond reach) with
// random azimuth (full circle: the arm turns to face it) and height; D4.5 reports a maximum error of
// 15 cm for them [D4.5 3.3]. --perturb selects a subset of the perturbations (their costs alone).
//
// Writes <out>/table1.json, <out>/table1.md and per config <stem>_scatter.svg (landing points over
// the box outline, box frame) and <stem>_map.svg (success over distance x height).
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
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
using Clock = std::chrono::steady_clock;

struct Table1Args {
  std::vector<std::string> configs = {"configs/panda_ball.yaml",          "configs/panda_box.yaml",
                                      "configs/panda_ball_robust.yaml",   "configs/panda_box_robust.yaml",
                                      "configs/panda_pneumatic_pollen.yaml",
                                      "configs/panda_pneumatic_dishwasher.yaml"};
  int throws = 200;
  std::uint64_t seed = 1;
  std::string out = "results/table1";
  bool json = false, nominal = false;
  /// Perturbations applied (subset of delay, box, mass, drag); empty = all of them.
  std::vector<std::string> perturb;
};

bool perturbs(const Table1Args& a, const std::string& what) {
  return a.perturb.empty() || std::find(a.perturb.begin(), a.perturb.end(), what) != a.perturb.end();
}

// D4.5 Table 1 (real Panda, 3D-printed ball and cardboard box; success rate, landing error
// mean +- std in cm) [D4.5 Table 1].
struct Reference {
  double success = NAN, err_mean_cm = NAN, err_std_cm = NAN;
};
Reference reference_for(const std::string& object) {
  if (object == "ball") return {0.88, 7.60, 4.13};
  if (object == "cardboard_box") return {0.79, 12.48, 5.79};
  return {};
}
// D4.5 section 3.3: the pneumatic hand-tool threw the pollen and dishwasher filters 0.85 m beyond
// the arm's working area "with a maximum error of 15 cm" (no success rate, no mean) [D4.5 3.3].
double reference_max_cm(const std::string& object) {
  return object == "pollen_filter" || object == "dishwasher_filter" ? 15.0 : NAN;
}

struct Throw {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance = 0, height = 0;
  bool feasible = false, planner_error = false, simulated = false, sim_ok = false, in_box = false;
  std::string reason;
  SimPerturbation pert;
  Eigen::Vector2d landing_box = Eigen::Vector2d::Zero();  ///< landing in the true box frame (m)
  Eigen::Vector2d box_size{0.33, 0.23};
  double landing_error = 0, plan_ms = 0, sim_ms = 0, max_tracking_error = 0;
};

struct ConfigResult {
  std::string file, stem, object, effector;
  bool robust = false, pneumatic = false;
  double dist_lo = 0.6, dist_hi = 1.3, h_lo = -0.3, h_hi = -0.05;
  std::vector<Throw> throws;
  int feasible = 0, infeasible = 0, planner_errors = 0, simulated = 0, unstable = 0, successes = 0;
  double err_mean = NAN, err_std = NAN, err_min = NAN, err_max = NAN;
  std::map<std::string, int> infeasible_reasons;
  double wall_s = 0;
};

// Short class of an infeasible reason: text up to the first ':' or '(' (at most 80 characters),
// digit runs replaced by N.
std::string reason_class(const std::string& r) {
  std::size_t cut = std::min({r.find(':'), r.find('('), std::size_t{80}});
  std::string s;
  for (char ch : r.substr(0, cut))  // counts ("1430 static poses") -> "N", so classes group
    if (!std::isdigit(static_cast<unsigned char>(ch)))
      s += ch;
    else if (s.empty() || s.back() != 'N')
      s += 'N';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s.empty() ? "(no reason)" : s;
}

std::string fmt(double v, int prec) {
  if (!std::isfinite(v)) return "n/a";
  std::ostringstream o;
  o << std::fixed << std::setprecision(prec) << v;
  return o.str();
}

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p);
  if (!f) throw Error("bench table1: cannot write " + p.string() + " (check --out and its permissions)");
  f << text;
  if (!f) throw Error("bench table1: writing " + p.string() + " failed");
}

ConfigResult run_config(const std::string& file, const Table1Args& a) {
  ConfigResult res;
  Config cfg = load_config(file);
  res.file = file;
  res.stem = fs::path(file).stem().string();
  res.effector = cfg.effector.alias;
  res.pneumatic = cfg.effector.alias == "effector/pneumatic";
  auto setup = make_setup(cfg, SetupOptions{.progress = !a.json});
  res.object = setup->object.name;
  std::shared_ptr<Simulator> sim = setup->simulator;
  if (!sim) {
    sim = PluginRegistry::instance().create<Simulator>("sim/mujoco");
    sim->configure(setup->ctx, YamlReader(YAML::Node(), cfg.file, "plugins.simulator.params"));
  }
  Planner planner(*setup, load_planner_options(cfg));
  res.robust = planner.options().robust;
  if (res.pneumatic) {
    if (!cfg.default_target)
      throw Error(file + ": a pneumatic config needs target_box.default_target for bench table1 (its distance "
                         "sets the throw distance)");
    const double d = cfg.default_target->head<2>().norm();
    res.dist_lo = res.dist_hi = d;
  }

  const auto t_start = Clock::now();
  Progress bar("table1 " + res.stem, static_cast<std::size_t>(a.throws), !a.json);
  for (int i = 0; i < a.throws; ++i) {
    // Target i depends only on (seed, i): every config sees the same draws.
    std::seed_seq seq{static_cast<std::uint32_t>(a.seed), static_cast<std::uint32_t>(a.seed >> 32),
                      static_cast<std::uint32_t>(i), 0x7ab1e1u};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Throw t;
    t.distance = res.dist_lo + (res.dist_hi - res.dist_lo) * u(rng);
    const double az = -M_PI + 2 * M_PI * u(rng);
    t.height = res.h_lo + (res.h_hi - res.h_lo) * u(rng);
    t.target = Eigen::Vector3d(t.distance * std::cos(az), t.distance * std::sin(az), t.height);

    ThrowPlan plan;
    auto t0 = Clock::now();
    try {
      plan = planner.plan(planner.make_query(t.target));
    } catch (const Error& e) {
      t.planner_error = true;
      t.reason = std::string("planner error: ") + e.what();
    }
    t.plan_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    if (!t.planner_error && !plan.feasible) t.reason = plan.reason;
    t.feasible = !t.planner_error && plan.feasible;
    if (t.feasible) {
      PerturbationModel model =
          PerturbationModel::for_plan(plan, setup->object.release_delay_min, setup->object.release_delay_max);
      model.enabled = !a.nominal;
      // --perturb: the others off (the opening delay then stays at the plan's nominal one).
      if (!perturbs(a, "delay")) model.delay_min = model.delay_max = plan.command.expected_delay;
      if (!perturbs(a, "box")) model.box_sigma = 0;
      if (!perturbs(a, "mass")) model.mass_rel = 0;
      if (!perturbs(a, "drag")) model.drag_rel = 0;
      t.pert = model.sample(a.seed, i);
      t0 = Clock::now();
      SimOutcome o;
      try {
        o = sim->simulate(plan, t.pert);
      } catch (const Error& e) {
        o.ok = false;
        o.reason = std::string("simulator error: ") + e.what();
      }
      t.sim_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      t.simulated = true;
      t.sim_ok = o.ok;
      t.in_box = o.ok && o.in_box;
      t.landing_error = o.landing_error;
      t.max_tracking_error = o.max_tracking_error;
      t.reason = o.reason;
      t.box_size = plan.box.size;
      const Eigen::Vector3d true_centre = plan.box.center + t.pert.box_offset;
      const Eigen::Vector3d rel = o.landing - true_centre;
      const double c = std::cos(plan.box.yaw), s = std::sin(plan.box.yaw);
      t.landing_box = Eigen::Vector2d(c * rel.x() + s * rel.y(), -s * rel.x() + c * rel.y());
    }
    res.throws.push_back(std::move(t));
    bar.add();
  }
  bar.finish();
  res.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();

  std::vector<double> errs;
  for (const auto& t : res.throws) {
    if (t.planner_error) {
      ++res.planner_errors;
      ++res.infeasible_reasons[reason_class(t.reason)];
    } else if (!t.feasible) {
      ++res.infeasible;
      ++res.infeasible_reasons[reason_class(t.reason)];
    } else {
      ++res.feasible;
      ++res.simulated;
      if (!t.sim_ok) {
        ++res.unstable;
      } else {
        errs.push_back(t.landing_error);
        if (t.in_box) ++res.successes;
      }
    }
  }
  if (!errs.empty()) {
    double sum = 0, sq = 0;
    for (double e : errs) sum += e;
    res.err_mean = sum / errs.size();
    for (double e : errs) sq += (e - res.err_mean) * (e - res.err_mean);
    res.err_std = errs.size() > 1 ? std::sqrt(sq / (errs.size() - 1)) : 0.0;
    res.err_min = *std::min_element(errs.begin(), errs.end());
    res.err_max = *std::max_element(errs.begin(), errs.end());
  }
  return res;
}

double rate(int k, int n) { return n > 0 ? static_cast<double>(k) / n : NAN; }

nlohmann::json to_json(const ConfigResult& r) {
  const Reference ref = reference_for(r.object);
  nlohmann::json reasons = nlohmann::json::object();
  for (const auto& [k, v] : r.infeasible_reasons) reasons[k] = v;
  nlohmann::json throws = nlohmann::json::array();
  for (const auto& t : r.throws) {
    nlohmann::json j = {{"target", vec(t.target)},       {"distance", t.distance}, {"height", t.height},
                        {"feasible", t.feasible},        {"planner_error", t.planner_error},
                        {"simulated", t.simulated},      {"plan_ms", t.plan_ms}};
    if (!t.feasible) j["reason"] = t.reason;
    if (t.simulated) {
      j["sim_ok"] = t.sim_ok;
      j["in_box"] = t.in_box;
      j["sim_reason"] = t.reason;
      j["landing_error"] = t.landing_error;
      j["landing_box_frame"] = {t.landing_box.x(), t.landing_box.y()};
      j["release_delay"] = t.pert.release_delay;
      j["box_offset"] = vec(t.pert.box_offset);
      j["mass_scale"] = t.pert.mass_scale;
      j["drag_scale"] = t.pert.drag_scale;
      j["max_tracking_error"] = t.max_tracking_error;
      j["sim_ms"] = t.sim_ms;
    }
    throws.push_back(j);
  }
  return {{"config", r.file},
          {"object", r.object},
          {"effector", r.effector},
          {"robust", r.robust},
          {"pneumatic", r.pneumatic},
          {"target_range", {{"distance", {r.dist_lo, r.dist_hi}}, {"height", {r.h_lo, r.h_hi}}}},
          {"throws", static_cast<int>(r.throws.size())},
          {"feasible", r.feasible},
          {"infeasible", r.infeasible},
          {"planner_errors", r.planner_errors},
          {"simulated", r.simulated},
          {"unstable", r.unstable},
          {"successes", r.successes},
          {"success_rate_simulated", num(rate(r.successes, r.simulated))},
          {"success_rate_all_targets", num(rate(r.successes, static_cast<int>(r.throws.size())))},
          {"landing_error_m", {{"mean", num(r.err_mean)}, {"std", num(r.err_std)}, {"min", num(r.err_min)},
                               {"max", num(r.err_max)}}},
          {"infeasible_reasons", reasons},
          {"reference_d45", {{"success_rate", num(ref.success)}, {"landing_error_mean_cm", num(ref.err_mean_cm)},
                             {"landing_error_max_cm", num(reference_max_cm(r.object))},
                             {"landing_error_std_cm", num(ref.err_std_cm)}}},
          {"wall_s", r.wall_s},
          {"per_throw", throws}};
}

std::string markdown(const std::vector<ConfigResult>& rs, const Table1Args& a) {
  std::ostringstream md;
  md << "# Table 1 in simulation\n\n"
     << "`throwkit bench table1 --throws " << a.throws << " --seed " << a.seed << (a.nominal ? " --nominal" : "");
  if (!a.perturb.empty()) {
    md << " --perturb ";
    for (std::size_t k = 0; k < a.perturb.size(); ++k) md << (k ? "," : "") << a.perturb[k];
  }
  std::string pert;
  if (perturbs(a, "delay")) pert += ", opening delay uniform in the object's window (pneumatic: the valve's)";
  if (perturbs(a, "box")) pert += ", box position sigma 1 cm";
  if (perturbs(a, "mass")) pert += ", mass +-10 %";
  if (perturbs(a, "drag")) pert += ", drag +-20 %";
  md << "`. Each throw: a seeded target (box " << "0.6-1.3 m from the arm base, 0.05-0.3 m below it, random "
     << "azimuth; pneumatic: the config's distance, 0.85 m beyond the arm's reach, at a random azimuth over the "
     << "full circle and a random height — the arm turns to face it), one plan, one simulated throw"
     << (a.nominal ? std::string(" without perturbations") : " with seeded perturbations (" + pert.substr(2) + ")")
     << ". Success = at rest inside the box. Infeasible targets are not thrown and are listed separately; "
     << "\"in box / all\" counts them as misses. Landing error: horizontal distance of the crossing of the "
     << "opening plane from the true box centre, over every simulated throw. D4.5 columns: the real-robot "
     << "Table 1 of the deliverable [D4.5 Table 1]; for the pneumatic filters D4.5 gives only a maximum error of "
     << "15 cm [D4.5 3.3], shown as \"max 15\".\n\n"
     << "| config | object | release | targets | infeasible | thrown | in box / thrown | in box / all | "
        "landing error mean ± std (cm) | range (cm) | D4.5 success | D4.5 error (cm) |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rs) {
    const Reference ref = reference_for(r.object);
    const int n = static_cast<int>(r.throws.size());
    md << "| " << r.stem << " | " << r.object << " | "
       << (r.pneumatic ? "pneumatic" : (r.robust ? "finger, gravity-following" : "finger")) << " | " << n << " | "
       << (r.infeasible + r.planner_errors) << " | " << r.simulated << " | " << r.successes << " ("
       << fmt(100 * rate(r.successes, r.simulated), 1) << " %) | " << fmt(100 * rate(r.successes, n), 1) << " % | "
       << fmt(100 * r.err_mean, 2) << " ± " << fmt(100 * r.err_std, 2) << " | " << fmt(100 * r.err_min, 2) << " – "
       << fmt(100 * r.err_max, 2) << " | " << (std::isfinite(ref.success) ? fmt(100 * ref.success, 0) + " %" : "—")
       << " | "
       << (std::isfinite(ref.err_mean_cm) ? fmt(ref.err_mean_cm, 2) + " ± " + fmt(ref.err_std_cm, 2)
                                          : std::isfinite(reference_max_cm(r.object))
                                                ? "max " + fmt(reference_max_cm(r.object), 0)
                                                : std::string("—"))
       << " |\n";
  }
  bool any_pneumatic = false;
  for (const auto& r : rs) any_pneumatic = any_pneumatic || r.pneumatic;
  if (any_pneumatic && !a.nominal && perturbs(a, "mass"))
    md << "\nPneumatic rows: the launch impulse is set by the pressure and the valve time, so the mass "
          "perturbation (+-10 %) changes the exit speed by -+10 % and the range by about -+20 %: it is the "
          "largest cost here (`--perturb mass` or `--perturb drag` etc. to see one alone, `--nominal` for none).\n";
  md << "\nUnstable simulations (thrown, not counted as landed): ";
  for (const auto& r : rs) md << r.stem << " " << r.unstable << "; ";
  md << "\n\n## Why targets were infeasible\n\n";
  for (const auto& r : rs) {
    md << "- **" << r.stem << "**: " << (r.infeasible + r.planner_errors) << " of " << r.throws.size();
    if (r.planner_errors) md << " (" << r.planner_errors << " planner errors)";
    for (const auto& [k, v] : r.infeasible_reasons) md << "; " << v << " × " << k;
    md << "\n";
  }
  md << "\n## Plots\n\n";
  for (const auto& r : rs)
    md << "- " << r.stem << ": [landing scatter](" << r.stem << "_scatter.svg), [success map](" << r.stem
       << "_map.svg) (wall time " << fmt(r.wall_s, 0) << " s)\n";
  return md.str();
}

// Landing points in the true box frame over the box outline; green in the box, red not, outside
// the view clamped to the border (drawn hollow).
std::string scatter_svg(const ConfigResult& r) {
  const int W = 520, H = 440, pad = 40;
  Eigen::Vector2d box{0.33, 0.23};
  for (const auto& t : r.throws)
    if (t.simulated) box = t.box_size;
  const double half_x = std::max(0.4, box.x()), half_y = half_x * (H - 2 * pad) / (W - 2 * pad);
  auto px = [&](double x) { return pad + (x + half_x) / (2 * half_x) * (W - 2 * pad); };
  auto py = [&](double y) { return H - pad - (y + half_y) / (2 * half_y) * (H - 2 * pad); };
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' "
    << "font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  s << "<text x='" << pad << "' y='20'>" << r.stem << ": landing points in the box frame (" << r.successes << "/"
    << r.simulated << " in box)</text>\n";
  s << "<rect x='" << pad << "' y='" << pad << "' width='" << W - 2 * pad << "' height='" << H - 2 * pad
    << "' fill='none' stroke='#ccc'/>\n";
  s << "<rect x='" << px(-box.x() / 2) << "' y='" << py(box.y() / 2) << "' width='" << px(box.x() / 2) - px(-box.x() / 2)
    << "' height='" << py(-box.y() / 2) - py(box.y() / 2) << "' fill='#eef' stroke='black' stroke-width='2'/>\n";
  s << "<line x1='" << px(0) << "' y1='" << pad << "' x2='" << px(0) << "' y2='" << H - pad
    << "' stroke='#ddd'/>\n<line x1='" << pad << "' y1='" << py(0) << "' x2='" << W - pad << "' y2='" << py(0)
    << "' stroke='#ddd'/>\n";
  for (const auto& t : r.throws) {
    if (!t.simulated || !t.sim_ok) continue;
    const double x = std::clamp(t.landing_box.x(), -half_x, half_x), y = std::clamp(t.landing_box.y(), -half_y, half_y);
    const bool clamped = x != t.landing_box.x() || y != t.landing_box.y();
    const char* col = t.in_box ? "#2a2" : "#d22";
    s << "<circle cx='" << px(x) << "' cy='" << py(y) << "' r='3' fill='" << (clamped ? "none" : col) << "' stroke='"
      << col << "'/>\n";
  }
  s << "<text x='" << pad << "' y='" << H - 12 << "'>x along the box length, y across (view +-" << std::setprecision(2)
    << half_x << " m; hollow = outside the view). Box " << box.x() << " x " << box.y() << " m.</text>\n</svg>\n";
  return s.str();
}

// Every target at (distance, height): green in the box, red missed, grey cross infeasible.
std::string map_svg(const ConfigResult& r) {
  const int W = 520, H = 360, pad = 50;
  double dlo = r.dist_lo, dhi = r.dist_hi;
  if (dhi - dlo < 1e-6) {
    dlo -= 0.1;
    dhi += 0.1;
  }
  auto px = [&](double d) { return pad + (d - dlo) / (dhi - dlo) * (W - 2 * pad); };
  auto py = [&](double h) { return H - pad - (h - r.h_lo) / (r.h_hi - r.h_lo) * (H - 2 * pad); };
  std::ostringstream s;
  s << std::fixed << std::setprecision(1);
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' font-family='sans-serif' "
    << "font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  s << "<text x='" << pad << "' y='20'>" << r.stem << ": success over distance x height (green in box, red miss, "
    << "grey x infeasible)</text>\n";
  s << "<rect x='" << pad << "' y='" << pad << "' width='" << W - 2 * pad << "' height='" << H - 2 * pad
    << "' fill='none' stroke='black'/>\n";
  for (int k = 0; k <= 4; ++k) {
    const double d = dlo + (dhi - dlo) * k / 4, h = r.h_lo + (r.h_hi - r.h_lo) * k / 4;
    s << std::setprecision(2) << "<text x='" << px(d) - 12 << "' y='" << H - pad + 16 << "'>" << d << "</text>\n"
      << "<text x='" << 8 << "' y='" << py(h) + 4 << "'>" << h << "</text>\n" << std::setprecision(1);
  }
  s << "<text x='" << W / 2 - 60 << "' y='" << H - 8 << "'>distance from base (m)</text>\n"
    << "<text x='10' y='" << pad - 8 << "'>height (m)</text>\n";
  for (const auto& t : r.throws) {
    const double x = px(t.distance), y = py(t.height);
    if (!t.feasible) {
      s << "<path d='M" << x - 3 << "," << y - 3 << " L" << x + 3 << "," << y + 3 << " M" << x - 3 << "," << y + 3
        << " L" << x + 3 << "," << y - 3 << "' stroke='#999'/>\n";
    } else {
      s << "<circle cx='" << x << "' cy='" << y << "' r='3' fill='" << (t.in_box ? "#2a2" : "#d22") << "'/>\n";
    }
  }
  s << "</svg>\n";
  return s.str();
}

CommandRegistration reg_table1(81, [](CLI::App& app) {
  auto* bench = get_or_add_subcommand(app, "bench", "Benchmarks");
  auto a = std::make_shared<Table1Args>();
  auto* cmd = bench->add_subcommand(
      "table1", "D4.5 Table 1 in the simulator: seeded targets, plan, one perturbed simulated throw each");
  cmd->add_option("--configs", a->configs, "Config YAMLs (one row each)")->capture_default_str();
  cmd->add_option("--throws", a->throws, "Seeded targets per config")->capture_default_str()->check(
      CLI::Range(1, 1000000));
  cmd->add_option("--seed", a->seed, "Seed of targets and perturbations")->capture_default_str();
  cmd->add_option("--out", a->out, "Results folder (table1.json, table1.md, SVG plots)")->capture_default_str();
  cmd->add_flag("--nominal", a->nominal, "No perturbations (every throw is the nominal one)");
  cmd->add_option("--perturb", a->perturb, "Only these perturbations (delay, box, mass, drag; default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"delay", "box", "mass", "drag"}));
  cmd->add_flag("--json", a->json, "Print the summary JSON (without per-throw records) and no progress bar");
  cmd->callback([a] {
    if (a->configs.empty()) throw Error("bench table1: --configs needs at least one config YAML");
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec) throw Error("bench table1: cannot create --out " + a->out + ": " + ec.message());
    std::vector<ConfigResult> rs;
    for (const auto& c : a->configs) rs.push_back(run_config(c, *a));
    nlohmann::json all = {{"command", "throwkit bench table1"},
                          {"throws_per_config", a->throws},
                          {"seed", a->seed},
                          {"perturbations", !a->nominal},
                          {"perturb", a->perturb.empty() ? std::vector<std::string>{"delay", "box", "mass", "drag"}
                                                         : a->perturb},
                          {"configs", nlohmann::json::array()}};
    nlohmann::json summary = all;
    for (const auto& r : rs) {
      nlohmann::json j = to_json(r);
      all["configs"].push_back(j);
      j.erase("per_throw");
      summary["configs"].push_back(j);
    }
    const fs::path out(a->out);
    write_file(out / "table1.json", all.dump(1) + "\n");
    const std::string md = markdown(rs, *a);
    write_file(out / "table1.md", md);
    for (const auto& r : rs) {
      write_file(out / (r.stem + "_scatter.svg"), scatter_svg(r));
      write_file(out / (r.stem + "_map.svg"), map_svg(r));
    }
    if (a->json)
      print_json(summary);
    else
      std::cout << md << "\nwritten to " << fs::absolute(out).string() << "\n";
  });
});

}  // namespace
}  // namespace throwkit::cli
