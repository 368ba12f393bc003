// feasibility/fcl: collision checks of a throw with FCL (checks; handles a mobile base).
// See include/throwkit_fcl/collision_checker.hpp for what is checked and the sampling bound.
//
// Parameters (all optional):
//   clearance: 0.02          # m, distance kept from the mounting surface (default: the config's
//                            #   mounting_surface.clearance)
//   sample_fraction: 0.5     # max motion of any point between samples, as a fraction of clearance
//   max_step: 0.01           # s, upper bound of the sampling step
//   self_margin: 0.0         # m, extra distance between robot primitives (on top of f * clearance)
//   check_object: true       # the held object (until release) against surface, base and links
//   check_self: true         # links against the robot's own base and each other
//   check_flight: true       # the object's flight against the target box walls (needs flight)
//   check_target_box: true   # robot links and held object vs the target box's walls and floor
//   mounting_in_world: false # mobile base: the surface stays in the world as the base moves
//   rim_thickness: 0.005     # m, target box wall thickness
//   rim_clearance: 0.0       # m, extra distance the flying object keeps from the walls
//   flight_max_time: 3.0     # s
//   reference_q: [...]       # reference configuration for the allowed pairs (default: midpoint)
//   allowed_pairs: [[panda_link5, panda_link7]]   # body pairs never checked ('base', 'object')
//
// Thread-safety: after configure(), check() may be called from several threads at once.
#include <throwkit/error.hpp>
#include <throwkit/feasibility.hpp>
#include <throwkit/flight_model.hpp>
#include <throwkit/object_model.hpp>
#include <throwkit/register_plugin.hpp>
#include <throwkit/robot_model.hpp>
#include <throwkit/trajectory.hpp>
#include <throwkit/yaml_reader.hpp>

#include "throwkit_fcl/collision_checker.hpp"

namespace {
using namespace throwkit;

class FclFeasibility : public FeasibilityChecker {
 public:
  void configure(const PluginContext& ctx, const YamlReader& params) override {
    if (!ctx.robot || !ctx.env)
      throw Error("feasibility/fcl: needs a robot and an environment in its context (" +
                  ctx.config_file + ")");
    params_ = fcl_check::Params::load(params);
    robot_ = ctx.robot;
    object_ = ctx.object;
    env_ = ctx.env;
    flight_ = ctx.flight;
    checker_ = std::make_unique<fcl_check::CollisionChecker>(*robot_, object_, *env_, params_);
  }

  FeasibilityCapabilities capabilities() const override {
    return {.proposes = false, .checks = true, .mobile_base = true};
  }

 private:
  // Object centre position and velocity (start frame) for a full joint state.
  ObjectState object_state(const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                           const Eigen::Vector2d& shift) const {
    const RobotModel& m = *robot_;
    RobotWorkspace ws(m);
    Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, m.dof());
    jacobian(m, ws, q.head(m.dof()), J);
    const Eigen::Isometry3d obj = ws.tool * (object_ ? object_->grasp : Eigen::Isometry3d::Identity());
    const Eigen::Matrix<double, 6, 1> tw = J * qd.head(m.dof());
    ObjectState s;
    s.p = obj.translation();
    s.p.head<2>() += shift;
    s.v = tw.head<3>() + tw.tail<3>().cross(obj.translation() - ws.tool.translation());
    if (m.base.present && qd.size() == m.total_dof()) s.v.head<2>() += qd.tail<2>();
    return s;
  }

  CheckResult do_check(const ThrowQuery& query, const ThrowCandidate& cand,
                       const Trajectory* traj) const override {
    const RobotModel& m = *robot_;
    const int n = m.total_dof();
    Eigen::VectorXd q_rel, qd_rel;
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    double t_rel = 0;
    if (traj) {
      const fcl_check::Result r = params_.check_target_box
                                      ? checker_->check_trajectory(*traj, query.box, env_->box_depth)
                                      : checker_->check_trajectory(*traj);
      if (!r.ok) return CheckResult::fail("feasibility/fcl: " + r.reason, r.time);
      t_rel = traj->target_time();
      const JointState s = traj->state_at(t_rel);
      q_rel = s.q;
      qd_rel = s.qd;
      if (m.base.present) shift = s.q.tail<2>() - traj->state_at(0).q.tail<2>();
    } else {
      if (cand.q.size() != n || cand.qd.size() != n)
        throw Error("feasibility/fcl: candidate q/qd have " + std::to_string(cand.q.size()) + "/" +
                    std::to_string(cand.qd.size()) + " entries; robot '" + m.name + "' has " +
                    std::to_string(n));
      q_rel = cand.q;
      qd_rel = cand.qd;
      if (m.base.present && query.current.q.size() == n)
        shift = cand.q.tail<2>() - query.current.q.tail<2>();
      const fcl_check::Result r = checker_->check_configuration(cand.q, true, 0.0, shift);
      if (!r.ok) return CheckResult::fail("feasibility/fcl: release configuration: " + r.reason, 0.0);
    }
    if (params_.check_flight && flight_ && object_) {
      const ObjectState rel = object_state(q_rel, qd_rel, shift);
      const fcl_check::Result r = checker_->check_flight(rel, query.box, env_->box_depth, *flight_);
      if (!r.ok) return CheckResult::fail("feasibility/fcl: " + r.reason, t_rel + r.time);
    }
    return CheckResult::pass();
  }

  fcl_check::Params params_;
  const RobotModel* robot_ = nullptr;
  const ObjectModel* object_ = nullptr;
  const Environment* env_ = nullptr;
  std::shared_ptr<const FlightModel> flight_;
  std::unique_ptr<fcl_check::CollisionChecker> checker_;
};

}  // namespace

THROWKIT_REGISTER_PLUGIN(FclFeasibility, throwkit::FeasibilityChecker, "feasibility/fcl")
