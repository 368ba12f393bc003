#include "throwkit/plan_json.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/robot_model.hpp"

namespace throwkit {

namespace {
std::vector<double> vec(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }
std::vector<double> vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
}  // namespace

nlohmann::json trajectory_json(const Trajectory& traj, double dt, int arm_dofs, double release_time) {
  nlohmann::json j;
  const int n = traj.dofs();
  const int steps = static_cast<int>(std::ceil(traj.duration() / dt - 1e-9));
  std::vector<double> ts;
  std::vector<std::vector<double>> Q, QD, QDD, B;
  Eigen::VectorXd q(n), qd(n), qdd(n);
  int release_index = -1;
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(k * dt, traj.duration());
    traj.sample(t, q, qd, qdd);
    ts.push_back(t);
    Q.push_back(vec(q.head(arm_dofs)));
    QD.push_back(vec(qd.head(arm_dofs)));
    QDD.push_back(vec(qdd.head(arm_dofs)));
    if (n > arm_dofs) B.push_back(vec(q.tail(n - arm_dofs)));
    if (release_time >= 0 && release_index < 0 && t >= release_time - 1e-12) release_index = k;
  }
  j["dt"] = dt;
  j["duration"] = traj.duration();
  j["target_time"] = traj.target_time();
  j["t"] = ts;
  j["q"] = Q;
  j["qd"] = QD;
  j["qdd"] = QDD;
  if (release_time >= 0) j["release_index"] = release_index;
  if (n > arm_dofs) j["base"] = B;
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
    if (std::isfinite(r.first.time)) e["time"] = r.first.time;
    out.push_back(std::move(e));
  }
  return out;
}

nlohmann::json plan_json(const ThrowPlan& p, const RobotModel& robot) {
  nlohmann::json j;
  j["status"] = to_string(p.status);
  j["feasible"] = p.feasible;
  j["reason"] = p.reason;
  j["rejections"] = rejections_json(p.rejections);
  j["target"] = vec3(p.box.center);
  j["box_size"] = {p.box.size.x(), p.box.size.y()};
  j["candidates"] = p.candidates;
  j["trajectories_computed"] = p.trajectories;
  nlohmann::json timing = nlohmann::json::object();
  p.timing.for_each([&](std::string_view stage, double ms) { timing[std::string(stage)] = ms; });
  j["timing_ms"] = timing;
  if (!p.feasible) return j;
  j["release"] = {{"time", p.release.time},
                  {"q", vec(p.release.q)},
                  {"qd", vec(p.release.qd)},
                  {"position", vec3(p.release.position)},
                  {"velocity", vec3(p.release.velocity)},
                  {"speed", p.release.velocity.norm()},
                  {"window", {p.release.window_begin, p.release.window_end}},
                  {"required_window", {p.release.required_begin, p.release.required_end}},
                  {"window_covers_required", p.release.window_begin <= p.release.required_begin + 1e-12 &&
                                                 p.release.window_end >= p.release.required_end - 1e-12},
                  {"landing_spread", p.release.landing_spread},
                  {"hold", p.release.hold},
                  {"gravity_following", p.release.gravity_following}};
  j["predicted_landing"] = vec3(p.predicted_landing);
  j["gripper_command_time"] = p.command.command_time;
  j["command"] = {{"kind", p.command.kind},
                  {"time", p.command.command_time},
                  {"expected_delay", p.command.expected_delay},
                  {"delay_window", {p.command.delay_min, p.command.delay_max}}};
  if (p.command.kind == "pneumatic_push")
    j["pneumatic"] = {{"pressure_bar", p.command.pressure_bar},
                      {"valve_ms", p.command.valve_ms},
                      {"tool_pose", vec(p.command.tool_pose)}};
  j["candidate"] = {{"phi", p.candidate.phi},
                    {"gamma", p.candidate.gamma},
                    {"speed_margin", p.candidate.speed_margin},
                    {"source", p.candidate.source}};
  if (p.candidate.base_pose) j["base_pose"] = vec3(*p.candidate.base_pose);
  j["trajectory"] = trajectory_json(p.trajectory, p.dt, robot.dof(), p.release.time);
  return j;
}

