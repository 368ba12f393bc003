// Message <-> library conversions of throwkit_node (convert.hpp).
#include "convert.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <sstream>

#include "throwkit/format.hpp"
#include "throwkit/plan_json.hpp"

namespace throwkit_ros {

namespace {
std::string num(double v) { return throwkit::fmt_fixed(v, 4); }
}  // namespace

std::string check_frame(const std::string& frame, const std::string& expected, const std::string& what) {
  if (frame == expected) return "";
  return what + ".header.frame_id is '" + frame + "'; this node plans in '" + expected +
         "' (the robot's base link, parameter ~frame_id): transform the request into it";
}

std::string check_point(const geometry_msgs::Point& p, const std::string& what) {
  const double v[3] = {p.x, p.y, p.z};
  for (int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i])) return what + "." + "xyz"[i] + " is not a finite number (m)";
  return "";
}

std::string box_from_pose(const geometry_msgs::Pose& pose, const Eigen::Vector2d& size, throwkit::TargetBox& box) {
  const throwkit::PoseQuat pq = pose_from_msg(pose);
  if (std::string why = throwkit::check_pose(pq, "box_pose.pose"); !why.empty()) return why;
  const Eigen::Vector4d& c = pq.quaternion_xyzw;
  const Eigen::Matrix3d R = Eigen::Quaterniond(c[3], c[0], c[1], c[2]).normalized().toRotationMatrix();
  const double tilt = std::acos(std::clamp(R(2, 2), -1.0, 1.0));  // angle between box z and world z
  if (tilt > kMaxBoxTilt)
    return "box_pose.pose.orientation tilts the box by " + num(tilt) + " rad; the opening must face up (roll, pitch <= " +
           num(kMaxBoxTilt) + " rad)";
  box.center = pq.position;
  box.size = size;
  box.yaw = std::atan2(R(1, 0), R(0, 0));
  return "";
}

std::string joint_state_from_msg(const sensor_msgs::JointState& js, const std::vector<std::string>& names,
                                 throwkit::JointState& out) {
  out = {};
  if (js.name.empty() && js.position.empty()) return "";
  const size_t n = names.size();
  if (js.name.size() != js.position.size())
    return "start: " + std::to_string(js.name.size()) + " names but " + std::to_string(js.position.size()) +
           " positions (give one position per name)";
  if (!js.velocity.empty() && js.velocity.size() != js.name.size())
    return "start: " + std::to_string(js.velocity.size()) + " velocities for " + std::to_string(js.name.size()) +
           " names (give none or one per name)";
  std::map<std::string, size_t> index;
  for (size_t i = 0; i < n; ++i) index[names[i]] = i;
  out = throwkit::JointState::zeros(static_cast<int>(n));
  std::vector<bool> seen(n, false);
  for (size_t k = 0; k < js.name.size(); ++k) {
    const auto it = index.find(js.name[k]);
    if (it == index.end()) {
      std::string all;
      for (const auto& s : names) all += (all.empty() ? "" : ", ") + s;
      out = {};
      return "start.name[" + std::to_string(k) + "] = '" + js.name[k] + "' is not a joint of the robot (" + all + ")";
    }
    const double q = js.position[k], qd = js.velocity.empty() ? 0.0 : js.velocity[k];
    if (!std::isfinite(q) || !std::isfinite(qd)) {
      out = {};
      return "start: joint '" + js.name[k] + "' has a non-finite position or velocity";
    }
    out.q[static_cast<int>(it->second)] = q;
    out.qd[static_cast<int>(it->second)] = qd;
    seen[it->second] = true;
  }
  for (size_t i = 0; i < n; ++i)
    if (!seen[i]) {
      out = {};
      return "start: joint '" + names[i] + "' is missing (give every joint of the robot, or none)";
    }
  return "";
}

throwkit::PoseQuat pose_from_msg(const geometry_msgs::Pose& p) {
  throwkit::PoseQuat q;
  q.position = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  q.quaternion_xyzw = Eigen::Vector4d(p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w);
  return q;
}

