// `throwkit bench perturbations`: what each perturbation of the Table 1 experiment costs (the
// experiment itself: core/apps/experiments, perturbations.hpp). Writes perturbations.json,
// perturbations.md and one SVG per config; prints the markdown (or, with --json, the JSON
// without the per-throw landing errors).
#include <filesystem>

#include "command.hpp"
#include "throwkit/error.hpp"
#include "throwkit_apps/perturbations.hpp"

namespace throwkit::cli {
namespace {

namespace fs = std::filesystem;
using namespace throwkit::experiments;

struct AblationArgs {
  std::vector<std::string> configs = {"configs/panda_ball.yaml", "configs/panda_ball_robust.yaml"};
  std::string out = "results/perturbations";
  bool json = false;
  PerturbationsOptions run;
};

CommandRegistration reg_perturbations(82, [](CLI::App& app) {
  auto* bench = get_or_add_subcommand(app, "bench", "Benchmarks");
  auto a = std::make_shared<AblationArgs>();
  auto* cmd = bench->add_subcommand(
      "perturbations", "Cost of each Table 1 perturbation alone (same targets and draws as bench table1)");
  cmd->add_option("--configs", a->configs, "Finger-release config YAMLs; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->capture_default_str();
  cmd->add_option("--targets", a->run.targets, "Seeded targets per config")->capture_default_str()->check(
      CLI::Range(1, 100000));
  cmd->add_option("--seed", a->run.seed, "Seed (the same as bench table1's gives the same targets)")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Results folder")->capture_default_str();
  cmd->add_flag("--json", a->json, "Print the JSON summary, no progress bar");
  cmd->callback([a] {
    if (a->configs.empty()) throw Error("bench perturbations: --configs needs at least one config YAML");
    std::error_code ec;
    fs::create_directories(a->out, ec);
    if (ec) throw Error("bench perturbations: cannot create --out " + a->out + ": " + ec.message());
    a->run.progress = !a->json;
    std::vector<PerturbationsResult> results;
    for (const auto& file : a->configs) results.push_back(run_perturbations_config(file, a->run));
    std::string md;
    nlohmann::json j = write_perturbations(a->out, results, a->run, &md);
    if (a->json) {
      for (auto& c : j["configs"])
        for (auto& r : c["rows"]) r.erase("landing_errors");
      print_json(j);
    } else {
      std::cout << md;
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
