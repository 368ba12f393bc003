#pragma once
// The stages of the match (matcher.hpp), shared by the shipped searches (src/matcher.cpp) and the
// reference searches they are tested against (tests/reference/matcher): the joint 1 aim, the BRT
// speed test and its lower bound, the exact close of an accepted entry, the close of accepted
// entries in margin order, and the no-candidate reason. A search decides which entries to look at
// and in which order; these stages decide what an entry gives, so two searches visiting the same
// entries in the same order return the same bits.
//
// Every function is pure (reads its arguments, writes only its output arguments): safe to call
// from several threads with distinct outputs.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "throwkit/brt.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/types.hpp"
#include "throwkit_hedgehog/hedgehog.hpp"
#include "throwkit_hedgehog/matcher.hpp"

namespace throwkit {
class FlightModel;
}

namespace throwkit::hedgehog::stages {

/// An entry a search accepted, waiting for its close.
struct Pending {
  double margin;  ///< m/s, the entry's speed minus the required (BRT) speed
  int cell;       ///< hedgehog cell
  int entry;      ///< index in the cell's Pareto set
  double alpha;   ///< rad, world rotation applied by joint 1
  double d;       ///< m, horizontal distance E->B
  double guess;   ///< m/s, BRT speed (0 without a BRT)
  Eigen::Vector2d base_shift{0, 0};  ///< m, mobile: base translation in the query base frame
};

/// Rejection counts of one query (for no_candidate_reason).
struct Tallies {
  int geom = 0;    ///< out of geometric reach
  int speed = 0;   ///< too slow for the BRT speed plus the margin
  int limit = 0;   ///< joint 1 cannot aim at the box
  int palm = 0;    ///< velocity into the palm (gripper rule)
  int j7 = 0;      ///< the last joint's turn leaves its limits (gripper rule)
  int refine = 0;  ///< the exact flight solve or q_dot failed
};

/// a wrapped into [-pi, pi).
inline double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

/// The full turn (0, +2 pi or -2 pi, tried in that order) that brings joint 1 at q1 within its
/// limits; NaN when none does.
inline double joint1_turn(const RobotModel& model, double q1) {
  for (double k2 : {0.0, 2 * M_PI, -2 * M_PI})
    if (q1 + k2 >= model.limits.q_min[0] && q1 + k2 <= model.limits.q_max[0]) return k2;
  return std::numeric_limits<double>::quiet_NaN();
}
inline bool joint1_reachable(const RobotModel& model, double q1) { return !std::isnan(joint1_turn(model, q1)); }
/// q1 turned into joint 1's limits when a full turn gets it there; else q1 unchanged.
inline double joint1_wrapped(const RobotModel& model, double q1) {
  const double k2 = joint1_turn(model, q1);
  return std::isnan(k2) ? q1 : q1 + k2;
}
/// +1 when joint 1 turns counter-clockwise about the base's +z, else -1.
inline double joint1_sign(const RobotModel& model) {
  const Body& b0 = model.bodies.front();
  return (b0.parent_to_joint.linear() * b0.axis).z() > 0 ? 1.0 : -1.0;
}

/// Joint 1 aim of a fixed-base entry at distance d: the world rotation alpha (rad) that turns
/// w = E_xy + d e_v onto the box azimuth azB, and whether joint 1 reaches it (within its limits,
/// up to 2 pi). q1_0 is the table's joint 1 (the hedgehog's; the last-joint turn leaves it alone).
inline bool aim_joint1(double q1_0, double j1sign, double q1_min, double q1_max, double azB, double azimuth,
                       double rho, double d, double sphi, double cphi, double* alpha_out) {
  const double wo = std::atan2(d * sphi, rho + d * cphi);
  const double alpha = wrap_pi(azB - azimuth - wo);
  const double q1 = q1_0 + j1sign * alpha;
  *alpha_out = alpha;
  return (q1 >= q1_min && q1 <= q1_max) || (q1 + 2 * M_PI >= q1_min && q1 + 2 * M_PI <= q1_max) ||
         (q1 - 2 * M_PI >= q1_min && q1 - 2 * M_PI <= q1_max);
}

/// BRT speed test of an entry at horizontal distance d (m), release height above the box dz (m),
/// pitch gamma: the required speed (the guess of the flight solve) when it is InTube and at most
/// the entry's speed `cap` minus the margin. Without a BRT every entry passes with guess 0 (the
/// flight model decides in the close).
inline bool brt_speed(const Brt* brt, const MatcherParams& mp, double d, double dz, double gamma, double cap,
                      double* guess) {
  if (!brt) {
    *guess = 0;
    return true;
  }
  RequiredSpeed rs = brt->required_speed_core(-d, dz, gamma);  // same status and speed as required_speed
  if (!rs.in_tube()) return false;
  *guess = rs.speed;
  return rs.speed <= cap - mp.min_speed_margin;
}

/// Speed lower bound (m/s) of an entry's BRT patch (MatchTable::speed_lb); -inf (no rejection)
/// where the bounds do not apply or were not made from this BRT.
struct SpeedBound {
  const MatchTable& T;
  bool use = false;
  double zmin = 0, zstep = 1, inv_dd = 1;
  SpeedBound(const MatchTable& table, const Brt* brt) : T(table) {
    use = brt && T.lb_brt == brt && !T.speed_lb.empty();
    if (brt) zmin = brt->params().index.z_min, zstep = brt->params().index.z_step;
    inv_dd = 1.0 / T.lb_dd;
  }
  /// At distance d (m), release height above the box dz (m), hedgehog pitch index ig.
  double operator()(double d, double dz, int ig) const {
    return at((dz - zmin) / zstep, d, ig);  // fz as Brt::required_speed computes it
  }
  /// The same at a z index fz that may differ from the look-up's by rounding (far below the 1e-7
  /// either side that takes both cells): a valid bound all the same.
  [[gnu::always_inline]] double at(double fz, double d, int ig) const {
    if (!(fz >= 0 && fz <= T.lb_nz)) return -std::numeric_limits<double>::infinity();
    const int kd = static_cast<int>(d * inv_dd);
    if (kd < 0 || kd >= T.lb_nd) return -std::numeric_limits<double>::infinity();
    // The z cell required_speed uses; both neighbours near a cell boundary (rounding).
    const int iz0 = std::clamp(static_cast<int>(fz - 1e-7), 0, T.lb_nz - 1);
    const int iz1 = std::clamp(static_cast<int>(fz + 1e-7), 0, T.lb_nz - 1);
    const float* b = T.speed_lb.data() + static_cast<std::size_t>(ig) * T.lb_nd + kd;
    const std::size_t stride = static_cast<std::size_t>(T.lb_ng) * T.lb_nd;
    return std::min(b[iz0 * stride], b[iz1 * stride]);
  }
};

/// Base pose (x, y, yaw) at the query: the query's base_pose, else the current state's base
/// coordinates (mobile robot), else the origin.
Eigen::Vector3d current_base_pose(const RobotModel& model, const ThrowQuery& query);

/// The exact close of an accepted entry at configuration q (tool point E, cell direction u,
/// velocity Jacobian Jv, speed capacity cap): the release speed by shooting with the flight model
/// so the object crosses the opening's height at B, q_dot from the zonotope facet (within the
/// joint velocity limits), and the candidate appended to `out`. False if the solve or q_dot fails.
/// qd: scratch of dof() entries.
bool close_candidate(const FlightModel& flight, const RobotModel& model, const MatcherParams& mp,
                     const Eigen::Vector3d& B, const Pending& pd, const Eigen::VectorXd& q,
                     const Eigen::Vector3d& E, const Eigen::Vector3d& u,
                     const Eigen::Matrix<double, 3, Eigen::Dynamic>& Jv, double cap, double phi, double gamma,
                     const Eigen::Vector3d& base_now, const std::string& source, Eigen::VectorXd& qd,
                     std::vector<ThrowCandidate>& out);

/// The close of a table entry (accepted with rotation pd.alpha): configuration, cell direction,
/// tool position and velocity Jacobian turned by joint 1, then close_candidate. q, qd, Jv: scratch
/// of dof() columns.
bool close_table_entry(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                       const FlightModel& flight, const MatcherParams& mp, const Eigen::Vector3d& B,
                       const Pending& pd, double j1sign, const Eigen::Vector3d& base_now,
                       const std::string& source, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                       Eigen::Matrix<double, 3, Eigen::Dynamic>& Jv, std::vector<ThrowCandidate>& out);

/// Closes the accepted table entries `pend` best margin first (ties: cell, then entry), until
/// mp.max_candidates candidates are in `out`; entries the gripper rule rejected in prepare_match
/// are tallied, not closed. Sorts `pend` (a prefix at a time: the order is strict and total, so
/// the sequence is that of sorting all of it).
void close_in_margin_order(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                           const FlightModel& flight, const MatcherParams& mp, const ThrowQuery& query,
                           const std::string& source, std::vector<Pending>& pend, ProposalResult& out,
                           Tallies& tallies);

/// "no hedgehog cell reaches the box at (x, y, z): N out of geometric reach, ..." with the tallies.
std::string no_candidate_reason(const Eigen::Vector3d& B, const MatcherParams& mp, const Tallies& tallies);

}  // namespace throwkit::hedgehog::stages
