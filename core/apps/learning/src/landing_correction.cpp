// Online landing correction by recursive least squares (landing_correction.hpp).
#include "throwkit_apps/landing_correction.hpp"

#include <cmath>

#include "text_io.hpp"
#include "throwkit/error.hpp"

namespace throwkit::learning {

LandingCorrector::LandingCorrector(const LandingCorrectionOptions& o) : o_(o) {
  if (!(o.forgetting > 0.5 && o.forgetting <= 1))
    throw Error("landing correction: forgetting " + detail::num(o.forgetting) + " must be in (0.5, 1]");
  if (!(o.prior_std > 0) || !std::isfinite(o.prior_std))
    throw Error("landing correction: prior_std " + detail::num(o.prior_std) + " must be > 0");
  P_ = Eigen::Matrix2d::Identity() * o.prior_std * o.prior_std;
  pc_ = o.prior_std * o.prior_std;
}

Eigen::Vector2d LandingCorrector::predicted_error(double range) const { return {b_[0] + b_[1] * range, c_}; }

Eigen::Vector2d LandingCorrector::aim(const Eigen::Vector2d& release, const Eigen::Vector2d& target) const {
  // Fixed point: aim = target - error(aim); the error changes slowly with the range, so a few
  // iterations converge (|b1| < 1).
  Eigen::Vector2d a = target;
  for (int it = 0; it < 5; ++it) {
    const Eigen::Vector2d d = a - release;
    const double r = d.norm();
    if (!(r > 1e-9)) return target;
    const Eigen::Vector2d u = d / r, n(-u.y(), u.x());
    const Eigen::Vector2d e = predicted_error(r);
    a = target - e[0] * u - e[1] * n;
  }
  return a;
}

void LandingCorrector::update(const Eigen::Vector2d& release, const Eigen::Vector2d& aimed, const Eigen::Vector2d& landed) {
  if (!release.allFinite() || !aimed.allFinite() || !landed.allFinite())
    throw Error("landing correction: a release, aim or landing point is not finite");
  const Eigen::Vector2d d = aimed - release;
  const double r = d.norm();
  if (!(r > 1e-9)) throw Error("landing correction: the aim point is at the release point");
  const Eigen::Vector2d u = d / r, n(-u.y(), u.x());
  const Eigen::Vector2d e = landed - aimed;
  const double er = e.dot(u), en = e.dot(n);
  const double lam = o_.forgetting;
  const Eigen::Vector2d x(1.0, r);
  const Eigen::Vector2d k = P_ * x / (lam + x.dot(P_ * x));
  b_ += k * (er - x.dot(b_));
  P_ = (P_ - k * x.transpose() * P_) / lam;
  const double kc = pc_ / (lam + pc_);
  c_ += kc * (en - c_);
  pc_ = (pc_ - kc * pc_) / lam;
  ++n_;
}

}  // namespace throwkit::learning
