// CollisionChecker: robot primitives, held object, mounting surface, own base, target box walls
// with FCL 0.7. See collision_checker.hpp for what is checked and the sampling bound.
#include "throwkit_fcl/collision_checker.hpp"

#include <fcl/fcl.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <set>

#include "throwkit/error.hpp"
#include "throwkit/flight_model.hpp"
#include "throwkit/object_model.hpp"
#include "throwkit/robot_model.hpp"
#include "throwkit/trajectory.hpp"
#include "throwkit/yaml_reader.hpp"

namespace throwkit::fcl_check {

using Geom = fcl::CollisionGeometry<double>;
using GeomPtr = std::shared_ptr<Geom>;

namespace {

// Smallest of n values (+inf for none), four independent chains (no loop-carried latency).
double min_of(const double* x, size_t n) {
  const double inf = std::numeric_limits<double>::infinity();
  double m0 = inf, m1 = inf, m2 = inf, m3 = inf;
  size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    m0 = x[i] < m0 ? x[i] : m0;
    m1 = x[i + 1] < m1 ? x[i + 1] : m1;
    m2 = x[i + 2] < m2 ? x[i + 2] : m2;
    m3 = x[i + 3] < m3 ? x[i + 3] : m3;
  }
  for (; i < n; ++i) m0 = x[i] < m0 ? x[i] : m0;
  return std::min(std::min(m0, m1), std::min(m2, m3));
}

std::string fmt(double v, int prec = 3) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

fcl::Transform3d to_fcl(const Eigen::Isometry3d& T) {
  fcl::Transform3d F = fcl::Transform3d::Identity();
  F.linear() = T.linear();
  F.translation() = T.translation();
  return F;
}

bool collide(const Geom* a, const fcl::Transform3d& Ta, const Geom* b, const fcl::Transform3d& Tb) {
  fcl::CollisionRequestd rq;  // one contact, no contact details: boolean test
  fcl::CollisionResultd rs;
  fcl::collide(a, Ta, b, Tb, rq, rs);
  return rs.isCollision();
}

double signed_distance(const Geom* a, const fcl::Transform3d& Ta, const Geom* b,
                       const fcl::Transform3d& Tb) {
  // FCL 0.7's libccd signed distance is imprecise for separated shapes (about 1e-3 m off in
  // tests), so: the plain distance when separated (FCL returns -1 when in collision), and the
  // signed (penetration) distance only for overlapping shapes.
  fcl::DistanceRequestd rq;
  rq.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd rs;
  const double d = fcl::distance(a, Ta, b, Tb, rq, rs);
  if (d >= 0) return d;
  rq.enable_signed_distance = true;
  fcl::DistanceResultd rs2;
  return fcl::distance(a, Ta, b, Tb, rq, rs2);
}

// Primitive geometry grown by e on every side: a superset of its Minkowski sum with a ball of
// radius e (exact for spheres; cylinders grow radius and length, boxes every extent).
GeomPtr make_geom(CollisionPrimitive::Type type, double radius, double length,
                  const Eigen::Vector3d& box, double e) {
  switch (type) {
    case CollisionPrimitive::Type::Sphere: return std::make_shared<fcl::Sphered>(radius + e);
    case CollisionPrimitive::Type::Cylinder:
      return std::make_shared<fcl::Cylinderd>(radius + e, length + 2 * e);
    case CollisionPrimitive::Type::Box:
      return std::make_shared<fcl::Boxd>(box.x() + 2 * e, box.y() + 2 * e, box.z() + 2 * e);
  }
  return nullptr;
}

double bounding_radius(CollisionPrimitive::Type type, double radius, double length,
                       const Eigen::Vector3d& box) {
  switch (type) {
    case CollisionPrimitive::Type::Sphere: return radius;
    case CollisionPrimitive::Type::Cylinder: return std::hypot(radius, 0.5 * length);
    case CollisionPrimitive::Type::Box: return 0.5 * box.norm();
  }
  return 0;
}

// Exact max |v(tau)| of one constant-jerk segment, v = v0 + a0 tau + j tau^2 / 2 on [0, d].
double segment_max_speed(const JerkSegment& s) {
  auto v = [&](double t) { return s.v0 + s.a0 * t + 0.5 * s.j * t * t; };
  double m = std::max(std::abs(v(0)), std::abs(v(s.duration)));
  if (s.j != 0) {
    const double ts = -s.a0 / s.j;
    if (ts > 0 && ts < s.duration) m = std::max(m, std::abs(v(ts)));
  }
  return m;
}

// Exact max |v(tau)| of one constant-jerk segment on [lo, hi] (within [0, duration]).
double segment_max_speed(const JerkSegment& s, double lo, double hi) {
  auto v = [&](double t) { return s.v0 + s.a0 * t + 0.5 * s.j * t * t; };
  double m = std::max(std::abs(v(lo)), std::abs(v(hi)));
  if (s.j != 0) {
    const double ts = -s.a0 / s.j;
    if (ts > lo && ts < hi) m = std::max(m, std::abs(v(ts)));
  }
  return m;
}

// Per window of length `window` (row w: [w window, (w + 1) window], the last row open-ended),
// the largest |v| of the segments on the part of each that lies in the window.
void window_maxima(const std::vector<JerkSegment>& segs, double window, long K,
                   Eigen::Ref<Eigen::VectorXd> out) {
  for (const auto& sg : segs) {
    const long w0 = std::clamp(static_cast<long>(std::floor(sg.t0 / window)), 0L, K - 1);
    const long w1 = std::clamp(static_cast<long>(std::floor((sg.t0 + sg.duration) / window)), 0L, K - 1);
    for (long w = w0; w <= w1; ++w) {
      const double lo = std::max(0.0, static_cast<double>(w) * window - sg.t0);
      const double hi = w + 1 == K ? sg.duration : std::min(sg.duration, static_cast<double>(w + 1) * window - sg.t0);
      if (hi < lo) continue;
      out[w] = std::max(out[w], segment_max_speed(sg, lo, hi));
    }
  }
}

}  // namespace

Params Params::load(const YamlReader& r) {
  Params p;
  if (r.has("clearance")) p.clearance = r.get_double_in("clearance", 0.02, 0.0, 1.0);
  p.sample_fraction = r.get_double_in("sample_fraction", p.sample_fraction, 1e-3, 1.0);
  p.max_step = r.get_double_in("max_step", p.max_step, 1e-5, 0.1);
  p.self_margin = r.get_double_in("self_margin", p.self_margin, 0.0, 0.5);
  p.check_object = r.get_bool("check_object", p.check_object);
  p.check_self = r.get_bool("check_self", p.check_self);
  p.check_flight = r.get_bool("check_flight", p.check_flight);
  p.check_target_box = r.get_bool("check_target_box", p.check_target_box);
  p.mounting_in_world = r.get_bool("mounting_in_world", p.mounting_in_world);
  p.rim_thickness = r.get_double_in("rim_thickness", p.rim_thickness, 1e-4, 0.2);
  p.rim_clearance = r.get_double_in("rim_clearance", p.rim_clearance, 0.0, 0.5);
  p.flight_max_time = r.get_double_in("flight_max_time", p.flight_max_time, 0.01, 20.0);
  if (r.has("reference_q")) p.reference_q = r.get_doubles("reference_q");
  if (r.has("allowed_pairs")) {
    const YAML::Node n = r.raw("allowed_pairs");
    if (!n.IsSequence()) r.fail("allowed_pairs", "must be a list of [link_a, link_b] pairs");
    for (const auto& e : n) {
      if (!e.IsSequence() || e.size() != 2 || !e[0].IsScalar() || !e[1].IsScalar())
        r.fail("allowed_pairs", "every entry must be a pair [link_a, link_b] of link names");
      p.allowed_pairs.emplace_back(e[0].as<std::string>(), e[1].as<std::string>());
    }
  }
  r.finish();
  return p;
}

struct CollisionChecker::Impl {
  struct Prim {
    int index = -1;      // into model.collisions; -1: the held object
    int pose_body = -1;  // body whose frame carries it (-1: base)
    int pair_body = -1;  // for adjacency: the object counts as body dof()
    std::string link;
    Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
    GeomPtr geom, inflated;  // exact, and grown by half the self margin
    double bound_r = 0;
    std::vector<double> reach;  // upper bound of the distance to joint j's origin
    bool surface = true;        // checked against the mounting surface
    CollisionPrimitive::Type type = CollisionPrimitive::Type::Sphere;
    std::vector<double> lip_c, lip_s;  // per joint: rate constants of its centre and its shape (see lipschitz())
    double infl_radius = 0, infl_length = 0;  // the inflated shape (pair tests)
    Eigen::Vector3d infl_box = Eigen::Vector3d::Zero();
  };

