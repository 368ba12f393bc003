// The launch network (throwkit_apps/launch_network.hpp) on the SYNTHETIC pneumatic throw log
// (data/pneumatic/): checked against the noise-free physics model the log was made from, on the
// ridge model's own test rows, and its inverse by round trip.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "throwkit/error.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/launch_network.hpp"
#include "throwkit_pneumatic/launch_model.hpp"
#include "throwkit_pneumatic/network_launch_model.hpp"
#include "throwkit_pneumatic/throw_log.hpp"
#include "throwkit_pneumatic/tool.hpp"

using namespace throwkit;
using namespace throwkit::learning;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

std::vector<LaunchSample> samples_of(const std::vector<ThrowLogRow>& rows, const std::string& object) {
  std::vector<LaunchSample> s;
  for (const auto& r : rows)
    if (r.object == object) s.push_back({r.pressure_bar, r.valve_ms, r.tool_height, r.tool_pitch_deg, r.exit_speed});
  return s;
}
}  // namespace

TEST(LaunchNetwork, MatchesPhysicsOnTheRidgeTestRows) {
  const auto rows = read_throw_log(kSrc + "/data/pneumatic/synthetic_throw_log.csv");
  const PhysicsLaunchModel physics(load_pneumatic_tool(kSrc + "/tools/unipi_pneumatic_tool.yaml"));
  for (const std::string obj : {"pollen_filter", "dishwasher_filter"}) {
    const double mass = load_object_model(kSrc + "/objects/" + obj + ".yaml").mass;
    const auto s = samples_of(rows, obj);
    const LaunchNetwork net = LaunchNetwork::fit(s, LaunchNetworkOptions{}, "log");
    LearnedFitOptions ro;
    ro.object = obj;
    const LearnedLaunchModel ridge = LearnedLaunchModel::fit(rows, ro, "log");
    const auto& r = net.report();
    ASSERT_EQ(r.n_test, ridge.report().n_test);
    // same test rows: the ridge model's predictions on them give its reported test RMSE
    double e2_ridge = 0, e2_phys = 0, e2_mean = 0, mean = 0;
    for (int i : r.test_rows) mean += s[i].target / r.n_test;
    for (int i : r.test_rows) {
      const auto& x = s[i];
      const double er = ridge.predict(x.pressure_bar, x.valve_ms, x.tool_height, x.tool_pitch_deg, mass) - x.target;
      const double truth = physics.exit_speed(x.pressure_bar, {x.valve_ms / 1000, x.tool_height, x.tool_pitch_deg * M_PI / 180, mass});
      const double ep = net.predict(x.pressure_bar, x.valve_ms, x.tool_height, x.tool_pitch_deg) - truth;
      e2_ridge += er * er / r.n_test;
      e2_phys += ep * ep / r.n_test;
      e2_mean += (x.target - mean) * (x.target - mean) / r.n_test;
    }
    EXPECT_NEAR(std::sqrt(e2_ridge), ridge.report().rmse_test, 1e-9) << obj << ": not the ridge model's test rows";
    // the network tracks the noise-free physics (log noise 0.05 m/s) far better than a constant
    EXPECT_LT(std::sqrt(e2_phys), 0.1) << obj;
    EXPECT_LT(std::sqrt(e2_phys), 0.1 * std::sqrt(e2_mean)) << obj;
    EXPECT_EQ(r.cv_rmse.size(), LaunchNetworkOptions{}.hidden.size());
  }
}

TEST(LaunchNetwork, SeededTrainingRepeats) {
  const auto s = samples_of(read_throw_log(kSrc + "/data/pneumatic/synthetic_throw_log.csv"), "pollen_filter");
  const auto a = LaunchNetwork::fit(s, LaunchNetworkOptions{}, "log");
  const auto b = LaunchNetwork::fit(s, LaunchNetworkOptions{}, "log");
  EXPECT_EQ(a.report().rmse_test, b.report().rmse_test);
  EXPECT_EQ(a.report().hidden, b.report().hidden);
}

TEST(LaunchNetwork, InverseRoundTripsAndRefusesOutOfRange) {
  const auto s = samples_of(read_throw_log(kSrc + "/data/pneumatic/synthetic_throw_log.csv"), "pollen_filter");
  const auto net = LaunchNetwork::fit(s, LaunchNetworkOptions{}, "log");
  const auto& r = net.report();
  ASSERT_TRUE(r.monotone) << "exit speed must increase with pressure over " << r.pressure_min << ".." << r.pressure_max << " bar";
  EXPECT_LT(r.inverse_max_error_bar, 1e-3);
  const LaunchSample& x = s.front();
  const double p_mid = 0.5 * (r.pressure_min + r.pressure_max);
  const double v = net.predict(p_mid, x.valve_ms, x.tool_height, x.tool_pitch_deg);
  const double p = net.pressure_for(v, x.valve_ms, x.tool_height, x.tool_pitch_deg);
  ASSERT_TRUE(std::isfinite(p)) << "speed " << v << " at " << p_mid << " bar not inverted";
  EXPECT_NEAR(p, p_mid, 1e-3);
  EXPECT_TRUE(std::isnan(net.pressure_for(r.output_max * 10, x.valve_ms, x.tool_height, x.tool_pitch_deg)));
  EXPECT_TRUE(std::isnan(net.pressure_for(-1.0, x.valve_ms, x.tool_height, x.tool_pitch_deg)));
}

