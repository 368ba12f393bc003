// Pneumatic hand-tool (plugins/effector_pneumatic and its library throwkit_pneumatic): launch
// models (physics closed form, generic inverse, learned regression), throw log, IK for the static
// pose, the static-release planning path flown forward with an independent RK4 integration of the
// drag ODE, and the plugin's commands against its launch model.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/verifier.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_pneumatic/launch_model.hpp"
#include "throwkit_pneumatic/launcher.hpp"
#include "throwkit_pneumatic/throw_log.hpp"
#include "throwkit_pneumatic/tool.hpp"
#include "throwkit_pneumatic/tool_axis_ik.hpp"

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
std::string src(const std::string& rel) { return std::string(THROWKIT_SOURCE_DIR) + "/" + rel; }

PneumaticTool repo_tool() { return load_pneumatic_tool(src("tools/unipi_pneumatic_tool.yaml")); }

// A launch model that only defines exit_speed: exercises LaunchModel::pressure_for's generic
// scan + bisection against the physics model's closed form.
class GenericInverse : public LaunchModel {
 public:
  explicit GenericInverse(const PneumaticTool& t) : phys_(t) {}
  std::string name() const override { return "generic"; }
  double exit_speed(double p, const LaunchConditions& c) const override { return phys_.exit_speed(p, c); }

 private:
  PhysicsLaunchModel phys_;
};

// Independent flight: RK4 of a = -g e_z - k |v| v at step h until the centre descends through z_land.
Eigen::Vector3d fly_rk4(Eigen::Vector3d p, Eigen::Vector3d v, double k, double g, double z_land, double h) {
  auto acc = [&](const Eigen::Vector3d& u) { return Eigen::Vector3d(-k * u.norm() * u + Eigen::Vector3d(0, 0, -g)); };
  for (int i = 0; i < 2000000; ++i) {
    const Eigen::Vector3d a1 = acc(v), v2 = v + 0.5 * h * a1, a2 = acc(v2), v3 = v + 0.5 * h * a2, a3 = acc(v3),
                          v4 = v + h * a3, a4 = acc(v4);
    const Eigen::Vector3d pn = p + h / 6 * (v + 2 * v2 + 2 * v3 + v4);
    const Eigen::Vector3d vn = v + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
    if (pn.z() <= z_land && vn.z() < 0) return p + (pn - p) * ((p.z() - z_land) / (p.z() - pn.z()));
    p = pn;
    v = vn;
  }
  return Eigen::Vector3d::Constant(NAN);
}

bool plugins_available() {
  const auto aliases = PluginRegistry::instance().aliases("effector");
  return std::find(aliases.begin(), aliases.end(), "effector/pneumatic") != aliases.end();
}
}  // namespace

// ---------------------------------------------------------------------------------- tool YAML
TEST(PneumaticTool, LoadsTheRepoToolAndMapsVoltageLinearly) {
  const PneumaticTool t = repo_tool();
  EXPECT_DOUBLE_EQ(t.max_pressure_bar, 10.0);
  EXPECT_NEAR(t.cup_area, M_PI * 0.04 * 0.04 / 4, 1e-12);
  EXPECT_DOUBLE_EQ(t.voltage_for(0), 0.0);
  EXPECT_DOUBLE_EQ(t.voltage_for(5), 5.0);
  EXPECT_DOUBLE_EQ(t.voltage_for(10), 10.0);
  EXPECT_THROW(t.voltage_for(10.5), Error);
  EXPECT_THROW(t.voltage_for(-0.1), Error);
}

