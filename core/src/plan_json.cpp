#include "throwkit/plan_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/format.hpp"
#include "throwkit/planner.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"

namespace throwkit {

namespace {
constexpr int kD = kDecimalsSI;  // decimals of times (s), lengths (m), angles (rad) and their rates
std::vector<double> vec(const Eigen::VectorXd& v) { return round_to(v, kD); }
std::vector<double> vec3(const Eigen::Vector3d& v) { return round_to(v, kD); }
double num(double v) { return round_to(v, kD); }
}  // namespace

std::vector<std::string> joint_names(const RobotModel& robot) {
  std::vector<std::string> names = robot.joint_names;
  if (robot.base.present) {
    names.push_back("base_x");
    names.push_back("base_y");
  }
  return names;
}

nlohmann::json trajectory_json(const Trajectory& traj, double dt, int arm_dofs, double release_time) {
  nlohmann::json j;
  const int n = traj.dofs();
  const int steps = static_cast<int>(std::ceil(traj.duration() / dt - 1e-9));
  std::vector<double> ts;
  std::vector<std::vector<double>> Q, QD, QDD, B, BD;
  Eigen::VectorXd q(n), qd(n), qdd(n);
  int release_index = -1;
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(k * dt, traj.duration());
    traj.sample(t, q, qd, qdd);
    ts.push_back(num(t));
    Q.push_back(vec(q.head(arm_dofs)));
    QD.push_back(vec(qd.head(arm_dofs)));
    QDD.push_back(vec(qdd.head(arm_dofs)));
    if (n > arm_dofs) {
      B.push_back(vec(q.tail(n - arm_dofs)));
      BD.push_back(vec(qd.tail(n - arm_dofs)));
    }
    if (release_time >= 0 && release_index < 0 && t >= release_time - 1e-12) release_index = k;
  }
  j["dt"] = num(dt);
  j["duration"] = num(traj.duration());
  j["target_time"] = num(traj.target_time());
  j["t"] = ts;
  j["q"] = Q;
  j["qd"] = QD;
  j["qdd"] = QDD;
  if (release_time >= 0) j["release_index"] = release_index;
  if (n > arm_dofs) {
    j["base"] = B;
    j["base_qd"] = BD;
  }
  return j;
}

nlohmann::json rejections_json(const std::vector<RejectionCount>& rejections) {
  nlohmann::json out = nlohmann::json::array();
  for (const RejectionCount& r : rejections) {
    nlohmann::json e = {{"stage", to_string(r.first.stage)},
                        {"source", r.first.source},
                        {"quantity", to_string(r.first.quantity)},
                        {"count", r.count},
                        {"detail", r.first.detail}};
    if (r.first.part != MotionPart::none) e["part"] = to_string(r.first.part);
    if (r.first.joint >= 0) e["joint"] = r.first.joint;
    if (std::isfinite(r.first.time)) e["time"] = num(r.first.time);
    out.push_back(std::move(e));
  }
  return out;
}

namespace {
// The object's predicted flight from the nominal release to the box opening height (the landing
// check's crossing), every kFlightSampleStep s plus the landing itself; t on the plan's clock.
nlohmann::json flight_json(const ThrowPlan& p, const FlightModel& flight) {
  const ObjectState st{p.release.position, p.release.velocity};
  double t_land = flight.time_to_height(st, p.box.center.z(), 10.0);
  nlohmann::json j;
  j["dt"] = kFlightSampleStep;
  std::vector<double> ts;
  std::vector<std::vector<double>> pos, vel;
  if (t_land > 0) {
    const int steps = static_cast<int>(std::floor(t_land / kFlightSampleStep + 1e-9));
    std::vector<ObjectState> out;
    flight.sample(st, kFlightSampleStep, steps, out);
    if (t_land - steps * kFlightSampleStep > 1e-9) out.push_back(flight.propagate(st, t_land));
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double tau = std::min(static_cast<double>(k) * kFlightSampleStep, t_land);
      ts.push_back(num(p.release.time + tau));
      pos.push_back(vec3(out[k].p));
      vel.push_back(vec3(out[k].v));
    }
  } else {
    t_land = 0;
  }
  j["flight_time"] = num(t_land);
  j["t"] = ts;
  j["position"] = pos;
  j["velocity"] = vel;
  return j;
}

// The tool frame origin and the object centre at every sample of the JSON trajectory, world
// frame (arm base frame plus the mobile base's x, y).
nlohmann::json tool_path_json(const ThrowPlan& p, const Setup& setup) {
  const Trajectory& tr = p.trajectory;
  const RobotModel& m = setup.robot;
  RobotWorkspace ws(m);
  const int steps = static_cast<int>(std::ceil(tr.duration() / p.dt - 1e-9));
  std::vector<std::vector<double>> tool, object;
  Eigen::VectorXd q(tr.dofs()), qd(tr.dofs()), qdd(tr.dofs());
  Eigen::Vector3d pos, vel;
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(k * p.dt, tr.duration());
    release_state_at(setup, ws, tr, t, pos, vel);  // leaves the arm's FK in ws.tool
    Eigen::Vector3d tp = ws.tool.translation();
    if (m.base.present) {
      tr.sample(t, q, qd, qdd);
      tp.x() += q[m.dof()];
      tp.y() += q[m.dof() + 1];
    }
    tool.push_back(vec3(tp));
    object.push_back(vec3(pos));
  }
  return {{"link", m.tool_link}, {"tool", tool}, {"object_centre", object}};
}
}  // namespace

