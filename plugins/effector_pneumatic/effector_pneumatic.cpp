// effector/pneumatic: the UNIPI pneumatic hand-tool of DARKO D4.5 section 3. The arm holds still;
// the object leaves the suction cup along the tool axis with an exit speed set by the pressure
// (0..10 bar from a 0..10 V command [D4.5 3.1]) and the valve opening time.
//
// Parameters (all optional):
//   tool: ../tools/unipi_pneumatic_tool.yaml   # tool YAML (pneumatic.hpp); default: built-in defaults
//   launch_model: physics      # physics | learned
//   # learned only:
//   log: ../data/pneumatic/synthetic_throw_log.csv   # throw log CSV (read_throw_log)
//   log_object: pollen_filter  # rows used (default: the config's object name)
//   degree: 2                  # polynomial degree 1..3
//   split: [0.70, 0.15]        # train and validation shares (test: the rest)
//   seed: 1                    # shuffle before the split
//   planning: {radius_range: [0.3, 0.8], radius_step: 0.05, height_range: [0.0, 0.9],
//              height_step: 0.1, pitch_range_deg: [0, 60], pitch_step_deg: 5, valve_steps: 5,
//              max_trajectories: 16, enough: 4, settle_time: 0.1}
//
// release_command(t, candidate): candidate.qd must be zero (static release); the exit speed is
// |candidate.release_velocity|, which must point along the tool axis when candidate.q is given.
// The pressure is the launch model's inverse at the tool's nominal valve time (push_command() takes
// another); out of [0, max_pressure_bar] is a throwkit::Error naming the pressure it would need.
// command_time = t - valve delay (nominal), as for the finger effector.
#include <Eigen/Geometry>
#include <cmath>
#include <memory>
#include <throwkit/error.hpp>
#include <throwkit/object_model.hpp>
#include <throwkit_pneumatic/pneumatic.hpp>
#include <throwkit/register_plugin.hpp>
#include <throwkit/robot_model.hpp>
#include <throwkit/yaml_reader.hpp>

namespace {
using namespace throwkit;

class PneumaticToolEffector : public PneumaticEffector {
 public:
  void configure(const PluginContext& ctx, const YamlReader& params) override {
    if (!ctx.object)
      throw Error("effector/pneumatic: needs the object (mass) in its context (" + ctx.config_file + ")");
    object_ = *ctx.object;
    robot_ = ctx.robot;
    if (params.has("tool")) {
      tool_ = load_pneumatic_tool(params.get_path("tool"));
    } else {
      tool_ = PneumaticTool{};
      tool_.validate("effector/pneumatic default tool");
    }
    const std::string kind = params.get_string("launch_model", "physics");
    if (kind == "physics") {
      for (const char* k : {"log", "log_object", "degree", "split", "seed"})
        if (params.has(k)) params.fail(k, "is only read with launch_model: learned");
      model_ = std::make_shared<PhysicsLaunchModel>(tool_);
    } else if (kind == "learned") {
      if (!params.has("log")) params.fail("log", "launch_model: learned needs a throw log CSV (log: FILE)");
      const std::string log = params.get_path("log");
      LearnedFitOptions fo;
      fo.object = params.get_string("log_object", object_.name);
      fo.degree = params.get_int("degree", fo.degree, 1, 3);
      const auto split = params.get_doubles("split", {fo.train, fo.validation}, 2);
      fo.train = split[0];
      fo.validation = split[1];
      fo.seed = static_cast<unsigned>(params.get_int("seed", 1, 0, 1 << 30));
      model_ = std::make_shared<LearnedLaunchModel>(LearnedLaunchModel::fit(read_throw_log(log), fo, log));
    } else {
      params.fail("launch_model", "'" + kind + "' is not a launch model; expected physics or learned");
    }
    if (params.has("planning")) plan_ = read_pneumatic_plan_options(params.child("planning"));
    params.finish();
  }

