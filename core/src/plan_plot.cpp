// The plan plot (throwkit/plan_plot.hpp).
#include "throwkit/plan_plot.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

#include "throwkit/environment.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/format.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/svg_plot.hpp"

namespace throwkit {

namespace {
using svg::Axes;
using svg::Style;

// The trajectory sampled for plotting: time, joint vectors, tool (frame origin) position and speed.
struct Samples {
  std::vector<double> t, speed;
  std::vector<Eigen::VectorXd> q, qd, qdd;
  std::vector<Eigen::Vector3d> tool;
};

Samples sample(const ThrowPlan& plan, const RobotModel& m) {
  const Trajectory& tr = plan.trajectory;
  Samples s;
  RobotWorkspace ws(m);
  const int n = tr.dofs(), na = m.dof();
  Eigen::VectorXd q(n), qd(n), qdd(n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, na);
  const double step = std::max(plan.dt, tr.duration() / 600);
  for (double t = 0;; t += step) {
    t = std::min(t, tr.duration());
    tr.sample(t, q, qd, qdd);
    jacobian(m, ws, q.head(na), J);
    Eigen::Vector3d p = ws.tool.translation(), v = J.topRows<3>() * qd.head(na);
    if (n >= na + 2) {
      p.head<2>() += q.segment<2>(na);
      v.head<2>() += qd.segment<2>(na);
    }
    s.t.push_back(t);
    s.q.push_back(q);
    s.qd.push_back(qd);
    s.qdd.push_back(qdd);
    s.tool.push_back(p);
    s.speed.push_back(v.norm());
    if (t >= tr.duration()) break;
  }
  return s;
}

std::vector<ObjectState> flight_samples(const ThrowPlan& plan, const FlightModel& flight) {
  const ObjectState st{plan.release.position, plan.release.velocity};
  double tl = flight.time_to_height(st, plan.box.center.z(), 10.0);
  if (!(tl > 0)) tl = 1.0;
  std::vector<ObjectState> out;
  for (int k = 0; k <= 120; ++k) out.push_back(flight.propagate(st, tl * k / 120.0));
  return out;
}

// Corners (x, y) of the box opening, closed.
void box_outline(const TargetBox& b, std::vector<double>& x, std::vector<double>& y) {
  const double c = std::cos(b.yaw), s = std::sin(b.yaw), L = b.size.x() / 2, W = b.size.y() / 2;
  for (auto [u, v] : {std::pair{L, W}, {-L, W}, {-L, -W}, {L, -W}, {L, W}}) {
    x.push_back(b.center.x() + c * u - s * v);
    y.push_back(b.center.y() + s * u + c * v);
  }
}

void side_view(svg::Figure& f, const ThrowPlan& plan, const Samples& s, const std::vector<ObjectState>& fl,
               const Environment* env) {
  const TargetBox& b = plan.box;
  // The plane through the release point and the box centre; abscissa: distance from the arm base
  // along that direction.
  Eigen::Vector2d u = (b.center - plan.release.position).head<2>();
  if (u.norm() < 1e-9) u = b.center.head<2>();
  u = u.norm() > 1e-9 ? u.normalized() : Eigen::Vector2d::UnitX();
  auto along = [&](const Eigen::Vector3d& p) { return p.head<2>().dot(u); };
  const double depth = env ? env->box_depth : 0.15;
  const double a = std::atan2(u.y(), u.x()) - b.yaw;
  const double ext = std::abs(0.5 * b.size.x() * std::cos(a)) + std::abs(0.5 * b.size.y() * std::sin(a));
  const double sc = along(b.center), zc = b.center.z();
  std::vector<double> fr, fz, tr, tz;
  for (const auto& o : fl) fr.push_back(along(o.p)), fz.push_back(o.p.z());
  for (const auto& p : s.tool) tr.push_back(along(p)), tz.push_back(p.z());
  double xlo = std::min({0.0, sc - ext, *std::min_element(tr.begin(), tr.end())}) - 0.1;
  double xhi = std::max({sc + ext, *std::max_element(fr.begin(), fr.end())}) + 0.1;
  double zlo = std::min(zc - depth, *std::min_element(tz.begin(), tz.end())) - 0.1;
  double zhi = std::max({*std::max_element(fz.begin(), fz.end()), *std::max_element(tz.begin(), tz.end())}) + 0.1;
  Axes& ax = f.axes(80, 60, 520, 300, xlo, xhi, zlo, zhi, true);
  ax.frame("side view (vertical plane through release and box centre)", "distance from the arm base along the throw (m)",
           "height z (m)");
  if (env && env->mounting.type == MountingSurface::Type::Box) {
    const auto& m = env->mounting;
    const Eigen::Vector2d h = 0.5 * m.box_size.head<2>();
    const double e = std::abs(h.x() * u.x()) + std::abs(h.y() * u.y()), c = m.box_center.head<2>().dot(u);
    const double top = m.box_center.z() + 0.5 * m.box_size.z(), bot = m.box_center.z() - 0.5 * m.box_size.z();
    ax.polygon({c - e, c + e, c + e, c - e}, {top, top, bot, bot}, Style("#888", 1, "", "#ddd"),
               "mounting surface");
  } else if (env) {
    ax.hline(env->mounting.height, Style("#888", 2), "mounting surface");
  }
  ax.line({sc - ext, sc - ext, sc + ext, sc + ext}, {zc, zc - depth, zc - depth, zc}, Style("#222", 2.5),
          "target box (opening to scale)");
  ax.line(tr, tz, Style("#7f7f7f", 1.5, "5,3"), "tool path");
  ax.line(fr, fz, Style("#1f77b4", 2), "predicted flight");
  ax.markers({along(plan.release.position)}, {plan.release.position.z()}, "#d62728", "circle", 4.5, "release");
  ax.markers({along(plan.predicted_landing)}, {plan.predicted_landing.z()}, "#2ca02c", "square", 4, "predicted landing");
  ax.legend(80, 420, 2);
}

void top_view(svg::Figure& f, const ThrowPlan& plan, const Samples& s, const std::vector<ObjectState>& fl,
              const Environment* env, bool mobile) {
  std::vector<double> bx, by, fx, fy, tx, ty, px, py;
  box_outline(plan.box, bx, by);
  for (const auto& o : fl) fx.push_back(o.p.x()), fy.push_back(o.p.y());
  for (const auto& p : s.tool) tx.push_back(p.x()), ty.push_back(p.y());
  const int na = static_cast<int>(s.q.front().size()) - (mobile ? 2 : 0);
  if (mobile)
    for (const auto& q : s.q) px.push_back(q[na]), py.push_back(q[na + 1]);
  auto lo = [](std::initializer_list<const std::vector<double>*> vs) {
    double m = 0;
    for (const auto* v : vs)
      if (!v->empty()) m = std::min(m, *std::min_element(v->begin(), v->end()));
    return m - 0.1;
  };
  auto hi = [](std::initializer_list<const std::vector<double>*> vs) {
    double m = 0;
    for (const auto* v : vs)
      if (!v->empty()) m = std::max(m, *std::max_element(v->begin(), v->end()));
    return m + 0.1;
  };
  Axes& ax = f.axes(720, 60, 440, 300, lo({&bx, &fx, &tx, &px}), hi({&bx, &fx, &tx, &px}), lo({&by, &fy, &ty, &py}),
                    hi({&by, &fy, &ty, &py}), true);
  ax.frame("top view", "x (m)", "y (m)");
  if (env && env->mounting.type == MountingSurface::Type::Box) {
    const auto& m = env->mounting;
    const double x0 = m.box_center.x() - m.box_size.x() / 2, x1 = m.box_center.x() + m.box_size.x() / 2;
    const double y0 = m.box_center.y() - m.box_size.y() / 2, y1 = m.box_center.y() + m.box_size.y() / 2;
    ax.polygon({x0, x1, x1, x0}, {y0, y0, y1, y1}, Style("#888", 1, "", "#ddd"), "mounting surface");
  }
  ax.polygon(bx, by, Style("#222", 2.5, "", "#e8eefc"), "box opening (to scale)");
  ax.markers({plan.box.center.x()}, {plan.box.center.y()}, "#222", "cross", 4, "target (box centre)");
  if (mobile) ax.line(px, py, Style("#9467bd", 2.5), "mobile base path");
  ax.line(tx, ty, Style("#7f7f7f", 1.5, "5,3"), "tool path");
  ax.line(fx, fy, Style("#1f77b4", 2), "flight (ground track)");
  ax.markers({plan.release.position.x()}, {plan.release.position.y()}, "#d62728", "circle", 4.5, "release");
  ax.markers({plan.predicted_landing.x()}, {plan.predicted_landing.y()}, "#2ca02c", "square", 4, "predicted landing");
  ax.markers({0.0}, {0.0}, "#333", "ring", 5, "arm base");
  ax.legend(720, 420, 2);
}

// q, qd or qdd of every arm joint as a share of its limit, limit lines at +-1.
void joint_panel(svg::Figure& f, double x0, const Samples& s, const RobotModel& m, int which, double t_rel,
                 bool with_legend) {
  static const char* titles[] = {"joint positions", "joint velocities", "joint accelerations"};
  static const char* ylabels[] = {"(q - mid) / half range", "qd / qd_max", "qdd / qdd_max"};
  Axes& ax = f.axes(x0, 560, 300, 220, 0, s.t.back(), -1.2, 1.2, false, false);
  ax.frame(titles[which], "t (s)", ylabels[which]);
  const auto& pal = svg::palette();
  for (int j = 0; j < m.dof(); ++j) {
    std::vector<double> y;
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      const double mid = 0.5 * (m.limits.q_max[j] + m.limits.q_min[j]), half = 0.5 * (m.limits.q_max[j] - m.limits.q_min[j]);
      const double v = which == 0 ? (s.q[k][j] - mid) / half
                       : which == 1 ? s.qd[k][j] / m.limits.qd_max[j]
                                    : s.qdd[k][j] / m.limits.qdd_max[j];
      y.push_back(v);
    }
    ax.line(s.t, y, Style(pal[static_cast<std::size_t>(j) % pal.size()], 1.4),
            with_legend ? m.joint_names[static_cast<std::size_t>(j)] : "");
  }
  const Style lim("#d62728", 1.5, "6,3");
  ax.hline(1, lim, with_legend ? "limit" : "");
  ax.hline(-1, lim);
  ax.vline(t_rel, Style("#000", 1, "2,3"), with_legend ? "release" : "");
  if (with_legend) ax.legend(80, 830, std::min(m.dof() + 2, 9));
}

void speed_panel(svg::Figure& f, const Samples& s, const RobotModel& m, double t_rel) {
  const double cap = m.cartesian.max_speed;
  const double top = std::max(*std::max_element(s.speed.begin(), s.speed.end()), cap) * 1.1;
  Axes& ax = f.axes(80, 920, 520, 200, 0, s.t.back(), 0, top);
  ax.frame("tool speed", "t (s)", "speed (m/s)");
  if (cap > 0) ax.hline(cap, Style("#d62728", 1.5, "6,3"), "cap " + fmt_fixed(cap, 2) + " m/s");
  ax.line(s.t, s.speed, Style("#1f77b4", 2), "tool frame origin");
  ax.vline(t_rel, Style("#000", 1, "2,3"), "release");
  ax.legend(80, 1165, 3);
}

void base_panel(svg::Figure& f, const Samples& s, int na, double t_rel) {
  std::vector<double> x, y;
  for (const auto& q : s.q) x.push_back(q[na]), y.push_back(q[na + 1]);
  double lo = std::min(*std::min_element(x.begin(), x.end()), *std::min_element(y.begin(), y.end()));
  double hi = std::max(*std::max_element(x.begin(), x.end()), *std::max_element(y.begin(), y.end()));
  Axes& ax = f.axes(720, 920, 440, 200, 0, s.t.back(), lo - 0.05, hi + 0.05);
  ax.frame("mobile base position", "t (s)", "position (m)");
  ax.line(s.t, x, Style("#9467bd", 2), "base x");
  ax.line(s.t, y, Style("#8c564b", 2, "6,3"), "base y");
  ax.vline(t_rel, Style("#000", 1, "2,3"), "release");
  ax.legend(720, 1165, 3);
}
}  // namespace

