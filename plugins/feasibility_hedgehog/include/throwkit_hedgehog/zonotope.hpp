#pragma once
// Exact maximum tool speed along a direction, from the zonotope of reachable velocities.
//
// The set of tool velocities {G t : |t_k| <= lim_k} (G = position Jacobian J_v, t = qd, lim = qd_max)
// is a zonotope Z. Every vector n != 0 gives a valid half-space n.x <= h(n) = sum_k lim_k |n.G_k|
// containing Z, and the facets of a full-dimensional 3-D zonotope have normals G_i x G_j. Hence the
// LP  max s  s.t. G t = s u, |t| <= lim  has the closed form
//     s*(u) = min over pairs (i, j) with n = G_i x G_j, n.u != 0 of  h(n) / |n.u|
// (DESIGN.md "Key fact"). Rank-deficient G (all generators in a plane or on a line) is handled by
// the same formula one dimension down; a direction leaving the span has s* = 0.
//
// realise() returns a joint velocity that attains a velocity inside Z, feasible by construction:
// the point s*(u) u lies on a facet, where every generator not in the facet plane sits at its
// limit with the sign of n.G_k and the in-plane generators solve a smaller (2-D or 1-D) problem.
//
// Thread-safety: the free functions are pure; a FacetSet is used by one thread at a time.
#include <Eigen/Core>

#include "throwkit/dof.hpp"

namespace throwkit::hedgehog {

/// Largest generator count supported by the allocation-free routines: one generator per arm
/// joint, so throwkit's DoF bound.
inline constexpr int kMaxGenerators = kMaxDofs;

/// Exact s*(u). G is 3 x m (m <= kMaxGenerators), lim has m non-negative entries, u is a unit
/// vector (not checked for speed; callers normalise). Returns 0 if u leaves the span of G.
/// Allocation-free.
double max_speed(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& G,
                 const Eigen::Ref<const Eigen::VectorXd>& lim, const Eigen::Vector3d& u);

/// A joint velocity t with G t = v and |t_k| <= lim_k. Returns false (t untouched) if v lies
/// outside the zonotope by more than a relative 1e-12. The result reproduces v to rounding (a
/// final least-squares correction is applied) and is within limits to a relative 1e-12.
/// Allocation-free.
bool realise(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& G,
             const Eigen::Ref<const Eigen::VectorXd>& lim, const Eigen::Vector3d& v,
             Eigen::Ref<Eigen::VectorXd> t);

/// Fast path for the hedgehog builder: the facet normals of one configuration, each scaled by
/// 1 / h(n), so that s*(u) = 1 / max_f |m_f . u|. Valid for full-rank G only (the builder drops
/// near-singular configurations first). Generators shorter than 1e-12 x the longest are ignored
/// (e.g. the last Panda joint, whose axis passes through the tool point).
struct FacetSet {
  static constexpr int kMaxFacets = kMaxGenerators * (kMaxGenerators - 1) / 2;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor, kMaxFacets, 3> m;
  /// Fills m from G (3 x dof) and the limits. Allocation-free.
  void build(const Eigen::Ref<const Eigen::Matrix<double, 3, Eigen::Dynamic>>& G,
             const Eigen::Ref<const Eigen::VectorXd>& lim);
  double speed(const Eigen::Vector3d& u) const;
};

}  // namespace throwkit::hedgehog
