// Backward Reachable Tube: landing set, build (backward flights), bins and the required-speed
// index (forward flights from the origin; flight models are translation invariant).
#include "throwkit/brt.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "throwkit/cache.hpp"
#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/progress.hpp"

namespace throwkit {
namespace {
constexpr double kPi = 3.14159265358979323846;
constexpr float kNoLanding = std::numeric_limits<float>::quiet_NaN();

int grid_count(double lo, double hi, double step) {
  return static_cast<int>(std::floor((hi - lo) / step + 1e-9)) + 1;
}

// Bin index with bins centred on lo + i * step, spanning +- step / 2; -1 outside.
int centred_bin(double x, double lo, double step, int n) {
  if (!std::isfinite(x)) return -1;
  const double f = (x - lo) / step + 0.5;
  if (f < 0) return -1;
  const int i = static_cast<int>(f);
  return i < n ? i : -1;
}

std::string num(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}
}  // namespace

// ------------------------------------------------------------------------------ LandingSet
double LandingSet::min_descent(double r_l) const {
  const double room = half_opening - r_l;
  if (entry_depth <= 0) return 0.0;
  if (room <= 0) return 0.5 * kPi;
  return std::atan2(entry_depth, room);
}

double LandingSet::max_position() const {
  if (entry_depth <= 0) return half_opening;
  return half_opening - entry_depth / std::tan(max_descent);
}

PlaneState LandingSet::sample(int i) const {
  const int ia = i % angles;
  const int is = (i / angles) % speeds;
  const int ip = i / (angles * speeds);
  // Positions: cell centres of [-a, max_position()] (the far end admits a single angle only).
  const double lo = -half_opening, hi = max_position();
  const double r_l = lo + (ip + 0.5) * (hi - lo) / positions;
  // Speeds and angles: grids including both ends.
  const double s = speeds == 1 ? 0.5 * (speed_min + speed_max)
                               : speed_min + is * (speed_max - speed_min) / (speeds - 1);
  const double th_lo = min_descent(r_l), th_hi = max_descent;
  const double th = angles == 1 ? 0.5 * (th_lo + th_hi) : th_lo + ia * (th_hi - th_lo) / (angles - 1);
  return {r_l, 0.0, s * std::cos(th), -s * std::sin(th)};
}

bool LandingSet::contains(const PlaneState& l, double tol_pos, double tol_speed,
                          double tol_angle) const {
  constexpr double eps = 1e-12;  // round-off of samples built from (speed, angle)
  tol_pos += eps;
  tol_speed += eps;
  tol_angle += eps;
  if (!(std::abs(l.z) <= tol_pos)) return false;
  if (!(l.r >= -half_opening - tol_pos && l.r <= half_opening + tol_pos)) return false;
  const double s = std::hypot(l.rd, l.zd);
  if (!(s >= speed_min - tol_speed && s <= speed_max + tol_speed)) return false;
  if (!(l.rd > 0)) return false;
  const double th = std::atan2(-l.zd, l.rd);
  const double r_clamped = std::clamp(l.r, -half_opening, half_opening);
  return th >= min_descent(r_clamped) - tol_angle && th <= max_descent + tol_angle;
}

void LandingSet::validate(const std::string& where) const {
  auto fail = [&](const std::string& m) { throw Error(where + ": " + m); };
  if (!(half_opening > 0) || !std::isfinite(half_opening))
    fail("landing: the box opening shrunk by the object's half size is " + num(half_opening) +
         " m; it must be > 0 (use a larger box (target_box.size), a smaller object, or a smaller "
         "landing.opening_margin)");
  if (!(entry_depth >= 0) || !std::isfinite(entry_depth))
    fail("landing.entry_depth = " + num(entry_depth) + " must be finite and >= 0 (m)");
  if (!(speed_min > 0) || !(speed_max >= speed_min) || !std::isfinite(speed_max))
    fail("landing.speed_range = [" + num(speed_min) + ", " + num(speed_max) +
         "] must satisfy 0 < min <= max (m/s)");
  if (!(max_descent > 0) || !(max_descent < 0.5 * kPi))
    fail("landing.max_descent_deg = " + num(max_descent * 180 / kPi) + " must lie in (0, 90)");
  if (!(max_position() > -half_opening))
    fail("landing: no landing position admits a descent angle <= max_descent_deg = " +
         num(max_descent * 180 / kPi) + " with entry_depth = " + num(entry_depth) +
         " m in an opening of half-width " + num(half_opening) +
         " m; raise max_descent_deg or lower entry_depth");
  if (positions < 1 || speeds < 1 || angles < 1)
    fail("landing.positions/speeds/angles must be >= 1");
}

// ------------------------------------------------------------------------------ grids
int BrtBinning::nz() const { return grid_count(z_min, z_max, z_step); }
int BrtBinning::ngamma() const { return grid_count(gamma_min, gamma_max, gamma_step); }
int BrtBinning::z_bin(double z) const { return centred_bin(z, z_min, z_step, nz()); }
int BrtBinning::gamma_bin(double g) const { return centred_bin(g, gamma_min, gamma_step, ngamma()); }
int BrtIndexGrid::nz() const { return grid_count(z_min, z_max, z_step); }
int BrtIndexGrid::ngamma() const { return grid_count(gamma_min, gamma_max, gamma_step); }
int BrtIndexGrid::nspeed() const { return grid_count(speed_min, speed_max, speed_step); }

void BrtParams::validate(const std::string& where) const {
  landing.validate(where);
  auto fail = [&](const std::string& m) { throw Error(where + ": " + m); };
  if (!(horizon > 0) || !std::isfinite(horizon)) fail("horizon = " + num(horizon) + " must be > 0 (s)");
  if (!(dt > 0) || !(dt <= horizon)) fail("dt = " + num(dt) + " must lie in (0, horizon] (s)");
  if (!(max_rdot > 0) || !(max_zdot > 0)) fail("max_rdot and max_zdot must be > 0 (m/s)");
  auto range = [&](const char* name, double lo, double hi, double step) {
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo) || !(step > 0) ||
        (hi - lo) / step > 1e5)
      fail(std::string(name) + ": range [" + num(lo) + ", " + num(hi) + "] with step " + num(step) +
           " is invalid (need lo < hi, step > 0, at most 1e5 steps)");
  };
  range("bins.z", bins.z_min, bins.z_max, bins.z_step);
  range("bins.gamma", bins.gamma_min, bins.gamma_max, bins.gamma_step);
  range("index.z", index.z_min, index.z_max, index.z_step);
  range("index.gamma", index.gamma_min, index.gamma_max, index.gamma_step);
  range("index.speed", index.speed_min, index.speed_max, index.speed_step);
  if (!(index.gamma_min > -0.5 * kPi) || !(index.gamma_max < 0.5 * kPi))
    fail("index.gamma_range_deg must lie inside (-90, 90)");
  if (!(index.speed_min > 0)) fail("index.speed_range must start above 0 m/s");
  if (!(index.dt > 0) || !(index.dt <= 0.05)) fail("index.dt = " + num(index.dt) + " must lie in (0, 0.05] s");
  if (static_cast<double>(index.nz()) * index.ngamma() * index.nspeed() > 5e7)
    fail("index grid too large (z x gamma x speed > 5e7 nodes); use larger steps");
  // bounded build work: backward flight samples and forward index flight samples
  const double back = static_cast<double>(landing.count()) * (horizon / dt + 1);
  if (back > 2e7)
    fail("landing samples x (horizon / dt + 1) = " + num(back) + " backward flight samples, more than 2e7; "
         "use fewer landing samples or a larger dt");
  const double fwd = static_cast<double>(index.ngamma()) * index.nspeed() * (1.5 * horizon / index.dt + 1);
  if (fwd > 2e8)
    fail("index gamma x speed x (1.5 horizon / index.dt + 1) = " + num(fwd) +
         " forward flight samples, more than 2e8; use larger index steps or index.dt");
}

