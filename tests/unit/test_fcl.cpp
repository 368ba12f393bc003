// feasibility/fcl against independent references written here (no FCL):
//  - closed-form lowest points of spheres, cylinders and boxes posed by FK, against the
//    mounting plane, over 600 seeded random configurations;
//  - a trajectory that dips through the table between two coarse samples is still caught;
//  - the sampling bound: the largest point speed measured by finite differences never exceeds
//    the checker's bound, and a passing trajectory keeps >= (1 - f/2) c at every 0.1 ms;
//  - the plugin through the registry: reason names link, obstacle, time and distance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "reference/fcl_v1/collision_checker_v1.hpp"
#include "throwkit/config.hpp"
#include "throwkit/feasibility.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/registry.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/trajectory.hpp"
#include "throwkit_apps/experiment_range.hpp"
#include "throwkit_fcl/collision_checker.hpp"

using namespace throwkit;
using fcl_check::CollisionChecker;

namespace {

throwkit::Setup& panda() {
  static std::shared_ptr<throwkit::Setup> s = [] {
    Config cfg = load_config(std::string(THROWKIT_SOURCE_DIR) + "/configs/panda_ball.yaml");
    return make_setup(cfg, SetupOptions{.load_plugins = false, .progress = false});
  }();
  return *s;
}

// The config's environment with the mounting surface replaced by the plane z = 0 (the closed-form
// plane reference below); the default config mounts the arm on a box-shaped table.
Environment plane_env() {
  Environment e = panda().config.env;
  e.mounting.type = MountingSurface::Type::Plane;
  e.mounting.height = 0.0;
  return e;
}

// Lowest z of a primitive with world pose T (closed form).
double lowest_z(const CollisionPrimitive& p, const Eigen::Isometry3d& T) {
  const Eigen::Vector3d c = T.translation();
  const Eigen::Matrix3d R = T.linear();
  switch (p.type) {
    case CollisionPrimitive::Type::Sphere: return c.z() - p.radius;
    case CollisionPrimitive::Type::Cylinder: {
      const double az = std::abs(R(2, 2));
      return c.z() - 0.5 * p.length * az - p.radius * std::sqrt(std::max(0.0, 1 - az * az));
    }
    case CollisionPrimitive::Type::Box:
      return c.z() - 0.5 * (p.box.x() * std::abs(R(2, 0)) + p.box.y() * std::abs(R(2, 1)) +
                            p.box.z() * std::abs(R(2, 2)));
  }
  return 0;
}

struct Lowest {
  double z = 1e9;
  std::string link;
};

// Reference: the lowest point of every primitive not in `excluded`, and of the held object.
Lowest reference_lowest(const RobotModel& m, const ObjectModel& obj, const Eigen::VectorXd& q,
                        const std::vector<int>& excluded, bool object) {
  RobotWorkspace ws(m);
  forward_kinematics(m, ws, q.head(m.dof()));
  Lowest lo;
  for (size_t k = 0; k < m.collisions.size(); ++k) {
    const auto& p = m.collisions[k];
    if (p.body < 0) continue;
    if (std::find(excluded.begin(), excluded.end(), static_cast<int>(k)) != excluded.end()) continue;
    const double z = lowest_z(p, ws.body_pose[static_cast<size_t>(p.body)] * p.origin);
    if (z < lo.z) lo = {z, p.link};
  }
  if (object) {
    const Eigen::Vector3d c = (ws.tool * obj.grasp).translation();
    const double z = c.z() - 0.5 * obj.size.x();  // the ball
    if (z < lo.z) lo = {z, "object"};
  }
  return lo;
}

std::string vec(const Eigen::VectorXd& v) {
  std::ostringstream o;
  o.precision(17);
  for (int i = 0; i < v.size(); ++i) o << (i ? ", " : "") << v[i];
  return o.str();
}

Eigen::VectorXd random_q(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int i = 0; i < m.dof(); ++i)
    q[i] = std::uniform_real_distribution<double>(m.limits.q_min[i], m.limits.q_max[i])(rng);
  return q;
}

// A trajectory that holds q0 except DoF `dof`, which moves at speed w from q0[dof] for `t1`
// seconds, then back at -w, then holds; total duration `total`.
Trajectory bump(const Eigen::VectorXd& q0, int dof, double w, double t_start, double t1,
                double total) {
  Trajectory tr(static_cast<int>(q0.size()));
  for (int i = 0; i < q0.size(); ++i) {
    if (i != dof) {
      tr.append(i, {0, total, q0[i], 0, 0, 0});
      continue;
    }
    tr.append(i, {0, t_start, q0[i], 0, 0, 0});
    tr.append(i, {t_start, t1, q0[i], w, 0, 0});
    tr.append(i, {t_start + t1, t1, q0[i] + w * t1, -w, 0, 0});
    tr.append(i, {t_start + 2 * t1, total - t_start - 2 * t1, q0[i], 0, 0, 0});
  }
  tr.set_times(total, total);
  return tr;
}

}  // namespace

