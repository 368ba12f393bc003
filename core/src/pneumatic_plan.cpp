// Static-release (pneumatic) planning: choose a reachable static tool pose by damped least-squares
// IK, shoot the exit speed the flight model asks for, invert the launch model for the pressure,
// reach the pose with the configured trajectory generator, verify and collision-check.
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <optional>
#include <random>
#include <sstream>

#include "throwkit/brt.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/pneumatic.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {

namespace {
using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
std::string num(double v, int prec = 3) {
  std::ostringstream os;
  os.precision(prec);
  os << std::fixed << v;
  return os.str();
}
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
constexpr double kDeg = M_PI / 180.0;
constexpr double kMaxShotSpeed = 30.0;  // m/s: exit speeds searched (the tool's limit is the pressure)
}  // namespace

// ----------------------------------------------------------------------------------------- IK
ToolAxisIk solve_tool_axis_ik(const RobotModel& model, RobotWorkspace& ws, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& axis_in, double offset, const Eigen::VectorXd& seed,
                              int max_iterations, double damping) {
  const int n = model.dof();
  if (seed.size() < n) throw Error("solve_tool_axis_ik: seed has " + std::to_string(seed.size()) + " entries");
  require_finite(point, "IK target point");
  require_finite(axis_in, "IK target axis");
  if (!(axis_in.norm() > 1e-9)) throw Error("solve_tool_axis_ik: zero axis");
  const Eigen::Vector3d axis = axis_in.normalized();
  const Eigen::VectorXd lo = model.limits.q_min.array() + 1e-4, hi = model.limits.q_max.array() - 1e-4;
  ToolAxisIk r;
  r.q = seed.head(n).cwiseMax(lo).cwiseMin(hi);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::Matrix<double, 5, Eigen::Dynamic> A(5, n);
  Eigen::Matrix<double, 5, 1> e;
  for (int it = 0; it <= max_iterations; ++it) {
    jacobian(model, ws, r.q, J);
    const Eigen::Vector3d z = ws.tool.linear().col(2);
    const Eigen::Vector3d c = ws.tool.translation() + offset * z;
    const Eigen::Vector3d ep = point - c;
    Eigen::Vector3d er = z.cross(axis);
    const double ang = std::atan2(er.norm(), z.dot(axis));
    if (er.norm() > 1e-12) er *= ang / er.norm();
    else if (z.dot(axis) < 0) er = ws.tool.linear().col(0) * M_PI;  // antiparallel: turn about x
    r.position_error = ep.norm();
    r.angle_error = ang;
    r.iterations = it;
    if (r.position_error < 1e-6 && r.angle_error < 1e-6) {
      r.ok = true;
      return r;
    }
    if (it == max_iterations) break;
    // Two directions normal to z carry the axis error; rotation about z is free.
    const Eigen::Vector3d e1 = ws.tool.linear().col(0), e2 = ws.tool.linear().col(1);
    A.topRows<3>() = J.topRows<3>() - skew(offset * z) * J.bottomRows<3>();
    A.row(3) = e1.transpose() * J.bottomRows<3>();
    A.row(4) = e2.transpose() * J.bottomRows<3>();
    e << ep, e1.dot(er), e2.dot(er);
    const Eigen::Matrix<double, 5, 5> H = A * A.transpose() + damping * damping * Eigen::Matrix<double, 5, 5>::Identity();
    Eigen::VectorXd dq = A.transpose() * H.ldlt().solve(e);
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > 0.2) dq *= 0.2 / big;
    r.q = (r.q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  r.ok = r.position_error < 1e-5 && r.angle_error < 1e-4;
  return r;
}

// ------------------------------------------------------------------------------------ options
PneumaticPlanOptions read_pneumatic_plan_options(const YamlReader& r) {
  PneumaticPlanOptions o;
  auto range = [&](const char* key, double& lo, double& hi, double scale, double min, double max) {
    if (!r.has(key)) return;
    auto v = r.get_doubles(key, 2);
    if (!(v[0] <= v[1]) || v[0] < min || v[1] > max)
      r.fail(key, "must be [lo, hi] with " + num(min, 2) + " <= lo <= hi <= " + num(max, 2));
    lo = v[0] * scale;
    hi = v[1] * scale;
  };
  range("radius_range", o.radius_min, o.radius_max, 1.0, 0.0, 5.0);
  o.radius_step = r.get_double_in("radius_step", o.radius_step, 1e-3, 5.0);
  range("height_range", o.height_min, o.height_max, 1.0, -5.0, 5.0);
  o.height_step = r.get_double_in("height_step", o.height_step, 1e-3, 5.0);
  range("pitch_range_deg", o.pitch_min, o.pitch_max, kDeg, -89.0, 89.0);
  o.pitch_step = r.get_double_in("pitch_step_deg", o.pitch_step / kDeg, 0.1, 90.0) * kDeg;
  o.valve_steps = r.get_int("valve_steps", o.valve_steps, 0, 100);
  o.max_trajectories = r.get_int("max_trajectories", o.max_trajectories, 1, 100000);
  o.enough = r.get_int("enough", o.enough, 1, 100000);
  o.settle_time = r.get_double_in("settle_time", o.settle_time, 0.0, 10.0);
  r.finish();
  return o;
}

PneumaticPlanOptions pneumatic_plan_options(const PneumaticPlanOptions& base, const PlannerOptions& p) {
  PneumaticPlanOptions o = base;
  o.dt = p.dt;
  o.verify = p.verify;
  o.landing_tolerance = p.landing_tolerance;
  o.cartesian_limit = p.cartesian_limit;
  o.max_trajectories = std::min(o.max_trajectories, p.max_trajectories);
  return o;
}

// ----------------------------------------------------------------------------------- planning
namespace {

struct Shot {
  bool ok = false;
  double speed = 0;
  std::string reason;
};

// Horizontal distance (along the flight's own horizontal direction) at which the object flown from
// (p, s*d) descends through height zb; NaN if it does not within 10 s.
double landing_distance(const FlightModel& flight, const Eigen::Vector3d& p, const Eigen::Vector3d& d,
                        double s, double zb) {
  const ObjectState st{p, s * d};
  const double t = flight.time_to_height(st, zb, 10.0);
  if (!(t > 0)) return NAN;
  return (flight.propagate(st, t).p - p).head<2>().norm();
}

// Speed along d from p that lands at horizontal distance D at height zb (bisection; the range
// grows with the speed for the pitches planned here).
Shot shoot(const FlightModel& flight, const Brt* brt, const Eigen::Vector3d& p, const Eigen::Vector3d& d,
           double D, double zb, double s_max) {
  Shot r;
  double lo = 0.02, hi = s_max;
  if (brt) {
    const double gamma = std::atan2(d.z(), d.head<2>().norm());
    const RequiredSpeed rs = brt->required_speed(-D, p.z() - zb, gamma);
    if (rs.in_tube()) {
      const double a = 0.97 * rs.speed, b = 1.03 * rs.speed;
      const double da = landing_distance(flight, p, d, a, zb), db = landing_distance(flight, p, d, b, zb);
      if (std::isfinite(da) && std::isfinite(db) && da <= D && db >= D) {
        lo = a;
        hi = b;
      }
    }
  }
  const double dlo = landing_distance(flight, p, d, lo, zb);
  const double dhi = landing_distance(flight, p, d, hi, zb);
  if (!std::isfinite(dhi) || dhi < D) {
    r.reason = "even " + num(hi, 2) + " m/s lands short (" +
               (std::isfinite(dhi) ? num(dhi, 2) + " m" : std::string("never reaches the box height")) +
               " of " + num(D, 2) + " m)";
    return r;
  }
  if (std::isfinite(dlo) && dlo > D) {
    r.reason = "the box is closer than the slowest launch lands";
    return r;
  }
  for (int k = 0; k < 60 && hi - lo > 1e-7; ++k) {
    const double mid = 0.5 * (lo + hi);
    const double dm = landing_distance(flight, p, d, mid, zb);
    (std::isfinite(dm) && dm >= D ? hi : lo) = mid;
  }
  r.ok = true;
  r.speed = 0.5 * (lo + hi);
  return r;
}

struct PoseChoice {
  double radius, height, pitch;
  double valve_ms, pressure, speed;
  double key;  // ordering: distance of the cup from the current cup position
};

}  // namespace

ThrowPlan plan_pneumatic(const Setup& setup, const ThrowQuery& query, const PlannerOptions& opt) {
  const auto* pe = dynamic_cast<const PneumaticEffector*>(setup.effector.get());
  if (!pe)
    throw Error(setup.config.file + ": plugins.effector '" + (setup.effector ? setup.effector->alias() : "") +
                "' is not a throwkit::PneumaticEffector (pneumatic.hpp), required for static release");
  return plan_pneumatic(setup, query, pneumatic_plan_options(pe->plan_options(), opt));
}

ThrowPlan plan_pneumatic(const Setup& setup, const ThrowQuery& query, const PneumaticPlanOptions& opt) {
  const auto t_start = Clock::now();
  const RobotModel& m = setup.robot;
  const int na = m.dof(), n = m.total_dof();
  if (!setup.effector || !setup.flight || !setup.trajectory)
    throw Error("plan_pneumatic: the setup has no effector, flight or trajectory plugin loaded");
  const auto* pe = dynamic_cast<const PneumaticEffector*>(setup.effector.get());
  if (!pe)
    throw Error(setup.config.file + ": plugins.effector '" + setup.effector->alias() +
                "' declares static_release but is not a throwkit::PneumaticEffector (pneumatic.hpp)");
  const PneumaticTool& tool = pe->tool();
  const LaunchModel& launch = pe->launch_model();
  ThrowPlan plan;
  plan.box = query.box;
  plan.dt = opt.dt;

  const ThrowQuery q = checked_query(m, query);
  const JointState& current = q.current;

  // The target in the arm base frame (a mobile base stays where it is).
  Eigen::Vector3d B = query.box.center;
  if (m.base.present) B.head<2>() -= current.q.tail<2>();
  const double az = std::atan2(B.y(), B.x());
  const Eigen::Vector3d grasp = setup.object.grasp.translation();
  const double mass = setup.object.mass;

  // Valve times: nominal first, then evenly over the range, nearest to nominal first.
  std::vector<double> valves = {tool.valve_ms_nominal};
  for (int k = 0; k < opt.valve_steps; ++k) {
    const double v = opt.valve_steps == 1 ? tool.valve_ms_max
                                          : tool.valve_ms_min + (tool.valve_ms_max - tool.valve_ms_min) * k /
                                                                    (opt.valve_steps - 1);
    if (std::abs(v - tool.valve_ms_nominal) > 1e-9) valves.push_back(v);
  }
  std::stable_sort(valves.begin() + 1, valves.end(), [&](double a, double b) {
    return std::abs(a - tool.valve_ms_nominal) < std::abs(b - tool.valve_ms_nominal);
  });
  // Fastest launch the tool gives (max pressure, longest valve time), for the shooting bracket.
  auto cond_at = [&](double valve_ms, double cup_z, double pitch) {
    return LaunchConditions{valve_ms * 1e-3, cup_z - B.z(), pitch, mass};
  };
  auto pick_valve = [&](double speed, double cup_z, double pitch, double& valve, PressureSolution& sol) {
    PressureSolution first;
    for (size_t k = 0; k < valves.size(); ++k) {
      PressureSolution s = launch.pressure_for(speed, cond_at(valves[k], cup_z, pitch), tool.max_pressure_bar);
      if (k == 0) first = s;
      if (s.in_range) {
        valve = valves[k];
        sol = s;
        sol.voltage = tool.voltage_for(s.pressure_bar);
        return true;
      }
    }
    sol = first;
    valve = valves[0];
    return false;
  };

  RobotWorkspace ws(m);
  const Eigen::Isometry3d tool0 = forward_kinematics(m, ws, current.q.head(na));
  const Eigen::Vector3d cup0 = tool0.translation() + tool.length * tool0.linear().col(2);
  const double rad0 = cup0.head<2>().norm();
  const Eigen::Vector3d z0 = tool0.linear().col(2);
  const double pitch0 = std::atan2(z0.z(), z0.head<2>().norm());

  // ---- pose grid, nearest cup positions first (evaluated lazily below)
  auto t0 = Clock::now();
  std::vector<PoseChoice> poses;
  for (double rad = opt.radius_min; rad <= opt.radius_max + 1e-9; rad += opt.radius_step)
    for (double h = opt.height_min; h <= opt.height_max + 1e-9; h += opt.height_step)
      for (double g = opt.pitch_min; g <= opt.pitch_max + 1e-9; g += opt.pitch_step) {
        const Eigen::Vector3d cup(rad * std::cos(az), rad * std::sin(az), h);
        if (rad >= B.head<2>().norm()) continue;  // target behind the release point
        // Order by the change of the arm's shape, not of the cup's position: every pose of the
        // grid shares the turn to the target's azimuth, and measured in Cartesian distance a
        // large turn made the cramped poses next to the base (smallest radius) the "nearest"
        // ones, which then failed IK or collided with the arm's own links.
        (void)cup;
        const double key = std::hypot(rad - rad0, h - cup0.z()) + 0.05 * std::abs(g - pitch0);
        poses.push_back({rad, h, g, 0, 0, 0, key});
      }
  std::stable_sort(poses.begin(), poses.end(), [](const auto& a, const auto& b) { return a.key < b.key; });
  plan.timing.poses = ms_since(t0);
  double need_min = INFINITY;
  std::string need_reason, shot_reason;
  int shot_fail = 0, pressure_fail = 0, in_range = 0;
  const Brt* brt = setup.brt.get();
  // Exit speed by shooting (the BRT's required speed as a bracket hint), pressure by inversion.
  auto launch_for = [&](PoseChoice& pc) {
    const Eigen::Vector3d d(std::cos(pc.pitch) * std::cos(az), std::cos(pc.pitch) * std::sin(az), std::sin(pc.pitch));
    const Eigen::Vector3d cup(pc.radius * std::cos(az), pc.radius * std::sin(az), pc.height);
    const Eigen::Vector3d p = cup + grasp.z() * d;  // lateral grasp offsets are applied after IK
    const Shot sh = shoot(*setup.flight, brt, p, d, (B - p).head<2>().norm(), B.z(), kMaxShotSpeed);
    if (!sh.ok) {
      if (shot_fail++ == 0) shot_reason = sh.reason;
      return false;
    }
    PressureSolution sol;
    if (!pick_valve(sh.speed, pc.height, pc.pitch, pc.valve_ms, sol)) {
      ++pressure_fail;
      if (sol.pressure_bar < need_min) {
        need_min = sol.pressure_bar;
        need_reason = sol.reason + " at cup (" + num(cup.x(), 2) + ", " + num(cup.y(), 2) + ", " + num(pc.height, 2) +
                      ") m, pitch " + num(pc.pitch / kDeg, 1) + " deg";
      }
      return false;
    }
    ++in_range;
    pc.pressure = sol.pressure_bar;
    pc.speed = sh.speed;
    return true;
  };

  // ---- IK, trajectory, verification and checks, nearest poses first
  const KinematicLimits limits = kinematic_limits(m);
  VerifyOptions vopt = opt.verify;
  vopt.check_cartesian = opt.cartesian_limit && m.cartesian.max_speed > 0;
  vopt.payload_mass = mass;
  std::mt19937 rng(12345);
  std::vector<Eigen::VectorXd> seeds = {current.q.head(na), 0.5 * (m.limits.q_min + m.limits.q_max)};
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd s(na);
    for (int i = 0; i < na; ++i)
      s[i] = m.limits.q_min[i] + (m.limits.q_max[i] - m.limits.q_min[i]) * std::uniform_real_distribution<double>(0.1, 0.9)(rng);
    seeds.push_back(s);
  }
  std::map<std::string, std::pair<int, std::string>> reasons;
  auto reject = [&](const std::string& stage, const std::string& why) {
    auto& e = reasons[stage];
    if (e.first++ == 0) e.second = why;
  };
  double t_ik = 0, t_traj = 0, t_verify = 0, t_check = 0;
  int verified = 0, attempts = 0;
  double best_cost = INFINITY;
  ThrowCandidate best_cand;
  Trajectory best_traj;
  double best_valve = 0, best_pressure = 0;
  LandingCheck best_landing;
  double t_launch = 0;
  for (PoseChoice& pc : poses) {
    if (attempts >= opt.max_trajectories || verified >= opt.enough) break;
    auto tl = Clock::now();
    const bool launch_ok = launch_for(pc);
    t_launch += ms_since(tl);
    if (!launch_ok) continue;
    const Eigen::Vector3d d(std::cos(pc.pitch) * std::cos(az), std::cos(pc.pitch) * std::sin(az), std::sin(pc.pitch));
    const Eigen::Vector3d cup(pc.radius * std::cos(az), pc.radius * std::sin(az), pc.height);
    auto tt = Clock::now();
    ToolAxisIk ik;
    for (const auto& s : seeds) {
      ik = solve_tool_axis_ik(m, ws, cup, d, tool.length, s);
      if (ik.ok) break;
    }
    t_ik += ms_since(tt);
    if (!ik.ok) {
      reject("IK", "cup (" + num(cup.x(), 2) + ", " + num(cup.y(), 2) + ", " + num(cup.z(), 2) + ") pitch " +
                       num(pc.pitch / kDeg, 1) + " deg: residual " + num(ik.position_error, 4) + " m");
      continue;
    }
    ++attempts;
    // The actual pose: object centre, tool axis, exit speed and pressure from it.
    const Eigen::Isometry3d T = forward_kinematics(m, ws, ik.q);
    const Eigen::Vector3d z = T.linear().col(2);
    const Eigen::Vector3d cup_a = T.translation() + tool.length * z;
    Eigen::Vector3d p = (T * Eigen::Translation3d(0, 0, tool.length) * setup.object.grasp).translation();
    const double pitch = std::atan2(z.z(), z.head<2>().norm());
    const Shot sh = shoot(*setup.flight, nullptr, p, z, (B - p).head<2>().norm(), B.z(), kMaxShotSpeed);
    if (!sh.ok) {
      reject("exit speed", sh.reason);
      continue;
    }
    double valve = 0;
    PressureSolution sol;
    if (!pick_valve(sh.speed, cup_a.z(), pitch, valve, sol)) {
      reject("pressure range", sol.reason);
      continue;
    }
    const Eigen::Vector3d v_exit = sh.speed * z;
    Eigen::Vector3d p_world = p, B_world = query.box.center;
    if (m.base.present) p_world.head<2>() += current.q.tail<2>();
    (void)B_world;
    const LandingCheck lc = check_landing(*setup.flight, setup.object, query.box, p_world, v_exit, opt.landing_tolerance);
    if (!lc.in_box) {
      reject("landing check", "lands at (" + num(lc.landing.x()) + ", " + num(lc.landing.y()) + "), margin " +
                                  num(lc.margin) + " m");
      continue;
    }
    // Motion to the static pose (arrive at rest), then hold while the valve works.
    TrajectoryRequest req;
    req.start = current;
    Eigen::VectorXd qt = current.q;
    qt.head(na) = ik.q;
    req.target = {qt, Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
    req.braking = false;
    // The generator is time-optimal in joint space only; the tool's Cartesian speed and the
    // torques are the verifier's. A static pose has no deadline, so a motion that breaks either
    // is generated again with slower joint limits (velocity x s, acceleration x s^2, jerk x s^3:
    // a time scaling by 1/s), s from the violation's ratio, up to kSlowdowns times.
    constexpr int kSlowdowns = 4;
    KinematicLimits lim = limits;
    Trajectory traj;
    double t_arrive = 0;
    std::optional<Violation> viol;
    bool generated = false;
    for (int slow = 0; slow <= kSlowdowns; ++slow) {
      tt = Clock::now();
      TrajectoryResult res = setup.trajectory->generate(req, lim);
      t_traj += ms_since(tt);
      if (!res.ok) {
        reject("trajectory generation", res.reason);
        break;
      }
      generated = true;
      traj = std::move(res.trajectory);
      t_arrive = traj.target_time();
      const JointState end = traj.state_at(traj.duration());
      const double hold = opt.settle_time + tool.delay_max + valve * 1e-3 + 0.05;
      Trajectory tail(n);
      for (int i = 0; i < n; ++i) tail.append(i, JerkSegment{0.0, hold, end.q[i], 0.0, 0.0, 0.0});
      tail.set_times(0.0, hold);
      traj.append_trajectory(tail);
      traj.set_times(t_arrive, traj.duration());
      tt = Clock::now();
      viol = verify(traj, m, vopt);
      t_verify += ms_since(tt);
      if (!viol || slow == kSlowdowns) break;
      double s = 0;
      if (viol->quantity == Quantity::cartesian_speed) {
        // The verifier names the first crossing, not the peak: scale by the peak tool speed
        // (the tool frame origin, as the verifier measures it) on the motion's own grid.
        double peak = 0;
        Eigen::VectorXd qs(n), qds(n), qdds(n);
        Eigen::Matrix<double, 6, Eigen::Dynamic> Js(6, na);
        for (double t = 0; t <= t_arrive; t += 2e-3) {
          traj.sample(t, qs, qds, qdds);
          jacobian(m, ws, qs.head(na), Js);
          Eigen::Vector3d v = Js.topRows<3>() * qds.head(na);
          if (n == na + 2) v.head<2>() += qds.tail<2>();
          peak = std::max(peak, v.norm());
        }
        s = peak > viol->limit ? 0.97 * viol->limit / peak : 0.97;
      }
      else if (viol->quantity == Quantity::torque)
        s = 0.8;  // torque ~ inertia x acceleration (s^2) + gravity (unchanged)
      if (!(s > 0 && s < 1)) break;  // a position/limit violation: slowing down does not help
      s = std::min(s, 0.97);
      lim.qd_max *= s;
      lim.qdd_max *= s * s;
      lim.qddd_max *= s * s * s;
    }
    if (!generated) continue;
    if (viol) {
      reject("verifier", viol->message());
      continue;
    }
    ThrowCandidate cand;
    cand.q = qt;
    cand.qd = Eigen::VectorXd::Zero(n);
    cand.phi = 0;
    cand.gamma = pitch;
    cand.release_position = p_world;
    cand.release_velocity = v_exit;
    cand.predicted_landing = lc.landing;
    cand.speed_margin = launch.exit_speed(tool.max_pressure_bar, cond_at(valve, cup_a.z(), pitch)) - sh.speed;
    cand.source = setup.effector->alias();
    if (m.base.present) cand.base_pose = query.base_pose;
    tt = Clock::now();
    bool ok = true;
    for (const auto& f : setup.feasibility) {
      if (!f->capabilities().checks) continue;
      const CheckResult cr = f->check(q, cand, &traj);
      if (!cr.ok) {
        reject(f->alias(), cr.reason);
        ok = false;
        break;
      }
    }
    t_check += ms_since(tt);
    if (!ok) continue;
    ++verified;
    if (t_arrive < best_cost) {
      best_cost = t_arrive;
      best_cand = cand;
      best_traj = traj;
      best_valve = valve;
      best_pressure = sol.pressure_bar;
      best_landing = lc;
    }
  }
  plan.trajectories = attempts;
  plan.candidates = in_range;
  plan.timing.launch = t_launch;
  plan.timing.ik = t_ik;
  plan.timing.trajectories = t_traj;
  plan.timing.verification = t_verify;
  plan.timing.checks = t_check;
  if (in_range == 0) {
    std::ostringstream os;
    os << "no static tool pose gives an in-range launch to (" << num(B.x()) << ", " << num(B.y()) << ", "
       << num(B.z()) << "): ";
    if (pressure_fail)
      os << pressure_fail << " poses need a pressure outside [0, " << num(tool.max_pressure_bar, 1) << "] bar"
         << (launch.name() == "physics" ? "" : " or outside the " + launch.name() + " launch model's range")
         << "; the least is " << num(need_min, 2) << " bar (" << need_reason << ")";
    if (shot_fail) os << (pressure_fail ? "; " : "") << shot_fail << " poses cannot reach it (first: " << shot_reason << ")";
    if (!pressure_fail && !shot_fail) os << "the pose grid is empty or the target is behind every pose";
    plan.reason = os.str();
    plan.timing.total = ms_since(t_start);
    return plan;
  }
  if (verified == 0) {
    std::ostringstream os;
    os << in_range << " static poses with an in-range launch, none verified (" << attempts << " tried):";
    bool first = true;
    for (const auto& [stage, e] : reasons) {
      os << (first ? " " : "; ") << e.first << " rejected by " << stage << " (first: " << e.second << ")";
      first = false;
    }
    plan.reason = os.str();
    plan.timing.total = ms_since(t_start);
    return plan;
  }

  // ---- the plan: the valve opens settle_time after arrival; the object leaves a delay later
  plan.feasible = true;
  plan.candidate = best_cand;
  plan.trajectory = best_traj;
  const double t_rel = best_traj.target_time() + opt.settle_time + tool.delay_nominal;
  plan.release.time = t_rel;
  plan.release.q = best_cand.q;
  plan.release.qd = best_cand.qd;
  plan.release.position = best_cand.release_position;
  plan.release.velocity = best_cand.release_velocity;
  plan.release.window_begin = plan.release.window_end = t_rel;
  plan.predicted_landing = best_landing.landing;
  plan.command = pe->push_command(t_rel, best_cand, best_valve);
  if (std::abs(plan.command.pressure_bar - best_pressure) > 1e-6 * std::max(1.0, best_pressure))
    throw Error("plan_pneumatic: effector '" + pe->alias() + "' commands " + num(plan.command.pressure_bar, 6) +
                " bar, its launch model's inverse gave " + num(best_pressure, 6) + " bar");
  plan.timing.total = ms_since(t_start);
  return plan;
}

}  // namespace throwkit
