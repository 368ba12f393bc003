// `throwkit plan`: box in, verified throw out. Exit 0 feasible, 2 infeasible (with the status
// name and the reason on stderr; the JSON's "status"), 1 malformed input.
// `throwkit plan --targets FILE`: a batch in one process (the setup is loaded once): one plan JSON
// line per target on stdout (or a JSON array in --out), a per-status summary on stderr; exit 0
// when every target is feasible, 2 when some are not, 1 for a malformed file.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/plan_json.hpp"
#include "throwkit/planner.hpp"

namespace throwkit::cli {
namespace {

struct PlanArgs {
  std::string config = "configs/panda_ball.yaml", target, targets, state, out, csv, plot;
  bool json = false, exhaustive = false;
};

/// `v` with `decimals` digits after the point; never "-0.000".
std::string fixed(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  if (std::round(v * scale) == 0) v = 0;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

std::string fixed3(const Eigen::Vector3d& v, int decimals) {
  return fixed(v.x(), decimals) + ", " + fixed(v.y(), decimals) + ", " + fixed(v.z(), decimals);
}

/// Writes text to `file` via file.tmp + rename.
void write_file(const std::string& file, const std::string& text) {
  std::ofstream o(file + ".tmp");
  o << text;
  o.close();
  if (!o || std::rename((file + ".tmp").c_str(), file.c_str()) != 0) throw Error("cannot write " + file);
}

/// Targets file: one target per line, x, y, z in m (arm base frame) separated by commas and/or
/// spaces; '#' starts a comment; blank lines are skipped. Errors name the file and line.
std::vector<Eigen::Vector3d> read_targets(const std::string& file) {
  // regular files only, bounded (a directory, FIFO or /dev/zero is an error naming the file)
  std::istringstream in(read_input_file(file, kMaxTableBytes, "targets"));
  std::vector<Eigen::Vector3d> out;
  std::string line;
  for (int ln = 1; std::getline(in, line); ++ln) {
    const std::string where = file + ":" + std::to_string(ln);
    if (line.size() > 4096) throw Error(where + ": line longer than 4096 characters; expected x, y, z");
    line = line.substr(0, line.find('#'));
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    std::vector<double> v;
    std::string item;
    while (s >> item) {
      try {
        size_t used = 0;
        v.push_back(std::stod(item, &used));
        if (used != item.size() || !std::isfinite(v.back())) throw std::invalid_argument(item);
      } catch (const std::exception&) {
        throw Error(where + ": '" + item + "' is not a finite number (expected x, y, z in m, e.g. 0.9, 0.3, -0.2)");
      }
    }
    if (v.empty()) continue;
    if (v.size() != 3)
      throw Error(where + ": expected 3 numbers x, y, z (m), got " + std::to_string(v.size()));
    out.emplace_back(v[0], v[1], v[2]);
  }
  if (out.empty()) throw Error(file + ": no targets (one x, y, z per line; # comments)");
  return out;
}

/// The batch: plans every target of the file with one planner.
void plan_batch(const PlanArgs& a, const Config& cfg) {
  if (!a.target.empty() || !a.csv.empty() || !a.plot.empty())
    throw Error("--targets: cannot be combined with --target, --csv or --plot (they describe one plan)");
  const std::vector<Eigen::Vector3d> targets = read_targets(a.targets);
  const Eigen::VectorXd start = parse_state(a.state);
  auto setup = make_setup(cfg, SetupOptions{.progress = true});
  PlannerOptions opt = load_planner_options(cfg);
  if (a.exhaustive) opt.exhaustive = true;
  Planner planner(setup, opt);
  std::map<std::string, int> counts;
  std::vector<double> ms;
  nlohmann::json all = nlohmann::json::array();
  for (const Eigen::Vector3d& t : targets) {
    ThrowPlan plan = planner.plan(planner.make_query(t, start));
    ++counts[std::string(to_string(plan.status))];
    ms.push_back(plan.timing.total);
    nlohmann::json j = plan_json(plan, *setup);
    if (a.out.empty()) std::cout << j.dump() << '\n' << std::flush;
    else all.push_back(std::move(j));
  }
  if (!a.out.empty()) write_file(a.out, all.dump(1) + "\n");
  std::sort(ms.begin(), ms.end());
  std::string summary;
  for (const auto& [status, c] : counts) summary += (summary.empty() ? "" : ", ") + status + " " + std::to_string(c);
  std::cerr << "throwkit plan: " << targets.size() << " targets from " << a.targets << ": " << summary
            << "; planning time median " << fixed(ms[ms.size() / 2], 3) << " ms, max " << fixed(ms.back(), 3)
            << " ms\n";
  if (counts["ok"] != static_cast<int>(targets.size())) throw Exit{kExitInfeasible};
}

void print_plan(const ThrowPlan& plan, const Eigen::Vector3d& target) {
  std::cout << "feasible throw to (" << fixed3(target, 3) << ") m\n"
            << "  release at t = " << fixed(plan.release.time, 3) << " s, speed "
            << fixed(plan.release.velocity.norm(), 3) << " m/s, from (" << fixed3(plan.release.position, 3)
            << ") m\n"
            << "  predicted landing (" << fixed3(plan.predicted_landing, 3) << ") m\n"
            << "  " << plan.command.kind << " command at t = " << fixed(plan.command.command_time, 3) << " s\n"
            << "  trajectory " << fixed(plan.trajectory.duration(), 3) << " s including braking; "
            << plan.candidates << " candidates, " << plan.trajectories << " trajectories computed, "
            << fixed(plan.timing.total, 3) << " ms\n";
}

CommandRegistration reg_plan(40, [](CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand("plan", "Plan a verified throw into the target box");
  cmd->add_option("--config", a->config, "Config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->capture_default_str();
  cmd->add_option("--target", a->target, "Centre of the box opening x,y,z in the robot base frame (m); default: the config's target_box.default_target")->check(non_empty());
  cmd->add_option("--targets", a->targets,
                  "Plan a batch: a file with one target x, y, z (m) per line ('#' comments); prints one plan JSON "
                  "line per target (or a JSON array to --out) and a summary on stderr; exit 0 all feasible, 2 some "
                  "infeasible");
  cmd->add_option("--state", a->state, "Current joint positions q1,...,qn (rad); default: config start_q or the limits' midpoint")->check(non_empty());
  cmd->add_flag("--json", a->json, "Print the plan as JSON");
  cmd->add_option("--out", a->out, "Write the plan JSON to this file");
  cmd->add_option("--csv", a->csv, "Write the sampled joint trajectory as CSV");
  cmd->add_option("--plot", a->plot, "Write an SVG plot of the joint trajectory and the object's flight");
  cmd->add_flag("--exhaustive", a->exhaustive, "Compute every candidate's trajectory (slow; for comparison)");
  cmd->callback([a] {
    Config cfg = load_config(a->config);
    if (!a->targets.empty()) return plan_batch(*a, cfg);
    const Eigen::Vector3d target = target_or_default(a->target, cfg);
    const Eigen::VectorXd start = parse_state(a->state);
    auto setup = make_setup(cfg, SetupOptions{.progress = !a->json});
    PlannerOptions opt = load_planner_options(cfg);
    if (a->exhaustive) opt.exhaustive = true;
    Planner planner(setup, opt);
    ThrowQuery q = planner.make_query(target, start);
    ThrowPlan plan = planner.plan(q);
    nlohmann::json j = plan_json(plan, *setup);
    if (!a->out.empty()) write_file(a->out, j.dump(1) + "\n");
    if (plan.feasible && !a->csv.empty()) write_trajectory_csv(plan, setup->robot, a->csv);
    if (plan.feasible && !a->plot.empty()) write_plan_svg(plan, setup->robot, *setup->flight, a->plot, &setup->config.env);
    if (a->json) {
      print_json(j);
    } else if (plan.feasible) {
      print_plan(plan, target);
    }
    if (!plan.feasible) {
      std::cerr << "throwkit: infeasible (" << to_string(plan.status) << "): " << plan.reason << "\n";
      throw Exit{kExitInfeasible};
    }
  });
});

}  // namespace
}  // namespace throwkit::cli
