// Mass properties (divergence theorem), the convex-hull fallback (Qhull) and the overlap test
// that decides between them.
#include "graspsynth/geometry/mass_properties.hpp"

#include "mesh_internal.hpp"
#include "triangle_bvh.hpp"

#include <libqhullcpp/Qhull.h>
#include <libqhullcpp/QhullError.h>
#include <libqhullcpp/QhullFacetList.h>
#include <libqhullcpp/QhullVertexSet.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace graspsynth::geometry {

MassProperties integrateClosedMesh(const TriangleMesh& mesh) {
  MassProperties mp;
  if (mesh.triangles.cols() == 0) return mp;
  // Integrate about a reference point inside the bounds to limit cancellation far from 0.
  const Eigen::Vector3d ref =
      0.5 * (mesh.vertices.rowwise().minCoeff() + mesh.vertices.rowwise().maxCoeff());
  double v6 = 0.0;  // 6 * volume
  Eigen::Vector3d first = Eigen::Vector3d::Zero();   // 24 * integral of x
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();  // 120 * integral of x x^T
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t)) - ref;
    const Eigen::Vector3d b = mesh.vertices.col(mesh.triangles(1, t)) - ref;
    const Eigen::Vector3d c = mesh.vertices.col(mesh.triangles(2, t)) - ref;
    const double det = a.dot(b.cross(c));  // 6 * signed volume of tetra (ref, a, b, c)
    const Eigen::Vector3d s = a + b + c;
    v6 += det;
    first += det * s;
    // Tetrahedron (0, a, b, c): integral of x x^T = det / 120 * (a a' + b b' + c c' + s s').
    second += det * (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
  }
  mp.volume = v6 / 6.0;
  mp.surface_area = surfaceArea(mesh);
  if (!(std::abs(mp.volume) > 0.0)) return mp;
  const Eigen::Vector3d com_local = first / 24.0 / mp.volume;
  const Eigen::Matrix3d cov = second / 120.0 - mp.volume * com_local * com_local.transpose();
  mp.inertia = cov.trace() * Eigen::Matrix3d::Identity() - cov;
  mp.inertia = 0.5 * (mp.inertia + mp.inertia.transpose()).eval();
  mp.center_of_mass = com_local + ref;
  mp.max_radius = (mesh.vertices.colwise() - mp.center_of_mass).colwise().norm().maxCoeff();
  return mp;
}

double surfaceArea(const TriangleMesh& mesh) {
  double area = 0.0;
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
    area += 0.5 * (mesh.vertices.col(mesh.triangles(1, t)) - a)
                      .cross(mesh.vertices.col(mesh.triangles(2, t)) - a)
                      .norm();
  }
  return area;
}

TriangleMesh convexHull(const Eigen::Ref<const Eigen::Matrix3Xd>& points) {
  if (points.cols() < 4)
    throw std::invalid_argument("convex hull: need at least 4 points, got " +
                                std::to_string(points.cols()));
  // Centre the points: Qhull's tolerances are relative, but a far offset costs digits.
  const Eigen::Vector3d centre = points.rowwise().mean();
  const Eigen::Matrix3Xd local = points.colwise() - centre;
  std::ostringstream messages;
  orgQhull::Qhull qhull;
  qhull.setOutputStream(&messages);
  qhull.setErrorStream(&messages);
  try {
    qhull.runQhull("", 3, static_cast<int>(local.cols()), local.data(), "Qt");
  } catch (const orgQhull::QhullError& e) {
    throw std::invalid_argument("convex hull: the points are flat or degenerate (Qhull error " +
                                std::to_string(e.errorCode()) + ")");
  }
  TriangleMesh hull;
  std::vector<Eigen::Vector3i> tris;
  for (const orgQhull::QhullFacet& facet : qhull.facetList()) {
    if (!facet.isGood()) continue;
    const orgQhull::QhullVertexSet vs = facet.vertices();
    if (vs.size() != 3) continue;
    Eigen::Vector3i tri(vs[0].point().id(), vs[1].point().id(), vs[2].point().id());
    const Eigen::Vector3d a = local.col(tri[0]), b = local.col(tri[1]), c = local.col(tri[2]);
    const double* h = facet.hyperplane().coordinates();
    const Eigen::Vector3d outward(h[0], h[1], h[2]);
    if ((b - a).cross(c - a).dot(outward) < 0) std::swap(tri[1], tri[2]);
    tris.push_back(tri);
  }
  hull.vertices = points;
  hull.triangles.resize(3, static_cast<Eigen::Index>(tris.size()));
  for (std::size_t i = 0; i < tris.size(); ++i)
    hull.triangles.col(static_cast<Eigen::Index>(i)) = tris[i];
  cleanMesh(hull, 0.0);  // keep only hull vertices
  if (hull.triangles.cols() < 4) throw std::invalid_argument("convex hull: the points are flat");
  return hull;
}