  const RobotModel& model;
  const ObjectModel* object;
  Environment env;
  Params p;
  double c = 0.02;       // clearance
  double margin = 0.01;  // total self margin
  std::vector<Prim> prims;
  int object_prim = -1;
  std::vector<std::pair<int, int>> self_pairs;
  std::vector<std::string> exclusions;
  GeomPtr surface, surface_exact, slab;  // inflated surface, exact surface (box), plane slab
  Eigen::VectorXd ref_q;

  // Primitive groups: the primitives one body frame carries (the held object is a group of its
  // own), with a sphere (centre in that frame) that encloses every member's bounding sphere. A
  // group's sphere test rejects all its members at once: the same outcome as testing each
  // member, for a fraction of the work (37 primitives and 447 self pairs on the Panda, in about
  // a dozen groups).
  struct Group {
    int pose_body = -1;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    double radius = 0;
    bool surface = true;  // members checked against the mounting surface
  };
  std::vector<Group> groups;
  std::vector<std::vector<double>> group_lip;    // per group: its centre's rate constant per joint
  std::vector<std::vector<double>> group_world;  // per group: rate weights against the world (surface, box)
  std::vector<int> group_of;  // group of each primitive
  std::vector<std::vector<int>> group_members;  // primitives of each group
  std::vector<std::vector<double>> prim_world;  // per primitive: its centre's rate weights against the world
  int object_group = -1;
  // self_pairs, ordered by group pair: [begin, end) join groups ga and gb
  struct GroupPair {
    int ga = 0, gb = 0;
    std::size_t begin = 0, end = 0;
    std::vector<double> w;  // rate weights of the centre distance, per joint
  };
  // per self pair k: rate weights of the centre distance (pp_wc) and of the shape distance
  // (pp_ws), dof() entries each from k * dof()
  std::vector<double> pp_wc, pp_ws;
  std::vector<GroupPair> group_pairs;

  // Along a trajectory: for each sphere test (group vs mounting surface, group pair and
  // primitive pair, group vs target box part) the earliest time it can fail again. With slack
  // s > 0 (sphere distance beyond the test's threshold) at time t and v an upper bound of the
  // rate at which that distance can shrink, the sphere test rejects at every t' < t + s / v, as it
  // would if evaluated there; samples at which every test is so rejected are skipped (no
  // kinematics at all). The outcome is the same as testing every sample. The rates, from each
  // DoF's largest speed on the part of the trajectory in each 50 ms window (see resume_w), with
  // the rate constants of lipschitz(): sphere tests by their centres, shape distances by the
  // shapes; against the surface and the box, joints up to the body; between two bodies, only
  // the joints between them.
  struct Schedule {
    std::vector<double> surf, pair, box;  // per group; per group pair; per group x box part
    std::vector<double> pp;               // per self pair (primitive level)
    std::vector<double> psurf, pbox;      // per primitive; per primitive x box part (primitive level)
    double step = 0;                      // the sweep's sampling step (s)
    // Local speed bounds: per window of `window` s, each DoF's largest |qd| on the segments that
    // overlap it (row w: window w; base speed in the last column).
    double window = 0.05;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> qd_w;
    double next() const { return std::min(min_of(surf.data(), surf.size()), std::min(min_of(pair.data(), pair.size()), min_of(box.data(), box.size()))); }
  };
  // When a test with `slack` at time t can next fail: its distance shrinks at most at the rate
  // sum_j w[j] |qd_j| (+ the base speed when `base`), with each |qd_j| bounded per window of the
  // schedule, so walk forward through the windows until the slack is used up.
  double resume_w(const Schedule& S, double t, double slack, const double* wt, bool base) const {
    const double inf = std::numeric_limits<double>::infinity();
    const long K = S.qd_w.rows();
    if (K == 0) return inf;
    const int na = model.dof();
    long w = std::clamp(static_cast<long>(std::floor(t / S.window)), 0L, K - 1);
    double tc = t, left = (1 - 1e-9) * slack;
    for (; w < K; ++w) {
      const double* row = S.qd_w.data() + w * S.qd_w.cols();
      double v = base ? row[na] : 0.0;
      for (int j = 0; j < na; ++j) v += row[j] * wt[j];
      const double te = (w + 1 == K) ? inf : static_cast<double>(w + 1) * S.window;
      if (v * (te - tc) >= left) return tc + left / v;
      left -= v * (te - tc);
      tc = te;
    }
    return inf;  // past the end: nothing left to check
  }
  double resume_pair(const Schedule& S, double t, double slack, const GroupPair& gp) const {
    return resume_w(S, t, slack, gp.w.data(), false);
  }
  // Self pair k: its sphere test (centres) or, with shape = true, its shape distance.
  double resume_prims(const Schedule& S, double t, double slack, size_t k, bool shape) const {
    if (!(slack > 0)) return t;
    const size_t na = static_cast<size_t>(model.dof());
    return resume_w(S, t, slack, (shape ? pp_ws : pp_wc).data() + k * na, false);
  }

  // Rate constants. Turning joint j alone by dq moves every point x of a body beyond it by at
  // most |dq| dist(x, L_j), L_j the joint's axis line. So for an entity (a primitive, or the
  // centre of a group sphere) fixed in body k, and any j: K_j = a bound, over all
  // configurations, of how far a rotation about L_j by dq moves the entity (Hausdorff distance)
  // per unit |dq|. Between two entities on bodies a < b, joint j (a < j <= b) turns one
  // relative to the other about L_j: their distance (centre distance, or shape distance) changes
  // at most at |qd_j| min(K_j(A), K_j(B)) (either may be taken as the one that turns), summed
  // over j. Against the world (mounting surface, target box), joints 0..k count, with the
  // entity's K_j, plus the base speed.
  //
  // axis_dist(k, x, j): a bound of dist(x, L_j) over all configurations, x fixed in body k's frame
  // (k = -1: the base). Each joint between them turns x about its own axis: x keeps its
  // projection h on that axis and its distance rho from it, so dist(x, L_j) <= dist(h, L_j) + rho,
  // with h fixed one body closer to j (recursion); and dist(x, L_j) <= dist(x, o_j) <= the chain
  // of link offsets (as `reach`). The smaller of the two at every step.
  double axis_dist(int k, const Eigen::Vector3d& x, int j) const {
    const auto& B = model.bodies;
    if (j <= k) {  // L_j is behind x: body k turns about L_k; L_k fixed in body k
      const Eigen::Vector3d& a = B[static_cast<size_t>(k)].axis;
      const Eigen::Vector3d par = a * a.dot(x);
      const double rho = (x - par).norm();
      if (j == k) return rho;
      double direct = x.norm();
      for (int m = j + 1; m <= k; ++m) direct += B[static_cast<size_t>(m)].parent_to_joint.translation().norm();
      const double via = axis_dist(k - 1, B[static_cast<size_t>(k)].parent_to_joint * par, j) + rho;
      return std::min(direct, via);
    }
    // L_j is beyond x: body k + 1 turns about L_{k+1} (fixed in body k); seen from body k + 1,
    // x turns about it.
    const Body& nb = B[static_cast<size_t>(k + 1)];
    const Eigen::Vector3d y = nb.parent_to_joint.inverse() * x;  // in body k + 1's frame at q = 0
    const Eigen::Vector3d par = nb.axis * nb.axis.dot(y);
    const double rho = (y - par).norm();
    if (j == k + 1) return rho;
    double direct = (x - nb.parent_to_joint.translation()).norm();
    for (int m = k + 2; m <= j; ++m) direct += B[static_cast<size_t>(m)].parent_to_joint.translation().norm();
    const double via = axis_dist(k + 1, par, j) + rho;
    return std::min(direct, via);
  }
  // K_j of an entity fixed in body k: centre c (body frame), bounding radius br, shape type
  // (cylinder axis u, body frame); point = true for a point (a sphere test's centre).
  //  - in general: every point is within br of c, so K_j <= axis_dist(c) + br; a sphere (and a
  //    point) turned about any line moves as its centre does: K_j <= axis_dist(c);
  //  - where L_j is fixed in body k (j = k, or j = k + 1 seen from body k) and the shape is
  //    symmetric about its own axis line L' (through c along u: a cylinder), turning about L_j
  //    equals turning about L' (no change) followed by at most dist(c, L_j) + |a -+ u| br per unit
  //    angle (a: L_j's direction), so K_j <= dist(c, L_j) + min |a -+ u| br.
  double lipschitz(int k, const Eigen::Vector3d& c, double br, CollisionPrimitive::Type type,
                   const Eigen::Vector3d& u, bool point, int j) const {
    const double d = axis_dist(k, c, j);
    if (point || type == CollisionPrimitive::Type::Sphere) return d;
    double kj = d + br;
    if (type == CollisionPrimitive::Type::Cylinder && (j == k || j == k + 1)) {
      Eigen::Vector3d a = model.bodies[static_cast<size_t>(j)].axis;  // L_j's direction, body k frame
      if (j == k + 1) a = model.bodies[static_cast<size_t>(j)].parent_to_joint.linear() * a;
      kj = std::min(kj, d + std::min((a - u).norm(), (a + u).norm()) * br);
    }
    return kj;
  }
  std::vector<double> lipschitz_all(int k, const Eigen::Vector3d& c, double br, CollisionPrimitive::Type type,
                                    const Eigen::Vector3d& u, bool point) const {
    std::vector<double> v(static_cast<size_t>(model.dof()), 0.0);
    for (int j = 0; j < model.dof(); ++j) v[static_cast<size_t>(j)] = lipschitz(k, c, br, type, u, point, j);
    return v;
  }
  // Rate weights between entities on bodies a and b with constants ka, kb: joints between them.
  std::vector<double> pair_weights(int a, int b, const std::vector<double>& ka, const std::vector<double>& kb) const {
    std::vector<double> w(static_cast<size_t>(model.dof()), 0.0);
    for (int j = std::min(a, b) + 1; j <= std::max(a, b); ++j)
      w[static_cast<size_t>(j)] = std::min(ka[static_cast<size_t>(j)], kb[static_cast<size_t>(j)]);
    return w;
  }
  static constexpr double kDistanceTolerance = 2e-3;  // m, below FCL 0.7 / libccd distance errors
  // At an evaluated sample, group tests due within this many steps are evaluated as well (and
  // only lengthened), so that nearby due times merge into one sample (planned trajectories,
  // bench_fcl --planned: 4 steps 61 samples, 16 steps 35, 32 steps 25 but a higher p99; every
  // test every time 19 samples but twice the time).
  static constexpr double kRefreshSteps = 16;

