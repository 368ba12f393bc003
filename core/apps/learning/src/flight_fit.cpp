// Flight system identification with Ceres (the model and the stages: flight_fit.hpp).
#include "throwkit_apps/flight_fit.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <numeric>
#include <random>

#include "text_io.hpp"
#include "throwkit/error.hpp"

namespace throwkit::learning {

namespace {

using detail::num;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Physical constants of a fit, shared by every residual.
struct Physics {
  double k_per_cd;  // rho A / (2 m): k = k_per_cd * C_d
  double g;
  double h;  // RK4 step bound (s)
};

// One RK4 step of p'' = -g e_z - k |v - w| (v - w); state s = (p, v).
template <typename T>
void derivative(const T* s, const T& k, const T* w, double g, T* ds) {
  const T rx = s[3] - w[0], ry = s[4] - w[1], rz = s[5];
  const T speed2 = rx * rx + ry * ry + rz * rz;
  const T c = speed2 > T(1e-24) ? k * sqrt(speed2) : T(0);
  ds[0] = s[3];
  ds[1] = s[4];
  ds[2] = s[5];
  ds[3] = -c * rx;
  ds[4] = -c * ry;
  ds[5] = -g - c * rz;
}

template <typename T>
void rk4_step(T* s, const T& k, const T* w, double g, double h) {
  T k1[6], k2[6], k3[6], k4[6], tmp[6];
  derivative(s, k, w, g, k1);
  for (int i = 0; i < 6; ++i) tmp[i] = s[i] + 0.5 * h * k1[i];
  derivative(tmp, k, w, g, k2);
  for (int i = 0; i < 6; ++i) tmp[i] = s[i] + 0.5 * h * k2[i];
  derivative(tmp, k, w, g, k3);
  for (int i = 0; i < 6; ++i) tmp[i] = s[i] + h * k3[i];
  derivative(tmp, k, w, g, k4);
  for (int i = 0; i < 6; ++i) s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

// Advances s by dt in steps of at most h.
template <typename T>
void advance(T* s, const T& k, const T* w, double g, double dt, double h) {
  if (dt <= 0) return;
  const int n = std::max(1, int(std::ceil(dt / h - 1e-9)));
  for (int i = 0; i < n; ++i) rk4_step(s, k, w, g, dt / n);
}

// Residuals of one throw: predicted minus observed position at each kept sample (3 per sample),
// optionally through a Huber loss on the sample's 3-D residual (scale delta; 0 = plain).
struct TrackResidual {
  std::vector<double> t;
  std::vector<Eigen::Vector3d> p;
  Physics phys;
  double delta;

  template <typename T>
  bool operator()(const T* state, const T* cd, const T* wind, T* r) const {
    T s[6];
    for (int i = 0; i < 6; ++i) s[i] = state[i];
    const T k = T(phys.k_per_cd) * cd[0];
    double now = 0;
    for (size_t i = 0; i < t.size(); ++i) {
      advance(s, k, wind, phys.g, t[i] - now, phys.h);
      now = t[i];
      T e[3] = {s[0] - p[i].x(), s[1] - p[i].y(), s[2] - p[i].z()};
      if (delta > 0) {
        const T n2 = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
        if (n2 > T(delta * delta)) {
          const T n = sqrt(n2);
          const T f = sqrt((2.0 * delta * n - delta * delta) / n2);  // sqrt(rho(s) / s), Huber
          for (auto& x : e) x *= f;
        }
      }
      for (int j = 0; j < 3; ++j) r[3 * i + j] = e[j];
    }
    return true;
  }
};

// Per-throw initial state guess: p(t) = p0 + v0 t - g t^2 / 2 e_z by linear least squares.
std::array<double, 6> initial_guess(const Track& tr, double g, size_t n) {
  n = std::min(n, tr.t.size());
  Eigen::MatrixXd A(n, 2);
  Eigen::MatrixXd b(n, 3);
  for (size_t i = 0; i < n; ++i) {
    A(i, 0) = 1;
    A(i, 1) = tr.t[i];
    b.row(i) = tr.p[i].transpose();
    b(i, 2) += 0.5 * g * tr.t[i] * tr.t[i];
  }
  const Eigen::MatrixXd x = A.colPivHouseholderQr().solve(b);
  return {x(0, 0), x(0, 1), x(0, 2), x(1, 0), x(1, 1), x(1, 2)};
}

struct Sub {  // a throw's kept samples
  const Track* track;
  std::vector<char> keep;
};

struct Solution {
  std::vector<std::array<double, 6>> states;
  double cd = 0;
  std::array<double, 2> wind{0, 0};
  double ssr = 0;
  int n_resid = 0;
  bool converged = false;
  std::string report;
};

TrackResidual make_residual(const Sub& s, const Physics& phys, double delta) {
  TrackResidual r{{}, {}, phys, delta};
  for (size_t i = 0; i < s.track->t.size(); ++i)
    if (s.keep[i]) {
      r.t.push_back(s.track->t[i]);
      r.p.push_back(s.track->p[i]);
    }
  return r;
}

// Solves for the states (and C_d / wind where free) from `sol`'s values; fills ssr (plain,
// without the Huber loss) and the problem for a covariance query when `cov` is given.
void solve(const std::vector<Sub>& subs, const Physics& phys, double delta, bool cd_free, bool wind_free, Solution& sol,
           std::vector<double>* cov_out = nullptr) {
  ceres::Problem problem;
  for (size_t i = 0; i < subs.size(); ++i) {
    auto* f = new TrackResidual(make_residual(subs[i], phys, delta));
    const int nr = int(f->t.size()) * 3;
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<TrackResidual, ceres::DYNAMIC, 6, 1, 2>(f, nr), nullptr,
                             sol.states[i].data(), &sol.cd, sol.wind.data());
  }
  if (!cd_free) problem.SetParameterBlockConstant(&sol.cd);
  problem.SetParameterLowerBound(&sol.cd, 0, 0.0);
  if (!wind_free) problem.SetParameterBlockConstant(sol.wind.data());
  ceres::Solver::Options o;
  o.linear_solver_type = subs.size() > 1 ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  o.max_num_iterations = 100;
  o.function_tolerance = 1e-12;
  o.parameter_tolerance = 1e-12;
  o.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(o, &problem, &summary);
  sol.converged = summary.termination_type == ceres::CONVERGENCE;
  sol.report = summary.BriefReport();
  // plain SSR at the solution
  sol.ssr = 0;
  sol.n_resid = 0;
  for (size_t i = 0; i < subs.size(); ++i) {
    const TrackResidual f = make_residual(subs[i], phys, 0.0);
    std::vector<double> r(f.t.size() * 3);
    f(sol.states[i].data(), &sol.cd, sol.wind.data(), r.data());
    for (double x : r) sol.ssr += x * x;
    sol.n_resid += int(r.size());
  }
  if (!cov_out || !cd_free) return;
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.null_space_rank = -1;
  ceres::Covariance cov(co);
  std::vector<std::pair<const double*, const double*>> blocks = {{&sol.cd, &sol.cd}};
  if (wind_free) blocks.push_back({sol.wind.data(), sol.wind.data()});
  if (!cov.Compute(blocks, &problem)) throw Error("fit-flight: the covariance of the fit cannot be computed (rank-deficient Jacobian)");
  cov_out->assign(5, kNaN);
  cov.GetCovarianceBlock(&sol.cd, &sol.cd, cov_out->data());
  if (wind_free) {
    double w[4];
    cov.GetCovarianceBlock(sol.wind.data(), sol.wind.data(), w);
    (*cov_out)[1] = w[0];
    (*cov_out)[2] = w[3];
  }
}

// Per-sample 3-D residual norms of the solution (all samples, kept or not).
std::vector<std::vector<double>> residual_norms(const std::vector<Sub>& subs, const Physics& phys, const Solution& sol,
                                                std::vector<double>& components_kept) {
  std::vector<std::vector<double>> out(subs.size());
  components_kept.clear();
  for (size_t i = 0; i < subs.size(); ++i) {
    Sub all{subs[i].track, std::vector<char>(subs[i].track->t.size(), 1)};
    const TrackResidual f = make_residual(all, phys, 0.0);
    std::vector<double> r(f.t.size() * 3);
    f(sol.states[i].data(), &sol.cd, sol.wind.data(), r.data());
    for (size_t j = 0; j < f.t.size(); ++j) {
      out[i].push_back(std::sqrt(r[3 * j] * r[3 * j] + r[3 * j + 1] * r[3 * j + 1] + r[3 * j + 2] * r[3 * j + 2]));
      if (subs[i].keep[j])
        for (int c = 0; c < 3; ++c) components_kept.push_back(std::abs(r[3 * j + c]));
    }
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return kNaN;
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

// Gating rounds: reject samples beyond gate_sigma robust sigmas, refit by plain least squares.
// Returns the robust sigma of the last round.
double gate_and_refit(std::vector<Sub>& subs, const Physics& phys, const FlightFitOptions& o, bool wind_free, Solution& sol) {
  double sigma = kNaN;
  for (int round = 0; round < 3; ++round) {
    std::vector<double> comps;
    const auto norms = residual_norms(subs, phys, sol, comps);
    // 1 micrometre floor: noise-free data (median residual 0) must not reject every sample
    sigma = std::max(1e-6, 1.4826 * median(comps));
    bool changed = false;
    for (size_t i = 0; i < subs.size(); ++i) {
      int kept = 0;
      for (size_t j = 0; j < norms[i].size(); ++j) {
        const char keep = norms[i][j] <= o.gate_sigma * sigma;
        changed |= keep != subs[i].keep[j];
        subs[i].keep[j] = keep;
        kept += keep;
      }
      if (kept < kMinTrackSamples)
        throw Error("fit-flight: throw '" + subs[i].track->id + "' keeps only " + std::to_string(kept) + " of " +
                    std::to_string(norms[i].size()) + " samples after outlier rejection (gate " + num(o.gate_sigma) + " x " +
                    num(sigma) + " m); check its samples belong to one free flight, or raise --gate-sigma");
    }
    if (!changed && round > 0) break;
    solve(subs, phys, 0.0, true, wind_free, sol);
  }
  return sigma;
}

double bic(const Solution& s, int n_params) {
  const double n = s.n_resid;
  return n * std::log(s.ssr / n) + n_params * std::log(n);
}

void check_options(const FlightFitOptions& o) {
  auto bad = [](const std::string& key, double v, const std::string& want) {
    throw Error("fit-flight: " + key + " = " + num(v) + " is invalid: expected " + want);
  };
  if (!(o.mass > 0) || !std::isfinite(o.mass)) bad("mass", o.mass, "a finite value > 0 kg (object YAML)");
  if (!(o.reference_area > 0) || !std::isfinite(o.reference_area)) bad("reference_area", o.reference_area, "> 0 m^2 (object YAML)");
  if (!(o.table_drag_coefficient >= 0) || !(o.table_drag_coefficient <= 10)) bad("drag_coefficient", o.table_drag_coefficient, "[0, 10]");
  if (!(o.air_density > 0) || o.air_density > 100) bad("--air-density", o.air_density, "(0, 100] kg/m^3");
  if (!(o.gravity > 0) || o.gravity > 100) bad("--gravity", o.gravity, "(0, 100] m/s^2");
  if (!(o.holdout_fraction >= 0 && o.holdout_fraction <= 0.9)) bad("--holdout", o.holdout_fraction, "[0, 0.9]");
  if (!(o.predict_fraction > 0 && o.predict_fraction <= 1)) bad("--predict-from", o.predict_fraction, "(0, 1]");
  if (!(o.huber_scale > 0) || o.huber_scale > 10) bad("--huber-scale", o.huber_scale, "(0, 10] m");
  if (!(o.gate_sigma > 0) || o.gate_sigma > 1000) bad("--gate-sigma", o.gate_sigma, "(0, 1000]");
  if (!(o.wind_bic_margin >= 0) || !std::isfinite(o.wind_bic_margin)) bad("--wind-bic-margin", o.wind_bic_margin, ">= 0");
  if (!(o.integration_step > 0 && o.integration_step <= 0.02)) bad("integration_step", o.integration_step, "(0, 0.02] s");
}

// Splits the throws: held-out indices (seeded shuffle), the rest for fitting.
void split(size_t n, const FlightFitOptions& o, std::vector<size_t>& fit, std::vector<size_t>& hold) {
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937 rng(o.seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  size_t nh = size_t(std::lround(o.holdout_fraction * double(n)));
  if (o.holdout_fraction > 0 && nh == 0 && n >= 2) nh = 1;
  if (nh >= n) nh = n - 1;
  hold.assign(idx.begin(), idx.begin() + long(nh));
  fit.assign(idx.begin() + long(nh), idx.end());
  std::sort(hold.begin(), hold.end());
  std::sort(fit.begin(), fit.end());
}

// Landing error of one held-out throw with the dynamics (cd, wind) fixed.
double holdout_error(const Track& tr, double cd, const std::array<double, 2>& wind, const Physics& phys,
                     const FlightFitOptions& o) {
  const size_t n = std::max<size_t>(kMinTrackSamples, size_t(std::ceil(o.predict_fraction * double(tr.t.size()))));
  Track head{tr.id, {tr.t.begin(), tr.t.begin() + long(std::min(n, tr.t.size()))}, {}, {}, 0};
  head.p.assign(tr.p.begin(), tr.p.begin() + long(head.t.size()));
  Sub s{&head, std::vector<char>(head.t.size(), 1)};
  Solution sol;
  sol.states = {initial_guess(head, phys.g, head.t.size())};
  sol.cd = cd;
  sol.wind = wind;
  solve({s}, phys, o.huber_scale, false, false, sol);
  const auto& x = sol.states[0];
  const Eigen::Vector2d land = predict_landing({x[0], x[1], x[2]}, {x[3], x[4], x[5]}, tr.p.back().z(), cd,
                                               {wind[0], wind[1]}, o);
  return (land - tr.p.back().head<2>()).norm();
}

}  // namespace

Eigen::Vector2d predict_landing(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0, double z_land, double cd,
                                const Eigen::Vector2d& wind, const FlightFitOptions& o, double t_max) {
  const double k = o.air_density * o.reference_area / (2.0 * o.mass) * cd;
  const double w[2] = {wind.x(), wind.y()};
  double s[6] = {p0.x(), p0.y(), p0.z(), v0.x(), v0.y(), v0.z()};
  const double h = 1e-3;
  for (double t = 0; t < t_max; t += h) {
    double prev[6];
    std::copy(s, s + 6, prev);
    rk4_step(s, k, w, o.gravity, h);
    if (s[5] < 0 && prev[2] >= z_land && s[2] < z_land) {
      const double a = (prev[2] - z_land) / (prev[2] - s[2]);
      return {prev[0] + a * (s[0] - prev[0]), prev[1] + a * (s[1] - prev[1])};
    }
  }
  return {kNaN, kNaN};
}

FlightFitResult fit_flight(const std::vector<Track>& tracks, const FlightFitOptions& o) {
  check_options(o);
  if (tracks.empty()) throw Error("fit-flight: no throws to fit");
  for (const Track& tr : tracks)
    if (int(tr.t.size()) < kMinTrackSamples)
      throw Error("fit-flight: throw '" + tr.id + "' has " + std::to_string(tr.t.size()) + " samples; at least " +
                  std::to_string(kMinTrackSamples) + " are needed");
  std::vector<size_t> fit_idx, hold_idx;
  split(tracks.size(), o, fit_idx, hold_idx);
  const Physics phys{o.air_density * o.reference_area / (2.0 * o.mass), o.gravity, o.integration_step};

  std::vector<Sub> subs;
  Solution sol;
  for (size_t i : fit_idx) {
    subs.push_back({&tracks[i], std::vector<char>(tracks[i].t.size(), 1)});
    sol.states.push_back(initial_guess(tracks[i], o.gravity, tracks[i].t.size()));
  }
  sol.cd = o.table_drag_coefficient > 0 ? o.table_drag_coefficient : 0.5;
  solve(subs, phys, o.huber_scale, true, false, sol);  // 1. robust
  FlightFitResult r;
  r.noise_sigma_robust = gate_and_refit(subs, phys, o, false, sol);  // 2. gated least squares
  const int n_states = 6 * int(subs.size());
  r.bic_drag = bic(sol, n_states + 1);
  r.bic_wind = kNaN;
  Solution best = sol;
  if (o.try_wind) {  // 3. wind, kept by BIC
    Solution w = sol;
    std::vector<Sub> subs_w = subs;
    gate_and_refit(subs_w, phys, o, true, w);
    r.bic_wind = bic(w, n_states + 3);
    if (r.bic_wind < r.bic_drag - o.wind_bic_margin) {
      best = w;
      subs = subs_w;
      r.wind_fitted = true;
    }
  }
  std::vector<double> cov;
  solve(subs, phys, 0.0, true, r.wind_fitted, best, &cov);
  const int n_params = n_states + 1 + (r.wind_fitted ? 2 : 0);
  const double s2 = best.ssr / std::max(1, best.n_resid - n_params);
  r.drag_coefficient = best.cd;
  r.drag_coefficient_std = std::sqrt(cov[0] * s2);
  r.drag_constant = phys.k_per_cd * best.cd;
  r.wind = {best.wind[0], best.wind[1]};
  if (r.wind_fitted) r.wind_std = {std::sqrt(cov[1] * s2), std::sqrt(cov[2] * s2)};
  r.residual_rms = std::sqrt(best.ssr / best.n_resid);
  r.tracks_fit = int(subs.size());
  for (const Sub& s : subs) {
    r.samples_fit += int(s.keep.size());
    r.samples_rejected += int(std::count(s.keep.begin(), s.keep.end(), 0));
  }
  r.converged = best.converged;
  r.solver_report = best.report;

  double sum_b = 0, sum_a = 0;
  for (size_t i : hold_idx) {
    HoldoutLanding h{tracks[i].id, holdout_error(tracks[i], o.table_drag_coefficient, {0, 0}, phys, o),
                     holdout_error(tracks[i], best.cd, best.wind, phys, o)};
    sum_b += h.error_before;
    sum_a += h.error_after;
    r.holdout.push_back(h);
  }
  r.holdout_error_before = hold_idx.empty() ? kNaN : sum_b / double(hold_idx.size());
  r.holdout_error_after = hold_idx.empty() ? kNaN : sum_a / double(hold_idx.size());
  return r;
}

}  // namespace throwkit::learning
