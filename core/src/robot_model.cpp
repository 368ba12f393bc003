// RobotModel: URDF (urdfdom) + limits YAML -> serial chain; FK, Jacobian, RNEA.
//
// Chain construction: the chain is the path from the URDF root to the tool link. Every
// revolute/continuous joint on it becomes a Body. Links attached by fixed joints, and prismatic
// joints off the chain (gripper fingers, taken as fixed at their lower limit), are merged into
// the nearest moving ancestor: their inertia is combined about the merged CoM (parallel-axis
// theorem), their collision primitives and frames (tool, flange) are expressed in that body's
// frame. Links with no moving ancestor belong to the fixed base (body -1).
#include "throwkit/robot_model.hpp"

#include "joint_axis.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "throwkit/dof.hpp"
#include "throwkit/error.hpp"
#include "throwkit/input_file.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {
namespace fs = std::filesystem;

namespace {

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond qr(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (qr.norm() > 0) qr.normalize();
  T.linear() = qr.toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

// Largest length (m) a URDF may give: origins, sizes. A robot cell is a few metres; beyond this
// the numbers are a typo or an attack (1e300 overflowed the hedgehog build).
constexpr double kMaxUrdfLength = 1000.0;
// Largest link mass (kg) a URDF may give.
constexpr double kMaxUrdfMass = 1e6;
// Deepest XML element nesting accepted in a URDF (see xml_depth).
constexpr int kMaxUrdfXmlDepth = 100;
// Most links a URDF may have (the link tree is walked recursively).
constexpr std::size_t kMaxUrdfLinks = 1000;
// Largest gravity component of a limits YAML (m/s^2): Earth's is 9.81; 1e300 would overflow RNEA.
constexpr double kMaxGravity = 100.0;

// A URDF <origin> checked: finite position within kMaxUrdfLength, finite rotation. `what` names
// the file and element.
Eigen::Isometry3d checked_iso(const urdf::Pose& p, const std::string& what) {
  const Eigen::Vector3d xyz(p.position.x, p.position.y, p.position.z);
  const Eigen::Vector4d quat(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  if (!xyz.allFinite() || !quat.allFinite())
    throw Error(what + " <origin>: xyz and rpy must be finite numbers");
  if (xyz.cwiseAbs().maxCoeff() > kMaxUrdfLength)
    throw Error(what + " <origin>: xyz (" + fmt(xyz.x()) + ", " + fmt(xyz.y()) + ", " + fmt(xyz.z()) +
                ") m is beyond the " + fmt(kMaxUrdfLength) + " m a robot model may span");
  return to_iso(p);
}

// A rigid body's inertia about its centre of mass is physical when its principal moments are
// >= 0 and each is at most the sum of the other two (triangle inequality), and a massless body
// has none. Tolerance: 1e-3 of the trace (URDFs round their values).
void check_physical_inertia(double mass, const Eigen::Matrix3d& I, const std::string& w) {
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-3 * std::abs(I.trace()) + 1e-12;
  const std::string moments = "principal moments (" + fmt(e[0]) + ", " + fmt(e[1]) + ", " + fmt(e[2]) + ") kg m^2";
  if (mass == 0 && I.cwiseAbs().maxCoeff() > 1e-12)
    throw Error(w + ": mass 0 with a non-zero inertia (" + moments + "); a massless link has no inertia");
  if (e.minCoeff() < -tol) throw Error(w + ": inertia is not positive semi-definite: " + moments);
  if (e[0] + e[1] < e[2] - tol)  // ascending: the largest is e[2]
    throw Error(w + ": inertia breaks the triangle inequality (" + moments +
                "; each moment must be at most the sum of the other two)");
}

// A URDF length (m) checked: positive, finite and at most kMaxUrdfLength.
double checked_length(double v, const std::string& what) {
  if (!(v > 0) || !std::isfinite(v)) throw Error(what + " must be > 0 (got " + fmt(v) + ")");
  if (v > kMaxUrdfLength)
    throw Error(what + " " + fmt(v) + " m is beyond the " + fmt(kMaxUrdfLength) + " m a robot model may span");
  return v;
}

struct MassPart {
  double m = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  // CoM in the owner frame
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();  // about c, owner axes
};

// Combines point masses with rotational inertia about their own CoMs into one rigid body.
MassPart combine(const std::vector<MassPart>& parts) {
  MassPart out;
  for (const auto& p : parts) {
    out.m += p.m;
    out.c += p.m * p.c;
  }
  if (out.m <= 0) return MassPart{};
  out.c /= out.m;
  for (const auto& p : parts) {
    const Eigen::Vector3d d = p.c - out.c;
    out.I += p.I + p.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  out.I = 0.5 * (out.I + out.I.transpose());
  return out;
}

std::string default_limits_file(const std::string& urdf_file) {
  fs::path p(urdf_file);
  return (p.parent_path() / (p.stem().string() + ".limits.yaml")).string();
}

/// Deepest element nesting of an XML text (a scan of its tags: comments, CDATA, processing
/// instructions, declarations and quoted attribute values are skipped). urdfdom's XML parser
/// recurses once per level, so a few hundred thousand nested elements overflow the stack
/// (segfault); a URDF needs about four levels. Stops counting past `limit`.
int xml_depth(const std::string& x, int limit) {
  int depth = 0, deepest = 0;
  std::size_t i = 0;
  auto skip_past = [&](const char* end) {
    const std::size_t e = x.find(end, i);
    i = e == std::string::npos ? x.size() : e + std::strlen(end);
  };
  while ((i = x.find('<', i)) != std::string::npos) {
    if (x.compare(i, 4, "<!--") == 0) skip_past("-->");
    else if (x.compare(i, 9, "<![CDATA[") == 0) skip_past("]]>");
    else if (x.compare(i, 2, "<?") == 0) skip_past("?>");
    else if (x.compare(i, 2, "<!") == 0) skip_past(">");
    else {
      const bool closing = x.compare(i, 2, "</") == 0;
      char quote = 0;
      std::size_t j = i + 1;
      for (; j < x.size(); ++j) {  // the end of the tag, '>' inside quotes not counted
        if (quote) {
          if (x[j] == quote) quote = 0;
        } else if (x[j] == '"' || x[j] == '\'') {
          quote = x[j];
        } else if (x[j] == '>') {
          break;
        }
      }
      const bool self_closing = j < x.size() && j > i + 1 && x[j - 1] == '/';
      if (closing) depth = std::max(0, depth - 1);
      else if (!self_closing) deepest = std::max(deepest, ++depth);
      if (deepest > limit) return deepest;
      i = j;
    }
  }
  return deepest;
}

/// Reads and parses a URDF file; throws naming the file when it is missing or malformed.
urdf::ModelInterfaceSharedPtr read_urdf(const std::string& urdf_file) {
  std::error_code ec;  // fs::exists throws on a name too long for the file system
  if (!fs::exists(urdf_file, ec))
    throw Error(quote_for_message(urdf_file) +
                (ec && ec != std::errc::no_such_file_or_directory
                     ? ": cannot use the path (" + ec.message() + ")"
                     : std::string(": URDF file not found (give the path to a .urdf file)")));
  const std::string xml = read_input_file(urdf_file, kMaxUrdfBytes, "URDF");
  if (xml_depth(xml, kMaxUrdfXmlDepth) > kMaxUrdfXmlDepth)
    throw Error(urdf_file + ": malformed URDF: XML elements nested more than " + std::to_string(kMaxUrdfXmlDepth) +
                " levels deep (a URDF needs about four: <robot><link><inertial><origin/>)");
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw Error(urdf_file + ": malformed URDF: " + e.what());
  }
  if (!urdf || !urdf->getRoot())
    throw Error(urdf_file +
                ": malformed URDF (urdfdom could not parse it; its messages above give the "
                "element; the file must be well-formed XML with one <robot> tree)");
  // the link tree is walked recursively: a chain of 100 000 links would overflow the stack
  if (urdf->links_.size() > kMaxUrdfLinks)
    throw Error(urdf_file + ": " + std::to_string(urdf->links_.size()) + " links; throwkit reads at most " +
                std::to_string(kMaxUrdfLinks) + " (an arm with its tool and base has a few dozen)");
  return urdf;
}

/// The limits YAML to read: `limits_file_in`, or <urdf stem>.limits.yaml next to the URDF when
/// empty. Throws if the file does not exist.
std::string resolve_limits_file(const std::string& urdf_file, const std::string& limits_file_in) {
  const std::string limits_file =
      limits_file_in.empty() ? default_limits_file(urdf_file) : limits_file_in;
  if (!fs::exists(limits_file))
    throw Error(limits_file + ": limits YAML not found" +
                (limits_file_in.empty() ? " (default: <urdf stem>.limits.yaml next to " + urdf_file +
                                              "; pass the limits file explicitly)"
                                        : std::string()));
  return limits_file;
}

/// Where a URDF link sits in the chain: the moving body it is merged into and its frame there.
struct LinkInfo {
  int owner = -1;                                       // body index, -1: the fixed base
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();  // owner body frame -> link frame
};

/// Depth-first walk of the URDF tree from the root: every revolute/continuous joint on the path
/// root -> tool becomes a Body of `model`; fixed links and prismatic joints off the chain are
/// merged into their moving ancestor (inertia parts, collision primitives, link frames).
/// Throws naming the URDF file and the link or joint on unsupported or malformed elements.
class ChainWalk {
 public:
  ChainWalk(const std::string& urdf_file, const urdf::ModelInterface& urdf,
            std::set<std::string> chain, RobotModel& model)
      : urdf_file_(urdf_file), urdf_(urdf), chain_(std::move(chain)), model_(model) {}

  void visit(const urdf::LinkConstSharedPtr& link, const LinkInfo& li) {
    info[link->name] = li;
    if (link->inertial) add_inertial(*link, li);
    for (const auto& col : link->collision_array)
      if (col && col->geometry) add_collision(*link, *col, li);
    for (const auto& j : link->child_joints) {
      auto child = urdf_.getLink(j->child_link_name);
      if (!child) throw Error(urdf_file_ + ": joint '" + j->name + "' has no child link");
      const LinkInfo ci = child_info(*j, *child, li);
      visit(child, ci);
    }
  }

  std::map<std::string, LinkInfo> info;         ///< every link visited
  std::vector<std::vector<MassPart>> parts{1};  ///< parts[owner + 1]
  std::vector<double> urdf_lower, urdf_upper, urdf_vel, urdf_effort;  ///< per body (NaN/0: none)

 private:
  void add_inertial(const urdf::Link& link, const LinkInfo& li) {
    const auto& in = *link.inertial;
    const std::string w = urdf_file_ + ": link '" + link.name + "' <inertial>";
    if (!std::isfinite(in.mass) || in.mass < 0 || in.mass > kMaxUrdfMass)
      throw Error(w + ": mass " + fmt(in.mass) + " must be finite, >= 0 and at most " + fmt(kMaxUrdfMass) + " kg");
    Eigen::Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    if (!I.allFinite()) throw Error(w + ": inertia values must be finite");
    const double i_max = kMaxUrdfMass * kMaxUrdfLength * kMaxUrdfLength;
    if (I.cwiseAbs().maxCoeff() > i_max)
      throw Error(w + ": inertia values must be at most " + fmt(i_max) + " kg m^2 (mass bound x length bound squared)");
    check_physical_inertia(in.mass, I, w);
    const Eigen::Isometry3d Ti = li.T * checked_iso(in.origin, w);
    MassPart mp;
    mp.m = in.mass;
    mp.c = Ti.translation();
    mp.I = Ti.linear() * I * Ti.linear().transpose();
    parts[static_cast<size_t>(li.owner + 1)].push_back(mp);
  }

  void add_collision(const urdf::Link& link, const urdf::Collision& col, const LinkInfo& li) {
    CollisionPrimitive cp;
    cp.link = link.name;
    cp.body = li.owner;
    const std::string w = urdf_file_ + ": link '" + link.name + "' <collision>";
    cp.origin = li.T * checked_iso(col.origin, w);
    switch (col.geometry->type) {
      case urdf::Geometry::SPHERE: {
        cp.type = CollisionPrimitive::Type::Sphere;
        cp.radius = checked_length(static_cast<const urdf::Sphere&>(*col.geometry).radius, w + ": sphere radius");
        break;
      }
      case urdf::Geometry::BOX: {
        cp.type = CollisionPrimitive::Type::Box;
        const auto& d = static_cast<const urdf::Box&>(*col.geometry).dim;
        cp.box = Eigen::Vector3d(checked_length(d.x, w + ": box size x"), checked_length(d.y, w + ": box size y"),
                                 checked_length(d.z, w + ": box size z"));
        break;
      }
      case urdf::Geometry::CYLINDER: {
        cp.type = CollisionPrimitive::Type::Cylinder;
        const auto& c = static_cast<const urdf::Cylinder&>(*col.geometry);
        cp.radius = checked_length(c.radius, w + ": cylinder radius");
        cp.length = checked_length(c.length, w + ": cylinder length");
        break;
      }
      default:
        throw Error(w + ": mesh collision geometry is not supported; describe the link "
                        "with <sphere>, <box> or <cylinder> primitives");
    }
    model_.collisions.push_back(cp);
  }

  /// The owner and frame of `child`, reached from its parent (at `li`) through joint `j`; a
  /// revolute joint on the chain adds a body.
  LinkInfo child_info(const urdf::Joint& j, const urdf::Link& child, const LinkInfo& li) {
    const std::string w = urdf_file_ + ": joint '" + j.name + "'";
    const Eigen::Isometry3d origin = checked_iso(j.parent_to_joint_origin_transform, w);
    const bool on_chain = chain_.count(j.name) > 0;
    LinkInfo ci;
    switch (j.type) {
      case urdf::Joint::FIXED:
        ci.owner = li.owner;
        ci.T = li.T * origin;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
        if (!on_chain)
          throw Error(w + ": a revolute joint off the chain " + model_.base_link + " -> " +
                      model_.tool_link +
                      " is not supported (only fixed and prismatic joints may branch "
                      "off; choose a tool link past this joint)");
        add_body(j, child, li.T * origin, w);
        ci.owner = static_cast<int>(model_.bodies.size()) - 1;
        ci.T = Eigen::Isometry3d::Identity();
        break;
      case urdf::Joint::PRISMATIC: {
        if (on_chain)
          throw Error(w + ": a prismatic joint on the chain " + model_.base_link + " -> " +
                      model_.tool_link +
                      " is not supported (throwkit chains are revolute; prismatic joints "
                      "off the chain, e.g. fingers, are held at their lower limit)");
        const double lower = j.limits ? j.limits->lower : 0.0;
        if (!std::isfinite(lower) || std::abs(lower) > kMaxUrdfLength)
          throw Error(w + ": <limit lower> must be finite and within +-" + fmt(kMaxUrdfLength) + " m");
        Eigen::Vector3d ax(j.axis.x, j.axis.y, j.axis.z);
        if (ax.norm() > 0) ax.normalize();
        ci.owner = li.owner;
        ci.T = li.T * origin * Eigen::Translation3d(lower * ax);
        break;
      }
      default:
        throw Error(w + ": joint type not supported (use revolute, continuous, fixed, or "
                        "prismatic off the chain)");
    }
    return ci;
  }

  /// A moving body for revolute/continuous joint `j` and the joint's URDF limits.
  void add_body(const urdf::Joint& j, const urdf::Link& child, const Eigen::Isometry3d& parent_to_joint,
                const std::string& w) {
    Body b;
    b.link = child.name;
    b.joint = j.name;
    b.parent_to_joint = parent_to_joint;
    const Eigen::Vector3d ax(j.axis.x, j.axis.y, j.axis.z);
    if (!(ax.norm() > 1e-12) || !ax.allFinite()) throw Error(w + ": <axis> must be a non-zero vector");
    b.axis = ax.normalized();
    model_.bodies.push_back(b);
    model_.joint_names.push_back(j.name);
    parts.emplace_back();
    const bool cont = j.type == urdf::Joint::CONTINUOUS;
    double lo = std::numeric_limits<double>::quiet_NaN(), hi = lo, vel = 0, eff = 0;
    if (j.limits) {
      if (!cont) {
        lo = j.limits->lower;
        hi = j.limits->upper;
      }
      vel = j.limits->velocity;
      eff = j.limits->effort;
    }
    urdf_lower.push_back(lo);
    urdf_upper.push_back(hi);
    urdf_vel.push_back(vel);
    urdf_effort.push_back(eff);
  }

  const std::string& urdf_file_;
  const urdf::ModelInterface& urdf_;
  const std::set<std::string> chain_;
  RobotModel& model_;
};

/// Merged inertia of every body and the mass fixed to the base.
void merge_inertias(RobotModel& model, const std::vector<std::vector<MassPart>>& parts) {
  for (int i = 0; i < model.dof(); ++i) {
    MassPart mp = combine(parts[static_cast<size_t>(i + 1)]);
    model.bodies[i].mass = mp.m;
    model.bodies[i].com = mp.c;
    model.bodies[i].inertia = mp.I;
  }
  for (const auto& p : parts[0]) model.base_fixed_mass += p.m;
}

/// Tool and flange frames; both must ride on the last body (the flange is checked here).
void attach_tool_frames(RobotModel& model, const std::map<std::string, LinkInfo>& info,
                        const std::string& flange_link, const YamlReader& y,
                        const std::string& urdf_file) {
  model.tool_offset = info.at(model.tool_link).T;
  if (flange_link.empty()) return;
  auto it = info.find(flange_link);
  if (it == info.end()) y.fail("flange_link", "'" + flange_link + "' is not a link of " + urdf_file);
  if (it->second.owner != model.dof() - 1)
    y.fail("flange_link", "'" + flange_link + "' must be rigidly attached to the last moving body '" +
                              model.bodies.back().link + "' (it is not)");
  model.flange_offset = it->second.T;
}

/// Joint limits: the limits YAML overrides the URDF's position, velocity and effort limits and
/// adds acceleration and jerk. Throws naming the file, the key and the joint.
void read_joint_limits(const YamlReader& y, const ChainWalk& walk, RobotModel& model,
                       const std::string& urdf_file, const std::string& limits_file) {
  const size_t un = static_cast<size_t>(model.dof());
  auto vec = [](const std::vector<double>& v) {
    return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
  };
  auto positive = [&](const std::vector<double>& v, const std::string& key) {
    for (size_t i = 0; i < v.size(); ++i)
      if (!(v[i] > 0) || !std::isfinite(v[i]))
        y.fail(key + "[" + std::to_string(i) + "]",
               "value " + fmt(v[i]) + " for joint '" + model.joint_names[i] +
                   "' must be a finite number > 0");
  };
  std::vector<double> qmin = y.get_doubles("position_min", walk.urdf_lower, un);
  std::vector<double> qmax = y.get_doubles("position_max", walk.urdf_upper, un);
  std::vector<double> vel = y.get_doubles("velocity", walk.urdf_vel, un);
  std::vector<double> acc = y.get_doubles("acceleration", un);
  std::vector<double> jerk = y.get_doubles("jerk", un);
  std::vector<double> torque = y.get_doubles("torque", walk.urdf_effort, un);
  for (size_t i = 0; i < un; ++i) {
    if (!std::isfinite(qmin[i]) || !std::isfinite(qmax[i]))
      throw Error(urdf_file + ": joint '" + model.joint_names[i] +
                  "' has no finite position limits (set <limit lower upper> in the URDF, or "
                  "position_min/position_max in " + limits_file + ")");
    if (!(qmin[i] < qmax[i]))
      throw Error(urdf_file + " / " + limits_file + ": joint '" + model.joint_names[i] +
                  "': lower position limit " + fmt(qmin[i]) + " must be below upper " +
                  fmt(qmax[i]));
  }
  for (size_t i = 0; i < un; ++i)
    if (!(vel[i] > 0) || !std::isfinite(vel[i]))
      throw Error(urdf_file + ": joint '" + model.joint_names[i] + "': velocity limit " +
                  fmt(vel[i]) + " must be > 0 (set <limit velocity> in the URDF or velocity: in " +
                  limits_file + ")");
  for (size_t i = 0; i < un; ++i)
    if (!(torque[i] > 0) || !std::isfinite(torque[i]))
      throw Error(limits_file + ": torque[" + std::to_string(i) + "]: limit " + fmt(torque[i]) +
                  " for joint '" + model.joint_names[i] +
                  "' must be > 0 (set torque: in the limits YAML or <limit effort> in " +
                  urdf_file + ")");
  positive(acc, "acceleration");
  positive(jerk, "jerk");
  model.limits.q_min = vec(qmin);
  model.limits.q_max = vec(qmax);
  model.limits.qd_max = vec(vel);
  model.limits.qdd_max = vec(acc);
  model.limits.qddd_max = vec(jerk);
  model.limits.tau_max = vec(torque);
}

/// The optional `cartesian` section and `gravity`.
void read_cartesian_and_gravity(const YamlReader& y, RobotModel& model) {
  if (y.has("cartesian")) {
    YamlReader c = y.child("cartesian");
    const double inf = std::numeric_limits<double>::max();
    model.cartesian.max_speed = c.get_double_in("max_speed", 0.0, 0.0, inf);
    model.cartesian.max_acceleration = c.get_double_in("max_acceleration", 0.0, 0.0, inf);
    model.cartesian.max_jerk = c.get_double_in("max_jerk", 0.0, 0.0, inf);
    c.finish();
  } else {
    y.ignore("cartesian");
  }
  std::vector<double> g = y.get_doubles("gravity", {0.0, 0.0, -9.81}, 3);
  model.gravity = Eigen::Vector3d(g[0], g[1], g[2]);
  if (!model.gravity.allFinite() || model.gravity.cwiseAbs().maxCoeff() > kMaxGravity)
    y.fail("gravity", "each component must be finite and within +-" + fmt(kMaxGravity) +
                          " m/s^2 (Earth: [0, 0, -9.81])");
}

/// The optional `mobile_base` section (planar base: two more DoFs after the arm joints).
void read_mobile_base(const YamlReader& y, RobotModel& model) {
  if (!y.has("mobile_base")) {
    y.ignore("mobile_base");
    return;
  }
  YamlReader b = y.child("mobile_base");
  auto pos2 = [&](const std::string& key) {
    std::vector<double> v = b.get_doubles(key, 2);
    for (size_t i = 0; i < 2; ++i)
      if (!(v[i] > 0)) b.fail(key + "[" + std::to_string(i) + "]", "value " + fmt(v[i]) + " must be > 0");
    return Eigen::Vector2d(v[0], v[1]);
  };
  model.base.present = true;
  model.base.arm_base_height = b.get_double("arm_base_height");
  if (!(model.base.arm_base_height > 0))
    b.fail("arm_base_height", "value " + fmt(model.base.arm_base_height) +
                                  " must be > 0 (arm base frame height above the floor, m)");
  model.base.max_velocity = pos2("max_velocity");
  model.base.max_acceleration = pos2("max_acceleration");
  model.base.max_jerk = pos2("max_jerk");
  model.base.footprint = pos2("footprint");
  model.base.chassis_height = b.get_double_in("chassis_height", 0.0, 0.0, 1e3);
  b.finish();
}

}  // namespace

RobotWorkspace::RobotWorkspace(const RobotModel& model) {
  const size_t nb = static_cast<size_t>(model.dof());
  body_pose.assign(nb, Eigen::Isometry3d::Identity());
  w.assign(nb, Eigen::Vector3d::Zero());
  wd = a = f = n = z = p = w;
  R.assign(nb, Eigen::Matrix3d::Identity());
}

RobotModel load_robot_model(const std::string& urdf_file, const std::string& limits_file_in,
                            const std::string& tool_link_in) {
  const urdf::ModelInterfaceSharedPtr urdf = read_urdf(urdf_file);
  const std::string limits_file = resolve_limits_file(urdf_file, limits_file_in);
  YamlReader y = YamlReader::load_file(limits_file);

  RobotModel model;
  model.name = urdf->getName();
  model.urdf_file = fs::absolute(urdf_file).lexically_normal().string();
  model.limits_file = y.file();
  model.base_link = urdf->getRoot()->name;

  const std::string yaml_tool = y.get_string("tool_link", "");
  model.tool_link = tool_link_in.empty() ? yaml_tool : tool_link_in;
  if (model.tool_link.empty())
    y.fail("tool_link", "missing: name the URDF link of the release (tool) frame");
  const std::string flange_link = y.get_string("flange_link", "");

  auto tool = urdf->getLink(model.tool_link);
  if (!tool)
    throw Error(urdf_file + ": tool link '" + model.tool_link +
                "' is not a link of this URDF (set tool_link in " + limits_file +
                " or --tool to an existing link)");

  // Joints on the path root -> tool. urdfdom takes a joint's first <parent>, so a joint with
  // two of them can close a cycle above the tool that never reaches the root: the walk is bounded
  // by the number of links and must end at the root (issue 24: a fuzzed URDF looped forever here).
  std::set<std::string> chain;
  std::size_t steps = 0;
  auto l = tool;
  for (; l && l->parent_joint; l = l->getParent()) {
    if (++steps > urdf->links_.size())
      throw Error(urdf_file + ": the joints above the tool link '" + model.tool_link + "' form a cycle (through link '" +
                  l->name + "', joint '" + l->parent_joint->name +
                  "'): every joint needs one <parent> and the links one tree from the root '" + model.base_link + "'");
    chain.insert(l->parent_joint->name);
  }
  if (!l || l->name != model.base_link)
    throw Error(urdf_file + ": the tool link '" + model.tool_link + "' is not connected to the root '" + model.base_link +
                "' (the chain above it ends at '" + (l ? l->name : std::string("?")) + "')");
  ChainWalk walk(urdf_file, *urdf, std::move(chain), model);
  walk.visit(urdf->getRoot(), LinkInfo{});

  const int n = model.dof();
  if (n == 0)
    throw Error(urdf_file + ": no revolute joint between the root '" + model.base_link +
                "' and the tool link '" + model.tool_link + "'");
  if (n > kMaxDofs)
    throw Error(urdf_file + ": " + std::to_string(n) + " revolute joints between the root '" +
                model.base_link + "' and the tool link '" + model.tool_link +
                "'; throwkit plans for at most " + std::to_string(kMaxDofs) +
                " DoFs (kMaxDofs in throwkit/dof.hpp; choose a tool link closer to the root)");

  merge_inertias(model, walk.parts);
  attach_tool_frames(model, walk.info, flange_link, y, urdf_file);
  read_joint_limits(y, walk, model, urdf_file, limits_file);
  read_cartesian_and_gravity(y, model);
  read_mobile_base(y, model);
  if (model.total_dof() > kMaxDofs)
    throw Error(urdf_file + " / " + limits_file + ": " + std::to_string(model.total_dof()) +
                " DoFs (" + std::to_string(n) + " arm joints + 2 mobile-base axes); throwkit plans for at most " +
                std::to_string(kMaxDofs) + " (kMaxDofs in throwkit/dof.hpp)");
  y.finish();
  return model;
}

namespace {
// R0 * Rot(axis, q). For an axis along +-x, +-y or +-z (every URDF joint of the shipped robots)
// the product is two column combinations and one copy; other axes go through AngleAxis.
inline Eigen::Matrix3d joint_rotation(const Eigen::Matrix3d& R0, const Eigen::Vector3d& axis, double q) {
  const int a = detail::coordinate_axis(axis);
  if (a < 0) return R0 * Eigen::AngleAxisd(q, axis).toRotationMatrix();
  const double sq = axis[a] > 0 ? q : -q;
  const double c = std::cos(sq), s = std::sin(sq);
  const int i = (a + 1) % 3, j = (a + 2) % 3;  // rotation in the (i, j) plane
  Eigen::Matrix3d R;
  R.col(i) = c * R0.col(i) + s * R0.col(j);
  R.col(j) = c * R0.col(j) - s * R0.col(i);
  R.col(a) = R0.col(a);
  return R;
}
}  // namespace

const Eigen::Isometry3d& forward_kinematics(const RobotModel& model, RobotWorkspace& ws,
                                            const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = model.dof();
  if (q.size() != n || static_cast<int>(ws.body_pose.size()) != n)
    throw Error("forward_kinematics: q has " + std::to_string(q.size()) + " entries, robot '" +
                model.name + "' has " + std::to_string(n) + " arm joints (workspace built for " +
                std::to_string(ws.body_pose.size()) + ")");
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    const Body& b = model.bodies[static_cast<size_t>(i)];
    p += R * b.parent_to_joint.translation();
    // R <- (R R0) Rot(axis, q), each factor by column combinations where R0 is the identity or a
    // rotation about a coordinate axis and the joint axis is one (the shipped robots: every
    // joint), else by full products.
    const Eigen::Matrix3d& R0 = b.parent_to_joint.linear();
    const int r0 = detail::coordinate_rotation(R0);
    const int a = detail::coordinate_axis(b.axis);
    if (a < 0) {
      R = R * joint_rotation(R0, b.axis, q[i]);
    } else {
      if (r0 >= 0 && r0 < 3) {
        const int u = (r0 + 1) % 3, v = (r0 + 2) % 3;
        const Eigen::Vector3d cu = R.col(u), cv = R.col(v);
        R.col(u) = R0(u, u) * cu + R0(v, u) * cv;
        R.col(v) = R0(u, v) * cu + R0(v, v) * cv;
      } else if (r0 < 0) {
        R = R * R0;
      }
      const double sq = b.axis[a] > 0 ? q[i] : -q[i];
      const double c = std::cos(sq), s = std::sin(sq);
      const int u = (a + 1) % 3, v = (a + 2) % 3;  // rotation in the (u, v) plane
      const Eigen::Vector3d cu = R.col(u), cv = R.col(v);
      R.col(u) = c * cu + s * cv;
      R.col(v) = c * cv - s * cu;
    }
    Eigen::Isometry3d& T = ws.body_pose[static_cast<size_t>(i)];
    T.linear() = R;
    T.translation() = p;
  }
  ws.tool.linear() = R * model.tool_offset.linear();
  ws.tool.translation() = p + R * model.tool_offset.translation();
  return ws.tool;
}

void jacobian(const RobotModel& model, RobotWorkspace& ws,
              const Eigen::Ref<const Eigen::VectorXd>& q,
              Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> J) {
  const int n = model.dof();
  if (J.cols() != n)
    throw Error("jacobian: J has " + std::to_string(J.cols()) + " columns, robot '" + model.name +
                "' has " + std::to_string(n) + " arm joints");
  forward_kinematics(model, ws, q);
  const Eigen::Vector3d pt = ws.tool.translation();
  for (int i = 0; i < n; ++i) {
    const auto& P = ws.body_pose[static_cast<size_t>(i)];
    const Eigen::Vector3d zi = P.linear() * model.bodies[static_cast<size_t>(i)].axis;
    J.col(i).head<3>() = zi.cross(pt - P.translation());
    J.col(i).tail<3>() = zi;
  }
}

void inverse_dynamics(const RobotModel& model, RobotWorkspace& ws,
                      const Eigen::Ref<const Eigen::VectorXd>& q,
                      const Eigen::Ref<const Eigen::VectorXd>& qd,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                      double payload_mass) {
  const int n = model.dof();
  if (q.size() != n || qd.size() != n || qdd.size() != n || tau.size() != n ||
      static_cast<int>(ws.R.size()) != n)
    throw Error("inverse_dynamics: q, qd, qdd, tau must each have " + std::to_string(n) +
                " entries (robot '" + model.name + "'); got " + std::to_string(q.size()) + ", " +
                std::to_string(qd.size()) + ", " + std::to_string(qdd.size()) + ", " +
                std::to_string(tau.size()));
  if (!(payload_mass >= 0) || !std::isfinite(payload_mass))
    throw Error("inverse_dynamics: payload_mass must be finite and >= 0");

  // Outward pass: velocities and accelerations in body frames. The base accelerates at -g, so
  // gravity enters through the accelerations (standard RNEA trick).
  Eigen::Vector3d w_p = Eigen::Vector3d::Zero(), wd_p = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_p = -model.gravity;
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    const Body& b = model.bodies[k];
    ws.R[k] = joint_rotation(b.parent_to_joint.linear(), b.axis, q[i]);
    ws.p[k] = b.parent_to_joint.translation();
    ws.z[k] = b.axis;
    const Eigen::Matrix3d& R = ws.R[k];  // parent <- body
    const Eigen::Vector3d wp_b = R.transpose() * w_p;
    ws.w[k] = wp_b + qd[i] * b.axis;
    ws.wd[k] = R.transpose() * wd_p + wp_b.cross(qd[i] * b.axis) + qdd[i] * b.axis;
    ws.a[k] = R.transpose() * (a_p + wd_p.cross(ws.p[k]) + w_p.cross(w_p.cross(ws.p[k])));
    w_p = ws.w[k];
    wd_p = ws.wd[k];
    a_p = ws.a[k];
  }
  // Inward pass: forces and moments about each body origin, in body frames.
  Eigen::Vector3d f_c = Eigen::Vector3d::Zero(), n_c = Eigen::Vector3d::Zero();
  for (int i = n - 1; i >= 0; --i) {
    const size_t k = static_cast<size_t>(i);
    const Body& b = model.bodies[k];
    const Eigen::Vector3d& w = ws.w[k];
    const Eigen::Vector3d& wd = ws.wd[k];
    const Eigen::Vector3d ac = ws.a[k] + wd.cross(b.com) + w.cross(w.cross(b.com));
    Eigen::Vector3d F = b.mass * ac;
    Eigen::Vector3d N = b.inertia * wd + w.cross(b.inertia * w) + b.com.cross(F);
    if (i == n - 1 && payload_mass > 0) {
      const Eigen::Vector3d r = model.tool_offset.translation();
      const Eigen::Vector3d Fp = payload_mass * (ws.a[k] + wd.cross(r) + w.cross(w.cross(r)));
      F += Fp;
      N += r.cross(Fp);
    }
    if (i < n - 1) {
      const Eigen::Matrix3d& Rc = ws.R[k + 1];
      const Eigen::Vector3d fc = Rc * f_c;
      F += fc;
      N += Rc * n_c + ws.p[k + 1].cross(fc);
    }
    ws.f[k] = F;
    ws.n[k] = N;
    tau[i] = N.dot(b.axis);
    f_c = F;
    n_c = N;
  }
}

void check_joint_positions(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const std::string& what) {
  const int n = model.dof();
  if (q.size() != n && q.size() != model.total_dof())
    throw Error(what + ": joint vector has " + std::to_string(q.size()) + " entries; robot '" +
                model.name + "' expects " + std::to_string(n) +
                (model.base.present ? " (or " + std::to_string(model.total_dof()) + " with base x, y)"
                                    : std::string()));
  for (Eigen::Index i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw Error(what + ": q[" + std::to_string(i) + "] = " + fmt(q[i]) + " is not finite");
  for (int i = 0; i < n; ++i)
    if (q[i] < model.limits.q_min[i] || q[i] > model.limits.q_max[i])
      throw Error(what + ": joint " + std::to_string(i + 1) + " ('" +
                  model.joint_names[static_cast<size_t>(i)] + "') = " + fmt(q[i]) +
                  " rad is outside its limits [" + fmt(model.limits.q_min[i]) + ", " +
                  fmt(model.limits.q_max[i]) + "] (" + model.limits_file + ")");
}

}  // namespace throwkit