TEST(FclChecker, ExclusionsAreTheMountedBodyOnly) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  CollisionChecker ck(s.robot, &s.object, plane_env(), p);
  std::cout << ck.describe();
  // Independent rule: link1 (body 0) turns about the vertical axis only, so its primitives keep
  // their height; exactly those that reach below h + c are excluded, plus the base's own
  // primitives (mounted on the surface). Nothing else.
  RobotWorkspace ws(s.robot);
  forward_kinematics(s.robot, ws, Eigen::VectorXd::Zero(s.robot.dof()));
  std::vector<int> expect;
  const double h = 0.0, c = s.config.env.mounting.clearance;
  for (size_t k = 0; k < s.robot.collisions.size(); ++k) {
    const auto& cp = s.robot.collisions[k];
    if (cp.body < 0 || (cp.body == 0 && lowest_z(cp, ws.body_pose[0] * cp.origin) <= h + c))
      expect.push_back(static_cast<int>(k));
  }
  EXPECT_FALSE(expect.empty());
  EXPECT_EQ(ck.surface_excluded(), expect);
  EXPECT_GT(ck.self_pairs(), 100);
}

TEST(FclChecker, PlaneVerdictMatchesClosedFormOnRandomConfigurations) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  p.check_self = false;  // the reference covers the mounting surface only
  CollisionChecker ck(s.robot, &s.object, plane_env(), p);
  const auto excluded = ck.surface_excluded();
  const double h = 0.0, c = ck.clearance();
  std::mt19937 rng(20240601);
  int hits = 0, clear = 0, n = 600;
  for (int it = 0; it < n; ++it) {
    const Eigen::VectorXd q = random_q(s.robot, rng);
    const Lowest ref = reference_lowest(s.robot, s.object, q, excluded, true);
    const bool ref_hit = ref.z <= h + c;
    if (std::abs(ref.z - (h + c)) < 1e-9) continue;  // on the boundary: either verdict is right
    const fcl_check::Result r = ck.check_configuration(q, true);
    ASSERT_EQ(!r.ok, ref_hit) << "seed 20240601 sample " << it << " q = [" << vec(q)
                              << "], reference lowest point " << ref.z << " (" << ref.link
                              << "), checker: " << (r.ok ? "clear" : r.reason);
    if (!r.ok) {
      ++hits;
      // The reported signed distance is that of some primitive of the named link.
      RobotWorkspace ws(s.robot);
      forward_kinematics(s.robot, ws, q);
      bool found = false;
      if (r.link == "object")
        found = std::abs((ws.tool * s.object.grasp).translation().z() - 0.5 * s.object.size.x() - h -
                         r.distance) < 1e-4;
      for (const auto& cp : s.robot.collisions)
        if (cp.link == r.link && cp.body >= 0 &&
            std::abs(lowest_z(cp, ws.body_pose[static_cast<size_t>(cp.body)] * cp.origin) - h -
                     r.distance) < 1e-4)
          found = true;
      EXPECT_TRUE(found) << "distance " << r.distance << " matches no primitive of " << r.link
                         << " at q = [" << vec(q) << "]";
    } else {
      ++clear;
    }
  }
  std::cout << "colliding " << hits << ", clear " << clear << " of " << n << "\n";
  EXPECT_GT(hits, n / 10);
  EXPECT_GT(clear, n / 10);
}

TEST(FclChecker, HeldObjectCountsUntilReleaseOnly) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  p.check_self = false;
  CollisionChecker ck(s.robot, &s.object, plane_env(), p);
  const auto excluded = ck.surface_excluded();
  const double h = 0.0, c = ck.clearance();
  // Find configurations where only the ball (not the hand) is within clearance.
  std::mt19937 rng(7);
  int found = 0;
  for (int it = 0; it < 20000 && found < 5; ++it) {
    const Eigen::VectorXd q = random_q(s.robot, rng);
    const Lowest robot = reference_lowest(s.robot, s.object, q, excluded, false);
    const Lowest with = reference_lowest(s.robot, s.object, q, excluded, true);
    if (robot.z > h + c + 1e-6 && with.z < h + c - 1e-6) {
      ++found;
      EXPECT_FALSE(ck.check_configuration(q, true).ok) << "q = [" << vec(q) << "]";
      EXPECT_TRUE(ck.check_configuration(q, false).ok) << "q = [" << vec(q) << "]";
    }
  }
  EXPECT_GE(found, 1);
}

