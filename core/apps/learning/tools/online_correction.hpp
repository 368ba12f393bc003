#pragma once
// A simulated check of the online landing correction (landing_correction.hpp): throws planned
// with a deliberately wrong C_d (the table's 0.47) and release delay (30 ms short) are flown in
// MuJoCo with the true ones (C_d 0.611), with and without the correction, to the same seeded
// targets. SYNTHETIC.
//
// The demo planner: release from a fixed point at a fixed pitch; the release speed is found by
// bisection so that the (wrong) drag model lands on the aim point; the yaw points at it.
#include <Eigen/Core>
#include <vector>

namespace throwkit::learning {

struct OnlineCorrectionOptions {
  int throws = 20;
  unsigned seed = 1;
  double model_drag_coefficient = 0.47;  ///< what the planner believes
  double true_drag_coefficient = 0.611;  ///< what MuJoCo flies
  double landing_noise = 0.005;          ///< m, per axis, of the observed landing (assumed)
  /// s: true minus planned release delay; the hand moves on at the release velocity meanwhile
  /// (assumed), so the object leaves delay_error * v further along
  double delay_error = 0.03;
  double pitch_deg = 40;
  Eigen::Vector3d release = {0.4, 0.0, 0.8};
  double range_min = 1.2, range_max = 2.4;  ///< m, horizontal, from the release point
};

struct CorrectionThrow {
  Eigen::Vector2d target, landed_plain, landed_corrected;
  double error_plain = 0, error_corrected = 0;  ///< m, horizontal, true landing to target
};

std::vector<CorrectionThrow> simulate_online_correction(const OnlineCorrectionOptions& options);

}  // namespace throwkit::learning
