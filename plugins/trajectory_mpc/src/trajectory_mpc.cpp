// Plugin trajectory/mpc: minimum-time trajectory to the throw state by direct transcription with
// NLopt SLSQP, honouring position, velocity, acceleration, jerk, joint torque (RNEA with the
// object as payload) and Cartesian tool-speed limits and a minimum height of the tool and links
// above the mounting surface; warm-started from the jerk-limited trajectory (see mpc.hpp).
//
// Parameters (all optional):
//   intervals: 12             # constant-jerk intervals to the target, [2, 60]
//   torque_margin: 0.04       # fraction of each torque limit kept free at the sample points
//   height_margin: 0.005      # m above (mounting height + clearance) at the sample points
//   cartesian_margin: 0.02    # fraction of the Cartesian speed limit kept free
//   torque_constraint: true
//   height_constraint: true
//   cartesian_constraint: true
//   ftol_rel: 1.0e-7          # NLopt stopping tolerance (SLSQP stops early without it)
//   xtol_rel: 1.0e-7
//   max_evaluations: 400      # per SLSQP solve
//   retries: 2                # re-solves with wider margins after a dense-check violation
//   braking: true             # append the braking tail when the request asks for it
//   always_optimize: false    # also optimise when the warm start already passes every check
//
// Thread-safety: after configure(), generate() is safe to call concurrently (see mpc.hpp).
#include <throwkit/register_plugin.hpp>
#include <throwkit/error.hpp>
#include <throwkit/object_model.hpp>
#include <throwkit/robot_model.hpp>
#include <throwkit/trajectory.hpp>

#include "throwkit_mpc/mpc.hpp"

namespace throwkit {

class MpcGenerator : public TrajectoryGenerator {
 public:
  void configure(const PluginContext& ctx, const YamlReader& params) override {
    if (!ctx.robot)
      throw Error("trajectory/mpc (" + ctx.config_file +
                  "): needs the robot model (torque limits, kinematics) but the context has none");
    prob_.robot = ctx.robot;
    prob_.payload_mass = ctx.object ? ctx.object->mass : 0.0;
    prob_.min_height =
        ctx.env ? ctx.env->mounting.height + ctx.env->mounting.clearance : -1e9;
    if (params.node().IsDefined() && !params.node().IsNull()) {
      opt_.intervals = params.get_int("intervals", opt_.intervals, 2, 60);
      opt_.torque_margin = params.get_double_in("torque_margin", opt_.torque_margin, 0.0, 0.5);
      opt_.height_margin = params.get_double_in("height_margin", opt_.height_margin, 0.0, 0.2);
      opt_.cartesian_margin =
          params.get_double_in("cartesian_margin", opt_.cartesian_margin, 0.0, 0.5);
      opt_.torque_constraint = params.get_bool("torque_constraint", opt_.torque_constraint);
      opt_.height_constraint = params.get_bool("height_constraint", opt_.height_constraint);
      opt_.cartesian_constraint = params.get_bool("cartesian_constraint", opt_.cartesian_constraint);
      opt_.ftol_rel = params.get_double_in("ftol_rel", opt_.ftol_rel, 1e-15, 1e-2);
      opt_.xtol_rel = params.get_double_in("xtol_rel", opt_.xtol_rel, 1e-15, 1e-2);
      opt_.max_evaluations = params.get_int("max_evaluations", opt_.max_evaluations, 1, 100000);
      opt_.retries = params.get_int("retries", opt_.retries, 0, 10);
      opt_.braking = params.get_bool("braking", opt_.braking);
      opt_.always_optimize = params.get_bool("always_optimize", opt_.always_optimize);
      params.finish();
    }
  }
  TrajectoryCapabilities capabilities() const override {
    TrajectoryCapabilities c;
    c.time_optimal = false;  // minimum time on its grid only
    c.torque_limits = opt_.torque_constraint;
    c.height_constraint = opt_.height_constraint;
    c.mobile_base = true;
    c.braking = opt_.braking;
    return c;
  }

 private:
  TrajectoryResult do_generate(const TrajectoryRequest& request,
                               const KinematicLimits& limits) const override {
    return mpc::generate(prob_, request, limits, opt_);
  }
  mpc::Problem prob_;
  mpc::Options opt_;
};

}  // namespace throwkit

THROWKIT_REGISTER_PLUGIN(throwkit::MpcGenerator, throwkit::TrajectoryGenerator, "trajectory/mpc")
