// `throwkit plan`: box in, verified throw out. Exit 0 feasible, 2 infeasible (with the status
// name and the reason on stderr; the JSON's "status"), 1 malformed input.
#include <fstream>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/plan_json.hpp"
#include "throwkit/planner.hpp"

namespace throwkit::cli {
namespace {

struct PlanArgs {
  std::string config = "configs/panda_ball.yaml", target, state, out, csv, plot;
  bool json = false, exhaustive = false;
};

CommandRegistration reg_plan(40, [](CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand("plan", "Plan a verified throw into the target box");
  cmd->add_option("--config", a->config, "Config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->capture_default_str();
  cmd->add_option("--target", a->target, "Centre of the box opening x,y,z in the robot base frame (m); default: the config's target_box.default_target");
  cmd->add_option("--state", a->state, "Current joint positions q1,...,qn (rad); default: config start_q or the limits' midpoint");
  cmd->add_flag("--json", a->json, "Print the plan as JSON");
  cmd->add_option("--out", a->out, "Write the plan JSON to this file");
  cmd->add_option("--csv", a->csv, "Write the sampled joint trajectory as CSV");
  cmd->add_option("--plot", a->plot, "Write an SVG plot of the joint trajectory and the object's flight");
  cmd->add_flag("--exhaustive", a->exhaustive, "Compute every candidate's trajectory (slow; for comparison)");
  cmd->callback([a] {
    Config cfg = load_config(a->config);
    const Eigen::Vector3d target = target_or_default(a->target, cfg);
    const Eigen::VectorXd start = parse_state(a->state);
    auto setup = make_setup(cfg, SetupOptions{.progress = !a->json});
    PlannerOptions opt = load_planner_options(cfg);
    if (a->exhaustive) opt.exhaustive = true;
    Planner planner(setup, opt);
    ThrowQuery q = planner.make_query(target, start);
    ThrowPlan plan = planner.plan(q);
    nlohmann::json j = plan_json(plan, setup->robot);
    if (!a->out.empty()) {
      std::ofstream o(a->out + ".tmp");
      o << j.dump(1) << "\n";
      o.close();
      if (!o || std::rename((a->out + ".tmp").c_str(), a->out.c_str()) != 0) throw Error("cannot write " + a->out);
    }
    if (plan.feasible && !a->csv.empty()) write_trajectory_csv(plan, a->csv);
    if (plan.feasible && !a->plot.empty()) write_plan_svg(plan, setup->robot, *setup->flight, a->plot);
    if (a->json) {
      print_json(j);
    } else if (plan.feasible) {
      std::cout << "feasible throw to (" << target.transpose() << ")\n"
                << "  release at t = " << plan.release.time << " s, speed " << plan.release.velocity.norm()
                << " m/s, from (" << plan.release.position.transpose() << ")\n"
                << "  predicted landing (" << plan.predicted_landing.transpose() << ")\n"
                << "  " << plan.command.kind << " command at t = " << plan.command.command_time << " s\n"
                << "  trajectory " << plan.trajectory.duration() << " s including braking; " << plan.candidates
                << " candidates, " << plan.trajectories << " trajectories computed, "
                << plan.timing.total << " ms\n";
    }
    if (!plan.feasible) {
      std::cerr << "throwkit: infeasible (" << to_string(plan.status) << "): " << plan.reason << "\n";
      throw Exit{kExitInfeasible};
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
