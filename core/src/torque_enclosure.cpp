// Interval recursive Newton-Euler (see robot_model.hpp, torque_enclosure): the RNEA of
// inverse_dynamics() evaluated in interval arithmetic, so that the result encloses the torque of
// every (q, qd, qdd) in the given boxes. Each operation returns an interval that contains every
// value the operation can take over its operands' intervals; the whole computation therefore
// encloses the true range (more widely than necessary: correlated operands are treated as
// independent). Rounding is covered by a final relative widening far above double's epsilon.
#include <algorithm>
#include <array>
#include <cmath>

#include "throwkit/dof.hpp"
#include "throwkit/robot_model.hpp"

#include "joint_axis.hpp"

namespace throwkit {

namespace {

struct Iv {
  double lo = 0, hi = 0;
};
inline Iv iv(double x) { return {x, x}; }
inline Iv operator+(Iv a, Iv b) { return {a.lo + b.lo, a.hi + b.hi}; }
inline Iv operator-(Iv a, Iv b) { return {a.lo - b.hi, a.hi - b.lo}; }
inline Iv operator*(double s, Iv a) { return s >= 0 ? Iv{s * a.lo, s * a.hi} : Iv{s * a.hi, s * a.lo}; }
inline Iv operator*(Iv a, Iv b) {
  const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
  return {std::min({p1, p2, p3, p4}), std::max({p1, p2, p3, p4})};
}

using V3 = std::array<Iv, 3>;
using M3 = std::array<Iv, 9>;  // row-major

inline V3 add(const V3& a, const V3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }
inline V3 scale(double s, const V3& a) { return {s * a[0], s * a[1], s * a[2]}; }
inline V3 pt(const Eigen::Vector3d& v) { return {iv(v.x()), iv(v.y()), iv(v.z())}; }
inline V3 cross(const V3& a, const V3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// The same with one operand a point (an exact vector): the products by its components are
// scalings (the bounds the interval product of a degenerate interval would give, for half the work).
inline V3 cross(const V3& a, const Eigen::Vector3d& b) {
  return {b.z() * a[1] - b.y() * a[2], b.x() * a[2] - b.z() * a[0], b.y() * a[0] - b.x() * a[1]};
}
inline V3 cross(const Eigen::Vector3d& a, const V3& b) {
  return {a.y() * b[2] - a.z() * b[1], a.z() * b[0] - a.x() * b[2], a.x() * b[1] - a.y() * b[0]};
}
inline V3 mul(const M3& R, const V3& v) {  // R v
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = R[3 * i] * v[0] + R[3 * i + 1] * v[1] + R[3 * i + 2] * v[2];
  return r;
}
inline V3 mul_t(const M3& R, const V3& v) {  // R^T v
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = R[i] * v[0] + R[3 + i] * v[1] + R[6 + i] * v[2];
  return r;
}
inline V3 mul(const Eigen::Matrix3d& A, const V3& v) {
  V3 r;
  for (int i = 0; i < 3; ++i) r[i] = A(i, 0) * v[0] + A(i, 1) * v[1] + A(i, 2) * v[2];
  return r;
}

// Range of cos and sin over [a, b] (b - a < 2 pi): the ends, and +-1 where an extremum lies inside.
void cos_sin(Iv x, Iv& c, Iv& s) {
  const double ca = std::cos(x.lo), cb = std::cos(x.hi), sa = std::sin(x.lo), sb = std::sin(x.hi);
  c = {std::min(ca, cb), std::max(ca, cb)};
  s = {std::min(sa, sb), std::max(sa, sb)};
  auto contains = [&](double phase) {  // some phase + 2 k pi in [lo, hi]?
    const double k = std::ceil((x.lo - phase) / (2 * M_PI));
    return phase + 2 * M_PI * k <= x.hi;
  };
  if (contains(0)) c.hi = 1;
  if (contains(M_PI)) c.lo = -1;
  if (contains(0.5 * M_PI)) s.hi = 1;
  if (contains(-0.5 * M_PI)) s.lo = -1;
}

}  // namespace

bool torque_enclosure(const RobotModel& model, const Eigen::Ref<const Eigen::VectorXd>& q_lo,
                      const Eigen::Ref<const Eigen::VectorXd>& q_hi,
                      const Eigen::Ref<const Eigen::VectorXd>& qd_lo,
                      const Eigen::Ref<const Eigen::VectorXd>& qd_hi,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd_lo,
                      const Eigen::Ref<const Eigen::VectorXd>& qdd_hi, Eigen::Ref<Eigen::VectorXd> tau_lo,
                      Eigen::Ref<Eigen::VectorXd> tau_hi, double payload_mass) {
  const int n = model.dof();
  constexpr int kMax = kMaxDofs;
  if (n > kMax || q_lo.size() < n || q_hi.size() < n || qd_lo.size() < n || qd_hi.size() < n ||
      qdd_lo.size() < n || qdd_hi.size() < n || tau_lo.size() != n || tau_hi.size() != n)
    return false;
  std::array<M3, kMax> R;
  std::array<V3, kMax> w, wd, a;
  V3 w_p = pt(Eigen::Vector3d::Zero()), wd_p = w_p, a_p = pt(-model.gravity);
  for (int i = 0; i < n; ++i) {
    const Body& b = model.bodies[static_cast<size_t>(i)];
    // joint axis along +-x, +-y or +-z only (see joint_rotation in robot_model.cpp)
    const int ax = detail::coordinate_axis(b.axis);
    if (ax < 0 || !(q_hi[i] >= q_lo[i]) || q_hi[i] - q_lo[i] > 1.0) return false;
    const Iv qi = b.axis[ax] > 0 ? Iv{q_lo[i], q_hi[i]} : Iv{-q_hi[i], -q_lo[i]};
    Iv c, s;
    cos_sin(qi, c, s);
    // R = R0 * Rot: column ci = c R0.col(ci) + s R0.col(cj), cj = c R0.col(cj) - s R0.col(ci)
    const Eigen::Matrix3d& R0 = b.parent_to_joint.linear();
    const int ci = (ax + 1) % 3, cj = (ax + 2) % 3;
    M3& Rk = R[static_cast<size_t>(i)];
    for (int r = 0; r < 3; ++r) {
      Rk[3 * r + ci] = R0(r, ci) * c + R0(r, cj) * s;
      Rk[3 * r + cj] = R0(r, cj) * c - R0(r, ci) * s;
      Rk[3 * r + ax] = iv(R0(r, ax));
    }
    const Iv qd{qd_lo[i], qd_hi[i]}, qdd{qdd_lo[i], qdd_hi[i]};
    const Eigen::Vector3d& z = b.axis;
    const V3 qd_z = {z.x() * qd, z.y() * qd, z.z() * qd};
    const V3 wp_b = mul_t(Rk, w_p);
    const size_t k = static_cast<size_t>(i);
    w[k] = add(wp_b, qd_z);
    wd[k] = add(add(mul_t(Rk, wd_p), cross(wp_b, qd_z)), V3{z.x() * qdd, z.y() * qdd, z.z() * qdd});
    const Eigen::Vector3d& p = b.parent_to_joint.translation();
    a[k] = mul_t(Rk, add(add(a_p, cross(wd_p, p)), cross(w_p, cross(w_p, p))));
    w_p = w[k];
    wd_p = wd[k];
    a_p = a[k];
  }
  V3 f_c{}, n_c{};
  for (int i = n - 1; i >= 0; --i) {
    const size_t k = static_cast<size_t>(i);
    const Body& b = model.bodies[k];
    const Eigen::Vector3d& com = b.com;
    const V3 ac = add(add(a[k], cross(wd[k], com)), cross(w[k], cross(w[k], com)));
    V3 F = scale(b.mass, ac);
    V3 N = add(add(mul(b.inertia, wd[k]), cross(w[k], mul(b.inertia, w[k]))), cross(com, F));
    if (i == n - 1 && payload_mass > 0) {
      const Eigen::Vector3d& r = model.tool_offset.translation();
      const V3 Fp = scale(payload_mass, add(add(a[k], cross(wd[k], r)), cross(w[k], cross(w[k], r))));
      F = add(F, Fp);
      N = add(N, cross(r, Fp));
    }
    if (i < n - 1) {
      const V3 fc = mul(R[k + 1], f_c);
      F = add(F, fc);
      N = add(N, add(mul(R[k + 1], n_c), cross(model.bodies[k + 1].parent_to_joint.translation(), fc)));
    }
    const Iv t = b.axis.x() * N[0] + b.axis.y() * N[1] + b.axis.z() * N[2];
    const double pad = 1e-9 * (std::abs(t.lo) + std::abs(t.hi)) + 1e-12;
    tau_lo[i] = t.lo - pad;
    tau_hi[i] = t.hi + pad;
    f_c = F;
    n_c = N;
  }
  return true;
}

}  // namespace throwkit
