// effector/pneumatic: the UNIPI pneumatic hand-tool of DARKO D4.5 section 3. The arm holds still;
// the object leaves the suction cup along the tool axis with an exit speed set by the pressure
// (0..10 bar from a 0..10 V command [D4.5 3.1]) and the valve opening time.
//
// A thin adaptor over throwkit_pneumatic (include/throwkit_pneumatic/): parameters as
// PneumaticLauncher reads them (launcher.hpp: tool, launch_model, log, log_object, degree, split,
// seed, network, planning).
//
// Capabilities: static_release and delay_window (the valve's delay), no moving release.
// release_command(t, candidate): PneumaticLauncher::push_command at the tool's nominal valve time
// (still arm, exit velocity |candidate.release_velocity| along the tool axis, pressure in range,
// else throwkit::Error); command_time = t - the valve's nominal delay.
// plan_static_release(): plan_pneumatic (plan.hpp) with params.planning overlaid by the Planner's
// options (pneumatic_plan_options).
// Thread-safety: immutable after configure(); const methods may be called concurrently.
#include <optional>
#include <throwkit/error.hpp>
#include <throwkit/register_plugin.hpp>
#include <throwkit/yaml_reader.hpp>

#include "throwkit_pneumatic/launcher.hpp"
#include "throwkit_pneumatic/plan.hpp"

namespace {
using namespace throwkit;

class PneumaticToolEffector : public EndEffector {
 public:
  void configure(const PluginContext& ctx, const YamlReader& params) override {
    launcher_ = PneumaticLauncher(params, ctx, alias().empty() ? "effector/pneumatic" : alias());
  }

  EndEffectorCapabilities capabilities() const override {
    return {.moving_release = false, .static_release = true, .delay_window = true};
  }
  void delay_window(double& nominal, double& min, double& max) const override {
    const PneumaticTool& t = launcher().tool();
    nominal = t.delay_nominal;
    min = t.delay_min;
    max = t.delay_max;
  }

 private:
  const PneumaticLauncher& launcher() const {
    if (!launcher_) throw Error("effector/pneumatic: used before configure()");
    return *launcher_;
  }
  ReleaseCommand do_release_command(double t, const ThrowCandidate& c) const override {
    return launcher().push_command(t, c, launcher().tool().valve_ms_nominal);
  }
  ThrowPlan do_plan_static_release(const Setup& setup, const ThrowQuery& query,
                                   const PlannerOptions& options) const override {
    return plan_pneumatic(setup, query, launcher(), pneumatic_plan_options(launcher().plan_options(), options));
  }

  std::optional<PneumaticLauncher> launcher_;
};

}  // namespace

THROWKIT_REGISTER_PLUGIN(PneumaticToolEffector, throwkit::EndEffector, "effector/pneumatic")
