// `throwkit sequence` (throwkit_apps/sequence.hpp): the example poses file gives a feasible pick-and-throw
// sequence; every step passes the verifier and an independent FCL distance check at 2 ms samples
// (built here from the robot's collision primitives, not the planner's checker); steps are
// continuous and at rest where they meet; valve commands are in order; malformed poses files are
// errors naming the file and key; an unreachable pose is infeasible and named.
#include <fcl/fcl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "throwkit/config.hpp"
#include "throwkit/error.hpp"
#include "throwkit_pneumatic/tool.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/verifier.hpp"
#include "throwkit_apps/sequence.hpp"

namespace fs = std::filesystem;
using namespace throwkit;

namespace {

const std::string kConfig = std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_pneumatic_pollen.yaml";
const std::string kPoses = std::string(THROWKIT_SOURCE_DIR) + "/configs/pneumatic_sequence_poses.yaml";

struct Fixture {
  std::shared_ptr<Setup> setup;
  SequencePoses poses;
  SequenceResult result;
};

Fixture& fixture() {
  static Fixture* f = [] {
    auto* x = new Fixture;
    x->setup = make_setup(load_config(kConfig), SetupOptions{.progress = false});
    x->poses = load_sequence_poses(kPoses, x->setup->robot.dof());
    x->result = plan_sequence(*x->setup, x->poses);
    return x;
  }();
  return *f;
}

std::string write_temp(const std::string& name, const std::string& text) {
  const fs::path dir = fs::temp_directory_path() / "throwkit_test_sequence";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  std::ofstream(p) << text;
  return p.string();
}

// The example file with one line replaced (the first line containing `what`).
std::string example_with(const std::string& what, const std::string& replacement) {
  std::ifstream in(kPoses);
  std::string text, line;
  bool done = false;
  while (std::getline(in, line)) {
    if (!done && line.find(what) != std::string::npos) {
      line = replacement;
      done = true;
    }
    text += line + "\n";
  }
  EXPECT_TRUE(done) << what;
  return text;
}

// ---- independent collision geometry (FCL directly from the model's primitives)
using GeomPtr = std::shared_ptr<fcl::CollisionGeometryd>;
GeomPtr geom_of(const CollisionPrimitive& c) {
  switch (c.type) {
    case CollisionPrimitive::Type::Sphere: return std::make_shared<fcl::Sphered>(c.radius);
    case CollisionPrimitive::Type::Cylinder: return std::make_shared<fcl::Cylinderd>(c.radius, c.length);
    case CollisionPrimitive::Type::Box: return std::make_shared<fcl::Boxd>(c.box.x(), c.box.y(), c.box.z());
  }
  return nullptr;
}
fcl::Transform3d tf(const Eigen::Isometry3d& T) {
  fcl::Transform3d F = fcl::Transform3d::Identity();
  F.linear() = T.linear();
  F.translation() = T.translation();
  return F;
}
double dist(const fcl::CollisionGeometryd* a, const Eigen::Isometry3d& Ta, const fcl::CollisionGeometryd* b,
            const Eigen::Isometry3d& Tb) {
  fcl::CollisionRequestd crq;
  fcl::CollisionResultd crs;
  fcl::collide(a, tf(Ta), b, tf(Tb), crq, crs);
  if (crs.isCollision()) return -1.0;
  fcl::DistanceRequestd rq;
  rq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd rs;
  return fcl::distance(a, tf(Ta), b, tf(Tb), rq, rs);
}

struct Part {
  std::string name;
  int body;  // -1 base, 0..n-1 arm bodies, n: tool, n+1: object (both carried by body n-1)
  GeomPtr g;
  Eigen::Isometry3d origin;
};

}  // namespace