TEST(FclChecker, DipBetweenCoarseSamplesIsCaught) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  p.check_self = false;
  CollisionChecker ck(s.robot, &s.object, plane_env(), p);
  const auto excluded = ck.surface_excluded();
  const double h = 0.0, c = ck.clearance();
  // A pose with the hand low over the table: search joint 2 (shoulder) for the angle at which
  // the reference lowest point is 3 cm above clearance, and the angle 4 cm further down.
  Eigen::VectorXd q0 = 0.5 * (s.robot.limits.q_min + s.robot.limits.q_max);
  q0[3] = -2.2;
  double lo = 0.0, hi = s.robot.limits.q_max[1];
  auto low_at = [&](double a) {
    Eigen::VectorXd q = q0;
    q[1] = a;
    return reference_lowest(s.robot, s.object, q, excluded, true).z;
  };
  ASSERT_GT(low_at(lo), h + c + 0.03);
  ASSERT_LT(low_at(hi), h - 0.02) << "pose does not reach the table";
  auto solve = [&](double target) {
    double a = lo, b = hi;
    for (int i = 0; i < 60; ++i) {
      const double m = 0.5 * (a + b);
      (low_at(m) > target ? a : b) = m;
    }
    return 0.5 * (a + b);
  };
  const double a_up = solve(h + c + 0.03), a_down = solve(h - 0.01);
  q0[1] = a_up;
  // Out and back in 2 x 15 ms, starting at 42.5 ms: between coarse samples 40 ms apart.
  const double t1 = 0.015, w = (a_down - a_up) / t1, t_start = 0.0425, total = 0.2;
  Trajectory tr = bump(q0, 1, w, t_start, t1, total);
  // The reference (dense, 0.05 ms) sees the dip; coarse samples at 40 ms do not.
  bool dense_hit = false;
  double first = -1;
  for (double t = 0; t <= total; t += 5e-5) {
    JointState st = tr.state_at(t);
    if (reference_lowest(s.robot, s.object, st.q, excluded, true).z <= h + c) {
      dense_hit = true;
      if (first < 0) first = t;
    }
  }
  ASSERT_TRUE(dense_hit);
  for (double t = 0; t <= total + 1e-9; t += 0.04)
    ASSERT_TRUE(ck.check_configuration(tr.state_at(t).q, true).ok)
        << "coarse sample t = " << t << " already collides; the test would not test density";
  const fcl_check::Result r = ck.check_trajectory(tr);
  EXPECT_FALSE(r.ok) << "dip through the table at t ~ " << first << " missed, step " << r.step;
  EXPECT_GE(r.time, first - r.step);
  EXPECT_LE(r.time, t_start + 2 * t1);
  std::cout << r.reason << " (" << r.samples << " samples)\n";
}

TEST(FclChecker, SpeedBoundHoldsAndPassingTrajectoriesKeepTheGuaranteedDistance) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  p.check_self = false;
  CollisionChecker ck(s.robot, &s.object, plane_env(), p);
  const auto excluded = ck.surface_excluded();
  const double h = 0.0, c = ck.clearance(), f = p.sample_fraction;
  auto gen = PluginRegistry::instance().create<TrajectoryGenerator>("trajectory/jerk_limited");
  gen->configure(s.ctx, YamlReader(YAML::Node(), "test", "params"));
  const KinematicLimits lim = kinematic_limits(s.robot);
  std::mt19937 rng(99);
  int passed = 0, failed = 0;
  for (int it = 0; it < 40; ++it) {
    TrajectoryRequest rq;
    rq.start = JointState::zeros(s.robot.dof());
    rq.target = JointState::zeros(s.robot.dof());
    rq.start.q = 0.5 * (s.robot.limits.q_min + s.robot.limits.q_max);
    for (int i = 0; i < s.robot.dof(); ++i) {
      const double span = 0.35 * (s.robot.limits.q_max[i] - s.robot.limits.q_min[i]);
      rq.target.q[i] = rq.start.q[i] + std::uniform_real_distribution<double>(-span, span)(rng);
      rq.target.q[i] = std::clamp(rq.target.q[i], s.robot.limits.q_min[i] + 0.05, s.robot.limits.q_max[i] - 0.05);
      rq.target.qd[i] = std::uniform_real_distribution<double>(-0.6, 0.6)(rng) * s.robot.limits.qd_max[i];
    }
    auto res = gen->generate(rq, lim);
    if (!res.ok) continue;
    const Trajectory& tr = res.trajectory;
    // Measured point speeds (finite differences of primitive centres and the object) <= bound.
    const double dt_ck = ck.sampling_step(tr);
    double vmax_meas = 0;
    RobotWorkspace ws(s.robot);
    std::vector<Eigen::Vector3d> prev;
    const double h_fd = 1e-4;
    for (double t = 0; t <= tr.duration(); t += h_fd) {
      forward_kinematics(s.robot, ws, tr.state_at(t).q);
      std::vector<Eigen::Vector3d> pts;
      for (const auto& cp : s.robot.collisions)
        if (cp.body >= 0) pts.push_back((ws.body_pose[static_cast<size_t>(cp.body)] * cp.origin).translation());
      pts.push_back((ws.tool * s.object.grasp).translation());
      if (!prev.empty())
        for (size_t k = 0; k < pts.size(); ++k) vmax_meas = std::max(vmax_meas, (pts[k] - prev[k]).norm() / h_fd);
      prev = pts;
    }
    EXPECT_LE(vmax_meas * dt_ck, f * c * (1 + 1e-6)) << "trajectory " << it;
    const fcl_check::Result r = ck.check_trajectory(tr);
    if (r.ok) {
      ++passed;
      double worst = 1e9, t_worst = 0;
      for (double t = 0; t <= tr.duration(); t += 1e-4) {
        const double z = reference_lowest(s.robot, s.object, tr.state_at(t).q, excluded,
                                          t <= tr.target_time()).z;
        if (z < worst) worst = z, t_worst = t;
      }
      EXPECT_GE(worst - h, (1 - 0.5 * f) * c - 1e-9)
          << "trajectory " << it << " passed but comes within " << worst - h << " m at t = " << t_worst;
    } else {
      ++failed;
      const JointState st = tr.state_at(r.time);
      EXPECT_LE(reference_lowest(s.robot, s.object, st.q, excluded, r.time <= tr.target_time()).z,
                h + c + 1e-9)
          << "trajectory " << it << " rejected at t = " << r.time << " where the reference is clear: "
          << r.reason;
    }
  }
  std::cout << "passed " << passed << ", rejected " << failed << "\n";
  EXPECT_GT(passed, 0);
  EXPECT_GT(failed, 0);
}

