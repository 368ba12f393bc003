// Exact zonotope speeds and feasible joint velocities (see zonotope.hpp for the maths).
#include "throwkit_hedgehog/zonotope.hpp"

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>

#include "throwkit/error.hpp"

namespace throwkit::hedgehog {
namespace {

constexpr int kMax = kMaxGenerators;
using Mat3X = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, kMax>;
using Mat2X = Eigen::Matrix<double, 2, Eigen::Dynamic, 0, 2, kMax>;
using VecX = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;

// Relative tolerances. kRank: a singular value below kRank x the largest counts as zero (the
// answer then differs from the exact one by about that ratio). kPlane: a generator whose angle
// to a facet plane is below this lies in the plane.
constexpr double kRank = 1e-10;
constexpr double kPlane = 1e-10;

void check_sizes(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& G,
                 const Eigen::Ref<const Eigen::VectorXd>& lim) {
  if (G.cols() > kMax)
    throw Error("hedgehog zonotope: " + std::to_string(G.cols()) + " generators, at most " +
                std::to_string(kMax) + " supported");
  if (lim.size() != G.cols())
    throw Error("hedgehog zonotope: " + std::to_string(lim.size()) + " limits for " +
                std::to_string(G.cols()) + " generators");
}

inline double sgn(double x) { return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0); }

// Support function h(n) = sum_k lim_k |n . G_k|.
template <class M, class N>
double support(const M& G, const Eigen::Ref<const Eigen::VectorXd>& lim, const N& n) {
  double h = 0;
  for (int k = 0; k < G.cols(); ++k) h += lim[k] * std::abs(n.dot(G.col(k)));
  return h;
}
template <class M, class N>
double support(const M& G, const VecX& lim, const N& n) {
  double h = 0;
  for (int k = 0; k < G.cols(); ++k) h += lim[k] * std::abs(n.dot(G.col(k)));
  return h;
}

// ---- 2-D zonogon ----------------------------------------------------------------------------
inline Eigen::Vector2d perp(const Eigen::Vector2d& g) { return {-g.y(), g.x()}; }

// s* along the unit 2-vector u of the zonogon {g t : |t| <= lim}; edge normals perp(g_k).
// Returns +inf if no edge normal meets u (all generators parallel to u: the 1-D case).
double zonogon_speed(const Mat2X& g, const VecX& lim, const Eigen::Vector2d& u, int* arg = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < g.cols(); ++k) {
    Eigen::Vector2d n = perp(g.col(k));
    if (n.squaredNorm() == 0) continue;
    double d = std::abs(n.dot(u));
    if (d <= 1e-300) continue;
    double r = support(g, lim, n) / d;
    if (r < best) {
      best = r;
      if (arg) *arg = k;
    }
  }
  return best;
}

// Joint velocities of a set of parallel generators (1-D problem) realising the scalar c along e.
void realise_line(const Mat2X& g, const VecX& lim, const Eigen::Vector2d& e, double c,
                  const bool* in_set, VecX& t) {
  double denom = 0;
  for (int l = 0; l < g.cols(); ++l)
    if (in_set[l]) denom += lim[l] * std::abs(e.dot(g.col(l)));
  double f = denom > 0 ? c / denom : 0.0;
  for (int l = 0; l < g.cols(); ++l)
    if (in_set[l]) t[l] = sgn(e.dot(g.col(l))) * lim[l] * f;
}