TEST(Sequence, ExampleIsFeasibleWithAllSteps) {
  const auto& r = fixture().result;
  ASSERT_TRUE(r.feasible) << r.reason;
  const std::vector<std::string> names = {"reach_tool", "approach_tool", "grasp_tool", "retreat_tool", "reach_object",
                                          "approach_object", "pick", "lift", "move_to_throw", "launch"};
  ASSERT_EQ(r.steps.size(), names.size());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(r.steps[i].name, names[i]);
  std::printf("sequence total %.3f s\n", r.total_time);
  for (const auto& s : r.steps)
    std::printf("  %-16s %.3f -> %.3f s, %zu waypoints, OMPL %.1f ms, retimes %d, limit scale %.2f\n", s.name.c_str(),
                s.t_start, s.t_end, s.waypoints.size(), 1e3 * s.plan_seconds, s.retimes, s.limit_scale);
  EXPECT_TRUE(r.throw_plan.feasible);
  EXPECT_NEAR(r.total_time, r.steps.back().t_end, 1e-12);
}

TEST(Sequence, PosesReachedAsGiven) {
  // Forward kinematics of the step end configurations against the poses file (independent of IK).
  auto& f = fixture();
  ASSERT_TRUE(f.result.feasible) << f.result.reason;
  const RobotModel& m = f.setup->robot;
  RobotWorkspace ws(m);
  auto end_q = [&](const std::string& name) {
    for (const auto& s : f.result.steps)
      if (s.name == name) return s.trajectory.state_at(s.trajectory.duration()).q;
    ADD_FAILURE() << name;
    return Eigen::VectorXd();
  };
  const Eigen::Isometry3d Tt = forward_kinematics(m, ws, end_q("approach_tool"));
  EXPECT_LT((Tt.translation() - f.poses.tool.pose.translation()).norm(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(Tt.linear().transpose() * f.poses.tool.pose.linear()).angle(), 1e-4);
  const double L = pneumatic_tool_of(*f.setup).length;
  const Eigen::Isometry3d To = forward_kinematics(m, ws, end_q("approach_object")) * Eigen::Translation3d(0, 0, L);
  EXPECT_LT((To.translation() - f.poses.object.pose.translation()).norm(), 1e-5);
  EXPECT_LT(Eigen::AngleAxisd(To.linear().transpose() * f.poses.object.pose.linear()).angle(), 1e-4);
  // Approach distances: pre-grasp and lift poses are `approach` back along the tool axis.
  const Eigen::Isometry3d Tp = forward_kinematics(m, ws, end_q("retreat_tool"));
  EXPECT_NEAR((Tp.translation() - Tt.translation()).norm(), f.poses.tool_approach, 1e-5);
  const Eigen::Vector3d pick_tcp = (To * Eigen::Translation3d(0, 0, -L)).translation();
  const Eigen::Isometry3d Tl = forward_kinematics(m, ws, end_q("lift"));
  EXPECT_NEAR((Tl.translation() - pick_tcp).norm(), f.poses.object_approach, 1e-5);
  EXPECT_LT((Tl.translation() - (pick_tcp - f.poses.object_approach * To.linear().col(2))).norm(), 1e-5);
  // Throw pose = the pneumatic plan's static pose.
  EXPECT_LT((end_q("move_to_throw") - f.result.throw_plan.candidate.q).norm(), 1e-9);
}

TEST(Sequence, StepsContinuousAndAtRest) {
  const auto& r = fixture().result;
  ASSERT_TRUE(r.feasible) << r.reason;
  for (size_t i = 0; i < r.steps.size(); ++i) {
    const auto& s = r.steps[i];
    EXPECT_NEAR(s.t_end - s.t_start, s.trajectory.duration(), 1e-12) << s.name;
    const JointState a = s.trajectory.state_at(0.0), b = s.trajectory.state_at(s.trajectory.duration());
    EXPECT_LT(a.qd.cwiseAbs().maxCoeff(), 1e-9) << s.name << " start";
    EXPECT_LT(a.qdd.cwiseAbs().maxCoeff(), 1e-9) << s.name << " start";
    EXPECT_LT(b.qd.cwiseAbs().maxCoeff(), 1e-7) << s.name << " end";
    EXPECT_LT(b.qdd.cwiseAbs().maxCoeff(), 1e-6) << s.name << " end";
    EXPECT_LT((a.q - s.waypoints.front()).cwiseAbs().maxCoeff(), 1e-9) << s.name;
    EXPECT_LT((b.q - s.waypoints.back()).cwiseAbs().maxCoeff(), 1e-7) << s.name;
    if (i + 1 < r.steps.size()) {
      const auto& n = r.steps[i + 1];
      EXPECT_DOUBLE_EQ(s.t_end, n.t_start) << s.name;
      const JointState c = n.trajectory.state_at(0.0);
      EXPECT_LT((b.q - c.q).cwiseAbs().maxCoeff(), 1e-7) << s.name << " -> " << n.name;
    }
  }
}

TEST(Sequence, EveryStepPassesTheVerifier) {
  auto& f = fixture();
  ASSERT_TRUE(f.result.feasible) << f.result.reason;
  for (const auto& s : f.result.steps) {
    VerifyOptions o;
    o.dt = 1e-3;
    o.payload_mass = (s.tool_attached ? f.poses.tool_mass : 0.0) + (s.object_attached ? f.setup->object.mass : 0.0);
    const auto v = verify(s.trajectory, f.setup->robot, o);
    EXPECT_FALSE(v) << s.name << ": " << (v ? v->message() : "");
  }
}

TEST(Sequence, IndependentDenseCollisionCheck) {
  auto& f = fixture();
  ASSERT_TRUE(f.result.feasible) << f.result.reason;
  const RobotModel& m = f.setup->robot;
  const int n = m.dof();
  const SequenceScene scene(*f.setup, f.poses);
  // Parts: robot primitives, tool, object.
  std::vector<Part> parts;
  for (const auto& c : m.collisions) parts.push_back({c.link, c.body, geom_of(c), c.origin});
  auto box_part = [&](const ObjectModel& o, int body_tag) {
    parts.push_back({o.name, body_tag, std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z()),
                     m.tool_offset * o.grasp});
  };
  box_part(scene.tool_body(), n);
  box_part(scene.object_on_cup(), n + 1);
  // World: mounting surface box and the obstacles of the poses file.
  const auto& ms = f.setup->config.env.mounting;
  ASSERT_EQ(ms.type, MountingSurface::Type::Box);
  struct World {
    std::string name;
    GeomPtr g;
    Eigen::Isometry3d T;
    int resting = 0;  // 1: the tool in its holder, 2: the object at its pick place
  };
  std::vector<World> world;
  world.push_back({"table", std::make_shared<fcl::Boxd>(ms.box_size.x(), ms.box_size.y(), ms.box_size.z()),
                   Eigen::Isometry3d(Eigen::Translation3d(ms.box_center))});
  for (const auto& o : f.poses.obstacles)
    world.push_back({o.name, std::make_shared<fcl::Boxd>(o.size.x(), o.size.y(), o.size.z()),
                     Eigen::Isometry3d(Eigen::Translation3d(o.center))});
  RobotWorkspace ws(m);
  // The tool and the object where they wait (oriented boxes at the grasp / pick configurations).
  for (const auto& s : f.result.steps) {
    const Eigen::Isometry3d tcp = forward_kinematics(m, ws, s.trajectory.state_at(0.0).q);
    if (s.name == "grasp_tool")
      world.push_back({"resting tool", parts[parts.size() - 2].g, tcp * scene.tool_body().grasp, 1});
    if (s.name == "pick")
      world.push_back({"resting object", parts.back().g, tcp * scene.object_on_cup().grasp, 2});
  }
  ASSERT_EQ(world.size(), 3 + f.poses.obstacles.size());
  auto poses_at = [&](const Eigen::VectorXd& q) {
    forward_kinematics(m, ws, q);
    std::vector<Eigen::Isometry3d> T;
    for (const auto& p : parts) {
      const int b = p.body >= n ? n - 1 : p.body;
      T.push_back(b < 0 ? p.origin : ws.body_pose[static_cast<size_t>(b)] * p.origin);
    }
    return T;
  };
  // Pairs to test, decided here: world vs every moving part (link1, whose height is fixed by its
  // vertical axis, is mounted on the table and skipped against it); self: parts two or more bodies
  // apart that are separated at the limits' midpoint (the same convention as any self-collision
  // matrix; adjacent bodies touch by construction).
  const Eigen::VectorXd qref = 0.5 * (m.limits.q_min + m.limits.q_max);
  const auto Tref = poses_at(qref);
  std::vector<std::pair<int, int>> self;
  for (size_t a = 0; a < parts.size(); ++a)
    for (size_t b = a + 1; b < parts.size(); ++b) {
      const int ba = parts[a].body >= n ? n : parts[a].body, bb = parts[b].body >= n ? n : parts[b].body;
      if (std::abs(ba - bb) < 2 || (ba < 0 && bb < 0) || (parts[a].body >= n && parts[b].body >= n)) continue;
      if (dist(parts[a].g.get(), Tref[a], parts[b].g.get(), Tref[b]) <= 0) continue;
      self.emplace_back(static_cast<int>(a), static_cast<int>(b));
    }
  EXPECT_GT(self.size(), 20u);
  const double dt = 0.002;
  double min_world = INFINITY, min_self = INFINITY;
  std::string min_world_at, min_self_at;
  int samples = 0;
  for (const auto& s : f.result.steps) {
    const double T = s.trajectory.duration();
    for (int k = 0; k * dt <= T + 1e-12; ++k) {
      const double t = std::min(k * dt, T);
      const Eigen::VectorXd q = s.trajectory.state_at(t).q;
      const auto P = poses_at(q);
      ++samples;
      auto active = [&](size_t i) {
        if (parts[i].body == n) return s.tool_attached;
        if (parts[i].body == n + 1) return s.object_attached;
        return true;
      };
      auto in_contact = [&](size_t i) {
        return (parts[i].body == n && s.tool_in_contact) || (parts[i].body == n + 1 && s.object_in_contact);
      };
      for (size_t i = 0; i < parts.size(); ++i) {
        if (parts[i].body < 0 || !active(i) || in_contact(i)) continue;
        for (size_t w = 0; w < world.size(); ++w) {
          if (w == 0 && parts[i].body == 0) continue;
          if ((world[w].resting == 1 && !s.tool_resting) || (world[w].resting == 2 && !s.object_resting)) continue;
          const double d = dist(parts[i].g.get(), P[i], world[w].g.get(), world[w].T);
          if (d < min_world) {
            min_world = d;
            min_world_at = s.name + " t=" + std::to_string(t) + " " + parts[i].name + " vs " + world[w].name;
          }
        }
      }
      for (const auto& [a, b] : self) {
        if (!active(static_cast<size_t>(a)) || !active(static_cast<size_t>(b))) continue;
        if (in_contact(static_cast<size_t>(a)) || in_contact(static_cast<size_t>(b))) continue;
        const double d = dist(parts[a].g.get(), P[a], parts[b].g.get(), P[b]);
        if (d < min_self) {
          min_self = d;
          min_self_at = s.name + " t=" + std::to_string(t) + " " + parts[a].name + " vs " + parts[b].name;
        }
      }
    }
  }
  std::printf("dense check: %d samples at %.0f ms; least world distance %.4f m (%s), least self distance %.4f m (%s)\n",
              samples, 1e3 * dt, min_world, min_world_at.c_str(), min_self, min_self_at.c_str());
  // The planner keeps the mounting-surface clearance (0.02 m) at samples and >= 0.75 of it in
  // between (collision_checker.hpp); half of it is asserted here.
  EXPECT_GE(min_world, 0.5 * ms.clearance) << min_world_at;
  EXPECT_GT(min_self, 0.0) << min_self_at;
}