TEST(PneumaticTool, RejectsUnknownKeysAndBadValues) {
  auto load_text = [](const std::string& text) {
    return read_pneumatic_tool(YamlReader(YAML::Load(text), "tool.yaml"));
  };
  EXPECT_NO_THROW(load_text("cup_diameter: 0.03"));
  EXPECT_THROW(load_text("cup_diameter: 0.03\nnozzle: 2"), Error);
  EXPECT_THROW(load_text("cup_diameter: 0.03\ncup_area: 1e-3"), Error);
  EXPECT_THROW(load_text("efficiency: 1.5"), Error);
  EXPECT_THROW(load_text("valve_ms_range: [50, 20]"), Error);
  EXPECT_THROW(load_text("valve_ms_nominal: 500"), Error);
  try {
    load_text("valve_delay: {nominal: 0.01, min: 0.02, max: 0.03}");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tool.yaml"), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------------------ launch models
TEST(PneumaticLaunch, PhysicsMatchesTheImpulseFormulaAndInvertsExactly) {
  const PneumaticTool t = repo_tool();
  const PhysicsLaunchModel phys(t);
  const GenericInverse generic(t);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> up(0.1, 9.9), ut(0.02, 0.1), um(0.02, 0.3);
  for (int i = 0; i < 200; ++i) {
    const double p = up(rng);
    LaunchConditions c{ut(rng), 0.5, 0.3, um(rng)};
    const double v = phys.exit_speed(p, c);
    // impulse = pressure (Pa) * area * time * efficiency; exit speed = impulse / mass
    EXPECT_NEAR(v, p * 1e5 * t.cup_area * c.valve_s * t.efficiency / c.mass, 1e-12 * v)
        << "p " << p << " t " << c.valve_s << " m " << c.mass;
    const PressureSolution s = phys.pressure_for(v, c, t.max_pressure_bar);
    ASSERT_TRUE(s.in_range) << s.reason;
    EXPECT_NEAR(s.pressure_bar, p, 1e-10);
    const PressureSolution g = generic.pressure_for(v, c, t.max_pressure_bar);
    ASSERT_TRUE(g.in_range) << g.reason;
    EXPECT_NEAR(g.pressure_bar, p, 1e-8) << "generic inverse, p " << p;
  }
}

TEST(PneumaticLaunch, OutOfRangePressureNamesThePressureNeeded) {
  const PneumaticTool t = repo_tool();
  const PhysicsLaunchModel phys(t);
  LaunchConditions c{0.06, 0.5, 0.3, 0.14};
  const double v12 = phys.exit_speed(12.0, c);
  const PressureSolution s = phys.pressure_for(v12, c, t.max_pressure_bar);
  EXPECT_FALSE(s.in_range);
  EXPECT_NEAR(s.pressure_bar, 12.0, 1e-9);
  EXPECT_NE(s.reason.find("12.00 bar"), std::string::npos) << s.reason;
  EXPECT_NE(s.reason.find("10.0 bar"), std::string::npos) << s.reason;
  const PressureSolution g = GenericInverse(t).pressure_for(v12, c, t.max_pressure_bar);
  EXPECT_FALSE(g.in_range);
  EXPECT_NE(g.reason.find("12.00 bar"), std::string::npos) << g.reason;
  EXPECT_THROW(phys.pressure_for(-1.0, c, 10), Error);
  EXPECT_THROW(phys.pressure_for(NAN, c, 10), Error);
}

// Drag-free limit of the log's flight integrator against the projectile closed form.
TEST(PneumaticLog, DragFreeDistanceMatchesTheClosedForm) {
  for (double pitch : {0.0, 0.3, 0.7}) {
    const double h = 0.6, v = 3.0, g = 9.81;
    const double vx = v * std::cos(pitch), vz = v * std::sin(pitch);
    const double T = (vz + std::sqrt(vz * vz + 2 * g * h)) / g;
    EXPECT_NEAR(drag_flight_distance(h, v, pitch, 0.1, 1.0, 0.01, 0.0, g), vx * T, 1e-4) << "pitch " << pitch;
  }
  // Drag shortens the flight.
  EXPECT_LT(drag_flight_distance(0.6, 3.0, 0.5, 0.05, 1.05, 0.015, 1.204, 9.81),
            drag_flight_distance(0.6, 3.0, 0.5, 0.05, 1.05, 0.015, 0.0, 9.81) - 0.05);
}

TEST(PneumaticLog, ShippedLogIsLabelledSyntheticAndReadsBack) {
  const std::string f = src("data/pneumatic/synthetic_throw_log.csv");
  std::ifstream in(f);
  ASSERT_TRUE(in) << f;
  std::string first;
  std::getline(in, first);
  EXPECT_NE(first.find("SYNTHETIC"), std::string::npos) << first;
  const auto rows = read_throw_log(f);
  EXPECT_EQ(rows.size(), 240u);
  for (const auto& r : rows) {
    EXPECT_GE(r.pressure_bar, 2.0);
    EXPECT_LE(r.pressure_bar, 5.0);
    EXPECT_TRUE(std::isfinite(r.exit_speed) && std::isfinite(r.distance)) << "line " << r.line;
  }
  // Regenerating with the documented seed gives the same rows (the file is reproducible).
  const auto again = synthesize_throw_log(repo_tool(),
                                          {load_object_model(src("objects/pollen_filter.yaml")),
                                           load_object_model(src("objects/dishwasher_filter.yaml"))},
                                          SyntheticLogOptions{});
  ASSERT_EQ(again.size(), rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(again[i].object, rows[i].object);
    EXPECT_NEAR(again[i].exit_speed, rows[i].exit_speed, 1e-5) << "line " << rows[i].line;
    EXPECT_NEAR(again[i].distance, rows[i].distance, 1e-5) << "line " << rows[i].line;
  }
}

TEST(PneumaticLog, MalformedLogsAreErrorsNamingTheLine) {
  const fs::path dir = fs::temp_directory_path() / "throwkit_pneumatic_test";
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    const auto p = (dir / name).string();
    std::ofstream(p) << text;
    return p;
  };
  const std::string hdr = "object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,exit_speed_mps\n";
  EXPECT_NO_THROW(read_throw_log(write("ok.csv", hdr + "a,3,60,0.5,20,2.0\n")));
  try {
    read_throw_log(write("bad.csv", hdr + "a,3,60,0.5,20,2.0\na,x,60,0.5,20,2.0\n"));
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.csv:3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("pressure_bar"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_throw_log(write("nocol.csv", "object,pressure_bar,valve_ms,tool_height_m\n")), Error);
  EXPECT_THROW(read_throw_log(write("extra.csv", "object,pressure_bar,valve_ms,tool_height_m,tool_pitch_deg,"
                                                 "exit_speed_mps,colour\na,3,60,0.5,20,2,red\n")),
               Error);
  EXPECT_THROW(read_throw_log((dir / "missing.csv").string()), Error);
}

TEST(PneumaticLearned, TestErrorIsAtTheNoiseLevel) {
  const auto rows = read_throw_log(src("data/pneumatic/synthetic_throw_log.csv"));
  const double noise = SyntheticLogOptions{}.speed_noise;  // 0.05 m/s, the log's documented noise
  const PneumaticTool t = repo_tool();
  const PhysicsLaunchModel phys(t);
  for (const char* name : {"pollen_filter", "dishwasher_filter"}) {
    LearnedFitOptions fo;
    fo.object = name;
    const LearnedLaunchModel m = LearnedLaunchModel::fit(rows, fo, "synthetic log");
    const FitReport& r = m.report();
    std::printf("%s: train %d val %d test %d, lambda %g, RMSE train %.4f val %.4f test %.4f m/s (noise %.3f)\n",
                name, r.n_train, r.n_validation, r.n_test, r.lambda, r.rmse_train, r.rmse_validation, r.rmse_test,
                noise);
    EXPECT_EQ(r.n_train + r.n_validation + r.n_test, 120);
    EXPECT_GT(r.n_test, 10);
    // RMSE of 18 test residuals from a correct model: noise * sqrt(chi2_18 / 18), 99 % in [0.6, 1.45].
    EXPECT_GT(r.rmse_test, 0.6 * noise) << name;
    EXPECT_LT(r.rmse_test, 1.45 * noise) << name;
    // Its inverse agrees with the physics model (the log's truth) within the noise's effect.
    const double mass = load_object_model(src(std::string("objects/") + name + ".yaml")).mass;
    for (double p : {2.5, 3.5, 4.5}) {
      LaunchConditions c{0.07, 0.6, 20 * M_PI / 180, mass};
      const double v = phys.exit_speed(p, c);
      const PressureSolution s = m.pressure_for(v, c, t.max_pressure_bar);
      ASSERT_TRUE(s.in_range) << s.reason;
      const double dvdp = phys.exit_speed(1.0, c);
      EXPECT_NEAR(s.pressure_bar, p, 3 * noise / dvdp) << name << " p " << p;
    }
  }
}

TEST(PneumaticLearned, RejectsTooFewRowsAndDistanceModelsForPlanning) {
  const auto rows = read_throw_log(src("data/pneumatic/synthetic_throw_log.csv"));
  LearnedFitOptions fo;
  fo.object = "no_such_object";
  EXPECT_THROW(LearnedLaunchModel::fit(rows, fo), Error);
  fo.object = "pollen_filter";
  fo.target = "distance";
  const LearnedLaunchModel d = LearnedLaunchModel::fit(rows, fo);
  EXPECT_THROW(d.exit_speed(3.0, LaunchConditions{}), Error);
  fo.target = "height";
  EXPECT_THROW(LearnedLaunchModel::fit(rows, fo), Error);
}

// The learned model is a polynomial fitted on the log's pressures (2..5 bar in the shipped log):
// inverting it outside that range is refused (in_range = false, reason naming the range), while
// the physics model (the log's truth) says what the pressure would be.
TEST(PneumaticLearned, OutsideTheLogsPressureRangeIsRejectedNamingTheRange) {
  const auto rows = read_throw_log(src("data/pneumatic/synthetic_throw_log.csv"));
  const PneumaticTool t = repo_tool();
  const PhysicsLaunchModel phys(t);
  LearnedFitOptions fo;
  fo.object = "pollen_filter";
  const LearnedLaunchModel m = LearnedLaunchModel::fit(rows, fo, "synthetic log");
  const FitReport& r = m.report();
  // The range is the training rows' own: recompute it from the log independently of the split.
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& row : rows)
    if (row.object == "pollen_filter") lo = std::min(lo, row.pressure_bar), hi = std::max(hi, row.pressure_bar);
  EXPECT_GE(r.pressure_min, lo);
  EXPECT_LE(r.pressure_max, hi);
  EXPECT_LT(r.pressure_min, lo + 0.3);
  EXPECT_GT(r.pressure_max, hi - 0.3);
  const double mass = load_object_model(src("objects/pollen_filter.yaml")).mass;
  const LaunchConditions c{0.07, 0.6, 20 * M_PI / 180, mass};
  char range[64];
  std::snprintf(range, sizeof range, "[%.2f, %.2f] bar", r.pressure_min, r.pressure_max);
  for (double p : {0.5 * r.pressure_min, r.pressure_max + 1.5}) {
    const double v = phys.exit_speed(p, c);
    const PressureSolution s = m.pressure_for(v, c, t.max_pressure_bar);
    EXPECT_FALSE(s.in_range) << "p " << p << " -> " << s.pressure_bar;
    EXPECT_NE(s.reason.find(range), std::string::npos) << s.reason;
    EXPECT_NE(s.reason.find("throw log"), std::string::npos) << s.reason;
    std::printf("p %.2f bar (physics): %s\n", p, s.reason.c_str());
    // The physics model inverts the same speed without complaint (inside 0..10 bar).
    EXPECT_TRUE(phys.pressure_for(v, c, t.max_pressure_bar).in_range);
  }
  const double mid = 0.5 * (r.pressure_min + r.pressure_max);
  const PressureSolution s = m.pressure_for(phys.exit_speed(mid, c), c, t.max_pressure_bar);
  EXPECT_TRUE(s.in_range) << s.reason;
}

// -------------------------------------------------------------------------------------- IK
TEST(PneumaticIk, ReachesRandomToolAxisPosesCheckedByForwardKinematics) {
  const RobotModel m = load_robot_model(src("robots/panda/panda.urdf"), src("robots/panda/panda.limits.yaml"));
  RobotWorkspace ws(m);
  std::mt19937 rng(11);
  int solved = 0;
  const int trials = 40;
  const Eigen::VectorXd mid = 0.5 * (m.limits.q_min + m.limits.q_max);
  for (int k = 0; k < trials; ++k) {
    Eigen::VectorXd q(m.dof());
    for (int i = 0; i < m.dof(); ++i)
      q[i] = std::uniform_real_distribution<double>(m.limits.q_min[i] + 0.2, m.limits.q_max[i] - 0.2)(rng);
    const Eigen::Isometry3d T = forward_kinematics(m, ws, q);
    const Eigen::Vector3d axis = T.linear().col(2), point = T.translation() + 0.15 * axis;
    ToolAxisIk ik;
    for (const Eigen::VectorXd& seed : {mid, Eigen::VectorXd(q + Eigen::VectorXd::Constant(m.dof(), 0.3))}) {
      ik = solve_tool_axis_ik(m, ws, point, axis, 0.15, seed);
      if (ik.ok) break;
    }
    if (!ik.ok) continue;
    ++solved;
    const Eigen::Isometry3d S = forward_kinematics(m, ws, ik.q);
    EXPECT_LT((S.translation() + 0.15 * S.linear().col(2) - point).norm(), 1e-5) << "trial " << k;
    EXPECT_GT(S.linear().col(2).dot(axis), std::cos(1e-4)) << "trial " << k;
    for (int i = 0; i < m.dof(); ++i) {
      EXPECT_GE(ik.q[i], m.limits.q_min[i]);
      EXPECT_LE(ik.q[i], m.limits.q_max[i]);
    }
  }
  EXPECT_GE(solved, trials * 3 / 4) << solved << " of " << trials;
}

// ------------------------------------------------------------------------------- planning
namespace {
struct Planned {
  std::shared_ptr<Setup> setup;
  ThrowPlan plan;
};

Planned plan_config(const std::string& config, const std::string& effector_params = "") {
  Planned r;
  Config cfg = load_config(src(config));
  if (!effector_params.empty()) cfg.effector.params = YAML::Load(effector_params);
  r.setup = make_setup(cfg, SetupOptions{.build_brt = false, .progress = false});
  PlannerOptions po;
  const ThrowQuery q = [&] {
    ThrowQuery qq;
    qq.box = cfg.env.box;
    qq.box.center = *cfg.default_target;
    qq.current = JointState::zeros(r.setup->robot.total_dof());
    qq.current.q.head(r.setup->robot.dof()) = 0.5 * (r.setup->robot.limits.q_min + r.setup->robot.limits.q_max);
    return qq;
  }();
  r.plan = r.setup->effector->plan_static_release(*r.setup, q, po);
  return r;
}
}  // namespace

class PneumaticPlan : public ::testing::TestWithParam<const char*> {};

// The planned launch, flown forward with an independent RK4 of the drag ODE (step 0.1 ms), lands in
// the box opening shrunk by the object's half size; the pressure is in range and reproduces the
// exit speed through the impulse formula; the arm is still at release along the tool axis.
TEST_P(PneumaticPlan, LandsInTheBoxWithAnInRangePressure) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  Planned r = plan_config(GetParam());
  const throwkit::Setup& s = *r.setup;
  const ThrowPlan& p = r.plan;
  ASSERT_TRUE(p.feasible) << p.reason;
  EXPECT_EQ(p.status, PlanStatus::ok);
  const PneumaticTool t = repo_tool();
  EXPECT_EQ(p.command.kind, "pneumatic_push");
  EXPECT_GE(p.command.pressure_bar, 0.0);
  EXPECT_LE(p.command.pressure_bar, t.max_pressure_bar);
  EXPECT_GE(p.command.valve_ms, t.valve_ms_min);
  EXPECT_LE(p.command.valve_ms, t.valve_ms_max);
  ASSERT_EQ(p.command.tool_pose.size(), 6);
  const double v_formula =
      p.command.pressure_bar * 1e5 * t.cup_area * p.command.valve_ms * 1e-3 * t.efficiency / s.object.mass;
  EXPECT_NEAR(p.release.velocity.norm(), v_formula, 1e-6);
  // Static at release: velocity zero from arrival on; the exit velocity is along the tool axis.
  const JointState at = p.trajectory.state_at(p.release.time);
  EXPECT_LT(at.qd.cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE(p.trajectory.target_time(), p.release.time);
  EXPECT_GE(p.trajectory.duration(), p.release.time + p.command.valve_ms * 1e-3);
  RobotWorkspace ws(s.robot);
  const Eigen::Isometry3d T = forward_kinematics(s.robot, ws, at.q.head(s.robot.dof()));
  EXPECT_GT(T.linear().col(2).dot(p.release.velocity.normalized()), std::cos(1e-3));
  const Eigen::Vector3d cup = T.translation() + t.length * T.linear().col(2);
  EXPECT_LT((cup - p.command.tool_pose.head<3>()).norm(), 1e-9);
  const Eigen::Vector3d obj = (T * Eigen::Translation3d(0, 0, t.length) * s.object.grasp).translation();
  EXPECT_LT((obj - p.release.position).norm(), 1e-9);
  // Independent verification of limits.
  VerifyOptions vo;
  vo.payload_mass = s.object.mass;
  const auto viol = verify(p.trajectory, s.robot, vo);
  EXPECT_FALSE(viol) << (viol ? viol->message() : "");
  // Independent flight.
  const ObjectModel& o = s.object;
  const double k = s.config.env.air_density * o.drag_coefficient * o.reference_area / (2 * o.mass);
  const Eigen::Vector3d land = fly_rk4(p.release.position, p.release.velocity, k, s.config.env.gravity,
                                       p.box.center.z(), 1e-4);
  const Eigen::Vector2d d = land.head<2>() - p.box.center.head<2>();
  const double cy = std::cos(p.box.yaw), sy = std::sin(p.box.yaw);
  const double dx = cy * d.x() + sy * d.y(), dy = -sy * d.x() + cy * d.y();
  std::printf("%s: %.3f bar, valve %.0f ms, exit %.3f m/s at pitch %.1f deg from (%.3f, %.3f, %.3f); "
              "RK4 landing (%.4f, %.4f), miss %.4f m; arrival %.3f s\n",
              GetParam(), p.command.pressure_bar, p.command.valve_ms, p.release.velocity.norm(),
              p.candidate.gamma * 180 / M_PI, p.release.position.x(), p.release.position.y(), p.release.position.z(),
              land.x(), land.y(), d.norm(), p.trajectory.target_time());
  EXPECT_LE(std::abs(dx), 0.5 * p.box.size.x() - o.half_size()) << land.transpose();
  EXPECT_LE(std::abs(dy), 0.5 * p.box.size.y() - o.half_size()) << land.transpose();
  EXPECT_LT(d.norm(), 0.01) << "aimed at the centre";
  EXPECT_GT(p.release.position.head<2>().norm(), 0.3);
  EXPECT_GT(p.box.center.head<2>().norm(), 1.65);  // 0.85 m beyond the 0.855 m reach
}

INSTANTIATE_TEST_SUITE_P(Configs, PneumaticPlan,
                         ::testing::Values("configs/panda_pneumatic_pollen.yaml",
                                           "configs/panda_pneumatic_dishwasher.yaml"),
                         [](const auto& info) {
                           return std::string(info.param).find("pollen") != std::string::npos ? "pollen"
                                                                                               : "dishwasher";
                         });

// The tool's flight is the setup's flight plugin: the plan's predicted landing is its release
// state flown by setup.flight (exactly), and a drag-free flight plugin changes the launch (less
// exit speed for the same target) while landing the object just as well in the box.
TEST(PneumaticPlanFlight, FliesWithTheConfiguredFlightModel) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  double speed[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    Config cfg = load_config(src("configs/panda_pneumatic_dishwasher.yaml"));
    if (k == 1) cfg.flight = PluginSpec{"flight/gravity", YAML::Node(), cfg.file + ": plugins.flight"};
    auto s = make_setup(cfg, SetupOptions{.build_brt = false, .progress = false});
    ThrowQuery q;
    q.box = cfg.env.box;
    q.box.center = *cfg.default_target;
    q.current = JointState::zeros(s->robot.total_dof());
    q.current.q = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
    const ThrowPlan p = s->effector->plan_static_release(*s, q, PlannerOptions{});
    ASSERT_TRUE(p.feasible) << cfg.flight.alias << ": " << p.reason;
    const LandingCheck lc = check_landing(*s->flight, s->object, p.box, p.release.position, p.release.velocity);
    EXPECT_TRUE(lc.in_box) << cfg.flight.alias;
    EXPECT_EQ(lc.landing, p.predicted_landing) << cfg.flight.alias;
    EXPECT_LT((lc.landing.head<2>() - p.box.center.head<2>()).norm(), 0.01) << cfg.flight.alias;
    speed[k] = p.release.velocity.norm();
  }
  std::printf("exit speed with flight/drag %.4f m/s, flight/gravity %.4f m/s\n", speed[0], speed[1]);
  EXPECT_GT(speed[0], speed[1] + 0.05) << "air drag needs a faster launch";
}

