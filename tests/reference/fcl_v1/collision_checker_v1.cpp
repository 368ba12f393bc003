// v1::CollisionChecker: the scheduled checker as it was before the due-list / axis-distance
// rework of collision_checker.cpp (commit bcef81e), kept unchanged as a reference path: test_fcl
// and bench_fcl compare the current checker's results against it, trajectory by trajectory.
// Not used by the plugin. (Params::load lives in collision_checker.cpp.)
#include "reference/fcl_v1/collision_checker_v1.hpp"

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

namespace throwkit::fcl_check::v1 {

using Geom = fcl::CollisionGeometry<double>;
using GeomPtr = std::shared_ptr<Geom>;

namespace {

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

}  // namespace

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
  std::vector<std::vector<double>> group_reach;  // per group: distance bound to joint j's origin
  std::vector<int> group_of;  // group of each primitive
  int object_group = -1;
  // self_pairs, ordered by group pair: [begin, end) join groups ga and gb
  struct GroupPair {
    int ga = 0, gb = 0;
    std::size_t begin = 0, end = 0;
  };
  std::vector<GroupPair> group_pairs;

  // Along a trajectory: for each sphere test (group vs mounting surface, group pair and
  // primitive pair, group vs target box part) the earliest time it can fail again. With slack
  // s > 0 (sphere distance beyond the test's threshold) at time t and v an upper bound of the
  // rate at which that distance can shrink, the sphere test rejects at every t' < t + s / v, as it
  // would if evaluated there; samples at which every test is so rejected are skipped (no
  // kinematics at all). The outcome is the same as testing every sample. The rates, from each
  // DoF's largest speed in the 50 ms window (see resume_local): against the surface and the box,
  // the group's point-speed bound; between two bodies, only the joints between them change their
  // distance, so the far body's reach from those joints alone.
  struct Schedule {
    std::vector<double> surf, pair, box;  // per group; per group pair; per group x box part
    std::vector<double> pp;               // per self pair (primitive level)
    double step = 0;                      // the sweep's sampling step (s)
    // Local speed bounds: per window of `window` s, each DoF's largest |qd| on the segments that
    // overlap it (row w: window w; base speed in the last column).
    double window = 0.05;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> qd_w;
    double next() const {
      double m = std::numeric_limits<double>::infinity();
      for (const auto* x : {&surf, &pair, &box})
        for (double d : *x) m = std::min(m, d);
      return m;
    }
  };
  // When a test with `slack` at time t can next fail: its distance shrinks at most at the rate of
  // the window it is in (windowed speed bounds), so walk forward through the windows until the
  // slack is used up. The rate of a test: joints lo+1 .. hi of `reach` (the far point's distance
  // bounds), plus the base speed when `base`.
  double resume_local(const Schedule& S, double t, double slack, int lo, int hi,
                      const std::vector<double>& reach, bool base) const {
    const double inf = std::numeric_limits<double>::infinity();
    const long K = S.qd_w.rows();
    if (K == 0) return inf;
    const int na = model.dof(), j0 = std::max(lo + 1, 0), j1 = std::min(hi, na - 1);
    long w = std::clamp(static_cast<long>(std::floor(t / S.window)), 0L, K - 1);
    double tc = t, left = (1 - 1e-9) * slack;
    for (; w < K; ++w) {
      double v = base ? S.qd_w(w, na) : 0.0;
      for (int j = j0; j <= j1; ++j) v += S.qd_w(w, j) * reach[static_cast<size_t>(j)];
      const double te = (w + 1 == K) ? inf : static_cast<double>(w + 1) * S.window;
      if (v * (te - tc) >= left) return tc + left / v;
      left -= v * (te - tc);
      tc = te;
    }
    return inf;  // past the end: nothing left to check
  }
  double resume_pair(const Schedule& S, double t, double slack, int ga, int gb) const {
    const int ba = groups[static_cast<size_t>(ga)].pose_body, bb = groups[static_cast<size_t>(gb)].pose_body;
    return resume_local(S, t, slack, std::min(ba, bb), std::max(ba, bb),
                        group_reach[static_cast<size_t>(ba >= bb ? ga : gb)], false);
  }
  double resume_prims(const Schedule& S, double t, double slack, int a, int b) const {
    if (!(slack > 0)) return t;
    const Prim& A = prims[static_cast<size_t>(a)];
    const Prim& B = prims[static_cast<size_t>(b)];
    return resume_local(S, t, slack, std::min(A.pose_body, B.pose_body), std::max(A.pose_body, B.pose_body),
                        A.pose_body >= B.pose_body ? A.reach : B.reach, false);
  }
  static constexpr double kDistanceTolerance = 2e-3;  // m, below FCL 0.7 / libccd distance errors