  // Primitive poses of one configuration, computed when first needed; group centres eagerly.
  struct Poses {
    std::vector<Eigen::Isometry3d> T;
    std::vector<unsigned char> have;
    std::vector<Eigen::Vector3d> gc;
    std::vector<signed char> near;  // per group, check(): -1 unknown, 0 far, 1 near the surface
    const RobotWorkspace* ws = nullptr;
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  };

  struct Sweep;  // one pass of CollisionChecker::sweep(), defined below

  Impl(const RobotModel& m, const ObjectModel* o, const Environment& e, const Params& prm)
      : model(m), object(o), env(e), p(prm) {}

  std::string label(int i) const { return i == object_prim ? "object '" + (object ? object->name : std::string("object")) + "'" : "link '" + prims[i].link + "'"; }

  std::string surface_name() const {
    const auto& s = env.mounting;
    if (s.type == MountingSurface::Type::Plane)
      return "the mounting surface (plane z = " + fmt(s.height) + " m)";
    return "the mounting surface (box centre [" + fmt(s.box_center.x()) + ", " +
           fmt(s.box_center.y()) + ", " + fmt(s.box_center.z()) + "] m, size [" +
           fmt(s.box_size.x()) + ", " + fmt(s.box_size.y()) + ", " + fmt(s.box_size.z()) + "] m)";
  }

  // Forward kinematics for arm configuration q (dof() entries) and base shift; group centres.
  void begin_poses(RobotWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Vector3d& shift, Poses& P) const {
    forward_kinematics(model, ws, q);
    P.ws = &ws;
    P.shift = shift;
    P.T.resize(prims.size());
    P.have.assign(prims.size(), 0);
    P.gc.resize(groups.size());
    for (size_t g = 0; g < groups.size(); ++g) {
      const Group& G = groups[g];
      P.gc[g] = (G.pose_body < 0 ? G.centre : ws.body_pose[static_cast<size_t>(G.pose_body)] * G.centre) + shift;
    }
  }

  // World pose of primitive i (computed on first use for this configuration).
  const Eigen::Isometry3d& pose(Poses& P, int i) const {
    const size_t k = static_cast<size_t>(i);
    if (!P.have[k]) {
      const Prim& pr = prims[k];
      P.T[k] = pr.pose_body < 0 ? pr.origin : P.ws->body_pose[static_cast<size_t>(pr.pose_body)] * pr.origin;
      P.T[k].translation() += P.shift;
      P.have[k] = 1;
    }
    return P.T[k];
  }

  // Every primitive posed (construction-time tests).
  void pose_all(RobotWorkspace& ws, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Vector3d& shift, Poses& P) const {
    begin_poses(ws, q, shift, P);
    for (size_t i = 0; i < prims.size(); ++i) pose(P, static_cast<int>(i));
  }

  // How far group g's sphere is beyond the clearance of the mounting surface (> 0: no member
  // can be within it).
  double surface_slack(const Poses& P, int g, const fcl::Transform3d& Ts) const {
    const Eigen::Vector3d& ctr = P.gc[static_cast<size_t>(g)];
    const double R = groups[static_cast<size_t>(g)].radius;
    if (env.mounting.type == MountingSurface::Type::Plane) return ctr.z() - R - (env.mounting.height + c);
    const Eigen::Vector3d half = 0.5 * env.mounting.box_size + Eigen::Vector3d::Constant(c);
    return ((ctr - Ts.translation()).cwiseAbs() - half).cwiseMax(0.0).norm() - R;
  }

  fcl::Transform3d surface_tf(const Eigen::Vector3d& shift) const {
    fcl::Transform3d T = fcl::Transform3d::Identity();
    if (env.mounting.type == MountingSurface::Type::Box) T.translation() = env.mounting.box_center;
    if (!p.mounting_in_world) T.translation() += shift;
    return T;
  }

  // How far primitive i's bounding sphere is beyond the clearance of the surface (surface_hit's
  // prefilter: > 0 rejects).
  double prim_surface_slack(int i, const Eigen::Isometry3d& T, const fcl::Transform3d& Ts) const {
    const Prim& pr = prims[static_cast<size_t>(i)];
    const Eigen::Vector3d ctr = T.translation();
    if (env.mounting.type == MountingSurface::Type::Plane) return ctr.z() - pr.bound_r - (env.mounting.height + c);
    const Eigen::Vector3d half = 0.5 * env.mounting.box_size + Eigen::Vector3d::Constant(c);
    return ((ctr - Ts.translation()).cwiseAbs() - half).cwiseMax(0.0).norm() - pr.bound_r;
  }

  // Within clearance of the surface? Bounding-sphere prefilter, then FCL.
  bool surface_hit(int i, const Eigen::Isometry3d& T, const fcl::Transform3d& Ts) const {
    const Prim& pr = prims[static_cast<size_t>(i)];
    const Eigen::Vector3d ctr = T.translation();
    if (env.mounting.type == MountingSurface::Type::Plane) {
      if (ctr.z() - pr.bound_r > env.mounting.height + c) return false;
      return collide(pr.geom.get(), to_fcl(T), surface.get(), fcl::Transform3d::Identity());
    }
    const Eigen::Vector3d half = 0.5 * env.mounting.box_size + Eigen::Vector3d::Constant(c);
    const Eigen::Vector3d d = ((ctr - Ts.translation()).cwiseAbs() - half).cwiseMax(0.0);
    if (d.norm() > pr.bound_r) return false;
    return collide(pr.geom.get(), to_fcl(T), surface.get(), Ts);
  }

  double surface_distance(int i, const Eigen::Isometry3d& T, const fcl::Transform3d& Ts) const {
    const Prim& pr = prims[static_cast<size_t>(i)];
    if (env.mounting.type == MountingSurface::Type::Plane) {
      fcl::Transform3d Tl = fcl::Transform3d::Identity();
      Tl.translation() = Eigen::Vector3d(T.translation().x(), T.translation().y(),
                                         env.mounting.height - 1.0);
      return signed_distance(pr.geom.get(), to_fcl(T), slab.get(), Tl);
    }
    return signed_distance(pr.geom.get(), to_fcl(T), surface_exact.get(), Ts);
  }

  // Distance between the inflated shapes of primitives a and b (apart), less that tolerance:
  // a slack of their pair test (rigid motion: it shrinks no faster than the sphere distance can;
  // kDistanceTolerance above).
  double shape_gap(int a, int b, Poses& P) const {
    fcl::DistanceRequestd rq;
    rq.gjk_solver_type = fcl::GST_LIBCCD;
    fcl::DistanceResultd rs;
    return fcl::distance(prims[static_cast<size_t>(a)].inflated.get(), to_fcl(pose(P, a)),
                         prims[static_cast<size_t>(b)].inflated.get(), to_fcl(pose(P, b)), rq, rs) -
           kDistanceTolerance;
  }

  bool pair_hit(int a, int b, Poses& P) const {
    const Prim& A = prims[static_cast<size_t>(a)];
    const Prim& B = prims[static_cast<size_t>(b)];
    const Eigen::Isometry3d& Ta = pose(P, a);
    const Eigen::Isometry3d& Tb = pose(P, b);
    const double d = (Ta.translation() - Tb.translation()).norm();
    if (d > A.bound_r + B.bound_r + margin) return false;
    return collide(A.inflated.get(), to_fcl(Ta), B.inflated.get(), to_fcl(Tb));
  }