TEST(PneumaticPlanLearned, LearnedModelPlansWithinTheLogsNoise) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  const std::string log = src("data/pneumatic/synthetic_throw_log.csv");
  Planned r = plan_config("configs/panda_pneumatic_dishwasher.yaml",
                          "{tool: " + src("tools/unipi_pneumatic_tool.yaml") + ", launch_model: learned, log: " + log + "}");
  ASSERT_TRUE(r.plan.feasible) << r.plan.reason;
  // The learned pressure, pushed through the true (physics) model, gives nearly the planned speed.
  const PneumaticTool t = repo_tool();
  LaunchConditions c{r.plan.command.valve_ms * 1e-3, 0.5, r.plan.candidate.gamma, r.setup->object.mass};
  const double v_true = PhysicsLaunchModel(t).exit_speed(r.plan.command.pressure_bar, c);
  EXPECT_NEAR(v_true, r.plan.release.velocity.norm(), 3 * 0.05) << "learned vs physics";
  EXPECT_GE(r.plan.command.pressure_bar, 0);
  EXPECT_LE(r.plan.command.pressure_bar, 10);
  // ... and lies within the pressures of the log (the model is not extrapolated).
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& row : read_throw_log(log))
    if (row.object == "dishwasher_filter") lo = std::min(lo, row.pressure_bar), hi = std::max(hi, row.pressure_bar);
  EXPECT_GE(r.plan.command.pressure_bar, lo - 1e-6);
  EXPECT_LE(r.plan.command.pressure_bar, hi + 1e-6);
}

