#pragma once
// Collision checking of a throw with FCL (the maths behind the feasibility/fcl plugin; usable
// without the plugin machinery by tests and the bench). FCL types stay in the .cpp.
//
// What is checked, in the arm base frame at the start of the trajectory:
//  - every collision primitive of the robot's moving bodies (URDF <collision> spheres, cylinders,
//    boxes, including the hand's), and the held object (ObjectModel shape and size, posed by its
//    grasp offset from the tool frame) until release (trajectory target_time()), against the
//    mounting surface (plane z = height, or box) kept at `clearance`;
//  - the same against the robot's own fixed base (primitives with body = -1: link0, a mobile
//    base's chassis and wheels) and against each other (self collision), with a margin;
//  - optionally the object's free flight against the target box's walls (rim).
//
// Excluded pairs ("allowed"), decided once at construction:
//  - base primitives vs the mounting surface (they are mounted on it);
//  - primitives of the leading bodies whose joint axes are all parallel to the surface normal
//    (their height cannot change: Panda link1) and that touch the surface at the reference
//    configuration;
//  - primitives of adjacent bodies (base-link1, link_i-link_i+1, last link-object);
//  - primitive pairs that collide at the reference configuration (limits midpoint or
//    `reference_q`), and body pairs named in `allowed_pairs`.
//
// Sampling bound. Let c be the clearance, f the sampling fraction, and V the largest speed any
// point of any checked primitive can have on the trajectory: V = max_p sum_j |qd_j|max R_pj
// (+ base speed), R_pj an upper bound of the distance of primitive p from joint j over all
// configurations (sum of the link offsets in between plus the primitive's bounding radius), and
// |qd_j|max the exact maximum of |qd_j| on the constant-jerk segments. The step is
// dt = min(max_step, f c / V), so no point moves more than f c between samples, and any instant is
// within dt/2 of a sample. Hence, when every sample passes:
//  - against the surface (tested at distance >= c), the true distance stays >= (1 - f/2) c at all
//    times, not just at samples (default f = 0.5: >= 0.75 c);
//  - between two primitives (tested inflated by a total margin m = f c + self_margin), two points
//    approach each other by at most f c within half a step, so the true distance stays >=
//    self_margin >= 0 at all times: no contact between samples is missed.
//
// Skipped samples. Every test starts with a bounding-sphere test (per primitive, and per group
// of the primitives one body carries). Where a sphere distance exceeds its test's threshold by
// s, with v a bound of how fast that distance can shrink (the rate bounds below, with each DoF's
// largest speed on the part of the trajectory in each 50 ms window), the sphere test would
// reject at every sample before t + s / v, so the checker does not evaluate it there; where the spheres
// overlap but two primitives' inflated shapes are apart, their FCL distance (less 2 mm for FCL's
// precision) is the slack; the same for a primitive against the target box's walls and floor
// (the part's own box, less 2 mm, besides its bounding sphere), and every primitive has its own
// schedule against the mounting surface and each box part, as each self pair has. Samples at
// which nothing can fail are skipped outright (no forward kinematics); at a sample that is
// evaluated, tests due within the next 16 steps are evaluated too and only ever get a later due
// time (each bound holds on its own), so that nearby due times merge into one sample.
//
// Rate bounds. Turning joint j alone by dq moves a point x beyond it by at most |dq| dist(x, L_j),
// L_j the joint's axis line; the checker bounds dist(x, L_j) over all configurations by walking
// the chain (each joint in between turns x about its own axis: x keeps its projection on that
// axis and its distance from it), and uses the centre alone for sphere tests (a sphere test
// only compares centre distances) and for spheres; a cylinder turned about an axis fixed in its
// own body moves only by its misalignment with that axis. Between two bodies only the joints
// between them count, each with the smaller constant of the two sides (turning either side
// changes their distance alike) (tests FclChecker.RateConstantsBoundTheMotionOfEveryEntity,
// PairAndWorldRateBoundsHoldForRandomVelocities: finite differences of the forward kinematics).
//
// The verdict, failure time, link and obstacle are those of checking every sample (test
// FclChecker.SkippingSweepAgreesWithEverySampleChecked), and the whole Result but `samples` is
// that of the reference checker fcl_check::v1 (tests/reference/fcl_v1; test
// FclChecker.SweepResultsAreIdenticalToThePreviousChecker, bench_fcl); Result::samples counts
// the configurations actually evaluated.
//
// Thread-safety: a CollisionChecker is immutable after construction; its const methods may be
// called from several threads at once (each call uses scratch memory of its own).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "throwkit/environment.hpp"
#include "throwkit/types.hpp"

namespace throwkit {
struct RobotModel;
struct ObjectModel;
class Trajectory;
class FlightModel;
class YamlReader;
}  // namespace throwkit