  // Groups and their spheres (after prims), and self_pairs ordered by group pair.
  // Grouped by carrying frame, the object apart, and by whether the members are checked
  // against the mounting surface (a group's sphere only stands for its own members).
  void build_groups() {
    std::vector<std::vector<int>> members;
    groups.clear();
    group_lip.clear();
    group_world.clear();
    object_group = -1;
    group_of.assign(prims.size(), -1);
    for (size_t i = 0; i < prims.size(); ++i) {
      const bool obj = static_cast<int>(i) == object_prim;
      int g = -1;
      for (size_t k = 0; k < groups.size() && g < 0; ++k)
        if (groups[k].pose_body == prims[i].pose_body && (static_cast<int>(k) == object_group) == obj &&
            groups[k].surface == prims[i].surface)
          g = static_cast<int>(k);
      if (g < 0) {
        g = static_cast<int>(groups.size());
        groups.push_back(Group{prims[i].pose_body, Eigen::Vector3d::Zero(), 0.0, prims[i].surface});
        members.emplace_back();
        if (obj) object_group = g;
      }
      group_of[i] = g;
      members[static_cast<size_t>(g)].push_back(static_cast<int>(i));
    }
    group_members = members;
    prim_world.clear();
    for (const Prim& pr : prims) {
      std::vector<double> w(static_cast<size_t>(model.dof()), 0.0);
      for (int j = 0; j <= pr.pose_body; ++j) w[static_cast<size_t>(j)] = pr.lip_c[static_cast<size_t>(j)];
      prim_world.push_back(std::move(w));
    }
    for (size_t g = 0; g < groups.size(); ++g) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
      Eigen::Vector3d hi = -lo;
      for (int i : members[g]) {
        const Prim& pr = prims[static_cast<size_t>(i)];
        lo = lo.cwiseMin(pr.origin.translation() - Eigen::Vector3d::Constant(pr.bound_r));
        hi = hi.cwiseMax(pr.origin.translation() + Eigen::Vector3d::Constant(pr.bound_r));
      }
      Group& G = groups[g];
      G.centre = 0.5 * (lo + hi);
      for (int i : members[g]) {
        const Prim& pr = prims[static_cast<size_t>(i)];
        G.radius = std::max(G.radius, (pr.origin.translation() - G.centre).norm() + pr.bound_r);
      }
      G.radius *= 1 + 1e-12;  // rounding: every member sphere strictly inside
      group_lip.push_back(lipschitz_all(G.pose_body, G.centre, 0.0, CollisionPrimitive::Type::Sphere,
                                        Eigen::Vector3d::UnitZ(), true));
      std::vector<double> w(static_cast<size_t>(model.dof()), 0.0);
      for (int j = 0; j <= G.pose_body; ++j) w[static_cast<size_t>(j)] = group_lip.back()[static_cast<size_t>(j)];
      group_world.push_back(std::move(w));
    }
  }


  void order_self_pairs() {
    auto key = [&](const std::pair<int, int>& pr) {
      const int a = group_of[static_cast<size_t>(pr.first)], b = group_of[static_cast<size_t>(pr.second)];
      return std::make_pair(std::min(a, b), std::max(a, b));
    };
    std::stable_sort(self_pairs.begin(), self_pairs.end(),
                     [&](const auto& x, const auto& y) { return key(x) < key(y); });
    for (size_t k = 0; k < self_pairs.size(); ++k) {
      const auto kk = key(self_pairs[k]);
      if (group_pairs.empty() || group_pairs.back().ga != kk.first || group_pairs.back().gb != kk.second)
        group_pairs.push_back(GroupPair{kk.first, kk.second, k, k, {}});
      group_pairs.back().end = k + 1;
    }
    const size_t na = static_cast<size_t>(model.dof());
    for (GroupPair& gp : group_pairs)
      gp.w = pair_weights(groups[static_cast<size_t>(gp.ga)].pose_body, groups[static_cast<size_t>(gp.gb)].pose_body,
                          group_lip[static_cast<size_t>(gp.ga)], group_lip[static_cast<size_t>(gp.gb)]);
    pp_wc.assign(self_pairs.size() * na, 0.0);
    pp_ws.assign(self_pairs.size() * na, 0.0);
    for (size_t k = 0; k < self_pairs.size(); ++k) {
      const Prim& A = prims[static_cast<size_t>(self_pairs[k].first)];
      const Prim& B = prims[static_cast<size_t>(self_pairs[k].second)];
      const std::vector<double> wc = pair_weights(A.pose_body, B.pose_body, A.lip_c, B.lip_c);
      const std::vector<double> ws = pair_weights(A.pose_body, B.pose_body, A.lip_s, B.lip_s);
      std::copy(wc.begin(), wc.end(), pp_wc.begin() + static_cast<long>(k * na));
      std::copy(ws.begin(), ws.end(), pp_ws.begin() + static_cast<long>(k * na));
    }
  }

  // Surface and self tests of one configuration (posed into P). With a schedule S, tests it
  // shows cannot fail at t are skipped, and the others update it.
  Result check(const Eigen::Ref<const Eigen::VectorXd>& q_arm, bool holding, double t,
               const Eigen::Vector3d& shift, RobotWorkspace& ws, Poses& P, Schedule* S = nullptr) const {
    begin_poses(ws, q_arm, shift, P);
    const fcl::Transform3d Ts = surface_tf(shift);
    const double inf = std::numeric_limits<double>::infinity();
    if (S && !holding && object_group >= 0) {  // the object's tests are over after release
      S->surf[static_cast<size_t>(object_group)] = inf;
      for (size_t k = 0; k < group_pairs.size(); ++k)
        if (group_pairs[k].ga == object_group || group_pairs[k].gb == object_group) S->pair[k] = inf;
    }
    Result r = check_surface(holding, t, Ts, P, S);
    if (!r.ok || !p.check_self) return r;
    return check_self(holding, t, P, S);
  }

  // check()'s surface stage: every primitive checked against the mounting surface, group sphere
  // first (P posed; schedule S as in check()).
  Result check_surface(bool holding, double t, const fcl::Transform3d& Ts, Poses& P, Schedule* S) const {
    const int n = static_cast<int>(prims.size());
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<signed char>& near = P.near;
    near.assign(groups.size(), -1);
    // The base's motion (a horizontal shift of every primitive) changes a distance to the
    // surface only for a box fixed in the world: a plane is horizontal, and a box on the base
    // (mounting_in_world false) shifts with the primitives.
    const bool base_moves = env.mounting.type == MountingSurface::Type::Box && p.mounting_in_world;
    for (int i = 0; i < n; ++i) {
      if (!prims[static_cast<size_t>(i)].surface) continue;
      if (i == object_prim && !holding) continue;
      const int g = group_of[static_cast<size_t>(i)];
      signed char& gn = near[static_cast<size_t>(g)];
      if (gn < 0) {
        if (S && S->surf[static_cast<size_t>(g)] > t) {
          gn = 0;
          double& due = S->surf[static_cast<size_t>(g)];
          if (due <= t + kRefreshSteps * S->step) {  // due soon: lengthen now if it can be
            const double slack = surface_slack(P, g, Ts);
            if (slack > 0) due = std::max(due, resume_w(*S, t, slack, group_world[static_cast<size_t>(g)].data(), base_moves));
          }
        } else {
          const double slack = surface_slack(P, g, Ts);
          gn = slack <= 0;
          if (S)  // near: due again when its first member is (set below, once its members are done)
            S->surf[static_cast<size_t>(g)] =
                slack > 0 ? resume_w(*S, t, slack, group_world[static_cast<size_t>(g)].data(), base_moves)
                          : t;
        }
      }
      if (!gn) continue;
      if (S && S->psurf[static_cast<size_t>(i)] > t) {
        double& due = S->psurf[static_cast<size_t>(i)];
        if (due <= t + kRefreshSteps * S->step) {  // due soon: lengthen now if it can be
          const double ps = prim_surface_slack(i, pose(P, i), Ts);
          if (ps > 0) due = std::max(due, resume_w(*S, t, ps, prim_world[static_cast<size_t>(i)].data(), base_moves));
        }
        continue;
      }
      const Eigen::Isometry3d& Ti = pose(P, i);
      if (S) {  // the member's own sphere prefilter (surface_hit's), scheduled like the group's
        const double ps = prim_surface_slack(i, Ti, Ts);
        if (ps > 0) {
          S->psurf[static_cast<size_t>(i)] = resume_w(*S, t, ps, prim_world[static_cast<size_t>(i)].data(), base_moves);
          continue;
        }
        S->psurf[static_cast<size_t>(i)] = t;
      }
      if (surface_hit(i, Ti, Ts)) {
        Result r;
        r.ok = false;
        r.time = t;
        r.distance = surface_distance(i, Ti, Ts);
        r.link = prims[static_cast<size_t>(i)].link;
        r.obstacle = "mounting surface";
        r.reason = label(i) + " comes within " + fmt(r.distance) + " m of " + surface_name() +
                   " at t = " + fmt(t) + " s (clearance " + fmt(c) + " m)";
        return r;
      }
    }
    if (S)
      for (size_t g = 0; g < groups.size(); ++g)
        if (near[g] == 1) {
          double due = inf;
          for (int i : group_members[g]) due = std::min(due, S->psurf[static_cast<size_t>(i)]);
          S->surf[g] = due;
        }
    return {};
  }

  // check()'s self stage: robot primitives against each other and the robot's base, group pair
  // spheres first (P posed; schedule S as in check()).
  Result check_self(bool holding, double t, Poses& P, Schedule* S) const {
    for (size_t gk = 0; gk < group_pairs.size(); ++gk) {
      const GroupPair& gp = group_pairs[gk];
      if ((gp.ga == object_group || gp.gb == object_group) && !holding) continue;
      if (S && S->pair[gk] > t) {
        if (S->pair[gk] <= t + kRefreshSteps * S->step) {  // due soon: lengthen now if it can be
          const double slack = (P.gc[static_cast<size_t>(gp.ga)] - P.gc[static_cast<size_t>(gp.gb)]).norm() -
                               (groups[static_cast<size_t>(gp.ga)].radius + groups[static_cast<size_t>(gp.gb)].radius + margin);
          if (slack > 0) S->pair[gk] = std::max(S->pair[gk], resume_pair(*S, t, slack, gp));
        }
        continue;
      }
      const double slack = (P.gc[static_cast<size_t>(gp.ga)] - P.gc[static_cast<size_t>(gp.gb)]).norm() -
                           (groups[static_cast<size_t>(gp.ga)].radius + groups[static_cast<size_t>(gp.gb)].radius + margin);
      if (slack > 0) {
        if (S) S->pair[gk] = resume_pair(*S, t, slack, gp);
        continue;
      }
      for (size_t k = gp.begin; k < gp.end; ++k) {
        const auto [a, b] = self_pairs[k];
        if (S) {
          if (S->pp[k] > t) {
            if (S->pp[k] <= t + kRefreshSteps * S->step) {  // due soon: lengthen by the sphere test if it can be
              const double ps = (pose(P, a).translation() - pose(P, b).translation()).norm() -
                                (prims[static_cast<size_t>(a)].bound_r + prims[static_cast<size_t>(b)].bound_r + margin);
              if (ps > 0) S->pp[k] = std::max(S->pp[k], resume_prims(*S, t, ps, k, false));
            }
            continue;
          }
          const double ps = (pose(P, a).translation() - pose(P, b).translation()).norm() -
                            (prims[static_cast<size_t>(a)].bound_r + prims[static_cast<size_t>(b)].bound_r + margin);
          if (ps > 0) {  // the sphere test rejects (as pair_hit's would)
            double r = resume_prims(*S, t, ps, k, false);
            // Close call: the shapes' own distance may buy more time than their spheres'.
            if (r < t + 8 * S->step) r = std::max(r, resume_prims(*S, t, shape_gap(a, b, P), k, true));
            S->pp[k] = r;
            continue;
          }
          S->pp[k] = t;
        }
        if (!pair_hit(a, b, P)) {
          if (S) {
            const double gap = shape_gap(a, b, P);
            if (gap > 0) S->pp[k] = resume_prims(*S, t, gap, k, true);
          }
          continue;
        }
        const Prim& A = prims[static_cast<size_t>(a)];
        const Prim& B = prims[static_cast<size_t>(b)];
        Result r;
        r.ok = false;
        r.time = t;
        r.distance = signed_distance(A.geom.get(), to_fcl(pose(P, a)), B.geom.get(), to_fcl(pose(P, b)));
        r.link = A.link;
        r.obstacle = B.pose_body < 0 ? "robot base link '" + B.link + "'" : label(b);
        r.reason = label(a) + " comes within " + fmt(r.distance) + " m of " + r.obstacle +
                   " at t = " + fmt(t) + " s (self-collision margin " + fmt(margin) + " m)";
        return r;
      }
      // the group pair is due again when its first primitive pair is
      if (S) S->pair[gk] = min_of(S->pp.data() + gp.begin, gp.end - gp.begin);
    }
    return {};
  }

  // A primitive's rate constants: its centre, and its shape as the pair tests see it (grown by
  // half the self margin).
  void set_lipschitz(Prim& pr, double radius, double length, const Eigen::Vector3d& box) const {
    const double e = 0.5 * margin;
    const double br = bounding_radius(pr.type, radius + e, length + 2 * e, box + Eigen::Vector3d::Constant(2 * e));
    const Eigen::Vector3d u = pr.origin.linear() * Eigen::Vector3d::UnitZ();
    pr.infl_radius = radius + e;
    pr.infl_length = length + 2 * e;
    pr.infl_box = box + Eigen::Vector3d::Constant(2 * e);
    pr.lip_c = lipschitz_all(pr.pose_body, pr.origin.translation(), 0.0, pr.type, u, true);
    pr.lip_s = lipschitz_all(pr.pose_body, pr.origin.translation(), br, pr.type, u, false);
  }

  std::vector<double> reach_of(int body, const Eigen::Isometry3d& origin, double br) const {
    std::vector<double> r(static_cast<size_t>(model.dof()), 0.0);
    for (int j = 0; j <= body; ++j) {
      double s = origin.translation().norm() + br;
      for (int k = j + 1; k <= body; ++k)
        s += model.bodies[static_cast<size_t>(k)].parent_to_joint.translation().norm();
      r[static_cast<size_t>(j)] = s;
    }
    return r;
  }

  void build() {
    const int n = model.dof();
    c = p.clearance >= 0 ? p.clearance : env.mounting.clearance;
    if (!(c > 0) || !std::isfinite(c))
      throw Error("feasibility/fcl: clearance " + fmt(c) +
                  " m must be > 0 (set mounting_surface.clearance or the plugin's clearance)");
    margin = p.sample_fraction * c + p.self_margin;
    if (env.mounting.type == MountingSurface::Type::Plane) {
      surface = std::make_shared<fcl::Halfspaced>(Eigen::Vector3d::UnitZ(), env.mounting.height + c);
      slab = std::make_shared<fcl::Boxd>(4.0, 4.0, 2.0);  // GJK precision scales with size
    } else {
      if (!(env.mounting.box_size.minCoeff() > 0))
        throw Error("feasibility/fcl: mounting surface box size must be positive");
      const Eigen::Vector3d s = env.mounting.box_size;
      surface = std::make_shared<fcl::Boxd>(s.x() + 2 * c, s.y() + 2 * c, s.z() + 2 * c);
      surface_exact = std::make_shared<fcl::Boxd>(s.x(), s.y(), s.z());
    }
    for (size_t k = 0; k < model.collisions.size(); ++k) {
      const auto& cp = model.collisions[k];
      Prim pr;
      pr.index = static_cast<int>(k);
      pr.pose_body = pr.pair_body = cp.body;
      pr.link = cp.link;
      pr.origin = cp.origin;
      pr.geom = make_geom(cp.type, cp.radius, cp.length, cp.box, 0.0);
      pr.inflated = make_geom(cp.type, cp.radius, cp.length, cp.box, 0.5 * margin);
      pr.bound_r = bounding_radius(cp.type, cp.radius, cp.length, cp.box);
      pr.reach = reach_of(cp.body, cp.origin, pr.bound_r);
      pr.surface = cp.body >= 0;
      pr.type = cp.type;
      set_lipschitz(pr, cp.radius, cp.length, cp.box);
      prims.push_back(std::move(pr));
    }
    if (object && p.check_object && n > 0) {
      Prim pr;
      pr.pose_body = n - 1;
      pr.pair_body = n;
      pr.link = "object";
      pr.origin = model.tool_offset * object->grasp;
      const auto type = object->shape == ObjectModel::Shape::Sphere ? CollisionPrimitive::Type::Sphere
                                                                    : CollisionPrimitive::Type::Box;
      const double r = 0.5 * object->size.x();
      pr.geom = make_geom(type, r, 0, object->size, 0.0);
      pr.inflated = make_geom(type, r, 0, object->size, 0.5 * margin);
      pr.bound_r = bounding_radius(type, r, 0, object->size);
      pr.reach = reach_of(n - 1, pr.origin, pr.bound_r);
      pr.type = type;
      set_lipschitz(pr, r, 0, object->size);
      object_prim = static_cast<int>(prims.size());
      prims.push_back(std::move(pr));
    }

    // Reference configuration.
    ref_q = 0.5 * (model.limits.q_min + model.limits.q_max);
    if (!p.reference_q.empty()) {
      if (static_cast<int>(p.reference_q.size()) != n)
        throw Error("feasibility/fcl: params.reference_q has " + std::to_string(p.reference_q.size()) +
                    " entries; robot '" + model.name + "' has " + std::to_string(n) + " arm joints");
      ref_q = Eigen::Map<const Eigen::VectorXd>(p.reference_q.data(), n);
      check_joint_positions(model, ref_q, "feasibility/fcl: params.reference_q");
    }
    build_groups();
    RobotWorkspace ws(model);
    Poses P;
    pose_all(ws, ref_q, Eigen::Vector3d::Zero(), P);
    const std::vector<Eigen::Isometry3d>& T = P.T;

    // Leading bodies whose joint axes are all parallel to the surface normal keep their height.
    int prefix = 0;
    for (; prefix < n; ++prefix) {
      const Eigen::Vector3d ax = ws.body_pose[static_cast<size_t>(prefix)].linear() *
                                 model.bodies[static_cast<size_t>(prefix)].axis;
      if (std::abs(ax.z()) < 1.0 - 1e-9) break;
    }
    const fcl::Transform3d Ts = surface_tf(Eigen::Vector3d::Zero());
    for (size_t i = 0; i < prims.size(); ++i) {
      Prim& pr = prims[i];
      if (pr.pose_body < 0) continue;
      if (pr.pose_body < prefix && static_cast<int>(i) != object_prim &&
          surface_hit(static_cast<int>(i), T[i], Ts)) {
        pr.surface = false;
        exclusions.push_back("surface: link '" + pr.link + "' primitive " + std::to_string(pr.index) +
                             " (height fixed by vertical joint axes; touches the surface at the "
                             "reference configuration)");
      }
    }
    build_groups();  // again: the surface exclusions split groups

    // Self pairs.
    auto link_of = [&](const Prim& pr) { return pr.pair_body < 0 ? std::string("base") : pr.link; };
    std::set<std::pair<std::string, std::string>> allowed;
    std::set<std::string> known{"base", "object"};
    for (const auto& pr : prims) known.insert(pr.link);
    for (const auto& [a, b] : p.allowed_pairs) {
      for (const auto& l : {a, b})
        if (!known.count(l))
          throw Error("feasibility/fcl: params.allowed_pairs names unknown link '" + l +
                      "' (links with collision primitives, 'base' or 'object')");
      allowed.insert({a, b});
      allowed.insert({b, a});
    }
    std::set<std::pair<int, int>> ref_bodies;
    for (size_t a = 0; a < prims.size(); ++a)
      for (size_t b = a + 1; b < prims.size(); ++b) {
        const Prim& A = prims[a];
        const Prim& B = prims[b];
        if (A.pair_body == B.pair_body || std::abs(A.pair_body - B.pair_body) == 1) continue;
        if (A.pair_body < 0 && B.pair_body < 0) continue;
        if (allowed.count({link_of(A), link_of(B)}) || allowed.count({A.link, B.link})) continue;
        if (pair_hit(static_cast<int>(a), static_cast<int>(b), P)) {
          exclusions.push_back("self: " + label(static_cast<int>(a)) + " / " +
                               label(static_cast<int>(b)) + " (collide at the reference configuration)");
          continue;
        }
        self_pairs.emplace_back(static_cast<int>(a), static_cast<int>(b));
      }
    order_self_pairs();
  }

  double prim_speed(const Prim& pr, const Eigen::VectorXd& qd_abs, double base_speed) const {
    double v = base_speed;
    for (int j = 0; j <= pr.pose_body && j < model.dof(); ++j)
      v += qd_abs[j] * pr.reach[static_cast<size_t>(j)];
    return v;
  }
};

