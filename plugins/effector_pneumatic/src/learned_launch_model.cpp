// Learned launch model: ridge regression on standardised polynomial features, fitted from a throw
// log with a seeded train / validation / test split (see throwkit_pneumatic/launch_model.hpp).
#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <functional>
#include <numeric>
#include <random>

#include "throwkit/error.hpp"
#include "throwkit_pneumatic/launch_model.hpp"

namespace throwkit {

namespace {
// Exponent vectors of every monomial of total degree 1..degree in n variables.
std::vector<std::vector<int>> monomials(int n, int degree) {
  std::vector<std::vector<int>> out;
  std::vector<int> e(n, 0);
  std::function<void(int, int)> rec = [&](int i, int left) {
    if (i == n) {
      const int d = std::accumulate(e.begin(), e.end(), 0);
      if (d >= 1) out.push_back(e);
      return;
    }
    for (int k = 0; k <= left; ++k) {
      e[i] = k;
      rec(i + 1, left - k);
    }
    e[i] = 0;
  };
  rec(0, degree);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const int da = std::accumulate(a.begin(), a.end(), 0), db = std::accumulate(b.begin(), b.end(), 0);
    return da != db ? da < db : a > b;
  });
  return out;
}
}  // namespace

void LearnedLaunchModel::features(const double* x, double* out) const {
  double z[5];
  for (int i = 0; i < nin_; ++i) z[i] = (x[i] - mean_[i]) / scale_[i];
  out[0] = 1.0;
  for (size_t m = 0; m < monomials_.size(); ++m) {
    double v = 1.0;
    for (int i = 0; i < nin_; ++i)
      for (int k = 0; k < monomials_[m][i]; ++k) v *= z[i];
    out[m + 1] = v;
  }
}

namespace {
// The rows the fit uses (opt.object's, or all), after checking the options; throws
// throwkit::Error naming `source` for bad options, fewer than 10 rows or a missing target value.
std::vector<ThrowLogRow> fit_rows(const std::vector<ThrowLogRow>& all, const LearnedFitOptions& opt,
                                  const std::string& source) {
  if (opt.target != "exit_speed" && opt.target != "distance")
    throw Error(source + ": learned launch model target '" + opt.target + "' must be exit_speed or distance");
  if (opt.degree < 1 || opt.degree > 3)
    throw Error(source + ": polynomial degree " + std::to_string(opt.degree) + " must be 1, 2 or 3");
  if (!(opt.train > 0 && opt.validation > 0 && opt.train + opt.validation < 1))
    throw Error(source + ": split shares train " + std::to_string(opt.train) + ", validation " +
                std::to_string(opt.validation) + " must be > 0 and leave a test share");
  if (opt.lambdas.empty()) throw Error(source + ": empty ridge lambda grid");
  std::vector<ThrowLogRow> rows;
  for (const auto& r : all)
    if (opt.object.empty() || r.object == opt.object) rows.push_back(r);
  if (rows.size() < 10)
    throw Error(source + ": " + std::to_string(rows.size()) + " rows" +
                (opt.object.empty() ? "" : " for object '" + opt.object + "'") +
                "; the learned launch model needs at least 10 (check --object / log_object)");
  const bool speed = opt.target == "exit_speed";
  for (const auto& r : rows)
    if (!std::isfinite(speed ? r.exit_speed : r.distance))
      throw Error(source + ":" + std::to_string(r.line) + ": no " + (speed ? "exit_speed_mps" : "distance_m") +
                  " value for the learned model's target");
  return rows;
}

// Row indices of the train / validation / test sets: a seeded shuffle of 0..n-1, cut by the shares.
struct Split {
  std::vector<int> train, validation, test;
};
Split split_rows(int n, const LearnedFitOptions& opt, const std::string& source) {
  std::vector<int> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::mt19937 rng(opt.seed);
  std::shuffle(idx.begin(), idx.end(), rng);
  const int ntr = std::max(1, static_cast<int>(std::lround(opt.train * n)));
  const int nva = std::max(1, static_cast<int>(std::lround(opt.validation * n)));
  if (n - ntr - nva < 1) throw Error(source + ": too few rows for a test set");
  auto subset = [&](int b, int e) { return std::vector<int>(idx.begin() + b, idx.begin() + e); };
  return {subset(0, ntr), subset(ntr, ntr + nva), subset(ntr + nva, n)};
}

Eigen::VectorXd select(const Eigen::VectorXd& y, const std::vector<int>& rows) {
  Eigen::VectorXd t(rows.size());
  for (size_t k = 0; k < rows.size(); ++k) t[k] = y[rows[k]];
  return t;
}

// Ridge solution on design A (intercept column 0 not penalised), lambda scaled by the row count.
Eigen::VectorXd ridge(const Eigen::MatrixXd& A, const Eigen::VectorXd& y, double lambda) {
  Eigen::MatrixXd H = A.transpose() * A;
  for (int j = 1; j < A.cols(); ++j) H(j, j) += lambda * static_cast<int>(A.rows());
  return Eigen::VectorXd(H.ldlt().solve(A.transpose() * y));
}

double rmse(const Eigen::MatrixXd& A, const Eigen::VectorXd& t, const Eigen::VectorXd& b) {
  return std::sqrt((A * b - t).squaredNorm() / static_cast<double>(t.size()));
}
}  // namespace

