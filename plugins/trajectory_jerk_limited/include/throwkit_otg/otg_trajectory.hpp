#pragma once
// Bridge between the allocation-free OTG (otg.hpp) and throwkit::Trajectory: the jerk-limited
// generation with braking tail and position-limit check, callable without the plugin registry
// (the MPC generator warm-starts from it).
//
// Thread-safety: every function here is safe to call concurrently (no shared state; the OTG's
// buffers live on the caller's stack for the duration of one call).
#include <string>

#include "throwkit_otg/otg.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit::otg {

struct GenerateOptions {
  double velocity_scale = 1, acceleration_scale = 1, jerk_scale = 1;  ///< in (0, 1]
  bool braking = true;  ///< allow the braking tail (the request can still turn it off)
};

/// Time-synchronised jerk-limited trajectory from request.start to request.target. The braking
/// tail brings every DoF to rest with its own time-optimal braking profile (not synchronised:
/// each DoF stops as fast as it can and then holds still until the slowest has stopped). The whole
/// trajectory is checked against the (scaled) kinematic limits, positions included. Result: ok;
/// or no_profile (a start or target state outside the scaled limits: DoF, velocity or
/// acceleration; no synchronised profile: DoF, velocity or none); or position_limits (DoF,
/// position; the trajectory is kept and the reason gives the time, before the target or in the
/// braking tail; any other violation of the check is no_profile with its quantity). The request
/// is not checked (TrajectoryGenerator::generate does that); more than kMaxDofs DoFs throws
/// throwkit::Error.
TrajectoryResult generate_jerk_limited(const TrajectoryRequest& request,
                                       const KinematicLimits& limits, const GenerateOptions& opt = {});

/// Checks an Otg::calculate output (ok() true) with the project's verifier (verify_kinematics):
/// every DoF's profile lasts o.duration and ends at its target (1e-8 relative); the synchronised
/// trajectory is continuous, within the acceleration and jerk limits, and within the velocity
/// limit -- for a recovered DoF (o.recovery[i] > 0) from the end of its recovery on (that part is
/// verified as a trajectory of its own), and during the recovery within the unavoidable peak
/// max(V, |v0|, |v0 + a0|a0|/(2J)|). Returns "" if everything holds, else what failed.
/// Allocates (for tests and benchmarks, not the control loop).
std::string verify_output(const Otg::Output& o, const State* start, const State* target,
                          const Limits* limits);

/// Appends the segments of profile p to DoF i of `traj`, the first starting at time t0 (s).
void append_profile(TrajectoryBuilder& traj, int i, const Profile& p, double t0);

}  // namespace throwkit::otg