// ------------------------------------------------------------------------------ conversions
ObjectState to_object_state(const PlaneState& s) {
  ObjectState o;
  o.p = {s.r, 0.0, s.z};
  o.v = {s.rd, 0.0, s.zd};
  return o;
}

PlaneState to_plane_state(const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                          const Eigen::Vector3d& target, double* lateral) {
  Eigen::Vector2d d = (target - p).head<2>();
  const double dist = d.norm();
  Eigen::Vector2d u = dist > 1e-12 ? Eigen::Vector2d(d / dist) : Eigen::Vector2d(v.head<2>().normalized());
  if (!u.allFinite()) u = Eigen::Vector2d::UnitX();
  PlaneState s;
  s.r = -dist;
  s.z = p.z() - target.z();
  s.rd = v.head<2>().dot(u);
  s.zd = v.z();
  if (lateral) *lateral = -u.y() * v.x() + u.x() * v.y();
  return s;
}

const char* RequiredSpeed::status_name(Status s) {
  switch (s) {
    case Status::InTube: return "in tube";
    case Status::OutsideIndex: return "outside the index grid (height or pitch)";
    case Status::Unreachable: return "no indexed release speed lands at the target";
    case Status::OutsideLanding: return "landing velocity outside the landing set";
    case Status::TooFast: return "release velocity above max_rdot/max_zdot";
    case Status::TooLong: return "flight longer than the BRT horizon";
  }
  return "?";
}

// ------------------------------------------------------------------------------ build
namespace {

// Cubic Hermite on [0, 1] for a segment of duration h: value and derivative (per unit s).
struct Hermite {
  double y0, y1, m0, m1;  // m = dy/ds = h * dy/dt
  double at(double s) const {
    const double s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * y0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * y1 +
           (s3 - s2) * m1;
  }
  double slope(double s) const {
    const double s2 = s * s;
    return (6 * s2 - 6 * s) * y0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * y1 +
           (3 * s2 - 2 * s) * m1;
  }
};

}  // namespace