TEST(PneumaticPlanLimits, TooWeakToolIsInfeasibleNamingThePressure) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  const fs::path f = fs::temp_directory_path() / "throwkit_weak_tool.yaml";
  std::ofstream(f) << "max_pressure_bar: 0.3\nvalve_ms_range: [50, 60]\nvalve_ms_nominal: 60\n";
  Planned r = plan_config("configs/panda_pneumatic_dishwasher.yaml", "{tool: " + f.string() + "}");
  EXPECT_FALSE(r.plan.feasible);
  EXPECT_EQ(r.plan.status, PlanStatus::no_candidate) << to_string(r.plan.status);
  EXPECT_NE(r.plan.reason.find("bar"), std::string::npos) << r.plan.reason;
  EXPECT_NE(r.plan.reason.find("0.3 bar"), std::string::npos) << r.plan.reason;
  std::printf("reason: %s\n", r.plan.reason.c_str());
}

// Targets out of the tool's range: too far for any exit speed searched (drag caps the range), or
// closer than every pose of the grid (a too weak tool: TooWeakToolIsInfeasibleNamingThePressure).
// No pose gives an in-range launch: no_candidate, with a reason saying why.
TEST(PneumaticPlanLimits, OutOfRangeTargetsHaveNoCandidate) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  Config cfg = load_config(src("configs/panda_pneumatic_pollen.yaml"));
  auto s = make_setup(cfg, SetupOptions{.build_brt = false, .progress = false});
  ThrowQuery q;
  q.box = cfg.env.box;
  q.current = JointState::zeros(s->robot.total_dof());
  q.current.q = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
  q.box.center = Eigen::Vector3d(25.0, 2.0, -0.2);
  const ThrowPlan far = s->effector->plan_static_release(*s, q, PlannerOptions{});
  EXPECT_FALSE(far.feasible);
  EXPECT_EQ(far.status, PlanStatus::no_candidate) << to_string(far.status) << ": " << far.reason;
  EXPECT_NE(far.reason.find("no static tool pose gives an in-range launch"), std::string::npos) << far.reason;
  EXPECT_NE(far.reason.find("cannot reach it"), std::string::npos) << far.reason;
  q.box.center = Eigen::Vector3d(0.2, 0.1, -0.2);
  const ThrowPlan near = s->effector->plan_static_release(*s, q, PlannerOptions{});
  EXPECT_FALSE(near.feasible);
  EXPECT_EQ(near.status, PlanStatus::no_candidate) << to_string(near.status) << ": " << near.reason;
  EXPECT_NE(near.reason.find("behind every pose"), std::string::npos) << near.reason;
  std::printf("far: %s\nnear: %s\n", far.reason.c_str(), near.reason.c_str());
}

