// effector/finger: delays from the object, parameter overrides, invalid windows rejected, the
// command time against the closed form t_release - nominal, and no static-release planning.
#include <gtest/gtest.h>

#include "throwkit/config.hpp"
#include "throwkit/end_effector.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"

using namespace throwkit;

namespace {
throwkit::Setup& panda() {
  static std::shared_ptr<throwkit::Setup> s = [] {
    Config cfg = load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml");
    return make_setup(cfg, SetupOptions{.load_plugins = false, .progress = false});
  }();
  return *s;
}
std::shared_ptr<EndEffector> finger(const std::string& yaml) {
  auto e = PluginRegistry::instance().create<EndEffector>("effector/finger");
  e->configure(panda().ctx, YamlReader(YAML::Load(yaml), "test.yaml", "params"));
  return e;
}
}  // namespace

TEST(EffectorFinger, DelaysComeFromTheObject) {
  auto e = finger("{}");
  double nom, lo, hi;
  e->delay_window(nom, lo, hi);
  EXPECT_EQ(nom, panda().object.release_delay_nominal);
  EXPECT_EQ(lo, panda().object.release_delay_min);
  EXPECT_EQ(hi, panda().object.release_delay_max);
  const auto caps = e->capabilities();
  EXPECT_TRUE(caps.moving_release);
  EXPECT_TRUE(caps.delay_window);
  EXPECT_FALSE(caps.static_release);
}

TEST(EffectorFinger, ParametersOverrideAndCommandTimeIsReleaseMinusNominal) {
  auto e = finger("{delay_nominal: 0.06, delay_min: 0.05, delay_max: 0.08}");
  ThrowCandidate c;
  const ReleaseCommand cmd = e->release_command(0.5, c);
  EXPECT_EQ(cmd.kind, "finger_open");
  EXPECT_DOUBLE_EQ(cmd.command_time, 0.5 - 0.06);
  EXPECT_EQ(cmd.expected_delay, 0.06);
  EXPECT_EQ(cmd.delay_min, 0.05);
  EXPECT_EQ(cmd.delay_max, 0.08);
  // Release earlier than the nominal delay: the command time is negative, reported as such for
  // the planner to reject (documented in the plugin).
  EXPECT_LT(e->release_command(0.01, c).command_time, 0);
}

TEST(EffectorFinger, InvalidWindowsAndUnknownKeysAreErrors) {
  EXPECT_THROW(finger("{delay_min: 0.2}"), Error);             // min > nominal (0.09)
  EXPECT_THROW(finger("{delay_max: 0.05}"), Error);            // max < nominal
  EXPECT_THROW(finger("{delay_nominal: -0.01}"), Error);
  EXPECT_THROW(finger("{delay_nominal: .nan}"), Error);
  EXPECT_THROW(finger("{delay: 0.1}"), Error);
  EXPECT_NO_THROW(finger("{delay_nominal: 0.1, delay_min: 0.1, delay_max: 0.1}"));
}

// Fingers release while moving: the static-release entry point refuses, naming the plugin and the
// capability, before looking at the query.
TEST(EffectorFinger, RefusesStaticReleasePlanning) {
  auto e = finger("{}");
  ThrowQuery q;
  q.box.center = Eigen::Vector3d(1.0, 0, -0.2);
  q.current = JointState::zeros(panda().robot.total_dof());
  try {
    e->plan_static_release(panda(), q, PlannerOptions{});
    FAIL() << "no error";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("effector/finger"), std::string::npos) << err.what();
    EXPECT_NE(std::string(err.what()).find("static_release"), std::string::npos) << err.what();
  }
}
