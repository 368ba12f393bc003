// `throwkit serve`: keeps a config's setup loaded and answers newline-delimited JSON requests on
// stdin with one JSON line each on stdout (throwkit::Service; protocol in docs/server.md). Progress
// and diagnostics go to stderr only. Exit 0 at end of input or after a shutdown request, 1 when the
// config cannot be loaded.
#include <iostream>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/service.hpp"
#include "throwkit/setup.hpp"
#include "throwkit_apps/sim_trials.hpp"

namespace throwkit::cli {
namespace {

struct ServeArgs {
  std::string config = "configs/panda_ball.yaml";
  int max_plans = 64;
  std::size_t max_line_bytes = 1 << 20;
};

/// Blank lines are not requests (they get no response).
bool blank(const std::string& s) { return s.find_first_not_of(" \t\r") == std::string::npos; }

CommandRegistration reg_serve(41, [](CLI::App& app) {
  auto a = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand(
      "serve", "Keep the setup loaded and answer JSON requests, one per line on stdin, one JSON line each on stdout "
               "(ops: plan, replan, simulate, info, shutdown; see docs/server.md)");
  cmd->add_option("--config", a->config, "Config YAML")->capture_default_str();
  cmd->add_option("--max-plans", a->max_plans, "Plans remembered for replan/simulate (the oldest is dropped)")
      ->capture_default_str()
      ->check(CLI::Range(1, 100000));
  cmd->add_option("--max-line-bytes", a->max_line_bytes, "Longest request line accepted (bytes)")
      ->capture_default_str()
      ->check(CLI::Range(std::size_t{64}, std::size_t{1} << 30));
  cmd->callback([a] {
    std::ios::sync_with_stdio(false);
    Config cfg = load_config(a->config);
    std::cerr << "throwkit serve: loading " << cfg.file << "\n";
    auto setup = make_setup(cfg, SetupOptions{.progress = true});
    ServiceOptions so;
    so.max_plans = a->max_plans;
    so.max_line_bytes = a->max_line_bytes;
    try {
      so.simulator = experiments::simulator_for(*setup);
    } catch (const std::exception& e) {
      so.no_simulator_reason = e.what();
    }
    Service service(setup, load_planner_options(cfg), so);
    std::cerr << "throwkit serve: ready (" << setup->robot.name << ", " << setup->robot.total_dof()
              << " DoFs); one JSON request per line on stdin, e.g. {\"op\": \"plan\", \"id\": 1, \"target\": [0.9, 0.3, -0.2]}"
              << std::endl;
    std::string line;
    while (read_line_bounded(std::cin, line, so.max_line_bytes)) {
      if (blank(line)) continue;
      std::cout << response_line(service.handle_line(line)) << '\n' << std::flush;
      if (service.shutdown_requested()) break;
    }
    std::cerr << "throwkit serve: " << (service.shutdown_requested() ? "shutdown" : "end of input") << "\n";
  });
});

}  // namespace
}  // namespace throwkit::cli
