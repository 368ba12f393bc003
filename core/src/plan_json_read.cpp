// plan_from_json: the plan JSON (plan_json.hpp, docs/output-format.md) read back into a ThrowPlan.
// Strict: every key plan_json writes is required where it writes it, each with its type and
// length, and every error names the key path.
#include <cmath>
#include <string>
#include <utility>

#include "throwkit/error.hpp"
#include "throwkit/format.hpp"
#include "throwkit/plan_json.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/setup.hpp"

namespace throwkit {
namespace {

using Json = nlohmann::json;

/// Checked access to a JSON node; `path` is the key path for messages ("release.window").
class Node {
 public:
  Node(const Json& j, std::string path, const std::string& where) : j_(j), path_(std::move(path)), where_(where) {}

  [[noreturn]] void fail(const std::string& msg) const {
    throw Error(where_ + ": " + (path_.empty() ? std::string("document") : path_) + ": " + msg);
  }
  bool has(const std::string& key) const { return object().contains(key); }
  Node operator[](const std::string& key) const {
    const Json& o = object();
    const std::string p = path_.empty() ? key : path_ + "." + key;
    if (!o.contains(key)) Node(j_, p, where_).fail("missing (required by schema " + std::string(kPlanSchemaVersion) + ")");
    return Node(o.at(key), p, where_);
  }
  Node operator[](std::size_t i) const { return Node(array().at(i), path_ + "[" + std::to_string(i) + "]", where_); }
  const Json& object() const {
    if (!j_.is_object()) fail("expected an object, got " + std::string(j_.type_name()));
    return j_;
  }
  const Json& array(long size = -1) const {
    if (!j_.is_array()) fail("expected an array, got " + std::string(j_.type_name()));
    if (size >= 0 && static_cast<long>(j_.size()) != size)
      fail("expected " + std::to_string(size) + " entries, got " + std::to_string(j_.size()));
    return j_;
  }
  std::size_t size() const { return array().size(); }
  double num() const {
    if (!j_.is_number()) fail("expected a number, got " + std::string(j_.type_name()));
    const double v = j_.get<double>();
    if (!std::isfinite(v)) fail("not finite");
    return v;
  }
  int integer() const {
    if (!j_.is_number_integer()) fail("expected an integer, got " + std::string(j_.type_name()));
    return j_.get<int>();
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("expected true or false, got " + std::string(j_.type_name()));
    return j_.get<bool>();
  }
  std::string str() const {
    if (!j_.is_string()) fail("expected a string, got " + std::string(j_.type_name()));
    return j_.get<std::string>();
  }
  Eigen::VectorXd vec(long size = -1) const {
    const Json& a = array(size);
    Eigen::VectorXd v(static_cast<Eigen::Index>(a.size()));
    for (std::size_t i = 0; i < a.size(); ++i) v[static_cast<Eigen::Index>(i)] = (*this)[i].num();
    return v;
  }
  Eigen::Vector3d vec3() const { return vec(3); }