geometry_msgs::Pose pose_to_msg(const Eigen::Isometry3d& T) {
  geometry_msgs::Pose p;
  p.position.x = T.translation().x();
  p.position.y = T.translation().y();
  p.position.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  p.orientation.x = q.x();
  p.orientation.y = q.y();
  p.orientation.z = q.z();
  p.orientation.w = q.w();
  return p;
}

trajectory_msgs::JointTrajectory trajectory_to_msg(const throwkit::ThrowPlan& plan, int arm_dofs,
                                                   const std::vector<std::string>& names, const ros::Time& stamp,
                                                   const std::string& frame) {
  trajectory_msgs::JointTrajectory m;
  m.header.stamp = stamp;
  m.header.frame_id = frame;
  m.joint_names = names;
  if (!plan.feasible) return m;
  const nlohmann::json j = throwkit::trajectory_json(plan.trajectory, plan.dt, arm_dofs, plan.release.time);
  const auto& t = j["t"];
  const auto &q = j["q"], &qd = j["qd"], &qdd = j["qdd"];
  const bool base = j.contains("base");
  m.points.resize(t.size());
  for (size_t k = 0; k < t.size(); ++k) {
    auto& p = m.points[k];
    p.positions = q[k].get<std::vector<double>>();
    p.velocities = qd[k].get<std::vector<double>>();
    p.accelerations = qdd[k].get<std::vector<double>>();
    if (base) {  // base x, y (trajectory_json gives no base acceleration: sampled and rounded the same way)
      for (double v : j["base"][k]) p.positions.push_back(v);
      for (double v : j["base_qd"][k]) p.velocities.push_back(v);
      const auto s = plan.trajectory.state_at(t[k].get<double>());
      for (int i = arm_dofs; i < s.qdd.size(); ++i) p.accelerations.push_back(throwkit::round_to(s.qdd[i], throwkit::kDecimalsSI));
    }
    p.time_from_start = ros::Duration(t[k].get<double>());
  }
  return m;
}

throwkit_ros::ThrowCommand command_to_msg(const throwkit::ThrowPlan& plan, double voltage, uint32_t plan_id,
                                          const ros::Time& stamp, const std::string& frame) {
  throwkit_ros::ThrowCommand c;
  c.header.stamp = stamp;
  c.header.frame_id = frame;
  c.plan_id = plan_id;
  if (!plan.feasible) return c;
  const auto& r = plan.release;
  const auto& k = plan.command;
  c.kind = k.kind;
  c.release_time = r.time;
  c.window_begin = r.window_begin;
  c.window_end = r.window_end;
  c.command_time = k.command_time;
  c.expected_delay = k.expected_delay;
  if (k.kind == "pneumatic_push") {
    c.pressure_bar = static_cast<float>(k.pressure_bar);
    c.pressure_voltage = static_cast<float>(voltage);
    c.valve_ms = k.valve_ms;
    if (k.tool_pose.size() == 6) {  // x, y, z, roll, pitch, yaw (R = Rz(yaw) Ry(pitch) Rx(roll))
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translation() = k.tool_pose.head<3>();
      T.linear() = (Eigen::AngleAxisd(k.tool_pose[5], Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(k.tool_pose[4], Eigen::Vector3d::UnitY()) *
                    Eigen::AngleAxisd(k.tool_pose[3], Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      c.tool_pose = pose_to_msg(T);
    }
  }
  c.tool_pose.orientation.w = c.tool_pose.orientation.w == 0 && c.tool_pose.orientation.x == 0 &&
                                      c.tool_pose.orientation.y == 0 && c.tool_pose.orientation.z == 0
                                  ? 1.0
                                  : c.tool_pose.orientation.w;
  c.release_position.x = r.position.x();
  c.release_position.y = r.position.y();
  c.release_position.z = r.position.z();
  c.release_velocity.x = r.velocity.x();
  c.release_velocity.y = r.velocity.y();
  c.release_velocity.z = r.velocity.z();
  c.predicted_landing.x = plan.predicted_landing.x();
  c.predicted_landing.y = plan.predicted_landing.y();
  c.predicted_landing.z = plan.predicted_landing.z();
  return c;
}

}  // namespace throwkit_ros
