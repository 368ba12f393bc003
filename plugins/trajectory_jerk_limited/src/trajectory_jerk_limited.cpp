// Plugin trajectory/jerk_limited: time-optimal, jerk-limited, time-synchronised trajectories (see
// otg.hpp) with a braking tail, for the arm joints and the mobile base DoFs alike.
//
// Parameters (all optional):
//   velocity_scale: 1.0      # fraction of each DoF's velocity limit used, (0, 1]
//   acceleration_scale: 1.0  # fraction of the acceleration limit, (0, 1]
//   jerk_scale: 1.0          # fraction of the jerk limit, (0, 1]
//   braking: true            # append the braking tail when the request asks for it
//
// Thread-safety: after configure(), generate() is safe to call concurrently (options only read).
#include <throwkit/register_plugin.hpp>
#include <throwkit/trajectory.hpp>

#include "throwkit_otg/otg_trajectory.hpp"

namespace throwkit {

class JerkLimitedGenerator : public TrajectoryGenerator {
 public:
  void configure(const PluginContext&, const YamlReader& params) override {
    if (params.node().IsDefined() && !params.node().IsNull()) {
      opt_.velocity_scale = params.get_double_in("velocity_scale", 1.0, 1e-6, 1.0);
      opt_.acceleration_scale = params.get_double_in("acceleration_scale", 1.0, 1e-6, 1.0);
      opt_.jerk_scale = params.get_double_in("jerk_scale", 1.0, 1e-6, 1.0);
      opt_.braking = params.get_bool("braking", true);
      params.finish();
    }
  }
  TrajectoryCapabilities capabilities() const override {
    TrajectoryCapabilities c;
    c.time_optimal = true;
    c.mobile_base = true;
    c.braking = opt_.braking;
    return c;
  }

 private:
  TrajectoryResult do_generate(const TrajectoryRequest& request,
                               const KinematicLimits& limits) const override {
    return otg::generate_jerk_limited(request, limits, opt_);
  }
  otg::GenerateOptions opt_;
};

}  // namespace throwkit

THROWKIT_REGISTER_PLUGIN(throwkit::JerkLimitedGenerator, throwkit::TrajectoryGenerator,
                         "trajectory/jerk_limited")
