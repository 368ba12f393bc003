// `throwkit simulate`: plan one throw, then execute it in the simulator (the config's
// plugins.simulator, else the first simulator plugin loaded) over seeded perturbed trials. Exit 0
// when the plan was simulated (whatever the success rate), 2 infeasible, 1 malformed input.
// --record FILE: the first trial again, recorded every --record-period s (the simulation record,
// schema/sim_record.schema.json), for `throwkit view PLAN --sim FILE` and for analysis.
#include <cmath>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/format.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/sim_trials.hpp"
#include "throwkit_apps/viewer.hpp"

namespace throwkit::cli {
namespace {

struct SimulateArgs {
  std::string config = "configs/panda_ball.yaml", target, state, record;
  double record_period = 0.01;
  int trials = 1;
  std::uint64_t seed = 1;
  bool json = false, nominal = false, details = false;
};

nlohmann::json vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

CommandRegistration reg_simulate(45, [](CLI::App& app) {
  auto a = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate", "Plan a throw and execute it in the simulator over seeded trials");
  cmd->add_option("--config", a->config, "Config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->capture_default_str();
  cmd->add_option("--target", a->target, "Centre of the box opening x,y,z in the robot base frame (m); default: the config's target_box.default_target")->check(non_empty());
  cmd->add_option("--state", a->state, "Current joint positions q1,...,qn (rad); default: config start_q or the limits' midpoint")->check(non_empty());
  cmd->add_option("--trials", a->trials, "Number of trials")->capture_default_str()->check(CLI::Range(1, 1000000));
  cmd->add_option("--seed", a->seed, "Seed of the perturbations")->capture_default_str();
  cmd->add_flag("--nominal", a->nominal, "No perturbations (every trial is the nominal one)");
  cmd->add_flag("--details", a->details, "With --json: every trial's perturbation and outcome");
  cmd->add_flag("--json", a->json, "Print the result as JSON");
  cmd->add_option("--record", a->record, "Write the first trial's simulated motion (arm, object, box) to this JSON file")
      ->check(non_empty());
  cmd->add_option("--record-period", a->record_period, "Sampling period of --record (s)")
      ->capture_default_str()->check(finite_in(0.001, 1.0));
  cmd->callback([a] {
    Config cfg = load_config(a->config);
    const Eigen::Vector3d target = target_or_default(a->target, cfg);
    const Eigen::VectorXd start = parse_state(a->state);
    auto setup = make_setup(cfg, SetupOptions{.progress = !a->json});
    const std::shared_ptr<const Simulator> sim = experiments::simulator_for(*setup);
    Planner planner(setup, load_planner_options(cfg));
    ThrowPlan plan = planner.plan(planner.make_query(target, start));
    if (!plan.feasible) {
      if (a->json)
        print_json({{"schema_version", kOutputSchemaVersion}, {"feasible", false}, {"status", to_string(plan.status)},
                    {"reason", plan.reason}});
      std::cerr << "throwkit: infeasible (" << to_string(plan.status) << "): " << plan.reason << "\n";
      throw Exit{kExitInfeasible};
    }
    experiments::PerturbationModel model = experiments::PerturbationModel::for_plan(
        plan, setup->object.release_delay_min, setup->object.release_delay_max);
    model.enabled = !a->nominal;
    experiments::TrialSummary s = experiments::run_trials(*sim, plan, model, a->trials, a->seed, !a->json);
    if (!a->record.empty()) {
      const SimPerturbation& p0 = s.results[0].perturbation;
      const SimOutcome rec = sim->simulate(plan, p0, SimRecordOptions{a->record_period});
      viewer::write_text_file(a->record, viewer::sim_record_json(*setup, plan, rec, p0, sim->alias()).dump() + "\n");
      if (!a->json) std::cout << "recorded trial 1 (" << rec.recording.t.size() << " samples) in " << a->record << "\n";
    }
    if (a->json) {
      nlohmann::json j = {{"schema_version", kOutputSchemaVersion},
                          {"feasible", true},
                          {"status", to_string(plan.status)},
                          {"trials", s.trials},
                          {"successes", s.successes},
                          {"success_rate", s.success_rate},
                          {"landing_errors", s.landing_errors},
                          {"landing_error_mean", s.landing_error_mean},
                          {"landing_error_std", s.landing_error_std},
                          {"unstable", s.failures_unstable},
                          {"seed", a->seed},
                          {"perturbations", !a->nominal},
                          {"simulator", sim->alias()},
                          {"target", vec(target)},
                          {"predicted_landing", vec(plan.predicted_landing)},
                          {"release_time", plan.release.time}};
      if (a->details) {
        nlohmann::json trials = nlohmann::json::array();
        for (const auto& r : s.results)
          trials.push_back({{"release_delay", r.perturbation.release_delay},
                            {"box_offset", vec(r.perturbation.box_offset)},
                            {"mass_scale", r.perturbation.mass_scale},
                            {"drag_scale", r.perturbation.drag_scale},
                            {"ok", r.outcome.ok},
                            {"in_box", r.outcome.in_box},
                            {"reason", r.outcome.reason},
                            {"landing", vec(r.outcome.landing)},
                            {"rest", vec(r.outcome.rest)},
                            {"landing_error", r.outcome.landing_error},
                            {"max_tracking_error", r.outcome.max_tracking_error}});
        j["details"] = trials;
      }
      print_json(rounded(j));
    } else {
      std::cout << "simulated " << s.trials << " trial(s) of the throw to (" << fmt_fixed(target, 3)
                << ") in " << sim->alias() << (a->nominal ? " without perturbations" : " with seeded perturbations")
                << " (seed " << a->seed << ")\n"
                << "  in the box: " << s.successes << " / " << s.trials << " (" << fmt_fixed(100.0 * s.success_rate, 1) << " %)\n"
                << "  landing error: mean " << fmt_fixed(100 * s.landing_error_mean, 2) << " cm, std "
                << fmt_fixed(100 * s.landing_error_std, 2) << " cm, range " << fmt_fixed(100 * s.landing_error_min, 2)
                << " .. " << fmt_fixed(100 * s.landing_error_max, 2) << " cm\n";
      if (s.failures_unstable) std::cout << "  unstable simulations: " << s.failures_unstable << "\n";
      if (s.trials == 1 && !s.results[0].outcome.reason.empty())
        std::cout << "  outcome: " << s.results[0].outcome.reason << "\n";
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