namespace throwkit::fcl_check {

struct Params {
  double clearance = -1;        ///< m; < 0: the mounting surface's clearance from the config
  double sample_fraction = 0.5; ///< f in (0, 1]: max point motion between samples / clearance
  double max_step = 0.01;       ///< s, upper bound of the sampling step
  double self_margin = 0.0;     ///< m, extra distance kept between robot primitives (>= 0)
  bool check_object = true;     ///< include the held object until release
  bool check_self = true;       ///< robot vs its own base and links
  bool check_flight = true;     ///< object's flight vs the target box walls (needs a flight model)
  bool check_target_box = true; ///< robot links and held object vs the target box (walls, floor) along the trajectory
  bool mounting_in_world = false;  ///< mobile base: surface fixed in the world, not on the base
  double rim_thickness = 0.005; ///< m, target box wall thickness
  double rim_clearance = 0.0;   ///< m, extra distance the flying object keeps from the walls
  double flight_max_time = 3.0; ///< s, longest flight checked
  std::vector<double> reference_q;  ///< reference configuration (empty: joint limits midpoint)
  std::vector<std::pair<std::string, std::string>> allowed_pairs;  ///< link names; "object"

  /// Reads the keys above strictly (and calls finish()).
  static Params load(const YamlReader& r);
};

struct Result {
  bool ok = true;
  std::string reason;
  double time = 0;        ///< s, trajectory (or flight) time of the failure
  double distance = 0;    ///< m, signed distance of the failing pair (negative: penetration)
  std::string link, obstacle;
  int samples = 0;        ///< configurations evaluated (grid samples where nothing could fail are skipped)
  double step = 0;        ///< sampling step used (s)
};

class CollisionChecker {
 public:
  /// object may be null (no held object). Throws throwkit::Error on bad parameters.
  CollisionChecker(const RobotModel& model, const ObjectModel* object, const Environment& env,
                   const Params& params);
  ~CollisionChecker();
  CollisionChecker(const CollisionChecker&) = delete;
  CollisionChecker& operator=(const CollisionChecker&) = delete;

  /// One configuration: q has total_dof() entries (base x, y last for a mobile robot);
  /// base_shift = arm base displacement since the start (only matters with mounting_in_world).
  Result check_configuration(const Eigen::VectorXd& q, bool holding_object, double time = 0,
                             const Eigen::Vector2d& base_shift = Eigen::Vector2d::Zero()) const;
  /// The whole trajectory including braking; the object is held until target_time().
  Result check_trajectory(const Trajectory& traj) const;
  /// The same, and in the same pass (one forward kinematics per sample) the robot links and the
  /// held object against the target box's walls and floor (see check_trajectory_box()).
  Result check_trajectory(const Trajectory& traj, const TargetBox& box, double depth) const;
  /// The robot links (and the object while held) against the target box's walls and floor
  /// (depth: wall height; walls rim_thickness thick) along the whole trajectory, sampled as
  /// check_trajectory() samples it, with the mounting surface's clearance.
  Result check_trajectory_box(const Trajectory& traj, const TargetBox& box, double depth) const;
  /// The object's flight from `release` against the walls of `box` (depth: wall height).
  Result check_flight(const ObjectState& release, const TargetBox& box, double depth,
                      const FlightModel& flight) const;

  /// The sampling step check_trajectory() uses for this trajectory (s), see the bound above.
  double sampling_step(const Trajectory& traj) const;
  /// Largest point speed of any primitive for per-DoF speed bounds qd_abs (total_dof entries).
  double max_point_speed(const Eigen::VectorXd& qd_abs) const;

  double clearance() const;
  /// Self-check margin actually used: f c + self_margin.
  double self_test_margin() const;
  /// Indices into RobotModel::collisions (or -1 for the object) excluded from the surface check.
  std::vector<int> surface_excluded() const;
  /// Number of primitive pairs tested for self collision.
  int self_pairs() const;
  /// Human-readable list of the exclusions (for logs and tests).
  std::string describe() const;

  /// The schedule's rate constants (for tests; see "Rate bounds" above). One entry per
  /// primitive (model.collisions order, then the held object) as a shape (inflated by half the
  /// self margin, as the pair tests see it), then the same primitives as points (their centres),
  /// then each group sphere's centre (a point). k[j]: per unit rotation of joint j alone, how
  /// far the entity can move (Hausdorff distance): for j <= body, seen from the base; for
  /// j > body, seen from body j (beyond joint j).
  struct RateEntity {
    int body = -1;                 ///< carrying body (-1: base)
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  ///< in that body's frame
    bool point = false;            ///< the centre only
    int type = 0;                  ///< CollisionPrimitive::Type as int (shapes only)
    double radius = 0, length = 0; ///< sphere / cylinder, inflated
    Eigen::Vector3d box = Eigen::Vector3d::Zero();  ///< box full extents, inflated
    std::vector<double> k;         ///< dof() entries
  };
  std::vector<RateEntity> rate_entities() const;

 private:
  /// One sampled pass: mounting surface and self collisions when `scene`, the box when given.
  Result sweep(const Trajectory& traj, bool scene, const TargetBox* box, double depth) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace throwkit::fcl_check