TEST(Sequence, DividerForcesADetour) {
  // The example's divider blocks the direct joint-space motion from the tool to the object: the
  // straight segment between reach_object's endpoints collides (checked here at 200 points), so the
  // planner's path must leave it (>= 3 waypoints) -- and it passes the dense check above.
  auto& f = fixture();
  ASSERT_TRUE(f.result.feasible) << f.result.reason;
  const SequenceScene scene(*f.setup, f.poses);
  for (const auto& s : f.result.steps) {
    if (s.name != "reach_object") continue;
    const Eigen::VectorXd a = s.waypoints.front(), b = s.waypoints.back();
    std::string hit;
    for (int k = 0; k <= 200 && hit.empty(); ++k) hit = scene.check(a + (b - a) * (k / 200.0), true, false);
    EXPECT_FALSE(hit.empty()) << "the direct path is free: the example does not exercise OMPL";
    EXPECT_NE(hit.find("divider"), std::string::npos) << hit;
    EXPECT_GE(s.waypoints.size(), 3u);
    for (const auto& q : s.waypoints) EXPECT_EQ(scene.check(q, true, false), "");
  }
}

TEST(Sequence, ValveCommandsInOrder) {
  auto& f = fixture();
  const auto& r = f.result;
  ASSERT_TRUE(r.feasible) << r.reason;
  auto step = [&](const std::string& name) -> const SequenceStep& {
    for (const auto& s : r.steps)
      if (s.name == name) return s;
    throw std::runtime_error("no step " + name);
  };
  auto cmd = [&](const std::string& kind) -> const SequenceCommand& {
    for (const auto& c : r.commands)
      if (c.kind == kind) return c;
    throw std::runtime_error("no command " + kind);
  };
  ASSERT_EQ(r.commands.size(), 4u);
  EXPECT_EQ(r.commands[0].kind, "gripper_close");
  EXPECT_EQ(r.commands[1].kind, "vacuum_on");
  EXPECT_EQ(r.commands[2].kind, "vacuum_off");
  EXPECT_EQ(r.commands[3].kind, "push");
  for (size_t i = 1; i < r.commands.size(); ++i) EXPECT_LE(r.commands[i - 1].time, r.commands[i].time);
  // Gripper closes at the tool, before the tool leaves its holder.
  EXPECT_GE(cmd("gripper_close").time, step("grasp_tool").t_start);
  EXPECT_LE(cmd("gripper_close").time, step("retreat_tool").t_start);
  EXPECT_TRUE(step("reach_tool").tool_resting);
  EXPECT_TRUE(step("reach_object").object_resting);
  EXPECT_FALSE(step("move_to_throw").object_resting);
  EXPECT_FALSE(step("approach_tool").tool_attached);
  EXPECT_TRUE(step("retreat_tool").tool_attached);
  // Vacuum on at the object, before the lift; the object is held from then on.
  EXPECT_GE(cmd("vacuum_on").time, step("approach_object").t_end);
  EXPECT_LE(cmd("vacuum_on").time, step("lift").t_start);
  EXPECT_FALSE(step("approach_object").object_attached);
  EXPECT_TRUE(step("lift").object_attached);
  EXPECT_TRUE(step("move_to_throw").object_attached);
  // Push at the throw pose while the arm is still, with the planned pressure and valve time.
  const auto& launch = step("launch");
  const auto& push = cmd("push");
  EXPECT_GT(push.time, launch.t_start);
  EXPECT_LT(push.time + 1e-3 * push.valve_ms, launch.t_end);
  const JointState at = launch.trajectory.state_at(push.time - launch.t_start);
  EXPECT_LT((at.q - r.throw_plan.candidate.q).norm(), 1e-9);
  EXPECT_LT(at.qd.norm(), 1e-12);
  const auto& tool = pneumatic_tool_of(*f.setup);
  EXPECT_GT(push.pressure_bar, 0.0);
  EXPECT_LE(push.pressure_bar, tool.max_pressure_bar);
  EXPECT_GE(push.valve_ms, tool.valve_ms_min);
  EXPECT_LE(push.valve_ms, tool.valve_ms_max);
  EXPECT_DOUBLE_EQ(push.pressure_bar, r.throw_plan.command.pressure_bar);
  EXPECT_DOUBLE_EQ(push.valve_ms, r.throw_plan.command.valve_ms);
  EXPECT_DOUBLE_EQ(cmd("vacuum_off").time, push.time);
}

