// `throwkit fit-launch --log F.csv [--object NAME] [--target exit_speed|distance] [--degree 2]
//                     [--split 0.7,0.15] [--seed 1] [--json]`
//   Fits the learned launch model of the pneumatic tool (ridge regression on polynomial features,
//   throwkit_pneumatic/launch_model.hpp) per object of a throw log and reports train / validation /
//   test RMSE. With --network it also trains the neural-network launch model
//   (throwkit_apps/launch_network.hpp) on the same split, reports both models' test errors and
//   which is better, and checks the network's inverse (monotonicity, round trip).
// `throwkit make-throw-log --out F.csv [--tool T.yaml] [--objects a.yaml,b.yaml] [--rows 120]
//                         [--seed 7] [--speed-noise 0.05] [--distance-noise 0.03]`
//   Writes a SYNTHETIC throw log: the physics launch model plus Gaussian noise (seeded), the
//   distance flown with quadratic drag (RK4, 1 ms, independent of the flight plugins). With its
//   defaults it writes data/pneumatic/synthetic_throw_log.csv byte for byte.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <sstream>

#include "throwkit/install_paths.hpp"
#include "command.hpp"
#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_pneumatic/launch_model.hpp"
#include "throwkit_pneumatic/throw_log.hpp"
#include "throwkit_pneumatic/tool.hpp"
#include "throwkit_apps/launch_network.hpp"

