// `throwkit build hedgehog --config C [--samples N] [--json] [--no-progress] [--rebuild] [--no-cap]`:
// builds (or loads from the cache) the Velocity Hedgehog of a config's robot with the parameters
// of its proposing feasibility plugin entry (feasibility/hedgehog). JSON keys: samples, cells, filled, seconds (+ details).
// `throwkit hedgehog export --config C --format json|csv [--output F]`: one row per cell with
// z (m), phi and gamma (rad), v_max (m/s), q (rad, joint 1 at 0 = the sampled frame) and the size
// of the cell's Pareto set.
// `throwkit hedgehog plot --config C [--z 0.5] --output F.svg`: needles v_max u(phi, gamma) at one
// height, like D4.5 Figure 4.
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/format.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/matcher.hpp"

namespace throwkit::cli {
namespace {

using hedgehog::Hedgehog;
using hedgehog::HedgehogParams;

struct HhOptions {
  std::string config, format = "json", output;
  int samples = 0;
  double z = 0.5;
  bool json = false, no_progress = false, rebuild = false, no_cap = false;
};

struct HhLoaded {
  Config config;
  RobotModel robot;
  HedgehogParams params;
  std::shared_ptr<const Hedgehog> hh;
  double seconds = 0;
};

// The config's feasibility entry whose plugin proposes candidates (the velocity hedgehog's
// matcher: its parameters are the hedgehog's), by the plugin's declared capabilities; the last
// such entry, null when none.
const PluginSpec* proposing_spec(const Config& config) {
  const PluginSpec* spec = nullptr;
  for (const auto& s : config.feasibility)
    if (PluginRegistry::instance().create<FeasibilityChecker>(s.alias)->capabilities().proposes) spec = &s;
  return spec;
}

HhLoaded load(const HhOptions& o, bool progress) {
  HhLoaded l;
  l.config = load_config(o.config);
  l.robot = load_robot_model(l.config.robot_urdf, l.config.robot_limits, l.config.tool_link);
  const PluginSpec* spec = proposing_spec(l.config);
  if (spec) {
    YamlReader y = plugin_params(*spec, l.config.file);
    l.params = hedgehog::read_hedgehog_params(y);
    hedgehog::read_matcher_params(y);
    y.finish();
  }
  if (o.samples < 0) throw Error("--samples: must be >= 1, got " + std::to_string(o.samples));
  if (o.samples > 0) l.params.samples = o.samples;
  if (o.no_cap) l.params.cartesian_cap = false;
  l.params.validate(l.config.file + ": plugins.feasibility[feasibility/hedgehog].params");
  const auto t0 = std::chrono::steady_clock::now();
  l.hh = hedgehog::build_or_load_hedgehog(l.robot, l.params,
                                          o.rebuild ? std::string() : l.config.cache_dir, progress);
  l.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return l;
}

void run_build(const HhOptions& o) {
  HhLoaded l = load(o, !o.no_progress && !o.json);
  const auto& st = l.hh->stats();
  if (o.json) {
    nlohmann::json j;
    j["schema_version"] = kOutputSchemaVersion;
    j["samples"] = st.samples;
    j["cells"] = st.cells;
    j["filled"] = st.filled;
    j["seconds"] = st.from_cache ? l.seconds : st.seconds;
    j["build_seconds"] = st.seconds;
    j["from_cache"] = st.from_cache;
    j["in_range"] = st.in_range;
    j["singular"] = st.singular;
    j["cartesian_cap"] = l.params.cartesian_cap;
    j["cache_key"] = st.cache_key;
    print_json(rounded(j));
    return;
  }
  std::cout << "velocity hedgehog of " << l.robot.name << "\n"
            << "  samples:  " << st.samples << " (" << st.in_range << " inside a height bin, "
            << st.singular << " dropped as near-singular)\n"
            << "  cells:    " << st.cells << " (" << st.filled << " filled)\n"
            << "  build:    " << fmt_fixed(st.seconds, 2) << " s"
            << (st.from_cache ? " (loaded from cache in " + fmt_fixed(l.seconds, 3) + " s)" : "")
            << "\n";
}

std::ostream& open_out(const HhOptions& o, std::ofstream& f) {
  if (o.output.empty()) return std::cout;
  f.open(o.output);
  if (!f) throw Error("--output: cannot write '" + o.output + "'");
  return f;
}

void run_export(const HhOptions& o) {
  if (o.format != "json" && o.format != "csv")
    throw Error("--format: '" + o.format + "' is not supported (use json or csv)");
  HhLoaded l = load(o, !o.no_progress);
  const Hedgehog& h = *l.hh;
  const HedgehogParams& P = h.params();
  std::ofstream f;
  std::ostream& os = open_out(o, f);
  os << std::setprecision(17);
  if (o.format == "csv") {
    os << "z,phi,gamma,v_max,reach,pareto";
    for (int j = 0; j < h.dof(); ++j) os << ",q" << j + 1;
    os << "\n";
  }
  nlohmann::json cells = nlohmann::json::array();
  for (int iz = 0; iz < P.nz(); ++iz)
    for (int ip = 0; ip < P.nphi(); ++ip)
      for (int ig = 0; ig < P.ngamma(); ++ig) {
        auto c = h.cell(iz, ip, ig);
        double v = c.empty() ? 0.0 : c.front().speed;
        if (o.format == "csv") {
          os << P.z_at(iz) << "," << P.phi_at(ip) << "," << P.gamma_at(ig) << "," << v << ","
             << (c.empty() ? 0.0 : c.front().reach) << "," << c.size();
          for (int j = 0; j < h.dof(); ++j) os << "," << (c.empty() ? 0.0 : h.q(c.front())[j]);
          os << "\n";
        } else {
          nlohmann::json cj;
          cj["z"] = P.z_at(iz), cj["phi"] = P.phi_at(ip), cj["gamma"] = P.gamma_at(ig);
          cj["v_max"] = v;
          if (!c.empty()) {
            auto q = h.q(c.front());
            cj["q"] = std::vector<double>(q.data(), q.data() + q.size());
            nlohmann::json pareto = nlohmann::json::array();
            for (const auto& e : c) {
              auto qe = h.q(e);
              pareto.push_back({{"speed", e.speed}, {"reach", e.reach}, {"height", e.height},
                                {"q", std::vector<double>(qe.data(), qe.data() + qe.size())}});
            }
            cj["pareto"] = pareto;
          } else {
            cj["q"] = nullptr;
          }
          cells.push_back(cj);
        }
      }
  if (o.format == "json") {
    nlohmann::json j;
    j["schema_version"] = kOutputSchemaVersion;
    j["robot"] = l.robot.name;
    j["cartesian_cap"] = P.cartesian_cap;
    j["samples"] = P.samples;
    j["cells"] = cells;
    os << rounded(j).dump(1) << "\n";
  }
}

// D4.5 Figure 4: needles at one height, in the local frame (x: base -> release azimuth).
void run_plot(const HhOptions& o) {
  HhLoaded l = load(o, !o.no_progress);
  const Hedgehog& h = *l.hh;
  const HedgehogParams& P = h.params();
  int iz = static_cast<int>(std::lround((o.z - P.z_min) / P.z_step));
  if (iz < 0 || iz >= P.nz() || std::abs(P.z_at(iz) - o.z) > 1e-6)
    throw Error("--z: " + std::to_string(o.z) + " m is not a level of the hedgehog grid (" +
                std::to_string(P.z_min) + ":" + std::to_string(P.z_step) + ":" +
                std::to_string(P.z_max) + ")");
  if (o.output.empty()) throw Error("--output: give the SVG file to write");
  double vmax = 0;
  for (int ip = 0; ip < P.nphi(); ++ip)
    for (int ig = 0; ig < P.ngamma(); ++ig) vmax = std::max(vmax, h.v_max(h.cell_index(iz, ip, ig)));
  const double W = 780, H = 560, cx = 260, cy = 420, scale = vmax > 0 ? 300.0 / vmax : 1.0;
  const double az = 0.6, el = 0.35;  // view azimuth / elevation (rad)
  auto proj = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3d right(-std::sin(az), std::cos(az), 0);
    Eigen::Vector3d up(-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el));
    return Eigen::Vector2d(cx + scale * p.dot(right) * -1.0, cy - scale * p.dot(up));
  };
  std::ofstream f(o.output);
  if (!f) throw Error("--output: cannot write '" + o.output + "'");
  f << std::fixed << std::setprecision(2);
  f << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  f << "<text x='20' y='24' font-size='15'>Velocity hedgehog of " << l.robot.name << " at z = "
    << P.z_at(iz) << " m" << (P.cartesian_cap ? " (Cartesian cap)" : " (no Cartesian cap)")
    << "</text>\n<text x='20' y='42'>needles: v_max along (phi, gamma); x = base-to-release "
       "azimuth; longest "
    << std::setprecision(3) << vmax << " m/s</text>\n" << std::setprecision(2);
  const char* names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
    e[a] = vmax * 1.05;
    auto p0 = proj(Eigen::Vector3d::Zero()), p1 = proj(e);
    f << "<line x1='" << p0.x() << "' y1='" << p0.y() << "' x2='" << p1.x() << "' y2='" << p1.y()
      << "' stroke='#555' stroke-width='1' stroke-dasharray='4 3'/>\n<text x='" << p1.x() + 4
      << "' y='" << p1.y() << "'>" << names[a] << "</text>\n";
  }
  for (int ip = 0; ip < P.nphi(); ++ip)
    for (int ig = 0; ig < P.ngamma(); ++ig) {
      double v = h.v_max(h.cell_index(iz, ip, ig));
      if (v <= 0) continue;
      Eigen::Vector3d tip = v * hedgehog::cell_direction(0, P.phi_at(ip), P.gamma_at(ig));
      auto p0 = proj(Eigen::Vector3d::Zero()), p1 = proj(tip);
      f << "<line x1='" << p0.x() << "' y1='" << p0.y() << "' x2='" << p1.x() << "' y2='" << p1.y()
        << "' stroke='#d62728' stroke-width='1.2' stroke-opacity='0.8'/>\n<circle cx='" << p1.x()
        << "' cy='" << p1.y() << "' r='1.8' fill='#d62728'/>\n";
    }
  // Side panel: v_max over gamma for each phi (a table-like heat strip).
  const double x0 = 560, y0 = 80, cw = 14, ch = 14;
  f << "<text x='" << x0 << "' y='" << y0 - 10 << "'>v_max (phi rows, gamma columns)</text>\n";
  for (int ip = 0; ip < P.nphi(); ++ip) {
    for (int ig = 0; ig < P.ngamma(); ++ig) {
      double v = h.v_max(h.cell_index(iz, ip, ig));
      int shade = vmax > 0 ? static_cast<int>(255 * (1 - v / vmax)) : 255;
      f << "<rect x='" << x0 + ig * cw << "' y='" << y0 + ip * ch << "' width='" << cw
        << "' height='" << ch << "' fill='rgb(255," << shade << "," << shade << ")'/>\n";
    }
    f << "<text x='" << x0 - 34 << "' y='" << y0 + ip * ch + 11 << "' font-size='9'>"
      << std::setprecision(0) << P.phi_at(ip) * 180 / M_PI << "&#176;</text>\n" << std::setprecision(2);
  }
  f << "<text x='" << x0 << "' y='" << y0 + P.nphi() * ch + 14 << "' font-size='9'>gamma "
    << std::setprecision(0) << P.gamma_min * 180 / M_PI << "&#176; .. " << P.gamma_max * 180 / M_PI
    << "&#176;</text>\n</svg>\n";
  std::cout << "wrote " << o.output << "\n";
}