// The checked entry point refuses malformed input before planning, naming what is wrong.
TEST(PneumaticPlanInput, PlanStaticReleaseRefusesBadInput) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  Config cfg = load_config(src("configs/panda_pneumatic_dishwasher.yaml"));
  auto s = make_setup(cfg, SetupOptions{.build_brt = false, .progress = false});
  const EndEffector& e = *s->effector;
  ThrowQuery q;
  q.box = cfg.env.box;
  q.box.center = *cfg.default_target;
  q.current = JointState::zeros(s->robot.total_dof());
  q.current.q = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
  const PlannerOptions po;
  auto refuses = [&](const ThrowQuery& qq, const PlannerOptions& o, const char* what, const char* word,
                     const throwkit::Setup* setup = nullptr) {
    try {
      e.plan_static_release(setup ? *setup : *s, qq, o);
      ADD_FAILURE() << what << ": no error";
    } catch (const Error& err) {
      EXPECT_NE(std::string(err.what()).find("effector/pneumatic"), std::string::npos) << what << ": " << err.what();
      EXPECT_NE(std::string(err.what()).find(word), std::string::npos) << what << ": " << err.what();
    }
  };
  ThrowQuery bad = q;
  bad.box.center.x() = NAN;
  refuses(bad, po, "NaN box centre", "target box centre");
  bad = q;
  bad.box.size.x() = 0;
  refuses(bad, po, "empty box", "box size");
  bad = q;
  bad.current.q = Eigen::VectorXd::Zero(3);
  refuses(bad, po, "wrong DoF count", "3 joint positions");
  bad = q;
  bad.current.qd = Eigen::VectorXd::Zero(2);
  refuses(bad, po, "wrong velocity count", "2 joint velocities");
  PlannerOptions o = po;
  o.dt = 0;
  refuses(q, o, "dt = 0", "dt");
  o = po;
  o.max_trajectories = 0;
  refuses(q, o, "max_trajectories = 0", "max_trajectories");
  o = po;
  o.landing_tolerance = INFINITY;
  refuses(q, o, "infinite landing tolerance", "landing_tolerance");
  auto no_traj = make_setup(cfg, SetupOptions{.load_plugins = false, .progress = false});
  refuses(q, po, "no trajectory plugin", "trajectory", no_traj.get());
  // The valid query plans.
  EXPECT_TRUE(e.plan_static_release(*s, q, po).feasible);
}

