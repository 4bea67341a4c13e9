// Closed, outward-oriented meshes of simple solids (metres), for tests, hands and the bundled
// meshes in meshes/ (see apps/make_meshes.cpp).
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <Eigen/Core>

#include <utility>
#include <vector>

namespace graspsynth::geometry {

/// Box centred at the origin with edge lengths size (x, y, z); 12 triangles.
TriangleMesh makeBox(const Eigen::Vector3d& size);

/// Cylinder along z, centred at the origin, total height `height`, a regular `segments`-gon
/// cross-section with vertices on the circle of `radius`.
TriangleMesh makeCylinder(double radius, double height, int segments = 48);

/// Sphere centred at the origin: an icosahedron subdivided `subdivisions` times, vertices on the
/// sphere (20 * 4^subdivisions triangles).
TriangleMesh makeSphere(double radius, int subdivisions = 3);

/// Solid of revolution about z of a profile (r_i, z_i) that starts and ends on the axis (r = 0)
/// and runs counter-clockwise in the (r, z) half-plane (bottom first for a simple solid).
TriangleMesh makeRevolved(const std::vector<std::pair<double, double>>& profile_rz,
                          int segments = 48);

/// A mug: open-top cup (outer radius 3.5 cm, height 9 cm, wall 4 mm, bottom 6 mm, base on
/// z = 0, axis z) plus a handle (a tube swept along a C-shaped path in the +x half of the xz
/// plane) that stops 1 mm short of the wall, so the two closed parts are disjoint.
TriangleMesh makeMug();

/// A bottle: radius 3 cm body to 14 cm, shoulder to a 1.3 cm neck at 17.5 cm, capped at 20 cm;
/// base on z = 0, axis z.
TriangleMesh makeBottle();

/// Concatenates meshes (indices shifted), no merging.
TriangleMesh concatenate(const std::vector<TriangleMesh>& meshes);

}  // namespace graspsynth::geometry
