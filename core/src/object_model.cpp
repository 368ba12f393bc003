// ObjectModel: strict loading of objects/*.yaml.
//
//   name: ball                    # optional, defaults to the file stem
//   shape: sphere | box
//   mass: 0.100                   # kg, > 0
//   size: 0.060                   # sphere: diameter (m); box: [x, y, z] extents (m)
//   drag_coefficient: 0.47        # C_d >= 0
//   reference_area: 2.83e-3       # m^2 > 0, the area C_d refers to
//   grasp: {xyz: [0, 0, 0], rpy: [0, 0, 0]}   # object centre in the tool frame (m, rad; URDF rpy)
//   release_delay: {nominal: 0.09, min: 0.04, max: 0.14}   # s, 0 <= min <= nominal <= max
#include "throwkit/object_model.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>

#include "throwkit/error.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {

namespace {
// Bounds of a throwable object: beyond them the numbers are typos (or attacks) that would make
// the flight integration or the planner's work unbounded.
constexpr double kMinMass = 1e-6, kMaxMass = 1000;  // kg
constexpr double kMaxSize = 5;                      // m, any extent
constexpr double kMaxReleaseDelay = 2;              // s: a gripper slower than this cannot time a throw

std::string num(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}
}  // namespace

ObjectModel load_object_model(const std::string& file) {
  YamlReader y = YamlReader::load_file(file);
  ObjectModel o;
  o.file = y.file();
  o.name = y.get_string("name", std::filesystem::path(file).stem().string());

  const std::string shape = y.get_string("shape");
  if (shape == "sphere")
    o.shape = ObjectModel::Shape::Sphere;
  else if (shape == "box")
    o.shape = ObjectModel::Shape::Box;
  else
    y.fail("shape", "'" + shape + "' is not a shape; expected sphere or box");

  o.mass = y.get_double("mass");
  if (!(o.mass > 0)) y.fail("mass", "value " + num(o.mass) + " must be > 0 (kg)");
  if (o.mass < kMinMass || o.mass > kMaxMass)
    y.fail("mass", "value " + num(o.mass) + " kg is outside [" + num(kMinMass) + ", " + num(kMaxMass) + " kg]");

  if (!y.has("size")) y.fail("size", "missing: a sphere needs its diameter, a box [x, y, z] (m)");
  if (o.shape == ObjectModel::Shape::Sphere) {
    if (!y.node()["size"].IsScalar())
      y.fail("size", "a sphere's size is its diameter, one number (m)");
    const double d = y.get_double("size");
    if (!(d > 0)) y.fail("size", "diameter " + num(d) + " must be > 0 (m)");
    if (d > kMaxSize) y.fail("size", "diameter " + num(d) + " m is more than the " + num(kMaxSize) + " m an object may have");
    o.size = Eigen::Vector3d::Constant(d);
  } else {
    std::vector<double> s = y.get_doubles("size", 3);
    for (size_t i = 0; i < 3; ++i)
      if (!(s[i] > 0))
        y.fail("size[" + std::to_string(i) + "]", "extent " + num(s[i]) + " must be > 0 (m)");
      else if (s[i] > kMaxSize)
        y.fail("size[" + std::to_string(i) + "]",
               "extent " + num(s[i]) + " m is more than the " + num(kMaxSize) + " m an object may have");
    o.size = Eigen::Vector3d(s[0], s[1], s[2]);
  }

  o.drag_coefficient = y.get_double("drag_coefficient");
  if (!(o.drag_coefficient >= 0) || o.drag_coefficient > 10)
    y.fail("drag_coefficient", "value " + num(o.drag_coefficient) + " must be in [0, 10]");
  o.reference_area = y.get_double("reference_area");
  if (!(o.reference_area > 0) || o.reference_area > kMaxSize * kMaxSize)
    y.fail("reference_area", "value " + num(o.reference_area) + " must be in (0, " + num(kMaxSize * kMaxSize) + "] (m^2)");

  {
    YamlReader g = y.child("grasp");
    std::vector<double> xyz = g.get_doubles("xyz", {0.0, 0.0, 0.0}, 3);
    std::vector<double> rpy = g.get_doubles("rpy", {0.0, 0.0, 0.0}, 3);
    g.finish();
    o.grasp = Eigen::Isometry3d::Identity();
    o.grasp.translation() = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    o.grasp.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
                        Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                        Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                           .toRotationMatrix();
  }

  {
    YamlReader d = y.child("release_delay");
    o.release_delay_min = d.get_double_in("min", o.release_delay_min, 0.0, kMaxReleaseDelay);
    o.release_delay_max = d.get_double_in("max", o.release_delay_max, 0.0, kMaxReleaseDelay);
    o.release_delay_nominal = d.get_double_in("nominal", o.release_delay_nominal, 0.0, kMaxReleaseDelay);
    d.finish();
    if (!(o.release_delay_min <= o.release_delay_nominal &&
          o.release_delay_nominal <= o.release_delay_max))
      y.fail("release_delay", "window must satisfy min <= nominal <= max (s); got min " +
                                  num(o.release_delay_min) + ", nominal " +
                                  num(o.release_delay_nominal) + ", max " +
                                  num(o.release_delay_max));
  }
  y.finish();
  return o;
}

}  // namespace throwkit