// A point w of the zonogon (possibly interior): t with g t = w, |t| <= lim.
void realise_2d(const Mat2X& g, const VecX& lim, const Eigen::Vector2d& w, VecX& t) {
  const int m = static_cast<int>(g.cols());
  t.setZero(m);
  double scale = 0;
  for (int k = 0; k < m; ++k) scale = std::max(scale, lim[k] * g.col(k).norm());
  double wn = w.norm();
  if (wn <= 1e-300 || scale == 0) return;
  Eigen::Vector2d u = w / wn;
  int k0 = -1;
  double s2 = zonogon_speed(g, lim, u, &k0);
  bool in_set[kMax];
  if (k0 < 0) {  // every generator parallel to u: a line
    for (int l = 0; l < m; ++l) in_set[l] = g.col(l).squaredNorm() > 0;
    realise_line(g, lim, u, wn, in_set, t);
    return;
  }
  Eigen::Vector2d n = perp(g.col(k0));
  if (n.dot(u) < 0) n = -n;
  Eigen::Vector2d wb = s2 * u;
  for (int l = 0; l < m; ++l) {
    double a = n.dot(g.col(l));
    in_set[l] = std::abs(a) <= kPlane * n.norm() * g.col(l).norm();
    if (!in_set[l]) {
      t[l] = lim[l] * sgn(a);
      wb -= g.col(l) * t[l];
    }
  }
  Eigen::Vector2d e = g.col(k0).normalized();
  realise_line(g, lim, e, e.dot(wb), in_set, t);
  t *= wn / s2;
}

// Orthonormal e1, e2 spanning the plane normal to unit n.
void plane_basis(const Eigen::Vector3d& n, Eigen::Vector3d& e1, Eigen::Vector3d& e2) {
  Eigen::Vector3d a = std::abs(n.x()) < 0.6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  e1 = (a - n * n.dot(a)).normalized();
  e2 = n.cross(e1);
}

struct Rank {
  int r = 0;
  Eigen::Matrix3d U;  // left singular vectors, columns by decreasing singular value
};

Rank rank_from(const Eigen::JacobiSVD<Mat3X>& svd) {
  Rank out;
  const auto& s = svd.singularValues();
  out.U = svd.matrixU();
  if (s.size() == 0 || s[0] == 0) return out;
  out.r = 1;
  for (int i = 1; i < s.size(); ++i)
    if (s[i] > kRank * s[0]) out.r = i + 1;
  return out;
}

Rank rank_of(const Mat3X& G) {
  if (G.cols() == 0) return Rank{};
  Eigen::JacobiSVD<Mat3X> svd(G, Eigen::ComputeFullU);
  return rank_from(svd);
}

// Project G onto the plane spanned by U's first two columns.
Mat2X project(const Mat3X& G, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
  Mat2X g(2, G.cols());
  for (int k = 0; k < G.cols(); ++k) g.col(k) << e1.dot(G.col(k)), e2.dot(G.col(k));
  return g;
}

// Index of the generator pair (i, j), i < j, among the m (m - 1) / 2 pairs.
inline int pair_index(int m, int i, int j) { return i * m - i * (i + 1) / 2 + (j - i - 1); }

// Full-rank 3-D: s*; with `ratio` (m (m - 1) / 2 entries), also every pair's support ratio
// (by pair_index; pairs whose facet normal is zero or orthogonal to u are left unset).
double speed_3d(const Mat3X& G, const VecX& lim, const Eigen::Vector3d& u, double* ratio = nullptr) {
  double best = std::numeric_limits<double>::infinity();
  const int m = static_cast<int>(G.cols());
  for (int i = 0; i < m; ++i)
    for (int j = i + 1; j < m; ++j) {
      Eigen::Vector3d n = G.col(i).cross(G.col(j));
      if (n.squaredNorm() == 0) continue;
      double d = std::abs(n.dot(u));
      if (d == 0) continue;
      double r = support(G, lim, n) / d;
      if (ratio) ratio[pair_index(m, i, j)] = r;
      if (r < best) best = r;
    }
  return best;
}

