// The release delay from data (throwkit_apps/delay_fit.hpp). Landings are flown in MuJoCo's
// fluid model (not throwkit's drag code) from releases delayed by known, seeded draws of a
// uniform 40-140 ms distribution (D4.5's finger opening range), with 5 mm landing noise
// (assumed); the estimates are checked against the drawn delays.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>

#include "throwkit/error.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit_apps/delay_fit.hpp"
#ifndef THROWKIT_NO_MUJOCO
#include "mujoco_tracks.hpp"
#endif

using namespace throwkit;
using namespace throwkit::learning;
using ::testing::HasSubstr;

namespace {
std::string tmp(const std::string& name) { return (std::filesystem::temp_directory_path() / ("throwkit_delay_" + name)).string(); }

double sorted_quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double x = q * double(v.size() - 1);
  const size_t i = size_t(x);
  return i + 1 >= v.size() ? v.back() : v[i] + (x - double(i)) * (v[i + 1] - v[i]);
}

DelayFitOptions ball() {
  const ObjectModel b = load_object_model(std::string(THROWKIT_SOURCE_DIR) + "/objects/ball.yaml");
  DelayFitOptions o;
  o.mass = b.mass;
  o.reference_area = b.reference_area;
  o.drag_coefficient = b.drag_coefficient;
  return o;
}
}  // namespace

TEST(DelayFit, TimestampsGiveTheDelaysAndTheirQuantiles) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(0.04, 0.14);
  std::vector<double> truth;
  std::ofstream f(tmp("stamps.csv"));
  f << "# synthetic\nthrow,t_command,t_open\n";
  for (int i = 0; i < 50; ++i) {
    truth.push_back(U(rng));
    f << "S" << i << "," << 10.0 + i << "," << std::setprecision(17) << 10.0 + i + truth.back() << "\n";
  }
  f.close();
  const auto r = fit_delay(tmp("stamps.csv"), DelayFitOptions{});
  EXPECT_EQ(r.form, "timestamps");
  ASSERT_EQ(r.samples.size(), 50u);
  for (size_t i = 0; i < 50; ++i) EXPECT_NEAR(r.samples[i].delay, truth[i], 1e-9);
  EXPECT_NEAR(r.window_min, sorted_quantile(truth, 0.025), 1e-9);
  EXPECT_NEAR(r.window_max, sorted_quantile(truth, 0.975), 1e-9);
  EXPECT_NEAR(r.median, sorted_quantile(truth, 0.5), 1e-9);
  std::filesystem::remove(tmp("stamps.csv"));
}

TEST(DelayFit, BadInputNamesLineAndColumn) {
  std::ofstream(tmp("bad1.csv")) << "throw,t_command,t_open\nA,1,1.1\nB,2,1.9\nC,3,3.1\n";
  try {
    fit_delay(tmp("bad1.csv"), DelayFitOptions{});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr(":3: column 't_open' (column 3)"));
  }
  std::ofstream(tmp("bad2.csv")) << "throw,t_command\nA,1\n";
  try {
    fit_delay(tmp("bad2.csv"), DelayFitOptions{});
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("lacks 't_open'"));
  }
  std::filesystem::remove(tmp("bad1.csv"));
  std::filesystem::remove(tmp("bad2.csv"));
}

#ifndef THROWKIT_NO_MUJOCO
TEST(DelayFit, LandingsFlownInMujocoRecoverTheDrawnDelays) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  MujocoTrackOptions m;  // the ball, C_d 0.47 in the simulator (as in its YAML)
  m.drag_coefficient = 0.47;
  std::vector<double> truth;
  std::ofstream f(tmp("landings.csv"));
  f << std::setprecision(10) << "throw,px,py,pz,vx,vy,vz,ax,ay,az,land_x,land_y,land_z\n";
  for (int i = 0; i < 40; ++i) {
    const double d = 0.04 + 0.10 * U(rng);
    const Eigen::Vector3d p(0.4 + 0.2 * U(rng), -0.1 + 0.2 * U(rng), 0.7 + 0.2 * U(rng));
    const double speed = 3 + 2 * U(rng), pitch = 0.5 + 0.5 * U(rng), yaw = -0.8 + 1.6 * U(rng);
    const Eigen::Vector3d v = speed * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw), std::cos(pitch) * std::sin(yaw), std::sin(pitch));
    // centripetal acceleration of a swinging arm, perpendicular to v in the throwing plane (assumed 6 m/s^2)
    const Eigen::Vector3d a = 6.0 * Eigen::Vector3d(std::sin(pitch) * std::cos(yaw), std::sin(pitch) * std::sin(yaw), -std::cos(pitch));
    const auto path = mujoco_flight(m, p + v * d + 0.5 * a * d * d, v + a * d, 1e-3, 3000, 0.0);
    Eigen::Vector3d land = path.back();
    for (size_t k = 1; k < path.size(); ++k)
      if (path[k - 1].z() >= 0 && path[k].z() < 0) {
        land = path[k - 1] + path[k - 1].z() / (path[k - 1].z() - path[k].z()) * (path[k] - path[k - 1]);
        break;
      }
    truth.push_back(d);
    f << "L" << i << "," << p.x() << "," << p.y() << "," << p.z() << "," << v.x() << "," << v.y() << "," << v.z() << "," << a.x()
      << "," << a.y() << "," << a.z() << "," << land.x() + 0.005 * N(rng) << "," << land.y() + 0.005 * N(rng) << ",0\n";
  }
  f.close();
  const auto r = fit_delay(tmp("landings.csv"), ball());
  EXPECT_EQ(r.form, "landings");
  ASSERT_EQ(r.samples.size(), 40u);
  for (size_t i = 0; i < 40; ++i) {
    EXPECT_NEAR(r.samples[i].delay, truth[i], 0.006) << "throw " << i << ", sensitivity " << r.samples[i].sensitivity << " m/s";
    EXPECT_GT(r.samples[i].sensitivity, 1.0) << "throw " << i;
  }
  EXPECT_NEAR(r.window_min, sorted_quantile(truth, 0.025), 0.006);
  EXPECT_NEAR(r.window_max, sorted_quantile(truth, 0.975), 0.006);
  EXPECT_NEAR(r.median, sorted_quantile(truth, 0.5), 0.006);

  const std::string out = tmp("ball_delay.yaml");
  write_delay_object(std::string(THROWKIT_SOURCE_DIR) + "/objects/ball.yaml", out, r, "test");
  const ObjectModel o = load_object_model(out);
  EXPECT_NEAR(o.release_delay_min, r.window_min, 1e-4);
  EXPECT_NEAR(o.release_delay_max, r.window_max, 1e-4);
  EXPECT_NEAR(o.release_delay_nominal, r.median, 1e-4);
  std::filesystem::remove(out);
  std::filesystem::remove(tmp("landings.csv"));
}
#endif
