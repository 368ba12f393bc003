#pragma once
// System identification of an object's flight from tracked throws (issue 22, item 1).
//
// Model (the flight/drag plugin's, plus an optional horizontal wind w = (w_x, w_y, 0)):
//
//   p'' = -g e_z - k |p' - w| (p' - w),   k = rho C_d A / (2 m)
//
// with the object's mass m and reference area A fixed (from its YAML) and C_d unknown. Each
// throw adds its unknown initial state (position, velocity at its first sample). The fit is
// nonlinear least squares over all samples (Ceres, automatic derivatives through a fixed-step
// RK4 integration):
//   1. a robust fit (Huber loss on each sample's 3-D residual, scale huber_scale);
//   2. residual gating: samples whose 3-D residual exceeds gate_sigma robust standard deviations
//      (1.4826 x the median absolute component residual) are rejected; plain least squares on
//      the rest, repeated until no sample changes side (at most 3 rounds);
//   3. if try_wind: the same with the wind free; kept only when it lowers the Bayesian
//      information criterion BIC = N ln(SSR/N) + P ln N by more than wind_bic_margin (N residual
//      components, P parameters), i.e. when the data support the two extra parameters.
// The covariance of the kept model is Ceres's (J^T J)^-1 scaled by the residual variance
// SSR / (N - P). Lift/Magnus terms are not fitted: they need the spin, which position tracks do
// not give (a constant-direction lift is not a model of a spinning object).
//
// Held-out check: throws are split (seeded shuffle) into fit and held-out sets. For each held-out
// throw, its initial state is estimated from the first predict_fraction of its samples with the
// dynamics fixed, and the flight is predicted to the height of its last sample; the landing error
// is the horizontal distance to that last observed sample. "Before" uses the table C_d (no wind),
// "after" the fitted model.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "throwkit_apps/flight_tracks.hpp"

namespace throwkit::learning {

struct FlightFitOptions {
  double mass = 0;                    ///< kg, > 0 (object YAML)
  double reference_area = 0;          ///< m^2, > 0 (object YAML)
  double table_drag_coefficient = 0;  ///< C_d before fitting (object YAML): start value and "before"
  double air_density = 1.204;         ///< kg/m^3, > 0 (flight/drag's default)
  double gravity = 9.81;              ///< m/s^2, > 0
  double holdout_fraction = 0.25;     ///< share of throws held out, [0, 0.9]
  unsigned seed = 1;                  ///< shuffle of the held-out split
  double predict_fraction = 0.4;      ///< share of a held-out track used to estimate its state, (0, 1]
  double huber_scale = 0.01;          ///< m, > 0: robust loss scale of the first fit
  double gate_sigma = 5.0;            ///< rejection threshold in robust standard deviations, > 0
  bool try_wind = true;               ///< try a horizontal wind; keep it by BIC
  double wind_bic_margin = 10.0;      ///< BIC decrease needed to keep the wind (>= 0)
  double integration_step = 0.002;    ///< s, RK4 step bound, in (0, 0.02]
};

/// One held-out throw's landing prediction.
struct HoldoutLanding {
  std::string id;
  double error_before = 0, error_after = 0;  ///< m, horizontal
};

struct FlightFitResult {
  double drag_coefficient = 0, drag_coefficient_std = 0;  ///< C_d and its standard deviation
  double drag_constant = 0;                               ///< k = rho C_d A / (2 m), 1/m
  bool wind_fitted = false;
  Eigen::Vector2d wind = Eigen::Vector2d::Zero(), wind_std = Eigen::Vector2d::Zero();  ///< m/s
  double bic_drag = 0, bic_wind = 0;  ///< BIC of both models (bic_wind NaN when not tried)
  double residual_rms = 0;            ///< m, per coordinate, over the kept samples of the fit set
  double noise_sigma_robust = 0;      ///< m, the gate's robust per-coordinate residual std
  int tracks_fit = 0, samples_fit = 0, samples_rejected = 0;
  std::vector<HoldoutLanding> holdout;
  double holdout_error_before = 0, holdout_error_after = 0;  ///< m, mean over held-out throws (NaN: none)
  bool converged = false;
  std::string solver_report;  ///< Ceres's one-line summary of the final solve
};

/// Fits `tracks` (at least 2 throws when holding out). Throws throwkit::Error on invalid options
/// (naming the option) or data that cannot be fitted (naming the throw).
FlightFitResult fit_flight(const std::vector<Track>& tracks, const FlightFitOptions& options);

/// Horizontal landing point of a flight from `p0`, `v0` at the height `z_land` (descending), with
/// the model of `options` and the given C_d and wind; NaN when it does not come down to z_land
/// within t_max seconds.
Eigen::Vector2d predict_landing(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, double z_land,
                                double drag_coefficient, const Eigen::Vector2d& wind,
                                const FlightFitOptions& options, double t_max = 10.0);

/// Writes the object YAML `object_file` with its drag_coefficient replaced by the fitted value
/// (other lines kept; the fit's figures as comments) to `out_file`, atomically, and checks that
/// the written file loads with the fitted C_d. flight/drag reads drag_coefficient from the
/// object, so a config naming the written object builds its BRT with the fitted dynamics. A
/// fitted wind is written as a comment only (flight/drag has no wind term).
void write_fitted_object(const std::string& object_file, const std::string& out_file,
                         const FlightFitResult& fit, const std::string& tracks_file);

}  // namespace throwkit::learning
