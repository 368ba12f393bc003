// The launch network (throwkit_apps/launch_network.hpp) on the SYNTHETIC pneumatic throw log
// (data/pneumatic/): checked against the noise-free physics model the log was made from, on the
// ridge model's own test rows, and its inverse by round trip.
#include <gtest/gtest.h>

#include <cmath>

#include "throwkit/error.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/launch_network.hpp"
#include "throwkit_pneumatic/launch_model.hpp"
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