// Generic s* (any rank).
double speed_any(const Mat3X& G, const VecX& lim, const Eigen::Vector3d& u) {
  Rank rk = rank_of(G);
  if (rk.r == 0) return 0.0;
  if (rk.r == 3) return speed_3d(G, lim, u);
  if (rk.r == 2) {
    Eigen::Vector3d m = rk.U.col(2);
    if (std::abs(m.dot(u)) > kRank) return 0.0;
    Eigen::Vector3d e1 = rk.U.col(0), e2 = rk.U.col(1);
    Mat2X g = project(G, e1, e2);
    Eigen::Vector2d u2(e1.dot(u), e2.dot(u));
    u2.normalize();
    double s = zonogon_speed(g, lim, u2);
    return std::isfinite(s) ? s : 0.0;
  }
  Eigen::Vector3d e = rk.U.col(0);
  double c = e.dot(u);
  if ((u - c * e).norm() > kRank) return 0.0;
  double h = 0;
  for (int k = 0; k < G.cols(); ++k) h += lim[k] * std::abs(e.dot(G.col(k)));
  return h / std::abs(c);
}

// Boundary point s* u of a full-rank zonotope on the facet with normal n (n.u > 0).
void facet_point(const Mat3X& G, const VecX& lim, Eigen::Vector3d n, const Eigen::Vector3d& w,
                 VecX& t) {
  const int m = static_cast<int>(G.cols());
  n.normalize();
  t.setZero(m);
  Eigen::Vector3d rest = w;
  bool in_plane[kMax];
  int c = 0;
  for (int k = 0; k < m; ++k) {
    double a = n.dot(G.col(k));
    in_plane[k] = std::abs(a) <= kPlane * G.col(k).norm();
    if (!in_plane[k]) {
      t[k] = lim[k] * sgn(a);
      rest -= G.col(k) * t[k];
    } else {
      ++c;
    }
  }
  Eigen::Vector3d e1, e2;
  plane_basis(n, e1, e2);
  Mat2X g(2, c);
  VecX lc(c), tc(c);
  int idx[kMax];
  for (int k = 0, p = 0; k < m; ++k)
    if (in_plane[k]) {
      g.col(p) << e1.dot(G.col(k)), e2.dot(G.col(k));
      lc[p] = lim[k];
      idx[p++] = k;
    }
  realise_2d(g, lc, Eigen::Vector2d(e1.dot(rest), e2.dot(rest)), tc);
  for (int p = 0; p < c; ++p) t[idx[p]] = tc[p];
}

double violation(const VecX& t, const VecX& lim) {
  double v = 0;
  for (int k = 0; k < t.size(); ++k) v = std::max(v, std::abs(t[k]) - lim[k]);
  return v;
}

}  // namespace

double max_speed(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& G,
                 const Eigen::Ref<const Eigen::VectorXd>& lim, const Eigen::Vector3d& u) {
  check_sizes(G, lim);
  Mat3X g = G;
  VecX l = lim;
  return speed_any(g, l, u);
}

