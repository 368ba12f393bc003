#pragma once
// Launch models of the pneumatic tool: the object's exit speed from (pressure, valve time, tool
// height, pitch, mass) and its inverse, the pressure for a wanted exit speed. Two implementations:
// PhysicsLaunchModel (impulse = p * A * t * efficiency) and LearnedLaunchModel (ridge regression on
// polynomial features, fitted from a throw log with a train / validation / test split, as D4.5 did
// with MATLAB's Regression Learner).
//
// Thread-safety: a launch model is immutable once built; its const methods may be called
// concurrently.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "throwkit_pneumatic/throw_log.hpp"
#include "throwkit_pneumatic/tool.hpp"

namespace throwkit {

/// What besides the pressure a launch depends on.
struct LaunchConditions {
  double valve_s = 0.06;       ///< valve opening time (s)
  double tool_height = 0.5;    ///< cup height above the landing plane (m), the log's tool height
  double tool_pitch = 0.0;     ///< elevation of the tool axis (rad)
  double mass = 0.1;           ///< object mass (kg)
};

/// Result of inverting a launch model.
struct PressureSolution {
  bool in_range = false;     ///< pressure in [0, max] (and within the model's validity)
  double pressure_bar = 0;   ///< the pressure that gives the speed (may lie outside the range)
  double voltage = 0;        ///< command voltage (only when in_range)
  std::string reason;        ///< why not in range, with the pressure it would need
};

class LaunchModel {
 public:
  virtual ~LaunchModel();
  virtual std::string name() const = 0;
  /// Exit speed (m/s) of the object at `pressure_bar` under `c`.
  virtual double exit_speed(double pressure_bar, const LaunchConditions& c) const = 0;
  /// The pressure giving `speed` (m/s, >= 0) under `c`; out of [0, max_bar] -> in_range = false
  /// and a reason naming the pressure it would need. Default: scan [0, 3 max_bar] for a sign
  /// change of exit_speed - speed, then bisection (the model need not be linear). Throws
  /// throwkit::Error when `speed` is negative or not finite.
  virtual PressureSolution pressure_for(double speed, const LaunchConditions& c, double max_bar) const;
};

/// impulse J = p * A * t * efficiency (p in Pa), exit speed = J / m.
class PhysicsLaunchModel final : public LaunchModel {
 public:
  explicit PhysicsLaunchModel(const PneumaticTool& tool) : area_(tool.cup_area), eff_(tool.efficiency) {}
  std::string name() const override { return "physics"; }
  /// Throws throwkit::Error when the mass is not > 0 or the valve time is negative.
  double exit_speed(double pressure_bar, const LaunchConditions& c) const override;
  /// Closed form: p = v m / (A t efficiency). Throws throwkit::Error for a bad speed, mass or valve time.
  PressureSolution pressure_for(double speed, const LaunchConditions& c, double max_bar) const override;

 private:
  double area_, eff_;
};

struct LearnedFitOptions {
  std::string object;            ///< rows of this object only ("" = every row; the object index becomes an input)
  std::string target = "exit_speed";  ///< "exit_speed" or "distance"
  int degree = 2;                ///< total degree of the polynomial features (1..3)
  double train = 0.70, validation = 0.15;  ///< shares; test = the rest
  unsigned seed = 1;             ///< shuffle before the split
  std::vector<double> lambdas = {1e-8, 1e-6, 1e-4, 1e-3, 1e-2, 1e-1, 1.0, 10.0};  ///< ridge grid
};

struct FitReport {
  std::string object, target;
  int n_train = 0, n_validation = 0, n_test = 0, features = 0, degree = 0;
  double lambda = 0;  ///< chosen on the validation set
  double rmse_train = 0, rmse_validation = 0, rmse_test = 0, max_abs_test = 0;
  double pressure_min = 0, pressure_max = 0;  ///< pressure range of the training rows (bar)
};

/// Ridge regression on standardised polynomial features of (pressure, valve time, tool height,
/// tool pitch[, mass]); lambda chosen by validation RMSE, then refitted on the training rows.
class LearnedLaunchModel final : public LaunchModel {
 public:
  /// Fits from log rows; throws throwkit::Error naming `source` when too few rows (< 10 after
  /// filtering), the target column is missing for a row, or an option is out of range.
  static LearnedLaunchModel fit(const std::vector<ThrowLogRow>& rows, const LearnedFitOptions& opt,
                                const std::string& source = "throw log");
  std::string name() const override { return "learned"; }
  /// Exit speed; throws throwkit::Error when the model was fitted to distances or to several objects.
  double exit_speed(double pressure_bar, const LaunchConditions& c) const override;
  /// The base class's inverse, restricted to the pressures the model was fitted on: a pressure
  /// outside [report().pressure_min, report().pressure_max] (the training rows' range) is
  /// in_range = false with a reason naming that range and the pressure it would need. The
  /// regression is not trusted to extrapolate (a polynomial fitted on 2..5 bar says little at 1
  /// or 8 bar), so the planner tries other poses and valve times and otherwise reports the target
  /// infeasible with that reason.
  PressureSolution pressure_for(double speed, const LaunchConditions& c, double max_bar) const override;
  /// The model's output (exit speed or distance) for a log-like input.
  double predict(double pressure_bar, double valve_ms, double tool_height, double tool_pitch_deg,
                 double mass) const;
  const FitReport& report() const { return report_; }

 private:
  void features(const double* x, double* out) const;
  void standardise(const Eigen::MatrixXd& X, const std::vector<int>& train);
  Eigen::MatrixXd design(const Eigen::MatrixXd& X, const std::vector<int>& rows) const;
  int nin_ = 4;
  std::vector<std::vector<int>> monomials_;  // exponent vectors
  Eigen::VectorXd mean_, scale_, beta_;
  FitReport report_;
};

}  // namespace throwkit