TEST(FclPlugin, ReasonNamesLinkObstacleTimeAndDistance) {
  throwkit::Setup& s = panda();
  auto f = PluginRegistry::instance().create<FeasibilityChecker>("feasibility/fcl");
  f->configure(s.ctx, YamlReader(YAML::Node(), "test", "params"));
  EXPECT_TRUE(f->capabilities().checks);
  EXPECT_TRUE(f->capabilities().mobile_base);
  ThrowQuery q;
  q.box = s.config.env.box;
  q.box.center = Eigen::Vector3d(0.9, 0.3, -0.2);
  q.current = JointState::zeros(s.robot.dof());
  ThrowCandidate cand;
  cand.q = 0.5 * (s.robot.limits.q_min + s.robot.limits.q_max);
  cand.q[1] = 1.6;
  cand.q[3] = -0.5;  // stretched forward and down: through the table
  cand.qd = Eigen::VectorXd::Zero(s.robot.dof());
  CheckResult r = f->check(q, cand, nullptr);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.reason.find("link '"), std::string::npos) << r.reason;
  // The obstacle: the mounting surface or another link (this pose also folds link3 onto link1).
  EXPECT_TRUE(r.reason.find("mounting surface") != std::string::npos ||
              r.reason.find(" of link '") != std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("t = "), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(" m of "), std::string::npos) << r.reason;
  std::cout << r.reason << "\n";
}

TEST(FclPlugin, UnknownAndBadParametersAreErrors) {
  throwkit::Setup& s = panda();
  auto f = PluginRegistry::instance().create<FeasibilityChecker>("feasibility/fcl");
  auto cfg = [&](const std::string& yaml) {
    f->configure(s.ctx, YamlReader(YAML::Load(yaml), "test.yaml", "params"));
  };
  EXPECT_THROW(cfg("{clearence: 0.02}"), Error);
  EXPECT_THROW(cfg("{sample_fraction: 0}"), Error);
  EXPECT_THROW(cfg("{sample_fraction: 2}"), Error);
  EXPECT_THROW(cfg("{reference_q: [0, 0]}"), Error);
  EXPECT_THROW(cfg("{allowed_pairs: [[panda_link5, no_such_link]]}"), Error);
  // a non-scalar link name is a throwkit::Error naming the key, not a yaml-cpp exception
  EXPECT_THROW(cfg("{allowed_pairs: [[panda_link5, [panda_link7]]]}"), Error);
  EXPECT_THROW(cfg("{allowed_pairs: [[{a: 1}, panda_link7]]}"), Error);
  EXPECT_NO_THROW(cfg("{clearance: 0.03, allowed_pairs: [[panda_link5, panda_link7]]}"));
}

TEST(FclChecker, BoxSurfaceVerdictMatchesClosedFormForSpheres) {
  // The config's box-shaped table. Reference: the checker on the robot's sphere primitives only
  // (cylinders removed from a copy of the model), against point-to-box distances in closed form:
  // a sphere (r, centre x) is within clearance c of the box iff dist(x, box grown by c) <= r (the
  // checker grows the box by c on each side: a conservative superset of the c-neighbourhood).
  throwkit::Setup& s = panda();
  ASSERT_EQ(s.config.env.mounting.type, MountingSurface::Type::Box);
  RobotModel spheres = s.robot;
  spheres.collisions.erase(std::remove_if(spheres.collisions.begin(), spheres.collisions.end(),
                                          [](const CollisionPrimitive& cp) {
                                            return cp.type != CollisionPrimitive::Type::Sphere;
                                          }),
                           spheres.collisions.end());
  fcl_check::Params p;
  p.check_self = false;
  CollisionChecker ck(spheres, &s.object, s.config.env, p);
  const auto excluded = ck.surface_excluded();
  const auto& ms = s.config.env.mounting;
  const Eigen::Vector3d half = 0.5 * ms.box_size + Eigen::Vector3d::Constant(ck.clearance());
  std::mt19937 rng(4242);
  int hits = 0, n = 600;
  for (int it = 0; it < n; ++it) {
    const Eigen::VectorXd q = random_q(spheres, rng);
    RobotWorkspace ws(spheres);
    forward_kinematics(spheres, ws, q);
    double worst = 1e9;
    auto test = [&](const Eigen::Vector3d& x, double r) {
      worst = std::min(worst, ((x - ms.box_center).cwiseAbs() - half).cwiseMax(0.0).norm() - r);
    };
    for (size_t k = 0; k < spheres.collisions.size(); ++k) {
      const auto& cp = spheres.collisions[k];
      if (cp.body < 0 || std::count(excluded.begin(), excluded.end(), static_cast<int>(k))) continue;
      test((ws.body_pose[static_cast<size_t>(cp.body)] * cp.origin).translation(), cp.radius);
    }
    test((ws.tool * s.object.grasp).translation(), 0.5 * s.object.size.x());
    if (std::abs(worst) < 1e-9) continue;
    const auto r = ck.check_configuration(q, true);
    ASSERT_EQ(!r.ok, worst < 0) << "seed 4242 sample " << it << " q = [" << vec(q)
                                << "], reference margin " << worst << ", checker: " << r.reason;
    hits += !r.ok;
  }
  std::cout << "colliding " << hits << " of " << n << "\n";
  EXPECT_GT(hits, n / 20);
  EXPECT_LT(hits, n - n / 20);
}

