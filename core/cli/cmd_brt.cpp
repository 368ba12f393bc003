// `throwkit build brt --config C [--json] [--no-progress]`: builds (or loads from the cache) the
// BRT of a config's flight model and object; prints states, bounds and build time.
// `throwkit brt export --config C --format csv [--output F]`: writes the BRT states, header
// r,z,rdot,zdot (plane convention of brt.hpp: target at the origin, release at r <= 0, z =
// release height above the box opening).
#include <chrono>
#include <fstream>
#include <iomanip>

#include "command.hpp"
#include "throwkit/brt.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/format.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/plugin.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit::cli {
namespace {

struct BrtOptions {
  std::string config, format = "csv", output;
  bool json = false, no_progress = false, rebuild = false;
};

struct Loaded {
  Config config;
  ObjectModel object;
  std::shared_ptr<FlightModel> flight;
  std::shared_ptr<const Brt> brt;
  double seconds = 0;
  bool from_cache = false;
};

Loaded load(const BrtOptions& o, bool progress) {
  Loaded l;
  l.config = load_config(o.config);
  l.object = load_object_model(l.config.object_file);
  PluginContext ctx;
  ctx.object = &l.object;
  ctx.env = &l.config.env;
  ctx.cache_dir = l.config.cache_dir;
  ctx.config_file = l.config.file;
  ctx.progress = progress;
  l.flight = make_plugin<FlightModel>(l.config.flight.alias, ctx,
                                      plugin_params(l.config.flight, l.config.file));
  const BrtParams p = load_brt_params(YamlReader(l.config.brt, l.config.file, "brt"), l.object,
                                      l.config.env);
  const auto t0 = std::chrono::steady_clock::now();
  l.brt = build_or_load_brt(*l.flight, p, o.rebuild ? std::string() : l.config.cache_dir, progress);
  l.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  l.from_cache = l.seconds < 0.5 * l.brt->build_seconds();
  return l;
}

void run_build(const BrtOptions& o) {
  Loaded l = load(o, !o.no_progress && !o.json);
  const Brt& b = *l.brt;
  const PlaneState lo = b.lower(), hi = b.upper();
  const LandingSet& ls = b.landing();
  if (o.json) {
    nlohmann::json j;
    j["schema_version"] = kOutputSchemaVersion;
    j["config"] = l.config.file;
    j["flight"] = l.flight->alias();
    j["object"] = l.object.name;
    j["states"] = b.size();
    j["landing_samples"] = ls.count();
    j["seconds"] = b.build_seconds();
    j["load_seconds"] = l.seconds;
    j["from_cache"] = l.from_cache;
    j["key"] = b.key();
    j["bounds"] = {{"r", {lo.r, hi.r}}, {"z", {lo.z, hi.z}}, {"rdot", {lo.rd, hi.rd}},
                   {"zdot", {lo.zd, hi.zd}}};
    j["landing"] = {{"half_opening", ls.half_opening}, {"entry_depth", ls.entry_depth},
                    {"speed_range", {ls.speed_min, ls.speed_max}},
                    {"max_descent_deg", ls.max_descent * 180 / 3.14159265358979323846}};
    print_json(rounded(j));
    return;
  }
  auto& os = std::cout;
  auto f3 = [](double v) { return fmt_fixed(v, 3); };
  os << "BRT for " << l.object.name << " with " << l.flight->alias() << " (" << l.config.file << ")\n";
  os << "  states:   " << b.size() << " from " << ls.count() << " landing samples, "
     << f3(b.params().horizon) << " s backwards\n";
  os << "  bounds:   r [" << f3(lo.r) << ", " << f3(hi.r) << "] m, z [" << f3(lo.z) << ", " << f3(hi.z)
     << "] m, rdot [" << f3(lo.rd) << ", " << f3(hi.rd) << "] m/s, zdot [" << f3(lo.zd) << ", " << f3(hi.zd)
     << "] m/s\n";
  os << "  landing:  |r_l| <= " << f3(ls.half_opening) << " m, speed [" << f3(ls.speed_min) << ", "
     << f3(ls.speed_max) << "] m/s, descent up to " << fmt_fixed(ls.max_descent * 180 / 3.14159265358979323846, 1)
     << " deg, entry depth " << f3(ls.entry_depth) << " m\n";
  os << "  build:    " << f3(b.build_seconds()) << " s" << (l.from_cache ? " (loaded from cache in " : " (total ")
     << f3(l.seconds) << " s)\n";
  os << "  cache key " << b.key() << "\n";
}

void run_export(const BrtOptions& o) {
  if (o.format != "csv")
    throw Error("--format " + o.format + ": only csv is supported (header r,z,rdot,zdot)");
  Loaded l = load(o, !o.no_progress);
  std::ofstream file;
  if (!o.output.empty()) {
    file.open(o.output);
    if (!file) throw Error("--output " + o.output + ": cannot write the file");
  }
  std::ostream& os = o.output.empty() ? std::cout : file;
  os << "r,z,rdot,zdot\n" << std::setprecision(17);
  for (const auto& s : l.brt->states()) os << s.r << ',' << s.z << ',' << s.rd << ',' << s.zd << '\n';
  if (!os) throw Error("writing the CSV failed");
}

const CommandRegistration reg(30, [](CLI::App& app) {
  auto opts = std::make_shared<BrtOptions>();
  CLI::App* build = get_or_add_subcommand(app, "build", "Build offline data (BRT, hedgehog)");
  CLI::App* b = build->add_subcommand("brt", "Build or load the Backward Reachable Tube of a config");
  b->add_option("--config", opts->config, "config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->required();
  b->add_flag("--json", opts->json, "print JSON (keys states, seconds, bounds, ...)");
  b->add_flag("--no-progress", opts->no_progress, "no progress bar");
  b->add_flag("--rebuild", opts->rebuild, "ignore the cache (build, do not read or write it)");
  b->callback([opts] { run_build(*opts); });

  CLI::App* brt = app.add_subcommand("brt", "Inspect the Backward Reachable Tube");
  brt->require_subcommand(1);
  CLI::App* e = brt->add_subcommand("export", "Write the BRT states (header r,z,rdot,zdot)");
  e->add_option("--config", opts->config, "config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->required();
  e->add_option("--format", opts->format, "output format (csv)");
  e->add_option("--output,-o", opts->output, "output file (default: stdout)");
  e->add_flag("--no-progress", opts->no_progress, "no progress bar");
  e->callback([opts] { run_export(*opts); });
});

}  // namespace
}  // namespace throwkit::cli
