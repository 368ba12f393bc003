#pragma once
// The scheduled FCL checker as of commit bcef81e (before the due-list / axis-distance rework),
// kept as a reference path for test_fcl and bench_fcl: same Params, same Result, same public
// API as fcl_check::CollisionChecker (collision_checker.hpp), and the plugin does not use it.
#include "throwkit_fcl/collision_checker.hpp"

namespace throwkit::fcl_check::v1 {

using fcl_check::Params;
using fcl_check::Result;

class CollisionChecker {
 public:
  CollisionChecker(const RobotModel& model, const ObjectModel* object, const Environment& env,
                   const Params& params);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  Result check_configuration(const Eigen::VectorXd& q, bool holding_object, double time = 0,
                             const Eigen::Vector2d& base_shift = Eigen::Vector2d::Zero()) const;
  Result check_trajectory(const Trajectory& traj) const;
  Result check_trajectory(const Trajectory& traj, const TargetBox& box, double depth) const;
  Result check_trajectory_box(const Trajectory& traj, const TargetBox& box, double depth) const;
  Result check_flight(const ObjectState& release, const TargetBox& box, double depth,
                      const FlightModel& flight) const;
  double sampling_step(const Trajectory& traj) const;
  double max_point_speed(const Eigen::VectorXd& qd_abs) const;
  double clearance() const;
  double self_test_margin() const;
  std::vector<int> surface_excluded() const;
  int self_pairs() const;
  std::string describe() const;

 private:
  Result sweep(const Trajectory& traj, bool scene, const TargetBox* box, double depth) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throwkit::fcl_check::v1