CollisionChecker::CollisionChecker(const RobotModel& model, const ObjectModel* object,
                                   const Environment& env, const Params& params)
    : impl_(std::make_unique<Impl>(model, object, env, params)) {
  impl_->build();
}

CollisionChecker::~CollisionChecker() = default;

double CollisionChecker::clearance() const { return impl_->c; }

std::vector<CollisionChecker::RateEntity> CollisionChecker::rate_entities() const {
  std::vector<RateEntity> out;
  for (int pass = 0; pass < 2; ++pass)
    for (const auto& pr : impl_->prims) {
      RateEntity e;
      e.body = pr.pose_body;
      e.origin = pr.origin;
      e.point = pass == 1;
      e.type = static_cast<int>(pr.type);
      e.radius = pr.infl_radius;
      e.length = pr.infl_length;
      e.box = pr.infl_box;
      e.k = pass == 0 ? pr.lip_s : pr.lip_c;
      out.push_back(std::move(e));
    }
  for (size_t g = 0; g < impl_->groups.size(); ++g) {
    RateEntity e;
    e.body = impl_->groups[g].pose_body;
    e.origin.translation() = impl_->groups[g].centre;
    e.point = true;
    e.k = impl_->group_lip[g];
    out.push_back(std::move(e));
  }
  return out;
}
double CollisionChecker::self_test_margin() const { return impl_->margin; }
int CollisionChecker::self_pairs() const { return static_cast<int>(impl_->self_pairs.size()); }

