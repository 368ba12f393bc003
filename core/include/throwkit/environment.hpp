#pragma once
// The world around the robot, from the config: air, mounting surface, default target box.
#include <Eigen/Core>
#include <memory>
#include <string>

#include "throwkit/types.hpp"

namespace throwkit {

/// The surface the arm is mounted on (a table or the mobile base's top plate), in the arm base
/// frame. For a mobile robot it is attached to the base and moves with it.
struct MountingSurface {
  enum class Type { Plane, Box } type = Type::Plane;
  double height = 0.0;  ///< top of the surface in the arm base frame (m); usually 0 or below
  Eigen::Vector3d box_center = Eigen::Vector3d::Zero();  ///< Box: centre of the box (m)
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();    ///< Box: full extents (m)
  double clearance = 0.02;  ///< minimum distance links/object must keep from it (m)
};

struct Environment {
  double gravity = 9.81;        ///< m/s^2, acting along -z
  double air_density = 1.204;   ///< kg/m^3, air at 20 C, 1 atm (fact sheet section 6)
  MountingSurface mounting;
  TargetBox box;                ///< size/yaw of the target box; centre = default target
  double box_depth = 0.15;      ///< wall height of the box (m)
};

/// Signed distance (m) from point p (arm base frame) to the mounting surface's solid: > 0 outside
/// it, < 0 inside. A plane is the half-space below z = height; a box is axis-aligned.
double surface_distance(const MountingSurface& surface, const Eigen::Vector3d& p);

/// "the mounting surface (plane z = 0.000 m)" or "the mounting surface (box centre [..] m, size
/// [..] m)", for messages.
std::string describe(const MountingSurface& surface);

/// Why a target box (opening `box`, walls `depth` m tall below the opening) cannot stand where it
/// is: it intersects the mounting surface by more than kSurfaceContactTolerance along every axis
/// (a box standing on the surface or against its side is fine). Empty when it does not.
std::string target_box_conflict(const MountingSurface& surface, const TargetBox& box, double depth);

/// Overlap (m) up to which a target box touching the mounting surface counts as standing on or
/// beside it rather than in it.
inline constexpr double kSurfaceContactTolerance = 1e-3;

}  // namespace throwkit
