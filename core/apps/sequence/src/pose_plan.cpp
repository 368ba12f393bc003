// Pose-to-pose planning (throwkit_apps/pose_plan.hpp): IK of both poses, OMPL RRTConnect against
// the config's FCL scene, rest-to-rest timing through the waypoints, verification, sampling.
#include "throwkit_apps/pose_plan.hpp"

#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>

#include "pose_ik.hpp"
#include "throwkit/error.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/verifier.hpp"
#include "throwkit_fcl/collision_checker.hpp"
#include "throwkit_pneumatic/tool.hpp"

namespace throwkit {
namespace {

using Clock = std::chrono::steady_clock;

std::string num(double v, int prec = 4) {
  std::ostringstream os;
  os.precision(prec);
  os << std::fixed << v;
  return os.str();
}

struct Fail {
  PosePlanStatus status;
  std::string reason;
};

Eigen::Isometry3d to_iso(const PoseQuat& p) {
  const Eigen::Vector4d& c = p.quaternion_xyzw;
  Eigen::Quaterniond q(c[3], c[0], c[1], c[2]);
  q.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = p.position;
  return T;
}

// The joint-space planning problem of one request.
class PosePlanning {
 public:
  PosePlanning(const Setup& setup, const PosePlanOptions& opt)
      : setup_(setup), m_(setup.robot), opt_(opt), ws_(m_) {
    fcl_check::Params params;
    params.check_flight = false;
    params.check_self = true;
    checker_ = std::make_unique<fcl_check::CollisionChecker>(m_, nullptr, setup.config.env, params);
  }

  std::string collision(const Eigen::VectorXd& q) const {
    const auto r = checker_->check_configuration(q, false);
    return r.ok ? std::string() : r.reason;
  }

  // The collision-free IK solution nearest to `near` from `near`, the limits' midpoint and 12
  // seeded random seeds.
  Eigen::VectorXd ik(const Eigen::Isometry3d& target, const Eigen::VectorXd& near, const std::string& what) {
    std::vector<Eigen::VectorXd> seeds = {near, 0.5 * (m_.limits.q_min + m_.limits.q_max)};
    std::mt19937 rng(opt_.seed);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int k = 0; k < 12; ++k) {
      Eigen::VectorXd s(m_.dof());
      for (int i = 0; i < m_.dof(); ++i) s[i] = m_.limits.q_min[i] + (m_.limits.q_max[i] - m_.limits.q_min[i]) * u(rng);
      seeds.push_back(s);
    }
    double best = INFINITY, best_err = INFINITY;
    int converged = 0;
    Eigen::VectorXd q, out;
    std::string first_collision;
    for (const auto& s : seeds) {
      double err = 0;
      const bool ok = sequence_detail::solve_pose_ik(m_, ws_, target, s, q, err);
      best_err = std::min(best_err, err);
      if (!ok) continue;
      ++converged;
      const std::string c = collision(q);
      if (!c.empty()) {
        if (first_collision.empty()) first_collision = c;
        continue;
      }
      if ((q - near).norm() < best) {
        best = (q - near).norm();
        out = q;
      }
    }
    if (out.size() > 0) return out;
    const Eigen::Vector3d p = target.translation();
    if (converged == 0)
      throw Fail{PosePlanStatus::unreachable,
                 what + " (" + num(p.x(), 3) + ", " + num(p.y(), 3) + ", " + num(p.z(), 3) +
                     ") m is unreachable: IK did not converge from " + std::to_string(seeds.size()) +
                     " seeds (least position residual " + num(best_err) + " m)"};
    throw Fail{PosePlanStatus::unreachable, what + ": every IK solution (" + std::to_string(converged) +
                                                ") collides; first: " + first_collision};
  }

