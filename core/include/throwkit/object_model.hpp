#pragma once
// ObjectModel: a thrown object, from objects/*.yaml.
#include <Eigen/Geometry>
#include <string>

namespace throwkit {

struct ObjectModel {
  std::string name, file;
  enum class Shape { Sphere, Box } shape = Shape::Sphere;
  double mass = 0;                                   ///< kg
  Eigen::Vector3d size = Eigen::Vector3d::Zero();    ///< box extents, or (d, d, d) for a sphere (m)
  double drag_coefficient = 0;                       ///< C_d (dimensionless)
  double reference_area = 0;                         ///< A (m^2) the C_d refers to
  Eigen::Isometry3d grasp = Eigen::Isometry3d::Identity();  ///< object centre in the tool frame
  double release_delay_nominal = 0.09;  ///< finger opening delay (s)
  double release_delay_min = 0.04, release_delay_max = 0.14;  ///< delay window (s)

  /// Half of the largest horizontal extent: how far the object reaches past its centre (m).
  double half_size() const { return 0.5 * size.head<2>().maxCoeff(); }
  /// Radius (m) of the sphere around the centre that holds the object in any orientation.
  double bounding_radius() const { return shape == Shape::Sphere ? 0.5 * size.x() : 0.5 * size.norm(); }
};

/// Loads and validates an object YAML; throws throwkit::Error naming the file and key.
ObjectModel load_object_model(const std::string& file);

}  // namespace throwkit