nlohmann::json plan_json(const ThrowPlan& p, const Setup& setup) {
  nlohmann::json j;
  j["schema_version"] = kPlanSchemaVersion;
  j["status"] = to_string(p.status);
  j["feasible"] = p.feasible;
  j["reason"] = p.reason;
  j["rejections"] = rejections_json(p.rejections);
  j["joint_names"] = joint_names(setup.robot);
  j["target"] = vec3(p.box.center);
  j["box_size"] = {num(p.box.size.x()), num(p.box.size.y())};
  j["candidates"] = p.candidates;
  j["trajectories_computed"] = p.trajectories;
  nlohmann::json timing = nlohmann::json::object();
  p.timing.for_each([&](std::string_view stage, double ms) { timing[std::string(stage)] = round_to(ms, kDecimalsMs); });
  j["timing_ms"] = timing;
  if (!p.feasible) return j;
  j["release"] = {{"time", num(p.release.time)},
                  {"q", vec(p.release.q)},
                  {"qd", vec(p.release.qd)},
                  {"position", vec3(p.release.position)},
                  {"velocity", vec3(p.release.velocity)},
                  {"speed", num(p.release.velocity.norm())},
                  {"window", {num(p.release.window_begin), num(p.release.window_end)}},
                  {"required_window", {num(p.release.required_begin), num(p.release.required_end)}},
                  {"window_covers_required", p.release.window_begin <= p.release.required_begin + 1e-12 &&
                                                 p.release.window_end >= p.release.required_end - 1e-12},
                  {"landing_spread", num(p.release.landing_spread)},
                  {"hold", num(p.release.hold)},
                  {"gravity_following", p.release.gravity_following}};
  j["predicted_landing"] = vec3(p.predicted_landing);
  j["gripper_command_time"] = num(p.command.command_time);
  j["command"] = {{"kind", p.command.kind},
                  {"time", num(p.command.command_time)},
                  {"expected_delay", num(p.command.expected_delay)},
                  {"delay_window", {num(p.command.delay_min), num(p.command.delay_max)}}};
  if (p.command.kind == "pneumatic_push")
    j["pneumatic"] = {{"pressure_bar", round_to(p.command.pressure_bar, 4)},
                      {"valve_ms", round_to(p.command.valve_ms, kDecimalsMs)},
                      {"tool_pose", vec(p.command.tool_pose)}};
  j["candidate"] = {{"phi", num(p.candidate.phi)},
                    {"gamma", num(p.candidate.gamma)},
                    {"speed_margin", num(p.candidate.speed_margin)},
                    {"source", p.candidate.source}};
  if (p.candidate.base_pose) j["base_pose"] = vec3(*p.candidate.base_pose);
  j["trajectory"] = trajectory_json(p.trajectory, p.dt, setup.robot.dof(), p.release.time);
  j["tool_path"] = tool_path_json(p, setup);
  j["flight"] = flight_json(p, *setup.flight);
  return j;
}

void write_trajectory_csv(const ThrowPlan& plan, const RobotModel& robot, const std::string& file) {
  const int n = plan.trajectory.dofs();
  const std::vector<std::string> names = joint_names(robot);
  if (static_cast<int>(names.size()) != n)
    throw Error("write_trajectory_csv: the trajectory has " + std::to_string(n) + " DoFs, robot '" + robot.name +
                "' has " + std::to_string(names.size()));
  std::ofstream out(file + ".tmp");
  if (!out) throw Error("cannot write " + file);
  out << "t";
  for (const auto& name : names) out << "," << name;
  for (const auto& name : names) out << "," << name << "_qd";
  out << "\n";
  Eigen::VectorXd q(n), qd(n), qdd(n);
  const int steps = static_cast<int>(std::ceil(plan.trajectory.duration() / plan.dt - 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(k * plan.dt, plan.trajectory.duration());
    plan.trajectory.sample(t, q, qd, qdd);
    out << fmt_decimal(t, kD);
    for (int i = 0; i < n; ++i) out << "," << fmt_decimal(q[i], kD);
    for (int i = 0; i < n; ++i) out << "," << fmt_decimal(qd[i], kD);
    out << "\n";
  }
  out.close();
  if (!out || std::rename((file + ".tmp").c_str(), file.c_str()) != 0) throw Error("cannot write " + file);
}

}  // namespace throwkit
