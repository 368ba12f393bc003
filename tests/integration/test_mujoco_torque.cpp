// Issue 24, deliverable 4: an independent torque check of planned trajectories. The joint torques
// of every feasible plan (panda_ball, panda_box, their robust variants, and panda_ball with the
// MPC trajectory generator; seeded targets in the D4.5 experiment range) are recomputed with
// MuJoCo's inverse dynamics (mj_inverse on MuJoCo's own import of the Panda URDF), not the
// project's RNEA, at 1 ms steps over the whole trajectory (start, release, braking tail), and
// compared with the robot model's torque limits.
//
// Model of the held object in MuJoCo: a body welded to the tool link at the grasp offset, with
// the object's mass and the inertia of a solid sphere / box, present until the release time and
// removed (mass 0) after it. The project's RNEA (and so the planner's torque check) holds the
// object as a point mass at the tool frame. The two differ by the object's own inertia and the
// grasp offset; the agreement is measured first (RneaAgreesWithMujocoAlongPlans, printed), and the
// limit check allows kLimitTolerance of each limit for it and for the torque between the
// planner's samples (it samples at the JSON dt; this test at 1 ms).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include "throwkit/config.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"

#ifdef THROWKIT_HAVE_MUJOCO
#include <mujoco/mujoco.h>
#endif

using namespace throwkit;
namespace fs = std::filesystem;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;
// Torque limit tolerance: fraction of each joint's limit (see the header comment). Measured (see
// docs/reliability.md): the two models differ by at most 3e-4 of a limit along the plans, and the
// planned torques peak at 0.97 of a limit in MuJoCo.
constexpr double kLimitTolerance = 0.005;
// Agreement of the two inverse dynamics along the plans, relative to each joint's limit: the
// object's inertia and grasp offset are the only modelled difference.
constexpr double kAgreementTolerance = 0.01;

std::vector<Eigen::Vector3d> experiment_targets(int n, unsigned seed) {
  // D4.5 experiment range: 0.6-1.3 m from the base, 0.05-0.3 m below it, any direction.
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(0.6, 1.3), z(-0.3, -0.05), az(-M_PI, M_PI);
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const double r = d(rng), a = az(rng);
    out.emplace_back(r * std::cos(a), r * std::sin(a), z(rng));
  }
  return out;
}

#ifdef THROWKIT_HAVE_MUJOCO
// MuJoCo's model of the robot from its URDF, with the held object welded to the tool link.
struct MjArm {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  int payload_body = -1;
  double payload_mass = 0;
  Eigen::Vector3d payload_inertia = Eigen::Vector3d::Zero();
  std::vector<int> qadr, vadr;
  std::string error;

