#pragma once
// The verifier: an independent check of a trajectory against every limit, used by every generator
// and by the planner. It checks densely (every `dt`) and at the analytic extrema of each
// constant-jerk segment (velocity extrema where a = 0, position extrema where v = 0), and returns
// the first violation.
#include <optional>
#include <string>

#include "throwkit/status.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit {

struct RobotModel;

struct VerifyOptions {
  double dt = 1e-3;          ///< dense sampling step for torque and Cartesian speed (s)
  double tolerance = 1e-9;   ///< absolute slack on every kinematic limit
  double torque_tolerance = 1e-6;  ///< N m
  bool check_positions = true;
  bool check_torque = true;
  bool check_cartesian = true;
  double payload_mass = 0;   ///< held object (kg), at the tool frame, for torques
  double t_end = -1;         ///< verify up to this time (-1: whole trajectory)
  double cartesian_until = -1;  ///< check Cartesian speed only up to this time (-1: whole)
  /// Skip the Jacobian at samples where sum_i reach_i |qd_i| (chain length from joint i to the
  /// tool) is within the Cartesian limit: same outcome, less work (false: the reference).
  bool cartesian_prefilter = true;
  /// true: the earliest violation. false: the first one found (the verdict is the same): the
  /// tool speed is probed first at the 3 grid samples with the largest reach bound among every
  /// 32nd, then at every `coarse_stride`-th sample estimated (Jacobian of the nearest checked
  /// one) within 10 % of the cap, most likely first, then everything left; a trajectory that
  /// breaks the cap is usually rejected after a few Jacobians. The planner, which only needs
  /// the verdict, uses false.
  bool earliest = true;
  /// Skip samples in spans proven clear: between segment boundaries the joint ranges are exact,
  /// and the interval enclosure of the torque (torque_enclosure) or the Cartesian prefilter bound
  /// within the limits clears the whole span. Same verdict and violation as evaluating every
  /// sample (false: the reference that does).
  bool interval_bounds = true;
  int coarse_stride = 8;
};

struct Violation {
  Quantity quantity = Quantity::none;  ///< position, velocity, acceleration, jerk, torque, cartesian_speed, continuity
  int dof = -1;          ///< joint index (-1 for Cartesian)
  double time = 0, value = 0, limit = 0;
  std::string message() const;
};

/// Kinematic limits only (no robot model needed): positions, velocity, acceleration, jerk, and
/// continuity between segments.
std::optional<Violation> verify_kinematics(const Trajectory& traj, const KinematicLimits& limits,
                                           const VerifyOptions& opt = {});

/// Everything: kinematics from the model's limits plus torque (RNEA) and Cartesian tool speed.
std::optional<Violation> verify(const Trajectory& traj, const RobotModel& model,
                                const VerifyOptions& opt = {});

}  // namespace throwkit