// Standardise on the training rows (constant columns keep scale 1).
void LearnedLaunchModel::standardise(const Eigen::MatrixXd& X, const std::vector<int>& train) {
  const int ntr = static_cast<int>(train.size());
  mean_ = Eigen::VectorXd::Zero(nin_);
  scale_ = Eigen::VectorXd::Ones(nin_);
  for (int j = 0; j < nin_; ++j) {
    double s = 0, s2 = 0;
    for (int i : train) s += X(i, j);
    const double mu = s / ntr;
    for (int i : train) s2 += (X(i, j) - mu) * (X(i, j) - mu);
    const double sd = std::sqrt(s2 / ntr);
    mean_[j] = mu;
    scale_[j] = sd > 1e-12 ? sd : 1.0;
  }
}

Eigen::MatrixXd LearnedLaunchModel::design(const Eigen::MatrixXd& X, const std::vector<int>& rows) const {
  const int F = static_cast<int>(monomials_.size()) + 1;
  Eigen::MatrixXd A(rows.size(), F);
  Eigen::VectorXd f(F);
  for (size_t k = 0; k < rows.size(); ++k) {
    double x[5];
    for (int j = 0; j < nin_; ++j) x[j] = X(rows[k], j);
    features(x, f.data());
    A.row(k) = f.transpose();
  }
  return A;
}