TEST(LaunchNetwork, TooFewRowsIsAnError) {
  std::vector<LaunchSample> s(9, LaunchSample{3, 60, 0.5, 20, 4});
  EXPECT_THROW(LaunchNetwork::fit(s, LaunchNetworkOptions{}, "log"), Error);
}

// The plain weights export (save_weights) evaluated by the pneumatic plugin in Eigen
// (NetworkLaunchModel) equals OpenCV's own predict, in double, on the test rows to 1e-9; the
// OpenCV model is re-loaded from the file save() wrote, so the check is independent of this
// process's network object.
TEST(LaunchNetwork, PlainWeightsEqualOpenCvPredictOnTheTestRows) {
  const auto rows = read_throw_log(kSrc + "/data/pneumatic/synthetic_throw_log.csv");
  const auto dir = std::filesystem::temp_directory_path() / "throwkit_launch_network_export";
  std::filesystem::create_directories(dir);
  for (const std::string obj : {"pollen_filter", "dishwasher_filter"}) {
    const auto s = samples_of(rows, obj);
    const LaunchNetwork net = LaunchNetwork::fit(s, LaunchNetworkOptions{}, "log");
    const std::string yml = (dir / (obj + ".yml")).string(), plain = (dir / (obj + ".weights.yaml")).string();
    net.save(yml);
    net.save_weights(plain, obj, "exit_speed");
    const auto cvnet = cv::ml::ANN_MLP::load(yml);
    const NetworkLaunchModel model = NetworkLaunchModel::load(plain);
    EXPECT_EQ(model.object(), obj);
    EXPECT_DOUBLE_EQ(model.pressure_min(), net.report().pressure_min);
    ASSERT_FALSE(net.report().test_rows.empty());
    for (int i : net.report().test_rows) {
      const auto& x = s[i];
      cv::Mat in = (cv::Mat_<double>(1, 4) << x.pressure_bar, x.valve_ms, x.tool_height, x.tool_pitch_deg), out;
      cvnet->predict(in, out);
      ASSERT_EQ(out.type(), CV_64F);
      const double plain_y = model.predict(x.pressure_bar, x.valve_ms, x.tool_height, x.tool_pitch_deg);
      EXPECT_NEAR(plain_y, out.at<double>(0, 0), 1e-9) << obj << " row " << i;
      // and the float path the fit reports its errors with agrees to float precision
      EXPECT_NEAR(plain_y, net.predict(x.pressure_bar, x.valve_ms, x.tool_height, x.tool_pitch_deg), 1e-5) << obj;
      // exit_speed takes the planner's units (s, rad)
      const LaunchConditions c{x.valve_ms / 1000, x.tool_height, x.tool_pitch_deg * M_PI / 180, 0.1};
      EXPECT_NEAR(model.exit_speed(x.pressure_bar, c), plain_y, 1e-9);
    }
  }
  std::filesystem::remove_all(dir);
}

// The shipped weights load, and a missing or corrupt file is an error naming the file and the fix.
TEST(LaunchNetwork, WeightsFileErrorsNameTheFile) {
  const std::string shipped = kSrc + "/data/learning/launch_networks/launch_network_pollen_filter.weights.yaml";
  const NetworkLaunchModel m = NetworkLaunchModel::load(shipped);
  EXPECT_EQ(m.object(), "pollen_filter");
  EXPECT_EQ(m.target(), "exit_speed");
  const auto expect_error = [](const std::string& path, const std::string& part) {
    try {
      NetworkLaunchModel::load(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const Error& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(path), std::string::npos) << what;
      EXPECT_NE(what.find(part), std::string::npos) << what;
    }
  };
  const auto dir = std::filesystem::temp_directory_path();
  expect_error((dir / "throwkit_no_such_network.weights.yaml").string(), "no such file");
  const std::string bad = (dir / "throwkit_bad_network.weights.yaml").string();
  std::ofstream(bad) << "throwkit_launch_network: 1\nobject: x\n  target: [\n";
  expect_error(bad, "fit-launch");
  // the OpenCV model file is not the weights file
  expect_error(kSrc + "/data/learning/launch_networks/launch_network_pollen_filter.yml", "weights");
  // a truncated layer (wrong number of weights)
  std::ifstream in(shipped);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto pos = text.find("weights: [");
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, 10, "weights: [1.0, ");
  std::ofstream(bad) << text;
  expect_error(bad, "weights");
  std::filesystem::remove(bad);
}