bool realise(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& Gin,
             const Eigen::Ref<const Eigen::VectorXd>& limin, const Eigen::Vector3d& v,
             Eigen::Ref<Eigen::VectorXd> tout) {
  check_sizes(Gin, limin);
  if (tout.size() != Gin.cols()) throw Error("hedgehog realise: output size mismatch");
  const Mat3X G = Gin;
  const VecX lim = limin;
  const int m = static_cast<int>(G.cols());
  VecX t = VecX::Zero(m);
  double s = v.norm();
  if (s == 0) {
    tout.setZero();
    return true;
  }
  Eigen::Vector3d u = v / s;
  // One decomposition for the rank and the final polish (V does not enter U or the singular
  // values: the same bits as the U-only decomposition the rank used to take).
  if (m == 0) return false;
  const Eigen::JacobiSVD<Mat3X> svd(G, Eigen::ComputeFullU | Eigen::ComputeThinV);
  Rank rk = rank_from(svd);
  if (rk.r == 0) return false;
  if (rk.r == 3) {
    double ratio[kMax * (kMax - 1) / 2];  // each pair's ratio, for the pass below
    const double smax = speed_3d(G, lim, u, ratio);
    if (!(smax > 0) || s > smax * (1 + 1e-12)) return false;
    // Try every pair within a relative 1e-9 of the minimum (ties: edges/vertices of Z) and keep
    // the least violating facet point.
    double best_v = std::numeric_limits<double>::infinity();
    VecX tb(m), tt(m);
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        Eigen::Vector3d n = G.col(i).cross(G.col(j));
        if (n.squaredNorm() == 0) continue;
        double d = n.dot(u);
        if (d == 0) continue;
        double r = ratio[pair_index(m, i, j)];
        if (r > smax * (1 + 1e-9)) continue;
        facet_point(G, lim, d > 0 ? n : Eigen::Vector3d(-n), smax * u, tt);
        double viol = violation(tt, lim) + (G * tt - smax * u).norm();
        if (viol < best_v) best_v = viol, tb = tt;
        if (viol == 0) break;
      }
    t = tb * (s / smax);
  } else if (rk.r == 2) {
    Eigen::Vector3d e1 = rk.U.col(0), e2 = rk.U.col(1);
    if (std::abs(rk.U.col(2).dot(u)) > kRank) return false;
    Mat2X g = project(G, e1, e2);
    Eigen::Vector2d w(e1.dot(v), e2.dot(v));
    double smax = zonogon_speed(g, lim, w.normalized());
    if (std::isfinite(smax) && w.norm() > smax * (1 + 1e-12)) return false;
    realise_2d(g, lim, w, t);
  } else {
    Eigen::Vector3d e = rk.U.col(0);
    double c = e.dot(v);
    if ((v - c * e).norm() > kRank * s) return false;
    double h = 0;
    for (int k = 0; k < m; ++k) h += lim[k] * std::abs(e.dot(G.col(k)));
    if (std::abs(c) > h * (1 + 1e-12)) return false;
    for (int k = 0; k < m; ++k) t[k] = sgn(e.dot(G.col(k))) * lim[k] * (h > 0 ? c / h : 0.0);
  }
  // Least-squares polish of the rounding residual (minimum-norm correction).
  Eigen::Vector3d r = v - G * t;
  if (r.norm() > 0) t += svd.solve(r);
  double tol = 0;
  for (int k = 0; k < m; ++k) tol = std::max(tol, lim[k]);
  if (violation(t, lim) > 1e-12 * tol) return false;
  tout = t;
  return true;
}

void FacetSet::build(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& G,
                     const Eigen::Ref<const Eigen::VectorXd>& lim) {
  const int n = static_cast<int>(G.cols());
  if (n > kMaxGenerators) throw Error("hedgehog: too many joints for the facet table");
  double gmax = 0;
  for (int k = 0; k < n; ++k) gmax = std::max(gmax, G.col(k).squaredNorm());
  int idx[kMaxGenerators], c = 0;
  for (int k = 0; k < n; ++k)
    if (G.col(k).squaredNorm() > 1e-24 * gmax && lim[k] > 0) idx[c++] = k;
  m.resize(c * (c - 1) / 2, 3);
  int f = 0;
  for (int a = 0; a < c; ++a)
    for (int b = a + 1; b < c; ++b) {
      Eigen::Vector3d nv = G.col(idx[a]).cross(G.col(idx[b]));
      double h = 0;
      for (int k = 0; k < c; ++k) h += lim[idx[k]] * std::abs(nv.dot(G.col(idx[k])));
      if (h > 0 && nv.squaredNorm() > 0) m.row(f++) = (nv / h).transpose();
    }
  m.conservativeResize(f, 3);
}

double FacetSet::speed(const Eigen::Vector3d& u) const {
  double mx = 0;
  for (int f = 0; f < m.rows(); ++f) mx = std::max(mx, std::abs(m.row(f).dot(u)));
  return mx > 0 ? 1.0 / mx : 0.0;
}

}  // namespace throwkit::hedgehog
