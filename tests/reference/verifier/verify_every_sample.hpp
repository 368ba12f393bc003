#pragma once
// Reference for throwkit::verify (tests only): every sample evaluated.
#include <optional>

#include "throwkit/robot_model.hpp"
#include "throwkit/verifier.hpp"

namespace throwkit::reference {

/// The earliest violation of `traj` against `model`'s limits, like throwkit::verify with
/// opt.earliest = true: the kinematic limits by verify_kinematics, then the joint torques (RNEA)
/// and the tool's Cartesian speed (Jacobian) at every sample, the grid k opt.dt (k dt < the end)
/// plus the end plus every segment boundary, in time order; at one sample the torque first.
/// opt.earliest is ignored. Throws throwkit::Error like verify on bad sizes or dt.
std::optional<Violation> verify_every_sample(const Trajectory& traj, const RobotModel& model,
                                             const VerifyOptions& opt = {});

}  // namespace throwkit::reference