  // Primitive poses of one configuration, computed when first needed; group centres eagerly.
  struct Poses {
    std::vector<Eigen::Isometry3d> T;
    std::vector<unsigned char> have;
    std::vector<Eigen::Vector3d> gc;
    const RobotWorkspace* ws = nullptr;
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  };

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
    group_reach.clear();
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
      Eigen::Isometry3d at = Eigen::Isometry3d::Identity();
      at.translation() = G.centre;
      group_reach.push_back(reach_of(G.pose_body, at, G.radius));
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
        group_pairs.push_back(GroupPair{kk.first, kk.second, k, k});
      group_pairs.back().end = k + 1;
    }
  }

  // Surface and self tests of one configuration (posed into P). With a schedule S, tests it
  // shows cannot fail at t are skipped, and the others update it.
  Result check(const Eigen::Ref<const Eigen::VectorXd>& q_arm, bool holding, double t,
               const Eigen::Vector3d& shift, RobotWorkspace& ws, Poses& P, Schedule* S = nullptr) const {
    begin_poses(ws, q_arm, shift, P);
    const fcl::Transform3d Ts = surface_tf(shift);
    const int n = static_cast<int>(prims.size());
    const double inf = std::numeric_limits<double>::infinity();
    if (S && !holding && object_group >= 0) {  // the object's tests are over after release
      S->surf[static_cast<size_t>(object_group)] = inf;
      for (size_t k = 0; k < group_pairs.size(); ++k)
        if (group_pairs[k].ga == object_group || group_pairs[k].gb == object_group) S->pair[k] = inf;
    }
    thread_local std::vector<signed char> near;  // per group: -1 unknown, 0 far, 1 near
    near.assign(groups.size(), -1);
    for (int i = 0; i < n; ++i) {
      if (!prims[static_cast<size_t>(i)].surface) continue;
      if (i == object_prim && !holding) continue;
      const int g = group_of[static_cast<size_t>(i)];
      signed char& gn = near[static_cast<size_t>(g)];
      if (gn < 0) {
        if (S && S->surf[static_cast<size_t>(g)] > t) {
          gn = 0;
        } else {
          const double slack = surface_slack(P, g, Ts);
          gn = slack <= 0;
          if (S)
            S->surf[static_cast<size_t>(g)] =
                slack > 0 ? resume_local(*S, t, slack, -1, groups[static_cast<size_t>(g)].pose_body,
                                         group_reach[static_cast<size_t>(g)], true)
                          : t;
        }
      }
      if (!gn) continue;
      const Eigen::Isometry3d& Ti = pose(P, i);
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
    if (p.check_self) {
      for (size_t gk = 0; gk < group_pairs.size(); ++gk) {
        const GroupPair& gp = group_pairs[gk];
        if ((gp.ga == object_group || gp.gb == object_group) && !holding) continue;
        if (S && S->pair[gk] > t) continue;
        const double slack = (P.gc[static_cast<size_t>(gp.ga)] - P.gc[static_cast<size_t>(gp.gb)]).norm() -
                             (groups[static_cast<size_t>(gp.ga)].radius + groups[static_cast<size_t>(gp.gb)].radius + margin);
        if (slack > 0) {
          if (S) S->pair[gk] = resume_pair(*S, t, slack, gp.ga, gp.gb);
          continue;
        }
        double due = inf;  // the group pair is due again when its first primitive pair is
        for (size_t k = gp.begin; k < gp.end; ++k) {
          const auto [a, b] = self_pairs[k];
          if (S) {
            if (S->pp[k] > t) {
              due = std::min(due, S->pp[k]);
              continue;
            }
            const double ps = (pose(P, a).translation() - pose(P, b).translation()).norm() -
                              (prims[static_cast<size_t>(a)].bound_r + prims[static_cast<size_t>(b)].bound_r + margin);
            if (ps > 0) {  // the sphere test rejects (as pair_hit's would)
              double r = resume_prims(*S, t, ps, a, b);
              // Close call: the shapes' own distance may buy more time than their spheres'.
              if (r < t + 8 * S->step) r = std::max(r, resume_prims(*S, t, shape_gap(a, b, P), a, b));
              S->pp[k] = r;
              due = std::min(due, r);
              continue;
            }
            S->pp[k] = t;
          }
          if (!pair_hit(a, b, P)) {
            if (S) {
              const double gap = shape_gap(a, b, P);
              if (gap > 0) S->pp[k] = resume_prims(*S, t, gap, a, b);
              due = std::min(due, S->pp[k]);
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
        if (S) S->pair[gk] = due;
      }
    }
    return {};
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
  }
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

Result CollisionChecker::sweep(const Trajectory& traj, bool scene, const TargetBox* box, double depth) const {
  const RobotModel& m = impl_->model;
  if (traj.dofs() != m.total_dof())
    throw Error("feasibility/fcl: trajectory has " + std::to_string(traj.dofs()) +
                " DoFs; robot '" + m.name + "' has " + std::to_string(m.total_dof()) +
                (m.base.present ? " (7 arm joints + base x, y)" : ""));
  if (!(traj.duration() >= 0) || !std::isfinite(traj.duration()))
    throw Error("feasibility/fcl: trajectory duration must be finite and >= 0");
  const BoxParts parts = box ? box_parts(*box, depth, impl_->p.rim_thickness, impl_->c) : BoxParts{};
  const double dt = sampling_step(traj);
  const double T_end = traj.duration(), t_rel = traj.target_time();
  const int n = traj.dofs(), na = m.dof();
  // The schedule of group tests (see Impl::Schedule): speed bounds from the exact per-DoF speed
  // maxima of the segments in each window; tests that never apply start at infinity.
  const double inf = std::numeric_limits<double>::infinity();
  const size_t G = impl_->groups.size();
  Impl::Schedule S;
  {
    S.step = dt;
    // windowed speed bounds (see Schedule)
    const long K = std::max(1L, static_cast<long>(std::ceil(T_end / S.window)));
    S.qd_w.setZero(K, na + 1);
    for (int i = 0; i < na; ++i)
      for (const auto& sg : traj.segments(i)) {
        const double vmax = segment_max_speed(sg);
        const long w0 = std::clamp(static_cast<long>(std::floor(sg.t0 / S.window)), 0L, K - 1);
        const long w1 = std::clamp(static_cast<long>(std::floor((sg.t0 + sg.duration) / S.window)), 0L, K - 1);
        for (long w = w0; w <= w1; ++w) S.qd_w(w, i) = std::max(S.qd_w(w, i), vmax);
      }
    if (m.base.present) {
      Eigen::VectorXd bx = Eigen::VectorXd::Zero(K), by = Eigen::VectorXd::Zero(K);
      for (int a = 0; a < 2; ++a)
        for (const auto& sg : traj.segments(na + a)) {
          const double vmax = segment_max_speed(sg);
          const long w0 = std::clamp(static_cast<long>(std::floor(sg.t0 / S.window)), 0L, K - 1);
          const long w1 = std::clamp(static_cast<long>(std::floor((sg.t0 + sg.duration) / S.window)), 0L, K - 1);
          for (long w = w0; w <= w1; ++w) (a ? by : bx)[w] = std::max((a ? by : bx)[w], vmax);
        }
      for (long w = 0; w < K; ++w) S.qd_w(w, na) = std::hypot(bx[w], by[w]);
    }
    S.pp.assign(impl_->self_pairs.size(), 0.0);
    S.surf.assign(G, inf);
    if (scene)
      for (size_t i = 0; i < impl_->prims.size(); ++i)
        if (impl_->prims[i].surface) S.surf[static_cast<size_t>(impl_->group_of[i])] = 0.0;
    S.pair.assign(impl_->group_pairs.size(), scene && impl_->p.check_self ? 0.0 : inf);
    S.box.assign(G * BoxParts::kParts, box ? 0.0 : inf);
  }
  Eigen::VectorXd q(n), qd(n), qdd(n), q0(n);
  traj.sample(0.0, q0, qd, qdd);
  RobotWorkspace ws(m);
  Impl::Poses P;
  const bool obj = impl_->object_prim >= 0;
  const long steps = static_cast<long>(std::ceil(T_end / dt - 1e-9));
  int count = 0;
  bool release_done = !(t_rel > 0 && t_rel < T_end);  // exact release sample, if interior
  // Robot links (and the object while held) against the box parts, at the poses in P; a
  // group's sphere clear of a part clears all its members.
  std::vector<unsigned char> group_parts(impl_->groups.size());  // bit k: may touch part k
  auto box_hit = [&](double t, bool holding) -> Result {
    Result r;
    for (size_t g = 0; g < G; ++g) {
      unsigned char bits = 0;
      const bool gone = static_cast<int>(g) == impl_->object_group && !holding;
      for (int k = 0; k < BoxParts::kParts; ++k) {
        double& next = S.box[g * BoxParts::kParts + static_cast<size_t>(k)];
        if (gone) next = inf;
        if (next > t) continue;
        const double slack = (P.gc[g] - parts.centre[k]).norm() - (impl_->groups[g].radius + parts.rad[k]);
        next = slack > 0 ? impl_->resume_local(S, t, slack, -1, impl_->groups[g].pose_body, impl_->group_reach[g], true) : t;
        if (slack <= 0) bits |= 1u << k;
      }
      group_parts[g] = bits;
    }
    for (size_t i = 0; i < impl_->prims.size(); ++i) {
      const auto& pr = impl_->prims[i];
      if (static_cast<int>(i) == impl_->object_prim && !holding) continue;
      const unsigned char bits = group_parts[static_cast<size_t>(impl_->group_of[i])];
      if (!bits) continue;
      for (int k = 0; k < BoxParts::kParts; ++k) {
        if (!(bits >> k & 1u)) continue;
        const Eigen::Isometry3d& Ti = impl_->pose(P, static_cast<int>(i));
        if ((Ti.translation() - parts.centre[k]).norm() > pr.bound_r + parts.rad[k]) continue;
        if (!collide(pr.geom.get(), to_fcl(Ti), parts.geom[k].get(), parts.tf[k])) continue;
        r.ok = false;
        r.time = t;
        r.link = pr.link;
        r.obstacle = std::string("target box ") + parts.name[k];
        r.reason = impl_->label(static_cast<int>(i)) + " comes within " + fmt(impl_->c) +
                   " m of the target box's " + parts.name[k] + " at t = " + fmt(t) + " s";
        return r;
      }
    }
    return r;
  };
  std::vector<int> hint(static_cast<size_t>(n), 0);  // segment cursors: the grid is increasing
  double next_due = 0;  // no group test can fail before this time: samples before it are skipped
  auto at = [&](double t) -> Result {
    if (t < next_due) return Result{};
    traj.sample_hinted(t, q, qd, qdd, hint.data());
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    if (m.base.present) shift.head<2>() = q.segment<2>(na) - q0.segment<2>(na);
    ++count;
    const bool holding = obj && t <= t_rel;
    if (scene) {
      Result r = impl_->check(q.head(na), holding, t, shift, ws, P, &S);  // poses P as well
      if (!r.ok) return r;
    } else {
      impl_->begin_poses(ws, q.head(na), shift, P);
    }
    if (box) {
      Result r = box_hit(t, holding);
      if (!r.ok) return r;
    }
    next_due = S.next();
    return Result{};
  };
  for (long k = 0; k <= steps; ++k) {
    const double t = std::min(static_cast<double>(k) * dt, T_end);
    if (!release_done && t > t_rel) {
      release_done = true;
      Result r = at(t_rel);
      if (!r.ok) {
        r.samples = count;
        r.step = dt;
        return r;
      }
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

}  // namespace throwkit::fcl_check::v1
