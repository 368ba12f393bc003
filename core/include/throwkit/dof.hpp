#pragma once
// The one bound on the number of degrees of freedom (arm joints plus mobile-base axes) that every
// fixed-capacity buffer in throwkit is sized by. load_robot_model refuses a robot with more.

namespace throwkit {

/// Largest total DoF count (arm + base) throwkit plans for. Fixed-size scratch arrays (OTG
/// profiles, verifier and torque-enclosure buffers, zonotope generators, release-state samples)
/// use it, so the hot loops never allocate.
inline constexpr int kMaxDofs = 16;

}  // namespace throwkit