  std::vector<Eigen::VectorXd> rrt(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb) {
    namespace ob = ompl::base;
    namespace og = ompl::geometric;
    const int n = m_.dof();
    auto space = std::make_shared<ob::RealVectorStateSpace>(n);
    ob::RealVectorBounds b(n);
    for (int i = 0; i < n; ++i) {
      b.setLow(i, m_.limits.q_min[i]);
      b.setHigh(i, m_.limits.q_max[i]);
    }
    space->setBounds(b);
    og::SimpleSetup ss(space);
    ss.setStateValidityChecker([this, n](const ob::State* s) {
      const auto* v = s->as<ob::RealVectorStateSpace::StateType>();
      Eigen::VectorXd qq(n);
      for (int i = 0; i < n; ++i) qq[i] = v->values[i];
      return collision(qq).empty();
    });
    ss.getSpaceInformation()->setStateValidityCheckingResolution(opt_.resolution);
    ob::ScopedState<> s0(space), s1(space);
    for (int i = 0; i < n; ++i) {
      s0[i] = qa[i];
      s1[i] = qb[i];
    }
    ss.setStartAndGoalStates(s0, s1);
    ss.setPlanner(std::make_shared<og::RRTConnect>(ss.getSpaceInformation()));
    const ob::PlannerStatus status = ss.solve(opt_.time_budget);
    if (status != ob::PlannerStatus::EXACT_SOLUTION)
      throw Fail{PosePlanStatus::no_path, "RRTConnect found no collision-free joint path within " +
                                              num(opt_.time_budget, 2) + " s (status " + status.asString() + ")"};
    og::PathGeometric path = ss.getSolutionPath();
    if (opt_.simplify) og::PathSimplifier(ss.getSpaceInformation()).simplifyMax(path);
    std::vector<Eigen::VectorXd> wp;
    for (size_t k = 0; k < path.getStateCount(); ++k) {
      const auto* v = path.getState(static_cast<unsigned>(k))->as<ob::RealVectorStateSpace::StateType>();
      Eigen::VectorXd x(n);
      for (int i = 0; i < n; ++i) x[i] = v->values[i];
      wp.push_back(x);
    }
    wp.front() = qa;
    wp.back() = qb;
    return wp;
  }

  // Rest-to-rest through the waypoints; verified (a violation, e.g. the tool's Cartesian speed
  // cap on a joint-synchronised segment, retimes with the velocity, acceleration and jerk limits
  // scaled by 0.7, up to kMaxRetime times), and FCL-checked along the timed motion.
  Trajectory time_path(const std::vector<Eigen::VectorXd>& wp) {
    constexpr int kMaxRetime = 6;
    const KinematicLimits full = kinematic_limits(m_);
    const PlannerOptions popt = load_planner_options(setup_.config);
    VerifyOptions vopt = popt.verify;
    vopt.check_cartesian = popt.cartesian_limit && m_.cartesian.max_speed > 0;
    KinematicLimits lim = full;
    std::string why;
    for (int attempt = 0; attempt <= kMaxRetime; ++attempt) {
      const Trajectory traj = time_once(wp, lim);
      const auto viol = verify(traj, m_, vopt);
      if (!viol) {
        const auto r = checker_->check_trajectory(traj);
        if (!r.ok) throw Fail{PosePlanStatus::no_path, "timed motion collides: " + r.reason};
        return traj;
      }
      why = viol->message();
      const double scale = std::pow(0.7, attempt + 1);
      lim.qd_max = full.qd_max * scale;
      lim.qdd_max = full.qdd_max * scale;
      lim.qddd_max = full.qddd_max * scale;
    }
    throw Fail{PosePlanStatus::timing_failed, "verifier, after " + std::to_string(kMaxRetime) +
                                                  " slower retimings: " + why};
  }

  Trajectory time_once(const std::vector<Eigen::VectorXd>& wp, const KinematicLimits& lim) {
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(m_.dof());
    Trajectory traj(m_.dof());
    for (size_t k = 0; k + 1 < wp.size(); ++k) {
      TrajectoryRequest rq;
      rq.start = {wp[k], zero, zero};
      rq.target = {wp[k + 1], zero, zero};
      rq.braking = false;
      TrajectoryResult tr = setup_.trajectory->generate(rq, lim);
      if (!tr.ok)
        throw Fail{PosePlanStatus::timing_failed, "trajectory generator, segment " + std::to_string(k + 1) + ": " + tr.reason};
      Trajectory seg = tr.trajectory;
      seg.set_times(seg.duration(), seg.duration());
      traj.append_trajectory(seg);
    }
    traj.set_times(traj.duration(), traj.duration());
    return traj;
  }

  void sample(PosePlanResult& res) {
    const Trajectory& tr = res.trajectory;
    const int steps = std::max(1, static_cast<int>(std::ceil(tr.duration() / opt_.sample_step - 1e-9)));
    Eigen::VectorXd q(m_.dof()), qd(m_.dof()), qdd(m_.dof());
    for (int k = 0; k <= steps; ++k) {
      const double t = std::min(k * opt_.sample_step, tr.duration());
      tr.sample(t, q, qd, qdd);
      res.times.push_back(t);
      res.poses.push_back(forward_kinematics(m_, ws_, q));
    }
  }

