// Simulated online landing correction (online_correction.hpp).
#include "online_correction.hpp"

#include <cmath>
#include <random>

#include "mujoco_tracks.hpp"
#include "throwkit/error.hpp"
#include "throwkit_apps/flight_fit.hpp"
#include "throwkit_apps/landing_correction.hpp"

namespace throwkit::learning {

namespace {

// Release velocity (pitch fixed, yaw at the aim) whose flight under the planner's model lands on `aim`.
Eigen::Vector3d plan_velocity(const OnlineCorrectionOptions& o, const FlightFitOptions& model, const Eigen::Vector2d& aim) {
  const Eigen::Vector2d d = aim - o.release.head<2>();
  const double range = d.norm(), pitch = o.pitch_deg * M_PI / 180;
  const Eigen::Vector2d u = d / range;
  auto dir = [&](double s) { return Eigen::Vector3d(s * std::cos(pitch) * u.x(), s * std::cos(pitch) * u.y(), s * std::sin(pitch)); };
  double lo = 0.1, hi = 30;
  for (int it = 0; it < 80; ++it) {
    const double mid = 0.5 * (lo + hi);
    const Eigen::Vector2d l = predict_landing(o.release, dir(mid), 0.0, o.model_drag_coefficient, Eigen::Vector2d::Zero(), model);
    ((l - o.release.head<2>()).norm() < range ? lo : hi) = mid;
  }
  return dir(0.5 * (lo + hi));
}

Eigen::Vector2d fly(const MujocoTrackOptions& sim, const OnlineCorrectionOptions& o, const Eigen::Vector3d& v0) {
  const auto path = mujoco_flight(sim, o.release + o.delay_error * v0, v0, 1e-3, 5000, 0.0);
  for (size_t k = 1; k < path.size(); ++k)
    if (path[k - 1].z() >= 0 && path[k].z() < 0)
      return (path[k - 1] + path[k - 1].z() / (path[k - 1].z() - path[k].z()) * (path[k] - path[k - 1])).head<2>();
  throw Error("online correction demo: the flight did not come down within 5 s");
}

}  // namespace

std::vector<CorrectionThrow> simulate_online_correction(const OnlineCorrectionOptions& o) {
  MujocoTrackOptions sim;  // the ball of objects/ball.yaml
  sim.drag_coefficient = o.true_drag_coefficient;
  FlightFitOptions model;
  model.mass = sim.mass;
  model.reference_area = M_PI * 0.25 * sim.diameter * sim.diameter;
  std::mt19937 rng(o.seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::normal_distribution<double> N(0.0, 1.0);
  LandingCorrector corrector;
  std::vector<CorrectionThrow> out;
  const Eigen::Vector2d rel = o.release.head<2>();
  for (int i = 0; i < o.throws; ++i) {
    const double r = o.range_min + (o.range_max - o.range_min) * U(rng), yaw = (-60 + 120 * U(rng)) * M_PI / 180;
    CorrectionThrow t;
    t.target = rel + r * Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
    t.landed_plain = fly(sim, o, plan_velocity(o, model, t.target));
    const Eigen::Vector2d aim = corrector.aim(rel, t.target);
    t.landed_corrected = fly(sim, o, plan_velocity(o, model, aim));
    const Eigen::Vector2d observed = t.landed_corrected + o.landing_noise * Eigen::Vector2d(N(rng), N(rng));
    corrector.update(rel, aim, observed);
    t.error_plain = (t.landed_plain - t.target).norm();
    t.error_corrected = (t.landed_corrected - t.target).norm();
    out.push_back(t);
  }
  return out;
}

}  // namespace throwkit::learning
