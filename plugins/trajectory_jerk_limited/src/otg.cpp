// Time-optimal jerk-limited OTG; see otg.hpp for the method.
#include "throwkit_otg/otg.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace throwkit::otg {

State Profile::end() const {
  State s = start;
  for (int i = 0; i < n; ++i) s = step(s, jerk[i], dt[i]);
  return s;
}

State Profile::at(double t) const {
  State s = start;
  if (t <= 0) return s;
  for (int i = 0; i < n; ++i) {
    if (t <= dt[i]) return step(s, jerk[i], t);
    s = step(s, jerk[i], dt[i]);
    t -= dt[i];
  }
  return s;
}

void Profile::mirror() {
  start = {-start.p, -start.v, -start.a};
  for (int i = 0; i < n; ++i) jerk[i] = -jerk[i];
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDurTol = 1e-11;  // s: negative durations down to this are rounding, clamped

/// Raw segment list that may hold (slightly) negative durations while a root is polished.
struct Raw {
  int n = 0;
  double j[8], t[8];
  void add(double jj, double tt) {
    j[n] = jj;
    t[n] = tt;
    ++n;
  }
  State end(const State& s0) const {
    State s = s0;
    for (int i = 0; i < n; ++i) s = step(s, j[i], t[i]);
    return s;
  }
};

/// UDDU profile without cruise (positive direction): +J to a1, hold t2, -J to a5, hold t6, +J to af.
inline void uddu(double a0, double af, double J, double a1, double t2, double a5, double t6, Raw& r) {
  r.n = 0;
  r.add(J, (a1 - a0) / J);
  r.add(0, t2);
  r.add(-J, (a1 - a5) / J);
  r.add(0, t6);
  r.add(J, (af - a5) / J);
}

/// Checks durations (clamping rounding negatives), velocity and acceleration limits along the
/// profile, and the end state (position only when check_p). Writes the profile.
bool finalize(const Raw& r, const State& s, const State& g, const Limits& lim, bool check_p,
              Profile& out) {
  out.clear(s);
  for (int i = 0; i < r.n; ++i) {
    if (!(r.t[i] >= -kDurTol)) return false;  // also catches NaN
    out.push(r.j[i], r.t[i]);
  }
  const double vtol = 1e-10 * (1 + lim.v), atol = 1e-10 * (1 + lim.a);
  State x = s;
  for (int i = 0; i < out.n; ++i) {
    const double j = out.jerk[i], t = out.dt[i];
    if (j != 0) {
      double tz = -x.a / j;
      if (tz > 0 && tz < t) {
        State z = step(x, j, tz);
        if (std::abs(z.v) > lim.v + vtol) return false;
      }
    }
    x = step(x, j, t);
    if (std::abs(x.v) > lim.v + vtol || std::abs(x.a) > lim.a + atol) return false;
  }
  if (std::abs(x.v - g.v) > 1e-9 * (1 + std::abs(g.v))) return false;
  if (std::abs(x.a - g.a) > 1e-9 * (1 + std::abs(g.a))) return false;
  // position: relative to the positions involved (start and target), as rounding is
  if (check_p && std::abs(x.p - g.p) > 1e-9 * (1 + std::abs(g.p) + std::abs(s.p))) return false;
  return true;
}

// ---- the family position equations as exact polynomial fits ---------------------------------
// In each family the end position minus the target, times x^m (m = 3 for the "none" family whose
// accelerations are Laurent polynomials in x, else 0), is a polynomial in the free parameter x of
// known degree d (6, 4 or 2). It is recovered exactly (up to rounding) from d + 1 evaluations of
// the true residual at Chebyshev nodes of the family's domain, in the normalised variable
// u in [-1, 1] (well conditioned), and its real roots are isolated on the domain.
struct ChebFit {
  // mono[d][i][k]: coefficient of u^i of the Lagrange polynomial of node k (degree d <= 6)
  double node[7][7];
  double mono[7][7][7];
  ChebFit() {
    for (int d = 1; d <= 6; ++d) {
      const int n = d + 1;
      double T[7][7] = {};  // monomial coefficients of Chebyshev T_j
      T[0][0] = 1;
      T[1][1] = 1;
      for (int j = 2; j <= d; ++j)
        for (int i = 0; i <= j; ++i) T[j][i] = (i > 0 ? 2 * T[j - 1][i - 1] : 0) - T[j - 2][i];
      for (int k = 0; k < n; ++k) {
        node[d][k] = std::cos((2 * k + 1) * std::numbers::pi / (2 * n));
        for (int i = 0; i <= d; ++i) {
          double c = 0;
          for (int j = 0; j <= d; ++j)
            c += (j == 0 ? 1.0 : 2.0) / n * std::cos(j * (2 * k + 1) * std::numbers::pi / (2 * n)) * T[j][i];
          mono[d][i][k] = c;
        }
      }
    }
  }
};
const ChebFit& cheb() {
  static const ChebFit f;
  return f;
}

// ---- real roots of an ordinary polynomial on an interval ---------------------------------------
constexpr int kMaxDeg = 7;

inline double horner(const double* q, int n, double x) {
  double r = q[n];
  for (int i = n - 1; i >= 0; --i) r = r * x + q[i];
  return r;
}
inline double horner_abs(const double* q, int n, double x) {
  const double ax = std::abs(x);
  double r = std::abs(q[n]);
  for (int i = n - 1; i >= 0; --i) r = r * ax + std::abs(q[i]);
  return r;
}

/// Root of q in (a, b) where q(a), q(b) have opposite signs and q is monotone: safeguarded Newton.
double bracketed_root(const double* q, const double* d, int n, double a, double b, double fa, double rtol) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 80; ++it) {
    const double fx = horner(q, n, x);
    if (fx == 0) return x;
    if ((fx < 0) == (fa < 0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    const double dx = horner(d, n - 1, x);
    double xn = dx != 0 ? x - fx / dx : 0.5 * (a + b);
    if (!(xn > std::min(a, b) && xn < std::max(a, b))) xn = 0.5 * (a + b);
    const double tol = rtol * (1 + std::abs(a) + std::abs(b));
    if (std::abs(xn - x) <= tol || std::abs(b - a) <= tol) return xn;
    x = xn;
  }
  return x;
}

/// Real roots of q[0] + q[1] x + ... + q[n] x^n in [lo, hi] (hi may be +inf for n <= 2), written
/// to out (ascending). Roots of even multiplicity are reported where |q| at a local extremum is
/// at rounding level (the caller validates every root).
int poly_roots(const double* q, int n, double lo, double hi, double* out, double rtol = 4e-16) {
  while (n > 0 && q[n] == 0) --n;
  if (n <= 0) return 0;
  int nr = 0;
  auto keep = [&](double x) {
    if (x >= lo && x <= hi) out[nr++] = x;
  };
  if (n == 1) {
    keep(-q[0] / q[1]);
    return nr;
  }
  if (n == 2) {
    const double a = q[2], b = q[1], c = q[0];
    double disc = b * b - 4 * a * c;
    if (disc < 0) {
      if (disc < -1e-13 * (b * b + std::abs(4 * a * c))) return 0;
      disc = 0;
    }
    const double sq = std::sqrt(disc);
    const double qq = -0.5 * (b + (b >= 0 ? sq : -sq));
    double r0 = qq != 0 ? c / qq : 0.0, r1 = qq / a;
    if (r0 > r1) std::swap(r0, r1);
    keep(r0);
    keep(r1);
    return nr;
  }
  double d[kMaxDeg];
  for (int i = 0; i < n; ++i) d[i] = (i + 1) * q[i + 1];
  double crit[kMaxDeg];
  // critical points only split the domain into monotone pieces: moderate accuracy suffices
  const int nc = poly_roots(d, n - 1, lo, hi, crit, 1e-10);
  double xa = lo, fa = horner(q, n, lo);
  for (int k = 0; k <= nc; ++k) {
    const double xb = k < nc ? crit[k] : hi;
    if (xb < xa) continue;
    const double fb = horner(q, n, xb);
    if (fa == 0) {
      out[nr++] = xa;
    } else if (fb != 0 && (fa < 0) != (fb < 0)) {
      out[nr++] = bracketed_root(q, d, n, xa, xb, fa, rtol);
    } else if (k < nc && fb != 0 && std::abs(fb) <= 1e-11 * horner_abs(q, n, xb)) {
      out[nr++] = xb;  // tangential root candidate
    }
    xa = xb;
    fa = fb;
  }
  if (fa == 0) out[nr++] = xa;
  return nr;
}

/// Real roots of x^m res(x) (a polynomial of degree d in x) on [lo, hi]; each root is polished by
/// Newton steps on the true residual and handed to visit(x).
template <class Res, class Visit>
void fitted_roots(double lo, double hi, int d, int m, Res&& res, Visit&& visit) {
  const double mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  if (!(half > 0)) return;
  const ChebFit& cf = cheb();
  auto F = [&](double x) {
    double r = res(x);
    for (int i = 0; i < m; ++i) r *= x;
    return r;
  };
  double f[7];
  for (int k = 0; k <= d; ++k) {
    f[k] = F(mid + half * cf.node[d][k]);
    if (!std::isfinite(f[k])) return;
  }
  double q[7], dq[7];
  for (int i = 0; i <= d; ++i) {
    double c = 0;
    for (int k = 0; k <= d; ++k) c += cf.mono[d][i][k] * f[k];
    q[i] = c;
  }
  for (int i = 0; i < d; ++i) dq[i] = (i + 1) * q[i + 1];
  double roots[8];
  const int nr = poly_roots(q, d, -1, 1, roots, 1e-13);  // then polished on the true residual
  for (int i = 0; i < nr; ++i) {
    double x = mid + half * roots[i];
    const double dF = horner(dq, d - 1, roots[i]) / half;
    if (dF != 0 && std::isfinite(dF)) {
      for (int it = 0; it < 2; ++it) {
        const double fx = F(x);
        if (!std::isfinite(fx) || fx == 0) break;
        const double xn = x - fx / dF;
        if (!std::isfinite(xn) || std::abs(xn - x) > 1e-6 * (std::abs(x) + half)) break;
        x = xn;
      }
    }
    visit(x);
  }
}

inline State mirrored(const State& s) { return {-s.p, -s.v, -s.a}; }

/// Velocity-optimal phase to (vp, 0), cruise tc, velocity-optimal phase to (vf, af).
bool cruise_profile(const State& s, const State& g, const Limits& lim, double vp, double tc,
                    Profile& out) {
  out.clear(s);
  if (!velocity_phase(s.v, s.a, vp, 0, lim.a, lim.j, out)) return false;
  out.push(0, tc);
  return velocity_phase(vp, 0, g.v, g.a, lim.a, lim.j, out);
}

/// Durations of the two velocity-optimal phases of cruise_profile and their displacement.
inline void phases(const State& s, const State& g, const Limits& lim, double vp, double& t_ab,
                   double& p_ab) {
  Profile pa;
  pa.clear({0, s.v, s.a});
  velocity_phase(s.v, s.a, vp, 0, lim.a, lim.j, pa);
  const State ea = pa.end();
  Profile pb;
  pb.clear({0, vp, 0});
  velocity_phase(vp, 0, g.v, g.a, lim.a, lim.j, pb);
  const State eb = pb.end();
  t_ab = pa.duration() + pb.duration();
  p_ab = ea.p + eb.p;
}

/// The velocity-limited candidate: phases to and from (+V, 0) with a cruise of tc = T - t_ab
/// (T < 0: the cruise length that reaches the target position). Returns false if none.
bool vel_candidate(const State& s, const State& g, const Limits& lim, double T, Raw& r) {
  double tab, pab;
  phases(s, g, lim, lim.v, tab, pab);
  const double tc = T >= 0 ? T - tab : (g.p - s.p - pab) / lim.v;
  if (!(tc >= -kDurTol)) return false;
  Profile tmp;
  if (!cruise_profile(s, g, lim, lim.v, std::max(tc, 0.0), tmp)) return false;
  r.n = 0;
  for (int i = 0; i < tmp.n && r.n < 8; ++i) r.add(tmp.jerk[i], tmp.dt[i]);
  return true;
}

/// Step 1 families (positive direction): every UDDU profile reaching the target state exactly,
/// found as real roots of the expanded position equation of each family. visit(raw) per root.
template <class Visit>
void time_families(const State& s, const State& g, const Limits& lim, Visit&& visit) {
  const double A = lim.a, J = lim.j, a0 = s.a, af = g.a, dv = g.v - s.v;
  const double slack = 1e-9 * A;
  Raw r;
  auto run = [&](double lo, double hi, int d, int m, auto&& make) {
    auto res = [&](double x) {
      if (!make(x)) return std::numeric_limits<double>::quiet_NaN();
      return r.end(s).p - g.p;
    };
    fitted_roots(lo, hi, d, m, res, [&](double x) {
      if (make(x)) visit(r);
    });
  };
  // NONE: x = a1 - a5 > 0; with K = (af^2 - a0^2)/2 - J dv the velocity equation gives
  // a5^2 - a1^2 = K, i.e. a1 = (x - K/x)/2, a5 = -(x + K/x)/2; x^3 (p - pf) has degree 6.
  // Domain: a1 <= A (x^2 - 2 A x - K <= 0), a5 >= -A (x^2 - 2 A x + K <= 0), a1 >= a0 and
  // a5 <= af (x >= a0 - af).
  // The velocity limit bounds the accelerations further (a tight domain keeps the fit well
  // conditioned). If a1 > 0 > a5 the velocity peaks where a = 0 in the middle segment:
  // v0 + (2 a1^2 - a0^2)/(2J) <= V (no plateau t2), i.e. a1 <= A1 = sqrt(J (V - v0) + a0^2/2),
  // and, seen from the target, vf + (2 a5^2 - af^2)/(2J) <= V (no plateau t6), a5 >= -A5.
  const double A1 = std::min(A, std::sqrt(std::max(J * (lim.v - s.v) + 0.5 * a0 * a0, 0.0))) + slack;
  const double A5 = std::min(A, std::sqrt(std::max(J * (lim.v - g.v) + 0.5 * af * af, 0.0))) + slack;
  {
    const double K = 0.5 * (af * af - a0 * a0) - J * dv;
    const double d1 = A * A + K, d2 = A * A - K;
    if (d1 >= -2 * slack * A && d2 >= -2 * slack * A) {
      const double s1 = std::sqrt(std::max(d1, 0.0)), s2 = std::sqrt(std::max(d2, 0.0));
      const double lo = std::max({a0 - af, A - s1, A - s2, 0.0}) - 2 * slack;
      // x <= A1 + A5 if a1 > 0 > a5; if a5 >= 0: x <= a1 = sqrt(a5^2 - K) <= sqrt(af^2 - K);
      // if a1 <= 0: x <= -a5 = sqrt(a1^2 + K) <= sqrt(a0^2 + K).
      const double xv = std::max({A1 + A5, std::sqrt(std::max(af * af - K, 0.0)),
                                  std::sqrt(std::max(a0 * a0 + K, 0.0))});
      const double hi = std::min({A + s1, A + s2, xv}) + 2 * slack;
      if (lo <= hi)
        run(std::max(lo, 0.0), hi, 6, 3, [&](double x) {
          if (!(x > 0)) return false;
          uddu(a0, af, J, 0.5 * (x - K / x), 0, -0.5 * (x + K / x), 0, r);
          return true;
        });
    }
  }
  // The plateau of ACC0 / ACC1 is alpha + x^2/(J A) >= 0: if alpha < 0, |x| >= sqrt(-alpha J A);
  // the domain [lo, hi] is cut to the part(s) where that holds (hull of the two pieces).
  auto plateau_domain = [&](double alpha, double& lo, double& hi) {
    if (alpha >= 0) return lo <= hi;
    const double m = std::sqrt(-alpha * J * A) - slack;
    const bool low = lo <= -m, high = hi >= m;
    if (!low && !high) return false;
    if (!high) hi = std::min(hi, -m);
    if (!low) lo = std::max(lo, m);
    return lo <= hi;
  };
  // ACC0: a1 = A with plateau t2 = alpha + a5^2/(J A); x = a5; quartic.
  {
    const double alpha = (dv - (2 * A * A - a0 * a0 + af * af) / (2 * J)) / A;
    double lo = -A5, hi = std::min(A, af) + slack;
    if (plateau_domain(alpha, lo, hi))
      run(lo, hi, 4, 0, [&](double x) {
        uddu(a0, af, J, A, alpha + x * x / (J * A), x, 0, r);
        return true;
      });
  }
  // ACC1: a5 = -A with plateau t6 = gamma + a1^2/(J A); x = a1; quartic.
  {
    const double gamma = ((af * af - a0 * a0 - 2 * A * A) / (2 * J) - dv) / A;
    double lo = std::max(a0, -A) - slack, hi = A1;
    if (plateau_domain(gamma, lo, hi))
      run(lo, hi, 4, 0, [&](double x) {
        uddu(a0, af, J, x, 0, -A, gamma + x * x / (J * A), r);
        return true;
      });
  }
  // ACC0_ACC1: a1 = A, a5 = -A, t6 = t2 - c/A; x = t2 >= max(0, c/A), unbounded: the quadratic
  // is fitted from three values and solved in closed form.
  {
    const double c = dv - (af * af - a0 * a0) / (2 * J);
    auto make = [&](double x) { uddu(a0, af, J, A, x, -A, x - c / A, r); };
    const double x0 = std::max(0.0, c / A), h = 1.0 + x0;
    double f[3];
    for (int k = 0; k < 3; ++k) {
      make(x0 + k * h);
      f[k] = r.end(s).p - g.p;
    }
    // f(x0 + u h) = f0 + u (f1 - f0) + u (u - 1) (f2 - 2 f1 + f0) / 2
    const double c2 = 0.5 * (f[2] - 2 * f[1] + f[0]), c1 = f[1] - f[0] - c2;
    const double q[3] = {f[0], c1, c2};
    double roots[2];
    const int nr = poly_roots(q, 2, -1e-12, kInf, roots);
    for (int i = 0; i < nr; ++i) {
      double x = x0 + std::max(roots[i], 0.0) * h;
      const double dF = (c1 + 2 * c2 * roots[i]) / h;
      for (int it = 0; it < 2 && dF != 0; ++it) {
        make(x);
        const double fx = r.end(s).p - g.p;
        if (fx == 0) break;
        const double xn = x - fx / dF;
        if (!std::isfinite(xn) || std::abs(xn - x) > 1e-6 * (std::abs(x) + h)) break;
        x = xn;
      }
      make(x);
      visit(r);
    }
  }
  // VEL: cruise at +V.
  if (vel_candidate(s, g, lim, -1, r)) visit(r);
}

/// Step 2 candidates (positive direction) of exactly duration T: the UDDU families and the
/// velocity-limited profile solved for the duration (each closed form). Among them are the
/// profiles of maximum end position for that duration (Pontryagin: jerk follows the sign of a
/// convex quadratic switching function, with plateaus only on the limits).
template <class Visit>
void duration_families(const State& s, const State& g, const Limits& lim, double T, Visit&& visit) {
  const double A = lim.a, J = lim.j, a0 = s.a, af = g.a, dv = g.v - s.v;
  Raw r;
  {  // NONE: a1 - a5 = c, a5^2 - a1^2 = K
    const double K = 0.5 * (af * af - a0 * a0) - J * dv;
    const double c = 0.5 * (J * T + a0 - af);
    if (c > 0) {
      uddu(a0, af, J, 0.5 * (c - K / c), 0, -0.5 * (c + K / c), 0, r);
      visit(r);
    }
  }
  {  // ACC0: a5^2 - 2 A a5 + J A (C0 - T) = 0
    const double alpha = (dv - (2 * A * A - a0 * a0 + af * af) / (2 * J)) / A;
    const double C0 = (2 * A - a0 + af) / J + alpha;
    double disc = A * A - J * A * (C0 - T);
    if (disc >= -1e-12 * A * A) {
      const double a5 = A - std::sqrt(std::max(disc, 0.0));
      uddu(a0, af, J, A, alpha + a5 * a5 / (J * A), a5, 0, r);
      visit(r);
    }
  }
  {  // ACC1: a1^2 + 2 A a1 + J A (C1 - T) = 0
    const double gamma = ((af * af - a0 * a0 - 2 * A * A) / (2 * J) - dv) / A;
    const double C1 = (2 * A - a0 + af) / J + gamma;
    double disc = A * A - J * A * (C1 - T);
    if (disc >= -1e-12 * A * A) {
      const double a1 = -A + std::sqrt(std::max(disc, 0.0));
      uddu(a0, af, J, a1, 0, -A, gamma + a1 * a1 / (J * A), r);
      visit(r);
    }
  }
  {  // ACC0_ACC1
    const double c = dv - (af * af - a0 * a0) / (2 * J);
    const double t2 = 0.5 * (T - (4 * A - a0 + af) / J + c / A);
    uddu(a0, af, J, A, t2, -A, t2 - c / A, r);
    visit(r);
  }
  if (vel_candidate(s, g, lim, T, r)) visit(r);
}

void insert_extremal(MinTimeResult& out, const Profile& p) {
  const double d = p.duration();
  for (int i = 0; i < out.n_extremal; ++i)
    if (std::abs(out.durations[i] - d) <= 1e-10 * (1 + d)) return;
  int pos = out.n_extremal;
  while (pos > 0 && out.durations[pos - 1] > d) --pos;
  if (pos >= kMaxExtremal) return;
  const int last = std::min(out.n_extremal, kMaxExtremal - 1);
  for (int i = last; i > pos; --i) {
    out.durations[i] = out.durations[i - 1];
    out.profiles[i] = out.profiles[i - 1];
  }
  out.durations[pos] = d;
  out.profiles[pos] = p;
  out.n_extremal = std::min(out.n_extremal + 1, kMaxExtremal);
}

/// Convex combination theta*U + (1-theta)*L of two profiles of the same duration and start.
bool combine(const Profile& L, const Profile& U, double theta, Profile& out) {
  out.clear(L.start);
  // remainders below eps are rounding of the two durations (relative: long profiles round more)
  const double eps = 1e-14 * (1 + L.duration());
  int i = 0, k = 0;
  double ri = L.n ? L.dt[0] : 0, rk = U.n ? U.dt[0] : 0;
  while (i < L.n && k < U.n) {
    const double d = std::min(ri, rk);
    if (d > 0) {
      if (out.n >= kMaxSegments) return false;
      out.push(theta * U.jerk[k] + (1 - theta) * L.jerk[i], d);
    }
    ri -= d;
    rk -= d;
    if (ri <= eps) {
      if (++i < L.n) ri += L.dt[i];
    }
    if (rk <= eps) {
      if (++k < U.n) rk += U.dt[k];
    }
  }
  // a remainder of one profile (rounding of the two total durations)
  for (; i < L.n; ++i, ri = i < L.n ? L.dt[i] : 0)
    if (ri > eps) {
      if (out.n >= kMaxSegments) return false;
      out.push(L.jerk[i], ri);
    }
  for (; k < U.n; ++k, rk = k < U.n ? U.dt[k] : 0)
    if (rk > eps) {
      if (out.n >= kMaxSegments) return false;
      out.push(U.jerk[k], rk);
    }
  return true;
}

/// Fixed duration without the extremal shortcut: the profiles of extremal end position for
/// duration T (both directions) bracket every reachable end position; the set of trajectories of
/// duration T from s to the target (v, a) within the box limits is convex and the end position
/// is linear in the jerk, so a convex combination of a bracketing pair reaches g.p exactly.
bool fixed_time_core(const State& s, const State& g, const Limits& lim, double T, Profile& out) {
  bool have_lo = false, have_hi = false;
  Profile lo, hi, tmp;
  double plo = 0, phi = 0;
  for (int dir = 0; dir < 2; ++dir) {
    const State ss = dir ? mirrored(s) : s, gg = dir ? mirrored(g) : g;
    duration_families(ss, gg, lim, T, [&](const Raw& r) {
      if (!finalize(r, ss, gg, lim, false, tmp)) return;
      if (dir) tmp.mirror();
      const double pe = tmp.end().p;
      if (pe <= g.p && (!have_lo || pe > plo)) {
        lo = tmp;
        plo = pe;
        have_lo = true;
      }
      if (pe >= g.p && (!have_hi || pe < phi)) {
        hi = tmp;
        phi = pe;
        have_hi = true;
      }
    });
  }
  const double ptol = 1e-10 * (1 + std::abs(g.p));
  if (!have_lo && have_hi && phi - g.p <= ptol) {
    lo = hi;
    plo = phi;
    have_lo = true;
  }
  if (!have_hi && have_lo && g.p - plo <= ptol) {
    hi = lo;
    phi = plo;
    have_hi = true;
  }
  if (!have_lo || !have_hi) return false;
  const double theta = phi - plo > 0 ? std::clamp((g.p - plo) / (phi - plo), 0.0, 1.0) : 1.0;
  if (theta == 1.0) {
    out = hi;
  } else if (theta == 0.0) {
    out = lo;
  } else {
    // The end position is affine in theta with slope phi - plo; rounding of the merged segment
    // times (lever arm ~ T^2 on long profiles) leaves a bias that a few such steps remove.
    double th = theta;
    for (int it = 0; it < 4; ++it) {
      if (!combine(lo, hi, th, out)) return false;
      const double err = out.end().p - g.p;
      if (std::abs(err) <= 1e-12 * (1 + std::abs(g.p))) break;
      const double tn = std::clamp(th - err / (phi - plo), 0.0, 1.0);
      if (tn == th) break;
      th = tn;
    }
  }
  const State e = out.end();
  // position: relative to the extent of the extremal motions (rounding over a long profile)
  return std::abs(e.p - g.p) <= 1e-9 * (1 + std::abs(g.p)) + 1e-11 * (std::abs(plo) + std::abs(phi)) &&
         std::abs(e.v - g.v) <= 1e-9 * (1 + std::abs(g.v)) &&
         std::abs(e.a - g.a) <= 1e-9 * (1 + std::abs(g.a));
}

/// Smallest feasible duration in (t_bad, t_good] by bisection (t_good feasible, t_bad not); with
/// t_good = inf the upper end is found by doubling first. Returns inf if none is found.
double first_feasible(const State& s, const State& g, const Limits& lim, double t_bad, double t_good,
                      Profile& out) {
  Profile tmp;
  if (!std::isfinite(t_good)) {
    double step = 1e-6 * (1 + t_bad) + 1e-3 * (lim.a / lim.j + lim.v / lim.a);
    for (int k = 0; k < 80; ++k, step *= 2) {
      const double t = t_bad + step;
      if (fixed_time_core(s, g, lim, t, tmp)) {
        t_good = t;
        break;
      }
      t_bad = t;
    }
    if (!std::isfinite(t_good)) return kInf;
  } else if (!fixed_time_core(s, g, lim, t_good, tmp)) {
    return kInf;
  }
  out = tmp;
  for (int k = 0; k < 100 && t_good - t_bad > 1e-14 * (1 + t_good); ++k) {
    const double t = 0.5 * (t_bad + t_good);
    if (fixed_time_core(s, g, lim, t, tmp)) {
      t_good = t;
      out = tmp;
    } else {
      t_bad = t;
    }
  }
  return t_good;
}

}  // namespace

