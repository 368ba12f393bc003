// Direct-transcription minimum-time trajectory with NLopt SLSQP (see mpc.hpp).
#include "throwkit_mpc/mpc.hpp"

#include <nlopt.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <vector>

#include "throwkit_otg/otg.hpp"
#include "throwkit_otg/otg_trajectory.hpp"
#include "throwkit/error.hpp"
#include "throwkit/verifier.hpp"

namespace throwkit::mpc {

namespace {

std::string num(double v) {
  std::ostringstream o;
  o.precision(6);
  o << v;
  return o.str();
}

// ------------------------------------------------------------------ the transcribed problem
struct Nlp {
  // sizes
  int n = 0;   // DoFs (arm [+ base])
  int na = 0;  // arm joints (torque, kinematics)
  int N = 0;   // intervals
  int nvar = 0;
  // data
  const RobotModel* robot = nullptr;
  double payload = 0, min_height = 0, T_ref = 1;
  bool pos = false, torque = false, height = false, cart = false;
  std::vector<double> V, A, J, qc, qr;  // limits (with margins); position centre / half range
  std::vector<double> tau_lim;          // torque limits with margin
  double vcart = 0;
  std::vector<double> s0, sT;  // [i*3 + c]
  // node states and their h-derivatives: [(k*n + i)*3 + c], k = 0..N
  std::vector<double> S, Sh;
  double h = 0;
  std::vector<double> xlast;
  int evals = 0;
  int m_ineq = 0, m_eq = 0;
  // sample points for torque/height/Cartesian: (interval, fraction)
  std::vector<std::pair<int, double>> points;
  // scratch for one sample point: value and gradient per DoF (p, v, a), gw over m = 0..N-1, gh
  std::vector<double> pv, gw, gh;  // pv[i*3+c], gw[(i*3+c)*N + m], gh[i*3+c]
  RobotWorkspace ws;
  Eigen::VectorXd q, qd, qdd, tau0, tau1, qp;
  Eigen::MatrixXd Tq, Tv, M;
  Eigen::Matrix<double, 6, Eigen::Dynamic> Jac;

  explicit Nlp(const RobotModel& r) : ws(r) {}

  int wi(int k, int i) const { return k * n + i; }

  void update(const double* x) {
    if (!xlast.empty() && std::equal(xlast.begin(), xlast.end(), x)) return;
    xlast.assign(x, x + nvar);
    h = x[nvar - 1];
    for (int i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        S[i * 3 + c] = s0[i * 3 + c];
        Sh[i * 3 + c] = 0;
      }
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < n; ++i) {
        const double u = J[i] * x[wi(k, i)];
        const double* s = &S[(k * n + i) * 3];
        const double* d = &Sh[(k * n + i) * 3];
        double* s1 = &S[((k + 1) * n + i) * 3];
        double* d1 = &Sh[((k + 1) * n + i) * 3];
        s1[0] = s[0] + h * (s[1] + h * (0.5 * s[2] + h * u / 6.0));
        s1[1] = s[1] + h * (s[2] + 0.5 * h * u);
        s1[2] = s[2] + h * u;
        // d/dh of the step (state part through d, explicit part through h)
        d1[0] = d[0] + h * d[1] + 0.5 * h * h * d[2] + s[1] + h * s[2] + 0.5 * h * h * u;
        d1[1] = d[1] + h * d[2] + s[2] + h * u;
        d1[2] = d[2] + u;
      }
  }

  /// State of DoF i at fraction alpha of interval k and its gradient (into pv/gw/gh slot i).
  void point(const double* x, int i, int k, double alpha) {
    const double tau = alpha * h;
    const double u = J[i] * x[wi(k, i)];
    const double* s = &S[(k * n + i) * 3];
    const double* d = &Sh[(k * n + i) * 3];
    double* val = &pv[i * 3];
    val[0] = s[0] + tau * (s[1] + tau * (0.5 * s[2] + tau * u / 6.0));
    val[1] = s[1] + tau * (s[2] + 0.5 * tau * u);
    val[2] = s[2] + tau * u;
    double* g0 = &gw[(i * 3 + 0) * N];
    double* g1 = &gw[(i * 3 + 1) * N];
    double* g2 = &gw[(i * 3 + 2) * N];
    const double h2 = h * h, h3 = h2 * h;
    for (int m = 0; m < k; ++m) {
      const double c = k - 1 - m;
      const double dp = J[i] * h3 * (1 + 3 * c + 3 * c * c) / 6.0;
      const double dv = J[i] * h2 * (1 + 2 * c) / 2.0;
      const double da = J[i] * h;
      g0[m] = dp + dv * tau + 0.5 * da * tau * tau;
      g1[m] = dv + da * tau;
      g2[m] = da;
    }
    g0[k] = J[i] * tau * tau * tau / 6.0;
    g1[k] = J[i] * tau * tau / 2.0;
    g2[k] = J[i] * tau;
    for (int m = k + 1; m < N; ++m) g0[m] = g1[m] = g2[m] = 0;
    gh[i * 3 + 0] = d[0] + d[1] * tau + 0.5 * d[2] * tau * tau + alpha * (s[1] + s[2] * tau + 0.5 * u * tau * tau);
    gh[i * 3 + 1] = d[1] + d[2] * tau + alpha * (s[2] + u * tau);
    gh[i * 3 + 2] = d[2] + alpha * u;
  }