std::vector<int> CollisionChecker::surface_excluded() const {
  std::vector<int> out;
  for (const auto& pr : impl_->prims)
    if (!pr.surface) out.push_back(pr.index);
  return out;
}

std::string CollisionChecker::describe() const {
  std::string s = "feasibility/fcl: " + std::to_string(impl_->prims.size()) + " primitives, " +
                  std::to_string(impl_->self_pairs.size()) + " self pairs tested, clearance " +
                  fmt(impl_->c) + " m, self margin " + fmt(impl_->margin) + " m\n";
  for (const auto& e : impl_->exclusions) s += "  excluded " + e + "\n";
  return s;
}

Result CollisionChecker::check_configuration(const Eigen::VectorXd& q, bool holding, double time,
                                             const Eigen::Vector2d& base_shift) const {
  const RobotModel& m = impl_->model;
  if (q.size() != m.total_dof() && q.size() != m.dof())
    throw Error("feasibility/fcl: configuration has " + std::to_string(q.size()) +
                " entries; robot '" + m.name + "' has " + std::to_string(m.total_dof()));
  require_finite(q, "feasibility/fcl: configuration");
  RobotWorkspace ws(m);
  Impl::Poses P;
  Result r = impl_->check(q.head(m.dof()), holding && impl_->object_prim >= 0, time,
                          Eigen::Vector3d(base_shift.x(), base_shift.y(), 0.0), ws, P);
  r.samples = 1;
  return r;
}

double CollisionChecker::max_point_speed(const Eigen::VectorXd& qd_abs) const {
  const RobotModel& m = impl_->model;
  const double vb = (m.base.present && qd_abs.size() >= m.dof() + 2)
                        ? std::hypot(qd_abs[m.dof()], qd_abs[m.dof() + 1])
                        : 0.0;
  double v = 0;
  for (const auto& pr : impl_->prims)
    if (pr.pose_body >= 0 || vb > 0) v = std::max(v, impl_->prim_speed(pr, qd_abs, vb));
  return v;
}

double CollisionChecker::sampling_step(const Trajectory& traj) const {
  Eigen::VectorXd qd_abs = Eigen::VectorXd::Zero(traj.dofs());
  for (int i = 0; i < traj.dofs(); ++i)
    for (const auto& s : traj.segments(i)) qd_abs[i] = std::max(qd_abs[i], segment_max_speed(s));
  const double v = max_point_speed(qd_abs);
  const double bound = v > 0 ? impl_->p.sample_fraction * impl_->c / v : impl_->p.max_step;
  return std::min(impl_->p.max_step, bound);
}

namespace {
// The target box as obstacles: four walls and the floor, each inflated by the clearance (the
// surface check's rule), with bounding radii for the prefilter.
struct BoxParts {
  static constexpr int kParts = 5;
  std::array<const char*, kParts> name{};
  std::array<Eigen::Vector3d, kParts> centre;
  std::array<std::shared_ptr<fcl::Boxd>, kParts> geom;
  std::array<fcl::Transform3d, kParts> tf;
  std::array<double, kParts> rad{};
  std::array<Eigen::Vector3d, kParts> half;  // half extents (inflated)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();  // parts' orientation (box yaw)
};

BoxParts box_parts(const TargetBox& box, double depth, double th, double c) {
  if (!(depth > 0)) throw Error("feasibility/fcl: target box depth must be > 0");
  const double L = box.size.x(), W = box.size.y();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d top = box.center;
  const std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, BoxParts::kParts> cs{{
      {top + R * Eigen::Vector3d(0.5 * (L + th), 0, -0.5 * depth), {th, W + 2 * th, depth}},
      {top + R * Eigen::Vector3d(-0.5 * (L + th), 0, -0.5 * depth), {th, W + 2 * th, depth}},
      {top + R * Eigen::Vector3d(0, 0.5 * (W + th), -0.5 * depth), {L, th, depth}},
      {top + R * Eigen::Vector3d(0, -0.5 * (W + th), -0.5 * depth), {L, th, depth}},
      {top + R * Eigen::Vector3d(0, 0, -depth - 0.5 * th), {L + 2 * th, W + 2 * th, th}},
  }};
  BoxParts b;
  for (int k = 0; k < BoxParts::kParts; ++k) {
    b.name[k] = k < 4 ? "wall" : "floor";
    b.centre[k] = cs[k].first;
    const Eigen::Vector3d sz = cs[k].second + Eigen::Vector3d::Constant(2 * c);
    b.geom[k] = std::make_shared<fcl::Boxd>(sz.x(), sz.y(), sz.z());
    b.tf[k] = fcl::Transform3d::Identity();
    b.tf[k].linear() = R;
    b.tf[k].translation() = cs[k].first;
    b.rad[k] = 0.5 * sz.norm();
    b.half[k] = 0.5 * sz;
  }
  b.R = R;
  return b;
}
}  // namespace

