#pragma once
// The delay-robust window's small dense problems (private to core/src/planner/; used by
// robust_release.cpp, tested in tests/unit/test_window_lp.cpp): the window LP
// min ||y||_inf s.t. A y = b with A 3 x k, and the object centre's Jdot(qd) qd.
#include <Eigen/Dense>
#include <cmath>

namespace throwkit::planning {

// Jdot(qd) qd of a point on a chain of revolute joints with axes Z (3 x n, world) and point
// Jacobian P (3 x n, columns z_k x (p - o_k)): d P_k / d q_j = z_min(j,k) x P_max(j,k), so
// Jdot qd = sum_jk qd_j qd_k z_min x P_max = sum_k (w_k + w_(k-1)) x P_k qd_k with the partial
// angular velocities w_k = sum_(j<=k) qd_j z_j.
template <class V>
inline Eigen::Vector3d point_jdot_qd(const Eigen::Matrix<double, 3, Eigen::Dynamic>& Z,
                                     const Eigen::Matrix<double, 3, Eigen::Dynamic>& P, const V& qd) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), w_prev = Eigen::Vector3d::Zero();
  for (int k = 0; k < P.cols(); ++k) {
    const Eigen::Vector3d w = w_prev + qd[k] * Z.col(k);
    sum += (w + w_prev).cross(P.col(k)) * qd[k];
    w_prev = w;
  }
  return sum;
}

// min max_i |y_i| subject to A y = b (A: 3 x k), exactly: the LP's optimum lies at a vertex,
// where at least k - 2 entries sit at +-t; enumerate the two free entries and the others' signs
// (a 3x3 solve each) and keep the smallest feasible t. Falls back to the minimum 2-norm solution.
inline Eigen::VectorXd minmax_enumerated(const Eigen::MatrixXd& A, const Eigen::Vector3d& b) {
  const int k = static_cast<int>(A.cols());
  Eigen::VectorXd best = A.completeOrthogonalDecomposition().solve(b);
  double best_t = best.cwiseAbs().maxCoeff();
  Eigen::VectorXd y(k);
  for (int f1 = 0; f1 < k; ++f1)
    for (int f2 = f1 + 1; f2 < k; ++f2)
      for (int mask = 0; mask < (1 << (k - 2)); ++mask) {
        Eigen::Vector3d sum = Eigen::Vector3d::Zero();
        for (int i = 0, bit = 0; i < k; ++i) {
          if (i == f1 || i == f2) continue;
          sum += ((mask >> bit++) & 1 ? 1.0 : -1.0) * A.col(i);
        }
        Eigen::Matrix3d M;
        M << sum, A.col(f1), A.col(f2);
        const double det = M.determinant();
        if (std::abs(det) < 1e-12) continue;
        const Eigen::Vector3d x = M.inverse() * b;
        const double t = x[0];
        if (!(t >= 0) || t >= best_t || std::abs(x[1]) > t * (1 + 1e-9) || std::abs(x[2]) > t * (1 + 1e-9)) continue;
        for (int i = 0, bit = 0; i < k; ++i) {
          if (i == f1) y[i] = x[1];
          else if (i == f2) y[i] = x[2];
          else y[i] = ((mask >> bit++) & 1 ? 1.0 : -1.0) * t;
        }
        if ((A * y - b).norm() > 1e-9 * (1 + b.norm())) continue;
        best = y;
        best_t = t;
      }
  return best;
}

// The same optimum through the LP's dual: max b.l subject to sum_i |a_i.l| <= 1, whose feasible
// set is the polar of the zonotope sum_i [-1, 1] a_i; its vertices are the normals a_i x a_j of
// the zonotope's facets, so t* = max over pairs of |b.n_ij| / sum_l |a_l.n_ij| (k(k-1)/2 ratios
// of k dot products instead of k(k-1)/2 2^(k-2) 3x3 solves). The primal vertex follows from
// complementary slackness: y_l = t* sign(a_l.n) for l != i, j, and the pair from the remaining
// 3 x 2 system. Any degenerate case (another column orthogonal to n, a pair outside [-t*, t*],
// a residual) falls back to the enumeration. `by_dual`: set to whether the dual decided.
inline Eigen::VectorXd minmax(const Eigen::MatrixXd& A, const Eigen::Vector3d& b, bool* by_dual = nullptr) {
  if (by_dual) *by_dual = false;
  const int k = static_cast<int>(A.cols());
  if (k < 3) return minmax_enumerated(A, b);
  Eigen::VectorXd best = A.completeOrthogonalDecomposition().solve(b);
  const double best_t = best.cwiseAbs().maxCoeff();
  double t = -1;
  int bi = -1, bj = -1;
  Eigen::Vector3d bn = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i)
    for (int j = i + 1; j < k; ++j) {
      const Eigen::Vector3d nrm = Eigen::Vector3d(A.col(i)).cross(Eigen::Vector3d(A.col(j)));
      if (!(nrm.squaredNorm() > 1e-24 * A.col(i).squaredNorm() * A.col(j).squaredNorm())) continue;
      double s = 0;
      for (int l = 0; l < k; ++l) s += std::abs(A.col(l).dot(nrm));
      if (!(s > 0)) continue;
      const double r = std::abs(b.dot(nrm)) / s;
      if (r > t) {
        t = r;
        bi = i;
        bj = j;
        bn = b.dot(nrm) >= 0 ? nrm : Eigen::Vector3d(-nrm);
      }
    }
  if (bi < 0) return minmax_enumerated(A, b);
  if (by_dual) *by_dual = true;
  if (!(t < best_t)) return best;
  // Columns in the facet's plane (a_l.n = 0, e.g. coplanar wrist columns) are at +-t with
  // either sign on the optimal facet: each sign pattern is tried (the enumeration takes the first
  // of equal t in its own order; either is an optimum).
  Eigen::VectorXd y(k);
  Eigen::Vector3d rest = b;
  const double amax = A.colwise().norm().maxCoeff(), tiny = 1e-12 * bn.norm() * amax;
  int planar[4], np = 0;
  for (int l = 0; l < k; ++l) {
    if (l == bi || l == bj) continue;
    const double d = A.col(l).dot(bn);
    if (!(std::abs(d) > tiny) && A.col(l).norm() > 1e-9 * amax) {
      if (np == 4) {
        if (by_dual) *by_dual = false;
        return minmax_enumerated(A, b);
      }
      planar[np++] = l;
      continue;
    }
    y[l] = d >= 0 ? t : -t;
    rest -= y[l] * A.col(l);
  }
  Eigen::Matrix<double, 3, 2> M;
  M << A.col(bi), A.col(bj);
  const Eigen::Matrix2d MtM = M.transpose() * M;
  for (int mask = 0; mask < (1 << np); ++mask) {
    Eigen::Vector3d r = rest;
    for (int m = 0; m < np; ++m) {
      y[planar[m]] = (mask >> m) & 1 ? -t : t;
      r -= y[planar[m]] * A.col(planar[m]);
    }
    const Eigen::Vector2d x = MtM.ldlt().solve(M.transpose() * r);
    y[bi] = x[0];
    y[bj] = x[1];
    if (x.allFinite() && std::abs(x[0]) <= t * (1 + 1e-9) && std::abs(x[1]) <= t * (1 + 1e-9) &&
        (A * y - b).norm() <= 1e-9 * (1 + b.norm()))
      return y;
  }
  if (by_dual) *by_dual = false;
  return minmax_enumerated(A, b);
}

}  // namespace throwkit::planning