TEST(FclChecker, FlightIntoTheNearWallIsCaught) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  CollisionChecker ck(s.robot, &s.object, s.config.env, p);
  auto flight = PluginRegistry::instance().create<FlightModel>("flight/gravity");
  flight->configure(s.ctx, YamlReader(YAML::Node(), "test", "params"));
  TargetBox box = s.config.env.box;
  box.center = Eigen::Vector3d(0.9, 0.0, -0.2);
  box.yaw = 0;
  // Closed-form reference: a horizontal throw from x = 0.5, z = -0.1 at speed v lands at
  // x(t) with z(t) = -0.1 - g t^2 / 2; it must cross x = 0.9 - L/2 (near wall) above the rim
  // z = -0.2 (+ radius) or hit the wall. Choose v so the centre crosses the wall plane 1 cm
  // below the rim: a hit; and one that drops into the middle of the opening: clear.
  const double g = 9.81, xw = 0.9 - 0.5 * box.size.x(), r = 0.5 * s.object.size.x();
  auto speed_for = [&](double z_cross) {
    const double t = std::sqrt(2 * (-0.1 - z_cross) / g);
    return (xw - r - 0.5) / t;  // reaches the wall's outer face minus radius at z_cross
  };
  ObjectState hit{{0.5, 0, -0.1}, {speed_for(-0.2 - 0.01), 0, 0}};
  // Reaches the opening centre at rim height: well above the near wall, short of the far one.
  ObjectState over{{0.5, 0, -0.1}, {0.4 / std::sqrt(0.2 / g), 0, 0}};
  const auto rh = ck.check_flight(hit, box, 0.15, *flight);
  EXPECT_FALSE(rh.ok);
  EXPECT_NE(rh.reason.find("near"), std::string::npos) << rh.reason;
  const auto ro = ck.check_flight(over, box, 0.15, *flight);
  EXPECT_TRUE(ro.ok) << ro.reason;
}

// Robot and held object against the target box (walls and floor), closed-form placements: the
// box is put so that its near wall's plane passes through the held ball's centre (distance 0 <
// radius + clearance: a hit), or 3 m further along x (beyond the arm's reach: clear).
TEST(FclChecker, TargetBoxWallThroughTheHeldObjectIsCaught) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  CollisionChecker ck(s.robot, &s.object, s.config.env, p);
  RobotWorkspace ws(s.robot);
  std::mt19937 rng(11);
  const double depth = 0.15, L = s.config.env.box.size.x(), th = p.rim_thickness;
  for (int it = 0; it < 20; ++it) {
    const Eigen::VectorXd q = random_q(s.robot, rng);
    forward_kinematics(s.robot, ws, q.head(s.robot.dof()));
    const Eigen::Vector3d ball = ws.tool * s.object.grasp.translation();
    Trajectory hold(s.robot.total_dof());
    for (int i = 0; i < s.robot.total_dof(); ++i) hold.append(i, JerkSegment{0.0, 0.05, q[i], 0.0, 0.0, 0.0});
    hold.set_times(0.05, 0.05);  // held throughout
    TargetBox box = s.config.env.box;
    box.yaw = 0;
    // near wall centred on x = box.x - (L + th) / 2: through the ball's centre; ball 5 cm below the rim
    box.center = ball + Eigen::Vector3d(0.5 * (L + th), 0.0, 0.05);
    const auto hit = ck.check_trajectory_box(hold, box, depth);
    EXPECT_FALSE(hit.ok) << "q = [" << vec(q) << "], ball " << ball.transpose();
    EXPECT_NE(hit.reason.find("target box"), std::string::npos) << hit.reason;
    box.center = ball + Eigen::Vector3d(3.0, 0.0, 0.05);
    const auto far = ck.check_trajectory_box(hold, box, depth);
    EXPECT_TRUE(far.ok) << "q = [" << vec(q) << "]: " << far.reason;
  }
}

