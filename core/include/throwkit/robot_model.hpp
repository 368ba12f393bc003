#pragma once
// RobotModel: an immutable serial chain (base -> tool frame) read from a URDF (urdfdom) plus a
// limits YAML with what the URDF lacks (acceleration, jerk, Cartesian limits, mobile base).
// Algorithms are free functions on (model, workspace), after Pinocchio's model/data split: the
// workspace holds every buffer, so forward kinematics and the Jacobian never allocate.
//
// Frames: all results are in the arm base frame (the URDF root link), z up, unless noted.
// Mobile base: the planar base adds two prismatic DoFs (x, y) *after* the arm joints in every
// joint vector that includes them (q = [q_arm(7), x, y]); the arm kinematics functions take the
// arm part only, and base motion is a pure translation of the arm base.
//
// Thread-safety: a RobotModel is immutable once loaded and may be shared by any number of
// threads; the free functions are safe to call concurrently with one RobotWorkspace per thread
// (a workspace is written by every call that takes it). load_robot_model is reentrant. At most
// kMaxDofs (throwkit/dof.hpp) DoFs in total, arm joints plus base axes.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace throwkit {

struct CollisionPrimitive {
  enum class Type { Sphere, Box, Cylinder };
  Type type = Type::Sphere;
  std::string link;              ///< URDF link it belongs to
  int body = -1;                 ///< index into RobotModel::bodies (-1: fixed to the base)
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< in the body frame
  double radius = 0, length = 0;                             ///< sphere / cylinder (along z)
  Eigen::Vector3d box = Eigen::Vector3d::Zero();             ///< box full extents
};

/// One moving body of the chain: the fixed transform from the parent body frame to its joint
/// frame, then a rotation about `axis` (revolute) by q[joint]. Links attached by fixed joints are
/// merged into the nearest moving ancestor (inertia, collision primitives, tool frame).
struct Body {
  std::string link;     ///< URDF link name of the moving child
  std::string joint;    ///< URDF joint name
  Eigen::Isometry3d parent_to_joint = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, in the joint frame
  double mass = 0;                                 ///< merged mass (kg)
  Eigen::Vector3d com = Eigen::Vector3d::Zero();   ///< merged CoM in the body frame (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  ///< merged inertia about the CoM, body axes
};

struct JointLimits {
  Eigen::VectorXd q_min, q_max;  ///< rad
  Eigen::VectorXd qd_max;        ///< rad/s (symmetric)
  Eigen::VectorXd qdd_max;       ///< rad/s^2
  Eigen::VectorXd qddd_max;      ///< rad/s^3
  Eigen::VectorXd tau_max;       ///< N m
};

struct CartesianLimits {
  double max_speed = 0;  ///< tool translational speed (m/s); 0 = none
  double max_acceleration = 0;
  double max_jerk = 0;
};

/// Optional planar omnidirectional base carrying the arm.
struct BaseLimits {
  bool present = false;
  double arm_base_height = 0;  ///< arm base frame above the floor (m)
  Eigen::Vector2d max_velocity = Eigen::Vector2d::Zero();      ///< m/s per axis
  Eigen::Vector2d max_acceleration = Eigen::Vector2d::Zero();  ///< m/s^2 per axis
  Eigen::Vector2d max_jerk = Eigen::Vector2d::Zero();          ///< m/s^3 per axis
  Eigen::Vector2d footprint = Eigen::Vector2d::Zero();         ///< x, y extents of the chassis (m)
  double chassis_height = 0;  ///< top of the chassis below the arm base (m, >= 0)
};

struct RobotModel {
  std::string name;
  std::string urdf_file, limits_file;
  std::string base_link, tool_link;
  std::vector<std::string> joint_names;  ///< arm joints, base -> tool
  std::vector<Body> bodies;              ///< one per arm joint, same order
  Eigen::Isometry3d base_to_first = Eigen::Isometry3d::Identity();  ///< always the identity (the chain starts in the root link frame; Body::parent_to_joint carries the offsets)
  Eigen::Isometry3d tool_offset = Eigen::Isometry3d::Identity();    ///< last body -> tool frame
  Eigen::Isometry3d flange_offset = Eigen::Isometry3d::Identity();  ///< last body -> flange
  JointLimits limits;
  CartesianLimits cartesian;
  BaseLimits base;
  std::vector<CollisionPrimitive> collisions;
  Eigen::Vector3d gravity{0, 0, -9.81};
  double base_fixed_mass = 0;  ///< mass of links fixed to the base (not in any body)

  int dof() const { return static_cast<int>(bodies.size()); }
  /// Number of entries in a full joint vector: arm joints plus 2 if there is a mobile base.
  int total_dof() const { return dof() + (base.present ? 2 : 0); }
};

/// Buffers of the free functions for one model: one per thread, constructed once and reused.
struct RobotWorkspace {
  explicit RobotWorkspace(const RobotModel& model);
  std::vector<Eigen::Isometry3d> body_pose;  ///< world pose of every body frame after FK
  Eigen::Isometry3d tool = Eigen::Isometry3d::Identity();
  // RNEA buffers
  std::vector<Eigen::Vector3d> w, wd, a, f, n, z, p;
  std::vector<Eigen::Matrix3d> R;
};

/// Loads a URDF and a limits YAML. `tool_link` defaults to the limits YAML's `tool_link`.
/// Throws throwkit::Error naming the file and element on malformed input, and naming the file
/// and the count for a robot with more than kMaxDofs DoFs (arm joints + 2 for a mobile base).
RobotModel load_robot_model(const std::string& urdf_file, const std::string& limits_file,
                            const std::string& tool_link = "");

/// Forward kinematics of the arm (q has dof() entries). Fills ws.body_pose and ws.tool and
/// returns the tool pose. Allocation-free.
const Eigen::Isometry3d& forward_kinematics(const RobotModel& model, RobotWorkspace& ws,
                                            const Eigen::Ref<const Eigen::VectorXd>& q);

/// Geometric Jacobian of the tool frame origin in the base frame: rows 0-2 linear velocity,
/// rows 3-5 angular velocity; J is 6 x dof(). Calls forward_kinematics. Allocation-free.
void jacobian(const RobotModel& model, RobotWorkspace& ws,
              const Eigen::Ref<const Eigen::VectorXd>& q,
              Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J);

/// Recursive Newton-Euler inverse dynamics: joint torques for (q, qd, qdd) under model.gravity,
/// with `payload_mass` (kg) as a point mass at the tool frame. Allocation-free.
void inverse_dynamics(const RobotModel& model, RobotWorkspace& ws,
                      const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                      double payload_mass = 0.0);

/// Interval inverse dynamics: bounds [tau_lo, tau_hi] that contain inverse_dynamics() of every
/// (q, qd, qdd) with each entry in its [lo, hi] box (interval arithmetic over the same RNEA;
/// conservative). Returns false, and computes nothing, when it cannot: a joint axis not along
/// +-x, +-y or +-z of its frame, a q interval wider than 1 rad, or sizes that do not match.
/// Allocation-free.
bool torque_enclosure(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q_lo,
                      const Eigen::Ref<const Eigen::VectorXd>& q_hi,
                      const Eigen::Ref<const Eigen::VectorXd>& qd_lo,
                      const Eigen::Ref<const Eigen::VectorXd>& qd_hi,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd_lo,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd_hi, Eigen::Ref<Eigen::VectorXd> tau_lo,
                      Eigen::Ref<Eigen::VectorXd> tau_hi, double payload_mass = 0.0);

/// Throws throwkit::Error if q (arm part) is outside the position limits or not finite.
void check_joint_positions(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const std::string& what);

}  // namespace throwkit
