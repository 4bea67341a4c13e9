#include "box_sweep.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace graspsynth::geometry::internal {

bool sweepBoxTriangle(const Eigen::Vector3d& h, const Eigen::Vector3d& u,
                      const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                      const Eigen::Vector3d& e2, double s_max, double& s, bool faces_only) {
  const Eigen::Vector3d v1 = v0 + e1, v2 = v0 + e2;
  double enter = 0.0, leave = s_max;
  // Projections overlap at s iff lo <= s (L . u) <= hi.
  auto overlapOn = [&](const Eigen::Vector3d& L) {
    const double a = L.dot(v0), b = L.dot(v1), c = L.dot(v2);
    const double r = std::abs(L.x()) * h.x() + std::abs(L.y()) * h.y() + std::abs(L.z()) * h.z();
    const double lo = std::min({a, b, c}) - r, hi = std::max({a, b, c}) + r;
    const double v = L.dot(u);
    if (v == 0.0) return lo <= 0.0 && hi >= 0.0;
    double s0 = lo / v, s1 = hi / v;
    if (v < 0.0) std::swap(s0, s1);
    enter = std::max(enter, s0);
    leave = std::min(leave, s1);
    return enter <= leave;
  };
  for (int k = 0; k < 3; ++k)
    if (!overlapOn(Eigen::Vector3d::Unit(k))) return false;
  if (!overlapOn(e1.cross(e2))) return false;
  if (faces_only) {
    s = enter;
    return true;
  }
  const Eigen::Vector3d edges[3] = {e1, Eigen::Vector3d(e2 - e1), e2};
  for (const Eigen::Vector3d& f : edges) {
    const double f2 = f.squaredNorm();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d L = Eigen::Vector3d::Unit(k).cross(f);
      // An edge parallel to a box axis gives no axis of its own (the face axes cover it).
      if (L.squaredNorm() <= 1e-18 * f2) continue;
      if (!overlapOn(L)) return false;
    }
  }
  s = enter;
  return true;
}

bool polytopeTrianglePatch(const Eigen::Ref<const Eigen::Matrix3Xd>& normals,
                           const Eigen::Ref<const Eigen::VectorXd>& offsets,
                           const Eigen::Vector3d& centre, const Eigen::Vector3d& v0,
                           const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double margin,
                           Eigen::Vector3d& point) {
  // Sutherland-Hodgman: a triangle clipped by P planes has at most 3 + P vertices (on the
  // stack for a box's 6 planes and small hulls).
  const Eigen::Index planes = normals.cols();
  const std::size_t capacity = static_cast<std::size_t>(3 + planes);
  constexpr std::size_t kOnStack = 64;
  Eigen::Vector3d stack_a[kOnStack], stack_b[kOnStack];
  thread_local std::vector<Eigen::Vector3d> heap_a, heap_b;
  Eigen::Vector3d* poly = stack_a;
  Eigen::Vector3d* next = stack_b;
  if (capacity > kOnStack) {
    heap_a.resize(capacity);
    heap_b.resize(capacity);
    poly = heap_a.data();
    next = heap_b.data();
  }
  std::size_t n = 3;
  poly[0] = v0 - centre;
  poly[1] = v0 + e1 - centre;
  poly[2] = v0 + e2 - centre;
  const Eigen::Vector3d corner[3] = {poly[0], poly[1], poly[2]};
  // A plane the whole triangle is well inside of (by more than the rounding of the clipped
  // points, which stay in the triangle) would keep every vertex: skipped, same result.
  const double keep = 1e-9 * (corner[0].cwiseAbs().maxCoeff() + corner[1].cwiseAbs().maxCoeff() +
                              corner[2].cwiseAbs().maxCoeff() + margin);
  for (Eigen::Index k = 0; k < planes && n > 0; ++k) {
    const Eigen::Vector3d normal = normals.col(k);
    const double limit = offsets[k] + margin;
    if (std::max({normal.dot(corner[0]), normal.dot(corner[1]), normal.dot(corner[2])}) - limit < -keep) continue;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = poly[i];
      const Eigen::Vector3d& b = poly[(i + 1) % n];
      const double da = normal.dot(a) - limit, db = normal.dot(b) - limit;
      if (da <= 0) next[m++] = a;
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) next[m++] = a + (da / (da - db)) * (b - a);
    }
    std::swap(poly, next);
    n = m;
  }
  if (n == 0) return false;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), mean = Eigen::Vector3d::Zero();
  double area = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += poly[i];
  mean /= static_cast<double>(n);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double a = (poly[i] - poly[0]).cross(poly[i + 1] - poly[0]).norm();
    sum += a * (poly[0] + poly[i] + poly[i + 1]) / 3.0;
    area += a;
  }
  const double scale = (poly[0] - mean).norm() + margin;
  point = centre + (area > 1e-12 * scale * scale ? Eigen::Vector3d(sum / area) : mean);
  return true;
}

bool boxTrianglePatch(const Eigen::Vector3d& h, const Eigen::Vector3d& centre,
                      const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                      const Eigen::Vector3d& e2, double margin, Eigen::Vector3d& point) {
  Eigen::Matrix<double, 3, 6> normals;
  Eigen::Matrix<double, 6, 1> offsets;
  for (int k = 0; k < 3; ++k) {
    normals.col(2 * k) = Eigen::Vector3d::Unit(k);
    normals.col(2 * k + 1) = -Eigen::Vector3d::Unit(k);
    offsets[2 * k] = offsets[2 * k + 1] = h[k];
  }
  return polytopeTrianglePatch(normals, offsets, centre, v0, e1, e2, margin, point);
}

}  // namespace graspsynth::geometry::internal
