// `throwkit bench table1`: the experiment of DARKO D4.5 Table 1 in the simulator (the experiment
// itself: core/apps/experiments, table1.hpp). Writes <out>/table1.json, <out>/table1.md and the
// SVG plots; prints the markdown (or, with --json, the summary without per-throw records).
#include <filesystem>

#include "command.hpp"
#include "throwkit/error.hpp"
#include "throwkit_apps/table1.hpp"

namespace throwkit::cli {
namespace {

namespace fs = std::filesystem;
using namespace throwkit::experiments;

struct Table1Args {
  std::vector<std::string> configs = {"configs/panda_ball.yaml",          "configs/panda_box.yaml",
                                      "configs/panda_ball_robust.yaml",   "configs/panda_box_robust.yaml",
                                      "configs/panda_pneumatic_pollen.yaml",
                                      "configs/panda_pneumatic_dishwasher.yaml"};
  std::string out = "results/table1";
  bool json = false;
  Table1Options run;
};

CommandRegistration reg_table1(81, [](CLI::App& app) {
  auto* bench = get_or_add_subcommand(app, "bench", "Benchmarks");
  auto a = std::make_shared<Table1Args>();
  auto* cmd = bench->add_subcommand(
      "table1", "D4.5 Table 1 in the simulator: seeded targets, plan, one perturbed simulated throw each");
  cmd->add_option("--configs", a->configs, "Config YAMLs (one row each); a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->capture_default_str();
  cmd->add_option("--throws", a->run.throws, "Seeded targets per config")->capture_default_str()->check(
      CLI::Range(1, 1000000));
  cmd->add_option("--seed", a->run.seed, "Seed of targets and perturbations")->capture_default_str();
  cmd->add_option("--out", a->out, "Results folder (table1.json, table1.md, SVG plots)")->capture_default_str();
  cmd->add_flag("--nominal", a->run.nominal, "No perturbations (every throw is the nominal one)");
  cmd->add_option("--perturb", a->run.perturb, "Only these perturbations (delay, box, mass, drag; default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember({"delay", "box", "mass", "drag"}));
  cmd->add_flag("--json", a->json, "Print the summary JSON (without per-throw records) and no progress bar");
  cmd->callback([a] {
    if (a->configs.empty()) throw Error("bench table1: --configs needs at least one config YAML");
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec) throw Error("bench table1: cannot create --out " + a->out + ": " + ec.message());
    a->run.progress = !a->json;
    std::vector<Table1Row> rows;
    for (const auto& c : a->configs) rows.push_back(run_table1_config(c, a->run));
    std::string md;
    const nlohmann::json summary = write_table1(a->out, rows, a->run, &md);
    if (a->json)
      print_json(summary);
    else
      std::cout << md << "\nwritten to " << fs::absolute(a->out).string() << "\n";
  });
});

}  // namespace
}  // namespace throwkit::cli
