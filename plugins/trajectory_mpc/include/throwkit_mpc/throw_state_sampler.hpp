#pragma once
// Seeded random high-speed throw requests for a fixed-base arm (used by test_mpc and bench_mpc):
// start at rest at a random configuration, target at a random configuration with a joint
// velocity whose largest joint uses `speed_lo..speed_hi` of its limit, q_dd = 0, scaled down if
// needed so that the tool speed stays below `cart_fraction` of the Cartesian limit. Targets
// whose static torque (gravity + Coriolis at q_dd = 0) exceeds 90 % of a limit, or whose tool or
// body origins are below min_height + 2 cm, are redrawn (no generator can reach those).
// Thread-safety: draw() is const and builds its own workspace; concurrent calls need one rng each.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <random>

#include "throwkit/robot_model.hpp"
#include "throwkit/trajectory.hpp"

namespace throwkit::mpc {

struct ThrowStateSampler {
  const RobotModel& robot;
  double payload = 0, min_height = 0;
  double speed_lo = 0.6, speed_hi = 1.0, cart_fraction = 0.97;
  double q_margin = 0.15;  ///< rad kept from the position limits

  bool low(RobotWorkspace& ws, const Eigen::VectorXd& q) const {
    forward_kinematics(robot, ws, q);
    for (int b = 0; b < robot.dof(); ++b)
      if (ws.body_pose[static_cast<size_t>(b)].translation().z() < min_height + 0.02) return true;
    return ws.tool.translation().z() < min_height + 0.02;
  }

  Eigen::VectorXd random_q(std::mt19937_64& rng) const {
    const int n = robot.dof();
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i)
      q[i] = std::uniform_real_distribution<double>(robot.limits.q_min[i] + q_margin,
                                                    robot.limits.q_max[i] - q_margin)(rng);
    return q;
  }

  TrajectoryRequest draw(std::mt19937_64& rng) const {
    const int n = robot.dof();
    RobotWorkspace ws(robot);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, n);
    Eigen::VectorXd tau(n), z = Eigen::VectorXd::Zero(n);
    TrajectoryRequest r;
    for (;;) {
      r.start = JointState::zeros(n);
      r.target = JointState::zeros(n);
      r.start.q = random_q(rng);
      r.target.q = random_q(rng);
      if (low(ws, r.start.q) || low(ws, r.target.q)) continue;
      Eigen::VectorXd d(n);
      for (int i = 0; i < n; ++i) d[i] = std::uniform_real_distribution<double>(-1, 1)(rng) * robot.limits.qd_max[i];
      double worst = 0;
      for (int i = 0; i < n; ++i) worst = std::max(worst, std::abs(d[i]) / robot.limits.qd_max[i]);
      d *= std::uniform_real_distribution<double>(speed_lo, speed_hi)(rng) / worst;
      jacobian(robot, ws, r.target.q, J);
      const double sp = (J.topRows<3>() * d).norm();
      const double vmax = robot.cartesian.max_speed * cart_fraction;
      if (robot.cartesian.max_speed > 0 && sp > vmax) d *= vmax / sp;
      r.target.qd = d;
      inverse_dynamics(robot, ws, r.target.q, r.target.qd, z, tau, payload);
      bool ok = true;
      for (int i = 0; i < n; ++i)
        if (std::abs(tau[i]) > 0.9 * robot.limits.tau_max[i]) ok = false;
      if (ok) return r;
    }
  }
};

}  // namespace throwkit::mpc
