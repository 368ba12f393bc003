// `throwkit fit-flight` on the checked-in SYNTHETIC MuJoCo tracks (data/learning/): the JSON
// names the fitted parameters, --out writes an object YAML the loader reads back with the
// printed C_d, and bad input ends with exit code 1 and a message naming line and column.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_pneumatic/network_launch_model.hpp"

namespace {
const std::string kCli = THROWKIT_CLI;
const std::string kSrc = THROWKIT_SOURCE_DIR;
const std::string kTracks = kSrc + "/data/learning/ball_tracks_synthetic.csv";  // true C_d 0.611
}  // namespace

TEST(FitFlightCli, JsonNamesParametersAndOutLoads) {
  const std::string out = (std::filesystem::temp_directory_path() / "throwkit_cli_ball_fitted.yaml").string();
  int code = 0;
  const std::string text = throwkit::test::run(
      kCli + " fit-flight --tracks " + kTracks + " --object " + kSrc + "/objects/ball.yaml --json --out " + out, code);
  ASSERT_EQ(code, 0) << text;
  const auto j = nlohmann::json::parse(text);
  const double cd = j.at("drag_coefficient");
  EXPECT_NEAR(cd, 0.611, 0.05 * 0.611) << text;
  EXPECT_GT(double(j.at("drag_coefficient_std")), 0.0);
  EXPECT_LT(double(j.at("drag_coefficient_std")), 0.05);
  EXPECT_NEAR(double(j.at("residual_rms")), 0.002, 0.0006);  // the generator's 2 mm noise
  EXPECT_GT(int(j.at("samples").at("rejected")), 0);         // it injects ~1 % gross errors
  EXPECT_TRUE(j.at("holdout_landing_error").at("before").is_number());
  EXPECT_TRUE(j.at("holdout_landing_error").at("after").is_number());
  EXPECT_EQ(j.at("wind").at("fitted"), false);
  const throwkit::ObjectModel o = throwkit::load_object_model(out);
  EXPECT_NEAR(o.drag_coefficient, cd, 1e-6);
  EXPECT_EQ(o.name, "ball");
  std::filesystem::remove(out);
}

TEST(FitFlightCli, BadCsvExitsWithLineAndColumn) {
  const auto bad = std::filesystem::temp_directory_path() / "throwkit_cli_bad_tracks.csv";
  std::ofstream(bad) << "throw,t,x,y,z\nA,0,0,0,1\nA,0.01,inf,0,1\n";
  int code = 0;
  const std::string text =
      throwkit::test::run(kCli + " fit-flight --tracks " + bad.string() + " --object " + kSrc + "/objects/ball.yaml", code);
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find(":3: column 'x' (column 3)"), std::string::npos) << text;
  std::filesystem::remove(bad);
}

// `throwkit fit-delay` on gripper timestamps: the JSON window holds the delays and --out writes
// an object whose release_delay is that window.
TEST(FitDelayCli, TimestampsJsonAndOut) {
  const auto csv = std::filesystem::temp_directory_path() / "throwkit_cli_delays.csv";
  std::ofstream(csv) << "throw,t_command,t_open\nA,1.0,1.05\nB,2.0,2.10\nC,3.0,3.08\nD,4.0,4.12\nE,5.0,5.07\n";
  const std::string out = (std::filesystem::temp_directory_path() / "throwkit_cli_ball_delay.yaml").string();
  int code = 0;
  const std::string text = throwkit::test::run(kCli + " fit-delay --landings " + csv.string() + " --object " + kSrc +
                                                   "/objects/ball.yaml --coverage 0.5 --json --out " + out,
                                               code);
  ASSERT_EQ(code, 0) << text;
  const auto j = nlohmann::json::parse(text);
  EXPECT_EQ(j.at("form"), "timestamps");
  EXPECT_NEAR(double(j.at("delay").at("median")), 0.08, 1e-9);
  EXPECT_NEAR(double(j.at("window").at("min")), 0.07, 1e-9);  // quantile 0.25 of 50,70,80,100,120 ms
  EXPECT_NEAR(double(j.at("window").at("max")), 0.10, 1e-9);  // quantile 0.75
  const throwkit::ObjectModel o = throwkit::load_object_model(out);
  EXPECT_NEAR(o.release_delay_min, 0.07, 1e-9);
  EXPECT_NEAR(o.release_delay_max, 0.10, 1e-9);
  std::filesystem::remove(out);
  std::filesystem::remove(csv);
}