  MjArm(const RobotModel& model, const ObjectModel& object) {
    std::ifstream in(model.urdf_file);
    std::string s((std::istreambuf_iterator<char>(in)), {});
    const Eigen::Vector3d p = object.grasp.translation();
    const Eigen::Matrix3d R = object.grasp.rotation();
    const Eigen::Vector3d rpy = R.eulerAngles(2, 1, 0).reverse();  // URDF rpy: R = Rz(y) Ry(p) Rx(r)
    const Eigen::Vector3d e = object.size;
    const double mass = object.mass;
    payload_inertia = object.shape == ObjectModel::Shape::Sphere
                          ? Eigen::Vector3d::Constant(0.4 * mass * 0.25 * e.x() * e.x())
                          : Eigen::Vector3d(mass / 12 * (e.y() * e.y() + e.z() * e.z()),
                                            mass / 12 * (e.x() * e.x() + e.z() * e.z()),
                                            mass / 12 * (e.x() * e.x() + e.y() * e.y()));
    std::ostringstream extra;
    extra.precision(17);
    extra << "\n<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\" balanceinertia=\"false\"/></mujoco>\n"
          << "<link name=\"mj_object\"><inertial><origin xyz=\"0 0 0\" rpy=\"0 0 0\"/><mass value=\"" << mass
          << "\"/><inertia ixx=\"" << payload_inertia.x() << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << payload_inertia.y()
          << "\" iyz=\"0\" izz=\"" << payload_inertia.z() << "\"/></inertial></link>\n"
          << "<joint name=\"mj_object_weld\" type=\"fixed\"><parent link=\"" << model.tool_link
          << "\"/><child link=\"mj_object\"/><origin xyz=\"" << p.x() << " " << p.y() << " " << p.z()
          << "\" rpy=\"" << rpy.x() << " " << rpy.y() << " " << rpy.z() << "\"/></joint>\n";
    const std::size_t r = s.find("<robot");
    s.insert(s.find('>', r) + 1, extra.str());
    const fs::path file = fs::temp_directory_path() / ("throwkit_mj_torque_" + std::to_string(::getpid()) + ".urdf");
    std::ofstream(file) << s;
    char err[1000] = "";
    m = mj_loadXML(file.string().c_str(), nullptr, err, sizeof err);
    fs::remove(file);
    error = err;
    if (!m) return;
    d = mj_makeData(m);
    // rigid-body dynamics only: no contacts, joint damping, armature or friction loss
    m->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_PASSIVE;
    for (int i = 0; i < 3; ++i) m->opt.gravity[i] = model.gravity[i];
    for (int i = 0; i < m->nv; ++i) m->dof_damping[i] = m->dof_armature[i] = m->dof_frictionloss[i] = 0;
    payload_body = mj_name2id(m, mjOBJ_BODY, "mj_object");
    payload_mass = mass;
    for (const auto& name : model.joint_names) {
      const int j = mj_name2id(m, mjOBJ_JOINT, name.c_str());
      qadr.push_back(j >= 0 ? m->jnt_qposadr[j] : -1);
      vadr.push_back(j >= 0 ? m->jnt_dofadr[j] : -1);
    }
  }
  ~MjArm() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
  // Joint torques of the arm joints; the object held or not.
  Eigen::VectorXd inverse(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
                          bool holding) {
    m->body_mass[payload_body] = holding ? payload_mass : 0.0;
    for (int k = 0; k < 3; ++k) m->body_inertia[3 * payload_body + k] = holding ? payload_inertia[k] : 0.0;
    for (int i = 0; i < m->nq; ++i) d->qpos[i] = 0;  // fingers (not arm joints) at 0
    for (int i = 0; i < m->nv; ++i) d->qvel[i] = d->qacc[i] = 0;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      d->qpos[qadr[i]] = q[i];
      d->qvel[vadr[i]] = qd[i];
      d->qacc[vadr[i]] = qdd[i];
    }
    mj_inverse(m, d);
    Eigen::VectorXd tau(q.size());
    for (Eigen::Index i = 0; i < q.size(); ++i) tau[i] = d->qfrc_inverse[vadr[i]];
    return tau;
  }
};

struct Case {
  std::string name, config_text_from, trajectory_alias;  // alias: "" keeps the config's
  int targets;
};

// The config file of a case: the shipped one, or a copy with another trajectory generator.
std::string config_file(const Case& c) {
  const std::string src = kSrc + "/configs/" + c.config_text_from;
  if (c.trajectory_alias.empty()) return src;
  std::ifstream in(src);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  const std::string from = "trajectory: {alias: trajectory/jerk_limited}";
  const std::size_t at = s.find(from);
  if (at == std::string::npos) return "";
  s.replace(at, from.size(), "trajectory: {alias: " + c.trajectory_alias + "}");
  // relative paths of the shipped config: write the copy next to it would touch the source tree,
  // so make them absolute instead
  for (const char* dir : {"../robots/", "../objects/", "../tools/", "../data/"})
    for (std::size_t p = s.find(dir); p != std::string::npos; p = s.find(dir, p))
      s.replace(p, 3, kSrc + "/");
  const fs::path out = fs::path(THROWKIT_BINARY_DIR) / ("mujoco_torque_" + c.name + ".yaml");
  std::ofstream(out) << s;
  return out.string();
}

struct Totals {
  int plans = 0, infeasible = 0;
  long states = 0;
  double worst_agreement = 0;  // max |tau_mj - tau_rnea| / tau_max
  double worst_use = 0;        // max |tau_mj| / tau_max
};

