#pragma once
// Internal to core/src: joint axes along a coordinate axis, which FK/RNEA (robot_model.cpp) and
// the interval RNEA (torque_enclosure.cpp) rotate about by combining columns.
#include <Eigen/Core>
#include <cmath>

namespace throwkit::detail {

/// 0, 1 or 2 when `axis` is +-x, +-y or +-z exactly (a unit URDF axis), else -1.
inline int coordinate_axis(const Eigen::Vector3d& axis) {
  int a = -1;
  if (axis.x() == 0 && axis.y() == 0) a = 2;
  else if (axis.y() == 0 && axis.z() == 0) a = 0;
  else if (axis.z() == 0 && axis.x() == 0) a = 1;
  return a >= 0 && std::abs(axis[a]) == 1.0 ? a : -1;
}

}  // namespace throwkit::detail