  EndEffectorCapabilities capabilities() const override {
    return {.moving_release = false, .static_release = true, .delay_window = true};
  }
  void delay_window(double& nominal, double& min, double& max) const override {
    nominal = tool_.delay_nominal;
    min = tool_.delay_min;
    max = tool_.delay_max;
  }
  const PneumaticTool& tool() const override { return tool_; }
  const LaunchModel& launch_model() const override { return *model_; }
  PneumaticPlanOptions plan_options() const override { return plan_; }

 private:
  ReleaseCommand do_release_command(double t, const ThrowCandidate& c) const override {
    return push_command(t, c, tool_.valve_ms_nominal);
  }

  ReleaseCommand do_push_command(double t, const ThrowCandidate& c, double valve_ms) const override {
    require_finite(c.release_velocity, "effector/pneumatic: candidate release velocity");
    require_finite(c.release_position, "effector/pneumatic: candidate release position");
    if (c.qd.size() && !(c.qd.cwiseAbs().maxCoeff() <= 1e-9))
      throw Error("effector/pneumatic: static release needs a still arm, the candidate has |qd| = " +
                  std::to_string(c.qd.cwiseAbs().maxCoeff()) + " rad/s");
    const double speed = c.release_velocity.norm();
    // Cup frame: from the configuration when given, else at the release point facing the velocity.
    Eigen::Isometry3d cup = Eigen::Isometry3d::Identity();
    if (robot_ && c.q.size() >= robot_->dof()) {
      RobotWorkspace ws(*robot_);
      require_finite(c.q, "effector/pneumatic: candidate q");
      cup = forward_kinematics(*robot_, ws, c.q.head(robot_->dof())) * Eigen::Translation3d(0, 0, tool_.length);
      if (robot_->base.present && c.q.size() == robot_->total_dof())
        cup.translation().head<2>() += c.q.tail<2>();
      const Eigen::Vector3d z = cup.linear().col(2);
      if (speed > 0) {
        const double ang = std::acos(std::clamp(z.dot(c.release_velocity) / speed, -1.0, 1.0));
        if (ang > 1e-2)
          throw Error("effector/pneumatic: the exit velocity must point along the tool axis; it is " +
                      std::to_string(ang * 180 / M_PI) + " deg off");
      }
    } else {
      cup.translation() = c.release_position;
      if (speed > 0)
        cup.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), c.release_velocity).toRotationMatrix();
    }
    const Eigen::Vector3d z = cup.linear().col(2);
    LaunchConditions cond;
    cond.valve_s = valve_ms * 1e-3;
    cond.tool_height = cup.translation().z() - c.predicted_landing.z();
    cond.tool_pitch = std::atan2(z.z(), z.head<2>().norm());
    cond.mass = object_.mass;
    const PressureSolution sol = model_->pressure_for(speed, cond, tool_.max_pressure_bar);
    if (!sol.in_range) throw Error("effector/pneumatic: " + sol.reason);
    ReleaseCommand cmd;
    cmd.kind = "pneumatic_push";
    cmd.expected_delay = tool_.delay_nominal;
    cmd.command_time = t - tool_.delay_nominal;
    cmd.delay_min = tool_.delay_min;
    cmd.delay_max = tool_.delay_max;
    cmd.pressure_bar = sol.pressure_bar;
    cmd.valve_ms = valve_ms;
    const Eigen::Matrix3d& R = cup.linear();
    cmd.tool_pose.resize(6);
    cmd.tool_pose << cup.translation(), std::atan2(R(2, 1), R(2, 2)),
        std::asin(std::clamp(-R(2, 0), -1.0, 1.0)), std::atan2(R(1, 0), R(0, 0));
    return cmd;
  }

  PneumaticTool tool_;
  ObjectModel object_;
  const RobotModel* robot_ = nullptr;
  std::shared_ptr<LaunchModel> model_;
  PneumaticPlanOptions plan_;
};

}  // namespace

THROWKIT_REGISTER_PLUGIN(PneumaticToolEffector, throwkit::EndEffector, "effector/pneumatic")