bool velocity_phase(double v, double a, double v1, double a1, double A, double J, Profile& out) {
  if (std::abs(a) > A * (1 + 1e-12) || std::abs(a1) > A * (1 + 1e-12)) return false;
  const double dv = v1 - v;
  const double tau = std::abs(a1 - a) / J;
  const double dv_ramp = 0.5 * (a + a1) * tau;
  const double s = dv >= dv_ramp ? 1.0 : -1.0;
  const double am = s * a, am1 = s * a1, dvm = s * dv;
  double ap = std::sqrt(std::max(J * dvm + 0.5 * (am * am + am1 * am1), 0.0));
  ap = std::max(ap, std::max(am, am1));
  double tp = 0;
  if (ap > A) {
    ap = A;
    tp = std::max((dvm - (2 * A * A - am * am - am1 * am1) / (2 * J)) / A, 0.0);
  }
  if (out.n + 3 > kMaxSegments) return false;
  out.push(s * J, (ap - am) / J);
  out.push(0, tp);
  out.push(-s * J, (ap - am1) / J);
  return true;
}

void brake(const State& s, const Limits& lim, Profile& out) {
  out.clear(s);
  velocity_phase(s.v, s.a, 0, 0, lim.a, lim.j, out);
}

bool within_limits(const State& s, const Limits& lim, double tol) {
  const double vt = lim.v * (1 + tol);
  if (!(std::abs(s.v) <= vt) || !(std::abs(s.a) <= lim.a * (1 + tol))) return false;
  const double vb = s.v + s.a * std::abs(s.a) / (2 * lim.j);
  return std::abs(vb) <= vt;
}