std::shared_ptr<Brt> Brt::build(const FlightModel& flight, const BrtParams& p, Progress* progress) {
  p.validate("brt");
  const auto t0 = std::chrono::steady_clock::now();
  auto brt = std::make_shared<Brt>();
  brt->params_ = p;

  // 1. Backward flights from every landing sample.
  const int steps = static_cast<int>(std::floor(p.horizon / p.dt + 1e-9));
  const int n_land = p.landing.count();
  brt->states_.reserve(static_cast<std::size_t>(n_land) * (steps + 1));
  std::vector<ObjectState> traj;
  for (int i = 0; i < n_land; ++i) {
    const PlaneState l = p.landing.sample(i);
    flight.sample(to_object_state(l), -p.dt, steps, traj);
    for (int k = 0; k <= steps; ++k) {
      const ObjectState& o = traj[k];
      const double rd = o.v.x(), zd = o.v.z();
      // written so NaN fails it: a backward flight with drag speeds up without bound and can
      // overflow to inf/NaN within the horizon (the pollen filter: 61 NaN states of 70 813)
      if (!(std::abs(rd) <= p.max_rdot && std::abs(zd) <= p.max_zdot && o.p.allFinite())) continue;
      BrtState s{o.p.x(), o.p.z(), rd, zd, std::hypot(rd, zd), std::atan2(zd, rd), k * p.dt, i};
      brt->states_.push_back(s);
    }
    if (progress) progress->add(1);
  }
  brt->finalize();
  brt->states_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  // 2. Index: forward flights from the origin for every (gamma, speed) of the grid; record where
  //    each trajectory descends through height -z_i (a release at height z_i above the target).
  const BrtIndexGrid& g = p.index;
  const int nz = g.nz(), ng = g.ngamma(), nv = g.nspeed();
  brt->index_.assign(static_cast<std::size_t>(nz) * ng * nv, Node{kNoLanding, kNoLanding, 0, 0});
  const double t_end = 1.5 * p.horizon;  // beyond the horizon to tell "too long" from "unreachable"
  const int isteps = static_cast<int>(std::ceil(t_end / g.dt));
  std::vector<char> done(nz);
  for (int ig = 0; ig < ng; ++ig) {
    const double gamma = g.gamma_min + ig * g.gamma_step;
    for (int iv = 0; iv < nv; ++iv) {
      const double v = g.speed_min + iv * g.speed_step;
      ObjectState s0;
      s0.v = {v * std::cos(gamma), 0.0, v * std::sin(gamma)};
      flight.sample(s0, g.dt, isteps, traj);
      std::fill(done.begin(), done.end(), 0);
      for (int k = 0; k < isteps; ++k) {
        const ObjectState &a = traj[k], &b = traj[k + 1];
        if (b.v.z() >= 0) continue;  // still rising at the end of the segment
        const Hermite hz{a.p.z(), b.p.z(), g.dt * a.v.z(), g.dt * b.v.z()};
        const Hermite hx{a.p.x(), b.p.x(), g.dt * a.v.x(), g.dt * b.v.x()};
        double s_top = 0;
        if (a.v.z() > 0) {  // apex inside: slope goes + -> -, bisect for its zero
          double lo = 0, hi = 1;
          for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (hz.slope(mid) > 0 ? lo : hi) = mid;
          }
          s_top = 0.5 * (lo + hi);
        }
        const double z_top = hz.at(s_top), z_bot = b.p.z();
        // Levels h = -z_i with z_bot <= h < z_top  <=>  -z_top < z_i <= -z_bot.
        const int i_lo = std::max(0, static_cast<int>(std::floor((-z_top - g.z_min) / g.z_step)) - 1);
        const int i_hi = std::min(nz - 1, static_cast<int>(std::ceil((-z_bot - g.z_min) / g.z_step)) + 1);
        for (int iz = i_lo; iz <= i_hi; ++iz) {
          if (done[iz]) continue;
          const double h = -(g.z_min + iz * g.z_step);
          if (!(h >= z_bot && h < z_top)) continue;
          double lo = s_top, hi = 1;  // hz decreasing on [s_top, 1]
          for (int it = 0; it < 60; ++it) {
            const double mid = 0.5 * (lo + hi);
            (hz.at(mid) > h ? lo : hi) = mid;
          }
          const double s = 0.5 * (lo + hi);
          Node& n = brt->index_[(static_cast<std::size_t>(iz) * ng + ig) * nv + iv];
          n.d = static_cast<float>(hx.at(s));
          n.t = static_cast<float>((k + s) * g.dt);
          n.lrd = static_cast<float>((1 - s) * a.v.x() + s * b.v.x());
          n.lzd = static_cast<float>((1 - s) * a.v.z() + s * b.v.z());
          done[iz] = 1;
        }
      }
    }
    if (progress) progress->add(1);
  }
  brt->index_runs();
  brt->build_seconds_ =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (const std::string bad = brt->content_problem(); !bad.empty())
    throw Error("BRT build (" + flight.alias() + "): " + bad + "; the flight model returned states the BRT cannot hold");
  return brt;
}

void Brt::finalize() {
  const BrtBinning& b = params_.bins;
  const int nz = b.nz(), ng = b.ngamma();
  const std::size_t nbins = static_cast<std::size_t>(nz) * ng;
  auto key = [&](const BrtState& s) -> std::size_t {
    const int iz = b.z_bin(s.z), ig = b.gamma_bin(s.gamma);
    if (iz < 0 || ig < 0) return nbins;
    return static_cast<std::size_t>(iz) * ng + ig;
  };
  std::vector<std::pair<std::size_t, std::uint32_t>> order(states_.size());
  for (std::size_t i = 0; i < states_.size(); ++i) order[i] = {key(states_[i]), static_cast<std::uint32_t>(i)};
  std::stable_sort(order.begin(), order.end(), [&](const auto& x, const auto& y) {
    if (x.first != y.first) return x.first < y.first;
    return states_[x.second].speed < states_[y.second].speed;
  });
  std::vector<BrtState> sorted;
  sorted.reserve(states_.size());
  bin_offsets_.assign(nbins + 1, 0);
  for (auto& [k, i] : order) {
    sorted.push_back(states_[i]);
    if (k < nbins) bin_offsets_[k + 1]++;
  }
  for (std::size_t k = 0; k < nbins; ++k) bin_offsets_[k + 1] += bin_offsets_[k];
  states_ = std::move(sorted);
  const double inf = std::numeric_limits<double>::infinity();
  lo_ = {inf, inf, inf, inf};
  hi_ = {-inf, -inf, -inf, -inf};
  for (const auto& s : states_) {
    lo_ = {std::min(lo_.r, s.r), std::min(lo_.z, s.z), std::min(lo_.rd, s.rd), std::min(lo_.zd, s.zd)};
    hi_ = {std::max(hi_.r, s.r), std::max(hi_.z, s.z), std::max(hi_.rd, s.rd), std::max(hi_.zd, s.zd)};
  }
}

