#pragma once
// The pneumatic hand-tool of DARKO D4.5 section 3 (UNIPI): the arm holds still and the object,
// held by a suction cup, is pushed out along the tool axis by reversing the airflow. The exit speed
// is set by the supply pressure (0..10 bar, set linearly by a 0..10 V command [D4.5 3.1]) and the
// opening time of the solenoid valve.
//
// This header holds what the planner and the `effector/pneumatic` plugin share:
//   - PneumaticTool: the tool's parameters (tools/*.yaml);
//   - LaunchModel: exit speed from (pressure, valve time, tool height, pitch, mass) and its inverse,
//     with two implementations: PhysicsLaunchModel (impulse = p * A * t * efficiency) and
//     LearnedLaunchModel (ridge regression on polynomial features, fitted from a throw log CSV with
//     a train / validation / test split, as D4.5 did with MATLAB's Regression Learner);
//   - the throw log (CSV) reader/writer and the synthetic log generator;
//   - PneumaticEffector: the interface the plugin implements on top of EndEffector, so that the
//     planner can reach its tool and launch model;
//   - plan_pneumatic(): the static-release planning path (reachable static tool pose by IK, the
//     exit speed the flight model asks for, the pressure by inverting the launch model, a
//     jerk-limited motion to the pose, verifier and collision checks).
//
// Frames: the tool axis is the robot tool frame's +z (the Panda hand's approach axis). The suction
// cup face sits `length` metres along it from the tool frame origin; the object's centre is then at
// tool * Translation(0, 0, length) * object.grasp (see pneumatic_object()).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "throwkit/end_effector.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/plan.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/verifier.hpp"

namespace throwkit {

class YamlReader;
struct Setup;
struct RobotModel;
struct RobotWorkspace;

/// Parameters of the pneumatic hand-tool. Values marked "assumed" are ours: D4.5 gives the pressure
/// range and the voltage map only (the hardware is in D2.1, which we do not have).
struct PneumaticTool {
  std::string name = "pneumatic_tool";
  std::string file;                 ///< YAML it was read from ("" for defaults)
  double cup_area = 1.2566370614359172e-3;  ///< suction-cup area (m^2); default: 40 mm cup (assumed)
  double efficiency = 0.01;         ///< share of p*A*t that becomes object momentum (assumed)
  double max_pressure_bar = 10.0;   ///< [D4.5 3.1]: 0..10 bar for the first prototype
  double voltage_min = 0.0, voltage_max = 10.0;  ///< command voltage at 0 and max pressure [D4.5 3.1]
  double valve_ms_min = 20, valve_ms_max = 100;  ///< accepted valve opening times (ms, assumed)
  double valve_ms_nominal = 60;     ///< valve time used first when planning (ms, assumed)
  double length = 0.15;             ///< tool frame origin -> cup face along the tool axis (m, assumed)
  double delay_nominal = 0.02, delay_min = 0.01, delay_max = 0.03;  ///< valve command -> launch (s, assumed)

  /// Command voltage for a pressure (linear map [D4.5 3.1]). Throws if outside [0, max_pressure_bar].
  double voltage_for(double pressure_bar) const;
  /// Throws throwkit::Error naming `where` when an invariant fails.
  void validate(const std::string& where) const;
};

/// Reads a tool YAML strictly:
///   name: unipi_pneumatic_tool
///   cup_diameter: 0.040       # m (or cup_area: m^2, not both)
///   efficiency: 0.01          # (0, 1]
///   max_pressure_bar: 10      # > 0
///   voltage_range: [0, 10]    # V at 0 bar and at max_pressure_bar
///   valve_ms_range: [20, 100] # ms
///   valve_ms_nominal: 60      # ms, within the range
///   length: 0.15              # m, tool frame -> cup face along tool z, >= 0
///   valve_delay: {nominal: 0.02, min: 0.01, max: 0.03}   # s
PneumaticTool load_pneumatic_tool(const std::string& file);
PneumaticTool read_pneumatic_tool(const YamlReader& reader);

/// The object as the robot's tool frame carries it when it sits on the tool's cup: grasp offset
/// moved `tool.length` further along tool z. Give this object to simulators and collision checkers.
ObjectModel pneumatic_object(const ObjectModel& object, const PneumaticTool& tool);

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
  /// change of exit_speed - speed, then bisection (the model need not be linear).
  virtual PressureSolution pressure_for(double speed, const LaunchConditions& c, double max_bar) const;
};

