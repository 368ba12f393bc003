#pragma once
// Minimum-time trajectory to a throw state by direct transcription (the trajectory/mpc plugin's
// solver, usable without the plugin registry by tests and the bench).
//
// Transcription: N constant-jerk intervals of one common duration h. Decision variables are the
// jerks u[k][i] (scaled by each DoF's jerk limit, so the bounds are [-1, 1]) and h; the node
// states follow in closed form, s[k+1] = Phi(h) s[k] + Gamma(h) u[k], so the result is a
// throwkit::Trajectory of exactly N segments per DoF. Objective: N h. Constraints:
//   * target state reached (3 equalities per DoF, solved exactly afterwards by a minimum-norm
//     jerk correction at the optimal h);
//   * jerk: variable bounds; acceleration: linear on each interval, so the node values suffice;
//   * velocity and position: the control points of the interval's quadratic (velocity) and cubic
//     (position) Bezier form lie within the limits - by the convex-hull property this bounds the
//     whole interval, not just the nodes (slightly conservative, exact sufficiency);
//   * joint torque (RNEA, throwkit::inverse_dynamics, payload = object mass at the tool) at the
//     nodes and interval midpoints, with a margin; gradients by finite differences in q and qd and
//     exactly (unit accelerations) in qdd;
//   * tool and body-frame origins at least `min_height` above the mounting surface at the same
//     points (analytic gradients from the joint axes);
//   * tool translational speed below the model's Cartesian limit at the same points.
// Solved with NLopt's SLSQP (stopping by ftol_rel / xtol_rel; SLSQP otherwise stops early),
// warm-started from the jerk-limited (OTG) trajectory resampled onto the grid. Torque, height
// and Cartesian speed are only enforced at sample points, so the result is checked densely by
// throwkit::verify and a height sweep; on a violation the margins are widened and the problem is
// solved again from the last solution.
//
// Braking tail (both for the warm start and the MPC result): the jerk-limited generator's
// per-DoF time-optimal braking (otg::brake), with the acceleration and jerk limits scaled down
// step by step until the tail also respects torque, height and Cartesian speed.
//
// Thread-safety: every function here is safe to call concurrently; all scratch (the transcribed
// problem, the NLopt instance, robot workspaces) is built per call. The Problem's robot model is
// only read.
#include <string>

#include "throwkit/robot_model.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit::mpc {

struct Options {
  int intervals = 12;             ///< N, constant-jerk intervals to the target
  double torque_margin = 0.04;    ///< fraction of each torque limit kept free at sample points
  double height_margin = 0.005;   ///< m added to min_height at sample points
  double cartesian_margin = 0.02; ///< fraction of the Cartesian speed limit kept free
  double kinematic_margin = 1e-7; ///< relative margin on velocity/acceleration/jerk/position limits
  bool torque_constraint = true;
  bool height_constraint = true;
  bool cartesian_constraint = true;
  double ftol_rel = 1e-7;         ///< NLopt stopping tolerance on the duration
  double xtol_rel = 1e-7;
  int max_evaluations = 400;      ///< per SLSQP solve
  int retries = 2;                ///< re-solves with widened sample-point margins after a violation
  bool braking = true;            ///< append the braking tail when the request asks for it
  bool always_optimize = false;   ///< optimise even when the warm start already passes every check
  double verify_dt = 1e-3;        ///< dense check step (s)
  double warm_scale = 0.85;       ///< acceleration/jerk scale of the OTG profile resampled as x0
  /// Constraint generation: SLSQP sees only rows whose value (normalised, <= 0 feasible) is above
  /// -screen_slack; rows found violated after a solve are added and it is solved again.
  /// 0: every row always.
  double screen_slack = 0.3;
};

/// What the robot and the world add to the kinematic limits.
struct Problem {
  const RobotModel* robot = nullptr;
  double payload_mass = 0;  ///< held object at the tool frame (kg)
  double min_height = -1e9; ///< lowest allowed z of the tool and body origins (m, arm base frame)
};

struct Stats {
  double warm_duration = 0;     ///< jerk-limited time to the target (s)
  bool warm_valid = false;      ///< the warm start (with its braking) passed every check
  std::string warm_violation;   ///< why not
  bool optimized = false;       ///< SLSQP was run
  int solves = 0, evaluations = 0;
  int nlopt_result = 0;         ///< last nlopt_result code
  double mpc_duration = 0;      ///< MPC time to the target (s), 0 if none
  bool returned_warm = false;   ///< the returned trajectory is the warm start
  double solve_seconds = 0;     ///< whole call
  double callback_seconds = 0;  ///< of which in the constraint callbacks (inequalities)
  int constraints = 0;          ///< inequality rows SLSQP saw in the last solve
};

/// The first height or check failure of a trajectory besides throwkit::verify (dense sweep of
/// the tool and body-origin heights); empty if none.
std::string check_height(const Trajectory& traj, const RobotModel& robot, double min_height,
                         double dt);

/// Minimum-time trajectory from request.start to request.target (see the header comment).
/// limits: per-DoF kinematic limits (arm joints [+ 2 base DoFs]); torque and Cartesian limits are
/// the robot model's. Throws throwkit::Error if the problem has no robot, the limits' DoF count
/// fits neither the arm nor arm + base, or opt.intervals < 2. Result: ok (the optimised
/// trajectory, or the jerk-limited warm start when it is valid and at least as fast; the reason
/// is then a note); otherwise no_profile (no warm start or no braking tail), position_limits,
/// dynamic_limits (torque, cartesian_speed or height, also a start below the height limit) or
/// solver_failed (NLopt failed, or its result breaks a kinematic limit), with the failing DoF
/// and quantity when known. `stats` (optional) receives the call's figures.
TrajectoryResult generate(const Problem& problem, const TrajectoryRequest& request,
                          const KinematicLimits& limits, const Options& opt = {},
                          Stats* stats = nullptr);

/// Braking tail from `from` (per-DoF otg::brake with acceleration and jerk limits scaled by
/// `scale`, each DoF held at rest until the slowest has stopped), as a trajectory starting at
/// t = 0 whose target time is 0. Returns false (tail untouched) if a DoF's acceleration or
/// velocity exceeds the scaled limits; throws throwkit::Error above kMaxDofs DoFs.
bool braking_tail(const JointState& from, const KinematicLimits& limits, double scale,
                  Trajectory& tail);

}  // namespace throwkit::mpc