// Per (z, gamma) node: the first speed with a landing and the last one of the increasing run of
// landing distances that follows it (the part where d(v) is invertible).
void Brt::index_runs() {
  const BrtIndexGrid& g = params_.index;
  const int nv = g.nspeed();
  const std::size_t nodes = static_cast<std::size_t>(g.nz()) * g.ngamma();
  runs_.assign(2 * nodes, nv);
  for (std::size_t k = 0; k < nodes; ++k) {
    const Node* n = &index_[k * nv];
    int m0 = 0;
    while (m0 < nv && std::isnan(n[m0].d)) ++m0;
    int m1 = m0;
    if (m0 < nv)
      while (m1 + 1 < nv && !std::isnan(n[m1 + 1].d) && n[m1 + 1].d > n[m1].d) ++m1;
    runs_[2 * k] = m0;
    runs_[2 * k + 1] = m1;
  }
  nz_ = g.nz(), ng_ = g.ngamma(), nv_ = nv;
  // Search starts for the inversion (see query()): any start gives the same result, these make
  // the walk from it short.
  bucket_start_.assign(nodes * kBuckets, 0);
  bucket_scale_.assign(nodes, 0.0f);
  for (std::size_t k = 0; k < nodes; ++k) {
    const Node* n = &index_[k * nv];
    const int m0 = runs_[2 * k], m1 = runs_[2 * k + 1];
    if (m0 >= nv || m1 <= m0) continue;
    const double d0 = n[m0].d, span = static_cast<double>(n[m1].d) - d0;
    if (!(span > 0)) continue;
    bucket_scale_[k] = static_cast<float>(kBuckets / span);
    int idx = m0;
    for (int b = 0; b < kBuckets; ++b) {
      const double edge = d0 + span * b / kBuckets;
      while (idx + 1 <= m1 - 1 && n[idx + 1].d <= edge) ++idx;
      bucket_start_[k * kBuckets + b] = static_cast<std::uint16_t>(idx);
    }
  }
}

std::span<const BrtState> Brt::bin(int iz, int ig) const {
  const int nz = params_.bins.nz(), ng = params_.bins.ngamma();
  if (iz < 0 || ig < 0 || iz >= nz || ig >= ng) return {};
  const std::size_t k = static_cast<std::size_t>(iz) * ng + ig;
  return std::span<const BrtState>(states_.data() + bin_offsets_[k], bin_offsets_[k + 1] - bin_offsets_[k]);
}

std::span<const BrtState> Brt::bin_at(double z, double gamma) const {
  return bin(params_.bins.z_bin(z), params_.bins.gamma_bin(gamma));
}

// ------------------------------------------------------------------------------ index query
namespace {
struct NodeHit {
  bool ok = false;
  double v = 0, t = 0, lrd = 0, lzd = 0;
};
}  // namespace

RequiredSpeed Brt::required_speed(double r, double z, double gamma) const {
  return query(r, z, gamma, true);
}

RequiredSpeed Brt::required_speed_core(double r, double z, double gamma) const {
  return query(r, z, gamma, false);
}

namespace {
// Interpolation weights in gamma of a node set (offset t in [0, 1] from node ig, t2 = t^2, t3 =
// t^3): 4 nodes ig-1..ig+2 Catmull-Rom; 3 nodes quadratic Lagrange, starting at ig (`right`) or
// at ig-1; 2 nodes linear.
void gamma_weights(int count, bool right, double t1, double t2, double t3, double cw[4]) {
  if (count == 4) {
    cw[0] = 0.5 * (-t1 + 2 * t2 - t3);
    cw[1] = 0.5 * (2 - 5 * t2 + 3 * t3);
    cw[2] = 0.5 * (t1 + 4 * t2 - 3 * t3);
    cw[3] = 0.5 * (-t2 + t3);
  } else if (count == 3 && right) {
    cw[0] = 0.5 * (t1 - 1) * (t1 - 2);
    cw[1] = -t1 * (t1 - 2);
    cw[2] = 0.5 * t1 * (t1 - 1);
  } else if (count == 3) {
    cw[0] = 0.5 * t1 * (t1 - 1);
    cw[1] = 1 - t2;
    cw[2] = 0.5 * t1 * (t1 + 1);
  } else {
    cw[0] = 1 - t1;
    cw[1] = t1;
  }
}
}  // namespace

namespace {
// Lower bound of the required speed from per-node bounds of w = 1/v^2 over a patch (see
// Brt::speed_lower_bound): the node sets of the gamma interpolation, each usable only when all its
// nodes reach the patch; weights >= 0 take the nodes' largest w, weights < 0 the smallest (the z
// weights (1 - wz, wz) make a value between the two rows' values).
struct Wb {
  bool reach = false;
  double wmax = 0, wmin = 0;
};
template <class NodeW>
double bound_from_nodes(int ig, int ng, double wg, NodeW&& node_w) {
  const double inf = std::numeric_limits<double>::infinity();
  const double t1 = wg, t2 = wg * wg, t3 = t2 * wg;
  double best_ub = -inf;
  auto try_set = [&](int first, int count) {
    if (first < 0 || first + count - 1 > ng - 1) return;
    double cw[4];
    gamma_weights(count, first == ig, t1, t2, t3, cw);
    double ub = 0;
    for (int b = 0; b < count; ++b) {
      const Wb w0 = node_w(0, first + b), w1 = node_w(1, first + b);
      if (!w0.reach || !w1.reach) return;  // this set is never used in the patch
      ub += cw[b] >= 0 ? cw[b] * std::max(w0.wmax, w1.wmax) : cw[b] * std::min(w0.wmin, w1.wmin);
    }
    best_ub = std::max(best_ub, ub);
  };
  try_set(ig - 1, 4);
  try_set(ig, 3);
  try_set(ig - 1, 3);
  try_set(ig, 2);
  if (!(best_ub > 0)) return inf;  // every usable set gives w <= 0 (Unreachable), or none is usable
  // Rounding of the interpolation: a relative safety margin far above double precision.
  return (1.0 - 1e-9) / std::sqrt(best_ub);
}
}  // namespace