void write_trajectory_csv(const ThrowPlan& plan, const std::string& file) {
  std::ofstream out(file + ".tmp");
  if (!out) throw Error("cannot write " + file);
  const int n = plan.trajectory.dofs();
  out << "t";
  for (int i = 0; i < n; ++i) out << ",q" << i + 1;
  for (int i = 0; i < n; ++i) out << ",qd" << i + 1;
  out << "\n";
  Eigen::VectorXd q(n), qd(n), qdd(n);
  const int steps = static_cast<int>(std::ceil(plan.trajectory.duration() / plan.dt - 1e-9));
  out.precision(10);
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(k * plan.dt, plan.trajectory.duration());
    plan.trajectory.sample(t, q, qd, qdd);
    out << t;
    for (int i = 0; i < n; ++i) out << "," << q[i];
    for (int i = 0; i < n; ++i) out << "," << qd[i];
    out << "\n";
  }
  out.close();
  if (!out || std::rename((file + ".tmp").c_str(), file.c_str()) != 0) throw Error("cannot write " + file);
}

namespace {
// A minimal SVG line-plot panel.
struct Panel {
  double x0, y0, w, h;  // pixel box
  double xmin, xmax, ymin, ymax;
  double px(double x) const { return x0 + (x - xmin) / (xmax - xmin) * w; }
  double py(double y) const { return y0 + h - (y - ymin) / (ymax - ymin) * h; }
};
const char* kColors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
                         "#7f7f7f", "#bcbd22"};

void axes(std::ostringstream& s, const Panel& p, const std::string& title, const std::string& xl,
          const std::string& yl) {
  s << "<rect x='" << p.x0 << "' y='" << p.y0 << "' width='" << p.w << "' height='" << p.h
    << "' fill='none' stroke='#333'/>\n";
  s << "<text x='" << p.x0 + p.w / 2 << "' y='" << p.y0 - 8 << "' text-anchor='middle' font-size='14'>" << title
    << "</text>\n";
  s << "<text x='" << p.x0 + p.w / 2 << "' y='" << p.y0 + p.h + 32 << "' text-anchor='middle' font-size='12'>" << xl
    << "</text>\n";
  s << "<text x='" << p.x0 - 42 << "' y='" << p.y0 + p.h / 2 << "' font-size='12' transform='rotate(-90 "
    << p.x0 - 42 << " " << p.y0 + p.h / 2 << ")' text-anchor='middle'>" << yl << "</text>\n";
  for (int k = 0; k <= 4; ++k) {
    double xv = p.xmin + (p.xmax - p.xmin) * k / 4, yv = p.ymin + (p.ymax - p.ymin) * k / 4;
    s << "<text x='" << p.px(xv) << "' y='" << p.y0 + p.h + 15 << "' font-size='10' text-anchor='middle'>"
      << std::round(xv * 100) / 100 << "</text>\n";
    s << "<text x='" << p.x0 - 5 << "' y='" << p.py(yv) + 3 << "' font-size='10' text-anchor='end'>"
      << std::round(yv * 100) / 100 << "</text>\n";
  }
}

void polyline(std::ostringstream& s, const Panel& p, const std::vector<double>& x, const std::vector<double>& y,
              const char* color, double width = 1.5, const char* dash = nullptr) {
  s << "<polyline fill='none' stroke='" << color << "' stroke-width='" << width << "'"
    << (dash ? std::string(" stroke-dasharray='") + dash + "'" : std::string()) << " points='";
  for (size_t i = 0; i < x.size(); ++i) s << p.px(x[i]) << "," << p.py(y[i]) << " ";
  s << "'/>\n";
}
}  // namespace

