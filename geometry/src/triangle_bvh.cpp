#include "triangle_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspsynth::geometry::internal {

namespace {
constexpr int kLeafSize = 4;
}

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  const int nt = static_cast<int>(mesh.triangles.cols());
  normals_.resize(3, nt);
  std::vector<Eigen::Vector3d> centroids(static_cast<std::size_t>(nt));
  order_.resize(static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
    const Eigen::Vector3d b = mesh.vertices.col(mesh.triangles(1, t));
    const Eigen::Vector3d c = mesh.vertices.col(mesh.triangles(2, t));
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double len = n.norm();
    normals_.col(t) = len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero();
    centroids[static_cast<std::size_t>(t)] = (a + b + c) / 3.0;
    order_[static_cast<std::size_t>(t)] = t;
  }
  tris_.resize(static_cast<std::size_t>(nt));
  if (nt == 0) return;
  // Boxes need the vertices: keep them in the Tri records first (slot == triangle for now).
  for (int t = 0; t < nt; ++t) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
    tris_[static_cast<std::size_t>(t)] = Tri{a, mesh.vertices.col(mesh.triangles(1, t)) - a,
                                             mesh.vertices.col(mesh.triangles(2, t)) - a};
  }
  nodes_.reserve(static_cast<std::size_t>(2 * nt / kLeafSize + 2));
  build(0, nt, centroids);
  std::vector<Tri> sorted(tris_.size());
  for (std::size_t s = 0; s < order_.size(); ++s) sorted[s] = tris_[static_cast<std::size_t>(order_[s])];
  tris_ = std::move(sorted);
}

// Median split on the longest axis of the centroid bounds (depth stays ~log2(n / leaf)).
int TriangleBvh::build(int begin, int end, std::vector<Eigen::Vector3d>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, 0});
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo, clo = lo, chi = -lo;
  for (int s = begin; s < end; ++s) {
    const Tri& tri = tris_[static_cast<std::size_t>(order_[static_cast<std::size_t>(s)])];
    for (const Eigen::Vector3d& p : {tri.v0, Eigen::Vector3d(tri.v0 + tri.e1),
                                     Eigen::Vector3d(tri.v0 + tri.e2)}) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d& c = centroids[static_cast<std::size_t>(order_[static_cast<std::size_t>(s)])];
    clo = clo.cwiseMin(c);
    chi = chi.cwiseMax(c);
  }
  nodes_[static_cast<std::size_t>(index)].lo = lo;
  nodes_[static_cast<std::size_t>(index)].hi = hi;
  if (end - begin <= kLeafSize) {
    nodes_[static_cast<std::size_t>(index)].left_or_start = begin;
    nodes_[static_cast<std::size_t>(index)].count = end - begin;
    return index;
  }
  int axis;
  (chi - clo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) {
                     return centroids[static_cast<std::size_t>(a)][axis] <
                            centroids[static_cast<std::size_t>(b)][axis];
                   });
  build(begin, mid, centroids);
  const int right = build(mid, end, centroids);
  nodes_[static_cast<std::size_t>(index)].left_or_start = right;
  nodes_[static_cast<std::size_t>(index)].count = 0;
  return index;
}

bool TriangleBvh::rayBox(const Node& node, const Eigen::Vector3d& origin,
                         const Eigen::Vector3d& inv_dir, const Eigen::Vector3d& grow,
                         double t_max, double& t_enter) const {
  double t0 = 0.0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    const double lo = node.lo[k] - grow[k], hi = node.hi[k] + grow[k];
    double a = (lo - origin[k]) * inv_dir[k];
    double b = (hi - origin[k]) * inv_dir[k];
    if (std::isnan(a) || std::isnan(b)) {  // direction 0 and origin on the slab plane
      if (origin[k] < lo || origin[k] > hi) return false;
      continue;
    }
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b * (1.0 + 4.0 * std::numeric_limits<double>::epsilon()));
    if (t0 > t1) return false;
  }
  t_enter = t0;
  return true;
}

// Moeller-Trumbore ("Fast, minimum storage ray/triangle intersection", 1997), closed triangle.
bool TriangleBvh::rayTriangle(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                              const Eigen::Vector3d& e2, const Eigen::Vector3d& origin,
                              const Eigen::Vector3d& direction, double t_max, double& t) {
  const Eigen::Vector3d p = direction.cross(e2);
  const double det = e1.dot(p);
  if (det == 0.0) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = origin - v0;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = direction.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  t = e2.dot(q) * inv;
  return t >= 0.0 && t <= t_max;
}

std::optional<TriangleBvh::Hit> TriangleBvh::first(const Eigen::Vector3d& origin,
                                                   const Eigen::Vector3d& direction,
                                                   double t_max) const {
  const auto hit = firstSwept(
      origin, direction, Eigen::Vector3d::Zero(), t_max,
      [&](int, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
          double best_t, double& t) { return rayTriangle(v0, e1, e2, origin, direction, best_t, t); });
  if (!hit) return std::nullopt;
  return Hit{hit->first, hit->second, direction.dot(normals_.col(hit->second))};
}

}  // namespace graspsynth::geometry::internal