// The sweep skips samples at which a sphere bound proves that no test can fail (the schedule in
// collision_checker.cpp). Reference: every sample of the same grid (k * step, plus the release
// instant) checked one by one with check_configuration(), which does not skip. Both must agree on
// pass/fail, the failure time, link and obstacle; surface and self collisions, held object,
// seeded random motions (many collide).
TEST(FclChecker, SkippingSweepAgreesWithEverySampleChecked) {
  throwkit::Setup& s = panda();
  CollisionChecker ck(s.robot, &s.object, s.config.env, fcl_check::Params{});
  auto gen = PluginRegistry::instance().create<TrajectoryGenerator>("trajectory/jerk_limited");
  gen->configure(s.ctx, YamlReader(YAML::Node(), "test", "params"));
  const KinematicLimits lim = kinematic_limits(s.robot);
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, rejected = 0, skipped_total = 0;
  for (int it = 0; it < 60; ++it) {
    TrajectoryRequest rq;
    rq.start = JointState::zeros(s.robot.dof());
    rq.target = JointState::zeros(s.robot.dof());
    for (int i = 0; i < s.robot.dof(); ++i) {
      const double lo = lim.q_min[i], span = lim.q_max[i] - lim.q_min[i];
      rq.start.q[i] = lo + span * (0.1 + 0.8 * u(rng));
      rq.target.q[i] = lo + span * (0.1 + 0.8 * u(rng));
      rq.target.qd[i] = (u(rng) - 0.5) * lim.qd_max[i];
    }
    auto res = gen->generate(rq, lim);
    if (!res.ok) continue;
    const Trajectory& tr = res.trajectory;
    const fcl_check::Result r = ck.check_trajectory(tr);
    // reference: the same grid, every sample
    const double dt = ck.sampling_step(tr), T = tr.duration(), t_rel = tr.target_time();
    std::vector<double> times;
    const long steps = static_cast<long>(std::ceil(T / dt - 1e-9));
    bool rel_done = !(t_rel > 0 && t_rel < T);
    for (long k = 0; k <= steps; ++k) {
      const double t = std::min(static_cast<double>(k) * dt, T);
      if (!rel_done && t > t_rel) {
        rel_done = true;
        times.push_back(t_rel);
      }
      times.push_back(t);
    }
    fcl_check::Result ref;
    int checked = 0;
    for (double t : times) {
      ++checked;
      ref = ck.check_configuration(tr.state_at(t).q, t <= t_rel, t);
      if (!ref.ok) break;
    }
    ++compared;
    rejected += !ref.ok;
    if (r.ok) skipped_total += checked - r.samples;
    ASSERT_EQ(r.ok, ref.ok) << "motion " << it << " from [" << vec(rq.start.q) << "] to [" << vec(rq.target.q)
                            << "]: sweep " << (r.ok ? "passes" : r.reason) << ", every sample "
                            << (ref.ok ? "passes" : ref.reason);
    if (!r.ok) {
      EXPECT_DOUBLE_EQ(r.time, ref.time) << "motion " << it;
      EXPECT_EQ(r.link, ref.link) << "motion " << it;
      EXPECT_EQ(r.obstacle, ref.obstacle) << "motion " << it;
    }
  }
  std::cout << compared << " motions compared, " << rejected << " rejected; the passing ones skipped "
            << skipped_total << " samples\n";
  EXPECT_GT(compared, 30);
  EXPECT_GT(rejected, 0);
  EXPECT_LT(rejected, compared);
}

namespace {
// Distance from point z (primitive frame) to a primitive shape (closed forms; 0 inside).
double shape_distance(const CollisionChecker::RateEntity& e, const Eigen::Vector3d& z) {
  switch (static_cast<CollisionPrimitive::Type>(e.type)) {
    case CollisionPrimitive::Type::Sphere: return std::max(0.0, z.norm() - e.radius);
    case CollisionPrimitive::Type::Cylinder: {
      const double dr = std::max(0.0, std::hypot(z.x(), z.y()) - e.radius);
      const double dz = std::max(0.0, std::abs(z.z()) - 0.5 * e.length);
      return std::hypot(dr, dz);
    }
    case CollisionPrimitive::Type::Box: return (z.cwiseAbs() - 0.5 * e.box).cwiseMax(0.0).norm();
  }
  return 0;
}

// Points on a primitive's surface (primitive frame): extreme points and a ring of others.
std::vector<Eigen::Vector3d> shape_points(const CollisionChecker::RateEntity& e) {
  std::vector<Eigen::Vector3d> pts;
  if (e.point) return {Eigen::Vector3d::Zero()};
  switch (static_cast<CollisionPrimitive::Type>(e.type)) {
    case CollisionPrimitive::Type::Sphere:
      for (int i = 0; i < 3; ++i)
        for (double sgn : {-1.0, 1.0}) pts.push_back(sgn * e.radius * Eigen::Vector3d::Unit(i));
      for (int k = 0; k < 8; ++k)
        pts.push_back(e.radius / std::sqrt(3.0) * Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1));
      break;
    case CollisionPrimitive::Type::Cylinder:
      for (int k = 0; k < 16; ++k) {
        const double a = 2 * M_PI * k / 16;
        for (double z : {-0.5 * e.length, 0.0, 0.5 * e.length})
          pts.emplace_back(e.radius * std::cos(a), e.radius * std::sin(a), z);
      }
      break;
    case CollisionPrimitive::Type::Box:
      for (int k = 0; k < 8; ++k)
        pts.push_back(0.5 * e.box.cwiseProduct(Eigen::Vector3d(k & 1 ? 1 : -1, k & 2 ? 1 : -1, k & 4 ? 1 : -1)));
      break;
  }
  return pts;
}
}  // namespace

