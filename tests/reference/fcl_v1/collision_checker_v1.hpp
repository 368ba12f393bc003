#pragma once
// Reference for the FCL checker (throwkit_fcl/collision_checker.hpp): a scheduled checker with
// the same Params, Result and public API, whose whole Result but `samples` the shipped checker
// must reproduce (test_fcl FclChecker.SweepResultsAreIdenticalToThePreviousChecker, bench_fcl).
// It is the shipped checker of commit bcef81e, before its due-list and axis-distance schedule.
// Library throwkit_reference_fcl_v1 (tests and benchmarks only).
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
