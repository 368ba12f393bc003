// replan_moving_box: closed-loop replanning with one Planner while the target box moves.
//
//   replan_moving_box [CONFIG.yaml [CYCLES]]
//
// The box slides along a line at constant speed. Every control cycle (0.05 s) the robot has been
// executing the last plan for one more cycle; the program samples that plan's trajectory at the
// elapsed time (position, velocity and acceleration of every joint: the robot is moving) and
// plans again from that state to where the box is now. The Planner and its setup (offline data)
// are built once; each cycle is one plan() call, whose latency is printed.
// When the release is less than a cycle away the throw is committed and the loop ends.
//
// Exit status: 0 every cycle planned a verified throw, 2 some cycle found none, 1 error.
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <iostream>
#include <throwkit/config.hpp>
#include <throwkit/error.hpp>
#include <throwkit/planner.hpp>
#include <throwkit/setup.hpp>
#include <throwkit/status.hpp>

int main(int argc, char** argv) {
  try {
    const std::string config_file = argc > 1 ? argv[1] : "configs/panda_ball.yaml";
    const int cycles = argc > 2 ? std::atoi(argv[2]) : 8;
    const double cycle = 0.05;                         // s between replans
    const Eigen::Vector3d box_velocity(0.0, -0.2, 0);  // m/s, the box slides along -y

    const throwkit::Config config = throwkit::load_config(config_file);
    const auto setup = throwkit::make_setup(config, {.progress = false});
    const throwkit::Planner planner(setup, throwkit::load_planner_options(config));
    const Eigen::Vector3d box0 = config.default_target.value_or(Eigen::Vector3d(0.9, 0.3, -0.2));

    // Cycle 0 starts at rest (config start_q or the middle of the joint limits).
    throwkit::JointState state = planner.make_query(box0).current;
    int failures = 0;
    std::cout << std::fixed << std::setprecision(3);
    for (int k = 0; k < cycles; ++k) {
      const Eigen::Vector3d box = box0 + box_velocity * (k * cycle);
      throwkit::ThrowQuery query = planner.make_query(box, state.q);
      query.current = state;  // moving start: q, qd, qdd sampled on the previous plan

      const auto t0 = std::chrono::steady_clock::now();
      const throwkit::ThrowPlan plan = planner.plan(query);
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

      std::cout << "cycle " << k << ": box (" << box.transpose() << ") status "
                << throwkit::to_string(plan.status) << ", " << ms << " ms";
      if (!plan.feasible) {
        // Keep executing the previous plan: its next state is sampled below from that plan.
        std::cout << " (" << plan.reason << ")\n";
        ++failures;
        break;
      }
      std::cout << ", release in " << plan.release.time << " s, start speed "
                << state.qd.norm() << " rad/s\n";
      if (plan.release.time <= cycle) {
        std::cout << "release within the next cycle: throw committed\n";
        break;
      }
      // What the robot does during the next cycle: follow this plan for `cycle` seconds.
      state = plan.trajectory.state_at(cycle);
    }
    return failures ? 2 : 0;
  } catch (const throwkit::Error& e) {
    std::cerr << "replan_moving_box: " << e.what() << "\n";
    return 1;
  }
}
