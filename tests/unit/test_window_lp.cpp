// The delay-robust window's dense problems (core/src/planner/window_lp.hpp):
// - minmax, min ||y||_inf s.t. A y = b solved through the LP's dual, against the exhaustive
//   vertex enumeration it replaced (minmax_enumerated), on seeded random 3 x 7 and 3 x 8 systems,
//   including a negligible column (a joint that does not move the point) and coplanar columns;
// - point_jdot_qd, Jdot(qd) qd of the Panda's flange point from joint axes and point Jacobian,
//   against a central difference of throwkit::jacobian along qd.
#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "../../core/src/planner/window_lp.hpp"
#include "throwkit/robot_model.hpp"

using namespace throwkit;

namespace {
const std::string kSrc = THROWKIT_SOURCE_DIR;

std::string str(const Eigen::MatrixXd& m) {
  std::ostringstream os;
  os.precision(17);
  os << m;
  return os.str();
}
}  // namespace

TEST(WindowLp, DualEqualsTheVertexEnumeration) {
  std::mt19937 rng(21);
  std::normal_distribution<double> N(0.0, 1.0);
  int cases = 0, dual = 0;
  for (int i = 0; i < 3000; ++i) {
    const int k = i % 2 ? 8 : 7;
    Eigen::MatrixXd A(3, k);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < k; ++c) A(r, c) = N(rng);
    if (i % 5 == 1) A.col(k - 1) *= 1e-17;                      // a joint that does not move the point
    if (i % 5 == 2) A.col(2) = 0.3 * A.col(0) - 1.7 * A.col(1);  // coplanar with two others
    const Eigen::Vector3d b(3 * N(rng), 3 * N(rng), 3 * N(rng));
    bool by_dual = false;
    const Eigen::VectorXd ye = planning::minmax_enumerated(A, b), yd = planning::minmax(A, b, &by_dual);
    dual += by_dual;
    const double te = ye.cwiseAbs().maxCoeff(), td = yd.cwiseAbs().maxCoeff();
    EXPECT_NEAR(td, te, 1e-9 * (1 + te)) << "case " << i << "\nA =\n" << str(A) << "\nb = " << str(b.transpose());
    EXPECT_LT((A * yd - b).norm(), 1e-8 * (1 + b.norm())) << "case " << i << "\nA =\n" << str(A);
    ++cases;
  }
  EXPECT_EQ(cases, 3000);
  // the dual decides nearly every case (the enumeration is only the degenerate cases' fallback)
  EXPECT_GT(dual, 2700) << dual << " of " << cases << " decided by the dual";
}

TEST(WindowLp, AnalyticJdotQdEqualsFiniteDifferences) {
  const RobotModel m = load_robot_model(kSrc + "/robots/panda/panda.urdf", kSrc + "/robots/panda/panda.limits.yaml");
  RobotWorkspace ws(m);
  const int n = m.dof();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto point_jacobian = [&](const Eigen::VectorXd& q, Eigen::Matrix<double, 3, Eigen::Dynamic>* Z) {
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
    jacobian(m, ws, q, J);
    if (Z) *Z = J.bottomRows<3>();
    return Eigen::Matrix<double, 3, Eigen::Dynamic>(J.topRows<3>());
  };
  for (int i = 0; i < 200; ++i) {
    Eigen::VectorXd q(n), qd(n);
    for (int j = 0; j < n; ++j) {
      q[j] = m.limits.q_min[j] + U(rng) * (m.limits.q_max[j] - m.limits.q_min[j]);
      qd[j] = (2 * U(rng) - 1) * m.limits.qd_max[j];
    }
    Eigen::Matrix<double, 3, Eigen::Dynamic> Z;
    const Eigen::Matrix<double, 3, Eigen::Dynamic> P = point_jacobian(q, &Z);
    const Eigen::Vector3d analytic = planning::point_jdot_qd(Z, P, qd);
    const double h = 1e-6;
    const Eigen::Vector3d fd = (point_jacobian(q + h * qd, nullptr) - point_jacobian(q - h * qd, nullptr)) / (2 * h) * qd;
    EXPECT_LT((analytic - fd).norm(), 1e-6 * (1 + fd.norm())) << "case " << i << " q " << str(q.transpose());
  }
}