// ---- malformed poses files: throwkit::Error naming the file and the key
void expect_error(const std::string& name, const std::string& text, const std::vector<std::string>& needles) {
  const std::string file = write_temp(name, text);
  try {
    load_sequence_poses(file, 7);
    ADD_FAILURE() << name << ": no error";
  } catch (const Error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(file), std::string::npos) << msg;
    for (const auto& s : needles) EXPECT_NE(msg.find(s), std::string::npos) << "'" << s << "' not in: " << msg;
  }
}

TEST(Sequence, MalformedPosesFilesNameFileAndKey) {
  expect_error("unknown_key.yaml", example_with("approach: 0.10          # m: pre-grasp", "  colour: red"), {"colour"});
  expect_error("wrong_length.yaml",
               example_with("pose: {xyz: [0.18, 0.22", "  pose: {q: [0, 0, 0, -1.5, 0, 1.8]}"), {"q"});
  expect_error("nan.yaml", example_with("pose: {xyz: [0.18, -0.22", "  pose: {xyz: [0.25, .nan, 0.045], rpy_deg: [180, 0, 0]}"),
               {"xyz"});
  expect_error("both.yaml",
               example_with("pose: {xyz: [0.18, 0.22", "  pose: {xyz: [0.2, 0.2, 0.3], rpy_deg: [180, 0, 0], q: [0, 0, 0, -1.5, 0, 1.8, 0]}"),
               {"pose"});
  expect_error("bad_obstacle.yaml",
               example_with("- {name: divider", "  - {name: divider, center: [0.2, 0, 0.1], size: [0.2, -0.03, 0.2]}"),
               {"size"});
  expect_error("missing_object.yaml", "tool: {pose: {xyz: [0.2, 0.2, 0.3], rpy_deg: [180, 0, 0]}}\n", {"object"});
}