  /// Writes a constraint row that is a linear combination sum_c coef[c] * d(component c of DoF i)
  /// plus extra_h * 1 in the h column (row already zeroed).
  void row_add(double* grow, int i, const double coef[3], double extra_h = 0) const {
    for (int m = 0; m < N; ++m) {
      double g = 0;
      for (int c = 0; c < 3; ++c) g += coef[c] * gw[(i * 3 + c) * N + m];
      grow[wi(m, i)] += g;
    }
    double gH = extra_h;
    for (int c = 0; c < 3; ++c) gH += coef[c] * gh[i * 3 + c];
    grow[nvar - 1] += gH;
  }

  int count_ineq() const {
    int m = 0;
    for (int k = 0; k < N; ++k) m += n * (1 + (k + 1 < N ? 2 : 0) + (pos ? 2 + (k + 1 < N ? 1 : 0) : 0));
    return m + per_point() * static_cast<int>(points.size());
  }

  double cb_seconds = 0;
  // Constraint generation: the full rows are evaluated into full_res/full_grad, and only the
  // selected ones (near-active or violated) are handed to SLSQP, whose subproblem cost grows with
  // the number of rows. After a solve the excluded rows are re-checked and added if needed.
  std::vector<double> full_res, full_grad;
  std::vector<int> sel;
  std::vector<char> in_sel;
  void ineq_selected(double* res, const double* x, double* grad) {
    ineq(full_res.data(), x, grad ? full_grad.data() : nullptr, false);
    for (size_t r = 0; r < sel.size(); ++r) {
      res[r] = full_res[static_cast<size_t>(sel[r])];
      if (grad)
        std::copy_n(full_grad.data() + static_cast<size_t>(sel[r]) * nvar, nvar,
                    grad + r * static_cast<size_t>(nvar));
    }
  }
  /// Adds every row with value > -slack; returns the largest value among rows not yet selected.
  double select(const double* x, double slack) {
    ineq(full_res.data(), x, nullptr, true);
    double worst = -1e300;
    for (int r = 0; r < m_ineq; ++r)
      if (!in_sel[static_cast<size_t>(r)]) {
        worst = std::max(worst, full_res[static_cast<size_t>(r)]);
        if (full_res[static_cast<size_t>(r)] > -slack) {
          in_sel[static_cast<size_t>(r)] = 1;
          sel.push_back(r);
        }
      }
    // sample points with at least one selected row are evaluated during the solve
    point_needed.assign(points.size(), 0);
    for (size_t p = 0; p < points.size(); ++p)
      for (int r = point_row[p]; r < point_row[p] + per_point(); ++r)
        if (in_sel[static_cast<size_t>(r)]) point_needed[p] = 1;
    return worst;
  }
  std::vector<int> point_row;       // first row of each sample point
  std::vector<char> point_needed;   // evaluate this point during the solve
  int per_point() const { return (torque ? na : 0) + (height ? na + 1 : 0) + (cart ? 1 : 0); }
  /// All rows (all = true) or the kinematic rows and the needed sample points only.
  void ineq(double* res, const double* x, double* grad, bool all) {
    const auto tcb = std::chrono::steady_clock::now();
    struct Acc {
      double& s;
      std::chrono::steady_clock::time_point t;
      ~Acc() { s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count(); }
    } acc{cb_seconds, tcb};
    update(x);
    if (grad) std::fill(grad, grad + static_cast<size_t>(m_ineq) * nvar, 0.0);
    int r = kinematic_rows(res, x, grad);
    // Sample points: torque, height, Cartesian speed.
    point_row.resize(points.size());
    for (size_t pi = 0; pi < points.size(); ++pi) {
      const auto [k, alpha] = points[pi];
      point_row[pi] = r;
      if (!all && !point_needed[pi]) {
        r += per_point();
        continue;
      }
      r = point_rows(res, x, grad, k, alpha, r);
    }
  }

  /// Row r: (val / L)^2 - 1 <= 0, val a linear combination coef of DoF i's (p, v, a) plus
  /// (extra_h + dval_dh_extra) in its h-derivative. Returns the next row.
  int sym_row(double* res, double* grad, int r, double val, double L, int i, const double coef[3],
              double extra_h, double dval_dh_extra) const {
    // d = 2 val / L^2 * dval
    res[r] = (val / L) * (val / L) - 1.0;
    if (grad) {
      const double f = 2.0 * val / (L * L);
      const double c2[3] = {coef[0] * f, coef[1] * f, coef[2] * f};
      row_add(grad + static_cast<size_t>(r) * nvar, i, c2, (extra_h + dval_dh_extra) * f);
    }
    return r + 1;
  }

  /// Kinematic rows from row 0: per interval, the Bezier control points and the interior node
  /// values. Returns the number of rows written.
  int kinematic_rows(double* res, const double* x, double* grad) {
    int r = 0;
    double node0[3], node1[3];
    for (int k = 0; k < N; ++k)
      for (int i = 0; i < n; ++i) {
        // node k (alpha 0): value and gradient in slot i, copy values
        point(x, i, k, 0.0);
        std::copy(&pv[i * 3], &pv[i * 3] + 3, node0);
        // velocity middle control point v_k + a_k h / 2
        {
          const double val = node0[1] + 0.5 * node0[2] * h;
          const double coef[3] = {0, 1, 0.5 * h};
          r = sym_row(res, grad, r, val, V[i], i, coef, 0.5 * node0[2], 0);
        }
        if (pos) {
          const double val = node0[0] + node0[1] * h / 3.0 - qc[i];  // P1
          const double coef[3] = {1, h / 3.0, 0};
          r = sym_row(res, grad, r, val, qr[i], i, coef, node0[1] / 3.0, 0);
        }
        point(x, i, k, 1.0);  // node k+1
        std::copy(&pv[i * 3], &pv[i * 3] + 3, node1);
        if (pos) {
          const double val = node1[0] - node1[1] * h / 3.0 - qc[i];  // P2
          const double coef[3] = {1, -h / 3.0, 0};
          r = sym_row(res, grad, r, val, qr[i], i, coef, -node1[1] / 3.0, 0);
        }
        if (k + 1 < N) {
          const double ca[3] = {0, 0, 1}, cv[3] = {0, 1, 0}, cp[3] = {1, 0, 0};
          r = sym_row(res, grad, r, node1[2], A[i], i, ca, 0, 0);
          r = sym_row(res, grad, r, node1[1], V[i], i, cv, 0, 0);
          if (pos) r = sym_row(res, grad, r, node1[0] - qc[i], qr[i], i, cp, 0, 0);
        }
      }
    return r;
  }