double Brt::speed_lower_bound(double d_lo, double d_hi, int iz, double gamma) const {
  const double inf = std::numeric_limits<double>::infinity();
  const BrtIndexGrid& g = params_.index;
  const int ng = ng_, nv = nv_;
  if (!(d_lo <= d_hi) || iz < 0 || iz > nz_ - 2 || !std::isfinite(gamma)) return 0.0;
  const double fg = (gamma - g.gamma_min) / g.gamma_step;
  if (fg < 0 || fg > ng - 1) return inf;  // OutsideIndex
  const int ig = std::min(static_cast<int>(fg), ng - 2);
  auto node_w = [&](int row, int jg) {
    Wb out;
    const std::size_t node = static_cast<std::size_t>(iz + row) * ng + jg;
    const Node* n = &index_[node * nv];
    const int m0 = runs_[2 * node], m1 = runs_[2 * node + 1];
    if (m0 >= nv) return out;
    const double a = std::max(d_lo, static_cast<double>(n[m0].d));
    const double b = std::min(d_hi, static_cast<double>(n[m1].d));
    if (!(a <= b)) return out;
    // The node's speed rises with d (linear between grid speeds): at a it is at least the grid
    // speed at or below a, at b at most the grid speed at or above b.
    int lo = m0;
    while (lo + 1 <= m1 && n[lo + 1].d <= a) ++lo;
    int hi = m0;
    while (hi < m1 && n[hi].d < b) ++hi;
    const double vlo = g.speed_min + lo * g.speed_step, vhi = g.speed_min + hi * g.speed_step;
    out.reach = true;
    out.wmax = 1.0 / (vlo * vlo);
    out.wmin = 1.0 / (vhi * vhi);
    return out;
  };
  return bound_from_nodes(ig, ng, fg - ig, node_w);
}

template <class F>
void Brt::for_stencil_bins(double dd, int nd, int iz, int ig, F&& f) const {
  const int ng = ng_, nv = nv_;
  for (int row = 0; row < 2; ++row)
    for (int c = 0; c < 4; ++c) {
      const int jg = ig - 1 + c;
      if (jg < 0 || jg > ng - 1) continue;
      const std::size_t node = static_cast<std::size_t>(iz + row) * ng + jg;
      const Node* n = &index_[node * nv];
      const int m0 = runs_[2 * node], m1 = runs_[2 * node + 1];
      if (m0 >= nv) continue;
      int lo = m0, hi = m0;
      for (int k = 0; k < nd; ++k) {
        const double a = std::max(k * dd - 1e-9, static_cast<double>(n[m0].d));
        const double b = std::min((k + 1) * dd + 1e-9, static_cast<double>(n[m1].d));
        if (!(a <= b)) continue;
        while (lo + 1 <= m1 && n[lo + 1].d <= a) ++lo;
        while (hi < m1 && n[hi].d < b) ++hi;
        f(row * 4 + c, n, m0, m1, lo, hi, k);
      }
    }
}

void Brt::speed_lower_bounds(double dd, int nd, int iz, double gamma, double* out) const {
  const double inf = std::numeric_limits<double>::infinity();
  const BrtIndexGrid& g = params_.index;
  const int ng = ng_;
  if (nd <= 0) return;
  if (!(dd > 0) || iz < 0 || iz > nz_ - 2 || !std::isfinite(gamma)) {
    std::fill(out, out + nd, 0.0);
    return;
  }
  const double fg = (gamma - g.gamma_min) / g.gamma_step;
  if (fg < 0 || fg > ng - 1) {
    std::fill(out, out + nd, inf);
    return;
  }
  const int ig = std::min(static_cast<int>(fg), ng - 2);
  // Per node of the interpolation (2 rows x columns ig-1..ig+2): the bounds for every bin, by
  // pointers that only move forwards as the bins advance.
  std::vector<Wb> nb(static_cast<std::size_t>(8) * nd);
  for_stencil_bins(dd, nd, iz, ig, [&](int slot, const Node*, int, int, int lo, int hi, int k) {
    const double vlo = g.speed_min + lo * g.speed_step, vhi = g.speed_min + hi * g.speed_step;
    Wb& w = nb[slot * static_cast<std::size_t>(nd) + k];
    w.reach = true;
    w.wmax = 1.0 / (vlo * vlo);
    w.wmin = 1.0 / (vhi * vhi);
  });
  for (int k = 0; k < nd; ++k) {
    auto node_w = [&](int row, int jg) { return nb[(row * 4 + (jg - ig + 1)) * static_cast<std::size_t>(nd) + k]; };
    out[k] = bound_from_nodes(ig, ng, fg - ig, node_w);
  }
}

