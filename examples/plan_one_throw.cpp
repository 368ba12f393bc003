// plan_one_throw: the common path of the throwkit C++ API in one program.
//
//   plan_one_throw [CONFIG.yaml [X Y Z]]
//
// 1. throwkit::load_config reads and validates the YAML. A relative path that does not exist
//    from the working directory is looked up in the installed share/throwkit folder, so the
//    default "configs/panda_ball.yaml" is the shipped Panda throwing a ball.
// 2. throwkit::make_setup loads what the config names: robot, object, plugins and the offline
//    data (backward reachable tube, velocity hedgehog), built once and cached in
//    $THROWKIT_CACHE_DIR (default ~/.cache/throwkit). This is the slow step (~1 s from the cache).
// 3. throwkit::Planner is constructed once per setup; each plan() is a few milliseconds.
// 4. The ThrowPlan carries the status, the release (time, joint state, object state, tolerated
//    window), the command for the end effector and the joint trajectory.
// 5. When a simulator plugin is installed (sim/mujoco), the plan is executed in it.
//
// Exit status: 0 planned (and, with a simulator, simulated), 2 no feasible throw, 1 error.
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <throwkit/config.hpp>
#include <throwkit/error.hpp>
#include <throwkit/planner.hpp>
#include <throwkit/registry.hpp>
#include <throwkit/setup.hpp>
#include <throwkit/status.hpp>
#include <throwkit_apps/sim_trials.hpp>  // experiments::simulator_for (library throwkit::experiments)

namespace {

void print_plan(const throwkit::ThrowPlan& plan) {
  const throwkit::ReleaseInfo& r = plan.release;
  std::cout << std::fixed << std::setprecision(3)
            << "release: t = " << r.time << " s, object at (" << r.position.transpose() << ") m, velocity ("
            << r.velocity.transpose() << ") m/s\n"
            << "window: every release in [" << r.window_begin << ", " << r.window_end
            << "] s lands in the box; the effector's delay needs [" << r.required_begin << ", "
            << r.required_end << "] s\n"
            << "command: " << plan.command.kind << " at t = " << plan.command.command_time
            << " s (expected delay " << plan.command.expected_delay << " s)";
  if (plan.command.kind == "pneumatic_push")
    std::cout << ", " << plan.command.pressure_bar << " bar for " << plan.command.valve_ms << " ms";
  std::cout << "\npredicted landing: (" << plan.predicted_landing.transpose() << ") m\n";

  // The trajectory is closed-form: sample it at any time (here 5 instants up to the end of the
  // braking tail). Joint positions in rad (a mobile base's x, y in m).
  const throwkit::Trajectory& traj = plan.trajectory;
  std::cout << "trajectory: " << traj.dofs() << " DoFs, throw state at " << traj.target_time()
            << " s, at rest at " << traj.duration() << " s\n";
  for (int i = 0; i <= 4; ++i) {
    const double t = traj.duration() * i / 4.0;
    const throwkit::JointState s = traj.state_at(t);
    std::cout << "  t = " << t << " s  q = [" << s.q.transpose() << "]\n";
  }
  std::cout << "cost: " << plan.candidates << " candidates, " << plan.trajectories
            << " trajectories, " << plan.timing.total << " ms\n";
}

}  // namespace

int main(int argc, char** argv) {
  try {
    const std::string config_file = argc > 1 ? argv[1] : "configs/panda_ball.yaml";
    const throwkit::Config config = throwkit::load_config(config_file);
    std::cout << "config: " << config.file << "\n";
    const std::shared_ptr<throwkit::Setup> setup = throwkit::make_setup(config, {.progress = false});
    const throwkit::Planner planner(setup, throwkit::load_planner_options(config));

    Eigen::Vector3d target = config.default_target.value_or(Eigen::Vector3d(0.9, 0.3, -0.2));
    if (argc > 4) target = Eigen::Vector3d(std::atof(argv[2]), std::atof(argv[3]), std::atof(argv[4]));
    // The robot starts at rest at the config's start_q (or the middle of its joint limits);
    // pass a second argument to make_query, or fill ThrowQuery::current, to start elsewhere.
    const throwkit::ThrowQuery query = planner.make_query(target);
    const throwkit::ThrowPlan plan = planner.plan(query);

    std::cout << "status: " << throwkit::to_string(plan.status) << "\n";
    if (!plan.feasible) {
      std::cout << "reason: " << plan.reason << "\n";
      return 2;
    }
    print_plan(plan);

    if (!setup->simulator && throwkit::PluginRegistry::instance().aliases("sim").empty()) {
      std::cout << "simulation: skipped (no simulator plugin installed)\n";
      return 0;
    }
    const auto sim = throwkit::experiments::simulator_for(*setup);
    const bool pneumatic = plan.command.kind == "pneumatic_push";
    if (pneumatic ? !sim->capabilities().pneumatic_release : !sim->capabilities().finger_release) {
      std::cout << "simulation: skipped (" << sim->alias() << " cannot execute a " << plan.command.kind << ")\n";
      return 0;
    }
    const throwkit::SimOutcome out = sim->simulate(plan);  // nominal: no perturbation
    if (!out.ok) {
      std::cout << "simulation: failed (" << out.reason << ")\n";
      return 1;
    }
    std::cout << "simulation (" << sim->alias() << "): " << (out.in_box ? "in the box" : "missed")
              << ", landing error " << 100 * out.landing_error << " cm\n";
    return 0;
  } catch (const throwkit::Error& e) {  // bad config, missing plugin, malformed query
    std::cerr << "plan_one_throw: " << e.what() << "\n";
    return 1;
  }
}
