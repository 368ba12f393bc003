#pragma once
// CLI plumbing: each core/cli/cmd_*.cpp registers its subcommands with a static
// CommandRegistration, so commands are added without editing main.cpp.
#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include <Eigen/Core>

#include "throwkit/config.hpp"

namespace throwkit::cli {

/// Exit codes: 0 ok, 1 malformed input / error, 2 infeasible (a valid query with no solution).
inline constexpr int kExitOk = 0, kExitError = 1, kExitInfeasible = 2;

/// Thrown by a command's callback to end with a given exit code (message already printed).
struct Exit {
  int code;
};

struct CommandRegistration {
  CommandRegistration(int order, std::function<void(CLI::App&)> add);
};

/// Parses a comma-separated list of numbers ("0.1,0,-0.2"); throws throwkit::Error naming opt.
std::vector<double> parse_list(const std::string& text, const std::string& opt);

/// --target "x,y,z" if given, else the config's target_box.default_target; throws
/// throwkit::Error naming the option or the config file.
Eigen::Vector3d target_or_default(const std::string& text, const Config& config);
/// --state "q1,...,qn" as a vector (empty text: empty vector, i.e. the planner's default start).
Eigen::VectorXd parse_state(const std::string& text);

/// CLI11 check: a finite number in [lo, hi], the option and the range in the message (CLI::Range
/// and CLI::NonNegativeNumber let NaN through).
CLI::Validator finite_in(double lo, double hi);
/// CLI11 check: a step that is 0 (meaning "off") or in [lo, hi].
CLI::Validator zero_or_in(double lo, double hi);
/// CLI11 check: a non-empty value (an empty --target would otherwise read as "not given").
CLI::Validator non_empty();

inline void print_json(const nlohmann::json& j) { std::cout << j.dump(2) << "\n"; }

}  // namespace throwkit::cli

namespace throwkit::cli {
/// The subcommand `name` of `app`, created with `description` if it does not exist yet (for
/// parents shared by several cmd_*.cpp files, e.g. `build`).
inline CLI::App* get_or_add_subcommand(CLI::App& app, const std::string& name,
                                       const std::string& description) {
  for (auto* s : app.get_subcommands({}))
    if (s->get_name() == name) return s;
  auto* s = app.add_subcommand(name, description);
  s->require_subcommand(1);
  return s;
}
}  // namespace throwkit::cli