Recovery recover(const State& s0, const Limits& lim, Profile& out) {
  out.clear(s0);
  if (within_limits(s0, lim)) return Recovery::NotNeeded;
  const double V = lim.v, A = lim.a, J = lim.j;
  if (!(std::abs(s0.a) <= A * (1 + 1e-12))) return Recovery::Unsupported;
  // which limit is (or will be) broken: the upper one if v > V or the braking velocity
  // v + a|a|/(2J) > V; else the lower one (mirror image)
  const bool upper = s0.v > V || s0.v + s0.a * std::abs(s0.a) / (2 * J) > V;
  const State s = upper ? s0 : mirrored(s0);
  const double a0 = std::clamp(s.a, -A, A), v0 = s.v;
  // lowest entry acceleration: from (V, a) with a < 0 the +J braking ends at V - a^2/(2J) >= -V
  const double alo = -std::min(A, 2 * std::sqrt(J * V));
  Profile r;
  r.clear(s);
  // velocity-minimal motion: -J to a = -A, then hold; first time with v = V
  const double tA = (a0 + A) / J;
  const double vA = v0 + (a0 * a0 - A * A) / (2 * J);  // velocity when a reaches -A
  double ar;
  if (vA <= V) {  // v = V before a = -A: v0 + a0 t - J t^2/2 = V
    const double disc = a0 * a0 + 2 * J * (v0 - V);
    const double t1 = (a0 + std::sqrt(std::max(disc, 0.0))) / J;
    r.push(-J, std::min(t1, tA));
    ar = a0 - J * std::min(t1, tA);
  } else {
    r.push(-J, tA);
    r.push(0, (vA - V) / A);
    ar = -A;
  }
  if (ar < alo * (1 + 1e-12)) {
    // corner entry (V, alo): -J to am, [hold -A for h], +J to alo with v = V at the end:
    // v0 + (a0^2 + alo^2 - 2 am^2)/(2J) = V  (no hold)
    r.clear(s);
    const double am2 = 0.5 * (a0 * a0 + alo * alo + 2 * J * (v0 - V));
    double am = -std::sqrt(std::max(am2, 0.0));
    if (am > std::min(a0, alo) + 1e-12 * A) return Recovery::Unsupported;
    double h = 0;
    if (am < -A) {
      am = -A;
      h = (v0 - V + (a0 * a0 + alo * alo - 2 * A * A) / (2 * J)) / A;
    }
    r.push(-J, (a0 - am) / J);
    r.push(0, h);
    r.push(J, (alo - am) / J);
  }
  if (!upper) r.mirror();
  out = r;
  out.start = s0;
  return within_limits(out.end(), lim, 1e-9) ? Recovery::Recovered : Recovery::Unsupported;
}

