// `throwkit view PLAN.json [--sim SIM.json] [--config C] --out throw.html`: one self-contained
// HTML page with the plan (and the simulated run) in 3-D (throwkit_apps/viewer.hpp,
// docs/viewer.md). Exit 0 written, 1 malformed input (infeasible plan included: nothing to show).
#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/viewer.hpp"

namespace throwkit::cli {
namespace {

struct ViewArgs {
  std::string plan, sim, config, out, title;
  double step = 0.01;
};

CommandRegistration reg_view(46, [](CLI::App& app) {
  auto a = std::make_shared<ViewArgs>();
  auto* cmd = app.add_subcommand("view", "Write a self-contained 3-D HTML page of a plan (and a simulated run)");
  cmd->add_option("plan", a->plan, "Plan JSON (throwkit plan --out)")->required()->check(non_empty());
  cmd->add_option("--sim", a->sim, "Simulation record (throwkit simulate --record) shown beside the prediction")
      ->check(non_empty());
  cmd->add_option("--config", a->config,
                  "Config the plan was made with; default: the plan's (or the record's) \"config\" key")
      ->check(non_empty());
  cmd->add_option("--out", a->out, "HTML file to write")->required()->check(non_empty());
  cmd->add_option("--title", a->title, "Page title (default: throwkit: <config file>)");
  cmd->add_option("--step", a->step, "Animation sample step (s)")->capture_default_str()->check(finite_in(0.001, 0.1));
  cmd->callback([a] {
    const nlohmann::json plan = viewer::read_json_file(a->plan, "plan");
    nlohmann::json sim;
    if (!a->sim.empty()) sim = viewer::read_json_file(a->sim, "simulation record");
    std::string config = a->config;
    for (const nlohmann::json* j : {&plan, static_cast<const nlohmann::json*>(&sim)})
      if (config.empty() && j->is_object() && j->contains("config") && (*j)["config"].is_string())
        config = (*j)["config"].get<std::string>();
    if (config.empty())
      throw Error("throwkit view: " + a->plan + " does not name its config (no \"config\" key); pass --config "
                  "with the config the plan was made with (e.g. --config configs/panda_ball.yaml)");
    auto setup = make_setup(load_config(config),
                            SetupOptions{.build_brt = false, .load_feasibility = false, .progress = false});
    viewer::ViewOptions opt;
    opt.sample_step = a->step;
    opt.title = a->title;
    viewer::write_view(*setup, plan, a->sim.empty() ? nullptr : &sim, a->out, opt);
    std::cout << "wrote " << a->out << " (open it in a browser; it needs no network)\n";
  });
});

}  // namespace
}  // namespace throwkit::cli
