// The flight fit (throwkit_apps/flight_fit.hpp) against SYNTHETIC tracks flown in MuJoCo's own
// fluid model (not throwkit's drag code): the simulator is the oracle for C_d, the wind and the
// landing points; the fitted object YAML is read back through flight/drag.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

#include "brt_test_util.hpp"
#include "throwkit_apps/flight_fit.hpp"
#ifndef THROWKIT_NO_MUJOCO
#include "mujoco_tracks.hpp"
#endif

using namespace throwkit;
using namespace throwkit::learning;

namespace {

// The ball of objects/ball.yaml with its table C_d (0.47); the simulator flies 1.3 x that.
FlightFitOptions ball_options() {
  const ObjectModel b = load_object_model(std::string(THROWKIT_SOURCE_DIR) + "/objects/ball.yaml");
  FlightFitOptions o;
  o.mass = b.mass;
  o.reference_area = b.reference_area;
  o.table_drag_coefficient = b.drag_coefficient;
  return o;
}
constexpr double kTrueCd = 0.611;  // 1.3 x 0.47

}  // namespace

#ifdef THROWKIT_NO_MUJOCO
TEST(FlightFit, NeedsMujoco) { GTEST_SKIP() << "MuJoCo (libmujoco-dev) not found: the synthetic tracks cannot be made"; }
#else

// MuJoCo's ellipsoid drag with C_blunt = C_d / 2 is the quadratic drag -1/2 rho C_d A |v| v:
// a noise-free MuJoCo flight lands where the fit's model says (to 1 mm), while drag itself moves
// the landing point by centimetres (so the check can fail).
TEST(FlightFit, MujocoFluidModelIsQuadraticDrag) {
  MujocoTrackOptions m;
  m.drag_coefficient = kTrueCd;
  const Eigen::Vector3d p0(0.4, 0.1, 0.8), v0(3.0, 1.5, 3.5);
  const double dt = 1e-4;
  const auto path = mujoco_flight(m, p0, v0, dt, 20000);
  Eigen::Vector2d land_mj(NAN, NAN);
  for (size_t i = 1; i < path.size(); ++i)
    if (path[i - 1].z() >= 0 && path[i].z() < 0) {
      const double a = path[i - 1].z() / (path[i - 1].z() - path[i].z());
      land_mj = (path[i - 1] + a * (path[i] - path[i - 1])).head<2>();
      break;
    }
  const FlightFitOptions o = ball_options();
  const Eigen::Vector2d land_fit = predict_landing(p0, v0, 0.0, kTrueCd, Eigen::Vector2d::Zero(), o);
  const Eigen::Vector2d land_vac = predict_landing(p0, v0, 0.0, 0.0, Eigen::Vector2d::Zero(), o);
  EXPECT_LT((land_mj - land_fit).norm(), 1e-3) << "MuJoCo " << land_mj.transpose() << " model " << land_fit.transpose();
  EXPECT_GT((land_mj - land_vac).norm(), 0.02) << "drag should move the landing point";
}

// Acceptance: C_d 30 % above the table value in the simulator, recovered within 5 %; the
// held-out landing error with the fitted model is below the table model's (mean over seeds).
TEST(FlightFit, RecoversDragCoefficientWithin5Percent) {
  double before = 0, after = 0;
  for (unsigned seed : {1u, 2u, 3u}) {
    MujocoTrackOptions m;
    m.seed = seed;
    m.drag_coefficient = kTrueCd;
    const auto tracks = simulate_tracks_mujoco(m);
    const FlightFitResult r = fit_flight(tracks, ball_options());
    EXPECT_NEAR(r.drag_coefficient, kTrueCd, 0.05 * kTrueCd) << "seed " << seed;
    EXPECT_FALSE(r.wind_fitted) << "seed " << seed << ": no wind in the simulator; BIC " << r.bic_wind << " vs " << r.bic_drag;
    EXPECT_NEAR(r.residual_rms, m.noise, 0.3 * m.noise) << "seed " << seed;
    EXPECT_TRUE(r.converged) << r.solver_report;
    EXPECT_EQ(r.holdout.size(), 5u);
    before += r.holdout_error_before;
    after += r.holdout_error_after;
  }
  EXPECT_LT(after, before) << "held-out landing error: fitted " << after / 3 << " m, table " << before / 3 << " m";
}