/// impulse J = p * A * t * efficiency (p in Pa), exit speed = J / m.
class PhysicsLaunchModel final : public LaunchModel {
 public:
  explicit PhysicsLaunchModel(const PneumaticTool& tool) : area_(tool.cup_area), eff_(tool.efficiency) {}
  std::string name() const override { return "physics"; }
  double exit_speed(double pressure_bar, const LaunchConditions& c) const override;
  /// Closed form: p = v m / (A t efficiency).
  PressureSolution pressure_for(double speed, const LaunchConditions& c, double max_bar) const override;

 private:
  double area_, eff_;
};

// ------------------------------------------------------------------------------ throw log
/// One row of a throw log. Either target may be missing (NaN).
struct ThrowLogRow {
  std::string object;
  double pressure_bar = 0, valve_ms = 0, tool_height = 0, tool_pitch_deg = 0;
  double distance = std::numeric_limits<double>::quiet_NaN();    ///< m, horizontal, to the landing plane
  double exit_speed = std::numeric_limits<double>::quiet_NaN();  ///< m/s
  int line = 0;  ///< line in the file (for messages)
};

/// CSV with a header line naming the columns (any order):
///   object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,distance_m,exit_speed_mps
/// Lines starting with '#' are comments; distance_m / exit_speed_mps may be absent or empty (at
/// least one column of the two must exist). Throws throwkit::Error naming file, line and column.
std::vector<ThrowLogRow> read_throw_log(const std::string& file);
/// Writes a log (atomically); `comments` become '#' lines before the header.
void write_throw_log(const std::string& file, const std::vector<ThrowLogRow>& rows,
                     const std::vector<std::string>& comments);

/// Synthetic log: the physics launch model plus Gaussian noise (seeded). Pressures, valve times,
/// heights and pitches are drawn uniformly in the given ranges; the distance is flown with an
/// RK4 integration (step 1 ms) of quadratic drag a = -g e_z - k|v|v, k = rho Cd A / (2m), from the
/// cup height down to the landing plane (the object's centre at the cup at release).
struct SyntheticLogOptions {
  int rows_per_object = 120;
  unsigned seed = 7;
  double pressure_min = 2.0, pressure_max = 5.0;   ///< bar: D4.5 used 2..5 bar
  double valve_ms_min = 40, valve_ms_max = 100;
  double height_min = 0.3, height_max = 0.9;       ///< m
  double pitch_deg_min = 0, pitch_deg_max = 45;
  double speed_noise = 0.05;                       ///< m/s, std of the exit speed noise
  double distance_noise = 0.03;                    ///< m, std of the measured distance noise
  double air_density = 1.204, gravity = 9.81;
};
std::vector<ThrowLogRow> synthesize_throw_log(const PneumaticTool& tool,
                                              const std::vector<ObjectModel>& objects,
                                              const SyntheticLogOptions& opt);
/// Horizontal distance flown with quadratic drag from height h above the landing plane at speed v
/// and pitch (rad), RK4 at step dt (s); the crossing is interpolated linearly within the last step.
double drag_flight_distance(double h, double v, double pitch, double mass, double cd, double area,
                            double air_density, double gravity, double dt = 1e-3);

// --------------------------------------------------------------------------- learned model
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
  /// Fits from log rows; throws throwkit::Error when too few rows (< 10 after filtering) or the
  /// target column is missing for a row.
  static LearnedLaunchModel fit(const std::vector<ThrowLogRow>& rows, const LearnedFitOptions& opt,
                                const std::string& source = "throw log");
  std::string name() const override { return "learned"; }
  /// Exit speed; throws when the model was fitted to distances.
  double exit_speed(double pressure_bar, const LaunchConditions& c) const override;
  /// The base class's inverse, restricted to the pressures the model was fitted on: a pressure
  /// outside [report().pressure_min, report().pressure_max] (the training rows' range) is
  /// in_range = false with a reason naming that range and the pressure it would need — the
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
  int nin_ = 4;
  std::vector<std::vector<int>> monomials_;  // exponent vectors
  Eigen::VectorXd mean_, scale_, beta_;
  FitReport report_;
};