// Every motion reaches the checking plugins and collides (a mounting-surface clearance no pose
// keeps): the furthest stage reached is the check, so none_collision_free, with the FCL tally.
TEST(PneumaticPlanLimits, EveryPoseCollidingIsNoneCollisionFree) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  Config cfg = load_config(src("configs/panda_pneumatic_dishwasher.yaml"));
  cfg.env.mounting.clearance = 0.5;
  auto s = make_setup(cfg, SetupOptions{.build_brt = false, .progress = false});
  ThrowQuery q;
  q.box = cfg.env.box;
  q.box.center = *cfg.default_target;
  q.current = JointState::zeros(s->robot.total_dof());
  q.current.q = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
  const ThrowPlan p = s->effector->plan_static_release(*s, q, PlannerOptions{});
  EXPECT_FALSE(p.feasible);
  EXPECT_EQ(p.status, PlanStatus::none_collision_free) << to_string(p.status) << ": " << p.reason;
  EXPECT_NE(p.reason.find("none verified"), std::string::npos) << p.reason;
  EXPECT_NE(p.reason.find("rejected by feasibility/fcl"), std::string::npos) << p.reason;
  std::printf("reason: %s\n", p.reason.c_str());
}

// ------------------------------------------------------------------------------- plugin
TEST(PneumaticEffectorPlugin, RejectsMovingArmsOffAxisAndOutOfRangeRequests) {
  if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
  Config cfg = load_config(src("configs/panda_pneumatic_dishwasher.yaml"));
  auto s = make_setup(cfg, SetupOptions{.load_plugins = false, .progress = false});
  auto e = PluginRegistry::instance().create<EndEffector>("effector/pneumatic");
  EXPECT_THROW(e->configure(s->ctx, YamlReader(YAML::Load("{nozzle: 1}"), "t.yaml", "params")), Error);
  EXPECT_THROW(e->configure(s->ctx, YamlReader(YAML::Load("{launch_model: learned}"), "t.yaml", "params")), Error);
  EXPECT_THROW(e->configure(s->ctx, YamlReader(YAML::Load("{launch_model: magic}"), "t.yaml", "params")), Error);
  e->configure(s->ctx, YamlReader(YAML::Node(), "t.yaml", "params"));
  EXPECT_TRUE(e->capabilities().static_release);
  EXPECT_FALSE(e->capabilities().moving_release);
  // The plugin's model, read from the same (default) params by the tool's library.
  const PneumaticLauncher launcher(YamlReader(YAML::Node(), "t.yaml", "params"), s->ctx);
  const PneumaticLauncher* pe = &launcher;
  RobotWorkspace ws(s->robot);
  const Eigen::VectorXd q = 0.5 * (s->robot.limits.q_min + s->robot.limits.q_max);
  const Eigen::Isometry3d T = forward_kinematics(s->robot, ws, q);
  ThrowCandidate c;
  c.q = q;
  c.qd = Eigen::VectorXd::Zero(7);
  const double v4 = PhysicsLaunchModel(pe->tool()).exit_speed(4.0, {0.06, 0.5, 0, s->object.mass});
  c.release_velocity = v4 * T.linear().col(2);
  const ReleaseCommand cmd = e->release_command(1.0, c);
  EXPECT_EQ(cmd.kind, "pneumatic_push");
  EXPECT_NEAR(cmd.pressure_bar, 4.0, 1e-9);
  EXPECT_DOUBLE_EQ(cmd.valve_ms, pe->tool().valve_ms_nominal);
  EXPECT_NEAR(cmd.command_time + cmd.expected_delay, 1.0, 1e-12);
  EXPECT_EQ(pe->push_command(1.0, c, pe->tool().valve_ms_nominal).pressure_bar, cmd.pressure_bar);
  EXPECT_NEAR(pe->push_command(1.0, c, 30.0).pressure_bar, 8.0, 1e-9);  // half the time, twice the pressure
  EXPECT_THROW(pe->push_command(1.0, c, 5.0), Error);                  // valve time outside the range
  // Needs 12 bar: error naming it.
  ThrowCandidate far = c;
  far.release_velocity *= 3.0;
  try {
    e->release_command(1.0, far);
    FAIL() << "no error for 12 bar";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("12.00 bar"), std::string::npos) << err.what();
  }
  ThrowCandidate moving = c;
  moving.qd[3] = 0.1;
  EXPECT_THROW(e->release_command(1.0, moving), Error);
  ThrowCandidate off = c;
  off.release_velocity = v4 * T.linear().col(0);
  EXPECT_THROW(e->release_command(1.0, off), Error);
}