const char* to_string(Otg::Status s) {
  switch (s) {
    case Otg::Status::Ok: return "ok";
    case Otg::Status::StartOutsideLimitsRecovered: return "start_outside_limits_recovered";
    case Otg::Status::NoProfile: return "no_profile";
    case Otg::Status::Unsynchronisable: return "unsynchronisable";
  }
  return "unknown";
}

bool min_time(const State& s, const State& g, const Limits& lim, MinTimeResult& out) {
  out.ok = false;
  out.n_extremal = 0;
  out.searched = false;
  if (s.p == g.p && s.v == g.v && s.a == g.a) {
    out.best.clear(s);
    out.ok = true;
    out.n_extremal = 1;
    out.durations[0] = 0;
    out.profiles[0] = out.best;
    return true;
  }
  Profile tmp;
  for (int dir = 0; dir < 2; ++dir) {
    const State ss = dir ? mirrored(s) : s, gg = dir ? mirrored(g) : g;
    time_families(ss, gg, lim, [&](const Raw& r) {
      if (finalize(r, ss, gg, lim, true, tmp)) {
        if (dir) tmp.mirror();
        insert_extremal(out, tmp);
      }
    });
  }
  if (out.n_extremal == 0) {
    // Safety net (not expected): the first feasible duration by the fixed-duration test.
    const double t = first_feasible(s, g, lim, 0, kInf, tmp);
    if (!std::isfinite(t)) return false;
    out.searched = true;
    insert_extremal(out, tmp);
  }
  out.best = out.profiles[0];
  out.ok = true;
  return true;
}