TEST(Sequence, UnreachablePoseIsInfeasibleAndNamed) {
  auto& f = fixture();
  const std::string file =
      write_temp("unreachable.yaml", example_with("pose: {xyz: [0.18, -0.22", "  pose: {xyz: [1.40, -0.22, 0.045], rpy_deg: [180, 0, 0]}"));
  const SequencePoses p = load_sequence_poses(file, f.setup->robot.dof());
  const SequenceResult r = plan_sequence(*f.setup, p);
  EXPECT_FALSE(r.feasible);
  EXPECT_NE(r.reason.find(file), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("object.pose"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("unreachable"), std::string::npos) << r.reason;
}

TEST(Sequence, CliExitCodesAndJson) {
  const std::string cli = THROWKIT_CLI;
  const fs::path dir = fs::temp_directory_path() / "throwkit_test_sequence";
  fs::create_directories(dir);
  const std::string out = (dir / "seq.json").string();
  int rc = std::system((cli + " sequence --config " + kConfig + " --poses " + kPoses + " --json --out " + out +
                        " > " + (dir / "stdout.json").string() + " 2>/dev/null").c_str());
  ASSERT_EQ(WEXITSTATUS(rc), 0);
  std::ifstream in(out);
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_TRUE(j["feasible"].get<bool>());
  EXPECT_EQ(j["steps"].size(), 10u);
  EXPECT_EQ(j["commands"].back()["kind"], "push");
  EXPECT_GT(j["commands"].back()["pressure_bar"].get<double>(), 0.0);
  const std::string bad = write_temp("cli_unknown.yaml", example_with("approach: 0.10          # m: pre-grasp", "  colour: red"));
  rc = std::system((cli + " sequence --config " + kConfig + " --poses " + bad + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 1);
  const std::string far =
      write_temp("cli_far.yaml", example_with("pose: {xyz: [0.18, -0.22", "  pose: {xyz: [1.40, -0.22, 0.045], rpy_deg: [180, 0, 0]}"));
  rc = std::system((cli + " sequence --config " + kConfig + " --poses " + far + " > /dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rc), 2);
}
