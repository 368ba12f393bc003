#pragma once
// Online landing correction (issue 22, item 4; after TossingBot's residual idea: Zeng et al.,
// "TossingBot: Learning to Throw Arbitrary Objects with Residual Physics", RSS 2019): after each
// observed landing, a per-object model of the landing error is updated, and the next throw aims
// at the target minus the predicted error.
//
// The error is expressed in the throwing plane of each throw (unit u from the release point to
// the aim point, and its horizontal normal n): along-range error e_r = b0 + b1 * range, lateral
// error e_n = c0. Both are fitted by recursive least squares with forgetting factor `forgetting`
// (1 = no forgetting) from a zero prior with standard deviation `prior_std`. A model that is
// wrong in C_d or in the release delay makes a range-proportional along-range error, which b1
// absorbs; a constant offset goes into b0 and c0.
//
// Thread-safety: not thread-safe; one corrector per object and robot.
#include <Eigen/Core>

namespace throwkit::learning {

struct LandingCorrectionOptions {
  double forgetting = 1.0;  ///< RLS forgetting factor, in (0.5, 1]
  double prior_std = 1.0;   ///< prior std of the coefficients (m, and m per m of range)
};

class LandingCorrector {
 public:
  explicit LandingCorrector(const LandingCorrectionOptions& o = {});
  /// The point to aim at (horizontal) so that the landing hits `target`, given the release point.
  Eigen::Vector2d aim(const Eigen::Vector2d& release, const Eigen::Vector2d& target) const;
  /// Records a throw aimed at `aimed` from `release` that landed at `landed`.
  void update(const Eigen::Vector2d& release, const Eigen::Vector2d& aimed, const Eigen::Vector2d& landed);
  /// Predicted (along-range, lateral) error of a throw aimed `range` metres away.
  Eigen::Vector2d predicted_error(double range) const;
  int observations() const { return n_; }

 private:
  LandingCorrectionOptions o_;
  Eigen::Vector2d b_ = Eigen::Vector2d::Zero();  // along-range: b0 + b1 * range
  Eigen::Matrix2d P_;
  double c_ = 0, pc_;                             // lateral: c0 and its variance
  int n_ = 0;
};

}  // namespace throwkit::learning