 private:
  const Setup& setup_;
  const RobotModel& m_;
  PosePlanOptions opt_;
  RobotWorkspace ws_;
  std::unique_ptr<fcl_check::CollisionChecker> checker_;
};

Eigen::VectorXd default_near(const Setup& setup, const Eigen::VectorXd& near) {
  const RobotModel& m = setup.robot;
  if (near.size() > 0) return near;
  if (static_cast<int>(setup.config.start_q.size()) == m.dof())
    return Eigen::Map<const Eigen::VectorXd>(setup.config.start_q.data(), m.dof());
  return 0.5 * (m.limits.q_min + m.limits.q_max);
}

void check_options(const PosePlanOptions& o) {
  if (!(o.time_budget > 0 && o.time_budget <= 60))
    throw Fail{PosePlanStatus::invalid_pose, "time_budget " + num(o.time_budget) + " s must be in (0, 60]"};
  if (!(o.sample_step >= 1e-3 && o.sample_step <= 10))
    throw Fail{PosePlanStatus::invalid_pose, "sample_step " + num(o.sample_step) + " s must be in [0.001, 10]"};
  if (!(o.resolution > 0 && o.resolution <= 0.1))
    throw Fail{PosePlanStatus::invalid_pose, "resolution " + num(o.resolution) + " must be in (0, 0.1]"};
}

}  // namespace

const char* to_string(PosePlanStatus s) {
  switch (s) {
    case PosePlanStatus::ok: return "ok";
    case PosePlanStatus::invalid_pose: return "invalid_pose";
    case PosePlanStatus::unreachable: return "unreachable";
    case PosePlanStatus::no_path: return "no_path";
    case PosePlanStatus::timing_failed: return "timing_failed";
  }
  return "unknown";
}

std::string check_pose(const PoseQuat& p, const std::string& what) {
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(p.position[i]))
      return what + ".position." + "xyz"[i] + " is not a finite number (m)";
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(p.quaternion_xyzw[i]))
      return what + ".orientation." + "xyzw"[i] + " is not a finite number";
  const double n = p.quaternion_xyzw.norm();
  if (std::abs(n - 1) > kQuaternionNormTolerance)
    return what + ".orientation has norm " + num(n, 6) + "; a rotation needs a unit quaternion (x, y, z, w), e.g. (0, 0, 0, 1)";
  return "";
}

PosePlanResult plan_pose_path(const Setup& setup, const PoseQuat& current, const PoseQuat& desired,
                              const Eigen::VectorXd& near, const PosePlanOptions& options) {
  if (!setup.trajectory) throw Error(setup.config.file + ": pose planning needs a trajectory plugin (plugins.trajectory)");
  if (setup.robot.base.present)
    throw Error(setup.config.file + ": robot '" + setup.robot.name + "' has a mobile base; pose planning is for a fixed arm");
  const auto t0 = Clock::now();
  PosePlanResult res;
  static std::once_flag ompl_seeded;
  std::call_once(ompl_seeded, [&] {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    ompl::RNG::setSeed(options.seed);
  });
  try {
    check_options(options);
    for (const auto& [p, what] : {std::pair{&current, "current"}, std::pair{&desired, "desired"}})
      if (std::string why = check_pose(*p, what); !why.empty()) throw Fail{PosePlanStatus::invalid_pose, why};
    const Eigen::VectorXd seed = default_near(setup, near);
    const RobotModel& m = setup.robot;
    if (seed.size() != m.dof() || !seed.allFinite())
      throw Fail{PosePlanStatus::invalid_pose, "joint state: expected " + std::to_string(m.dof()) + " finite positions"};
    PosePlanning pp(setup, options);
    res.q_start = pp.ik(to_iso(current), seed, "current pose");
    res.q_goal = pp.ik(to_iso(desired), res.q_start, "desired pose");
    res.waypoints = pp.rrt(res.q_start, res.q_goal);
    res.trajectory = pp.time_path(res.waypoints);
    pp.sample(res);
    res.status = PosePlanStatus::ok;
  } catch (const Fail& f) {
    res.status = f.status;
    res.reason = f.reason;
  } catch (const Error& e) {  // e.g. a bad planner: section or limits file
    res.status = PosePlanStatus::invalid_pose;
    res.reason = e.what();
  }
  res.plan_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  return res;
}

double pneumatic_voltage_for(const Setup& setup, double pressure_bar) {
  return pneumatic_tool_of(setup).voltage_for(pressure_bar);
}

}  // namespace throwkit
