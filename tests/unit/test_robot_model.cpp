// RobotModel: FK against an independent modified-DH model (fact sheet table), Jacobian against
// central finite differences of FK, model structure (merging, limits, collisions, mobile base),
// and malformed-input errors. RNEA against MuJoCo lives in test_robot_dynamics.cpp.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <atomic>
#include <filesystem>
#include <unistd.h>
#include <fstream>
#include <random>

#include "robot_test_util.hpp"
#include "throwkit/dof.hpp"
#include "throwkit/error.hpp"
#include "throwkit/robot_model.hpp"

using namespace throwkit;
using namespace throwkit_test;
namespace fs = std::filesystem;

// Allocation counter: malloc/calloc/realloc are interposed for the whole process (glibc exports
// the real ones as __libc_*), so allocations inside libthrowkit are seen too; operator new and
// Eigen's heap storage go through malloc.
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
}
namespace {
std::atomic<long> g_allocs{0};
std::atomic<bool> g_count{false};
}  // namespace
extern "C" void* malloc(size_t n) {
  if (g_count.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(size_t a, size_t b) {
  if (g_count.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, size_t n) {
  if (g_count.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

namespace {

const RobotModel& panda() {
  static const RobotModel m = load_robot_model(panda_urdf(), panda_limits());
  return m;
}

constexpr int kStates = 200;

// Temporary folder with helpers to write files; removed at the end of the test.
struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() /
          ("throwkit_robot_test_" + std::to_string(::getpid()) + "_" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir);
  }
  ~TempDir() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

std::string read(const std::string& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// Expects load_robot_model to throw an Error whose message contains every `needles` entry.
void expect_error(const std::string& urdf, const std::string& limits,
                  const std::vector<std::string>& needles, const std::string& tool = "") {
  try {
    load_robot_model(urdf, limits, tool);
    ADD_FAILURE() << "no error for " << urdf << " / " << limits;
  } catch (const Error& e) {
    const std::string msg = e.what();
    for (const auto& n : needles)
      EXPECT_NE(msg.find(n), std::string::npos) << "message lacks '" << n << "': " << msg;
  }
}

}  // namespace

TEST(RobotModel, PandaStructure) {
  const RobotModel& m = panda();
  ASSERT_EQ(m.dof(), 7);
  EXPECT_EQ(m.total_dof(), 7);
  EXPECT_EQ(m.base_link, "panda_link0");
  EXPECT_EQ(m.tool_link, "panda_tcp");
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(m.joint_names[i], "panda_joint" + std::to_string(i + 1));
    EXPECT_EQ(m.limits.q_min[i], kQMin[i]);
    EXPECT_EQ(m.limits.q_max[i], kQMax[i]);
  }
  // [FD] limits, from the URDF and the limits YAML.
  const double qd[7] = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  const double qdd[7] = {15, 7.5, 10, 12.5, 15, 20, 20};
  const double tau[7] = {87, 87, 87, 87, 12, 12, 12};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(m.limits.qd_max[i], qd[i]);
    EXPECT_EQ(m.limits.qdd_max[i], qdd[i]);
    EXPECT_EQ(m.limits.qddd_max[i], 500 * qdd[i]);  // [FD]: jerk = 500 x acceleration here
    EXPECT_EQ(m.limits.tau_max[i], tau[i]);
  }
  EXPECT_EQ(m.cartesian.max_speed, 1.7);
  EXPECT_EQ(m.cartesian.max_acceleration, 13.0);
  EXPECT_EQ(m.cartesian.max_jerk, 6500.0);
  EXPECT_FALSE(m.base.present);
  // Merging: link 7 carries the hand (0.73 kg) and both fingers (0.015 kg each) [FR].
  EXPECT_NEAR(m.bodies[6].mass, 0.735522 + 0.73 + 0.03, 1e-12);
  EXPECT_NEAR(m.bodies[0].mass, 4.970684, 1e-12);
  EXPECT_NEAR(m.base_fixed_mass, 0.629769, 1e-12);
  // Merged CoM of body 7 by hand: link7 CoM, hand CoM (rotated -pi/4, z +0.107), fingers at
  // hand z +0.0584 (closed, lower limit 0).
  {
    const Eigen::Matrix3d Rh = Eigen::AngleAxisd(-M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d c7(0.010517, -0.004252, 0.061597);
    const Eigen::Vector3d ch = Eigen::Vector3d(0, 0, 0.107) + Rh * Eigen::Vector3d(-0.01, 0, 0.03);
    const Eigen::Vector3d cf(0, 0, 0.107 + 0.0584);
    const Eigen::Vector3d c = (0.735522 * c7 + 0.73 * ch + 0.03 * cf) / (0.735522 + 0.76);
    EXPECT_LT((m.bodies[6].com - c).norm(), 1e-12);
    // Inertia stays symmetric positive definite after the parallel-axis sums.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.bodies[6].inertia);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0);
  }
  // Collision primitives: every [FR] capsule became 1 cylinder + 2 spheres:
  // link0 1, links 1-4 1 each, link5 2, link6 1, link7 2, hand 2 = 12 capsules.
  EXPECT_EQ(m.collisions.size(), 36u);
  int base = 0, last = 0;
  for (const auto& c : m.collisions) {
    if (c.body == -1) ++base;
    if (c.body == 6) ++last;
  }
  EXPECT_EQ(base, 3);
  EXPECT_EQ(last, 12);  // link7 (2 capsules) + hand (2 capsules)
}

TEST(RobotModel, FkMatchesModifiedDh) {
  const RobotModel& m = panda();
  RobotWorkspace ws(m);
  std::mt19937_64 rng(20240601);
  double worst_flange = 0, worst_tcp = 0;
  for (int k = 0; k < kStates; ++k) {
    const Eigen::VectorXd q = random_q(rng);
    const Eigen::Isometry3d tool = forward_kinematics(m, ws, q);
    const Eigen::Isometry3d flange = ws.body_pose.back() * m.flange_offset;
    const Eigen::Matrix4d Fd = dh_flange(q), Td = dh_tcp(q);
    const double ef = (flange.translation() - Fd.topRightCorner<3, 1>()).norm();
    const double et = (tool.translation() - Td.topRightCorner<3, 1>()).norm();
    const double rf = (flange.linear() - Fd.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff();
    const double rt = (tool.linear() - Td.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff();
    worst_flange = std::max(worst_flange, ef);
    worst_tcp = std::max(worst_tcp, et);
    ASSERT_LE(ef, 1e-9) << "flange position, q = " << str(q);
    ASSERT_LE(et, 1e-9) << "TCP position, q = " << str(q);
    ASSERT_LE(rf, 1e-9) << "flange rotation, q = " << str(q);
    ASSERT_LE(rt, 1e-9) << "TCP rotation, q = " << str(q);
    // Documented TCP offset: 0.1034 along the flange z axis.
    const Eigen::Vector3d off = tool.translation() - flange.translation();
    ASSERT_NEAR(off.dot(flange.linear().col(2)), 0.1034, 1e-12) << "q = " << str(q);
    ASSERT_NEAR(off.norm(), 0.1034, 1e-12) << "q = " << str(q);
  }
  std::cout << "worst |p_flange - p_DH| = " << worst_flange << " m, worst TCP " << worst_tcp
            << " m over " << kStates << " states\n";
}

// forward_kinematics composes each joint by column combinations when the joint-origin rotation is
// the identity or about a coordinate axis and the joint axis is +-x/y/z, else by full products.
// Every combination, against plain Isometry products with AngleAxis: the Panda's own joints,
// joints turned to -x/-y/-z axes, origins rotated about a coordinate axis by a random angle, and
// random origins and axes; seeded.
TEST(RobotModel, FkEveryJointFormMatchesPlainProducts) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-1, 1);
  RobotWorkspace ws(panda());
  for (int variant = 0; variant < 4; ++variant) {
    RobotModel m = panda();
    for (size_t i = 0; i < m.bodies.size(); ++i) {
      Body& b = m.bodies[i];
      const int a = static_cast<int>(i % 3);
      if (variant == 1) b.axis = -Eigen::Vector3d::Unit(a);
      if (variant >= 2) {
        // about coordinate axis r by a random angle, its row and column exactly e_r
        const int r = (a + 1) % 3, pu = (r + 1) % 3, pv = (r + 2) % 3;
        const double th = 3 * u(rng);
        Eigen::Matrix3d R0 = Eigen::Matrix3d::Identity();
        R0(pu, pu) = R0(pv, pv) = std::cos(th);
        R0(pv, pu) = std::sin(th);
        R0(pu, pv) = -std::sin(th);
        if (variant == 3) R0 = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
        b.parent_to_joint.linear() = R0;
        if (variant == 3 && i % 2) b.axis = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      }
    }
    for (int k = 0; k < 200; ++k) {
      const Eigen::VectorXd q = random_q(rng);
      const Eigen::Isometry3d& tool = forward_kinematics(m, ws, q);
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      for (int i = 0; i < m.dof(); ++i) {
        const Body& b = m.bodies[static_cast<size_t>(i)];
        T = T * b.parent_to_joint * Eigen::AngleAxisd(q[i], b.axis);
        ASSERT_LE((ws.body_pose[static_cast<size_t>(i)].matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12)
            << "variant " << variant << " body " << i << ", q = " << str(q);
      }
      T = T * m.tool_offset;
      ASSERT_LE((tool.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-12) << "variant " << variant << ", q = " << str(q);
    }
  }
}

TEST(RobotModel, JacobianMatchesFiniteDifferences) {
  const RobotModel& m = panda();
  RobotWorkspace ws(m);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 7);
  std::mt19937_64 rng(777);
  const double h = 1e-6;
  double worst = 0;
  for (int k = 0; k < kStates; ++k) {
    const Eigen::VectorXd q = random_q(rng);
    jacobian(m, ws, q, J);
    Eigen::Matrix<double, 6, 7> Jfd;
    for (int i = 0; i < 7; ++i) {
      Eigen::VectorXd qp = q, qm = q;
      qp[i] += h;
      qm[i] -= h;
      const Eigen::Isometry3d Tp = forward_kinematics(m, ws, qp);
      const Eigen::Isometry3d Tm = forward_kinematics(m, ws, qm);
      Jfd.col(i).head<3>() = (Tp.translation() - Tm.translation()) / (2 * h);
      // Angular velocity (base frame): R(q+h) R(q-h)^T = exp([w] 2h).
      const Eigen::AngleAxisd d(Tp.linear() * Tm.linear().transpose());
      Jfd.col(i).tail<3>() = d.axis() * d.angle() / (2 * h);
    }
    const double err = (J - Jfd).cwiseAbs().maxCoeff();
    worst = std::max(worst, err);
    ASSERT_LE(err, 1e-8) << "q = " << str(q) << "\nJ =\n" << J << "\nJ_fd =\n" << Jfd;
  }
  std::cout << "worst |J - J_fd| = " << worst << " over " << kStates << " states\n";
}

TEST(RobotModel, KinematicsIsAllocationFreeAndSizeChecked) {
  const RobotModel& m = panda();
  RobotWorkspace ws(m);
  Eigen::VectorXd q6 = Eigen::VectorXd::Zero(6);
  EXPECT_THROW(forward_kinematics(m, ws, q6), Error);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J5(6, 5);
  EXPECT_THROW(jacobian(m, ws, Eigen::VectorXd::Zero(7), J5), Error);
  // FK and the Jacobian into preallocated storage under Eigen's malloc guard.
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = -1.5;
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, 7);
  Eigen::VectorXd qd = Eigen::VectorXd::Ones(7), qdd = Eigen::VectorXd::Ones(7), tau(7);
  // The counter itself must see allocations (guards against a counter that cannot fail).
  g_allocs = 0;
  g_count = true;
  {
    Eigen::VectorXd probe = Eigen::VectorXd::Random(100);
    volatile double sink = probe.sum();
    (void)sink;
  }
  g_count = false;
  ASSERT_GT(g_allocs.load(), 0);

  g_allocs = 0;
  g_count = true;
  for (int k = 0; k < 10; ++k) {
    forward_kinematics(m, ws, q);
    jacobian(m, ws, q, J);
    inverse_dynamics(m, ws, q, qd, qdd, tau, 0.1);
  }
  g_count = false;
  EXPECT_EQ(g_allocs.load(), 0) << "FK/Jacobian/RNEA allocated";
  EXPECT_TRUE(J.allFinite());
  EXPECT_TRUE(tau.allFinite());
}

TEST(RobotModel, CheckJointPositions) {
  const RobotModel& m = panda();
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = -1.0;
  EXPECT_NO_THROW(check_joint_positions(m, q, "start"));
  q[3] = 0.0;  // above q4_max = -0.0698
  try {
    check_joint_positions(m, q, "start");
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("panda_joint4"), std::string::npos) << e.what();
  }
  q[3] = -1.0;
  q[0] = std::nan("");
  EXPECT_THROW(check_joint_positions(m, q, "start"), Error);
  EXPECT_THROW(check_joint_positions(m, Eigen::VectorXd::Zero(5), "start"), Error);
}

TEST(RobotModel, ToolOverrideAndFlangeTool) {
  // --tool panda_link8 gives the flange itself.
  const RobotModel m8 = load_robot_model(panda_urdf(), panda_limits(), "panda_link8");
  RobotWorkspace ws(m8);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random_q(rng);
    const Eigen::Isometry3d T = forward_kinematics(m8, ws, q);
    ASSERT_LE((T.translation() - dh_flange(q).topRightCorner<3, 1>()).norm(), 1e-9) << str(q);
  }
}

TEST(RobotModel, KairosBaseAndSameArm) {
  const RobotModel k = load_robot_model(kairos_urdf(), kairos_limits());
  const RobotModel& p = panda();
  ASSERT_EQ(k.dof(), 7);
  EXPECT_EQ(k.total_dof(), 9);
  EXPECT_EQ(k.base_link, "panda_link0");
  ASSERT_TRUE(k.base.present);
  EXPECT_EQ(k.base.arm_base_height, 0.50762);
  EXPECT_EQ(k.base.max_velocity, Eigen::Vector2d(2.0, 2.0));
  EXPECT_EQ(k.base.max_acceleration, Eigen::Vector2d(4.0, 4.0));
  EXPECT_EQ(k.base.max_jerk, Eigen::Vector2d(1000.0, 1000.0));
  EXPECT_EQ(k.base.footprint, Eigen::Vector2d(0.719, 0.579));
  EXPECT_NEAR(k.base_fixed_mass, 0.629769 + 125.0 + 4 * 6.5, 1e-9);
  // Chassis box fixed to the base, its bottom 0.066 m above the floor (z -0.061 rel. base_link).
  bool found = false;
  for (const auto& c : k.collisions)
    if (c.type == CollisionPrimitive::Type::Box && c.link == "rbkairos_base_link") {
      found = true;
      EXPECT_EQ(c.body, -1);
      const double bottom = c.origin.translation().z() - 0.5 * c.box.z();
      EXPECT_NEAR(bottom + k.base.arm_base_height, 0.127 - 0.061, 1e-9);
    }
  EXPECT_TRUE(found);
  // Same arm kinematics and dynamics as the fixed Panda.
  RobotWorkspace wk(k), wp(p);
  std::mt19937_64 rng(99);
  Eigen::VectorXd tk(7), tp(7);
  for (int i = 0; i < 100; ++i) {
    const Eigen::VectorXd q = random_q(rng), qd = random_vec(rng, 7, 2), qdd = random_vec(rng, 7, 5);
    ASSERT_LE((forward_kinematics(k, wk, q).matrix() - forward_kinematics(p, wp, q).matrix())
                  .cwiseAbs()
                  .maxCoeff(),
              1e-15);
    inverse_dynamics(k, wk, q, qd, qdd, tk);
    inverse_dynamics(p, wp, q, qd, qdd, tp);
    ASSERT_LE((tk - tp).cwiseAbs().maxCoeff(), 1e-12);
  }
}

// ---------------------------------------------------------------- malformed input

TEST(RobotModelErrors, MissingFiles) {
  expect_error("/nonexistent/robot.urdf", panda_limits(), {"/nonexistent/robot.urdf", "not found"});
  expect_error(panda_urdf(), "/nonexistent/x.limits.yaml", {"/nonexistent/x.limits.yaml", "not found"});
}

TEST(RobotModelErrors, MalformedUrdf) {
  TempDir t;
  const std::string bad = t.write("bad.urdf", "<robot name='x'><link name='a'></robot>");
  expect_error(bad, panda_limits(), {bad, "malformed URDF"});
  const std::string notxml = t.write("garbage.urdf", "this is not xml at all {");
  expect_error(notxml, panda_limits(), {notxml, "malformed URDF"});
  // Mesh collision geometry is refused with the link named.
  std::string mesh = read(panda_urdf());
  const std::string from = "<geometry><sphere radius=\"0.06\"/></geometry>";
  mesh.replace(mesh.find(from), from.size(), "<geometry><mesh filename=\"a.stl\"/></geometry>");
  const std::string meshf = t.write("mesh.urdf", mesh);
  expect_error(meshf, panda_limits(), {meshf, "panda_link0", "mesh"});
  // Unknown tool link.
  expect_error(panda_urdf(), panda_limits(), {panda_urdf(), "no_such_link"}, "no_such_link");
}

// Absurd or non-finite numbers in the URDF (issue 24: a joint origin of 1e300 made the hedgehog
// build abort) are refused by the loader, naming the file, the element and the bound.
TEST(RobotModelErrors, AbsurdUrdfValues) {
  TempDir t;
  const std::string urdf = read(panda_urdf());
  auto with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string s = urdf;
    const auto k = s.find(from);
    EXPECT_NE(k, std::string::npos) << from;
    s.replace(k, from.size(), to);
    return t.write(name, s);
  };
  const std::string joint1 = "<origin xyz=\"0 0 0.333\" rpy=\"0 0 0\"/>";
  const std::string huge = with("huge.urdf", joint1, "<origin xyz=\"0 0 1e300\" rpy=\"0 0 0\"/>");
  expect_error(huge, panda_limits(), {huge, "panda_joint1", "origin", "1e+300", "1000 m"});
  const std::string far = with("far.urdf", joint1, "<origin xyz=\"2000 0 0.333\" rpy=\"0 0 0\"/>");
  expect_error(far, panda_limits(), {far, "panda_joint1", "2000"});
  const std::string nan = with("nan.urdf", joint1, "<origin xyz=\"0 nan 0.333\" rpy=\"0 0 0\"/>");
  expect_error(nan, panda_limits(), {nan});  // urdfdom's number parser may refuse it first
  const std::string rpy = with("rpy.urdf", joint1, "<origin xyz=\"0 0 0.333\" rpy=\"0 inf 0\"/>");
  expect_error(rpy, panda_limits(), {rpy});
  // a collision sphere of 1e9 m and an inertial origin of 1e300
  const std::string ball = with("ball.urdf", "<sphere radius=\"0.06\"/>", "<sphere radius=\"1e9\"/>");
  expect_error(ball, panda_limits(), {ball, "panda_link0", "radius", "1000 m"});
  const std::string com = with("com.urdf", "<origin xyz=\"-0.041018 -0.00014 0.049974\" rpy=\"0 0 0\"/>",
                               "<origin xyz=\"1e300 -0.00014 0.049974\" rpy=\"0 0 0\"/>");
  expect_error(com, panda_limits(), {com, "panda_link0", "inertial", "1000 m"});
  // physically impossible inertias (link 0: ixx 0.00315, iyy 0.00388, izz 0.004285)
  const std::string inertia0 = "<inertia ixx=\"0.00315\"";
  const std::string neg = with("neg.urdf", inertia0, "<inertia ixx=\"-0.1\"");
  expect_error(neg, panda_limits(), {neg, "panda_link0", "positive semi-definite"});
  const std::string tri = with("tri.urdf", inertia0, "<inertia ixx=\"0.1\"");
  expect_error(tri, panda_limits(), {tri, "panda_link0", "triangle inequality"});
  const std::string massless = with("massless.urdf", "<mass value=\"0.629769\"/>", "<mass value=\"0\"/>");
  expect_error(massless, panda_limits(), {massless, "panda_link0", "mass 0"});
}

TEST(RobotModelErrors, BadLimitsYaml) {
  TempDir t;
  const std::string good = read(panda_limits());
  auto variant = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string s = good;
    const size_t at = s.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    s.replace(at, from.size(), to);
    return t.write(name, s);
  };
  // Wrong length.
  std::string f = variant("len.yaml", "acceleration: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]",
                          "acceleration: [15.0, 7.5, 10.0, 12.5, 15.0, 20.0]");
  expect_error(panda_urdf(), f, {f, "acceleration", "expected 7"});
  // Non-positive.
  f = variant("neg.yaml", "jerk: [7500.0,", "jerk: [-7500.0,");
  expect_error(panda_urdf(), f, {f, "jerk[0]", "> 0"});
  // Not a number.
  f = variant("nan.yaml", "torque: [87.0,", "torque: [abc,");
  expect_error(panda_urdf(), f, {f, "torque"});
  // Unknown key, top level and nested.
  f = t.write("unknown.yaml", good + "\nmax_sped: 3\n");
  expect_error(panda_urdf(), f, {f, "max_sped", "unknown key"});
  f = variant("unknown2.yaml", "max_speed: 1.7", "max_sped: 1.7");
  expect_error(panda_urdf(), f, {f, "cartesian.max_sped", "unknown key"});
  // q_min >= q_max via an override.
  f = t.write("order.yaml", good + "\nposition_min: [0, 0, 0, 0, 0, 0, 0]\nposition_max: [1, 1, 1, -1, 1, 1, 1]\n");
  expect_error(panda_urdf(), f, {f, "panda_joint4", "below upper"});
  // Missing required key.
  f = variant("missing.yaml", "jerk:", "jerk_typo:");
  expect_error(panda_urdf(), f, {f, "jerk"});
  // Malformed YAML.
  f = t.write("malformed.yaml", "acceleration: [1, 2\n  jerk: }{\n");
  expect_error(panda_urdf(), f, {f});
  // Bad flange link.
  f = variant("flange.yaml", "flange_link: panda_link8", "flange_link: panda_link3");
  expect_error(panda_urdf(), f, {f, "flange_link", "panda_link3"});
  // Mobile base: missing key and bad value.
  f = t.write("base1.yaml", good + "\nmobile_base:\n  arm_base_height: 0.5\n");
  expect_error(panda_urdf(), f, {f, "mobile_base.max_velocity"});
  f = t.write("base2.yaml", good +
                                "\nmobile_base:\n  arm_base_height: 0.5\n  max_velocity: [2, 0]\n"
                                "  max_acceleration: [4, 4]\n  max_jerk: [1000, 1000]\n"
                                "  footprint: [0.7, 0.5]\n");
  expect_error(panda_urdf(), f, {f, "mobile_base.max_velocity[1]"});
  f = t.write("base3.yaml", good +
                                "\nmobile_base:\n  arm_base_height: 0.5\n  max_velocity: [2, 2]\n"
                                "  max_acceleration: [4, 4]\n  max_jerk: [1000, 1000]\n"
                                "  footprint: [0.7, 0.5]\n  wheels: 4\n");
  expect_error(panda_urdf(), f, {f, "mobile_base.wheels", "unknown key"});
}

