// Reference searches of the matcher (see matcher_reference.hpp).
#include "reference/matcher/matcher_reference.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "throwkit/brt.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit_hedgehog/match_stages.hpp"
#include "throwkit_hedgehog/zonotope.hpp"

namespace throwkit::hedgehog::reference {

using namespace throwkit::hedgehog::stages;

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
  Tallies t;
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
            if (disc < 0) { ++t.geom; continue; }
            pd.d = -rho * std::cos(phi) + std::sqrt(disc);
            if (!(pd.d > 1e-3)) { ++t.geom; continue; }
            if (!required(pd.d, dz, gamma, e.speed, &pd.guess)) { ++t.speed; continue; }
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
            if (!std::isfinite(best)) { ++t.speed; continue; }
          }
          w_az_off = std::atan2(pd.d * std::sin(phi), rho + pd.d * std::cos(phi));
          // World rotation alpha: azimuth of w after rotation = azB.
          pd.alpha = wrap_pi(azB - e.azimuth - w_az_off);
          const Eigen::Map<const Eigen::VectorXd> q0 = hh.q(e);
          if (!joint1_reachable(model, q0[0] + j1sign * pd.alpha)) { ++t.limit; continue; }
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
      if (vg.z() < mp.palm_z) { ++t.palm; continue; }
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
        if (!done) { ++t.j7; continue; }
      }
    }
    jacobian(model, ws, q, J);
    const Eigen::Vector3d E = ws.tool.translation() +
                              Eigen::Vector3d(pd.base_shift.x(), pd.base_shift.y(), 0.0);
    const Eigen::Matrix<double, 3, Eigen::Dynamic> Jv = J.topRows<3>();
    const double cap = std::min(max_speed(Jv, model.limits.qd_max, u), qd_cap);
    if (!close_candidate(flight, model, mp, B, pd, q, E, u, Jv, cap, phi, gamma, base_now, source, qd,
                         out.candidates))
      ++t.refine;
  }
  if (out.candidates.empty())
    out.reason = no_candidate_reason(B, mp, t);
  return out;
}

ProposalResult match_table_order(const Hedgehog& hh, const MatchTable& T, const RobotModel& model,
                                 const FlightModel& flight, const Brt* brt, const MatcherParams& mp,
                                 const ThrowQuery& query, const std::string& source) {
  if (model.base.present) return match(hh, T, model, flight, brt, mp, query, source);
  if (T.dof != model.dof() || static_cast<int>(T.offset.size()) != hh.params().cells() + 1)
    throw Error("feasibility/hedgehog: match table was prepared for another hedgehog or robot");
  if (!hh.joint1_equivariant())
    throw Error("feasibility/hedgehog: joint 1 of robot '" + model.name +
                "' does not rotate about the vertical base axis; aiming needs it");
  ProposalResult out;
  const HedgehogParams& P = hh.params();
  const int n = model.dof();
  const Eigen::Vector3d B = query.box.center;
  const double rhoB = B.head<2>().norm();
  const double azB = std::atan2(B.y(), B.x());
  const double j1sign = joint1_sign(model);
  const int nphi = P.nphi(), ng = P.ngamma();
  std::vector<Pending> pend;
  Tallies t;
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
          double disc = rhoB * rhoB - rho * rho * sphi * sphi;
          if (disc < 0) { ++t.geom; continue; }
          pd.d = -rho * cphi + std::sqrt(disc);
          if (!(pd.d > 1e-3)) { ++t.geom; continue; }
          // Cheap query-independent and joint 1 rejections before the BRT look-up.
          const std::size_t gi = T.offset[c] + k;
          if (T.status[gi] == 1) { ++t.palm; continue; }
          if (T.status[gi] == 2) { ++t.j7; continue; }
          if (!aim_joint1(T.q[gi * n], j1sign, q1_min, q1_max, azB, e.azimuth, rho, pd.d, sphi, cphi,
                          &pd.alpha)) {
            ++t.limit;
            continue;
          }
          if (use_lb && speed_bound(pd.d, dz, ig) > e.speed - mp.min_speed_margin) { ++t.speed; continue; }
          if (!brt_speed(brt, mp, pd.d, dz, gamma, e.speed, &pd.guess)) { ++t.speed; continue; }
          pd.margin = e.speed - pd.guess;
          pend.push_back(pd);
        }
      }
    }
  close_in_margin_order(hh, T, model, flight, mp, query, source, pend, out, t);
  if (out.candidates.empty()) out.reason = no_candidate_reason(B, mp, t);
  return out;
}

}  // namespace throwkit::hedgehog::reference