// ------------------------------------------------------------ plugin against its launch model
// effector/pneumatic as the conformance spec configures it (dishwasher filter setup, the repo
// tool, physics launch model), against the library's model read from the same params: commands
// reproduce the exit speed through the model, with pressure, voltage, valve time and delays
// inside the tool's declared ranges; out-of-range requests are throwkit::Errors.
namespace {
class PneumaticEffectorModel : public ::testing::Test {
 protected:
  std::shared_ptr<throwkit::Setup> s;
  std::shared_ptr<EndEffector> e;
  std::unique_ptr<PneumaticLauncher> pe;
  void SetUp() override {
    if (!plugins_available()) GTEST_SKIP() << "effector/pneumatic plugin not built";
    s = make_setup(load_config(src("configs/panda_pneumatic_dishwasher.yaml")),
                   SetupOptions{.load_plugins = false, .progress = false});
    const YamlReader params(YAML::Load("{tool: " + src("tools/unipi_pneumatic_tool.yaml") + ", launch_model: physics}"),
                            "spec.yaml", "params");
    e = PluginRegistry::instance().create<EndEffector>("effector/pneumatic");
    e->configure(s->ctx, params);
    pe = std::make_unique<PneumaticLauncher>(params, s->ctx);
  }
  // A still candidate at the limits midpoint with exit speed `v` along the tool axis.
  ThrowCandidate candidate(double v) const {
    const RobotModel& m = s->robot;
    RobotWorkspace ws(m);
    ThrowCandidate c;
    c.q = Eigen::VectorXd::Zero(m.total_dof());
    c.q.head(m.dof()) = 0.5 * (m.limits.q_min + m.limits.q_max);
    c.qd = Eigen::VectorXd::Zero(m.total_dof());
    const Eigen::Isometry3d T = forward_kinematics(m, ws, c.q.head(m.dof()));
    const Eigen::Vector3d z = T.linear().col(2);
    c.release_position = (T * Eigen::Translation3d(0, 0, pe->tool().length) * s->object.grasp).translation();
    c.release_velocity = v * z;
    c.predicted_landing = Eigen::Vector3d(1.5, 0, -0.2);
    c.gamma = std::atan2(z.z(), z.head<2>().norm());
    return c;
  }
  LaunchConditions conditions(const ThrowCandidate& c, double valve_ms) const {
    const Eigen::Vector3d z = c.release_velocity.normalized();
    RobotWorkspace ws(s->robot);
    const Eigen::Isometry3d T = forward_kinematics(s->robot, ws, c.q.head(s->robot.dof()));
    const Eigen::Vector3d cup = T.translation() + pe->tool().length * T.linear().col(2);
    return {valve_ms * 1e-3, cup.z() - c.predicted_landing.z(), std::atan2(z.z(), z.head<2>().norm()),
            s->object.mass};
  }
};
}  // namespace