void Brt::landing_possible(double dd, int nd, int iz, double gamma, std::uint8_t* out) const {
  const BrtIndexGrid& g = params_.index;
  const int ng = ng_;
  if (nd <= 0) return;
  std::fill(out, out + nd, std::uint8_t{1});
  if (!(dd > 0) || iz < 0 || iz > nz_ - 2 || !std::isfinite(gamma)) return;
  const double fg = (gamma - g.gamma_min) / g.gamma_step;
  if (fg < 0 || fg > ng - 1) return;  // OutsideIndex everywhere: nothing to decide here
  const int ig = std::min(static_cast<int>(fg), ng - 2);
  const double wg = fg - ig, t1 = wg, t2 = wg * wg, t3 = t2 * wg;
  // Per node (2 rows x columns ig-1..ig+2) and bin: the range of landing rd, zd over the speed
  // indices an inversion within the bin's distances interpolates between.
  struct Range {
    bool reach = false;
    double rd0 = 0, rd1 = 0, zd0 = 0, zd1 = 0;
  };
  std::vector<Range> nr(static_cast<std::size_t>(8) * nd);
  for_stencil_bins(dd, nd, iz, ig, [&](int slot, const Node* n, int m0, int m1, int lo, int hi, int k) {
    Range& r = nr[slot * static_cast<std::size_t>(nd) + k];
    r.reach = true;
    const int first = std::max(m0, lo - 1);  // (an inversion at a = n[m1].d mixes m1 - 1 and m1)
    r.rd0 = r.rd1 = n[first].lrd;
    r.zd0 = r.zd1 = n[first].lzd;
    for (int m = first + 1; m <= std::min(hi + 1, m1); ++m) {
      r.rd0 = std::min(r.rd0, static_cast<double>(n[m].lrd)), r.rd1 = std::max(r.rd1, static_cast<double>(n[m].lrd));
      r.zd0 = std::min(r.zd0, static_cast<double>(n[m].lzd)), r.zd1 = std::max(r.zd1, static_cast<double>(n[m].lzd));
    }
  });
  const LandingSet& L = params_.landing;
  const double slack = 1e-9;  // interpolation round-off, far above double precision
  const double th_lo = L.min_descent(0.0) - 1e-12 - slack, th_hi = L.max_descent + 1e-12 + slack;
  const double v_lo = L.speed_min - 1e-12 - slack, v_hi = L.speed_max + 1e-12 + slack;
  for (int k = 0; k < nd; ++k) {
    bool possible = false;
    auto try_set = [&](int first, int count) {
      if (possible || first < 0 || first + count - 1 > ng - 1) return;
      double cw[4];
      gamma_weights(count, first == ig, t1, t2, t3, cw);
      double R0 = 0, R1 = 0, Z0 = 0, Z1 = 0;
      for (int b = 0; b < count; ++b) {
        const Range& x = nr[(0 * 4 + (first + b - ig + 1)) * static_cast<std::size_t>(nd) + k];
        const Range& y = nr[(1 * 4 + (first + b - ig + 1)) * static_cast<std::size_t>(nd) + k];
        if (!x.reach || !y.reach) return;  // this set is never used in the patch
        // (1 - wz) x + wz y lies in the hull of both rows' ranges, whatever wz in [0, 1]
        const double r0 = std::min(x.rd0, y.rd0), r1 = std::max(x.rd1, y.rd1);
        const double z0 = std::min(x.zd0, y.zd0), z1 = std::max(x.zd1, y.zd1);
        if (cw[b] >= 0) R0 += cw[b] * r0, R1 += cw[b] * r1, Z0 += cw[b] * z0, Z1 += cw[b] * z1;
        else R0 += cw[b] * r1, R1 += cw[b] * r0, Z0 += cw[b] * z1, Z1 += cw[b] * z0;
      }
      const double sr = slack * (1 + std::abs(R0) + std::abs(R1)), sz = slack * (1 + std::abs(Z0) + std::abs(Z1));
      R0 -= sr, R1 += sr, Z0 -= sz, Z1 += sz;
      if (!(R1 > 0)) return;  // contains() needs rd > 0
      // speed range over the box [R0, R1] x [Z0, Z1]
      const double cr = std::clamp(0.0, R0, R1), cz = std::clamp(0.0, Z0, Z1);
      const double smin = std::hypot(cr, cz);
      const double smax = std::max({std::hypot(R0, Z0), std::hypot(R0, Z1), std::hypot(R1, Z0), std::hypot(R1, Z1)});
      if (smax < v_lo || smin > v_hi) return;
      if (R0 > 0) {  // right half plane: atan2(-zd, rd) is continuous, extremes at the corners
        double tmin = std::numeric_limits<double>::infinity(), tmax = -tmin;
        for (double r : {R0, R1})
          for (double z : {Z0, Z1}) {
            const double th = std::atan2(-z, r);
            tmin = std::min(tmin, th), tmax = std::max(tmax, th);
          }
        if (tmax < th_lo || tmin > th_hi) return;
      }
      possible = true;
    };
    try_set(ig - 1, 4);
    try_set(ig, 3);
    try_set(ig - 1, 3);
    try_set(ig, 2);
    out[k] = possible ? 1 : 0;
  }
}

