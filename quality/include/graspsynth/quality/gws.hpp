// Exact grasp-wrench-space computations, in two implementations:
//  - fast (default): support-function methods that never build the whole hull.
//    Force closure by Wolfe's minimum-norm-point algorithm (Wolfe 1976); epsilon by growing an
//    inner polytope until its closest facet is a facet of the GWS (Zheng & Qian, "Improving grasp
//    quality evaluation", IEEE T-RO 2013; the idea of GJK/EPA). L-infinity uses the support
//    function of the Minkowski sum (sum over contacts of max(0, max_j <u, w_ij>)), never the k^m
//    Minkowski points.
//  - qhull (reference): Qhull's facets of conv(W), or of the enumerated Minkowski sum.
// All functions take the dim x N wrench matrix (dim 3 or 6) in the GWS coordinates (torque
// already scaled). A weighted norm ||w||_A is handled by the caller passing A^(1/2) W.
#pragma once

#include "graspsynth/core/error.hpp"
#include "graspsynth/quality/wrench.hpp"

#include <Eigen/Core>

#include <optional>
#include <stdexcept>
#include <string>

namespace graspsynth::quality {

/// A numerical failure inside a GWS algorithm (Qhull error, no convergence): not bad input.
using QualityError = NumericalError;

/// Default largest wrench count given to Qhull (its time grows about as N^2.8 in 6-D: ~0.2 s at
/// 400): by the qhull method, volume_l1 and the fast path's fallbacks.
constexpr int kMaxWrenchesQhull = 400;
/// Default largest number of points the L-infinity Minkowski enumeration hulls, summed over its
/// steps (each partial sum is hulled by Qhull, ~150 facets per vertex in 6-D: ~1-2 s per 1000
/// points on general sets; README "Hostile input" has the measurements).
constexpr long kMaxHullPoints = 2000;

/// Bounds on the reference (Qhull) work a GWS computation may do. Exceeding one throws
/// InputError naming the field (max_qhull_wrenches, max_hull_points), the size and the limit.
struct ReferenceLimits {
  long max_qhull_wrenches = kMaxWrenchesQhull;
  long max_hull_points = kMaxHullPoints;
};

// ---------------------------------------------------------------------------------------------
// Fast exact path
// ---------------------------------------------------------------------------------------------

// Each fast function falls back to the Qhull reference when its incremental hull becomes
// numerically inconsistent (and taskResistanceFast when the grasp is not force-closure), within
// `limits`.

/// True iff the origin is in the interior of conv(W) (rank dim and a strictly positive margin).
bool forceClosureFast(const Eigen::Ref<const Eigen::MatrixXd>& W, const ReferenceLimits& limits = {});

/// Ferrari-Canny epsilon of conv(W) (L1 GWS): distance from the origin to the boundary, 0 when
/// not force-closure.
double epsilonL1Fast(const Eigen::Ref<const Eigen::MatrixXd>& W, const ReferenceLimits& limits = {});

/// Epsilon of the L-infinity GWS: sum over contacts of conv({0} U W_i).
double epsilonLinfFast(const WrenchSet& set, const ReferenceLimits& limits = {});

/// Largest s >= 0 with s * u in conv(W); 0 when no such s (u need not be unit).
double taskResistanceFast(const Eigen::Ref<const Eigen::MatrixXd>& W,
                          const Eigen::Ref<const Eigen::VectorXd>& u,
                          const ReferenceLimits& limits = {});

/// Throws InputError (field max_qhull_wrenches) when `wrenches` exceeds limits.max_qhull_wrenches:
/// `what` needs the Qhull reference (e.g. "volume_l1").
void requireQhullSize(long wrenches, const ReferenceLimits& limits, const std::string& what);

// ---------------------------------------------------------------------------------------------
// Qhull reference path
// ---------------------------------------------------------------------------------------------

/// The facets of conv(points) as a_i . x <= b_i with |a_i| = 1, and the hull volume.
/// flat = true when the points do not span the full dimension (then no facets, volume 0).
struct HullFacets {
  bool flat = false;
  Eigen::MatrixXd normals;   ///< dim x F, unit outward normals
  Eigen::VectorXd offsets;   ///< F, b_i (signed distance of the facet plane from the origin)
  double volume = 0.0;
};

/// Runs Qhull on the columns of points (dim x N, dim 2..8). Throws QualityError when Qhull fails
/// for a reason other than a flat input.
HullFacets qhullFacets(const Eigen::Ref<const Eigen::MatrixXd>& points);

/// The vertices of sum_i conv({0} U W_i) (the L-infinity GWS), by incremental Minkowski sums
/// pruned to hull vertices after each contact. Throws InputError (field max_hull_points) when the
/// points hulled over all steps would exceed max_points.
Eigen::MatrixXd minkowskiLinfPoints(const WrenchSet& set, long max_points);

bool forceClosureQhull(const Eigen::Ref<const Eigen::MatrixXd>& W);
double epsilonL1Qhull(const Eigen::Ref<const Eigen::MatrixXd>& W);
double epsilonLinfQhull(const WrenchSet& set, long max_points);
double taskResistanceQhull(const Eigen::Ref<const Eigen::MatrixXd>& W,
                           const Eigen::Ref<const Eigen::VectorXd>& u);
/// Volume of conv(W) (0 when flat).
double volumeL1(const Eigen::Ref<const Eigen::MatrixXd>& W);
/// Volume of the L-infinity GWS (0 when flat).
double volumeLinf(const WrenchSet& set, long max_points);

// ---------------------------------------------------------------------------------------------
// Physical metrics (newtons, newton-metres): the L-infinity GWS with each contact's normal force
// (each force group's sum of them) <= its max_normal_force and torques unscaled
// ---------------------------------------------------------------------------------------------

/// The set in physical units: torque rows divided by the set's torque_scale (N m about the
/// torque reference) and each column scaled so that its normal force is its contact's
/// max_normal_force (edges of unit normal component times max_normal_force, whatever the edge
/// normalization). torque_scale of the result is 1. Contacts of one force group (Contact::
/// force_group) become one contact of the result, holding all their columns (so the sum of
/// their normal forces is at most the group's max_normal_force), placed where the group's first
/// contact was, its mu then empty (unknown); without groups the contacts stay as they are.
WrenchSet physicalWrenches(const WrenchSet& set);

/// Largest F [N] such that every force of magnitude <= F applied at the torque reference (zero
/// torque about it) is resisted: min over unit force directions d of max{s : (s d, 0) in the
/// L-infinity GWS of `physical`}, i.e. the inradius of the GWS's slice torque = 0, the smallest
/// b_i / |a_i,force| over its facets. 0 when not force-closure. `physical` from
/// physicalWrenches. The fast path (6-D sets): the epsilon of the 3-D slice itself, by the inner
/// polytope over the slice's support, a small linear program solved by one warm-started simplex
/// tableau; planar sets, or numerical trouble: the 6-D inner polytope grown under that facet
/// distance (then the Qhull reference). `force_closure`: whether the set is force-closure when
/// the caller knows it already (evaluate's force_closure, of the primitive wrenches: force
/// closure does not change with the positive scalings of physicalWrenches), to skip that test.
double gravityResistanceFast(const WrenchSet& physical, const ReferenceLimits& limits = {},
                             std::optional<bool> force_closure = std::nullopt);
/// The same for a pure torque [N m]: smallest b_i / |a_i,torque|.
double torqueResistanceFast(const WrenchSet& physical, const ReferenceLimits& limits = {},
                            std::optional<bool> force_closure = std::nullopt);
namespace detail {
/// The inner polytope of the whole GWS alone (the 6-D fast path's fallback), for cross-checks; throws
/// NumericalError on numerical trouble instead of falling back.
double physicalGaugeInnerPolytope(const WrenchSet& physical, bool force);
}  // namespace detail
/// Reference: the facets of the enumerated Minkowski sum (Qhull). Throws std::invalid_argument
/// when the enumeration would exceed max_points.
double gravityResistanceQhull(const WrenchSet& physical, long max_points);
double torqueResistanceQhull(const WrenchSet& physical, long max_points);

/// Result of the friction search.
struct MinFriction {
  bool found = false;  ///< false: not force-closure up to kMaxFriction, or every mu is 0
  double mu = 0.0;     ///< smallest mu that keeps force closure (within kMinFrictionTol)
};
inline constexpr double kMaxFriction = 10.0;
inline constexpr double kMinFrictionTol = 1e-6;
/// Smallest friction coefficient for which the grasp is force-closure: every contact's mu and
/// torsional_friction scaled by one factor t, reported as t x (the largest contact mu); with one
/// mu for all contacts simply the smallest mu. A cone edge's wrench is affine in mu (w_n +
/// mu (w_edge - w_n) / mu_i, w_n the contact's normal-force wrench, the mean of its columns), so
/// the scaled sets come from the set itself. Force closure is monotone in t; bisection on
/// [0, kMaxFriction] until the bracket is below kMinFrictionTol x the largest mu, reporting
/// its force-closure end. qhull: the reference force-closure test instead of the fast one.
MinFriction minFriction(const WrenchSet& set, bool qhull);

// ---------------------------------------------------------------------------------------------
// Approximations and spectral measures
// ---------------------------------------------------------------------------------------------

/// Sampled-direction epsilon: min over `samples` seeded uniform unit directions u of the support
/// h(u) = max_j <u, w_j>; an upper bound of epsilon_l1 that converges to it (its error falls
/// only as samples^(-1/(dim-1))). 0 when that min is <= 0. It can stay positive for a grasp that
/// is not force-closure; evaluate() reports 0 then, as for every epsilon.
double epsilonSampled(const Eigen::Ref<const Eigen::MatrixXd>& W, int samples, unsigned long seed);

}  // namespace graspsynth::quality