  /// The rows of the sample point at fraction alpha of interval k, from row r: torque, height,
  /// Cartesian speed (as enabled). Returns the next row.
  int point_rows(double* res, const double* x, double* grad, int k, double alpha, int r) {
    for (int i = 0; i < n; ++i) point(x, i, k, alpha);
    for (int i = 0; i < na; ++i) {
      q[i] = pv[i * 3];
      qd[i] = pv[i * 3 + 1];
      qdd[i] = pv[i * 3 + 2];
    }
    if (torque) r = torque_rows(res, grad, r);
    if (height || cart) {
      jacobian(*robot, ws, q, Jac);
      if (height) r = height_rows(res, grad, r);
      if (cart) r = cartesian_row(res, grad, r);
    }
    return r;
  }

  /// (tau_j / limit_j)^2 - 1 <= 0 per arm joint at (q, qd, qdd); gradients by forward
  /// differences in q and qd, exactly (unit accelerations) in qdd.
  int torque_rows(double* res, double* grad, int r) {
    inverse_dynamics(*robot, ws, q, qd, qdd, tau0, payload);
    if (grad) {
      const double eps = 1e-6;
      for (int j = 0; j < na; ++j) {
        qp = q;
        qp[j] += eps;
        inverse_dynamics(*robot, ws, qp, qd, qdd, tau1, payload);
        Tq.col(j) = (tau1 - tau0) / eps;
        qp = qd;
        qp[j] += eps;
        inverse_dynamics(*robot, ws, q, qp, qdd, tau1, payload);
        Tv.col(j) = (tau1 - tau0) / eps;
        qp = qdd;
        qp[j] += 1.0;
        inverse_dynamics(*robot, ws, q, qd, qp, tau1, payload);
        M.col(j) = tau1 - tau0;  // exact: torque is affine in qdd
      }
    }
    for (int j = 0; j < na; ++j) {
      const double L = tau_lim[j];
      res[r] = (tau0[j] / L) * (tau0[j] / L) - 1.0;
      if (grad) {
        const double f = 2.0 * tau0[j] / (L * L);
        double* grow = grad + static_cast<size_t>(r) * nvar;
        for (int i = 0; i < na; ++i) {
          const double coef[3] = {f * Tq(j, i), f * Tv(j, i), f * M(j, i)};
          row_add(grow, i, coef);
        }
      }
      ++r;
    }
    return r;
  }

  /// (min_height - z) / 0.25 m <= 0 for every body origin and the tool (forward kinematics in ws
  /// at q); analytic gradients from the joint axes.
  int height_rows(double* res, double* grad, int r) const {
    const double sc = 0.25;  // m, row scaling
    for (int b = 0; b <= na; ++b) {
      const Eigen::Vector3d pb =
          b < na ? ws.body_pose[static_cast<size_t>(b)].translation() : ws.tool.translation();
      res[r] = (min_height - pb.z()) / sc;
      if (grad) {
        double* grow = grad + static_cast<size_t>(r) * nvar;
        for (int j = 0; j < std::min(b, na); ++j) {
          const auto& P = ws.body_pose[static_cast<size_t>(j)];
          const Eigen::Vector3d zj = P.linear() * robot->bodies[static_cast<size_t>(j)].axis;
          const double dz = zj.cross(pb - P.translation()).z();
          const double coef[3] = {-dz / sc, 0, 0};
          row_add(grow, j, coef);
        }
      }
      ++r;
    }
    return r;
  }

  /// |v_tool|^2 / vcart^2 - 1 <= 0 (Jac at q; the base velocity added for a mobile base);
  /// exact gradient in qd, forward differences of J(q) qd in q.
  int cartesian_row(double* res, double* grad, int r) {
    Eigen::Vector3d v = Jac.topRows<3>() * qd;
    if (n == na + 2) {
      v.x() += pv[na * 3 + 1];
      v.y() += pv[(na + 1) * 3 + 1];
    }
    const double L2 = vcart * vcart;
    res[r] = v.squaredNorm() / L2 - 1.0;
    if (grad) {
      double* grow = grad + static_cast<size_t>(r) * nvar;
      // d/dqd
      for (int i = 0; i < na; ++i) {
        const double coef[3] = {0, 2.0 * v.dot(Jac.col(i).head<3>()) / L2, 0};
        row_add(grow, i, coef);
      }
      if (n == na + 2)
        for (int b = 0; b < 2; ++b) {
          const double coef[3] = {0, 2.0 * v[b] / L2, 0};
          row_add(grow, na + b, coef);
        }
      // d/dq by forward differences of J(q) qd
      const double eps = 1e-6;
      for (int j = 0; j < na; ++j) {
        qp = q;
        qp[j] += eps;
        jacobian(*robot, ws, qp, Jac);
        Eigen::Vector3d v1 = Jac.topRows<3>() * qd;
        if (n == na + 2) {
          v1.x() += pv[na * 3 + 1];
          v1.y() += pv[(na + 1) * 3 + 1];
        }
        const double coef[3] = {(v1.squaredNorm() - v.squaredNorm()) / eps / L2, 0, 0};
        row_add(grow, j, coef);
      }
    }
    return r + 1;
  }

