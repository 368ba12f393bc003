// The viewer's scene and page (throwkit_apps/viewer.hpp).
//
// Scene JSON (the page script's input; lengths m, times s, world frame = the plan's):
//   title, duration
//   robot:  {name, bodies, shapes: [{body (-1: the arm base), type sphere|box|cylinder, radius,
//            length, size[3], pos[3], quat[4] (x y z w), link}], chassis: {pos, size} (mobile base)}
//   mount:  {type: box, center, size} | {type: plane, height};  floor_z
//   box:    {center, size[2], depth, yaw}
//   object: {shape sphere|box, size[3]}
//   plan:   {t[], poses[] (per sample: per body x y z qx qy qz qw), base[] ([x, y] per sample),
//            tool[], held[] (object centre per sample), release {time, position, velocity},
//            flight {t[], p[]}, landing, spread {delays[], landings[], arcs[] (extreme delays)}}
//   sim:    {t[], poses[], base[], object[], object_quat[] (x y z w), released[], box, release_time,
//            outcome {...}}  (only with a record)
#include "throwkit_apps/viewer.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/format.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/plan_json.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"

namespace throwkit::viewer {

std::string_view asset_three();  // generated from third_party/three (embed_assets.cmake)
std::string_view asset_page();
std::string_view asset_script();

namespace {
using nlohmann::json;
constexpr int kDec = 4;  // 0.1 mm, 1e-4 of a quaternion: plenty for drawing, half the page size

double r4(double v) { return round_to(v, kDec); }
json v3(const Eigen::Vector3d& v) { return {r4(v.x()), r4(v.y()), r4(v.z())}; }

const json& key(const json& j, const char* k, const std::string& what) {
  if (!j.is_object() || !j.contains(k))
    throw Error(what + ": missing key '" + k + "' (write it with the current throwkit)");
  return j.at(k);
}

// Rows of numbers (an array of equal-length arrays) as vectors; `cols` < 0: any width.
std::vector<Eigen::VectorXd> rows(const json& j, const std::string& what, int cols) {
  if (!j.is_array()) throw Error(what + " must be an array of arrays of numbers");
  std::vector<Eigen::VectorXd> out;
  for (const json& r : j) {
    if (!r.is_array() || (cols >= 0 && static_cast<int>(r.size()) != cols))
      throw Error(what + ": every row must be an array of " + std::to_string(cols) + " numbers");
    Eigen::VectorXd v(r.size());
    for (std::size_t i = 0; i < r.size(); ++i) {
      if (!r[i].is_number()) throw Error(what + ": a row holds a non-number");
      v[static_cast<Eigen::Index>(i)] = r[i].get<double>();
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> numbers(const json& j, const std::string& what) {
  if (!j.is_array()) throw Error(what + " must be an array of numbers");
  std::vector<double> out;
  for (const json& x : j) {
    if (!x.is_number()) throw Error(what + " holds a non-number");
    out.push_back(x.get<double>());
  }
  return out;
}

// Linear interpolation of sampled rows at time t (clamped to the sampled span).
Eigen::VectorXd interp(const std::vector<double>& ts, const std::vector<Eigen::VectorXd>& v, double t) {
  if (t <= ts.front()) return v.front();
  if (t >= ts.back()) return v.back();
  const auto it = std::upper_bound(ts.begin(), ts.end(), t);
  const std::size_t k = static_cast<std::size_t>(it - ts.begin());
  const double f = (t - ts[k - 1]) / std::max(ts[k] - ts[k - 1], 1e-12);
  return (1 - f) * v[k - 1] + f * v[k];
}

json pose7(const Eigen::Isometry3d& T) {
  const Eigen::Quaterniond q(T.rotation());
  const Eigen::Vector3d p = T.translation();
  return {r4(p.x()), r4(p.y()), r4(p.z()), r4(q.x()), r4(q.y()), r4(q.z()), r4(q.w())};
}

json robot_json(const RobotModel& m) {
  json shapes = json::array();
  for (const CollisionPrimitive& c : m.collisions) {
    const char* type = c.type == CollisionPrimitive::Type::Sphere ? "sphere"
                       : c.type == CollisionPrimitive::Type::Box  ? "box"
                                                                  : "cylinder";
    const Eigen::Quaterniond q(c.origin.rotation());
    shapes.push_back({{"body", c.body}, {"type", type}, {"link", c.link}, {"radius", r4(c.radius)},
                      {"length", r4(c.length)}, {"size", v3(c.box)}, {"pos", v3(c.origin.translation())},
                      {"quat", {r4(q.x()), r4(q.y()), r4(q.z()), r4(q.w())}}});
  }
  json j = {{"name", m.name}, {"bodies", m.dof()}, {"shapes", shapes}};
  if (m.base.present) {
    const double top = -m.base.chassis_height, bottom = -m.base.arm_base_height;
    j["chassis"] = {{"pos", {0, 0, r4(0.5 * (top + bottom))}},
                    {"size", {r4(m.base.footprint.x()), r4(m.base.footprint.y()), r4(top - bottom)}}};
  }
  return j;
}

// Body poses (world frame) and base offsets of joint vectors sampled at `ts` every `step`.
void pose_samples(const RobotModel& m, const std::vector<double>& ts, const std::vector<Eigen::VectorXd>& q,
                  double step, json& t_out, json& poses, json& base) {
  RobotWorkspace ws(m);
  const int na = m.dof();
  const int steps = static_cast<int>(std::ceil((ts.back() - ts.front()) / step - 1e-9));
  for (int k = 0; k <= steps; ++k) {
    const double t = std::min(ts.front() + k * step, ts.back());
    const Eigen::VectorXd qk = interp(ts, q, t);
    forward_kinematics(m, ws, qk.head(na));
    Eigen::Vector3d off = Eigen::Vector3d::Zero();
    if (m.base.present && qk.size() >= na + 2) off.head<2>() = qk.segment<2>(na);
    json row = json::array();
    for (int b = 0; b < na; ++b) {
      Eigen::Isometry3d T = ws.body_pose[static_cast<std::size_t>(b)];
      T.translation() += off;
      for (const json& x : pose7(T)) row.push_back(x);
    }
    t_out.push_back(r4(t));
    poses.push_back(row);
    base.push_back({r4(off.x()), r4(off.y())});
  }
}

// Object centre and velocity released at joint state (q, qd) (arm [+ base]); world frame.
ObjectState object_state(const Setup& s, RobotWorkspace& ws, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const RobotModel& m = s.robot;
  const int na = m.dof();
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, na);
  jacobian(m, ws, q.head(na), J);
  const Eigen::Vector3d off = ws.tool.linear() * s.object.grasp.translation();
  ObjectState st{ws.tool.translation() + off,
                 J.topRows<3>() * qd.head(na) + (J.bottomRows<3>() * qd.head(na)).cross(off)};
  if (m.base.present && q.size() >= na + 2) {
    st.p.head<2>() += q.segment<2>(na);
    st.v.head<2>() += qd.segment<2>(na);
  }
  return st;
}

// Flight of `st` down to height z (every 0.01 s and the crossing); empty when it never gets there.
json arc(const FlightModel& f, const ObjectState& st, double z, Eigen::Vector3d* landing) {
  json pts = json::array();
  const double tl = f.time_to_height(st, z, 10.0);
  if (!(tl > 0)) return pts;
  const int n = static_cast<int>(std::ceil(tl / 0.01));
  for (int k = 0; k <= n; ++k) pts.push_back(v3(f.propagate(st, std::min(k * 0.01, tl)).p));
  if (landing) *landing = f.propagate(st, tl).p;
  return pts;
}

struct PlanSamples {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qd;  ///< full joint vectors (arm [+ base])
};

PlanSamples plan_samples(const Setup& s, const json& plan) {
  const std::string w = "plan JSON";
  if (!key(plan, "feasible", w).is_boolean() || !plan.at("feasible").get<bool>())
    throw Error(w + ": the plan is infeasible (status '" + plan.value("status", std::string("?")) +
                "'): there is no throw to show");
  const std::vector<std::string> names = joint_names(s.robot);
  if (key(plan, "joint_names", w) != json(names))
    throw Error(w + ": joint_names " + plan.at("joint_names").dump() + " do not match the config's robot '" +
                s.robot.name + "' (" + json(names).dump() + "); pass the config the plan was made with (--config)");
  const json& tr = key(plan, "trajectory", w);
  PlanSamples p;
  p.t = numbers(key(tr, "t", w + " trajectory"), w + " trajectory.t");
  p.q = rows(key(tr, "q", w + " trajectory"), w + " trajectory.q", s.robot.dof());
  p.qd = rows(key(tr, "qd", w + " trajectory"), w + " trajectory.qd", s.robot.dof());
  if (p.t.size() < 2 || p.q.size() != p.t.size() || p.qd.size() != p.t.size())
    throw Error(w + ": trajectory.t, q and qd must have the same length (at least 2 samples)");
  if (s.robot.base.present) {
    const auto b = rows(key(tr, "base", w + " trajectory"), w + " trajectory.base", 2);
    const auto bd = rows(key(tr, "base_qd", w + " trajectory"), w + " trajectory.base_qd", 2);
    if (b.size() != p.t.size() || bd.size() != p.t.size())
      throw Error(w + ": trajectory.base and base_qd must have one row per sample");
    for (std::size_t k = 0; k < p.t.size(); ++k) {
      p.q[k].conservativeResize(s.robot.dof() + 2);
      p.q[k].tail<2>() = b[k];
      p.qd[k].conservativeResize(s.robot.dof() + 2);
      p.qd[k].tail<2>() = bd[k];
    }
  }
  return p;
}

json plan_part(const Setup& s, const json& plan, const ViewOptions& opt, double box_z) {
  const std::string w = "plan JSON";
  const PlanSamples ps = plan_samples(s, plan);
  json j, ts = json::array(), poses = json::array(), base = json::array();
  pose_samples(s.robot, ps.t, ps.q, opt.sample_step, ts, poses, base);
  j["t"] = ts;
  j["poses"] = poses;
  j["base"] = base;
  const json& tp = key(plan, "tool_path", w);
  j["tool"] = key(tp, "tool", w + " tool_path");
  j["held"] = key(tp, "object_centre", w + " tool_path");
  j["sample_t"] = plan.at("trajectory").at("t");
  const json& rel = key(plan, "release", w);
  j["release"] = {{"time", key(rel, "time", w + " release")},
                  {"position", key(rel, "position", w + " release")},
                  {"velocity", key(rel, "velocity", w + " release")}};
  const json& fl = key(plan, "flight", w);
  j["flight"] = {{"t", key(fl, "t", w + " flight")}, {"p", key(fl, "position", w + " flight")}};
  j["landing"] = key(plan, "predicted_landing", w);
  // The delay window: where releases across it land (finger release; a push has no arm motion).
  const json& cmd = key(plan, "command", w);
  json spread = {{"delays", json::array()}, {"landings", json::array()}, {"arcs", json::array()}};
  if (cmd.value("kind", std::string()) == "finger_open") {
    const double tc = key(cmd, "time", w + " command").get<double>();
    const auto win = numbers(key(cmd, "delay_window", w + " command"), w + " command.delay_window");
    if (win.size() != 2 || !(win[1] >= win[0])) throw Error(w + ": command.delay_window must be [min, max]");
    RobotWorkspace ws(s.robot);
    const int n = std::max(2, opt.spread_samples);
    for (int k = 0; k < n; ++k) {
      const double d = win[0] + (win[1] - win[0]) * k / (n - 1);
      const ObjectState st = object_state(s, ws, interp(ps.t, ps.q, tc + d), interp(ps.t, ps.qd, tc + d));
      Eigen::Vector3d land = Eigen::Vector3d::Constant(std::nan(""));
      json a = arc(*s.flight, st, box_z, &land);
      if (!land.allFinite()) continue;  // never reaches the opening height
      spread["delays"].push_back(r4(d));
      spread["landings"].push_back(v3(land));
      if (k == 0 || k == n - 1) spread["arcs"].push_back(a);
    }
  }
  j["spread"] = spread;
  return j;
}

json box_json(const Eigen::Vector3d& c, const Eigen::Vector2d& size, double yaw, double depth) {
  return {{"center", v3(c)}, {"size", {r4(size.x()), r4(size.y())}}, {"yaw", r4(yaw)}, {"depth", r4(depth)}};
}

json sim_part(const Setup& s, const json& rec, const ViewOptions& opt) {
  const std::string w = "simulation record";
  const std::string ver = key(rec, "schema_version", w).get<std::string>();
  if (ver.substr(0, 2) != "1.")
    throw Error(w + ": schema_version '" + ver + "' is not 1.x (this throwkit reads 1.x)");
  if (key(rec, "joint_names", w) != json(joint_names(s.robot)))
    throw Error(w + ": joint_names do not match the config's robot '" + s.robot.name + "'");
  const std::vector<double> t = numbers(key(rec, "t", w), w + " t");
  const auto q = rows(key(rec, "q", w), w + " q", s.robot.total_dof());
  const auto op = rows(key(rec, "object_position", w), w + " object_position", 3);
  const auto oq = rows(key(rec, "object_orientation", w), w + " object_orientation", 4);
  const json& rel = key(rec, "released", w);
  if (t.size() < 2 || q.size() != t.size() || op.size() != t.size() || oq.size() != t.size() ||
      !rel.is_array() || rel.size() != t.size())
    throw Error(w + ": t, q, object_position, object_orientation and released must have one entry per sample (at "
                    "least 2)");
  json j, ts = json::array(), poses = json::array(), base = json::array();
  pose_samples(s.robot, t, q, opt.sample_step, ts, poses, base);
  json obj = json::array(), quat = json::array(), released = json::array();
  for (const json& tj : ts) {
    const double tt = tj.get<double>();
    const Eigen::Vector3d p = interp(t, op, tt).head<3>();
    const auto it = std::upper_bound(t.begin(), t.end(), tt + 1e-9);
    const std::size_t k = static_cast<std::size_t>(std::max<long>(0, (it - t.begin()) - 1));
    obj.push_back(v3(p));
    quat.push_back({r4(oq[k][1]), r4(oq[k][2]), r4(oq[k][3]), r4(oq[k][0])});  // w x y z -> x y z w
    released.push_back(rel[k].get<bool>());
  }
  j["t"] = ts;
  j["poses"] = poses;
  j["base"] = base;
  j["object"] = obj;
  j["object_quat"] = quat;
  j["released"] = released;
  j["box"] = key(rec, "box", w);
  j["release_time"] = key(rec, "release_time", w);
  j["outcome"] = key(rec, "outcome", w);
  return j;
}

std::string replace_once(std::string s, const std::string& mark, std::string_view with) {
  const std::size_t at = s.find(mark);
  if (at == std::string::npos) throw Error("viewer page template lacks " + mark + " (a build problem)");
  s.replace(at, mark.size(), with.data(), with.size());
  return s;
}
}  // namespace

json scene_json(const Setup& s, const json& plan, const json* sim, const ViewOptions& opt) {
  if (!(opt.sample_step > 0) || !std::isfinite(opt.sample_step))
    throw Error("viewer: sample_step must be > 0 s, got " + std::to_string(opt.sample_step));
  if (!s.flight) throw Error("viewer: the setup has no flight model (load the config's plugins)");
  const std::string w = "plan JSON";
  const auto target = numbers(key(plan, "target", w), w + " target");
  const auto bsize = numbers(key(plan, "box_size", w), w + " box_size");
  if (target.size() != 3 || bsize.size() != 2) throw Error(w + ": target must be [x, y, z], box_size [l, w]");
  const Eigen::Vector3d c(target[0], target[1], target[2]);
  json j;
  j["title"] = opt.title.empty() ? "throwkit: " + std::filesystem::path(s.config.file).filename().string() : opt.title;
  j["robot"] = robot_json(s.robot);
  const MountingSurface& ms = s.config.env.mounting;
  if (ms.type == MountingSurface::Type::Box)
    j["mount"] = {{"type", "box"}, {"center", v3(ms.box_center)}, {"size", v3(ms.box_size)}};
  else
    j["mount"] = {{"type", "plane"}, {"height", r4(ms.height)}};
  j["floor_z"] = r4(s.robot.base.present ? -s.robot.base.arm_base_height
                                         : std::min(c.z() - s.config.env.box_depth, ms.type == MountingSurface::Type::Box
                                                                                 ? ms.box_center.z() - 0.5 * ms.box_size.z()
                                                                                 : ms.height));
  j["box"] = box_json(c, Eigen::Vector2d(bsize[0], bsize[1]), s.config.env.box.yaw, s.config.env.box_depth);
  j["object"] = {{"shape", s.object.shape == ObjectModel::Shape::Sphere ? "sphere" : "box"},
                 {"size", v3(s.object.size)}};
  j["plan"] = plan_part(s, plan, opt, c.z());
  double dur = j["plan"]["t"].back().get<double>();
  if (!j["plan"]["flight"]["t"].empty()) dur = std::max(dur, j["plan"]["flight"]["t"].back().get<double>());
  if (sim) {
    j["sim"] = sim_part(s, *sim, opt);
    dur = std::max(dur, j["sim"]["t"].back().get<double>());
  }
  j["duration"] = r4(dur);
  return j;
}

std::string page_html(const json& scene) {
  // "</" would end the inline <script>; JSON allows "<\/" for it.
  const std::string raw = scene.dump();
  std::string data;
  data.reserve(raw.size() + 64);
  for (std::size_t i = 0; i < raw.size(); ++i) {
    data += raw[i];
    if (raw[i] == '<' && i + 1 < raw.size() && raw[i + 1] == '/') data += '\\';
  }
  std::string page(asset_page());
  page = replace_once(page, "/*THREE_JS*/", asset_three());
  page = replace_once(page, "/*VIEWER_JS*/", asset_script());
  page = replace_once(page, "/*SCENE_JSON*/", data);
  std::string title = scene.value("title", std::string("throwkit"));
  for (char& ch : title)
    if (ch == '<' || ch == '>' || ch == '&') ch = ' ';
  return replace_once(page, "<!--TITLE-->", title);
}

void write_text_file(const std::string& file, const std::string& text) {
  const std::string tmp = file + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw Error("cannot write " + file + " (is its folder there and writable?)");
    out << text;
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      throw Error("cannot write " + file);
    }
  }
  if (std::rename(tmp.c_str(), file.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error("cannot write " + file);
  }
}

void write_view(const Setup& s, const json& plan, const json* sim, const std::string& file, const ViewOptions& opt) {
  write_text_file(file, page_html(scene_json(s, plan, sim, opt)));
}

json read_json_file(const std::string& file, const std::string& what) {
  const std::string text = read_input_file(file, kMaxTableBytes, what);
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    throw Error(what + " " + file + " is not valid JSON: " + e.what());
  }
}

}  // namespace throwkit::viewer