RequiredSpeed Brt::query(double r, double z, double gamma, bool edges) const {
  RequiredSpeed out;
  const BrtIndexGrid& g = params_.index;
  const int nz = nz_, ng = ng_, nv = nv_;
  if (!std::isfinite(r) || !std::isfinite(z) || !std::isfinite(gamma)) return out;
  const double fz = (z - g.z_min) / g.z_step, fg = (gamma - g.gamma_min) / g.gamma_step;
  if (fz < 0 || fg < 0 || fz > nz - 1 || fg > ng - 1) return out;
  const int iz = std::min(static_cast<int>(fz), nz - 2), ig = std::min(static_cast<int>(fg), ng - 2);
  const double wz = fz - iz, wg = fg - ig;

  // Invert the landing distance d(v) = target at one node: d is increasing in v over the node's
  // run of valid entries (checked when the index is built); linear interpolation between speeds.
  auto invert = [&](int jz, int jg, double target, bool clamp_lo, bool clamp_hi, NodeHit& h) {
    const std::size_t node = static_cast<std::size_t>(jz) * ng + jg;
    const Node* n = &index_[node * nv];
    const int m0 = runs_[2 * node], m1 = runs_[2 * node + 1];
    if (m0 >= nv) return false;
    if (target < n[m0].d) {
      if (!clamp_lo) return false;
      h = {true, g.speed_min + m0 * g.speed_step, n[m0].t, n[m0].lrd, n[m0].lzd};
      return true;
    }
    if (target > n[m1].d) {
      if (!clamp_hi) return false;
      h = {true, std::numeric_limits<double>::infinity(), n[m1].t, n[m1].lrd, n[m1].lzd};
      return true;
    }
    // lo: the last index in [m0, m1 - 1] with n[lo].d <= target (m0 when m1 == m0), hi = lo + 1:
    // what a bisection of the (strictly increasing) run gives, found by a short walk from the
    // bucket's start.
    int lo = m0, hi = m1;
    if (m1 > m0) {
      const float scale = bucket_scale_[node];
      if (scale > 0) {
        const double fb = (target - n[m0].d) * scale;
        const int b = fb <= 0 ? 0 : (fb >= kBuckets - 1 ? kBuckets - 1 : static_cast<int>(fb));
        lo = bucket_start_[node * kBuckets + b];
      }
      while (lo > m0 && n[lo].d > target) --lo;
      while (lo + 1 <= m1 - 1 && n[lo + 1].d <= target) ++lo;
      hi = lo + 1;
    }
    const double span = static_cast<double>(n[hi].d) - n[lo].d;
    const double w = hi == lo || span <= 0 ? 0.0 : (target - n[lo].d) / span;
    h.ok = true;
    h.v = g.speed_min + (lo + w * (hi - lo)) * g.speed_step;
    h.t = (1 - w) * n[lo].t + w * n[hi].t;
    h.lrd = (1 - w) * n[lo].lrd + w * n[hi].lrd;
    h.lzd = (1 - w) * n[lo].lzd + w * n[hi].lzd;
    return true;
  };

  // Interpolation: linear in z, Catmull-Rom cubic in gamma (4 nodes) where the outer nodes exist
  // and reach the target, else linear. The speed is interpolated as w = 1/v^2, which is exactly
  // linear in z for gravity (v^2 = g d^2 / (2 cos^2(gamma) (d tan(gamma) + z))) and smooth in gamma.
  double wgt[8];
  int nodes_z[8], nodes_g[8], nn = 0;
  NodeHit c[8];
  // Node sets in gamma, most accurate first: cubic (ig-1..ig+2), quadratic right (ig..ig+2),
  // quadratic left (ig-1..ig+1), linear (ig, ig+1). A set is used when all its nodes reach.
  auto try_set = [&](int first, int count) {
    if (first < 0 || first + count - 1 > ng - 1) return false;
    const double t1 = wg, t2 = wg * wg, t3 = t2 * wg;
    double cw[4];
    gamma_weights(count, first == ig, t1, t2, t3, cw);
    nn = 0;
    for (int a = 0; a < 2; ++a)
      for (int b = 0; b < count; ++b) {
        nodes_z[nn] = iz + a;
        nodes_g[nn] = first + b;
        wgt[nn] = (a ? wz : 1 - wz) * cw[b];
        if (!invert(nodes_z[nn], nodes_g[nn], -r, false, false, c[nn])) return false;
        ++nn;
      }
    return true;
  };
  if (!try_set(ig - 1, 4) && !try_set(ig, 3) && !try_set(ig - 1, 3) && !try_set(ig, 2)) {
    out.status = RequiredSpeed::Status::Unreachable;
    return out;
  }
  double w = 0, t = 0, lrd = 0, lzd = 0;
  for (int q = 0; q < nn; ++q) {
    w += wgt[q] / (c[q].v * c[q].v);
    t += wgt[q] * c[q].t;
    lrd += wgt[q] * c[q].lrd;
    lzd += wgt[q] * c[q].lzd;
  }
  if (!(w > 0)) {
    out.status = RequiredSpeed::Status::Unreachable;
    return out;
  }
  const double v = 1.0 / std::sqrt(w);
  out.speed = v;
  out.flight_time = t;
  out.landing_rd = lrd;
  out.landing_zd = lzd;
  const double a = params_.landing.half_opening;
  double wmin = 0, wmax = 0;
  for (int q = 0; q < nn && edges; ++q) {
    NodeHit e;
    invert(nodes_z[q], nodes_g[q], -r - a, true, true, e);
    wmin += wgt[q] / (e.v * e.v);
    invert(nodes_z[q], nodes_g[q], -r + a, true, true, e);
    wmax += std::isinf(e.v) ? 0.0 : wgt[q] / (e.v * e.v);
    if (std::isinf(e.v)) wmax = -1e300;  // some node cannot reach the far edge: unbounded
  }
  if (edges) {
    out.speed_min = std::min(v, 1.0 / std::sqrt(std::max(wmin, 1e-300)));
    out.speed_max = wmax > 0 ? std::max(v, 1.0 / std::sqrt(wmax)) : std::numeric_limits<double>::infinity();
  }
  if (std::abs(v * std::cos(gamma)) > params_.max_rdot || std::abs(v * std::sin(gamma)) > params_.max_zdot)
    out.status = RequiredSpeed::Status::TooFast;
  else if (t > params_.horizon)
    out.status = RequiredSpeed::Status::TooLong;
  else if (!params_.landing.contains({0.0, 0.0, lrd, lzd}))
    out.status = RequiredSpeed::Status::OutsideLanding;
  else
    out.status = RequiredSpeed::Status::InTube;
  return out;
}