LearnedLaunchModel LearnedLaunchModel::fit(const std::vector<ThrowLogRow>& all, const LearnedFitOptions& opt,
                                           const std::string& source) {
  const std::vector<ThrowLogRow> rows = fit_rows(all, opt, source);
  const bool speed = opt.target == "exit_speed";
  LearnedLaunchModel m;
  // The log has no mass column: with several objects the object's index is a fifth input.
  m.nin_ = opt.object.empty() ? 5 : 4;
  std::vector<std::string> names;
  for (const auto& r : rows)
    if (std::find(names.begin(), names.end(), r.object) == names.end()) names.push_back(r.object);
  const int N = static_cast<int>(rows.size());
  Eigen::MatrixXd X(N, m.nin_);
  Eigen::VectorXd y(N);
  for (int i = 0; i < N; ++i) {
    const auto& r = rows[i];
    X(i, 0) = r.pressure_bar;
    X(i, 1) = r.valve_ms;
    X(i, 2) = r.tool_height;
    X(i, 3) = r.tool_pitch_deg;
    if (m.nin_ == 5) X(i, 4) = std::find(names.begin(), names.end(), r.object) - names.begin();
    y[i] = speed ? r.exit_speed : r.distance;
  }
  const Split sp = split_rows(N, opt, source);
  m.standardise(X, sp.train);
  m.monomials_ = monomials(m.nin_, opt.degree);
  const Eigen::MatrixXd Atr = m.design(X, sp.train), Ava = m.design(X, sp.validation), Ate = m.design(X, sp.test);
  const Eigen::VectorXd ytr = select(y, sp.train), yva = select(y, sp.validation), yte = select(y, sp.test);
  double best = INFINITY, best_lambda = opt.lambdas.front();
  for (double l : opt.lambdas) {
    if (!(l >= 0) || !std::isfinite(l)) throw Error(source + ": ridge lambda " + std::to_string(l) + " must be >= 0");
    const double e = rmse(Ava, yva, ridge(Atr, ytr, l));
    if (e < best) {
      best = e;
      best_lambda = l;
    }
  }
  m.beta_ = ridge(Atr, ytr, best_lambda);
  FitReport& rep = m.report_;
  rep.object = opt.object.empty() ? "(all)" : opt.object;
  rep.target = opt.target;
  rep.n_train = static_cast<int>(sp.train.size());
  rep.n_validation = static_cast<int>(sp.validation.size());
  rep.n_test = static_cast<int>(sp.test.size());
  rep.features = static_cast<int>(Atr.cols());
  rep.degree = opt.degree;
  rep.lambda = best_lambda;
  rep.rmse_train = rmse(Atr, ytr, m.beta_);
  rep.rmse_validation = rmse(Ava, yva, m.beta_);
  rep.rmse_test = rmse(Ate, yte, m.beta_);
  rep.max_abs_test = (Ate * m.beta_ - yte).cwiseAbs().maxCoeff();
  rep.pressure_min = INFINITY;
  rep.pressure_max = -INFINITY;
  for (int i : sp.train) {
    rep.pressure_min = std::min(rep.pressure_min, X(i, 0));
    rep.pressure_max = std::max(rep.pressure_max, X(i, 0));
  }
  return m;
}

double LearnedLaunchModel::predict(double p, double valve_ms, double h, double pitch_deg, double mass) const {
  double x[5] = {p, valve_ms, h, pitch_deg, mass};
  double f[64];
  const int F = static_cast<int>(monomials_.size()) + 1;
  if (F > 64) throw Error("learned launch model: too many features");
  features(x, f);
  double s = 0;
  for (int j = 0; j < F; ++j) s += beta_[j] * f[j];
  return s;
}

PressureSolution LearnedLaunchModel::pressure_for(double speed, const LaunchConditions& c,
                                                  double max_bar) const {
  PressureSolution s = LaunchModel::pressure_for(speed, c, max_bar);
  if (!s.in_range) return s;
  // Relative slack so that a pressure at the edge of the log (bisection round-off) still counts.
  const double lo = report_.pressure_min, hi = report_.pressure_max, tol = 1e-9 * std::max(1.0, hi);
  if (s.pressure_bar >= lo - tol && s.pressure_bar <= hi + tol) return s;
  std::ostringstream os;
  os.precision(2);
  os << std::fixed << "exit speed " << speed << " m/s needs " << s.pressure_bar
     << " bar by the learned launch model, outside the pressures of its throw log [" << lo << ", " << hi
     << "] bar (" << report_.object << "); the regression is not extrapolated: log throws at that pressure"
     << " or use launch_model: physics";
  s.in_range = false;
  s.reason = os.str();
  return s;
}

double LearnedLaunchModel::exit_speed(double p, const LaunchConditions& c) const {
  if (report_.target != "exit_speed")
    throw Error("learned launch model was fitted to '" + report_.target +
                "'; planning needs a model of the exit speed (fit with target exit_speed)");
  if (nin_ == 5)
    throw Error("learned launch model was fitted to several objects at once; fit one per object (log_object)");
  return predict(p, c.valve_s * 1e3, c.tool_height, c.tool_pitch * 180 / M_PI, c.mass);
}

}  // namespace throwkit