void write_plan_svg(const ThrowPlan& plan, const RobotModel& robot, const FlightModel& flight,
                    const std::string& file) {
  if (!plan.feasible) throw Error("cannot plot an infeasible plan");
  std::ostringstream s;
  const double W = 1200, H = 420;
  s << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H
    << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n";
  const Trajectory& tr = plan.trajectory;
  const int n = robot.dof();
  std::vector<double> t;
  std::vector<std::vector<double>> qs(n), qds(n);
  Eigen::VectorXd q(tr.dofs()), qd(tr.dofs()), qdd(tr.dofs());
  double qmin = 1e9, qmax = -1e9, vmin = 1e9, vmax = -1e9;
  for (double tt = 0; tt <= tr.duration() + 1e-12; tt += std::max(plan.dt, tr.duration() / 600)) {
    tr.sample(tt, q, qd, qdd);
    t.push_back(tt);
    for (int i = 0; i < n; ++i) {
      qs[i].push_back(q[i]);
      qds[i].push_back(qd[i]);
      qmin = std::min(qmin, q[i]);
      qmax = std::max(qmax, q[i]);
      vmin = std::min(vmin, qd[i]);
      vmax = std::max(vmax, qd[i]);
    }
  }
  Panel pq{60, 40, 330, 320, 0, std::max(tr.duration(), 1e-3), qmin - 0.1, qmax + 0.1};
  Panel pv{460, 40, 330, 320, 0, std::max(tr.duration(), 1e-3), vmin - 0.1, vmax + 0.1};
  axes(s, pq, "joint positions", "t (s)", "q (rad)");
  axes(s, pv, "joint velocities", "t (s)", "qd (rad/s)");
  for (int i = 0; i < n; ++i) {
    polyline(s, pq, t, qs[i], kColors[i % 9]);
    polyline(s, pv, t, qds[i], kColors[i % 9]);
  }
  for (const Panel* p : {&pq, &pv})
    s << "<line x1='" << p->px(plan.release.time) << "' x2='" << p->px(plan.release.time) << "' y1='" << p->y0
      << "' y2='" << p->y0 + p->h << "' stroke='red' stroke-dasharray='4,3'/>\n";
  // Flight in the throwing plane: horizontal distance from the base vs height.
  std::vector<double> fr, fz;
  ObjectState st{plan.release.position, plan.release.velocity};
  double tland = flight.time_to_height(st, plan.box.center.z(), 10.0);
  if (tland <= 0) tland = 1.0;
  for (int k = 0; k <= 100; ++k) {
    ObjectState o = flight.propagate(st, tland * k / 100.0);
    fr.push_back(o.p.head<2>().norm());
    fz.push_back(o.p.z());
  }
  const double dbox = plan.box.center.head<2>().norm();
  double rmax = std::max(*std::max_element(fr.begin(), fr.end()), dbox + 0.3);
  double zmin = std::min(plan.box.center.z() - 0.2, *std::min_element(fz.begin(), fz.end()));
  double zmax = std::max(*std::max_element(fz.begin(), fz.end()), 1.0) + 0.1;
  Panel pf{860, 40, 310, 320, 0, rmax, zmin, zmax};
  axes(s, pf, "object flight (throwing plane)", "distance from base (m)", "z (m)");
  polyline(s, pf, fr, fz, "#1f77b4", 2);
  const double half = 0.5 * plan.box.size.minCoeff();
  polyline(s, pf, {dbox - half, dbox - half, dbox + half, dbox + half},
           {plan.box.center.z(), plan.box.center.z() - 0.15, plan.box.center.z() - 0.15, plan.box.center.z()}, "#333",
           2);
  polyline(s, pf, {0, rmax}, {0, 0}, "#999", 1, "3,3");
  s << "<circle cx='" << pf.px(fr.front()) << "' cy='" << pf.py(fz.front()) << "' r='4' fill='red'/>\n";
  s << "<text x='60' y='400' font-size='12'>release t = " << plan.release.time << " s, speed "
    << plan.release.velocity.norm() << " m/s; target (" << plan.box.center.x() << ", " << plan.box.center.y()
    << ", " << plan.box.center.z() << "); predicted landing (" << plan.predicted_landing.x() << ", "
    << plan.predicted_landing.y() << ")</text>\n";
  s << "</svg>\n";
  std::ofstream out(file + ".tmp");
  out << s.str();
  out.close();
  if (!out || std::rename((file + ".tmp").c_str(), file.c_str()) != 0) throw Error("cannot write " + file);
}

}  // namespace throwkit