CommandRegistration reg(40, [](CLI::App& app) {
  auto opts = std::make_shared<HhOptions>();
  CLI::App* build = get_or_add_subcommand(app, "build", "Build offline data (BRT, hedgehog)");
  CLI::App* b = build->add_subcommand("hedgehog", "Build or load the Velocity Hedgehog of a config");
  b->add_option("--config", opts->config, "config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->required();
  b->add_option("--samples", opts->samples, "joint configurations to sample (default: config, 1e6)")->check(CLI::Range(1, 2000000000));
  b->add_flag("--json", opts->json, "print JSON: samples, cells, filled, seconds");
  b->add_flag("--no-progress", opts->no_progress, "no progress bar");
  b->add_flag("--rebuild", opts->rebuild, "ignore the cache (build, do not read or write it)");
  b->add_flag("--no-cap", opts->no_cap, "without the Cartesian speed cap");
  b->callback([opts] { run_build(*opts); });

  CLI::App* hh = app.add_subcommand("hedgehog", "Velocity Hedgehog tools");
  hh->require_subcommand(1);
  CLI::App* e = hh->add_subcommand("export", "Export the hedgehog cells (json or csv)");
  e->add_option("--config", opts->config, "config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->required();
  e->add_option("--format", opts->format, "json or csv");
  e->add_option("--output", opts->output, "file (default: stdout)");
  e->add_option("--samples", opts->samples, "joint configurations to sample (default: config)")->check(CLI::Range(1, 2000000000));
  e->add_flag("--no-progress", opts->no_progress, "no progress bar");
  e->add_flag("--no-cap", opts->no_cap, "without the Cartesian speed cap");
  e->callback([opts] { run_export(*opts); });
  CLI::App* p = hh->add_subcommand("plot", "SVG of the needles at one height (D4.5 Figure 4)");
  p->add_option("--config", opts->config, "config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->required();
  p->add_option("--z", opts->z, "height level (m), default 0.5");
  p->add_option("--output", opts->output, "SVG file")->required();
  p->add_option("--samples", opts->samples, "joint configurations to sample (default: config)")->check(CLI::Range(1, 2000000000));
  p->add_flag("--no-progress", opts->no_progress, "no progress bar");
  p->add_flag("--no-cap", opts->no_cap, "without the Cartesian speed cap");
  p->callback([opts] { run_plot(*opts); });
});

}  // namespace
}  // namespace throwkit::cli
