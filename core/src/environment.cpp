// The mounting surface's geometry: distance of a point, and whether a target box stands in it.
#include "throwkit/environment.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>

namespace throwkit {

namespace {
std::string num(double v) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << v;
  return os.str();
}

std::string vec(const Eigen::Vector3d& v) {
  std::string s(1, '[');
  s += num(v.x());
  s += ", " + num(v.y());
  s += ", " + num(v.z());
  s += ']';
  return s;
}

// Depth (m) by which two convex polygons (corners in order) overlap along the least-overlap axis of
// the separating axis test over both polygons' edge normals: <= 0 when they are apart.
double polygon_overlap(const std::array<Eigen::Vector2d, 4>& a, const std::array<Eigen::Vector2d, 4>& b) {
  double least = INFINITY;
  for (const auto* poly : {&a, &b})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2d e = (*poly)[(i + 1) % 4] - (*poly)[i];
      const Eigen::Vector2d n = Eigen::Vector2d(-e.y(), e.x()).normalized();
      double amin = INFINITY, amax = -INFINITY, bmin = INFINITY, bmax = -INFINITY;
      for (const auto& c : a) amin = std::min(amin, n.dot(c)), amax = std::max(amax, n.dot(c));
      for (const auto& c : b) bmin = std::min(bmin, n.dot(c)), bmax = std::max(bmax, n.dot(c));
      least = std::min(least, std::min(amax, bmax) - std::max(amin, bmin));
    }
  return least;
}

std::array<Eigen::Vector2d, 4> rectangle(const Eigen::Vector2d& c, const Eigen::Vector2d& half, double yaw) {
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-std::sin(yaw), std::cos(yaw));
  return {c + half.x() * u + half.y() * v, c - half.x() * u + half.y() * v, c - half.x() * u - half.y() * v,
          c + half.x() * u - half.y() * v};
}
}  // namespace

double surface_distance(const MountingSurface& s, const Eigen::Vector3d& p) {
  if (s.type == MountingSurface::Type::Plane) return p.z() - s.height;
  const Eigen::Vector3d d = (p - s.box_center).cwiseAbs() - 0.5 * s.box_size;
  return d.cwiseMax(0.0).norm() + std::min(d.maxCoeff(), 0.0);
}

std::string describe(const MountingSurface& s) {
  if (s.type == MountingSurface::Type::Plane) return "the mounting surface (plane z = " + num(s.height) + " m)";
  return "the mounting surface (box centre " + vec(s.box_center) + " m, size " + vec(s.box_size) + " m)";
}

std::string target_box_conflict(const MountingSurface& s, const TargetBox& box, double depth) {
  const double bottom = box.center.z() - depth, top = box.center.z();
  const std::string where = "the target box (opening centre " + vec(box.center) + " m, " + num(box.size.x()) + " x " +
                            num(box.size.y()) + " m, " + num(depth) + " m deep, yaw " + num(box.yaw) + " rad)";
  if (s.type == MountingSurface::Type::Plane) {
    if (bottom >= s.height - kSurfaceContactTolerance) return {};
    return where + " reaches " + num(s.height - bottom) + " m below the top of " + describe(s) +
           ": place the box on or above the surface (opening at least " + num(s.height + depth) + " m)";
  }
  const double z_overlap = std::min(top, s.box_center.z() + 0.5 * s.box_size.z()) -
                           std::max(bottom, s.box_center.z() - 0.5 * s.box_size.z());
  const double xy_overlap = polygon_overlap(rectangle(box.center.head<2>(), 0.5 * box.size, box.yaw),
                                            rectangle(s.box_center.head<2>(), 0.5 * s.box_size.head<2>(), 0.0));
  if (z_overlap <= kSurfaceContactTolerance || xy_overlap <= kSurfaceContactTolerance) return {};
  return where + " intersects " + describe(s) + " (by " + num(std::min(z_overlap, xy_overlap)) +
         " m): move the target off the surface or onto its top";
}

}  // namespace throwkit