// effector/pneumatic with `launch_model: network` (the weights fit-launch --save-network exports,
// data/learning/launch_networks/): a config selecting it plans the pollen filter, and the planned
// pressure gives the planned exit speed through the network (evaluated here from the weights
// file, the tool height being the cup's above the target plane); a network of another object or
// a missing file is an error naming the key and file.
namespace {
std::string network_config(const std::string& base, const std::string& network_line, const std::string& name) {
  std::string text = throwkit::test::slurp(kSrc + "/configs/" + base);
  const auto k = text.find("launch_model: physics");
  if (k == std::string::npos) return "";
  text.replace(k, text.find('\n', k) - k, "launch_model: network\n      " + network_line);
  for (size_t p = 0; (p = text.find("../", p)) != std::string::npos;) text.replace(p, 3, kSrc + "/");
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}
}  // namespace

TEST(FitLaunchCli, ConfigSelectsTheLaunchNetwork) {
  const std::string weights = kSrc + "/data/learning/launch_networks/launch_network_pollen_filter.weights.yaml";
  const std::string cfg = network_config("panda_pneumatic_pollen.yaml", "network: " + weights, "throwkit_net_pollen.yaml");
  ASSERT_FALSE(cfg.empty()) << "configs/panda_pneumatic_pollen.yaml has no 'launch_model: physics' line";
  const std::string out = (std::filesystem::temp_directory_path() / "throwkit_net_pollen_plan.json").string();
  int code = 0;
  std::string text = throwkit::test::run(kCli + " plan --config " + cfg + " --json --out " + out, code);
  ASSERT_EQ(code, 0) << text;
  const auto j = nlohmann::json::parse(throwkit::test::slurp(out));
  ASSERT_TRUE(j.at("feasible").get<bool>()) << j.at("reason");
  const auto& pn = j.at("pneumatic");
  const auto& v = j.at("release").at("velocity");
  const double vx = v[0], vy = v[1], vz = v[2];
  const double speed = std::sqrt(vx * vx + vy * vy + vz * vz);
  const double pitch_deg = std::atan2(vz, std::hypot(vx, vy)) * 180 / M_PI;
  const double height = double(pn.at("tool_pose")[2]) - double(j.at("target")[2]);
  const throwkit::NetworkLaunchModel net = throwkit::NetworkLaunchModel::load(weights);
  // the JSON rounds the pressure to 1e-4 bar (the network's slope is about 1 m/s per bar)
  EXPECT_NEAR(net.predict(pn.at("pressure_bar"), pn.at("valve_ms"), height, pitch_deg), speed, 1e-3);
  // the physics model plans another pressure for the same config
  text = throwkit::test::run(kCli + " plan --config " + kSrc + "/configs/panda_pneumatic_pollen.yaml --json --out " + out, code);
  ASSERT_EQ(code, 0) << text;
  EXPECT_GT(std::abs(double(nlohmann::json::parse(throwkit::test::slurp(out)).at("pneumatic").at("pressure_bar")) -
                     double(pn.at("pressure_bar"))),
            0.05);
  std::filesystem::remove(out);
  std::filesystem::remove(cfg);

  // the pollen network in the dishwasher filter's config
  const std::string wrong = network_config("panda_pneumatic_dishwasher.yaml", "network: " + weights, "throwkit_net_dish.yaml");
  text = throwkit::test::run(kCli + " plan --config " + wrong + " --json", code);
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("trained for 'pollen_filter'"), std::string::npos) << text;
  EXPECT_NE(text.find("launch_network_dishwasher_filter.weights.yaml"), std::string::npos) << text;
  std::filesystem::remove(wrong);
  // a missing file; and no network key at all
  const std::string missing = network_config("panda_pneumatic_pollen.yaml", "network: " + kSrc + "/no_such.weights.yaml",
                                             "throwkit_net_missing.yaml");
  text = throwkit::test::run(kCli + " plan --config " + missing + " --json", code);
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("params.network: file not found"), std::string::npos) << text;
  EXPECT_NE(text.find("no_such.weights.yaml"), std::string::npos) << text;
  std::filesystem::remove(missing);
  const std::string nokey = network_config("panda_pneumatic_pollen.yaml", "", "throwkit_net_nokey.yaml");
  text = throwkit::test::run(kCli + " plan --config " + nokey + " --json", code);
  EXPECT_EQ(code, 1) << text;
  EXPECT_NE(text.find("launch_model: network needs the weights file"), std::string::npos) << text;
  std::filesystem::remove(nokey);
}