// The DoF cap (kMaxDofs, throwkit/dof.hpp): a chain with more arm joints, or arm joints plus the
// two mobile-base axes above it, is refused with the file and the count named; at the cap it loads.
TEST(RobotModelErrors, MoreThanMaxDofs) {
  TempDir t;
  auto chain = [&](int joints, bool base) {
    std::string urdf = "<robot name='chain'>\n  <link name='l0'/>\n";
    std::string ones;
    for (int k = 1; k <= joints; ++k) {
      const std::string K = std::to_string(k);
      urdf += "  <joint name='j" + K + "' type='revolute'><parent link='l" + std::to_string(k - 1) +
              "'/><child link='l" + K +
              "'/><origin xyz='0 0 0.1'/><axis xyz='0 0 1'/><limit lower='-1' upper='1' velocity='1' "
              "effort='10'/></joint>\n  <link name='l" + K +
              "'><inertial><mass value='1'/><inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' "
              "izz='0.01'/></inertial></link>\n";
      ones += (k > 1 ? ", " : "") + std::string("1.0");
    }
    urdf += "</robot>\n";
    std::string yaml = "tool_link: l" + std::to_string(joints) + "\nacceleration: [" + ones +
                       "]\njerk: [" + ones + "]\n";
    if (base)
      yaml += "mobile_base:\n  arm_base_height: 0.5\n  max_velocity: [1, 1]\n  max_acceleration: [1, 1]\n"
              "  max_jerk: [10, 10]\n  footprint: [0.5, 0.5]\n";
    const std::string name = "chain" + std::to_string(joints) + (base ? "b" : "");
    return std::make_pair(t.write(name + ".urdf", urdf), t.write(name + ".limits.yaml", yaml));
  };
  const std::string cap = std::to_string(kMaxDofs), over = std::to_string(kMaxDofs + 1);
  {
    auto [u, l] = chain(kMaxDofs + 1, false);
    expect_error(u, l, {u, over + " revolute joints", cap});
  }
  {
    auto [u, l] = chain(kMaxDofs - 1, true);
    expect_error(u, l, {u, l, over + " DoFs", "mobile-base", cap});
  }
  {
    auto [u, l] = chain(kMaxDofs, false);
    EXPECT_EQ(load_robot_model(u, l).total_dof(), kMaxDofs);
  }
  {
    auto [u, l] = chain(kMaxDofs - 2, true);
    EXPECT_EQ(load_robot_model(u, l).total_dof(), kMaxDofs);
  }
}
