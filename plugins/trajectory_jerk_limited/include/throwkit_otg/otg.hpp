#pragma once
// Time-optimal, jerk-limited online trajectory generation (OTG) for N independent DoFs with
// arbitrary start and target states (p, v, a), after the approach of Berscheid & Kroeger,
// "Jerk-limited Real-time Trajectory Generation with Arbitrary Target States", RSS 2021. Written
// here from the method's description (no code taken from Ruckig).
//
// Per DoF (otg::min_time, "step 1"):
//   * Profiles are sequences of constant-jerk segments. By Pontryagin's principle the jerk of a
//     time-optimal profile follows the sign of a quadratic switching function, with plateaus only
//     on a limit: the candidates are the "UDDU" families (jerk +J,0,-J,[0],-J,0,+J and the mirror
//     image), split by which limits are reached: none, first acceleration plateau, second
//     plateau, both, velocity (cruise at +-V, closed form).
//   * In each family the velocity equation eliminates one unknown and leaves one free parameter
//     x; the end position is then a (Laurent) polynomial in x of degree <= 6 (none: x = a1 - a5,
//     a1 = (x - K/x)/2, a5 = -(x + K/x)/2; acc0: x = a5, quartic; acc1: x = a1, quartic;
//     acc0_acc1: x = t2, quadratic). Its coefficients are recovered exactly (up to rounding) from
//     d + 1 evaluations of the true residual at Chebyshev nodes of the family's domain -- which
//     is cut beforehand by the acceleration, plateau and velocity-peak bounds, keeping the fit
//     well conditioned and skipping impossible families -- and its real roots isolated by the
//     recursive derivative method (roots of p' split the domain into monotone pieces; safeguarded
//     Newton on each), then polished by Newton steps on the true residual: no sampling grid, no
//     missed sign changes between grid points. Every root that gives a valid profile (non-negative
//     durations, |v| <= V, |a| <= A, end state within 1e-9, the position relative to
//     1 + |start| + |target|) is kept: the smallest duration is the
//     minimum time, the others delimit the blocked intervals.
// Fixed duration (otg::fixed_time, "step 2"):
//   * the same families solved for the duration instead of the position are closed form (none:
//     unique; acc0/acc1: one quadratic; acc0_acc1: linear; vel: cruise = T - phases). Among them
//     are the profiles of maximum (positive direction) and minimum (mirror) end position for that
//     duration (Pontryagin again, with the end position as objective). The set of trajectories of
//     duration T from the start to the target (v, a) within the box limits is convex and the end
//     position is linear in the jerk, so the target is reachable in exactly T iff it lies between
//     those extremes, and a convex combination of the two candidates bracketing it reaches it
//     exactly, within every limit (the profile then has up to 13 segments).
// Starts outside the limits' invariant set (the velocity is beyond V, or the acceleration will
// carry it past V whatever the jerk does): recover() gives the time-optimal entry into the set,
// and the DoF's profile is that recovery followed by its time-optimal (or synchronised) profile
// from the entry state; status StartOutsideLimitsRecovered (see recover()).
// Synchronisation (Otg::calculate): T = max of the DoFs' minimum times; while some DoF k cannot
// realise T (T inside one of its blocked intervals), T moves to the upper end of that interval
// (k's next extremal duration). A safety net bisects on the step-2 feasibility test if an
// extremal duration was missed (counted in Output::searches; expected 0).
//
// Everything here is allocation-free: profiles are fixed-size arrays, DoF counts are bounded by
// throwkit::kMaxDofs (throwkit/dof.hpp). The array entries past a profile's `n` (or a result's
// `n_extremal`, an output's `dofs`) are unspecified and never read: constructing an Otg, a
// MinTimeResult or a Profile does not clear them, so a stack-local Otg costs no memset.
//
// Thread-safety: the free functions are pure (safe to call concurrently); an Otg instance holds
// its output, so concurrent calculate() calls need one instance per thread.
#include <array>
#include <cstddef>

#include "throwkit/dof.hpp"

namespace throwkit::otg {

inline constexpr int kMaxSegments = 16;  ///< constant-jerk segments per profile
inline constexpr int kMaxExtremal = 16;  ///< extremal (minimum-time family) profiles kept per DoF

/// Position, velocity, acceleration of one DoF (its unit, /s, /s^2).
struct State {
  double p = 0, v = 0, a = 0;
};

/// Symmetric velocity, acceleration and jerk maxima of one DoF (> 0; unit/s, /s^2, /s^3).
struct Limits {
  double v = 0, a = 0, j = 0;
};

/// One DoF: constant-jerk segments from a start state.
struct Profile {
  State start;
  int n = 0;
  std::array<double, kMaxSegments> jerk, dt;  ///< first n entries used (jerk, duration in s)
  double duration() const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += dt[i];
    return s;
  }
  void clear(const State& s) {
    start = s;
    n = 0;
  }
  void push(double j, double t) {
    if (t <= 0) return;
    jerk[n] = j;
    dt[n] = t;
    ++n;
  }
  /// State at the end of the profile.
  State end() const;
  /// State at time t (s): the start state for t <= 0, the end state for t >= duration().
  State at(double t) const;
  /// Negates every jerk and the start state (mirror image).
  void mirror();
};

/// Advances a state by a constant-jerk piece.
inline State step(const State& s, double j, double t) {
  return {s.p + t * (s.v + t * (0.5 * s.a + t * j / 6.0)), s.v + t * (s.a + 0.5 * j * t),
          s.a + j * t};
}