Result CollisionChecker::check_trajectory(const Trajectory& traj) const {
  return sweep(traj, true, nullptr, 0.0);
}

Result CollisionChecker::check_trajectory(const Trajectory& traj, const TargetBox& box, double depth) const {
  return sweep(traj, true, &box, depth);
}

Result CollisionChecker::check_trajectory_box(const Trajectory& traj, const TargetBox& box, double depth) const {
  return sweep(traj, false, &box, depth);
}

// One sampled pass of CollisionChecker::sweep(): the schedule of group tests, the configuration
// buffers and the grid walk, in named stages (the schedule's set-up, the box test of one sample,
// one sample, the walk over the grid).
struct CollisionChecker::Impl::Sweep {
  const Impl& I;
  const RobotModel& m;
  const Trajectory& traj;
  const bool scene;
  const TargetBox* box;
  const BoxParts parts;
  const double dt, T_end, t_rel;
  const int n, na;
  const size_t G;  // groups
  Schedule S;
  Eigen::VectorXd q, qd, qdd, q0;
  RobotWorkspace ws;
  Poses P;
  const bool obj;
  const long steps;
  int count = 0;
  // Robot links (and the object while held) against the box parts, at the poses in P; a
  // group's sphere clear of a part clears all its members.
  std::vector<unsigned char> group_parts;  // bit k: may touch part k
  std::vector<int> hint;  // segment cursors: the grid is increasing
  double next_due = 0;    // no group test can fail before this time: samples before it are skipped
  static constexpr size_t kP = BoxParts::kParts;
  static constexpr double inf = std::numeric_limits<double>::infinity();

  Sweep(const Impl& impl, const Trajectory& tr, bool scene_, const TargetBox* box_, double depth, double step)
      : I(impl), m(impl.model), traj(tr), scene(scene_), box(box_),
        parts(box_ ? box_parts(*box_, depth, impl.p.rim_thickness, impl.c) : BoxParts{}), dt(step),
        T_end(tr.duration()), t_rel(tr.target_time()), n(tr.dofs()), na(impl.model.dof()), G(impl.groups.size()),
        q(n), qd(n), qdd(n), q0(n), ws(impl.model), obj(impl.object_prim >= 0),
        steps(static_cast<long>(std::ceil(T_end / dt - 1e-9))), group_parts(impl.groups.size()),
        hint(static_cast<size_t>(n), 0) {
    init_schedule();
    traj.sample(0.0, q0, qd, qdd);
  }

  // The schedule of group tests (see Impl::Schedule): speed bounds from the exact per-DoF speed
  // maxima of the segments in each window; tests that never apply start at infinity.
  void init_schedule() {
    S.step = dt;
    const long K = std::max(1L, static_cast<long>(std::ceil(T_end / S.window)));
    S.qd_w.setZero(K, na + 1);
    Eigen::VectorXd col = Eigen::VectorXd::Zero(K);
    for (int i = 0; i < na; ++i) {
      col.setZero();
      window_maxima(traj.segments(i), S.window, K, col);
      S.qd_w.col(i) = col;
    }
    if (m.base.present) {
      Eigen::VectorXd bx = Eigen::VectorXd::Zero(K), by = Eigen::VectorXd::Zero(K);
      window_maxima(traj.segments(na), S.window, K, bx);
      window_maxima(traj.segments(na + 1), S.window, K, by);
      for (long w = 0; w < K; ++w) S.qd_w(w, na) = std::hypot(bx[w], by[w]);
    }
    S.pp.assign(I.self_pairs.size(), 0.0);
    S.surf.assign(G, inf);
    if (scene)
      for (size_t i = 0; i < I.prims.size(); ++i)
        if (I.prims[i].surface) S.surf[static_cast<size_t>(I.group_of[i])] = 0.0;
    S.pair.assign(I.group_pairs.size(), scene && I.p.check_self ? 0.0 : inf);
    S.box.assign(G * BoxParts::kParts, box ? 0.0 : inf);
    S.psurf.assign(I.prims.size(), 0.0);
    S.pbox.assign(I.prims.size() * BoxParts::kParts, box ? 0.0 : inf);
  }

  // Each part also as its box (inflated by the clearance): a sphere clear of it by more than
  // FCL's tolerance cannot collide with it, which schedules tests whose spheres overlap the
  // part's bounding sphere (walls and floor are flat: their spheres are loose).
  double obb_slack(const Eigen::Vector3d& x, double radius, int k) const {
    const Eigen::Vector3d local = parts.R.transpose() * (x - parts.centre[k]);
    return (local.cwiseAbs() - parts.half[k]).cwiseMax(0.0).norm() - radius - Impl::kDistanceTolerance;
  }

  // Group level of the box test at t: which parts each group's sphere may touch (group_parts),
  // the others rescheduled. True when some group may touch some part.
  bool box_groups(double t, bool holding) {
    const double horizon = Impl::kRefreshSteps * dt;
    unsigned char any = 0;
    for (size_t g = 0; g < G; ++g) {
      unsigned char bits = 0;
      const bool gone = static_cast<int>(g) == I.object_group && !holding;
      // When one of the group's part tests is due soon, all five are evaluated now (a test not
      // yet due only ever gets a later due time: both bounds hold), so that they come due
      // together rather than one sample each.
      const bool soon = !gone && min_of(&S.box[g * kP], kP) <= t + horizon;
      for (int k = 0; k < BoxParts::kParts; ++k) {
        double& next = S.box[g * kP + static_cast<size_t>(k)];
        if (gone) next = inf;
        if (!soon) continue;
        const double slack = (P.gc[g] - parts.centre[k]).norm() - (I.groups[g].radius + parts.rad[k]);
        const double s2 = obb_slack(P.gc[g], I.groups[g].radius, k);
        const double* wt = I.group_world[g].data();
        if (next > t) {  // not due: only lengthen
          if (slack > 0) next = std::max(next, I.resume_w(S, t, std::max(slack, s2), wt, true));
          continue;
        }
        if (slack > 0) {
          next = I.resume_w(S, t, std::max(slack, s2), wt, true);
          continue;
        }
        // its members are tested below; due again when the first of them is, and not before
        // the group's sphere can reach the part's box
        bits |= 1u << k;
        next = s2 > 0 ? I.resume_w(S, t, s2, wt, true) : t;
      }
      group_parts[g] = bits;
      any |= bits;
    }
    return any != 0;
  }

  // Primitive level of the box test at t, for the parts box_groups() left open: FCL where the
  // prefilters pass; the first collision as the result.
  Result box_members(double t, bool holding) {
    const double horizon = Impl::kRefreshSteps * dt;
    Result r;
    for (size_t i = 0; i < I.prims.size(); ++i) {
      const auto& pr = I.prims[i];
      if (static_cast<int>(i) == I.object_prim && !holding) continue;
      const unsigned char bits = group_parts[static_cast<size_t>(I.group_of[i])];
      if (!bits) continue;
      for (int k = 0; k < BoxParts::kParts; ++k) {
        if (!(bits >> k & 1u)) continue;
        double& pn = S.pbox[i * kP + static_cast<size_t>(k)];
        if (pn > t + horizon) continue;
        const Eigen::Isometry3d& Ti = I.pose(P, static_cast<int>(i));
        const double* wt = I.prim_world[i].data();
        const double s2 = obb_slack(Ti.translation(), pr.bound_r, k);
        const double ps = (Ti.translation() - parts.centre[k]).norm() - (pr.bound_r + parts.rad[k]);
        if (pn > t) {  // due soon: only lengthen
          if (std::max(ps, s2) > 0) pn = std::max(pn, I.resume_w(S, t, std::max(ps, s2), wt, true));
          continue;
        }
        if (ps > 0) {  // the prefilter rejects
          pn = I.resume_w(S, t, std::max(ps, s2), wt, true);
          continue;
        }
        if (!collide(pr.geom.get(), to_fcl(Ti), parts.geom[k].get(), parts.tf[k])) {
          pn = s2 > 0 ? I.resume_w(S, t, s2, wt, true) : t;
          continue;
        }
        r.ok = false;
        r.time = t;
        r.link = pr.link;
        r.obstacle = std::string("target box ") + parts.name[k];
        r.reason = I.label(static_cast<int>(i)) + " comes within " + fmt(I.c) + " m of the target box's " +
                   parts.name[k] + " at t = " + fmt(t) + " s";
        return r;
      }
    }
    return r;
  }

