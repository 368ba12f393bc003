// Pneumatic throws of D4.5 section 3.3 in MuJoCo (sim/mujoco, independent of throwkit's flight
// models): the pollen and dishwasher filters thrown 0.85 m beyond the Panda's reach. Plans come
// from the effector's plan_static_release; the simulator carries the object on the tool's cup (pneumatic_object).
// Reports the landing error per object, nominal and under seeded perturbations (mass +-5 %,
// drag x0.8..1.2); asserts the nominal throws land in the box.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit_pneumatic/tool.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/simulator.hpp"

using namespace throwkit;

namespace {
std::string src(const std::string& rel) { return std::string(THROWKIT_SOURCE_DIR) + "/" + rel; }
bool has(const std::string& kind, const std::string& alias) {
  const auto a = PluginRegistry::instance().aliases(kind);
  return std::find(a.begin(), a.end(), alias) != a.end();
}
}  // namespace

class PneumaticSim : public ::testing::TestWithParam<const char*> {};

TEST_P(PneumaticSim, LandsInTheBoxInMujoco) {
  if (!has("effector", "effector/pneumatic")) GTEST_SKIP() << "effector/pneumatic not built";
  if (!has("sim", "sim/mujoco")) GTEST_SKIP() << "sim/mujoco not built (MuJoCo not found at configure time)";
  Config cfg = load_config(src(GetParam()));
  auto setup = make_setup(cfg, SetupOptions{.build_brt = false, .progress = false});
  ThrowQuery q;
  q.box = cfg.env.box;
  q.box.center = *cfg.default_target;
  q.current = JointState::zeros(setup->robot.total_dof());
  q.current.q = 0.5 * (setup->robot.limits.q_min + setup->robot.limits.q_max);
  const ThrowPlan plan = setup->effector->plan_static_release(*setup, q, PlannerOptions{});
  ASSERT_TRUE(plan.feasible) << plan.reason;
  const ObjectModel on_cup = pneumatic_object(setup->object, pneumatic_tool_of(*setup));
  PluginContext ctx = setup->ctx;
  ctx.object = &on_cup;
  auto sim = PluginRegistry::instance().create<Simulator>("sim/mujoco");
  sim->configure(ctx, YamlReader(YAML::Node(), "test", "params"));
  const SimOutcome nominal = sim->simulate(plan);
  ASSERT_TRUE(nominal.ok) << nominal.reason;
  std::printf("%s: %.2f bar, %.0f ms; MuJoCo landing (%.3f, %.3f), error %.3f m, in box %d; planned (%.3f, %.3f)\n",
              setup->object.name.c_str(), plan.command.pressure_bar, plan.command.valve_ms, nominal.landing.x(),
              nominal.landing.y(), nominal.landing_error, nominal.in_box, plan.predicted_landing.x(),
              plan.predicted_landing.y());
  EXPECT_TRUE(nominal.in_box) << nominal.reason << " landing error " << nominal.landing_error;
  EXPECT_LT(nominal.landing_error, 0.15) << "D4.5 reports a maximum error of 15 cm";
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> um(0.95, 1.05), ud(0.8, 1.2);
  double worst = 0, sum = 0;
  int in = 0;
  const int trials = 6;
  for (int k = 0; k < trials; ++k) {
    SimPerturbation p;
    p.mass_scale = um(rng);
    p.drag_scale = ud(rng);
    const SimOutcome o = sim->simulate(plan, p);
    ASSERT_TRUE(o.ok) << o.reason;
    worst = std::max(worst, o.landing_error);
    sum += o.landing_error;
    in += o.in_box;
  }
  std::printf("%s perturbed (mass x0.95..1.05, drag x0.8..1.2, %d trials, seed 21): mean error %.3f m, max %.3f m, "
              "%d/%d in box\n",
              setup->object.name.c_str(), trials, sum / trials, worst, in, trials);
}

INSTANTIATE_TEST_SUITE_P(Objects, PneumaticSim,
                         ::testing::Values("configs/panda_pneumatic_pollen.yaml",
                                           "configs/panda_pneumatic_dishwasher.yaml"),
                         [](const auto& info) {
                           return std::string(info.param).find("pollen") != std::string::npos ? "pollen"
                                                                                               : "dishwasher";
                         });
