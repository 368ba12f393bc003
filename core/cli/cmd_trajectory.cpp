// `throwkit trajectory --config C --from q1,... --to q1,... [--to-velocity qd1,...]
//                     [--generator ALIAS] [--no-braking] [--dt DT] [--json]`
// Plans a trajectory from rest at --from to (--to, --to-velocity, zero acceleration) with the
// config's trajectory generator (or --generator), and prints it sampled every dt: JSON keys
// duration (to the target state), dt, t, q, qd, qdd, limits {velocity, acceleration, jerk}.
// Exit 2 when the generator reports the request infeasible.
#include <cmath>

#include "command.hpp"
#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit::cli {
namespace {

struct TrajOptions {
  std::string config, from, to, to_velocity, generator;
  bool no_braking = false, json = false;
  double dt = 0.01;
};

nlohmann::json vec(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

void run(const TrajOptions& o) {
  SetupOptions so;
  so.build_brt = false;
  so.load_feasibility = false;
  auto setup = make_setup(load_config(o.config), so);
  std::shared_ptr<TrajectoryGenerator> gen = setup->trajectory;
  if (!o.generator.empty()) {
    gen = PluginRegistry::instance().create<TrajectoryGenerator>(o.generator);
    gen->configure(setup->ctx, YamlReader(YAML::Node(), o.config, "--generator"));
  }
  if (!gen) throw Error(o.config + ": no trajectory generator configured (plugins.trajectory) and no --generator");
  const KinematicLimits lim = kinematic_limits(setup->robot);
  const int n = lim.dofs();
  auto parse = [&](const std::string& text, const char* opt) {
    std::vector<double> v = parse_list(text, opt);
    if (static_cast<int>(v.size()) != n)
      throw Error(std::string(opt) + ": got " + std::to_string(v.size()) + " values, robot '" +
                  setup->robot.name + "' has " + std::to_string(n) + " DoFs" +
                  (setup->robot.base.present ? " (arm joints then base x, y)" : ""));
    return Eigen::Map<Eigen::VectorXd>(v.data(), n).eval();
  };
  if (!(o.dt > 0 && std::isfinite(o.dt))) throw Error("--dt must be > 0");
  TrajectoryRequest req;
  req.start = JointState::zeros(n);
  req.target = JointState::zeros(n);
  req.start.q = parse(o.from, "--from");
  req.target.q = parse(o.to, "--to");
  if (!o.to_velocity.empty()) req.target.qd = parse(o.to_velocity, "--to-velocity");
  req.braking = !o.no_braking;
  TrajectoryResult r = gen->generate(req, lim);
  if (!r.ok) {
    std::cerr << "throwkit: infeasible: " << r.reason << "\n";
    throw Exit{kExitInfeasible};
  }
  const Trajectory& tr = r.trajectory;
  nlohmann::json j;
  j["schema_version"] = kOutputSchemaVersion;
  j["generator"] = gen->alias();
  j["duration"] = tr.target_time();
  j["total_duration"] = tr.duration();
  j["dt"] = o.dt;
  j["compute_seconds"] = r.compute_seconds;
  nlohmann::json t = nlohmann::json::array(), q = t, qd = t, qdd = t;
  Eigen::VectorXd a(n), b(n), c(n);
  const int steps = static_cast<int>(std::ceil(tr.duration() / o.dt - 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const double tk = std::min(k * o.dt, tr.duration());
    tr.sample(tk, a, b, c);
    t.push_back(tk);
    q.push_back(vec(a));
    qd.push_back(vec(b));
    qdd.push_back(vec(c));
  }
  j["t"] = t;
  j["q"] = q;
  j["qd"] = qd;
  j["qdd"] = qdd;
  j["limits"] = {{"velocity", vec(lim.qd_max)}, {"acceleration", vec(lim.qdd_max)}, {"jerk", vec(lim.qddd_max)}};
  if (o.json) {
    print_json(rounded(j));
  } else {
    std::cout << "trajectory by " << gen->alias() << ": target reached at " << fmt_fixed(tr.target_time(), 3)
              << " s, at rest at " << fmt_fixed(tr.duration(), 3) << " s (" << steps + 1 << " samples every " << o.dt
              << " s; --json prints them)\n";
  }
}

const CommandRegistration reg(40, [](CLI::App& app) {
  auto o = std::make_shared<TrajOptions>();
  auto* c = app.add_subcommand("trajectory", "plan a jerk-limited (or --generator) trajectory and print it");
  c->add_option("--config", o->config, "config YAML; a path not found from the working directory is looked up in the installed <prefix>/share/throwkit (and its configs/)")->required();
  c->add_option("--from", o->from, "start joint positions (rad[, m]), at rest")->required();
  c->add_option("--to", o->to, "target joint positions")->required();
  c->add_option("--to-velocity", o->to_velocity, "target joint velocities (default 0)");
  c->add_option("--generator", o->generator, "trajectory plugin alias (default: the config's)");
  c->add_flag("--no-braking", o->no_braking, "no braking tail after the target");
  c->add_option("--dt", o->dt, "sampling step of the output (s)")->check(finite_in(1e-4, 10.0));
  c->add_flag("--json", o->json, "print the samples as JSON");
  c->callback([o]() { run(*o); });
});

}  // namespace
}  // namespace throwkit::cli