  void eq(double* res, const double* x, double* grad) {
    update(x);
    if (grad) std::fill(grad, grad + static_cast<size_t>(m_eq) * nvar, 0.0);
    int r = 0;
    for (int i = 0; i < n; ++i) {
      point(x, i, N - 1, 1.0);
      const double scale[3] = {1.0, 1.0 / V[i], 1.0 / A[i]};
      for (int c = 0; c < 3; ++c) {
        res[r] = (pv[i * 3 + c] - sT[i * 3 + c]) * scale[c];
        if (grad) {
          double coef[3] = {0, 0, 0};
          coef[c] = scale[c];
          row_add(grad + static_cast<size_t>(r) * nvar, i, coef);
        }
        ++r;
      }
    }
  }
};

double objective_cb(unsigned nv, const double* x, double* grad, void* data) {
  auto* p = static_cast<Nlp*>(data);
  ++p->evals;
  if (grad) {
    std::fill(grad, grad + nv, 0.0);
    grad[nv - 1] = p->N / p->T_ref;
  }
  return p->N * x[nv - 1] / p->T_ref;
}
void ineq_cb(unsigned, double* res, unsigned, const double* x, double* grad, void* data) {
  static_cast<Nlp*>(data)->ineq_selected(res, x, grad);
}
void eq_cb(unsigned, double* res, unsigned, const double* x, double* grad, void* data) {
  static_cast<Nlp*>(data)->eq(res, x, grad);
}

/// Minimum-norm jerk correction at fixed h so that DoF i ends exactly at its target.
void fix_endpoint(const Nlp& P, std::vector<double>& x) {
  const double h = x[P.nvar - 1];
  for (int i = 0; i < P.n; ++i) {
    otg::State s{P.s0[i * 3], P.s0[i * 3 + 1], P.s0[i * 3 + 2]};
    for (int k = 0; k < P.N; ++k) s = otg::step(s, P.J[i] * x[P.wi(k, i)], h);
    Eigen::Vector3d r(P.sT[i * 3] - s.p, P.sT[i * 3 + 1] - s.v, P.sT[i * 3 + 2] - s.a);
    Eigen::Matrix3Xd G(3, P.N);
    for (int m = 0; m < P.N; ++m) {
      const double c = P.N - 1 - m;
      G(0, m) = h * h * h * (1 + 3 * c + 3 * c * c) / 6.0;
      G(1, m) = h * h * (1 + 2 * c) / 2.0;
      G(2, m) = h;
    }
    const Eigen::Vector3d lam = (G * G.transpose()).ldlt().solve(r);
    const Eigen::VectorXd du = G.transpose() * lam;
    for (int m = 0; m < P.N; ++m) x[P.wi(m, i)] += du[m] / P.J[i];
  }
}

/// The grid trajectory of x: N constant-jerk intervals of duration h per DoF.
Trajectory build(const Nlp& P, const std::vector<double>& x) {
  const double h = x[P.nvar - 1];
  TrajectoryBuilder t(P.n);
  for (int i = 0; i < P.n; ++i) {
    otg::State s{P.s0[i * 3], P.s0[i * 3 + 1], P.s0[i * 3 + 2]};
    for (int k = 0; k < P.N; ++k) {
      const double u = P.J[i] * x[P.wi(k, i)];
      t.append(i, JerkSegment{k * h, h, s.p, s.v, s.a, u});
      s = otg::step(s, u, h);
    }
  }
  t.set_times(P.N * h, P.N * h);
  return t.build();
}

/// The first failure of a trajectory against every limit the MPC promises (empty `what`: none).
struct Check {
  std::string what;                    // for the reason text; empty: passes
  Quantity quantity = Quantity::none;  // what was violated (none: no braking profile at all)
  int dof = -1;                        // the violating DoF, -1 if not about one
  bool no_braking_profile = false;     // no braking tail exists at any scale
  double time = 0;
};

/// The status a generation failing with `c` ends with; `from_solver`: c judges the optimiser's
/// result (a kinematic violation then means it did not converge), else the jerk-limited one.
TrajectoryStatus failure_status(const Check& c, bool from_solver) {
  if (c.no_braking_profile) return TrajectoryStatus::no_profile;
  switch (c.quantity) {
    case Quantity::position: return TrajectoryStatus::position_limits;
    case Quantity::torque:
    case Quantity::cartesian_speed:
    case Quantity::height: return TrajectoryStatus::dynamic_limits;
    default: return from_solver ? TrajectoryStatus::solver_failed : TrajectoryStatus::no_profile;
  }
}

void set_failure(TrajectoryResult& r, TrajectoryStatus status, int dof, Quantity quantity) {
  r.ok = false;
  r.status = status;
  r.failing_dof = dof;
  r.quantity = quantity;
}
void set_failure(TrajectoryResult& r, const Check& c, bool from_solver) {
  set_failure(r, failure_status(c, from_solver), c.dof, c.quantity);
}
void set_ok(TrajectoryResult& r) {
  r.ok = true;
  r.status = TrajectoryStatus::ok;
  r.failing_dof = -1;
  r.quantity = Quantity::none;
}

}  // namespace