// ------------------------------------------------------------------------------ serialisation
namespace {
void put_params(ByteWriter& w, const BrtParams& p) {
  const LandingSet& l = p.landing;
  for (double d : {l.half_opening, l.entry_depth, l.speed_min, l.speed_max, l.max_descent}) w.put(d);
  for (int i : {l.positions, l.speeds, l.angles}) w.put<std::int32_t>(i);
  for (double d : {p.horizon, p.dt, p.max_rdot, p.max_zdot, p.bins.z_min, p.bins.z_max, p.bins.z_step,
                   p.bins.gamma_min, p.bins.gamma_max, p.bins.gamma_step, p.index.z_min,
                   p.index.z_max, p.index.z_step, p.index.gamma_min, p.index.gamma_max,
                   p.index.gamma_step, p.index.speed_min, p.index.speed_max, p.index.speed_step,
                   p.index.dt})
    w.put(d);
  w.put<std::uint64_t>(p.object_description.size());
  w.put_bytes(p.object_description.data(), p.object_description.size());
}

BrtParams get_params(ByteReader& r) {
  BrtParams p;
  LandingSet& l = p.landing;
  for (double* d : {&l.half_opening, &l.entry_depth, &l.speed_min, &l.speed_max, &l.max_descent})
    *d = r.get<double>();
  for (int* i : {&l.positions, &l.speeds, &l.angles}) *i = r.get<std::int32_t>();
  for (double* d : {&p.horizon, &p.dt, &p.max_rdot, &p.max_zdot, &p.bins.z_min, &p.bins.z_max,
                    &p.bins.z_step, &p.bins.gamma_min, &p.bins.gamma_max, &p.bins.gamma_step,
                    &p.index.z_min, &p.index.z_max, &p.index.z_step, &p.index.gamma_min,
                    &p.index.gamma_max, &p.index.gamma_step, &p.index.speed_min,
                    &p.index.speed_max, &p.index.speed_step, &p.index.dt})
    *d = r.get<double>();
  const auto n = r.get<std::uint64_t>();
  if (n > 1 << 20) throw Error("BRT payload: object description of " + std::to_string(n) + " bytes");
  p.object_description.resize(n);
  r.get_bytes(p.object_description.data(), n);
  return p;
}
}  // namespace

std::vector<char> Brt::serialize() const {
  ByteWriter w;
  put_params(w, params_);
  w.put(build_seconds_);
  w.put(states_seconds_);
  w.put<std::uint64_t>(states_.size());
  w.put_bytes(states_.data(), states_.size() * sizeof(BrtState));
  w.put<std::uint64_t>(index_.size());
  w.put_bytes(index_.data(), index_.size() * sizeof(Node));
  return std::move(w.buf);
}

std::shared_ptr<Brt> Brt::deserialize(const std::vector<char>& payload) {
  ByteReader r(payload);
  auto brt = std::make_shared<Brt>();
  brt->params_ = get_params(r);
  brt->params_.validate("BRT payload");
  brt->build_seconds_ = r.get<double>();
  brt->states_seconds_ = r.get<double>();
  const auto ns = r.get<std::uint64_t>();
  if (ns > payload.size() / sizeof(BrtState)) throw Error("BRT payload: truncated state array");
  brt->states_.resize(ns);
  r.get_bytes(brt->states_.data(), ns * sizeof(BrtState));
  const auto ni = r.get<std::uint64_t>();
  const BrtIndexGrid& g = brt->params_.index;
  if (ni != static_cast<std::uint64_t>(g.nz()) * g.ngamma() * g.nspeed())
    throw Error("BRT payload: index size " + std::to_string(ni) + " does not match its grid");
  if (ni > payload.size() / sizeof(Node)) throw Error("BRT payload: truncated index array");
  brt->index_.resize(ni);
  r.get_bytes(brt->index_.data(), ni * sizeof(Node));
  if (!r.at_end()) throw Error("BRT payload: trailing bytes");
  brt->index_runs();
  if (const std::string bad = brt->content_problem(); !bad.empty()) throw Error("BRT payload: " + bad);
  brt->finalize();
  return brt;
}

std::string Brt::content_problem() const {
  const BrtParams& p = params_;
  const double t_max = p.horizon + p.dt;
  for (std::size_t i = 0; i < states_.size(); ++i) {
    const BrtState& s = states_[i];
    const bool finite = std::isfinite(s.r) && std::isfinite(s.z) && std::isfinite(s.rd) && std::isfinite(s.zd) &&
                        std::isfinite(s.speed) && std::isfinite(s.gamma) && std::isfinite(s.time_to_land);
    if (!finite) return "state " + std::to_string(i) + " is not finite";
    if (s.landing < 0 || s.landing >= p.landing.count())
      return "state " + std::to_string(i) + " names landing sample " + std::to_string(s.landing) + " of " +
             std::to_string(p.landing.count());
    if (std::abs(s.rd) > p.max_rdot * (1 + 1e-12) || std::abs(s.zd) > p.max_zdot * (1 + 1e-12) ||
        !(s.time_to_land >= 0 && s.time_to_land <= t_max) || std::abs(s.speed - std::hypot(s.rd, s.zd)) > 1e-9 * (1 + s.speed))
      return "state " + std::to_string(i) + " is out of range (velocity beyond max_rdot/max_zdot, time outside "
             "[0, horizon] or speed inconsistent)";
  }
  const double t_index = 1.5 * p.horizon + p.index.dt;
  for (std::size_t i = 0; i < index_.size(); ++i) {
    const Node& n = index_[i];
    const bool none = std::isnan(n.d) && std::isnan(n.t) && n.lrd == 0 && n.lzd == 0;  // "no landing"
    const bool landing = std::isfinite(n.d) && std::isfinite(n.lrd) && std::isfinite(n.lzd) && n.t >= 0 && n.t <= t_index;
    if (!none && !landing) return "index node " + std::to_string(i) + " is neither a landing (finite, time in range) nor empty";
  }
  return {};
}

}  // namespace throwkit