namespace throwkit::cli {
namespace {
namespace fs = std::filesystem;

struct FitOptions {
  std::string log, object, target = "exit_speed", split = "0.7,0.15";
  int degree = 2;
  unsigned seed = 1;
  bool json = false;
  bool network = false;
  int folds = 5;
  std::string save_network;
};

// The network beside the ridge model of one object: same rows, same split (launch_network.hpp).
nlohmann::json network_json(const std::vector<ThrowLogRow>& rows, const FitOptions& o, const LearnedFitOptions& fo,
                            const FitReport& ridge) {
  std::vector<learning::LaunchSample> s;
  for (const auto& r : rows)
    if (fo.object.empty() || r.object == fo.object)
      s.push_back({r.pressure_bar, r.valve_ms, r.tool_height, r.tool_pitch_deg, o.target == "exit_speed" ? r.exit_speed : r.distance});
  learning::LaunchNetworkOptions no;
  no.train = fo.train;
  no.validation = fo.validation;
  no.seed = o.seed;
  no.folds = o.folds;
  const auto net = learning::LaunchNetwork::fit(s, no, o.log);
  const auto& r = net.report();
  if (!o.save_network.empty()) {
    net.save(o.save_network + "/launch_network_" + fo.object + ".yml");
    net.save_weights(o.save_network + "/launch_network_" + fo.object + ".weights.yaml", fo.object, o.target);
  }
  return {{"hidden", r.hidden},
          {"folds", o.folds},
          {"cv_rmse", r.cv_rmse},
          {"rmse", {{"train", r.rmse_train}, {"validation", r.rmse_validation}, {"test", r.rmse_test}}},
          {"max_abs_test", r.max_abs_test},
          {"inverse", {{"monotone", r.monotone}, {"pressure_range_bar", {r.pressure_min, r.pressure_max}},
                       {"output_range", {r.output_min, r.output_max}}, {"round_trip_max_error_bar", r.inverse_max_error_bar}}},
          {"better", r.rmse_test < ridge.rmse_test ? "network" : "ridge"}};
}

void run_fit(const FitOptions& o) {
  const auto rows = read_throw_log(o.log);
  std::vector<std::string> objects;
  if (!o.object.empty()) {
    objects.push_back(o.object);
  } else {
    for (const auto& r : rows)
      if (std::find(objects.begin(), objects.end(), r.object) == objects.end()) objects.push_back(r.object);
  }
  if (objects.empty()) throw Error(o.log + ": the log has no rows");
  const auto split = parse_list(o.split, "--split");
  if (split.size() != 2) throw Error("--split: expected two shares train,validation (e.g. 0.7,0.15)");
  nlohmann::json out = nlohmann::json::array();
  for (const auto& name : objects) {
    LearnedFitOptions fo;
    fo.object = name;
    fo.target = o.target;
    fo.degree = o.degree;
    fo.train = split[0];
    fo.validation = split[1];
    fo.seed = o.seed;
    const LearnedLaunchModel m = LearnedLaunchModel::fit(rows, fo, o.log);
    const FitReport& r = m.report();
    out.push_back({{"object", r.object},
                   {"target", r.target},
                   {"unit", r.target == "exit_speed" ? "m/s" : "m"},
                   {"rows", {{"train", r.n_train}, {"validation", r.n_validation}, {"test", r.n_test}}},
                   {"degree", r.degree},
                   {"features", r.features},
                   {"lambda", r.lambda},
                   {"rmse", {{"train", r.rmse_train}, {"validation", r.rmse_validation}, {"test", r.rmse_test}}},
                   {"max_abs_test", r.max_abs_test},
                   {"pressure_range_bar", {r.pressure_min, r.pressure_max}}});
    if (o.network) out.back()["network"] = network_json(rows, o, fo, r);
  }
  if (o.json) {
    print_json(rounded({{"schema_version", kOutputSchemaVersion}, {"log", o.log}, {"models", out}}));
    return;
  }
  std::cout << "learned launch model (ridge regression, polynomial degree " << o.degree << ") from " << o.log << "\n";
  for (const auto& j : out) {
    const std::string unit = j["unit"];
    std::cout << std::fixed << std::setprecision(4) << "  " << std::string(j["object"]) << " -> "
              << std::string(j["target"]) << ": rows train/val/test " << j["rows"]["train"] << "/"
              << j["rows"]["validation"] << "/" << j["rows"]["test"] << ", lambda " << std::defaultfloat
              << double(j["lambda"]) << std::fixed
              << "\n    RMSE train " << double(j["rmse"]["train"]) << " " << unit << ", validation "
              << double(j["rmse"]["validation"]) << " " << unit << ", test " << double(j["rmse"]["test"]) << " "
              << unit << " (max |error| on test " << double(j["max_abs_test"]) << " " << unit << ")\n";
    if (!j.contains("network")) continue;
    const auto& n = j["network"];
    std::cout << "    network (hidden " << n["hidden"] << ", " << n["folds"] << "-fold CV): RMSE train "
              << double(n["rmse"]["train"]) << ", validation " << double(n["rmse"]["validation"]) << ", test "
              << double(n["rmse"]["test"]) << " " << unit << "; inverse " << (n["inverse"]["monotone"] ? "monotone" : "NOT monotone")
              << "; better on test: " << std::string(n["better"]) << "\n";
  }
}

struct SynthOptions {
  std::string out, tool, objects;
  SyntheticLogOptions s;
};

std::string repo_file(const std::string& rel) { return find_data_file(rel); }

void run_synth(const SynthOptions& o) {
  const PneumaticTool tool = load_pneumatic_tool(o.tool.empty() ? repo_file("tools/unipi_pneumatic_tool.yaml") : o.tool);
  std::vector<ObjectModel> objects;
  if (o.objects.empty()) {
    objects.push_back(load_object_model(repo_file("objects/pollen_filter.yaml")));
    objects.push_back(load_object_model(repo_file("objects/dishwasher_filter.yaml")));
  } else {
    std::stringstream ss(o.objects);
    std::string f;
    while (std::getline(ss, f, ',')) objects.push_back(load_object_model(f));
  }
  const auto rows = synthesize_throw_log(tool, objects, o.s);
  std::ostringstream c1, c2, c3;
  c1 << "SYNTHETIC throw log (not measured): physics launch model of " << tool.name
     << " (exit speed = p * A * t * efficiency / m) plus Gaussian noise.";
  c2 << "Made by: throwkit make-throw-log --rows " << o.s.rows_per_object << " --seed " << o.s.seed
     << " --speed-noise " << o.s.speed_noise << " --distance-noise " << o.s.distance_noise
     << "; distance = quadratic-drag flight (RK4, 1 ms) from the cup height to the landing plane.";
  c3 << "Noise std: exit speed " << o.s.speed_noise << " m/s, distance " << o.s.distance_noise
     << " m. Pressures 2-5 bar as in D4.5 section 3.2.";
  write_throw_log(o.out, rows, {c1.str(), c2.str(), c3.str()});
  std::cout << "wrote " << rows.size() << " synthetic rows to " << o.out << "\n";
}

const CommandRegistration reg(60, [](CLI::App& app) {
  auto fo = std::make_shared<FitOptions>();
  auto* f = app.add_subcommand("fit-launch",
                               "Fit the pneumatic tool's learned launch model from a throw log; report "
                               "train/validation/test error");
  f->add_option("--log", fo->log, "Throw log CSV (object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,"
                                   "distance_m,exit_speed_mps)")
      ->required()
      ->check(CLI::ExistingFile);
  f->add_option("--object", fo->object, "Fit this object's rows only (default: one model per object)");
  f->add_option("--target", fo->target, "exit_speed (default; what the planner needs) or distance")
      ->check(CLI::IsMember({"exit_speed", "distance"}));
  f->add_option("--degree", fo->degree, "Polynomial degree 1..3 (default 2)")->check(CLI::Range(1, 3));
  f->add_option("--split", fo->split, "Train and validation shares (default 0.7,0.15; test: the rest)");
  f->add_option("--seed", fo->seed, "Seed of the shuffle before the split (default 1)");
  f->add_flag("--network", fo->network,
              "Also train the neural-network model (OpenCV ANN_MLP) on the same split; report both and the better");
  f->add_option("--folds", fo->folds, "k of the network's k-fold cross-validation (default 5)")->check(CLI::Range(2, 20));
  f->add_option("--save-network", fo->save_network, "Folder to save each object's network to (launch_network_<object>.yml, OpenCV) and its plain weights (launch_network_<object>.weights.yaml, for effector/pneumatic launch_model: network)")
      ->check(CLI::ExistingDirectory);
  f->add_flag("--json", fo->json, "Print JSON");
  f->callback([fo] { run_fit(*fo); });

  auto so = std::make_shared<SynthOptions>();
  auto* s = app.add_subcommand("make-throw-log",
                               "Write a SYNTHETIC pneumatic throw log (physics launch model + seeded noise)");
  s->add_option("--out", so->out, "Output CSV")->required();
  s->add_option("--tool", so->tool, "Tool YAML (default tools/unipi_pneumatic_tool.yaml)");
  s->add_option("--objects", so->objects,
                "Object YAMLs, comma-separated (default objects/pollen_filter.yaml,objects/dishwasher_filter.yaml)");
  s->add_option("--rows", so->s.rows_per_object, "Rows per object (default 120)")->check(CLI::Range(1, 1000000));
  s->add_option("--seed", so->s.seed, "Random seed (default 7)");
  s->add_option("--speed-noise", so->s.speed_noise, "Exit speed noise std (m/s, default 0.05)")
      ->check(finite_in(0.0, 100.0));
  s->add_option("--distance-noise", so->s.distance_noise, "Distance noise std (m, default 0.03)")
      ->check(finite_in(0.0, 100.0));
  s->callback([so] { run_synth(*so); });
});

}  // namespace
}  // namespace throwkit::cli