TEST_F(PneumaticEffectorModel, DelaysAreTheTools) {
  EXPECT_FALSE(e->capabilities().moving_release) << "a static release does not release while moving";
  const PneumaticTool& t = pe->tool();
  EXPECT_NO_THROW(t.validate("tool of effector/pneumatic"));
  double nom, lo, hi;
  e->delay_window(nom, lo, hi);
  EXPECT_DOUBLE_EQ(nom, t.delay_nominal);
  EXPECT_DOUBLE_EQ(lo, t.delay_min);
  EXPECT_DOUBLE_EQ(hi, t.delay_max);
}

TEST_F(PneumaticEffectorModel, PushReproducesTheExitSpeedWithinRanges) {
  const PneumaticTool& t = pe->tool();
  const LaunchModel& lm = pe->launch_model();
  for (double share : {0.1, 0.35, 0.6, 0.9}) {
    ThrowCandidate c = candidate(1.0);
    const double valve = t.valve_ms_nominal;
    const double v = lm.exit_speed(share * t.max_pressure_bar, conditions(c, valve));
    ASSERT_GT(v, 0) << "launch model gives no speed at " << share * t.max_pressure_bar << " bar";
    c.release_velocity *= v;
    const double t_rel = 2.0;
    const ReleaseCommand cmd = e->release_command(t_rel, c);
    EXPECT_EQ(cmd.kind, "pneumatic_push");
    EXPECT_NEAR(cmd.command_time + cmd.expected_delay, t_rel, 1e-12);
    EXPECT_GE(cmd.expected_delay, cmd.delay_min);
    EXPECT_LE(cmd.expected_delay, cmd.delay_max);
    EXPECT_GE(cmd.pressure_bar, 0);
    EXPECT_LE(cmd.pressure_bar, t.max_pressure_bar);
    EXPECT_DOUBLE_EQ(cmd.valve_ms, valve);
    EXPECT_NEAR(lm.exit_speed(cmd.pressure_bar, conditions(c, valve)), v, 1e-6 * std::max(1.0, v))
        << "share " << share;
    const double volt = t.voltage_for(cmd.pressure_bar);
    EXPECT_GE(volt, std::min(t.voltage_min, t.voltage_max) - 1e-12);
    EXPECT_LE(volt, std::max(t.voltage_min, t.voltage_max) + 1e-12);
    ASSERT_EQ(cmd.tool_pose.size(), 6);
    EXPECT_TRUE(cmd.tool_pose.allFinite());
    // Another valve time within the range: the same exit speed, consistent with the model.
    const double valve2 = 0.5 * (t.valve_ms_min + t.valve_ms_max);
    try {
      const ReleaseCommand c2 = pe->push_command(t_rel, c, valve2);
      EXPECT_DOUBLE_EQ(c2.valve_ms, valve2);
      EXPECT_NEAR(lm.exit_speed(c2.pressure_bar, conditions(c, valve2)), v, 1e-6 * std::max(1.0, v));
    } catch (const Error& err) {
      // Only allowed when that valve time needs an out-of-range pressure.
      EXPECT_NE(std::string(err.what()).find("bar"), std::string::npos) << err.what();
    }
  }
}

TEST_F(PneumaticEffectorModel, RejectsOutOfRangeRequests) {
  const PneumaticTool& t = pe->tool();
  ThrowCandidate c = candidate(1.0);
  const double v_max = pe->launch_model().exit_speed(t.max_pressure_bar, conditions(c, t.valve_ms_nominal));
  c.release_velocity *= 1.3 * v_max;
  try {
    e->release_command(1.0, c);
    ADD_FAILURE() << "an exit speed 1.3 x the maximum was accepted";
  } catch (const Error& err) {
    EXPECT_NE(std::string(err.what()).find("bar"), std::string::npos) << "should name the pressure: " << err.what();
  }
  ThrowCandidate moving = candidate(0.5 * v_max);
  moving.qd[0] = 0.2;
  EXPECT_THROW(e->release_command(1.0, moving), Error) << "a static release must refuse a moving arm";
  ThrowCandidate ok = candidate(0.5 * v_max);
  EXPECT_THROW(pe->push_command(1.0, ok, t.valve_ms_max * 1.5 + 1), Error);
  EXPECT_THROW(pe->push_command(1.0, ok, t.valve_ms_min * 0.5), Error);
  EXPECT_THROW(pe->push_command(-1.0, ok, t.valve_ms_nominal), Error);
}
