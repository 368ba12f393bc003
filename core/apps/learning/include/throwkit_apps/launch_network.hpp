#pragma once
// A small neural-network launch model of the pneumatic tool (issue 22, item 2): a multilayer
// perceptron (OpenCV's ml module, cv::ml::ANN_MLP, Debian libopencv-ml-dev) from (pressure,
// valve time, tool height, tool pitch) to the exit speed or the distance, per object, beside the
// ridge model of throwkit_pneumatic/launch_model.hpp.
//
// Why ANN_MLP: of the Debian options (OpenCV ml, dlib, LibTorch) it is the smallest install (two
// libraries, ~2 MB with libopencv-core) with a complete regressor (RPROP training, save/load to
// YAML); LibTorch is ~1 GB and dlib's MLP is a classifier-oriented, unmaintained part of it.
//
// Protocol: the rows are split exactly as the ridge model splits them (seeded shuffle, train /
// validation / test shares), so both are tested on the same rows. The hidden-layer size is
// chosen by k-fold cross-validation on the training rows; the network is then trained on all
// training rows. Inputs and target are standardised on the training rows; training is seeded
// (OpenCV's RNG) and single-threaded, so results repeat.
//
// Inverse (distance or speed -> pressure): checked on a pressure grid over the training range
// at the median conditions of the rows: monotonicity (the network must increase with pressure
// there) and the round trip pressure -> prediction -> bisection -> pressure.
#include <memory>
#include <string>
#include <vector>

namespace throwkit::learning {

struct LaunchSample {
  double pressure_bar = 0, valve_ms = 0, tool_height = 0, tool_pitch_deg = 0;
  double target = 0;  ///< exit speed (m/s) or distance (m)
};

struct LaunchNetworkOptions {
  double train = 0.70, validation = 0.15;   ///< shares (the ridge model's); test = the rest
  unsigned seed = 1;                         ///< split shuffle and weight initialisation
  int folds = 5;                             ///< k of the cross-validation, >= 2
  std::vector<int> hidden = {2, 4, 8};       ///< hidden-layer sizes tried
  int max_iterations = 10000;                ///< RPROP iterations
};

struct LaunchNetworkReport {
  int n_train = 0, n_validation = 0, n_test = 0, hidden = 0;
  std::vector<double> cv_rmse;  ///< per hidden size tried
  double rmse_train = 0, rmse_validation = 0, rmse_test = 0, max_abs_test = 0;
  double pressure_min = 0, pressure_max = 0;        ///< training range (bar)
  bool monotone = false;                            ///< increasing in pressure on the grid
  double output_min = 0, output_max = 0;            ///< predictions at the range's ends
  double inverse_max_error_bar = 0;                 ///< round-trip pressure error on the grid
  std::vector<int> test_rows;                       ///< indices (into the samples) of the test rows
};

class LaunchNetwork {
 public:
  /// Trains on `samples` (one object's rows, in log order). Throws throwkit::Error naming
  /// `source` for fewer than 10 rows, bad options or a failed training.
  static LaunchNetwork fit(const std::vector<LaunchSample>& samples, const LaunchNetworkOptions& opt,
                           const std::string& source);
  double predict(double pressure_bar, double valve_ms, double tool_height, double tool_pitch_deg) const;
  /// The pressure in [pressure_min, pressure_max] whose prediction is `target` under the
  /// conditions; NaN when the target is outside the predictions there (no extrapolation).
  double pressure_for(double target, double valve_ms, double tool_height, double tool_pitch_deg) const;
  const LaunchNetworkReport& report() const { return report_; }
  /// Saves the network and its standardisation to an OpenCV YAML file (atomically).
  void save(const std::string& path) const;
  /// Exports the weights in the plain format the pneumatic plugin evaluates without OpenCV
  /// (throwkit_pneumatic/network_launch_model.hpp), atomically; `object` and `target`
  /// ("exit_speed" or "distance") are recorded in it.
  void save_weights(const std::string& path, const std::string& object, const std::string& target) const;
  ~LaunchNetwork();
  LaunchNetwork(LaunchNetwork&&) noexcept;
  LaunchNetwork& operator=(LaunchNetwork&&) noexcept;

 private:
  LaunchNetwork();
  struct Impl;
  std::unique_ptr<Impl> impl_;
  LaunchNetworkReport report_;
};

}  // namespace throwkit::learning