// The schedule's rate constants against finite differences of the model's own forward
// kinematics: turning one joint by h at random configurations moves no sample point of any
// primitive shape (surface points: rim, corners, poles), centre or group centre by more than
// k_j h away from where the entity was (distance to the unmoved shape, closed form).
TEST(FclChecker, RateConstantsBoundTheMotionOfEveryEntity) {
  throwkit::Setup& s = panda();
  const RobotModel& m = s.robot;
  CollisionChecker ck(m, &s.object, s.config.env, fcl_check::Params{});
  const auto ents = ck.rate_entities();
  ASSERT_FALSE(ents.empty());
  RobotWorkspace w0(m), w1(m);
  std::mt19937 rng(77);
  const double h = 1e-5;
  double worst = 0;  // largest measured / bound (tightness, printed)
  long checks = 0;
  auto pose = [&](const RobotWorkspace& w, int k) {
    return k < 0 ? Eigen::Isometry3d::Identity() : w.body_pose[static_cast<size_t>(k)];
  };
  for (int it = 0; it < 300; ++it) {
    const Eigen::VectorXd q = random_q(m, rng);
    forward_kinematics(m, w0, q);
    for (int j = 0; j < m.dof(); ++j) {
      Eigen::VectorXd q1 = q;
      q1[j] += h;
      forward_kinematics(m, w1, q1);
      for (size_t ei = 0; ei < ents.size(); ++ei) {
        const auto& e = ents[ei];
        const int k = e.body;
        // the entity's motion in its own frame: seen from the base (j <= k) or from body j (j > k)
        const Eigen::Isometry3d M = j <= k ? pose(w0, k).inverse() * pose(w1, k)
                                           : pose(w0, k).inverse() * pose(w0, j) * pose(w1, j).inverse() * pose(w0, k);
        const double bound = e.k[static_cast<size_t>(j)] * h;
        for (const Eigen::Vector3d& pl : shape_points(e)) {
          const Eigen::Vector3d x = e.origin * pl;
          const Eigen::Vector3d z = e.origin.inverse() * (M * x);
          const double moved = e.point ? (M * x - x).norm() : shape_distance(e, z);
          ++checks;
          if (bound > 1e-3 * h) worst = std::max(worst, moved / bound);
          ASSERT_LE(moved, bound * (1 + 1e-6) + 1e-12)
              << "entity " << ei << " (body " << k << (e.point ? ", point" : ", shape type " + std::to_string(e.type))
              << "), joint " << j << ", q = [" << vec(q) << "]: moved " << moved << " m for " << h
              << " rad, bound " << bound;
        }
      }
    }
  }
  std::cout << checks << " point motions checked; largest measured/bound " << worst << "\n";
  EXPECT_GT(worst, 0.5);  // the constants are not vacuous: some motion comes close to its bound
}

// The combined bounds the schedule uses, against random joint velocities: between two centres on
// bodies a < b, |d/dt distance| <= sum_{a < j <= b} |qd_j| min(k_j(A), k_j(B)); a group centre
// against the world moves at most sum_{j <= body} |qd_j| k_j.
TEST(FclChecker, PairAndWorldRateBoundsHoldForRandomVelocities) {
  throwkit::Setup& s = panda();
  const RobotModel& m = s.robot;
  CollisionChecker ck(m, &s.object, s.config.env, fcl_check::Params{});
  const auto ents = ck.rate_entities();
  std::vector<size_t> pts;  // point entities
  for (size_t i = 0; i < ents.size(); ++i)
    if (ents[i].point) pts.push_back(i);
  RobotWorkspace w0(m), w1(m);
  std::mt19937 rng(78);
  const double h = 1e-6;
  double worst = 0;
  auto world = [&](const RobotWorkspace& w, const CollisionChecker::RateEntity& e) {
    return e.body < 0 ? e.origin.translation() : Eigen::Vector3d(w.body_pose[static_cast<size_t>(e.body)] * e.origin.translation());
  };
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd q = random_q(m, rng);
    Eigen::VectorXd qd(m.dof());
    for (int j = 0; j < m.dof(); ++j) qd[j] = std::uniform_real_distribution<double>(-1, 1)(rng) * m.limits.qd_max[j];
    forward_kinematics(m, w0, q);
    forward_kinematics(m, w1, q + h * qd);
    for (size_t ia = 0; ia < pts.size(); ++ia) {
      const auto& A = ents[pts[ia]];
      double vw = 0;
      for (int j = 0; j <= A.body; ++j) vw += std::abs(qd[j]) * A.k[static_cast<size_t>(j)];
      const double moved = (world(w1, A) - world(w0, A)).norm();
      ASSERT_LE(moved, vw * h * (1 + 1e-6) + 1e-12) << "entity " << pts[ia] << ", q = [" << vec(q) << "], qd = [" << vec(qd) << "]";
      for (size_t ib = ia + 1; ib < pts.size(); ++ib) {
        const auto& B = ents[pts[ib]];
        if (A.body == B.body) continue;
        double v = 0;
        for (int j = std::min(A.body, B.body) + 1; j <= std::max(A.body, B.body); ++j)
          v += std::abs(qd[j]) * std::min(A.k[static_cast<size_t>(j)], B.k[static_cast<size_t>(j)]);
        const double dd = std::abs((world(w1, A) - world(w1, B)).norm() - (world(w0, A) - world(w0, B)).norm());
        if (v > 1e-3) worst = std::max(worst, dd / (v * h));
        ASSERT_LE(dd, v * h * (1 + 1e-6) + 1e-12)
            << "entities " << pts[ia] << " / " << pts[ib] << ", q = [" << vec(q) << "], qd = [" << vec(qd) << "]";
      }
    }
  }
  std::cout << "largest measured/bound of a centre distance rate " << worst << "\n";
  EXPECT_GT(worst, 0.3);
}

