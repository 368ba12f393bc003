// Hedgehog x BRT matching (see matcher.hpp).
#include "throwkit_hedgehog/matcher.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "throwkit/brt.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/yaml_reader.hpp"
#include "throwkit_hedgehog/zonotope.hpp"

namespace throwkit::hedgehog {
namespace {

// The full turn (0, +2 pi or -2 pi, tried in that order) that brings joint 1 at q1 within its
// limits; NaN when none does.
double joint1_turn(const RobotModel& model, double q1) {
  for (double k2 : {0.0, 2 * M_PI, -2 * M_PI})
    if (q1 + k2 >= model.limits.q_min[0] && q1 + k2 <= model.limits.q_max[0]) return k2;
  return std::numeric_limits<double>::quiet_NaN();
}
bool joint1_reachable(const RobotModel& model, double q1) { return !std::isnan(joint1_turn(model, q1)); }
// q1 turned into joint 1's limits when a full turn gets it there; else q1 unchanged.
double joint1_wrapped(const RobotModel& model, double q1) {
  const double k2 = joint1_turn(model, q1);
  return std::isnan(k2) ? q1 : q1 + k2;
}

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

// Horizontal distance reached at the opening height (descending), minus d; -inf if it never
// descends through z_B.
double shoot(const FlightModel& flight, const Eigen::Vector3d& E, const Eigen::Vector3d& u,
             const Eigen::Vector2d& e, double zB, double s, Eigen::Vector3d* landing) {
  ObjectState st{E, s * u};
  double t = flight.time_to_height(st, zB, 5.0);
  if (!(t > 0)) return -std::numeric_limits<double>::infinity();
  ObjectState end = flight.propagate(st, t);
  if (landing) *landing = end.p;
  return (end.p.head<2>() - E.head<2>()).dot(e);
}

// Release speed s in (0, s_hi] with the object crossing z_B at horizontal distance d along e.
// Returns < 0 if none (the flight is too short even at s_hi).
double solve_speed(const FlightModel& flight, const Eigen::Vector3d& E, const Eigen::Vector3d& u,
                   const Eigen::Vector2d& e, double zB, double d, double guess, double s_hi,
                   double tol, Eigen::Vector3d* landing) {
  auto f = [&](double s) { return shoot(flight, E, u, e, zB, s, nullptr) - d; };
  double hi = std::min(s_hi, guess > 0 ? guess * 1.05 : s_hi), fhi = f(hi);
  while (!(fhi > 0) && hi < s_hi) {
    hi = std::min(s_hi, hi * 1.2 + 1e-3);
    fhi = f(hi);
  }
  if (!(fhi > 0)) return -1;
  double lo = guess > 0 ? std::min(guess * 0.95, hi * 0.95) : hi * 0.5, flo = f(lo);
  while (!(flo < 0) && lo > 1e-3) {
    lo *= 0.7;
    flo = f(lo);
  }
  if (!(flo < 0)) return -1;
  // Illinois regula falsi; -inf values fall back to bisection.
  int side = 0;
  double s = hi;
  for (int it = 0; it < 100; ++it) {
    s = std::isfinite(flo) ? (lo * fhi - hi * flo) / (fhi - flo) : 0.5 * (lo + hi);
    if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
    double fs = f(s);
    if (std::abs(fs) <= tol || hi - lo < 1e-13 * hi) break;
    if (fs > 0) {
      hi = s, fhi = fs;
      if (side == 1 && std::isfinite(flo)) flo *= 0.5;
      side = 1;
    } else {
      lo = s, flo = fs;
      if (side == -1) fhi *= 0.5;
      side = -1;
    }
  }
  shoot(flight, E, u, e, zB, s, landing);
  return s;
}

struct Pending {
  double margin;
  int cell;
  int entry;
  double alpha;  // world rotation applied by joint 1
  double d;      // horizontal distance E->B
  double guess;  // BRT speed
  Eigen::Vector2d base_shift{0, 0};  // mobile: base translation in the query base frame
};

// Base pose (x, y, yaw) at the query: the query's base_pose, else the current state's base
// coordinates (mobile robot), else the origin.
Eigen::Vector3d current_base_pose(const RobotModel& model, const ThrowQuery& query) {
  const int n = model.dof();
  Eigen::Vector3d base_now(0, 0, 0);
  if (query.base_pose) base_now = *query.base_pose;
  else if (model.base.present && query.current.q.size() == model.total_dof())
    base_now << query.current.q[n], query.current.q[n + 1], 0.0;
  return base_now;
}

// The exact close of an accepted entry at configuration q (tool point E, cell direction u, velocity
// Jacobian Jv, speed capacity cap): the release speed by shooting with the flight model so the
// object crosses the opening's height at B, q_dot from the zonotope facet (within the joint
// velocity limits), and the candidate appended to `out`. False if the solve or q_dot fails.
bool close_candidate(const FlightModel& flight, const RobotModel& model, const MatcherParams& mp,
                     const Eigen::Vector3d& B, const Pending& pd, const Eigen::VectorXd& q,
                     const Eigen::Vector3d& E, const Eigen::Vector3d& u,
                     const Eigen::Matrix<double, 3, Eigen::Dynamic>& Jv, double cap, double phi, double gamma,
                     const Eigen::Vector3d& base_now, const std::string& source, Eigen::VectorXd& qd,
                     std::vector<ThrowCandidate>& out) {
  const int n = model.dof();
  const bool mobile = model.base.present;
  Eigen::Vector2d eh = (B.head<2>() - E.head<2>());
  if (eh.norm() < 1e-9) return false;
  eh.normalize();
  Eigen::Vector3d landing = Eigen::Vector3d::Zero();
  double s = solve_speed(flight, E, u, eh, B.z(), pd.d, pd.guess, cap - mp.min_speed_margin,
                         mp.shoot_tolerance, &landing);
  if (!(s > 0)) return false;
  const Eigen::Vector3d v = s * u;
  if (!realise(Jv, model.limits.qd_max, v, qd)) return false;
  ThrowCandidate cand;
  cand.q = Eigen::VectorXd::Zero(model.total_dof());
  cand.qd = Eigen::VectorXd::Zero(model.total_dof());
  cand.q.head(n) = q;
  cand.qd.head(n) = qd;
  if (mobile) {
    const double yaw = base_now.z();
    Eigen::Vector2d world_shift = Eigen::Rotation2Dd(yaw) * pd.base_shift;
    Eigen::Vector3d pose(base_now.x() + world_shift.x(), base_now.y() + world_shift.y(), yaw);
    cand.q[n] = pose.x(), cand.q[n + 1] = pose.y();
    cand.base_pose = pose;
  }
  cand.phi = phi;
  cand.gamma = gamma;
  cand.release_position = E;
  cand.release_velocity = v;
  cand.predicted_landing = landing;
  cand.speed_margin = cap - s;
  cand.source = source;
  out.push_back(std::move(cand));
  return true;
}

std::string no_candidate_reason(const Eigen::Vector3d& B, const MatcherParams& mp, int n_geom, int n_speed,
                                int n_limit, int n_palm, int n_j7, int n_refine) {
  return "no hedgehog cell reaches the box at (" + std::to_string(B.x()) + ", " + std::to_string(B.y()) + ", " +
         std::to_string(B.z()) + "): " + std::to_string(n_geom) + " out of geometric reach, " +
         std::to_string(n_speed) + " too slow (need speed <= cell max - " + std::to_string(mp.min_speed_margin) +
         " m/s), " + std::to_string(n_limit) + " outside joint 1 limits, " + std::to_string(n_palm) +
         " velocity into the palm, " + std::to_string(n_j7) + " last joint limits, " + std::to_string(n_refine) +
         " failed the exact flight solve";
}

}  // namespace

MatcherParams read_matcher_params(const YamlReader& y) {
  MatcherParams p;
  p.min_speed_margin = y.get_double_in("min_speed_margin", p.min_speed_margin, 0.0, 10.0);
  p.max_candidates = y.get_int("max_candidates", p.max_candidates, 1, 100000);
  p.gripper_rule = y.get_bool("gripper_rule", p.gripper_rule);
  p.palm_z = y.get_double_in("palm_z", p.palm_z, -1.0, 1.0);
  p.shoot_tolerance = y.get_double_in("shoot_tolerance", p.shoot_tolerance, 1e-12, 0.01);
  p.max_base_travel = y.get_double_in("max_base_travel", p.max_base_travel, 0.0, 100.0);
  p.precompute = y.get_bool("precompute", p.precompute);
  p.lazy = y.get_bool("lazy", p.lazy);
  return p;
}

std::shared_ptr<const MatchTable> prepare_match(const Hedgehog& hh, const RobotModel& model,
                                                const MatcherParams& mp) {
  auto T = std::make_shared<MatchTable>();
  const HedgehogParams& P = hh.params();
  const int n = model.dof();
  const int nphi = P.nphi(), ng = P.ngamma(), ncells = hh.params().cells();
  const double qd_cap = (P.cartesian_cap && model.cartesian.max_speed > 0)
                            ? model.cartesian.max_speed
                            : std::numeric_limits<double>::infinity();
  const int last = n - 1;
  const bool last_free = std::find(hh.sampled_joints().begin(), hh.sampled_joints().end(), last) ==
                             hh.sampled_joints().end() && last != 0;
  T->dof = n;
  T->offset.assign(ncells + 1, 0);
  for (int c = 0; c < ncells; ++c)
    T->offset[c + 1] = T->offset[c] + static_cast<std::uint32_t>(hh.cell(c).size());
  const std::size_t ne = T->offset[ncells];
  T->status.assign(ne, 0);
  T->cap.assign(ne, 0.0);
  T->q.assign(ne * n, 0.0);
  T->tool.assign(ne * 3, 0.0);
  T->jv.assign(ne * 3 * n, 0.0);
  RobotWorkspace ws(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::VectorXd q(n), qt(n);
  for (int c = 0; c < ncells; ++c) {
    const int ig = c % ng, ip = (c / ng) % nphi;
    const double phi = P.phi_at(ip), gamma = P.gamma_at(ig);
    auto entries = hh.cell(c);
    for (int k = 0; k < static_cast<int>(entries.size()); ++k) {
      const std::size_t gi = T->offset[c] + k;
      const HedgehogEntry& e = entries[k];
      q = hh.q(e);
      const Eigen::Vector3d u = cell_direction(e.azimuth, phi, gamma);
      // Gripper rule: palm check, then turn the last joint so the velocity lies in the tool x-z plane.
      if (mp.gripper_rule) {
        Eigen::Matrix3d R = forward_kinematics(model, ws, q).linear();
        Eigen::Vector3d vg = R.transpose() * u;
        if (vg.z() < mp.palm_z) { T->status[gi] = 1; continue; }
        if (last_free) {
          double psi = std::atan2(vg.y(), vg.x());
          if (psi > M_PI / 2) psi -= M_PI;
          if (psi <= -M_PI / 2) psi += M_PI;
          bool done = false;
          for (double sgn : {1.0, -1.0}) {
            qt = q;
            qt[last] += sgn * psi;
            if (qt[last] < model.limits.q_min[last] || qt[last] > model.limits.q_max[last]) continue;
            Eigen::Vector3d vt = forward_kinematics(model, ws, qt).linear().transpose() * u;
            if (std::abs(vt.y()) < 1e-9) {
              q = qt;
              done = true;
              break;
            }
          }
          if (!done) { T->status[gi] = 2; continue; }
        }
      }
      jacobian(model, ws, q, J);
      const Eigen::Matrix<double, 3, Eigen::Dynamic> Jv = J.topRows<3>();
      T->cap[gi] = std::min(max_speed(Jv, model.limits.qd_max, u), qd_cap);
      Eigen::Map<Eigen::VectorXd>(T->q.data() + gi * n, n) = q;
      Eigen::Map<Eigen::Vector3d>(T->tool.data() + gi * 3) = ws.tool.translation();
      Eigen::Map<Eigen::Matrix<double, 3, Eigen::Dynamic>>(T->jv.data() + gi * 3 * n, 3, n) = Jv;
    }
  }
  // Fixed-base scan data: the same expressions the per-query aim evaluates, so the same bits.
  T->sphi.resize(nphi);
  T->cphi.resize(nphi);
  for (int ip = 0; ip < nphi; ++ip) {
    T->sphi[ip] = std::sin(P.phi_at(ip));
    T->cphi[ip] = std::cos(P.phi_at(ip));
  }
  for (int c = 0; c < ncells; ++c) {
    const int ig = c % ng, ip = (c / ng) % nphi;
    const double sphi = T->sphi[ip], cphi = T->cphi[ip];
    auto entries = hh.cell(c);
    for (int k = 0; k < static_cast<int>(entries.size()); ++k) {
      const std::uint32_t gi = T->offset[c] + k;
      if (T->status[gi] != 0) continue;
      const double rho = entries[k].reach;
      MatchTable::Usable u;
      u.r2s2 = rho * rho * sphi * sphi;
      u.mrc = -rho * cphi;
      u.height = entries[k].height;
      u.speed = entries[k].speed;
      u.gi = gi;
      u.cell = static_cast<std::uint32_t>(c);
      u.ig = static_cast<std::uint16_t>(ig);
      T->usable.push_back(u);
    }
  }
  // Scan order: by z level and pitch (consecutive entries read the same rows of the speed
  // bounds), then reach descending and table index. The lazy scan's outcome does not depend on
  // the order (its heap order is total; the recount walks the table).
  std::sort(T->usable.begin(), T->usable.end(), [&](const MatchTable::Usable& a, const MatchTable::Usable& b) {
    const std::uint32_t ga = (a.cell / (nphi * ng)) * ng + a.ig, gb = (b.cell / (nphi * ng)) * ng + b.ig;
    if (ga != gb) return ga < gb;
    const double ra = hh.cell(static_cast<int>(a.cell))[a.gi - T->offset[a.cell]].reach;
    const double rb = hh.cell(static_cast<int>(b.cell))[b.gi - T->offset[b.cell]].reach;
    if (ra != rb) return ra > rb;
    return a.gi < b.gi;
  });
  return T;
}

std::shared_ptr<const MatchTable> prepare_match(const Hedgehog& hh, const RobotModel& model,
                                                const MatcherParams& mp, const Brt* brt) {
  auto base = prepare_match(hh, model, mp);
  if (!brt) return base;
  auto T = std::make_shared<MatchTable>(*base);
  const HedgehogParams& P = hh.params();
  T->lb_brt = brt;
  T->lb_dd = 0.01;
  T->lb_nd = 500;  // 0..5 m; farther distances get the exact look-up
  T->lb_nz = brt->index_nz() - 1;
  T->lb_ng = P.ngamma();
  T->speed_lb.assign(static_cast<std::size_t>(T->lb_nz) * T->lb_ng * T->lb_nd, 0.0f);
  std::vector<double> row(T->lb_nd);
  std::vector<std::uint8_t> lands(T->lb_nd);
  for (int iz = 0; iz < T->lb_nz; ++iz)
    for (int ig = 0; ig < T->lb_ng; ++ig) {
      brt->speed_lower_bounds(T->lb_dd, T->lb_nd, iz, P.gamma_at(ig), row.data());
      // no InTube query where no landing velocity can be in the landing set: bound +inf
      brt->landing_possible(T->lb_dd, T->lb_nd, iz, P.gamma_at(ig), lands.data());
      float* out = T->speed_lb.data() + (static_cast<std::size_t>(iz) * T->lb_ng + ig) * T->lb_nd;
      for (int k = 0; k < T->lb_nd; ++k) {
        if (!lands[k]) {
          out[k] = std::numeric_limits<float>::infinity();
          continue;
        }
        float f = static_cast<float>(row[k]);
        if (static_cast<double>(f) > row[k]) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
        out[k] = f;
      }
    }
  return T;
}

ProposalResult match(const Hedgehog& hh, const RobotModel& model, const FlightModel& flight,
                     const Brt* brt, const MatcherParams& mp, const ThrowQuery& query,
                     const std::string& source) {
  return match_direct(hh, model, flight, brt, mp, query, source);
}

namespace {

// Speed lower bound of an entry's BRT patch (MatchTable::speed_lb); -inf (no rejection) where the
// bounds do not apply or were not made from this BRT.
struct SpeedBound {
  const MatchTable& T;
  bool use = false;
  double zmin = 0, zstep = 1, inv_dd = 1;
  SpeedBound(const MatchTable& table, const Brt* brt) : T(table) {
    use = brt && T.lb_brt == brt && !T.speed_lb.empty();
    if (brt) zmin = brt->params().index.z_min, zstep = brt->params().index.z_step;
    inv_dd = 1.0 / T.lb_dd;
  }
  double operator()(double d, double dz, int ig) const {
    return at((dz - zmin) / zstep, d, ig);  // fz as Brt::required_speed computes it
  }
  // The same at a z index fz that may differ from the look-up's by rounding (far below the 1e-7
  // either side that takes both cells): a valid bound all the same.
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

// BRT speed test of an entry at horizontal distance d: the required speed (the guess of the
// flight solve) when it is InTube and at most the entry's speed minus the margin. Without a BRT
// every entry passes with guess 0 (the flight model decides in the close).
bool brt_speed(const Brt* brt, const MatcherParams& mp, double d, double dz, double gamma, double cap,
               double* guess) {
  if (!brt) {
    *guess = 0;
    return true;
  }
  RequiredSpeed rs = brt->required_speed_core(-d, dz, gamma);  // same status and speed
  if (!rs.in_tube()) return false;
  *guess = rs.speed;
  return rs.speed <= cap - mp.min_speed_margin;
}

// Joint 1 aim of a fixed-base entry at distance d: the world rotation alpha that turns w = E_xy +
// d e_v onto the box azimuth azB, and whether joint 1 reaches it (within its limits, up to 2 pi).
// q1_0 is the table's joint 1 (the hedgehog's; the last-joint turn leaves it alone).
bool aim_joint1(double q1_0, double j1sign, double q1_min, double q1_max, double azB, double azimuth,
                double rho, double d, double sphi, double cphi, double* alpha_out) {
  const double wo = std::atan2(d * sphi, rho + d * cphi);
  const double alpha = wrap_pi(azB - azimuth - wo);
  const double q1 = q1_0 + j1sign * alpha;
  *alpha_out = alpha;
  return (q1 >= q1_min && q1 <= q1_max) || (q1 + 2 * M_PI >= q1_min && q1 + 2 * M_PI <= q1_max) ||
         (q1 - 2 * M_PI >= q1_min && q1 - 2 * M_PI <= q1_max);
}

// The close of a table entry (accepted with rotation pd.alpha): configuration, cell direction,
// tool position and velocity Jacobian turned by joint 1, then close_candidate.
bool close_table_entry(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                       const FlightModel& flight, const MatcherParams& mp, const Eigen::Vector3d& B,
                       const Pending& pd, double j1sign, const Eigen::Vector3d& base_now,
                       const std::string& source, Eigen::VectorXd& q, Eigen::VectorXd& qd,
                       Eigen::Matrix<double, 3, Eigen::Dynamic>& Jv, std::vector<ThrowCandidate>& out) {
  const HedgehogParams& P = hh.params();
  const int n = model.dof(), nphi = P.nphi(), ng = P.ngamma();
  const HedgehogEntry& e = hh.cell(pd.cell)[pd.entry];
  const std::size_t gi = T.offset[pd.cell] + pd.entry;
  const int ig = pd.cell % ng, ip = (pd.cell / ng) % nphi;
  const double phi = P.phi_at(ip), gamma = P.gamma_at(ig);
  q = Eigen::Map<const Eigen::VectorXd>(T.q.data() + gi * n, n);
  q[0] = joint1_wrapped(model, q[0] + j1sign * pd.alpha);
  const Eigen::Vector3d u = cell_direction(e.azimuth + pd.alpha, phi, gamma);
  // Joint 1 turned by alpha turns the tool position and the velocity Jacobian about z.
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(pd.alpha, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Jv.noalias() = Rz * Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>>(T.jv.data() + gi * 3 * n, 3, n);
  const Eigen::Vector3d E = Rz * Eigen::Map<const Eigen::Vector3d>(T.tool.data() + gi * 3) +
                            Eigen::Vector3d(pd.base_shift.x(), pd.base_shift.y(), 0.0);
  return close_candidate(flight, model, mp, B, pd, q, E, u, Jv, T.cap[gi], phi, gamma, base_now, source, qd,
                         out);
}

double joint1_sign(const RobotModel& model) {
  const Body& b0 = model.bodies.front();
  return (b0.parent_to_joint.linear() * b0.axis).z() > 0 ? 1.0 : -1.0;
}

// Every entry exactly, in table order, then sorted by margin: the mobile base's form, and the
// fixed base's with lazy = false (the reference of the lazy form).
ProposalResult match_table_exact(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                                 const FlightModel& flight, const Brt* brt, const MatcherParams& mp,
                                 const ThrowQuery& query, const std::string& source) {
  ProposalResult out;
  const HedgehogParams& P = hh.params();
  const int n = model.dof();
  const bool mobile = model.base.present;
  const Eigen::Vector3d B = query.box.center;
  const double rhoB = B.head<2>().norm();
  const double azB = std::atan2(B.y(), B.x());
  const double j1sign = joint1_sign(model);
  const int nphi = P.nphi(), ng = P.ngamma();

  // Reused across queries on this thread (no allocation once warm).
  thread_local std::vector<Pending> pend;
  pend.clear();
  int n_geom = 0, n_speed = 0, n_limit = 0, n_palm = 0, n_refine = 0, n_j7 = 0;
  const double q1_min = model.limits.q_min[0], q1_max = model.limits.q_max[0];
  const SpeedBound speed_bound(T, brt);
  const bool use_lb = speed_bound.use;
  for (int iz = 0; iz < P.nz(); ++iz)
    for (int ip = 0; ip < nphi; ++ip) {
      const double phi = P.phi_at(ip), sphi = std::sin(phi), cphi = std::cos(phi);
      for (int ig = 0; ig < ng; ++ig) {
        const int c = hh.cell_index(iz, ip, ig);
        const double gamma = P.gamma_at(ig);
        auto entries = hh.cell(c);
        for (int k = 0; k < static_cast<int>(entries.size()); ++k) {
          const HedgehogEntry& e = entries[k];
          const double rho = e.reach, dz = e.height - B.z();
          Pending pd{};
          pd.cell = c, pd.entry = k;
          if (!mobile) {
            double disc = rhoB * rhoB - rho * rho * sphi * sphi;
            if (disc < 0) { ++n_geom; continue; }
            pd.d = -rho * cphi + std::sqrt(disc);
            if (!(pd.d > 1e-3)) { ++n_geom; continue; }
            // Cheap query-independent and joint 1 rejections before the BRT look-up (the
            // candidates are the same as checking them after; only the tallies' order differs).
            const std::size_t gi = T.offset[c] + k;
            if (T.status[gi] == 1) { ++n_palm; continue; }
            if (T.status[gi] == 2) { ++n_j7; continue; }
            if (!aim_joint1(T.q[gi * n], j1sign, q1_min, q1_max, azB, e.azimuth, rho, pd.d, sphi, cphi,
                            &pd.alpha)) {
              ++n_limit;
              continue;
            }
            if (use_lb && speed_bound(pd.d, dz, ig) > e.speed - mp.min_speed_margin) { ++n_speed; continue; }
            if (!brt_speed(brt, mp, pd.d, dz, gamma, e.speed, &pd.guess)) { ++n_speed; continue; }
            pd.margin = e.speed - pd.guess;
            pend.push_back(pd);
            continue;
          }
          // Mobile: free d, least base travel | |B| - |w(d)| | among BRT-feasible distances.
          double best = std::numeric_limits<double>::infinity();
          for (double d = 0.05; d <= 4.0; d += 0.01) {
            double w = std::sqrt(std::max(0.0, rho * rho + d * d + 2 * rho * d * std::cos(phi)));
            double travel = std::abs(rhoB - w);
            if (travel >= best || travel > mp.max_base_travel) continue;
            double g = 0;
            if (!brt && d != 0.05) continue;
            if (use_lb && speed_bound(d, dz, ig) > e.speed - mp.min_speed_margin) continue;
            if (!brt_speed(brt, mp, d, dz, gamma, e.speed, &g)) continue;
            best = travel, pd.d = d, pd.guess = g;
          }
          if (!std::isfinite(best)) { ++n_speed; continue; }
          const double w_az_off = std::atan2(pd.d * std::sin(phi), rho + pd.d * std::cos(phi));
          // World rotation alpha: azimuth of w after rotation = azB.
          pd.alpha = wrap_pi(azB - e.azimuth - w_az_off);
          const Eigen::Map<const Eigen::VectorXd> q0 = hh.q(e);
          if (!joint1_reachable(model, q0[0] + j1sign * pd.alpha)) { ++n_limit; continue; }
          double w = std::sqrt(rho * rho + pd.d * pd.d + 2 * rho * pd.d * std::cos(phi));
          pd.base_shift = (rhoB - w) * Eigen::Vector2d(std::cos(azB), std::sin(azB));
          pd.margin = e.speed - pd.guess;
          pend.push_back(pd);
        }
      }
    }
  // Best margins first; ties (capped speeds): cell, then entry. A strict total order, so sorting
  // a prefix at a time visits the same sequence as sorting all of it.
  auto better = [](const Pending& a, const Pending& b) {
    if (a.margin != b.margin) return a.margin > b.margin;
    return a.cell != b.cell ? a.cell < b.cell : a.entry < b.entry;
  };
  std::size_t sorted_to = std::min(pend.size(), static_cast<std::size_t>(4 * mp.max_candidates + 16));
  std::partial_sort(pend.begin(), pend.begin() + sorted_to, pend.end(), better);

  Eigen::VectorXd q(n), qd(n);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jv(3, n);
  const Eigen::Vector3d base_now = current_base_pose(model, query);

  for (std::size_t pi = 0; pi < pend.size(); ++pi) {
    if (static_cast<int>(out.candidates.size()) >= mp.max_candidates) break;
    if (pi == sorted_to) {  // the sorted prefix ran out: sort the rest
      std::sort(pend.begin() + sorted_to, pend.end(), better);
      sorted_to = pend.size();
    }
    // The gripper rule (palm, last-joint turn) was decided for the entry in prepare_match (the
    // fixed base's scan rejected those entries already).
    const std::size_t gi = T.offset[pend[pi].cell] + pend[pi].entry;
    if (T.status[gi] == 1) { ++n_palm; continue; }
    if (T.status[gi] == 2) { ++n_j7; continue; }
    if (!close_table_entry(hh, T, model, flight, mp, B, pend[pi], j1sign, base_now, source, q, qd, Jv,
                           out.candidates))
      ++n_refine;
  }
  if (out.candidates.empty())
    out.reason = no_candidate_reason(B, mp, n_geom, n_speed, n_limit, n_palm, n_j7, n_refine);
  return out;
}

// Fixed base, lazily. Scan: the usable entries (gripper rule passed in prepare_match) that reach
// the box geometrically and whose BRT speed lower bound leaves the margin; each gets an upper
// bound of its speed margin, speed - bound (>= speed - required speed, which is the margin, since
// the bound is below every InTube required speed of the patch). Then best-first over a heap keyed
// by (margin or its bound, unevaluated before evaluated on equal keys, table index): an
// unevaluated entry popped gets the exact aim and BRT look-up and goes back with its margin; an
// evaluated entry popped has no remaining entry that can beat it (every bound left is lower, or
// equal with a larger index), so it is the next of the exact form's sorted list and is closed.
// The scanned entries wait in key buckets; a bucket enters the heap only when its largest key can
// reach the heap's top.
// The closes, and so the candidates, are the exact form's, in its order. The no-candidate reason's
// tallies need every entry: only then (the heap ran empty) a recount adds the entries the scan
// skipped, with the exact form's test order.
ProposalResult match_fixed_lazy(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                                const FlightModel& flight, const Brt* brt, const MatcherParams& mp,
                                const ThrowQuery& query, const std::string& source) {
  ProposalResult out;
  out.candidates.reserve(static_cast<std::size_t>(std::min(mp.max_candidates, 64)));
  const HedgehogParams& P = hh.params();
  const int n = model.dof(), nphi = P.nphi(), ng = P.ngamma();
  const Eigen::Vector3d B = query.box.center;
  const double rhoB = B.head<2>().norm(), rhoB2 = rhoB * rhoB, zB = B.z();
  const double azB = std::atan2(B.y(), B.x());
  const double j1sign = joint1_sign(model);
  const double q1_min = model.limits.q_min[0], q1_max = model.limits.q_max[0];
  const SpeedBound speed_bound(T, brt);
  const double inf = std::numeric_limits<double>::infinity();

  // Heap items: the key (the margin when evaluated, else an upper bound of it), the order on
  // equal keys (unevaluated first, then table index) and where the rest is: the usable entry
  // (unevaluated; its distance is recomputed, the same bits) or the evaluation.
  struct Item {
    double key;
    std::uint32_t tie;  // evaluated << 31 | table index
    std::uint32_t idx;  // into T.usable (unevaluated) or evals (evaluated)
  };
  struct Eval {
    double d, guess, alpha;
    std::uint32_t ui;
  };
  // "a after b" (std heap order: the top is the item nothing comes before)
  auto after = [](const Item& a, const Item& b) { return a.key != b.key ? a.key < b.key : a.tie > b.tie; };
  constexpr std::uint32_t kEvaluated = 1u << 31;
  if (T.offset.back() >= kEvaluated) throw Error("feasibility/hedgehog: match table too large for the lazy scan");
  thread_local std::vector<Item> scanned, heap;  // reused on this thread (no allocation once warm)
  thread_local std::vector<Eval> evals;
  scanned.clear();
  heap.clear();
  evals.clear();
  const double margin = mp.min_speed_margin;
  // z index of the bound as (height - z_B - z_min) / z_step, by a product (a valid bound, see at())
  const double zq = zB + speed_bound.zmin, inv_zstep = 1.0 / speed_bound.zstep;
  const MatchTable::Usable* usable = T.usable.data();
  const std::uint32_t nu = static_cast<std::uint32_t>(T.usable.size());
  auto distance = [&](const MatchTable::Usable& u, double* d) {
    const double disc = rhoB2 - u.r2s2;
    if (disc < 0) return false;
    *d = u.mrc + std::sqrt(disc);
    return *d > 1e-3;
  };
  for (std::uint32_t ui = 0; ui < nu; ++ui) {
    const MatchTable::Usable& u = usable[ui];
    double d;
    if (!distance(u, &d)) continue;
    double ub = inf;
    if (speed_bound.use) {
      const double lb = speed_bound.at((u.height - zq) * inv_zstep, d, u.ig);
      if (lb > u.speed - margin) continue;  // too slow (tallied by the recount if it comes to that)
      ub = u.speed - lb;
      if (std::isnan(ub)) ub = inf;  // (a NaN bound would break the heap's order; none is made)
    }
    scanned.push_back({ub, u.gi, ui});
  }
  // Buckets by key (a counting sort; bucket index non-decreasing in the key, so an entry of a
  // lower bucket has a smaller key than every entry of a higher one; infinite keys on top). The
  // heap takes a bucket only once its largest key can reach the heap's top: most scanned entries
  // never enter it.
  constexpr int kBuckets = 128;
  thread_local std::vector<Item> sorted;
  sorted.resize(scanned.size());
  std::array<std::uint32_t, kBuckets + 2> bstart{};
  std::array<double, kBuckets + 1> bmax;
  bmax.fill(-inf);
  double kmin = inf, kmax = -inf;
  for (const Item& it : scanned)
    if (it.key < inf) kmin = std::min(kmin, it.key), kmax = std::max(kmax, it.key);
  const double scale = kmax > kmin ? kBuckets / (kmax - kmin) : 0.0;
  auto bucket = [&](double key) {
    if (!(key < inf)) return kBuckets;
    return std::min(kBuckets - 1, static_cast<int>((key - kmin) * scale));
  };
  for (const Item& it : scanned) {
    const int b = bucket(it.key);
    ++bstart[b + 1];
    bmax[b] = std::max(bmax[b], it.key);
  }
  for (int b = 0; b <= kBuckets; ++b) bstart[b + 1] += bstart[b];
  {
    std::array<std::uint32_t, kBuckets + 1> fill;
    std::copy(bstart.begin(), bstart.end() - 1, fill.begin());
    for (const Item& it : scanned) sorted[fill[bucket(it.key)]++] = it;
  }
  int next = kBuckets;  // highest bucket not in the heap yet
  auto refill = [&] {
    while (next >= 0) {
      if (bstart[next] == bstart[next + 1]) { --next; continue; }
      if (!heap.empty() && bmax[next] < heap.front().key) break;  // the top beats all of it
      for (std::uint32_t i = bstart[next]; i < bstart[next + 1]; ++i) {
        heap.push_back(sorted[i]);
        std::push_heap(heap.begin(), heap.end(), after);
      }
      --next;
    }
  };

  Eigen::VectorXd q(n), qd(n);
  Eigen::Matrix<double, 3, Eigen::Dynamic> Jv(3, n);
  const Eigen::Vector3d base_now = current_base_pose(model, query);
  int n_speed = 0, n_limit = 0, n_refine = 0;
  while (static_cast<int>(out.candidates.size()) < mp.max_candidates) {
    refill();
    if (heap.empty()) break;
    std::pop_heap(heap.begin(), heap.end(), after);
    const Item it = heap.back();
    heap.pop_back();
    if (!(it.tie & kEvaluated)) {
      const MatchTable::Usable& u = usable[it.idx];
      const HedgehogEntry& e = hh.cell(static_cast<int>(u.cell))[u.gi - T.offset[u.cell]];
      const int ip = (static_cast<int>(u.cell) / ng) % nphi;
      Eval ev;
      ev.ui = it.idx;
      distance(u, &ev.d);
      if (!aim_joint1(T.q[static_cast<std::size_t>(u.gi) * n], j1sign, q1_min, q1_max, azB, e.azimuth, e.reach,
                      ev.d, T.sphi[ip], T.cphi[ip], &ev.alpha)) {
        ++n_limit;
        continue;
      }
      if (!brt_speed(brt, mp, ev.d, e.height - zB, P.gamma_at(u.ig), e.speed, &ev.guess)) {
        ++n_speed;
        continue;
      }
      heap.push_back({e.speed - ev.guess, kEvaluated | u.gi, static_cast<std::uint32_t>(evals.size())});
      evals.push_back(ev);
      std::push_heap(heap.begin(), heap.end(), after);
      continue;
    }
    const Eval& ev = evals[it.idx];
    const MatchTable::Usable& u = usable[ev.ui];
    Pending pd{};
    pd.margin = it.key, pd.cell = static_cast<int>(u.cell), pd.entry = static_cast<int>(u.gi - T.offset[u.cell]);
    pd.alpha = ev.alpha, pd.d = ev.d, pd.guess = ev.guess;
    if (!close_table_entry(hh, T, model, flight, mp, B, pd, j1sign, base_now, source, q, qd, Jv,
                           out.candidates))
      ++n_refine;
  }
  if (!out.candidates.empty()) return out;

  // Recount (no candidate: every heap entry was evaluated above): the entries the scan skipped.
  int n_geom = 0, n_palm = 0, n_j7 = 0;
  for (int c = 0; c < P.cells(); ++c) {
    const int ig = c % ng, ip = (c / ng) % nphi;
    const double sphi = T.sphi[ip], cphi = T.cphi[ip];
    auto entries = hh.cell(c);
    for (int k = 0; k < static_cast<int>(entries.size()); ++k) {
      const HedgehogEntry& e = entries[k];
      const std::size_t gi = T.offset[c] + k;
      const double rho = e.reach;
      const double disc = rhoB2 - rho * rho * sphi * sphi;
      if (disc < 0) { ++n_geom; continue; }
      const double d = -rho * cphi + std::sqrt(disc);
      if (!(d > 1e-3)) { ++n_geom; continue; }
      if (T.status[gi] == 1) { ++n_palm; continue; }
      if (T.status[gi] == 2) { ++n_j7; continue; }
      if (!(speed_bound.use && speed_bound.at((e.height - zq) * inv_zstep, d, ig) > e.speed - margin))
        continue;  // in the heap
      double alpha;
      if (aim_joint1(T.q[gi * n], j1sign, q1_min, q1_max, azB, e.azimuth, rho, d, sphi, cphi, &alpha))
        ++n_speed;
      else
        ++n_limit;
    }
  }
  out.reason = no_candidate_reason(B, mp, n_geom, n_speed, n_limit, n_palm, n_j7, n_refine);
  return out;
}

}  // namespace

ProposalResult match(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                     const FlightModel& flight, const Brt* brt, const MatcherParams& mp,
                     const ThrowQuery& query, const std::string& source) {
  if (T.dof != model.dof() || static_cast<int>(T.offset.size()) != hh.params().cells() + 1)
    throw Error("feasibility/hedgehog: match table was prepared for another hedgehog or robot");
  if (!hh.joint1_equivariant())
    throw Error("feasibility/hedgehog: joint 1 of robot '" + model.name +
                "' does not rotate about the vertical base axis; aiming needs it");
  if (mp.lazy && !model.base.present && T.sphi.size() == static_cast<std::size_t>(hh.params().nphi()))
    return match_fixed_lazy(hh, T, model, flight, brt, mp, query, source);
  return match_table_exact(hh, T, model, flight, brt, mp, query, source);
}

// The per-query form (every visited entry: forward kinematics, gripper rule, Jacobian and
// zonotope support at the joint-1-rotated configuration). Reference for the table form.
ProposalResult match_direct(const Hedgehog& hh, const RobotModel& model, const FlightModel& flight,
                     const Brt* brt, const MatcherParams& mp, const ThrowQuery& query,
                     const std::string& source) {
  ProposalResult out;
  const HedgehogParams& P = hh.params();
  const int n = model.dof();
  const bool mobile = model.base.present;
  if (!hh.joint1_equivariant())
    throw Error("feasibility/hedgehog: joint 1 of robot '" + model.name +
                "' does not rotate about the vertical base axis; aiming needs it");
  const Eigen::Vector3d B = query.box.center;
  const double rhoB = B.head<2>().norm();
  const double azB = std::atan2(B.y(), B.x());
  const Body& b0 = model.bodies.front();
  const double j1sign = (b0.parent_to_joint.linear() * b0.axis).z() > 0 ? 1.0 : -1.0;
  const double qd_cap = (P.cartesian_cap && model.cartesian.max_speed > 0)
                            ? model.cartesian.max_speed
                            : std::numeric_limits<double>::infinity();
  const int nphi = P.nphi(), ng = P.ngamma();

  auto required = [&](double d, double dz, double gamma, double cap, double* guess) -> bool {
    if (!brt) {
      *guess = 0;
      return true;  // the flight model decides below
    }
    RequiredSpeed rs = brt->required_speed(-d, dz, gamma);
    if (!rs.in_tube()) return false;
    *guess = rs.speed;
    return rs.speed <= cap - mp.min_speed_margin;
  };

  std::vector<Pending> pend;
  int n_geom = 0, n_speed = 0, n_limit = 0;
  for (int iz = 0; iz < P.nz(); ++iz)
    for (int ip = 0; ip < nphi; ++ip)
      for (int ig = 0; ig < ng; ++ig) {
        const int c = hh.cell_index(iz, ip, ig);
        const double phi = P.phi_at(ip), gamma = P.gamma_at(ig);
        auto entries = hh.cell(c);
        for (int k = 0; k < static_cast<int>(entries.size()); ++k) {
          const HedgehogEntry& e = entries[k];
          const double rho = e.reach, dz = e.height - B.z();
          Pending pd{};
          pd.cell = c, pd.entry = k;
          double w_az_off = 0;  // azimuth of w = E_xy + d e_v relative to theta
          if (!mobile) {
            double disc = rhoB * rhoB - rho * rho * std::sin(phi) * std::sin(phi);
            if (disc < 0) { ++n_geom; continue; }
            pd.d = -rho * std::cos(phi) + std::sqrt(disc);
            if (!(pd.d > 1e-3)) { ++n_geom; continue; }
            if (!required(pd.d, dz, gamma, e.speed, &pd.guess)) { ++n_speed; continue; }
          } else {
            // Free d: least base travel | |B| - |w(d)| | among BRT-feasible distances.
            double best = std::numeric_limits<double>::infinity();
            for (double d = 0.05; d <= 4.0; d += 0.01) {
              double w = std::sqrt(std::max(0.0, rho * rho + d * d + 2 * rho * d * std::cos(phi)));
              double travel = std::abs(rhoB - w);
              if (travel >= best || travel > mp.max_base_travel) continue;
              double g = 0;
              if (!brt && d != 0.05) continue;
              if (!required(d, dz, gamma, e.speed, &g)) continue;
              best = travel, pd.d = d, pd.guess = g;
            }
            if (!std::isfinite(best)) { ++n_speed; continue; }
          }
          w_az_off = std::atan2(pd.d * std::sin(phi), rho + pd.d * std::cos(phi));
          // World rotation alpha: azimuth of w after rotation = azB.
          pd.alpha = wrap_pi(azB - e.azimuth - w_az_off);
          const Eigen::Map<const Eigen::VectorXd> q0 = hh.q(e);
          if (!joint1_reachable(model, q0[0] + j1sign * pd.alpha)) { ++n_limit; continue; }
          if (mobile) {
            double w = std::sqrt(rho * rho + pd.d * pd.d + 2 * rho * pd.d * std::cos(phi));
            pd.base_shift = (rhoB - w) * Eigen::Vector2d(std::cos(azB), std::sin(azB));
          }
          pd.margin = e.speed - pd.guess;
          pend.push_back(pd);
        }
      }
  std::sort(pend.begin(), pend.end(),
            [](const Pending& a, const Pending& b) {  // ties (capped speeds): cell, then entry
              if (a.margin != b.margin) return a.margin > b.margin;
              return a.cell != b.cell ? a.cell < b.cell : a.entry < b.entry;
            });

  RobotWorkspace ws(model);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::VectorXd qd(n);
  int n_palm = 0, n_refine = 0, n_j7 = 0;
  const int last = n - 1;
  const bool last_free = std::find(hh.sampled_joints().begin(), hh.sampled_joints().end(), last) ==
                             hh.sampled_joints().end() && last != 0;
  const Eigen::Vector3d base_now = current_base_pose(model, query);

  for (const Pending& pd : pend) {
    if (static_cast<int>(out.candidates.size()) >= mp.max_candidates) break;
    const HedgehogEntry& e = hh.cell(pd.cell)[pd.entry];
    const int ig = pd.cell % ng, ip = (pd.cell / ng) % nphi;
    const double phi = P.phi_at(ip), gamma = P.gamma_at(ig);
    Eigen::VectorXd q = hh.q(e);
    q[0] = joint1_wrapped(model, q[0] + j1sign * pd.alpha);
    const Eigen::Vector3d u = cell_direction(e.azimuth + pd.alpha, phi, gamma);
    // Gripper rule: palm check, then turn the last joint so the velocity lies in the tool x-z plane.
    if (mp.gripper_rule) {
      Eigen::Matrix3d R = forward_kinematics(model, ws, q).linear();
      Eigen::Vector3d vg = R.transpose() * u;
      if (vg.z() < mp.palm_z) { ++n_palm; continue; }
      if (last_free) {
        double psi = std::atan2(vg.y(), vg.x());
        if (psi > M_PI / 2) psi -= M_PI;
        if (psi <= -M_PI / 2) psi += M_PI;
        bool done = false;
        for (double sgn : {1.0, -1.0}) {
          Eigen::VectorXd qt = q;
          qt[last] += sgn * psi;
          if (qt[last] < model.limits.q_min[last] || qt[last] > model.limits.q_max[last]) continue;
          Eigen::Vector3d vt = forward_kinematics(model, ws, qt).linear().transpose() * u;
          if (std::abs(vt.y()) < 1e-9) {
            q = qt;
            done = true;
            break;
          }
        }
        if (!done) { ++n_j7; continue; }
      }
    }
    jacobian(model, ws, q, J);
    const Eigen::Vector3d E = ws.tool.translation() +
                              Eigen::Vector3d(pd.base_shift.x(), pd.base_shift.y(), 0.0);
    const Eigen::Matrix<double, 3, Eigen::Dynamic> Jv = J.topRows<3>();
    const double cap = std::min(max_speed(Jv, model.limits.qd_max, u), qd_cap);
    if (!close_candidate(flight, model, mp, B, pd, q, E, u, Jv, cap, phi, gamma, base_now, source, qd,
                         out.candidates))
      ++n_refine;
  }
  if (out.candidates.empty())
    out.reason = no_candidate_reason(B, mp, n_geom, n_speed, n_limit, n_palm, n_j7, n_refine);
  return out;
}

}  // namespace throwkit::hedgehog
