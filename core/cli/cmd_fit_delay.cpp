// `throwkit fit-delay --landings L.csv [--object O.yaml] [--out O_FITTED.yaml] [--coverage 0.95] [--json]`
//   Estimates the finger-opening delay of each throw from gripper timestamps or from observed
//   landings (throwkit_apps/delay_fit.hpp) and the delay window that covers --coverage of them;
//   writes the object YAML with that release_delay, which the robust planner uses.
#include <memory>

#include "command.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/delay_fit.hpp"

namespace throwkit::cli {
namespace {

struct Options {
  std::string csv, object, out;
  bool json = false;
  learning::DelayFitOptions fit;
};

void run(Options& o) {
  if (!o.object.empty()) {
    const ObjectModel obj = load_object_model(o.object);
    o.fit.mass = obj.mass;
    o.fit.reference_area = obj.reference_area;
    o.fit.drag_coefficient = obj.drag_coefficient;
  }
  if (!o.out.empty() && o.object.empty()) throw throwkit::Error("fit-delay: --out needs --object (the YAML whose release_delay is replaced)");
  const auto r = learning::fit_delay(o.csv, o.fit);
  if (!o.out.empty()) learning::write_delay_object(o.object, o.out, r, o.csv);
  if (o.json) {
    nlohmann::json per = nlohmann::json::array();
    for (const auto& s : r.samples) per.push_back({{"throw", s.id}, {"delay", s.delay}, {"landing_residual", s.landing_residual}, {"sensitivity", s.sensitivity}});
    print_json(rounded({{"schema_version", kOutputSchemaVersion},
                        {"input", o.csv},
                        {"form", r.form},
                        {"throws", int(r.samples.size())},
                        {"delay", {{"mean", r.mean}, {"std", r.std}, {"median", r.median}, {"min", r.min}, {"max", r.max}}},
                        {"window", {{"coverage", r.coverage}, {"min", r.window_min}, {"max", r.window_max}, {"nominal", r.median}}},
                        {"per_throw", per},
                        {"out", o.out.empty() ? nlohmann::json() : nlohmann::json(o.out)}}));
    return;
  }
  std::cout << "release delay from " << o.csv << " (" << r.form << ", " << r.samples.size() << " throws)\n"
            << "  mean " << fmt_fixed(1000 * r.mean, 1) << " ms, std " << fmt_fixed(1000 * r.std, 1) << " ms, median "
            << fmt_fixed(1000 * r.median, 1) << " ms, range [" << fmt_fixed(1000 * r.min, 1) << ", " << fmt_fixed(1000 * r.max, 1)
            << "] ms\n  window (" << fmt_fixed(100 * r.coverage, 1) << " %): [" << fmt_fixed(1000 * r.window_min, 1) << ", "
            << fmt_fixed(1000 * r.window_max, 1) << "] ms\n";
  if (!o.out.empty()) std::cout << "  wrote " << o.out << "\n";
}

const CommandRegistration reg(62, [](CLI::App& app) {
  auto o = std::make_shared<Options>();
  auto* c = app.add_subcommand("fit-delay", "Estimate the release (finger-opening) delay window from timestamps or landings");
  c->add_option("--landings", o->csv,
                "CSV with a header, one row per throw, either gripper timestamps (throw,t_command,t_open; s) or observed "
                "landings (throw,px,py,pz,vx,vy,vz,land_x,land_y,land_z[,ax,ay,az]: the planned release state at the "
                "command time and the landing point; m, m/s, m/s^2, z up). Columns in any order, extra columns and '#' "
                "comments allowed")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--object", o->object, "Object YAML (its flight for the landings form; the YAML --out rewrites)")
      ->check(CLI::ExistingFile);
  c->add_option("--out", o->out, "Write the object YAML with the fitted release_delay here");
  c->add_option("--coverage", o->fit.coverage, "Share of the delays inside the window (default 0.95)")->check(finite_in(0.01, 0.999));
  c->add_option("--max-delay", o->fit.max_delay, "Largest delay searched, landings form (s, default 0.5)")->check(finite_in(0.001, 2.0));
  c->add_flag("--json", o->json, "Print JSON");
  c->callback([o] { run(*o); });
});

}  // namespace
}  // namespace throwkit::cli