namespace {

// Fraction of the union of the closed parts covered by two or more parts, estimated on a
// regular lattice of n^3 points over the bounding box with per-part ray parity.
double overlapFraction(const TriangleMesh& mesh, const MeshTopology& topo, int n) {
  const internal::TriangleBvh bvh(mesh);
  const auto [lo, hi] = boundingBox(mesh);
  // An irrational-looking direction avoids hitting edges and vertices of axis-aligned meshes.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5377, 0.7131, 0.4497).normalized();
  std::vector<int> parity(static_cast<std::size_t>(topo.parts));
  long any = 0, multiple = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d f((i + 0.5) / n, (j + 0.5) / n, (k + 0.5) / n);
        const Eigen::Vector3d p = lo + f.cwiseProduct(hi - lo);
        std::fill(parity.begin(), parity.end(), 0);
        bvh.all(p, dir, std::numeric_limits<double>::infinity(),
                [&](const internal::TriangleBvh::Hit& h) {
                  parity[static_cast<std::size_t>(
                      topo.part_of_triangle[static_cast<std::size_t>(h.triangle)])] ^= 1;
                });
        int inside = 0;
        for (int v : parity) inside += v;
        if (inside > 0) ++any;
        if (inside > 1) ++multiple;
      }
  return any == 0 ? 0.0 : static_cast<double>(multiple) / static_cast<double>(any);
}

}  // namespace

MassProperties computeMassProperties(const TriangleMesh& mesh) {
  if (mesh.triangles.cols() == 0)
    throw std::invalid_argument("mass properties: mesh has no triangles");
  const MeshTopology topo = analyzeTopology(mesh);
  std::string reason;
  if (!topo.closed) {
    reason = "surface is open (" + std::to_string(topo.boundary_edges) + " boundary edges, " +
             std::to_string(topo.non_manifold_edges) + " non-manifold edges)";
  } else if (topo.inconsistent_edges > 0) {
    reason = "orientation is inconsistent on " + std::to_string(topo.inconsistent_edges) +
             " edges";
  } else if (topo.parts > 1) {
    const double overlap = overlapFraction(mesh, topo, 24);
    if (overlap > kOverlapTolerance) {
      std::ostringstream s;
      s.precision(2);
      s << topo.parts << " closed parts overlap (about " << 100.0 * overlap
        << "% of their union is inside two or more parts)";
      reason = s.str();
    }
  }
  MassProperties mp;
  if (reason.empty()) {
    mp = integrateClosedMesh(mesh);
    if (!(mp.volume > 0.0)) reason = "signed volume of the surface is not positive";
  }
  if (!reason.empty()) {
    mp = integrateClosedMesh(convexHull(mesh.vertices));
    mp.from = "convex_hull";
    mp.warnings.push_back("mass properties from the convex hull of the vertices: " + reason);
  }
  mp.surface_area = surfaceArea(mesh);
  mp.max_radius = (mesh.vertices.colwise() - mp.center_of_mass).colwise().norm().maxCoeff();
  return mp;
}

}  // namespace graspsynth::geometry