  // The box test at t: groups, then members; each open group-part test is due again when the
  // first of its members' tests is.
  Result box_hit(double t, bool holding) {
    if (!box_groups(t, holding)) return Result{};
    Result r = box_members(t, holding);
    if (!r.ok) return r;
    for (size_t g = 0; g < G; ++g)
      for (int k = 0; k < BoxParts::kParts; ++k)
        if (group_parts[g] >> k & 1u) {
          double due = inf;
          for (int i : I.group_members[g]) due = std::min(due, S.pbox[static_cast<size_t>(i) * kP + static_cast<size_t>(k)]);
          double& next = S.box[g * kP + static_cast<size_t>(k)];
          next = std::max(next, due);
        }
    return r;
  }

  // One sample at t (skipped while nothing can fail before next_due).
  Result at(double t) {
    if (t < next_due) return Result{};
    traj.sample_hinted(t, q, qd, qdd, hint.data());
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    if (m.base.present) shift.head<2>() = q.segment<2>(na) - q0.segment<2>(na);
    ++count;
    const bool holding = obj && t <= t_rel;
    if (scene) {
      Result r = I.check(q.head(na), holding, t, shift, ws, P, &S);  // poses P as well
      if (!r.ok) return r;
    } else {
      I.begin_poses(ws, q.head(na), shift, P);
    }
    if (box) {
      Result r = box_hit(t, holding);
      if (!r.ok) return r;
    }
    next_due = S.next();
    return Result{};
  }

  double tk(long k) const { return std::min(static_cast<double>(k) * dt, T_end); }
  // First grid index whose time is >= x (> x when `strict`), steps + 1 if none.
  long first_at(double x, bool strict) const {
    if (!(x <= T_end)) return steps + 1;
    long k = std::clamp(static_cast<long>(std::ceil(x / dt)), 0L, steps + 1);
    auto before = [&](long i) { return strict ? tk(i) <= x : tk(i) < x; };
    while (k > 0 && !before(k - 1)) --k;
    while (k <= steps && before(k)) ++k;
    return k;
  }

  // The walk over the grid 0, dt, ..., T_end, with the exact release instant as an extra sample
  // when it is interior, jumping over samples before next_due.
  Result run() {
    bool release_done = !(t_rel > 0 && t_rel < T_end);  // exact release sample, if interior
    const long k_rel = release_done ? steps + 1 : first_at(t_rel, true);  // first sample past the release
    for (long k = 0; k <= steps; ++k) {
      const double t = tk(k);
      if (!release_done && t > t_rel) {
        release_done = true;
        Result r = at(t_rel);
        if (!r.ok) {
          r.samples = count;
          r.step = dt;
          return r;
        }
      }
      if (t < next_due) {
        // Nothing can fail before next_due: go on at the first sample at or after it (or the one
        // past the release, which comes with the release sample).
        long kn = std::max(first_at(next_due, false), k + 1);
        if (!release_done) kn = std::min(kn, std::max(k_rel, k + 1));
        k = kn - 1;
        continue;
      }
      Result r = at(t);
      if (!r.ok) {
        r.samples = count;
        r.step = dt;
        r.reason += " [trajectory sampled every " + fmt(1e3 * dt, 2) + " ms]";
        return r;
      }
    }
    Result ok;
    ok.samples = count;
    ok.step = dt;
    return ok;
  }
};

Result CollisionChecker::sweep(const Trajectory& traj, bool scene, const TargetBox* box, double depth) const {
  const RobotModel& m = impl_->model;
  if (traj.dofs() != m.total_dof())
    throw Error("feasibility/fcl: trajectory has " + std::to_string(traj.dofs()) +
                " DoFs; robot '" + m.name + "' has " + std::to_string(m.total_dof()) +
                (m.base.present ? " (7 arm joints + base x, y)" : ""));
  if (!(traj.duration() >= 0) || !std::isfinite(traj.duration()))
    throw Error("feasibility/fcl: trajectory duration must be finite and >= 0");
  Impl::Sweep sw(*impl_, traj, scene, box, depth, sampling_step(traj));
  return sw.run();
}

Result CollisionChecker::check_flight(const ObjectState& release, const TargetBox& box,
                                      double depth, const FlightModel& flight) const {
  Result res;
  if (impl_->object_prim < 0) return res;
  const auto& op = impl_->prims[static_cast<size_t>(impl_->object_prim)];
  const double rob = op.bound_r + impl_->p.rim_clearance;
  const double th = impl_->p.rim_thickness;
  if (!(depth > 0)) throw Error("feasibility/fcl: target box depth must be > 0");
  // Walls around the opening: inner faces at +-L/2 (box x) and +-W/2 (box y), top at the
  // opening height, `depth` high.
  const double L = box.size.x(), W = box.size.y();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(box.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  struct Wall {
    Eigen::Vector3d centre, size;
  };
  const Eigen::Vector3d top = box.center;
  std::array<Wall, 4> walls{{
      {top + R * Eigen::Vector3d(0.5 * (L + th), 0, -0.5 * depth), {th, W + 2 * th, depth}},
      {top + R * Eigen::Vector3d(-0.5 * (L + th), 0, -0.5 * depth), {th, W + 2 * th, depth}},
      {top + R * Eigen::Vector3d(0, 0.5 * (W + th), -0.5 * depth), {L, th, depth}},
      {top + R * Eigen::Vector3d(0, -0.5 * (W + th), -0.5 * depth), {L, th, depth}},
  }};
  // The near wall: closest to the release point.
  int near = 0;
  for (int w = 1; w < 4; ++w)
    if ((walls[w].centre - release.p).head<2>().norm() < (walls[near].centre - release.p).head<2>().norm())
      near = w;
  const double g = std::abs(impl_->env.gravity);
  const double dt = 1e-3;
  // Stop once the object is entirely below the rim (inside the box or missed: the planner's
  // landing check decides which), or at flight_max_time.
  double t_end = flight.time_to_height(release, top.z() - rob, impl_->p.flight_max_time);
  if (t_end < 0) t_end = impl_->p.flight_max_time;
  const int steps = std::max(1, static_cast<int>(std::ceil(t_end / dt)));
  std::vector<ObjectState> xs;
  flight.sample(release, dt, steps, xs);
  std::array<std::shared_ptr<fcl::Boxd>, 4> wall_geom;
  std::array<fcl::Transform3d, 4> wall_tf;
  std::array<double, 4> wall_r{};
  for (int w = 0; w < 4; ++w) {
    wall_geom[w] = std::make_shared<fcl::Boxd>(walls[w].size.x(), walls[w].size.y(), walls[w].size.z());
    wall_tf[w] = fcl::Transform3d::Identity();
    wall_tf[w].linear() = R;
    wall_tf[w].translation() = walls[w].centre;
    wall_r[w] = 0.5 * walls[w].size.norm();
  }
  for (size_t k = 0; k < xs.size(); ++k) {
    // Any instant of the step lies within (|v| + g dt) dt / 2 of a sample.
    const double e = 0.5 * dt * (xs[k].v.norm() + g * dt);
    for (int w = 0; w < 4; ++w) {
      const double d_c = (xs[k].p - walls[w].centre).norm();
      if (d_c > wall_r[w] + rob + e + 1e-9) continue;
      fcl::Sphered s(rob + e);
      fcl::Transform3d Tk = fcl::Transform3d::Identity();
      Tk.translation() = xs[k].p;
      if (collide(&s, Tk, wall_geom[w].get(), wall_tf[w])) {
        fcl::Sphered s0(op.bound_r);
        res.ok = false;
        res.time = static_cast<double>(k) * dt;
        res.distance = signed_distance(&s0, Tk, wall_geom[w].get(), wall_tf[w]);
        res.link = "object";
        res.obstacle = w == near ? "near wall" : "wall";
        res.reason = "object in flight comes within " + fmt(res.distance) + " m of the target box's " +
                     (w == near ? std::string("near") : std::string("far/side")) + " wall at t = " +
                     fmt(res.time) + " s after release (object radius " + fmt(op.bound_r) +
                     " m, rim clearance " + fmt(impl_->p.rim_clearance) + " m)";
        res.samples = static_cast<int>(k + 1);
        res.step = dt;
        return res;
      }
    }
  }
  res.samples = static_cast<int>(xs.size());
  res.step = dt;
  return res;
}

}  // namespace throwkit::fcl_check
