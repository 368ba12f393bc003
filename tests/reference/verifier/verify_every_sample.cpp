#include "verify_every_sample.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "throwkit/error.hpp"

namespace throwkit::reference {

namespace {
// The earliest of the violations offered (the first offered among equal times).
void offer(std::optional<Violation>& v, Quantity q, int dof, double t, double value, double limit) {
  if (!v || t < v->time) v = Violation{q, dof, t, value, limit};
}
}  // namespace

std::optional<Violation> verify_every_sample(const Trajectory& traj, const RobotModel& model,
                                             const VerifyOptions& opt) {
  const int na = model.dof(), n = traj.dofs();
  if (n != na && n != model.total_dof()) throw Error("verify_every_sample: trajectory has " + std::to_string(n) + " DoFs");
  KinematicLimits lim = kinematic_limits(model);
  if (n != lim.dofs()) {
    lim.q_min.conservativeResize(n);
    lim.q_max.conservativeResize(n);
    lim.qd_max.conservativeResize(n);
    lim.qdd_max.conservativeResize(n);
    lim.qddd_max.conservativeResize(n);
  }
  std::optional<Violation> v = verify_kinematics(traj, lim, opt);
  const bool torque = opt.check_torque && model.limits.tau_max.size() == na;
  const bool cart = opt.check_cartesian && model.cartesian.max_speed > 0;
  if (!torque && !cart) return v;
  if (!(opt.dt > 0)) throw Error("verify_every_sample: dt must be > 0");
  const double t_end = opt.t_end >= 0 ? std::min(opt.t_end, traj.duration()) : traj.duration();
  const double c_end = opt.cartesian_until >= 0 ? std::min(opt.cartesian_until, t_end) : t_end;
  if (!std::isfinite(t_end)) throw Error("verify_every_sample: duration is not finite");
  // the samples: k dt below the end, the end, every segment boundary up to the end
  std::vector<double> times;
  for (long k = 0; static_cast<double>(k) * opt.dt < t_end; ++k) times.push_back(static_cast<double>(k) * opt.dt);
  times.push_back(t_end);
  for (int i = 0; i < n; ++i)
    for (const auto& s : traj.segments(i))
      if (s.t0 <= t_end) times.push_back(s.t0);
  std::sort(times.begin(), times.end());
  RobotWorkspace ws(model);
  Eigen::VectorXd q(n), qd(n), qdd(n), tau(na);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, na);
  for (const double t : times) {
    if (v && t > v->time) break;
    traj.sample(t, q, qd, qdd);
    if (torque) {
      inverse_dynamics(model, ws, q.head(na), qd.head(na), qdd.head(na), tau, opt.payload_mass);
      for (int i = 0; i < na; ++i)
        if (std::abs(tau[i]) > model.limits.tau_max[i] + opt.torque_tolerance) {
          offer(v, Quantity::torque, i, t, tau[i], model.limits.tau_max[i]);
          break;
        }
    }
    if (cart && t <= c_end) {
      jacobian(model, ws, q.head(na), J);
      Eigen::Vector3d vel = J.topRows<3>() * qd.head(na);
      if (n == na + 2) vel.head<2>() += qd.tail<2>();  // base translation carries the arm
      const double sp = vel.norm();
      if (sp > model.cartesian.max_speed + opt.tolerance)
        offer(v, Quantity::cartesian_speed, -1, t, sp, model.cartesian.max_speed);
    }
  }
  return v;
}

}  // namespace throwkit::reference