Totals check_case(const Case& c, bool limits) {
  Totals tot;
  const std::string file = config_file(c);
  EXPECT_FALSE(file.empty()) << c.name << ": the config has no jerk-limited trajectory line to replace";
  if (file.empty()) return tot;
  Config cfg = load_config(file);
  auto setup = make_setup(cfg, SetupOptions{.progress = false});
  Planner planner(setup, load_planner_options(cfg));
  const RobotModel& model = setup->robot;
  MjArm mj(model, setup->object);
  EXPECT_NE(mj.m, nullptr) << "MuJoCo could not load " << model.urdf_file << ": " << mj.error;
  if (!mj.m) return tot;
  for (std::size_t i = 0; i < mj.qadr.size(); ++i) EXPECT_GE(mj.qadr[i], 0) << model.joint_names[i];
  RobotWorkspace ws(model);
  const int n = model.dof();
  Eigen::VectorXd q(model.total_dof()), qd(model.total_dof()), qdd(model.total_dof()), tau(n);
  for (const Eigen::Vector3d& target : experiment_targets(c.targets, 24)) {
    const ThrowPlan plan = planner.plan(planner.make_query(target));
    if (!plan.feasible) {
      ++tot.infeasible;
      continue;
    }
    ++tot.plans;
    const Trajectory& traj = plan.trajectory;
    const int steps = static_cast<int>(std::ceil(traj.duration() / 1e-3));
    for (int k = 0; k <= steps + 1; ++k) {
      // 1 ms steps, plus the release instant itself (with the object, the last held state)
      const double t = k <= steps ? std::min(k * 1e-3, traj.duration()) : plan.release.time;
      const bool holding = k > steps || t < plan.release.time;
      traj.sample(t, q, qd, qdd);
      const Eigen::VectorXd qa = q.head(n), qda = qd.head(n), qdda = qdd.head(n);
      const Eigen::VectorXd ref = mj.inverse(qa, qda, qdda, holding);
      inverse_dynamics(model, ws, qa, qda, qdda, tau, holding ? setup->object.mass : 0.0);
      ++tot.states;
      for (int i = 0; i < n; ++i) {
        const double lim = model.limits.tau_max[i];
        const double agree = std::abs(ref[i] - tau[i]) / lim, use = std::abs(ref[i]) / lim;
        tot.worst_agreement = std::max(tot.worst_agreement, agree);
        tot.worst_use = std::max(tot.worst_use, use);
        if (!limits) {
          EXPECT_LE(agree, kAgreementTolerance)
              << c.name << " target " << target.transpose() << " t " << t << " joint " << i + 1 << ": mj_inverse "
              << ref[i] << " N m, RNEA " << tau[i] << " N m (limit " << lim << ")";
        } else {
          EXPECT_LE(std::abs(ref[i]), lim * (1 + kLimitTolerance))
              << c.name << " target " << target.transpose() << " t " << t << " joint " << i + 1
              << ": MuJoCo's torque " << ref[i] << " N m beyond the limit " << lim << " N m ("
              << (holding ? "holding" : "after release") << ")";
        }
      }
      if (::testing::Test::HasFailure()) return tot;
    }
  }
  std::cout << c.name << ": " << tot.plans << " plans (" << tot.infeasible << " infeasible targets), "
            << tot.states << " states; max |mj_inverse - RNEA| / tau_max = " << tot.worst_agreement
            << "; max |mj_inverse| / tau_max = " << tot.worst_use << "\n";
  return tot;
}

const std::vector<Case>& cases() {
  static const std::vector<Case> c = {
      {"panda_ball", "panda_ball.yaml", "", 6},
      {"panda_box", "panda_box.yaml", "", 6},
      {"panda_ball_robust", "panda_ball_robust.yaml", "", 3},
      {"panda_box_robust", "panda_box_robust.yaml", "", 3},
      {"panda_ball_mpc", "panda_ball.yaml", "trajectory/mpc", 3},
  };
  return c;
}
#endif

}  // namespace

#ifdef THROWKIT_HAVE_MUJOCO
// The two inverse dynamics agree along planned trajectories (the precondition of using MuJoCo's
// torques as the reference below).
TEST(MujocoTorque, RneaAgreesWithMujocoAlongPlans) {
  const Totals t = check_case(cases()[0], false);
  EXPECT_GT(t.plans, 0);
}

// MuJoCo's torques of every planned trajectory stay within the robot's torque limits.
TEST(MujocoTorque, PlannedTrajectoriesRespectTheTorqueLimits) {
  int plans = 0;
  for (const Case& c : cases()) {
    plans += check_case(c, true).plans;
    if (HasFailure()) break;
  }
  EXPECT_GT(plans, 5);
}
#else
TEST(MujocoTorque, PlannedTrajectoriesRespectTheTorqueLimits) {
  GTEST_SKIP() << "MuJoCo not found at configure time (apt-get install libmujoco-dev): the torque check needs mj_inverse";
}
#endif
