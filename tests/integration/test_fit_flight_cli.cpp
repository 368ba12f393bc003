// `throwkit fit-flight` on the checked-in SYNTHETIC MuJoCo tracks (data/learning/): the JSON
// names the fitted parameters, --out writes an object YAML the loader reads back with the
// printed C_d, and bad input ends with exit code 1 and a message naming line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "cli_util.hpp"
#include "throwkit/object_model.hpp"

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
