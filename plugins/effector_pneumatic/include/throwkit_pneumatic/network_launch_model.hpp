#pragma once
// NetworkLaunchModel: the pneumatic launch network trained by `throwkit fit-launch --network`
// (core/apps/learning, OpenCV's cv::ml::ANN_MLP), evaluated here in plain Eigen from the weights
// that `fit-launch --save-network DIR` exports beside the OpenCV model
// (DIR/launch_network_<object>.weights.yaml). The plugin therefore does not link OpenCV; a test
// checks that this evaluation equals OpenCV's predict (in double) to 1e-9.
//
// The weights file (written by throwkit::learning::LaunchNetwork::save_weights):
//   throwkit_launch_network: 1
//   object: pollen_filter           # the object the network was trained for
//   target: exit_speed              # planning needs exit_speed
//   inputs: [pressure_bar, valve_ms, tool_height, tool_pitch_deg]
//   activation: {function: sigmoid_sym, alpha: 0.6667, beta: 1.7159}  # f(s) = beta (1 - e^-alpha s) / (1 + e^-alpha s)
//   input_scale: [a0, b0, a1, b1, ...]    # x'_i = a_i x_i + b_i
//   output_scale: [a, b]                  # y = a y' + b
//   pressure_range_bar: [lo, hi]          # the training rows' pressures (no extrapolation)
//   layers:                               # each layer: s = [x', 1] W, then f (also on the output layer, as OpenCV)
//     - {inputs: 4, outputs: 4, weights: [...]}   # row-major (inputs + 1) x outputs, last row the biases
//
// Thread-safety: immutable once loaded.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "throwkit_pneumatic/launch_model.hpp"

namespace throwkit {

class NetworkLaunchModel final : public LaunchModel {
 public:
  /// Loads a weights file; throws throwkit::Error naming the file (and key) when it is missing,
  /// not YAML, of another format or version, or its sizes do not fit together.
  static NetworkLaunchModel load(const std::string& path);
  std::string name() const override { return "network"; }
  /// Exit speed; throws throwkit::Error when the network predicts another target (distance).
  double exit_speed(double pressure_bar, const LaunchConditions& c) const override;
  /// The base class's inverse restricted to pressure_range_bar (like LearnedLaunchModel).
  PressureSolution pressure_for(double speed, const LaunchConditions& c, double max_bar) const override;
  /// The network's output for a log-like input (pressure bar, valve ms, tool height m, pitch deg).
  double predict(double pressure_bar, double valve_ms, double tool_height, double tool_pitch_deg) const;
  const std::string& object() const { return object_; }
  const std::string& target() const { return target_; }
  double pressure_min() const { return p_lo_; }
  double pressure_max() const { return p_hi_; }

 private:
  std::string file_, object_, target_;
  double alpha_ = 0, beta_ = 0, p_lo_ = 0, p_hi_ = 0;
  Eigen::VectorXd in_a_, in_b_;
  double out_a_ = 1, out_b_ = 0;
  std::vector<Eigen::MatrixXd> w_;  // (inputs + 1) x outputs
};

}  // namespace throwkit