std::string plan_svg(const ThrowPlan& plan, const RobotModel& robot, const FlightModel& flight, const Environment* env) {
  if (!plan.feasible) throw Error("cannot plot an infeasible plan (status " + std::string(to_string(plan.status)) + ")");
  const Samples s = sample(plan, robot);
  const auto fl = flight_samples(plan, flight);
  const bool mobile = plan.trajectory.dofs() >= robot.dof() + 2;
  svg::Figure f(1240, 1200, "throw to (" + fmt_fixed(plan.box.center, 3) + ") m: release t = " +
                                 fmt_fixed(plan.release.time, 3) + " s at " + fmt_fixed(plan.release.velocity.norm(), 3) +
                                 " m/s, predicted landing (" + fmt_fixed(plan.predicted_landing.head<2>().eval(), 3) +
                                 ") m");
  side_view(f, plan, s, fl, env);
  top_view(f, plan, s, fl, env, mobile);
  for (int w = 0; w < 3; ++w) joint_panel(f, 80 + 400.0 * w, s, robot, w, plan.release.time, w == 0);
  speed_panel(f, s, robot, plan.release.time);
  if (mobile) base_panel(f, s, robot.dof(), plan.release.time);
  return f.str();
}

void write_plan_svg(const ThrowPlan& plan, const RobotModel& robot, const FlightModel& flight, const std::string& file,
                    const Environment* env) {
  const std::string text = plan_svg(plan, robot, flight, env);
  std::ofstream out(file + ".tmp");
  out << text;
  out.close();
  if (!out || std::rename((file + ".tmp").c_str(), file.c_str()) != 0) {
    std::remove((file + ".tmp").c_str());
    throw Error("cannot write " + file + " (is its folder there and writable?)");
  }
}

}  // namespace throwkit