// The checker against the reference checker fcl_check::v1 (tests/reference/fcl_v1):
// the same verdict, time, distance, link, obstacle, reason text and step on random motions,
// with and without a target box in the experiment range.
TEST(FclChecker, SweepResultsAreIdenticalToThePreviousChecker) {
  throwkit::Setup& s = panda();
  fcl_check::Params p;
  p.allowed_pairs = {{"panda_link1", "panda_link3"}};  // as configs/panda_ball.yaml
  CollisionChecker ck_cfg(s.robot, &s.object, s.config.env, p);
  fcl_check::v1::CollisionChecker ck1_cfg(s.robot, &s.object, s.config.env, p);
  // and with every pair checked (link1/link3 then collide often: self-collision rejections)
  CollisionChecker ck_all(s.robot, &s.object, s.config.env, fcl_check::Params{});
  fcl_check::v1::CollisionChecker ck1_all(s.robot, &s.object, s.config.env, fcl_check::Params{});
  RobotWorkspace ws(s.robot);
  auto gen = PluginRegistry::instance().create<TrajectoryGenerator>("trajectory/jerk_limited");
  gen->configure(s.ctx, YamlReader(YAML::Node(), "test", "params"));
  const KinematicLimits lim = kinematic_limits(s.robot);
  std::mt19937 rng(2027);
  std::uniform_real_distribution<double> u(0, 1);
  int compared = 0, failed = 0;
  long samples = 0, samples1 = 0;
  std::map<std::string, int> obstacles;  // what the rejections hit
  for (int it = 0; it < 120; ++it) {
    // half the motions near the joint range middle (mostly passing), half wide (many failures);
    // boxes from 0.3 m (the arm reaches into them) to 1.3 m
    const double w = it % 2 ? 0.4 : 0.8;
    TrajectoryRequest rq;
    rq.start = JointState::zeros(s.robot.dof());
    rq.target = JointState::zeros(s.robot.dof());
    for (int i = 0; i < s.robot.dof(); ++i) {
      const double lo = lim.q_min[i], span = lim.q_max[i] - lim.q_min[i];
      rq.start.q[i] = lo + span * (0.5 - 0.5 * w + w * u(rng));
      rq.target.q[i] = lo + span * (0.5 - 0.5 * w + w * u(rng));
      rq.target.qd[i] = (u(rng) - 0.5) * lim.qd_max[i];
    }
    auto res = gen->generate(rq, lim);
    if (!res.ok) continue;
    // the box where the tool passes at a random time (so that its walls and floor get hit, or
    // nearly), or anywhere in the experiment range
    TargetBox box;
    const double th = 2 * M_PI * u(rng);
    box.yaw = th;
    if (it % 4 < 2) {
      forward_kinematics(s.robot, ws, res.trajectory.state_at(u(rng) * res.trajectory.duration()).q);
      box.center = ws.tool.translation() + Eigen::Vector3d(0.4 * (u(rng) - 0.5), 0.4 * (u(rng) - 0.5), 0.2 * u(rng));
    } else {
      const experiments::ExperimentRange range;
      const double r = range.distance_at(u(rng));
      box.center = Eigen::Vector3d(r * std::cos(th), r * std::sin(th), range.height_at(u(rng)));
    }
    const CollisionChecker& ck = it % 3 ? ck_cfg : ck_all;
    const fcl_check::v1::CollisionChecker& ck1 = it % 3 ? ck1_cfg : ck1_all;
    for (int with_box = 0; with_box < 2; ++with_box) {
      const fcl_check::Result a = with_box ? ck.check_trajectory(res.trajectory, box, s.config.env.box_depth)
                                           : ck.check_trajectory(res.trajectory);
      const fcl_check::Result b = with_box ? ck1.check_trajectory(res.trajectory, box, s.config.env.box_depth)
                                           : ck1.check_trajectory(res.trajectory);
      ++compared;
      failed += !a.ok;
      if (!a.ok) ++obstacles[a.obstacle.substr(0, a.obstacle.find(' ', 7))];
      samples += a.samples;
      samples1 += b.samples;
      const std::string what = "motion " + std::to_string(it) + (with_box ? " with box" : "") + " from [" +
                               vec(rq.start.q) + "] to [" + vec(rq.target.q) + "], qd [" + vec(rq.target.qd) + "]";
      ASSERT_EQ(a.ok, b.ok) << what << ": now " << (a.ok ? "passes" : a.reason) << ", before "
                            << (b.ok ? "passes" : b.reason);
      EXPECT_EQ(a.time, b.time) << what;
      EXPECT_EQ(a.distance, b.distance) << what;
      EXPECT_EQ(a.link, b.link) << what;
      EXPECT_EQ(a.obstacle, b.obstacle) << what;
      EXPECT_EQ(a.reason, b.reason) << what;
      EXPECT_EQ(a.step, b.step) << what;
    }
  }
  std::cout << compared << " sweeps compared, " << failed << " rejected (";
  for (const auto& [o, k] : obstacles) std::cout << o << ": " << k << "; ";
  std::cout << "); samples evaluated " << samples << " (previous checker " << samples1 << ")\n";
  EXPECT_GT(compared, 120);
  EXPECT_GT(failed, 0);
  EXPECT_LT(failed, compared);
}
