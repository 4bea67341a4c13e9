// Exact translational sweep of a box against one triangle (separating axes), and the contact
// patch of a box touching a triangle. Internal to the geometry library (ObjectProximity::sweep).
//
// Everything is in the box frame: the box is centred at the origin with half extents h, and
// the triangle's vertices are v0, v0 + e1, v0 + e2.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace graspsynth::geometry::internal {

/// Smallest s in [0, s_max] at which the box translated by s * u intersects the (closed)
/// triangle; false when it does not within s_max. s = 0 when they intersect at the start.
///
/// Two convex polytopes are disjoint iff some axis of the 13 candidates (3 box face normals,
/// the triangle normal, the 9 cross products of box axes and triangle edges) separates their
/// projections. On each axis L the projections overlap for s in an interval (the box's moves by
/// s * L.u); the boxes touch exactly on the intersection of the 13 intervals, so its lower end is
/// the time of first contact. With `faces_only`, the 4 face axes alone: a lower bound of that
/// time (and false only when one of them separates), for a filter in front of an exact test.
bool sweepBoxTriangle(const Eigen::Vector3d& h, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                      const Eigen::Vector3d& e2, double s_max, double& s, bool faces_only = false);

/// Area centroid of the part of the triangle within `margin` (measured along each plane's
/// normal) of the polytope {x : normals.col(k) . (x - centre) <= offsets[k]} (unit normals):
/// the centre of the touching patch when the two touch. False when that part is empty.
bool polytopeTrianglePatch(const Eigen::Ref<const Eigen::Matrix3Xd>& normals,
                           const Eigen::Ref<const Eigen::VectorXd>& offsets,
                           const Eigen::Vector3d& centre, const Eigen::Vector3d& v0,
                           const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double margin,
                           Eigen::Vector3d& point);

/// Area centroid of the part of the triangle within `margin` of the box centred at `centre`
/// (Sutherland-Hodgman clip against the six grown face planes): the centre of the touching patch
/// when the two touch. False when that part is empty.
bool boxTrianglePatch(const Eigen::Vector3d& h, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                      const Eigen::Vector3d& e2, double margin, Eigen::Vector3d& point);

}  // namespace graspsynth::geometry::internal