 private:
  const Json& j_;
  std::string path_;
  const std::string& where_;
};

/// The enum value whose to_string is `name`, over the values first..last.
template <class E>
E enum_from(const Node& n, E first, E last) {
  const std::string name = n.str();
  std::string valid;
  for (int v = static_cast<int>(first); v <= static_cast<int>(last); ++v) {
    if (to_string(static_cast<E>(v)) == name) return static_cast<E>(v);
    valid += (valid.empty() ? "" : ", ") + std::string(to_string(static_cast<E>(v)));
  }
  n.fail("unknown name '" + name + "'; expected one of " + valid);
}

std::vector<RejectionCount> read_rejections(const Node& n) {
  std::vector<RejectionCount> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const Node e = n[i];
    RejectionCount r;
    r.first.stage = enum_from(e["stage"], Stage::proposal, Stage::command);
    r.first.source = e["source"].str();
    r.first.quantity = enum_from(e["quantity"], Quantity::none, Quantity::mounting_surface);
    r.count = e["count"].integer();
    r.first.detail = e["detail"].str();
    if (e.has("part")) r.first.part = enum_from(e["part"], MotionPart::none, MotionPart::braking);
    if (e.has("joint")) r.first.joint = e["joint"].integer();
    if (e.has("time")) r.first.time = e["time"].num();
    out.push_back(std::move(r));
  }
  return out;
}

void read_timing(const Node& n, PlanTimings& t) {
  const std::pair<const char*, double*> stages[] = {
      {"checks", &t.checks}, {"filters", &t.filters}, {"ik", &t.ik}, {"launch", &t.launch},
      {"poses", &t.poses}, {"proposals", &t.proposals}, {"total", &t.total}, {"trajectories", &t.trajectories},
      {"verification", &t.verification}};
  for (const auto& [key, value] : n.object().items()) {
    bool known = false;
    for (const auto& [name, slot] : stages)
      if (key == name) {
        *slot = n[key].num();
        known = true;
      }
    if (!known) n[key].fail("unknown planning stage (expected checks, filters, ik, launch, poses, proposals, total, "
                            "trajectories, verification)");
  }
}

void read_release(const Node& n, long dofs, ThrowPlan& p) {
  ReleaseInfo& r = p.release;
  r.time = n["time"].num();
  r.q = n["q"].vec(dofs);
  r.qd = n["qd"].vec(dofs);
  r.position = n["position"].vec3();
  r.velocity = n["velocity"].vec3();
  n["speed"].num();
  n["window"].array(2);
  r.window_begin = n["window"][0].num();
  r.window_end = n["window"][1].num();
  n["required_window"].array(2);
  r.required_begin = n["required_window"][0].num();
  r.required_end = n["required_window"][1].num();
  n["window_covers_required"].boolean();
  r.landing_spread = n["landing_spread"].num();
  r.hold = n["hold"].num();
  r.gravity_following = n["gravity_following"].boolean();
  if (r.window_begin > r.window_end) n["window"].fail("begin after end");
}

void read_command(const Node& root, ThrowPlan& p) {
  const Node n = root["command"];
  ReleaseCommand& c = p.command;
  c.kind = n["kind"].str();
  c.command_time = n["time"].num();
  c.expected_delay = n["expected_delay"].num();
  n["delay_window"].array(2);
  c.delay_min = n["delay_window"][0].num();
  c.delay_max = n["delay_window"][1].num();
  if (root["gripper_command_time"].num() != c.command_time)
    root["gripper_command_time"].fail("differs from command.time");
  if (c.kind == "pneumatic_push") {
    const Node pn = root["pneumatic"];
    c.pressure_bar = pn["pressure_bar"].num();
    c.valve_ms = pn["valve_ms"].num();
    c.tool_pose = pn["tool_pose"].vec(6);
  } else if (root.has("pneumatic")) {
    root["pneumatic"].fail("present for a '" + c.kind + "' command (only pneumatic_push has it)");
  }
}

/// One constant-jerk piece per sample interval (and a closing zero-length piece), so that the
/// rebuilt trajectory samples to the JSON's values at the JSON's sample times.
Trajectory rebuild_trajectory(const Node& n, int arm, int base, double& dt) {
  dt = n["dt"].num();
  if (!(dt > 0)) n["dt"].fail("must be > 0");
  const Node t = n["t"];
  const std::size_t count = t.size();
  if (count == 0) n["t"].fail("no samples");
  const double target_time = n["target_time"].num();
  double duration = n["duration"].num();
  const int steps = static_cast<int>(count) - 1;
  if (t[static_cast<std::size_t>(steps)].num() != duration) n["t"].fail("the last sample is not at the duration");
  // The writer samples min(k dt, duration) for k = 0..ceil(duration / dt): a duration rounded
  // down onto the grid would lose a sample, so it is placed just after the grid point.
  if (static_cast<int>(std::ceil(duration / dt - 1e-9)) != steps) duration = (steps - 1 + 1e-8) * dt;
  if (static_cast<int>(std::ceil(duration / dt - 1e-9)) != steps)
    n["t"].fail(std::to_string(count) + " samples do not fit duration " + std::to_string(duration) + " s at dt " +
                std::to_string(dt) + " s");
  const Node q = n["q"], qd = n["qd"], qdd = n["qdd"];
  for (const Node& a : {q, qd, qdd}) a.array(static_cast<long>(count));
  std::vector<Eigen::VectorXd> Q(count), QD(count), QDD(count);
  for (std::size_t k = 0; k < count; ++k) {
    Q[k].resize(arm + base), QD[k].resize(arm + base), QDD[k].resize(arm + base);
    Q[k].head(arm) = q[k].vec(arm);
    QD[k].head(arm) = qd[k].vec(arm);
    QDD[k].head(arm) = qdd[k].vec(arm);
    if (base) {
      n["base"].array(static_cast<long>(count)), n["base_qd"].array(static_cast<long>(count));
      Q[k].tail(base) = n["base"][k].vec(base);
      QD[k].tail(base) = n["base_qd"][k].vec(base);
    }
  }
  for (std::size_t k = 0; k + 1 < count && base; ++k) {  // base accelerations: not in the JSON
    const double h = std::min((k + 1) * dt, duration) - std::min(k * dt, duration);
    QDD[k].tail(base) = (QD[k + 1].tail(base) - QD[k].tail(base)) / h;
  }
  if (count > 1 && base) QDD[count - 1].tail(base) = QDD[count - 2].tail(base);
  TrajectoryBuilder b(arm + base);
  for (std::size_t k = 0; k < count; ++k) {
    const double t0 = std::min(k * dt, duration);
    const double h = k + 1 < count ? std::min((k + 1) * dt, duration) - t0 : 0.0;
    for (int i = 0; i < arm + base; ++i) {
      const double jerk = h > 0 ? (QDD[k + 1][i] - QDD[k][i]) / h : 0.0;
      b.append(i, JerkSegment{t0, h, Q[k][i], QD[k][i], QDD[k][i], jerk});
    }
  }
  if (!(target_time >= 0 && target_time <= duration)) n["target_time"].fail("outside [0, duration]");
  b.set_times(target_time, duration);
  return b.build();
}

void read_feasible(const Node& root, PlanDocument& d) {
  ThrowPlan& p = d.plan;
  const long dofs = static_cast<long>(d.joint_names.size());
  read_release(root["release"], dofs, p);
  p.predicted_landing = root["predicted_landing"].vec3();
  read_command(root, p);
  const Node c = root["candidate"];
  p.candidate.phi = c["phi"].num();
  p.candidate.gamma = c["gamma"].num();
  p.candidate.speed_margin = c["speed_margin"].num();
  p.candidate.source = c["source"].str();
  if (root.has("base_pose")) p.candidate.base_pose = root["base_pose"].vec3();
  p.candidate.q = p.release.q;
  p.candidate.qd = p.release.qd;
  p.candidate.release_position = p.release.position;
  p.candidate.release_velocity = p.release.velocity;
  p.candidate.predicted_landing = p.predicted_landing;
  const Node tr = root["trajectory"];
  const int base = static_cast<int>(dofs) - d.arm_dofs;
  p.trajectory = rebuild_trajectory(tr, d.arm_dofs, base, p.dt);
  const int ri = tr["release_index"].integer();
  if (ri < 0 || ri >= static_cast<int>(tr["t"].size()) || std::abs(tr["t"][static_cast<std::size_t>(ri)].num() - p.release.time) > p.dt + 1e-6)
    tr["release_index"].fail("not the sample at release.time");
  root["tool_path"].object();
  root["flight"].object();
}

}  // namespace