std::string check_height(const Trajectory& traj, const RobotModel& robot, double min_height,
                         double dt) {
  const int na = robot.dof();
  RobotWorkspace ws(robot);
  Eigen::VectorXd q(traj.dofs()), qd(traj.dofs()), qdd(traj.dofs());
  const double T = traj.duration();
  const int steps = static_cast<int>(std::ceil(T / dt));
  for (int s = 0; s <= steps; ++s) {
    const double t = std::min(T, s * dt);
    traj.sample(t, q, qd, qdd);
    forward_kinematics(robot, ws, q.head(na));
    for (int b = 0; b <= na; ++b) {
      const double z = b < na ? ws.body_pose[static_cast<size_t>(b)].translation().z()
                              : ws.tool.translation().z();
      if (z < min_height - 1e-9)
        return std::string(b < na ? "body '" + robot.bodies[static_cast<size_t>(b)].link + "'"
                                  : std::string("tool")) +
               " origin at z = " + num(z) + " m is below the minimum height " + num(min_height) +
               " m (mounting surface + clearance) at t = " + num(t) + " s";
    }
  }
  return {};
}

bool braking_tail(const JointState& from, const KinematicLimits& limits, double scale,
                  Trajectory& tail) {
  const int n = limits.dofs();
  if (n > kMaxDofs)
    throw Error("trajectory/mpc braking tail: " + std::to_string(n) + " DoFs, at most " +
                std::to_string(kMaxDofs) + " (kMaxDofs, throwkit/dof.hpp)");
  otg::Profile b[kMaxDofs];
  double tb = 0;
  for (int i = 0; i < n; ++i) {
    const otg::Limits l{limits.qd_max[i], limits.qdd_max[i] * scale, limits.qddd_max[i] * scale};
    if (std::abs(from.qdd[i]) > l.a || std::abs(from.qd[i]) > l.v * (1 + 1e-12)) return false;
    otg::brake({from.q[i], from.qd[i], from.qdd[i]}, l, b[i]);
    tb = std::max(tb, b[i].duration());
  }
  TrajectoryBuilder t(n);
  for (int i = 0; i < n; ++i) {
    b[i].start = {from.q[i], from.qd[i], from.qdd[i]};
    otg::append_profile(t, i, b[i], 0);
    const otg::State e = b[i].end();
    const double d = b[i].duration();
    if (tb - d > 1e-15) t.append(i, JerkSegment{d, tb - d, e.p, 0, 0, 0});
    if (b[i].n == 0 && tb <= 1e-15) t.append(i, JerkSegment{0, 0, e.p, 0, 0, 0});
  }
  t.set_times(0, tb);
  tail = t.build();
  return true;
}

namespace {

struct Checker {
  const Problem& prob;
  const KinematicLimits& limits;
  const Options& opt;
  Check run(const Trajectory& t, double offset) const {
    Check c;
    VerifyOptions vo;
    vo.dt = opt.verify_dt;
    vo.payload_mass = prob.payload_mass;
    vo.check_torque = opt.torque_constraint;
    vo.check_cartesian = opt.cartesian_constraint;
    auto take = [&](const Violation& v) {
      c.what = v.message();
      c.quantity = v.quantity;
      c.dof = v.dof;
      c.time = v.time + offset;
    };
    if (auto v = verify_kinematics(t, limits, vo)) {
      take(*v);
      return c;
    }
    if (auto v = verify(t, *prob.robot, vo)) {
      take(*v);
      return c;
    }
    if (opt.height_constraint) {
      std::string h = check_height(t, *prob.robot, prob.min_height, opt.verify_dt);
      if (!h.empty()) {
        c.what = h;
        c.quantity = Quantity::height;
      }
    }
    return c;
  }
  /// Approach + braking tail (scaled down until the tail passes). Returns the failure, if any.
  Check finish(Trajectory& approach, const JointState& target, bool braking) const {
    Check c = run(approach, 0);
    if (!c.what.empty()) {
      c.what += " (before the target)";
      return c;
    }
    if (!braking) return c;
    const double T = approach.target_time();
    Check last;
    for (double scale : {1.0, 0.7, 0.5, 0.35, 0.25, 0.15, 0.1}) {
      Trajectory tail;
      if (!braking_tail(target, limits, scale, tail)) continue;
      // the tail starts at the target state, so it can be checked on its own
      last = run(tail, T);
      if (last.what.empty()) {
        TrajectoryBuilder full(std::move(approach));
        full.append_tail(tail);
        full.set_times(T, full.duration());
        approach = full.build();
        return last;
      }
    }
    last.no_braking_profile = last.what.empty();
    last.what = "braking tail: " + (last.what.empty() ? std::string("no profile") : last.what) +
                " (t from the start; acceleration/jerk scaled down to 0.1 without success)";
    return last;
  }
};

const char* nlopt_name(nlopt_result r) {
  switch (r) {
    case NLOPT_SUCCESS: return "success";
    case NLOPT_STOPVAL_REACHED: return "stopval reached";
    case NLOPT_FTOL_REACHED: return "ftol reached";
    case NLOPT_XTOL_REACHED: return "xtol reached";
    case NLOPT_MAXEVAL_REACHED: return "maximum evaluations reached";
    case NLOPT_MAXTIME_REACHED: return "maximum time reached";
    case NLOPT_FAILURE: return "generic failure";
    case NLOPT_INVALID_ARGS: return "invalid arguments";
    case NLOPT_OUT_OF_MEMORY: return "out of memory";
    case NLOPT_ROUNDOFF_LIMITED: return "roundoff limited";
    case NLOPT_FORCED_STOP: return "forced stop";
    default: return "unknown";
  }
}

/// The robot of `prob` after checking the problem against the limits and options; throws
/// throwkit::Error naming what does not fit.
const RobotModel& checked_robot(const Problem& prob, const KinematicLimits& limits, const Options& opt) {
  if (!prob.robot) throw Error("trajectory/mpc: no robot model (PluginContext.robot is null)");
  const RobotModel& robot = *prob.robot;
  const int n = limits.dofs();
  const int na = robot.dof();
  if (n != na && n != robot.total_dof())
    throw Error("trajectory/mpc: the limits have " + std::to_string(n) + " DoFs; robot '" +
                robot.name + "' has " + std::to_string(na) + " arm joints" +
                (robot.base.present ? " (+2 base DoFs)" : ""));
  if (opt.intervals < 2) throw Error("trajectory/mpc: intervals must be >= 2");
  return robot;
}

/// SLSQP on the transcribed problem from x with constraint generation: after each solve the rows
/// not handed to SLSQP are re-checked, and violated (or near-active) ones are added for another
/// solve (at most 6 rounds). x becomes the last solution NLopt returned without error. Returns
/// the last NLopt result.
nlopt_result solve_with_row_generation(Nlp& P, std::vector<double>& x, const std::vector<double>& lb,
                                       const std::vector<double>& ub, const std::vector<double>& tol_in,
                                       const std::vector<double>& tol_eq, const Options& opt,
                                       double slack, Stats& st) {
  P.xlast.clear();
  P.select(x.data(), slack);
  nlopt_result r = NLOPT_FAILURE;
  for (int round = 0; round < 6; ++round) {
    nlopt_opt o = nlopt_create(NLOPT_LD_SLSQP, static_cast<unsigned>(P.nvar));
    nlopt_set_lower_bounds(o, lb.data());
    nlopt_set_upper_bounds(o, ub.data());
    nlopt_set_min_objective(o, objective_cb, &P);
    if (!P.sel.empty())
      nlopt_add_inequality_mconstraint(o, static_cast<unsigned>(P.sel.size()), ineq_cb, &P,
                                       tol_in.data());
    nlopt_add_equality_mconstraint(o, static_cast<unsigned>(P.m_eq), eq_cb, &P, tol_eq.data());
    nlopt_set_ftol_rel(o, opt.ftol_rel);
    nlopt_set_xtol_rel(o, opt.xtol_rel);
    nlopt_set_maxeval(o, opt.max_evaluations);
    double fval = 0;
    std::vector<double> xt = x;
    r = nlopt_optimize(o, xt.data(), &fval);
    nlopt_destroy(o);
    ++st.solves;
    if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) break;
    x = xt;
    // excluded rows violated at the solution: add them (and the near-active ones), solve again;
    // so also when SLSQP stopped (ftol) at a point that violates its own rows
    const bool missing = P.select(x.data(), slack) > 1e-9;
    double viol = 0;
    for (int sr : P.sel) viol = std::max(viol, P.full_res[static_cast<size_t>(sr)]);
    std::vector<double> e(static_cast<size_t>(P.m_eq));
    P.eq(e.data(), x.data(), nullptr);
    for (double v : e) viol = std::max(viol, std::abs(v));
    if (!missing && viol <= 1e-7) break;
  }
  return r;
}

