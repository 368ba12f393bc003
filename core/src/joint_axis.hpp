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

/// How a fixed joint-origin rotation R is built: 3 for the identity, 0, 1 or 2 for a rotation
/// about that coordinate axis (its row and column are exactly the unit vector, as URDF rpy
/// angles of 0 and +-pi/2 about one axis give), else -1.
inline int coordinate_rotation(const Eigen::Matrix3d& R) {
  if (R.isIdentity(0.0)) return 3;
  for (int a = 0; a < 3; ++a) {
    bool ok = R(a, a) == 1.0;
    for (int k = 0; k < 3 && ok; ++k)
      if (k != a) ok = R(a, k) == 0.0 && R(k, a) == 0.0;
    if (ok) return a;
  }
  return -1;
}

}  // namespace throwkit::detail