PlanDocument plan_from_json(const std::string& text, const std::string& where) {
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw Error(where + ": not valid JSON: " + e.what());
  }
  PlanDocument d;
  const Node root(j, "", where);
  d.schema_version = root["schema_version"].str();
  const std::string major = std::string(kPlanSchemaVersion).substr(0, std::string(kPlanSchemaVersion).find('.') + 1);
  if (d.schema_version.rfind(major, 0) != 0)
    root["schema_version"].fail("'" + d.schema_version + "' is not " + major + "x: this throwkit reads plan schema " +
                                kPlanSchemaVersion);
  ThrowPlan& p = d.plan;
  try {
    p.status = plan_status_from_string(root["status"].str());
  } catch (const Error& e) {
    root["status"].fail(e.what());
  }
  p.feasible = root["feasible"].boolean();
  if (p.feasible != (p.status == PlanStatus::ok)) root["feasible"].fail("contradicts status '" + root["status"].str() + "'");
  p.reason = root["reason"].str();
  p.rejections = read_rejections(root["rejections"]);
  for (std::size_t i = 0; i < root["joint_names"].size(); ++i) d.joint_names.push_back(root["joint_names"][i].str());
  d.arm_dofs = static_cast<int>(d.joint_names.size());
  if (d.arm_dofs >= 2 && d.joint_names[d.arm_dofs - 2] == "base_x" && d.joint_names[d.arm_dofs - 1] == "base_y") d.arm_dofs -= 2;
  p.box.center = root["target"].vec3();
  const Eigen::VectorXd size = root["box_size"].vec(2);
  p.box.size = {size[0], size[1]};
  p.candidates = root["candidates"].integer();
  p.trajectories = root["trajectories_computed"].integer();
  read_timing(root["timing_ms"], p.timing);
  if (p.feasible) read_feasible(root, d);
  d.source = std::move(j);
  return d;
}

nlohmann::json plan_json(const PlanDocument& doc, const Setup& setup) {
  if (joint_names(setup.robot) != doc.joint_names) {
    std::string mine, theirs;
    for (const auto& n : joint_names(setup.robot)) mine += (mine.empty() ? "" : ", ") + n;
    for (const auto& n : doc.joint_names) theirs += (theirs.empty() ? "" : ", ") + n;
    throw Error("plan_json: the plan is for joints [" + theirs + "], the setup " + setup.config.file + " has [" + mine + "]");
  }
  Json j = plan_json(doc.plan, setup);
  if (!doc.plan.feasible) return j;
  const Json& s = doc.source;
  j["tool_path"] = s.at("tool_path");
  j["flight"] = s.at("flight");
  j["release"]["speed"] = s.at("release").at("speed");
  j["release"]["window_covers_required"] = s.at("release").at("window_covers_required");
  j["trajectory"]["release_index"] = s.at("trajectory").at("release_index");
  return j;
}

}  // namespace throwkit