// The reported standard deviation matches the spread of the fitted C_d over seeds (10 fits; the
// sample std of 10 draws is within a factor 2 of the true one with probability > 0.99).
TEST(FlightFit, CovarianceMatchesSpreadOverSeeds) {
  std::vector<double> cd, sd;
  for (unsigned seed = 11; seed <= 20; ++seed) {
    MujocoTrackOptions m;
    m.seed = seed;
    m.throws = 8;
    m.drag_coefficient = kTrueCd;
    FlightFitOptions o = ball_options();
    o.holdout_fraction = 0;
    o.try_wind = false;
    const FlightFitResult r = fit_flight(simulate_tracks_mujoco(m), o);
    cd.push_back(r.drag_coefficient);
    sd.push_back(r.drag_coefficient_std);
  }
  const double n = double(cd.size());
  const double mean = std::accumulate(cd.begin(), cd.end(), 0.0) / n;
  double var = 0, rep = 0;
  for (size_t i = 0; i < cd.size(); ++i) {
    var += (cd[i] - mean) * (cd[i] - mean) / (n - 1);
    rep += sd[i] * sd[i] / n;
  }
  const double ratio = std::sqrt(var) / std::sqrt(rep);
  EXPECT_GT(ratio, 0.5) << "spread " << std::sqrt(var) << " vs reported " << std::sqrt(rep);
  EXPECT_LT(ratio, 2.0) << "spread " << std::sqrt(var) << " vs reported " << std::sqrt(rep);
  EXPECT_NEAR(mean, kTrueCd, 0.03 * kTrueCd);
}

// A 2 m/s wind in the simulator is detected by the BIC and estimated within 4 sigma + 0.1 m/s.
TEST(FlightFit, WindIsFittedWhenPresent) {
  MujocoTrackOptions m;
  m.seed = 2;
  m.drag_coefficient = kTrueCd;
  m.wind = {2.0, -1.0};
  const FlightFitResult r = fit_flight(simulate_tracks_mujoco(m), ball_options());
  ASSERT_TRUE(r.wind_fitted) << "BIC wind " << r.bic_wind << " vs " << r.bic_drag;
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(r.wind[i], m.wind[i], 4 * r.wind_std[i] + 0.1) << "axis " << i << " std " << r.wind_std[i];
  EXPECT_NEAR(r.drag_coefficient, kTrueCd, 0.05 * kTrueCd);
}

// Gross errors put on known samples are rejected (and few others), and the fit stays within 5 %.
TEST(FlightFit, RejectsInjectedOutliers) {
  MujocoTrackOptions m;
  m.seed = 5;
  m.drag_coefficient = kTrueCd;
  m.outlier_fraction = 0;
  auto tracks = simulate_tracks_mujoco(m);
  int injected = 0;
  for (auto& tr : tracks)
    for (size_t j = 3; j + 1 < tr.p.size(); j += 17, ++injected) tr.p[j] += Eigen::Vector3d(0.06, -0.05, 0.08);
  FlightFitOptions o = ball_options();
  o.holdout_fraction = 0;
  const FlightFitResult r = fit_flight(tracks, o);
  EXPECT_GE(r.samples_rejected, injected) << "injected " << injected;
  EXPECT_LE(r.samples_rejected, injected + 3) << "injected " << injected;
  EXPECT_NEAR(r.drag_coefficient, kTrueCd, 0.05 * kTrueCd);
}

// The written object YAML loads with the fitted C_d, and flight/drag configured from it has the
// fitted drag constant: a = -g e_z - k |v| v with k = rho C_d A / (2 m).
TEST(FlightFit, FittedObjectFeedsFlightDrag) {
  MujocoTrackOptions m;
  m.drag_coefficient = kTrueCd;
  const FlightFitResult r = fit_flight(simulate_tracks_mujoco(m), ball_options());
  const std::string out = (std::filesystem::temp_directory_path() / "throwkit_test_ball_fitted.yaml").string();
  write_fitted_object(std::string(THROWKIT_SOURCE_DIR) + "/objects/ball.yaml", out, r, "synthetic");
  const ObjectModel fitted = load_object_model(out);
  EXPECT_NEAR(fitted.drag_coefficient, r.drag_coefficient, 1e-6);
  test::FlightFixture fx;
  fx.object = fitted;
  PluginContext ctx;
  ctx.object = &fx.object;
  ctx.env = &fx.env;
  ctx.config_file = "test";
  auto flight = make_plugin<FlightModel>("flight/drag", ctx, YamlReader(YAML::Load("{}"), "test", "params"));
  ObjectState s;
  s.v = {3.0, 0.0, 4.0};
  const double k = fx.env.air_density * fitted.drag_coefficient * fitted.reference_area / (2 * fitted.mass);
  const Eigen::Vector3d a = flight->acceleration(s);
  EXPECT_NEAR(a.x(), -k * 5.0 * 3.0, 1e-12);
  EXPECT_NEAR(a.z(), -fx.env.gravity - k * 5.0 * 4.0, 1e-12);
  std::filesystem::remove(out);
}
#endif
