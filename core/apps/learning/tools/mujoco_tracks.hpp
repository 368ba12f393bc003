#pragma once
// SYNTHETIC tracked throws made in MuJoCo (Debian libmujoco-dev 2.2.2), for validating the
// flight fit against a simulator that is not throwkit's own drag model.
//
// A free sphere flies under MuJoCo's ellipsoid fluid model (MuJoCo documentation, "Fluid
// forces", ellipsoid model: f_D = -rho [C_blunt A_proj + C_slender (A_max - A_proj)] |v| v; for
// a sphere A_proj = A_max = pi r^2), so the quadratic drag equals the textbook
// -1/2 rho C_d A |v| v with C_blunt = C_d / 2. The slender, angular, Kutta and Magnus
// coefficients are set to 0 (no spin is given either); viscosity 0 (no Stokes term); MuJoCo's
// added-mass term of the model (1/2 rho V for a sphere, 0.07 % of the ball's mass) stays, as a
// small mismatch the fit must tolerate. Wind is MuJoCo's option wind. Integrator RK4, step <= 0.5 ms dividing the sample interval.
// The positions are sampled at a tracker rate and corrupted with Gaussian noise and a few gross
// outliers (marker swaps); both are ASSUMPTIONS, not measured tracker figures.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "throwkit_apps/flight_tracks.hpp"

namespace throwkit::learning {

struct MujocoTrackOptions {
  int throws = 20;
  unsigned seed = 1;
  double mass = 0.100;          ///< kg (objects/ball.yaml)
  double diameter = 0.060;      ///< m (objects/ball.yaml)
  double drag_coefficient = 0.611;  ///< true C_d in the simulator (default: 1.3 x the ball's 0.47)
  double air_density = 1.204;   ///< kg/m^3
  double gravity = 9.81;        ///< m/s^2
  Eigen::Vector2d wind = Eigen::Vector2d::Zero();  ///< m/s, horizontal
  double rate = 120;            ///< Hz, tracker sample rate (assumed)
  double noise = 0.002;         ///< m, per-axis Gaussian noise std (assumed)
  double outlier_fraction = 0.01;  ///< share of samples replaced by a gross error (assumed)
  double landing_height = 0.0;  ///< m: tracks end at the last sample above it
  double speed_min = 3.0, speed_max = 5.5;  ///< m/s, release speed range
};

/// The tracks (ids "T01".."Tnn"), times from 0 at release.
std::vector<Track> simulate_tracks_mujoco(const MujocoTrackOptions& options);

/// One noise-free flight in MuJoCo from p0, v0 sampled at `dt` for `steps` samples, ending early
/// after the first sample below `stop_below` (m).
std::vector<Eigen::Vector3d> mujoco_flight(const MujocoTrackOptions& options, const Eigen::Vector3d& p0,
                                           const Eigen::Vector3d& v0, double dt, int steps, double stop_below = -1e9);

}  // namespace throwkit::learning
