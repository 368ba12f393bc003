// effector/finger: release by opening the gripper fingers during the arm motion.
//
// The object leaves the fingers a delay after the "open" command. The delay's nominal value and
// window come from the object (objects/*.yaml release_delay: 40-140 ms, nominal 90 ms for the
// D4.5 objects [D4.5, unverified]) and may be overridden here:
//   delay_nominal: 0.09   # s
//   delay_min: 0.04       # s
//   delay_max: 0.14       # s    (0 <= delay_min <= delay_nominal <= delay_max <= 2)
//
// release_command(t_release) returns kind "finger_open" with
//   command_time = t_release - delay_nominal,  expected_delay = delay_nominal,
// so command_time + expected_delay == t_release. The command time is on the trajectory's clock
// and may be negative when the release comes earlier than the nominal delay after the start: the
// command cannot then be sent in time, and the caller (the planner) must reject or retime the plan
// (command_time >= 0). The plugin does not check the trajectory against the delay window.
// plan_static_release() is refused (capabilities: moving_release and delay_window only).
// Thread-safety: immutable after configure(); const methods may be called concurrently.
#include <cmath>
#include <string>
#include <throwkit/end_effector.hpp>
#include <throwkit/error.hpp>
#include <throwkit/object_model.hpp>
#include <throwkit/register_plugin.hpp>
#include <throwkit/yaml_reader.hpp>

namespace {
using namespace throwkit;

class FingerEffector : public EndEffector {
 public:
  void configure(const PluginContext& ctx, const YamlReader& params) override {
    std::string src = "defaults";
    if (ctx.object) {
      nominal_ = ctx.object->release_delay_nominal;
      min_ = ctx.object->release_delay_min;
      max_ = ctx.object->release_delay_max;
      src = ctx.object->file.empty() ? "object '" + ctx.object->name + "'" : ctx.object->file;
    }
    auto read = [&](const char* key, double& v) {
      if (!params.has(key)) return;
      v = params.get_double(key);
      if (!std::isfinite(v) || v < 0 || v > 2.0)
        params.fail(key, "= " + std::to_string(v) + " s must be finite and in [0, 2]");
      src = params.file() + " (params)";
    };
    read("delay_nominal", nominal_);
    read("delay_min", min_);
    read("delay_max", max_);
    params.finish();
    if (!(0 <= min_ && min_ <= nominal_ && nominal_ <= max_) || !std::isfinite(max_))
      throw Error("effector/finger: release delays from " + src + " must satisfy 0 <= delay_min (" +
                  std::to_string(min_) + ") <= delay_nominal (" + std::to_string(nominal_) +
                  ") <= delay_max (" + std::to_string(max_) + ") s");
  }

  EndEffectorCapabilities capabilities() const override {
    return {.moving_release = true, .static_release = false, .delay_window = true};
  }

  void delay_window(double& nominal, double& min, double& max) const override {
    nominal = nominal_;
    min = min_;
    max = max_;
  }

 private:
  ReleaseCommand do_release_command(double release_time, const ThrowCandidate&) const override {
    ReleaseCommand c;
    c.kind = "finger_open";
    c.expected_delay = nominal_;
    c.command_time = release_time - nominal_;
    c.delay_min = min_;
    c.delay_max = max_;
    return c;
  }

  double nominal_ = 0.09, min_ = 0.04, max_ = 0.14;
};

}  // namespace

THROWKIT_REGISTER_PLUGIN(FingerEffector, throwkit::EndEffector, "effector/finger")
