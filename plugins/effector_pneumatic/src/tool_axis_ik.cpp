// Damped least-squares IK for a static tool pose on the tool axis (see
// throwkit_pneumatic/tool_axis_ik.hpp).
#include "throwkit_pneumatic/tool_axis_ik.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "throwkit/error.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit {

namespace {
Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}
}  // namespace

ToolAxisIk solve_tool_axis_ik(const RobotModel& model, RobotWorkspace& ws, const Eigen::Vector3d& point,
                              const Eigen::Vector3d& axis_in, double offset, const Eigen::VectorXd& seed,
                              int max_iterations, double damping) {
  const int n = model.dof();
  if (seed.size() < n) throw Error("solve_tool_axis_ik: seed has " + std::to_string(seed.size()) + " entries");
  require_finite(point, "IK target point");
  require_finite(axis_in, "IK target axis");
  if (!(axis_in.norm() > 1e-9)) throw Error("solve_tool_axis_ik: zero axis");
  const Eigen::Vector3d axis = axis_in.normalized();
  const Eigen::VectorXd lo = model.limits.q_min.array() + 1e-4, hi = model.limits.q_max.array() - 1e-4;
  ToolAxisIk r;
  r.q = seed.head(n).cwiseMax(lo).cwiseMin(hi);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
  Eigen::Matrix<double, 5, Eigen::Dynamic> A(5, n);
  Eigen::Matrix<double, 5, 1> e;
  for (int it = 0; it <= max_iterations; ++it) {
    jacobian(model, ws, r.q, J);
    const Eigen::Vector3d z = ws.tool.linear().col(2);
    const Eigen::Vector3d c = ws.tool.translation() + offset * z;
    const Eigen::Vector3d ep = point - c;
    Eigen::Vector3d er = z.cross(axis);
    const double ang = std::atan2(er.norm(), z.dot(axis));
    if (er.norm() > 1e-12) er *= ang / er.norm();
    else if (z.dot(axis) < 0) er = ws.tool.linear().col(0) * M_PI;  // antiparallel: turn about x
    r.position_error = ep.norm();
    r.angle_error = ang;
    r.iterations = it;
    if (r.position_error < 1e-6 && r.angle_error < 1e-6) {
      r.ok = true;
      return r;
    }
    if (it == max_iterations) break;
    // Two directions normal to z carry the axis error; rotation about z is free.
    const Eigen::Vector3d e1 = ws.tool.linear().col(0), e2 = ws.tool.linear().col(1);
    A.topRows<3>() = J.topRows<3>() - skew(offset * z) * J.bottomRows<3>();
    A.row(3) = e1.transpose() * J.bottomRows<3>();
    A.row(4) = e2.transpose() * J.bottomRows<3>();
    e << ep, e1.dot(er), e2.dot(er);
    const Eigen::Matrix<double, 5, 5> H = A * A.transpose() + damping * damping * Eigen::Matrix<double, 5, 5>::Identity();
    Eigen::VectorXd dq = A.transpose() * H.ldlt().solve(e);
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > 0.2) dq *= 0.2 / big;
    r.q = (r.q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  r.ok = r.position_error < 1e-5 && r.angle_error < 1e-4;
  return r;
}

}  // namespace throwkit