/// One generate() call: run() is the sequence of stages, one method each (warm start, start
/// check, transcription, initial guess, optimisation with retries, and the result).
class Generation {
 public:
  Generation(const Problem& prob, const TrajectoryRequest& request, const KinematicLimits& limits,
             const Options& opt, Stats& st, std::chrono::steady_clock::time_point t_start)
      : prob_(prob),
        request_(request),
        limits_(limits),
        opt_(opt),
        st_(st),
        t_start_(t_start),
        robot_(checked_robot(prob, limits, opt)),
        n_(limits.dofs()),
        na_(robot_.dof()),
        braking_(opt.braking && request.braking),
        checker_{prob, limits, opt} {
    approach_req_ = request;
    approach_req_.braking = false;
  }

  TrajectoryResult run() {
    if (!warm_start() || !start_admissible()) return finish();
    Nlp P(robot_);
    transcribe(P);
    std::vector<double> x = initial_guess(P);
    optimise(P, x);
    return finish();
  }

 private:
  TrajectoryResult finish() {
    res_.compute_seconds = st_.solve_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start_).count();
    return std::move(res_);
  }

  /// Stage 1: the jerk-limited trajectory to the target, checked with its braking tail. Returns
  /// false when that decides the result: no warm start, a valid one returned unchanged, or a
  /// start equal to the target that violates a limit.
  bool warm_start() {
    warm_ = otg::generate_jerk_limited(approach_req_, limits_, {});
    if (warm_.trajectory.dofs() == 0) {
      set_failure(res_, warm_.status, warm_.failing_dof, warm_.quantity);
      res_.reason = "no jerk-limited warm start: " + warm_.reason;
      return false;
    }
    T0_ = warm_.trajectory.target_time();
    st_.warm_duration = T0_;
    warm_full_ = warm_.trajectory;
    Check wc = checker_.finish(warm_full_, request_.target, braking_);
    st_.warm_valid = wc.what.empty();
    st_.warm_violation = wc.what;
    if (st_.warm_valid && !opt_.always_optimize) {
      set_ok(res_);
      res_.trajectory = std::move(warm_full_);
      res_.reason =
          "note: the jerk-limited warm start already satisfies every constraint; it is time-optimal "
          "under the kinematic limits, so the MPC cannot shorten it and returns it unchanged";
      st_.returned_warm = true;
      return false;
    }
    if (T0_ <= 0) {
      set_failure(res_, wc, false);
      res_.reason = "trajectory/mpc: start equals target but the state violates: " + wc.what;
      return false;
    }
    return true;
  }

  /// Stage 2: the start state itself must be admissible for the path constraints to be
  /// satisfiable (height). Returns false, with the result set, if it is not.
  bool start_admissible() {
    if (!opt_.height_constraint) return true;
    TrajectoryBuilder still(n_);
    for (int i = 0; i < n_; ++i) still.append(i, JerkSegment{0, 0, request_.start.q[i], 0, 0, 0});
    const std::string h = check_height(still.build(), robot_, prob_.min_height, 1.0);
    if (h.empty()) return true;
    set_failure(res_, TrajectoryStatus::dynamic_limits, -1, Quantity::height);
    res_.reason = "trajectory/mpc: start configuration violates the height constraint: " + h;
    return false;
  }

  /// Stage 3: the transcribed problem (sizes, limits with margins, boundary states, sample
  /// points, buffers).
  void transcribe(Nlp& P) const {
    const int n = n_, na = na_;
    P.n = n;
    P.na = na;
    P.N = opt_.intervals;
    P.nvar = n * P.N + 1;
    P.robot = &robot_;
    P.payload = prob_.payload_mass;
    P.min_height = prob_.min_height + opt_.height_margin;
    P.T_ref = T0_;
    P.pos = limits_.q_min.size() == n && limits_.q_max.size() == n;
    P.torque = opt_.torque_constraint && robot_.limits.tau_max.size() == na;
    P.height = opt_.height_constraint;
    P.cart = opt_.cartesian_constraint && robot_.cartesian.max_speed > 0;
    const double km = 1.0 - opt_.kinematic_margin;
    P.V.resize(n);
    P.A.resize(n);
    P.J.resize(n);
    P.qc.resize(n);
    P.qr.resize(n);
    for (int i = 0; i < n; ++i) {
      P.V[i] = limits_.qd_max[i] * km;
      P.A[i] = limits_.qdd_max[i] * km;
      P.J[i] = limits_.qddd_max[i] * km;
      if (P.pos) {
        P.qc[i] = 0.5 * (limits_.q_min[i] + limits_.q_max[i]);
        P.qr[i] = 0.5 * (limits_.q_max[i] - limits_.q_min[i]) * km;
      }
    }
    P.tau_lim.resize(na);
    P.s0.resize(3 * n);
    P.sT.resize(3 * n);
    for (int i = 0; i < n; ++i) {
      P.s0[i * 3] = request_.start.q[i];
      P.s0[i * 3 + 1] = request_.start.qd[i];
      P.s0[i * 3 + 2] = request_.start.qdd[i];
      P.sT[i * 3] = request_.target.q[i];
      P.sT[i * 3 + 1] = request_.target.qd[i];
      P.sT[i * 3 + 2] = request_.target.qdd[i];
    }
    P.S.assign(static_cast<size_t>(3 * n * (P.N + 1)), 0.0);
    P.Sh = P.S;
    for (int k = 0; k < P.N; ++k) {
      if (k > 0) P.points.emplace_back(k - 1, 1.0);  // node k
      P.points.emplace_back(k, 0.5);                 // midpoint of interval k
    }
    P.pv.assign(static_cast<size_t>(3 * n), 0.0);
    P.gw.assign(static_cast<size_t>(3 * n * P.N), 0.0);
    P.gh.assign(static_cast<size_t>(3 * n), 0.0);
    P.q.resize(na);
    P.qd.resize(na);
    P.qdd.resize(na);
    P.tau0.resize(na);
    P.tau1.resize(na);
    P.qp.resize(na);
    P.Tq.resize(na, na);
    P.Tv.resize(na, na);
    P.M.resize(na, na);
    P.Jac.resize(6, na);
    P.m_ineq = P.count_ineq();
    P.m_eq = 3 * n;
    P.full_res.assign(static_cast<size_t>(P.m_ineq), 0.0);
    P.full_grad.assign(static_cast<size_t>(P.m_ineq) * P.nvar, 0.0);
    P.in_sel.assign(static_cast<size_t>(P.m_ineq), 0);
  }

  /// Stage 4: the warm start resampled on the grid: mean jerk per interval, then the exact
  /// endpoint correction. The grid cannot follow the OTG's switching times, so the resampled
  /// profile is taken from the OTG with acceleration and jerk scaled by warm_scale, which leaves
  /// room for the resampling error (the unscaled one if that has no profile).
  std::vector<double> initial_guess(const Nlp& P) const {
    const int n = n_;
    std::vector<double> x(static_cast<size_t>(P.nvar));
    otg::GenerateOptions go;
    go.acceleration_scale = go.jerk_scale = opt_.warm_scale;
    TrajectoryResult ws = otg::generate_jerk_limited(approach_req_, limits_, go);
    const Trajectory& src = ws.trajectory.dofs() ? ws.trajectory : warm_.trajectory;
    const double Ts = src.target_time() > 0 ? src.target_time() : T0_;
    const double h0 = Ts / P.N;
    Eigen::VectorXd q(n), qd(n), a0(n), a1(n);
    src.sample(0, q, qd, a0);
    for (int k = 0; k < P.N; ++k) {
      src.sample((k + 1) * h0, q, qd, a1);
      for (int i = 0; i < n; ++i) x[P.wi(k, i)] = std::clamp((a1[i] - a0[i]) / h0 / P.J[i], -1.0, 1.0);
      a0 = a1;
    }
    x[P.nvar - 1] = h0;
    fix_endpoint(P, x);
    for (int k = 0; k < P.nvar - 1; ++k) x[k] = std::clamp(x[k], -1.0, 1.0);
    return x;
  }

  /// Stage 5: SLSQP from x, its result checked densely with the braking tail; after a torque,
  /// Cartesian-speed or height violation the sample-point margin of what failed is widened and
  /// the problem solved again from there (opt.retries times). Sets the result either way.
  void optimise(Nlp& P, std::vector<double>& x) {
    std::vector<double> lb(static_cast<size_t>(P.nvar), -1.0), ub(static_cast<size_t>(P.nvar), 1.0);
    // The OTG duration is the minimum time under the kinematic limits alone (synchronised,
    // blocked intervals respected), so no grid trajectory can be shorter: a sound lower bound on
    // h that also keeps SLSQP from collapsing h while excluded rows are not yet seen.
    lb.back() = T0_ / P.N * (1 - 1e-9);
    ub.back() = std::max(10.0 * T0_ / P.N, 0.5);
    std::vector<double> tol_in(static_cast<size_t>(P.m_ineq), 1e-9), tol_eq(static_cast<size_t>(P.m_eq), 1e-10);
    const double slack = opt_.screen_slack > 0 ? opt_.screen_slack : 1e300;

    st_.optimized = true;
    double torque_margin = opt_.torque_margin, cart_margin = opt_.cartesian_margin;
    std::string last_fail = "not solved";
    Check last_check;  // the last result's failure, when solver_error is false
    bool solver_error = true;
    for (int attempt = 0; attempt <= opt_.retries; ++attempt) {
      for (int j = 0; j < na_ && P.torque; ++j) P.tau_lim[j] = robot_.limits.tau_max[j] * (1.0 - torque_margin);
      P.vcart = robot_.cartesian.max_speed * (1.0 - cart_margin);
      const nlopt_result r = solve_with_row_generation(P, x, lb, ub, tol_in, tol_eq, opt_, slack, st_);
      st_.nlopt_result = static_cast<int>(r);
      st_.constraints = static_cast<int>(P.sel.size());
      if (r < 0 && r != NLOPT_ROUNDOFF_LIMITED) {
        last_fail = std::string("NLopt SLSQP failed (") + nlopt_name(r) + ")";
        solver_error = true;
        break;
      }
      std::vector<double> xs = x;
      fix_endpoint(P, xs);
      Trajectory traj = build(P, xs);
      Check c = checker_.finish(traj, request_.target, braking_);
      if (c.what.empty()) {
        accept(P, std::move(traj));
        return;
      }
      last_fail = std::string("SLSQP (") + nlopt_name(r) + ", " + std::to_string(P.evals) +
                  " evaluations) result violates " + c.what;
      last_check = c;
      solver_error = false;
      // widen the sample-point margin of what failed and solve again from here
      if (c.quantity == Quantity::torque)
        torque_margin = std::min(0.5, 2 * torque_margin + 0.01);
      else if (c.quantity == Quantity::cartesian_speed)
        cart_margin = std::min(0.5, 2 * cart_margin + 0.01);
      else if (c.quantity == Quantity::height)
        P.min_height += std::max(opt_.height_margin, 0.005);
      else
        break;  // kinematic or braking failures: a margin does not help
    }
    give_up(P, last_fail, last_check, solver_error);
  }

  /// Stage 6a: a valid optimised trajectory; never longer than a valid warm start.
  void accept(const Nlp& P, Trajectory traj) {
    st_.mpc_duration = traj.target_time();
    std::ostringstream note;
    note.precision(6);
    if (st_.warm_valid && traj.target_time() >= T0_) {
      set_ok(res_);
      res_.trajectory = std::move(warm_full_);
      st_.returned_warm = true;
      note << "note: the MPC (" << traj.target_time() << " s) did not improve the valid "
           << "jerk-limited warm start (" << T0_ << " s); returning the warm start";
    } else {
      set_ok(res_);
      res_.trajectory = std::move(traj);
      if (!st_.warm_valid)
        note << "repaired the jerk-limited warm start (" << T0_ << " s; " << st_.warm_violation
             << "): " << st_.mpc_duration << " s";
    }
    res_.reason = note.str();
    st_.evaluations = P.evals;
    st_.callback_seconds = P.cb_seconds;
  }

  /// Stage 6b: no valid optimised trajectory: the valid warm start if there is one, else the
  /// failure of the last attempt (solver_error: NLopt itself failed).
  void give_up(const Nlp& P, const std::string& last_fail, const Check& last_check, bool solver_error) {
    st_.evaluations = P.evals;
    st_.callback_seconds = P.cb_seconds;
    if (st_.warm_valid) {
      set_ok(res_);
      res_.trajectory = std::move(warm_full_);
      st_.returned_warm = true;
      res_.reason = "note: the MPC could not improve the valid jerk-limited warm start (" + last_fail +
                    "); returning the warm start";
      return;
    }
    if (solver_error)
      set_failure(res_, TrajectoryStatus::solver_failed, -1, Quantity::none);
    else
      set_failure(res_, last_check, true);
    res_.reason = "trajectory/mpc could not repair the jerk-limited warm start (" + num(T0_) +
                  " s; " + st_.warm_violation + "): " + last_fail;
  }

  const Problem& prob_;
  const TrajectoryRequest& request_;
  const KinematicLimits& limits_;
  const Options& opt_;
  Stats& st_;
  const std::chrono::steady_clock::time_point t_start_;
  const RobotModel& robot_;
  const int n_, na_;
  const bool braking_;
  const Checker checker_;
  TrajectoryRequest approach_req_;
  TrajectoryResult warm_;    // the jerk-limited approach (no braking tail)
  Trajectory warm_full_;     // warm_ with the braking tail the checks added
  double T0_ = 0;            // warm start's time to the target (s)
  TrajectoryResult res_;
};

}  // namespace

TrajectoryResult generate(const Problem& prob, const TrajectoryRequest& request,
                          const KinematicLimits& limits, const Options& opt, Stats* stats) {
  const auto t_start = std::chrono::steady_clock::now();
  Stats local;
  Stats& st = stats ? *stats : local;
  st = Stats{};
  return Generation(prob, request, limits, opt, st, t_start).run();
}

}  // namespace throwkit::mpc