/// Result of the per-DoF minimum-time search.
struct MinTimeResult {
  bool ok = false;
  Profile best;  ///< the time-optimal profile
  int n_extremal = 0;
  std::array<double, kMaxExtremal> durations;  ///< sorted durations of all valid extremal profiles
  std::array<Profile, kMaxExtremal> profiles;  ///< the matching profiles (first n_extremal used)
  bool searched = false;  ///< no root found; the minimum time came from the bisection safety net
  double t_min() const { return best.duration(); }
};

/// Velocity-optimal phase from (v, a) to (v1, a1) with limits A, J (no velocity limit): appends
/// up to 3 segments to `out`. Returns false if |a| or |a1| exceed A.
bool velocity_phase(double v, double a, double v1, double a1, double A, double J, Profile& out);

/// Minimum-time profile from `s` to `g`. Returns ok = false if no valid profile exists (e.g. the
/// start state cannot avoid exceeding the velocity limit).
bool min_time(const State& s, const State& g, const Limits& lim, MinTimeResult& out);

/// A profile of exactly duration T from `s` to `g` (T >= minimum time). `mt` is min_time's result
/// for the same DoF. Returns false if T is blocked (or not found).
bool fixed_time(const State& s, const State& g, const Limits& lim, double T, const MinTimeResult& mt,
                Profile& out);

/// Time-optimal braking to rest (v = 0, a = 0) from s; position free.
void brake(const State& s, const Limits& lim, Profile& out);

/// Whether s lies in the limits' invariant ("reachable") set: |v| <= V, |a| <= A, and braking the
/// acceleration to zero at maximum jerk keeps |v| <= V (v + a|a|/(2J) in [-V, V]); relative
/// tolerance tol on each bound. Outside it the velocity limit is (or will be) broken whatever the
/// jerk does.
bool within_limits(const State& s, const Limits& lim, double tol = 1e-12);

/// Outcome of recover().
enum class Recovery {
  NotNeeded,    ///< s already within_limits: `out` is empty
  Recovered,    ///< `out` is the time-optimal entry into the invariant set
  Unsupported,  ///< |a| > A (not accepted), or a start outside the cases below
};

/// Time-optimal recovery of a start outside the invariant set (|a| <= A; |v| may exceed V):
/// the earliest entry into the set, written as up to 3 constant-jerk segments. For a start that
/// will overshoot +V (mirror image for -V): jerk -J against the acceleration (holding a = -A if
/// it is reached) until v comes back to V -- no trajectory has a smaller velocity at any time
/// (a(t) >= max(a0 - J t, -A)), so no trajectory enters the set earlier, and the entry state
/// (V, a_r) is unique. If that entry acceleration is too negative to brake before -V
/// (a_r^2 > 4 J V; only when A^2 > 4 J V), the set is entered at its corner (V, -2 sqrt(J V)):
/// -J, [hold -A], +J, the velocity-minimal profile with a(t) >= -2 sqrt(J V) at the end (the
/// same argument with that end constraint). Limits hold from the end of `out` on.
/// Unsupported: |a| > A, and starts beyond V whose acceleration is so strongly against it that
/// +J at once still passes the corner (a < alo and a^2 > alo^2 + 2 J (v - V) with
/// alo = -min(A, 2 sqrt(J V)), upper case): they break both velocity limits in turn. See
/// docs/otg_recovery.md.
Recovery recover(const State& s, const Limits& lim, Profile& out);

/// N-DoF synchronised generator; holds every buffer (about 85 kB; cheap to construct, also on
/// the stack). One instance per thread: calculate() writes the instance's output.
class Otg {
 public:
  // (Status values and their reasons: see to_string(Otg::Status) below.)
  enum class Status {
    Ok,
    StartOutsideLimitsRecovered,  ///< success: some start state was outside the limits'
                                  ///< invariant set (within_limits false); those DoFs
                                  ///< (Output::recovery[i] > 0) begin with their time-optimal
                                  ///< recovery (recover()), the velocity limit holds from its end
    NoProfile,         ///< DoF failing_dof has no profile: its target state is outside the
                       ///< invariant set (cannot be reached within the limits), or its start
                       ///< has |a| > A (recover() Unsupported)
    Unsynchronisable,  ///< no common duration found that DoF failing_dof can realise
  };
  struct Output {
    Status status = Status::Ok;
    int failing_dof = -1;  ///< 0-based, -1 when Ok
    double duration = 0;
    int dofs = 0;
    std::array<Profile, kMaxDofs> profiles;  ///< first `dofs` entries used
    std::array<double, kMaxDofs> t_min;      ///< each DoF's own minimum time
    int searches = 0;  ///< safety-net bisections used (missed extremal durations; expected 0)
    std::array<double, kMaxDofs> recovery;  ///< duration of each DoF's recovery prefix (0: none)
    std::array<int, kMaxDofs> recovery_segments;  ///< its segment count (first entries of profiles[i])
    int recovered = 0;  ///< number of DoFs that needed a recovery
    bool ok() const { return status == Status::Ok || status == Status::StartOutsideLimitsRecovered; }
  };

  /// start/target/limits arrays of `dofs` entries (dofs <= kMaxDofs).
  const Output& calculate(int dofs, const State* start, const State* target, const Limits* limits);
  const Output& output() const { return out_; }
  const MinTimeResult& min_time_result(int dof) const { return mt_[dof]; }

 private:
  Output out_;
  std::array<MinTimeResult, kMaxDofs> mt_;
  std::array<Profile, kMaxDofs> rec_;  ///< recovery prefixes
  std::array<State, kMaxDofs> rs_;     ///< each DoF's state after its recovery (or its start)
};

/// Stable name of a status ("ok", "start_outside_limits_recovered", "no_profile",
/// "unsynchronisable").
const char* to_string(Otg::Status s);

}  // namespace throwkit::otg
