// Mass properties of triangle meshes at unit density (kg/m^3 = 1), in the object frame.
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace graspsynth::geometry {

/// Volume, centre of mass and inertia of a solid, unit density.
struct MassProperties {
  double volume = 0.0;                                     ///< m^3 (= mass at unit density)
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();  ///< p_object_com, m
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();       ///< about the COM, object axes, m^5
  double max_radius = 0.0;      ///< largest distance from the COM to a mesh vertex, m
  double surface_area = 0.0;    ///< of the mesh itself (not of the fallback), m^2
  /// "mesh" (divergence theorem on the mesh) or "convex_hull" (fallback, see below).
  std::string from = "mesh";
  std::vector<std::string> warnings;  ///< why the fallback was used, etc.
};

/// Exact integrals over the solid bounded by a closed, outward-oriented mesh, by the divergence
/// theorem over signed tetrahedra (origin, v0, v1, v2) (Mirtich 1996; Eberly, "Polyhedral mass
/// properties"). No checks: an open mesh gives meaningless numbers.
MassProperties integrateClosedMesh(const TriangleMesh& mesh);

/// Closed parts count as overlapping when more than this fraction of their union lies inside two
/// or more parts (estimated on a 24^3 lattice over the bounding box).
inline constexpr double kOverlapTolerance = 0.01;

/// Mass properties of the object a mesh describes:
///  - "mesh": the mesh is closed with one part, or several closed parts whose convex hulls do not
///    overlap (disjoint solids, e.g. a mug body and a separate handle), then integrateClosedMesh;
///  - "convex_hull": otherwise (open surface, inconsistent orientation, non-manifold edges, or
///    closed parts that overlap, as V-HACD decompositions do), the solid convex hull of all
///    vertices (Qhull). This over-estimates the volume of non-convex objects; a warning says so.
/// Throws std::invalid_argument when the mesh has no triangles or the hull is flat.
MassProperties computeMassProperties(const TriangleMesh& mesh);

/// Total triangle area in m^2.
double surfaceArea(const TriangleMesh& mesh);

/// The convex hull of the vertices as a closed outward-oriented mesh (Qhull).
/// Throws std::invalid_argument when fewer than 4 non-coplanar points.
TriangleMesh convexHull(const Eigen::Ref<const Eigen::Matrix3Xd>& points);

}  // namespace graspsynth::geometry