struct PneumaticPlanOptions {
  // Static pose grid: cup on the vertical half-plane towards the target.
  double radius_min = 0.30, radius_max = 0.80, radius_step = 0.05;  ///< cup distance from the base z axis (m)
  double height_min = 0.00, height_max = 0.90, height_step = 0.10;  ///< cup height, base frame (m)
  double pitch_min = 0.0, pitch_max = 1.0471975511965976;          ///< tool axis elevation (rad), 0..60 deg
  double pitch_step = 0.08726646259971647;                          ///< 5 deg
  int valve_steps = 5;            ///< valve times tried after the nominal one (evenly over the range)
  int max_trajectories = 16;      ///< IK + trajectory attempts before giving up
  int enough = 4;                 ///< stop after this many verified poses; pick the shortest motion
  double settle_time = 0.1;       ///< s the arm rests at the pose before the valve opens
  double dt = 0.002;              ///< plan JSON sampling step (s)
  double landing_tolerance = 0.0; ///< extra shrink of the box opening (m)
  bool cartesian_limit = true;
  VerifyOptions verify;
};

// --------------------------------------------------------------------- effector interface
/// What the `effector/pneumatic` plugin offers beyond EndEffector. Its release_command() expects
/// a candidate with qd = 0 (a still arm) and release_velocity = the exit velocity along the tool
/// axis; it returns kind "pneumatic_push" with the pressure (launch model inverse at the tool's
/// nominal valve time; push_command() takes another valve time), the valve time and
/// the tool pose (x, y, z, roll, pitch, yaw of the cup). It throws throwkit::Error when the
/// pressure is outside [0, max] (naming the pressure it would need) or the arm is not still.
class PneumaticEffector : public EndEffector {
 public:
  ~PneumaticEffector() override;
  virtual const PneumaticTool& tool() const = 0;
  virtual const LaunchModel& launch_model() const = 0;
  /// release_command() with a given valve time (ms) instead of the tool's nominal one; the same
  /// checks (release time, still arm, valve time within the tool's range, pressure within range).
  ReleaseCommand push_command(double release_time, const ThrowCandidate& candidate,
                              double valve_ms) const;
  /// Planning options given with the plugin (params.planning); default-constructed if none.
  virtual PneumaticPlanOptions plan_options() const = 0;

 private:
  virtual ReleaseCommand do_push_command(double release_time, const ThrowCandidate& candidate,
                                         double valve_ms) const = 0;
  /// plan_pneumatic() with plan_options() overlaid by the Planner's options (pneumatic_plan_options).
  ThrowPlan do_plan_static_release(const Setup& setup, const ThrowQuery& query,
                                   const PlannerOptions& options) const override;
};

/// The tool of the config's effector, read from its params as effector/pneumatic reads them
/// (params.tool, or the built-in defaults). Throws throwkit::Error naming the config when the
/// setup's effector does not declare static_release.
PneumaticTool pneumatic_tool_of(const Setup& setup);

// ------------------------------------------------------------------------------ planning
/// Damped least-squares IK for a static tool pose: the point `offset` metres along tool z must be
/// at `point` and tool z must point along `axis` (unit); rotation about the axis is free.
struct ToolAxisIk {
  bool ok = false;
  Eigen::VectorXd q;
  double position_error = 0, angle_error = 0;  ///< m, rad
  int iterations = 0;
};
ToolAxisIk solve_tool_axis_ik(const RobotModel& model, RobotWorkspace& ws, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& axis, double offset, const Eigen::VectorXd& seed,
                              int max_iterations = 200, double damping = 0.05);

/// Reads a `planning:` map (keys as the fields; angles as *_deg) strictly.
PneumaticPlanOptions read_pneumatic_plan_options(const YamlReader& reader);
/// `base` with the Planner's dt, verifier settings, landing tolerance and Cartesian limit, and
/// max_trajectories capped by the Planner's.
PneumaticPlanOptions pneumatic_plan_options(const PneumaticPlanOptions& base, const PlannerOptions& planner);

/// Plans a static-release (pneumatic) throw with `effector`'s tool and launch model: a verified
/// motion from query.current to a static tool pose, then the push. Infeasible queries return
/// feasible = false with a reason (e.g. the pressure needed when every pose needs more than the
/// tool's maximum). Throws throwkit::Error when the setup has no flight or trajectory plugin.
ThrowPlan plan_pneumatic(const Setup& setup, const ThrowQuery& query, const PneumaticEffector& effector,
                         const PneumaticPlanOptions& opt);

}  // namespace throwkit