bool fixed_time(const State& s, const State& g, const Limits& lim, double T, const MinTimeResult& mt,
                Profile& out) {
  for (int i = 0; i < mt.n_extremal; ++i)
    if (std::abs(mt.durations[i] - T) <= 1e-12 * (1 + T)) {
      out = mt.profiles[i];
      return true;
    }
  if (T < mt.t_min()) return false;
  return fixed_time_core(s, g, lim, T, out);
}

const Otg::Output& Otg::calculate(int dofs, const State* start, const State* target,
                                  const Limits* limits) {
  out_.dofs = dofs;
  out_.failing_dof = -1;
  out_.status = Status::Ok;
  out_.searches = 0;
  out_.recovered = 0;
  // Starts outside the invariant set first get their (unique, time-optimal) recovery prefix
  // rec_[i] of duration tr; the DoF's own problem then starts at its end state rs_[i] and its
  // durations are shifted by tr.
  double T = 0;
  for (int i = 0; i < dofs; ++i) {
    const Recovery rc = recover(start[i], limits[i], rec_[i]);
    if (rc == Recovery::Unsupported) {
      out_.status = Status::NoProfile;
      out_.failing_dof = i;
      return out_;
    }
    out_.recovery[i] = rec_[i].duration();
    out_.recovery_segments[i] = rec_[i].n;
    rs_[i] = rc == Recovery::Recovered ? rec_[i].end() : start[i];
    out_.recovered += rc == Recovery::Recovered;
    if (!min_time(rs_[i], target[i], limits[i], mt_[i])) {
      out_.status = Status::NoProfile;
      out_.failing_dof = i;
      return out_;
    }
    out_.searches += mt_[i].searched;
    out_.t_min[i] = out_.recovery[i] + mt_[i].t_min();
    T = std::max(T, out_.t_min[i]);
  }
  const Status ok = out_.recovered ? Status::StartOutsideLimitsRecovered : Status::Ok;
  // The smallest duration >= max t_min that no DoF blocks: when DoF k blocks T, T lies in one
  // of k's blocked intervals, whose upper end is k's next extremal duration.
  for (int iter = 0; iter < 4 * kMaxDofs * kMaxExtremal; ++iter) {
    int fail = -1;
    for (int i = 0; i < dofs; ++i) {
      const double tr = out_.recovery[i];
      // T - tr may differ from an extremal duration by rounding: snap to it
      double Ti = T - tr;
      for (int k = 0; k < mt_[i].n_extremal; ++k)
        if (std::abs(mt_[i].durations[k] - Ti) <= 1e-12 * (1 + T)) Ti = mt_[i].durations[k];
      Profile& P = out_.profiles[i];
      if (!fixed_time(rs_[i], target[i], limits[i], Ti, mt_[i], P)) {
        fail = i;
        break;
      }
      if (tr > 0) {  // prepend the recovery
        if (P.n + rec_[i].n > kMaxSegments) {
          fail = i;
          break;
        }
        Profile full = rec_[i];
        for (int k = 0; k < P.n; ++k) full.push(P.jerk[k], P.dt[k]);
        P = full;
      }
    }
    if (fail < 0) {
      out_.duration = T;
      out_.status = ok;
      return out_;
    }
    const MinTimeResult& m = mt_[fail];
    const double tr = out_.recovery[fail];
    const double Tf = T - tr;
    double tn = kInf;
    for (int k = 0; k < m.n_extremal; ++k)
      if (m.durations[k] > Tf * (1 + 1e-12) && m.durations[k] < tn) tn = m.durations[k];
    // Guard against an extremal duration missed by the root isolation: the DoF must still be
    // blocked shortly below tn (1e-8 relative: an extremal duration found within the end-position
    // tolerance may sit slightly above the exact interval end); otherwise (or with no tn) bisect
    // for the end of the blocked interval.
    Profile tmp;
    const double probe = std::max(Tf + 0.5 * (tn - Tf), tn - 1e-8 * (1 + tn));
    if (!std::isfinite(tn) || fixed_time_core(rs_[fail], target[fail], limits[fail], probe, tmp)) {
      ++out_.searches;
      tn = first_feasible(rs_[fail], target[fail], limits[fail], Tf, tn, tmp);
      if (!std::isfinite(tn)) {
        out_.status = Status::Unsynchronisable;
        out_.failing_dof = fail;
        return out_;
      }
    }
    T = tn + tr;
  }
  out_.status = Status::Unsynchronisable;
  out_.failing_dof = 0;
  return out_;
}

}  // namespace throwkit::otg
