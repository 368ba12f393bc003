#pragma once
// EndEffector: how the object leaves the robot. The planner asks it what the release requires
// (moving release at the throw state, or a static pose with a launch) and what command to issue.
//
// The public methods are non-virtual: they check their inputs, then call the private do_* hooks a
// plugin implements (the shape of FlightModel). Thread-safety: a configured effector is immutable;
// its const methods may be called concurrently (scratch memory is per call).
#include "throwkit/plan.hpp"
#include "throwkit/plugin.hpp"

namespace throwkit {

struct Setup;
struct PlannerOptions;

struct EndEffectorCapabilities {
  bool moving_release = false;  ///< releases during arm motion (fingers)
  bool static_release = false;  ///< launches from a still arm; implements plan_static_release()
  bool delay_window = false;    ///< models an uncertain command-to-release delay
};

class EndEffector : public Plugin {
 public:
  virtual EndEffectorCapabilities capabilities() const = 0;

  /// The command that makes the object leave at `release_time` (s) on the planned trajectory.
  /// Throws throwkit::Error if release_time is not finite or negative.
  ReleaseCommand release_command(double release_time, const ThrowCandidate& candidate) const;
  /// Nominal and extreme delays between command and release (s).
  virtual void delay_window(double& nominal, double& min, double& max) const = 0;

  /// Plans a static-release throw for `query` in `setup` (robot, object, flight model, trajectory
  /// generator and checking plugins): a verified motion from query.current to a still pose, then
  /// the launch command. An infeasible query returns feasible = false with a PlanStatus and a
  /// reason; the plan is never unverified.
  /// Throws throwkit::Error naming the plugin when it does not declare
  /// capabilities().static_release, when the setup lacks a flight or trajectory plugin, when the
  /// query has non-finite values, a non-positive box size or a joint state whose size is not the
  /// robot's total DoF count, or when the options are not finite (dt > 0, max_trajectories >= 1,
  /// landing_tolerance finite).
  ThrowPlan plan_static_release(const Setup& setup, const ThrowQuery& query,
                                const PlannerOptions& options) const;

 private:
  virtual ReleaseCommand do_release_command(double release_time,
                                            const ThrowCandidate& candidate) const = 0;
  /// Called with checked inputs. Default: throws (a plugin declaring static_release overrides it).
  virtual ThrowPlan do_plan_static_release(const Setup& setup, const ThrowQuery& query,
                                           const PlannerOptions& options) const;
};

}  // namespace throwkit
