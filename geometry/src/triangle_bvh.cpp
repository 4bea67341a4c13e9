#include "triangle_bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace graspsynth::geometry::internal {

namespace {
constexpr int kLeafSize = 4;

// Nodes the median split makes for n triangles (the exact reserve: no reallocation).
std::size_t nodeCount(int n) { return n <= kLeafSize ? 1 : 1 + nodeCount(n / 2) + nodeCount(n - n / 2); }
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
  if (nt == 0) return;
  nodes_.reserve(nodeCount(nt));
  build(0, nt, mesh, centroids);
  centroids = {};
  // Triangle records in leaf slot order (filled after the build: one copy, no reordering pass).
  tris_.resize(static_cast<std::size_t>(nt));
  slot_.resize(static_cast<std::size_t>(nt));
  for (std::size_t s = 0; s < order_.size(); ++s) {
    const int t = order_[s];
    slot_[static_cast<std::size_t>(t)] = static_cast<int>(s);
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
    const Eigen::Vector3d e1 = mesh.vertices.col(mesh.triangles(1, t)) - a;
    const Eigen::Vector3d e2 = mesh.vertices.col(mesh.triangles(2, t)) - a;
    const double e11 = e1.squaredNorm(), e12 = e1.dot(e2), e22 = e2.squaredNorm();
    const double det = e11 * e22 - e12 * e12;
    // Nearly degenerate (an angle below ~1e-3 rad): segmentTriangle2's barycentric test would
    // lose its precision; such triangles take the general closest-point routine instead.
    const bool flat = !(normals_.col(t).squaredNorm() > 0) || !(det > 1e-6 * e11 * e22);
    tris_[s] = Tri{a, e1, e2, flat ? Eigen::Vector3d::Zero() : Eigen::Vector3d(normals_.col(t)),
                   e11, e12, e22, flat ? 0.0 : 1.0 / det, Eigen::Vector3d::Zero(), 0.0};
    Tri& tri = tris_[s];
    tri.centre = a + (e1 + e2) / 3.0;
    tri.radius = std::sqrt(std::max({(a - tri.centre).squaredNorm(), (a + e1 - tri.centre).squaredNorm(),
                                     (a + e2 - tri.centre).squaredNorm()}));
  }
}

// Median split on the longest axis of the centroid bounds (depth stays ~log2(n / leaf)).
int TriangleBvh::build(int begin, int end, const TriangleMesh& mesh,
                       std::vector<Eigen::Vector3d>& centroids) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 0, 0, 0.0});
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo, clo = lo, chi = -lo;
  for (int s = begin; s < end; ++s) {
    const int t = order_[static_cast<std::size_t>(s)];
    for (int k = 0; k < 3; ++k) {
      const auto p = mesh.vertices.col(mesh.triangles(k, t));
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const Eigen::Vector3d& c = centroids[static_cast<std::size_t>(order_[static_cast<std::size_t>(s)])];
    clo = clo.cwiseMin(c);
    chi = chi.cwiseMax(c);
  }
  nodes_[static_cast<std::size_t>(index)].lo = lo;
  nodes_[static_cast<std::size_t>(index)].hi = hi;
  nodes_[static_cast<std::size_t>(index)].half_diagonal = 0.5 * (hi - lo).norm();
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
  build(begin, mid, mesh, centroids);
  const int right = build(mid, end, mesh, centroids);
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

bool TriangleBvh::crosses(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                          double t_max) const {
  return crossings(origin, direction, t_max, [](int, double) { return true; });
}

// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double closestOnSegmentTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                                const Eigen::Vector3d& e2, double& s, Eigen::Vector3d& on_segment,
                                Eigen::Vector3d& on_triangle) {
  double t;
  if (TriangleBvh::rayTriangle(v0, e1, e2, p0, p1 - p0, 1.0, t)) {
    s = t;
    on_segment = on_triangle = p0 + t * (p1 - p0);
    return 0.0;
  }
  const Eigen::Vector3d a = v0, b = v0 + e1, c = v0 + e2;
  on_segment = p0;
  on_triangle = closestOnTriangle(p0, a, b, c);
  s = 0;
  double best = (on_triangle - p0).squaredNorm();
  const Eigen::Vector3d q1 = closestOnTriangle(p1, a, b, c);
  if (const double d = (q1 - p1).squaredNorm(); d < best) {
    best = d;
    s = 1;
    on_segment = p1;
    on_triangle = q1;
  }
  for (const auto& [from, to] : {std::pair{a, b}, std::pair{b, c}, std::pair{c, a}}) {
    double si, ti;
    if (const double d = closestOnSegments(p0, p1, from, to, si, ti); d < best) {
      best = d;
      s = si;
      on_segment = p0 + si * (p1 - p0);
      on_triangle = from + ti * (to - from);
    }
  }
  return best;
}

namespace {
// Parameters s, t in [0, 1] of the closest points p1 + s d1 and p2 + t d2 of two segments
// (Ericson, Real-Time Collision Detection, 5.1.9), from a = d1.d1, e = d2.d2, b = d1.d2,
// c = d1.r, f = d2.r with r = p1 - p2.
void closestParameters(double a, double b, double c, double e, double f, double& s, double& t) {
  s = 0;
  t = 0;
  constexpr double kEps = 1e-300;
  if (a <= kEps && e <= kEps) return;
  if (a <= kEps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else if (e <= kEps) {
    s = std::clamp(-c / a, 0.0, 1.0);
  } else {
    const double denom = a * e - b * b;
    s = denom > 0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
    t = (b * s + f) / e;
    if (t < 0) {
      t = 0;
      s = std::clamp(-c / a, 0.0, 1.0);
    } else if (t > 1) {
      t = 1;
      s = std::clamp((b - c) / a, 0.0, 1.0);
    }
  }
}
}  // namespace

double closestOnSegments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                         const Eigen::Vector3d& p2, const Eigen::Vector3d& q2, double& s, double& t) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  closestParameters(d1.squaredNorm(), d1.dot(d2), d1.dot(r), d2.squaredNorm(), d2.dot(r), s, t);
  return (r + s * d1 - t * d2).squaredNorm();
}

// Closest points of the segment and the triangle: where the segment crosses the triangle, 0;
// else either an endpoint above the triangle's inside (its distance to the plane) or a point of
// one of the triangle's edges (a segment-segment distance, Ericson 5.1.9, here with the edge
// data precomputed and the distance only). The plane distance of the nearer endpoint bounds all
// of them from below when the segment stays on one side: past bound2 nothing else is computed.
double TriangleBvh::segmentTriangle2(const Eigen::Vector3d& p0, const Eigen::Vector3d& d,
                                     double dd, const Tri& tri, double bound2, double& s_out) {
  if (tri.inv_det == 0.0) {  // (nearly) degenerate
    Eigen::Vector3d on_segment, on_triangle;
    double s;
    const double d2 = closestOnSegmentTriangle(p0, p0 + d, tri.v0, tri.e1, tri.e2, s, on_segment, on_triangle);
    if (d2 < bound2) s_out = s;
    return d2;
  }
  const Eigen::Vector3d w0 = p0 - tri.v0;
  const double a0 = tri.n.dot(w0), a1 = a0 + tri.n.dot(d);
  auto inside = [&](const Eigen::Vector3d& w) {  // w's projection in the closed triangle
    const double we1 = w.dot(tri.e1), we2 = w.dot(tri.e2);
    const double u = (tri.e22 * we1 - tri.e12 * we2) * tri.inv_det;
    const double v = (tri.e11 * we2 - tri.e12 * we1) * tri.inv_det;
    return u >= 0.0 && v >= 0.0 && u + v <= 1.0;
  };
  if (a0 * a1 > 0.0) {
    const double m = std::min(std::abs(a0), std::abs(a1));
    if (m * m >= bound2) return m * m;
  } else if (a0 != a1) {
    const double t = a0 / (a0 - a1);
    if (inside(w0 + t * d)) {
      s_out = t;
      return 0.0;
    }
  }
  double best = bound2;
  if (a0 * a0 < best && inside(w0)) best = a0 * a0, s_out = 0.0;
  if (a1 * a1 < best && inside(w0 + d)) best = a1 * a1, s_out = 1.0;
  // Edges q + t e, t in [0, 1]: (v0, e1), (v0, e2), (v0 + e1, e2 - e1).
  auto edge = [&](const Eigen::Vector3d& r, const Eigen::Vector3d& e, double ee) {  // r = p0 - q
    double s, t;
    closestParameters(dd, d.dot(e), d.dot(r), ee, e.dot(r), s, t);
    const double d2 = (r + s * d - t * e).squaredNorm();
    if (d2 < best) best = d2, s_out = s;
  };
  edge(w0, tri.e1, tri.e11);
  edge(w0, tri.e2, tri.e22);
  const Eigen::Vector3d e3 = tri.e2 - tri.e1;
  edge(w0 - tri.e1, e3, tri.e11 + tri.e22 - 2.0 * tri.e12);
  return best;
}

double TriangleBvh::segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                    double cap, double* s_nearest, int* triangle) const {
  const Eigen::Vector3d lo = p0.cwiseMin(p1), hi = p0.cwiseMax(p1);
  const Eigen::Vector3d d = p1 - p0;
  const double dd = d.squaredNorm();
  const double inv_dd = dd > 0 ? 1.0 / dd : 0.0;
  auto offsetTo = [&](const Eigen::Vector3d& c) {  // c less the nearest point of the segment
    const double u = std::clamp((c - p0).dot(d) * inv_dd, 0.0, 1.0);
    return Eigen::Vector3d(c - p0 - u * d);
  };
  double best2 = cap * cap;
  double best = cap;  // sqrt(best2)
  const double inf = std::numeric_limits<double>::infinity();
  auto test = [&](int s) {
    double s_at = 0.0;
    const double d2 = segmentTriangle2(p0, d, dd, tris_[static_cast<std::size_t>(s)], best2, s_at);
    if (d2 < best2) {
      best2 = d2;
      best = std::sqrt(d2);
      if (s_nearest) *s_nearest = s_at;
      if (triangle) *triangle = order_[static_cast<std::size_t>(s)];
    }
  };
  if (triangle && *triangle >= 0 && *triangle < triangleCount()) test(slotOf(*triangle));
  // Lower bounds of a node or a triangle about a point c (box centre, centroid) at the offset
  // w = c - q from its nearest point q of the segment: |w| less the radius about c (half
  // diagonal, vertex radius; squared, no square root, when it prunes), else the separating axis
  // along w: the segment projects onto it at or below q (q is nearest to c), the box or the
  // triangle reaches down to |w| less its extent along w. On a finger lying along a curved
  // surface this prunes most of the triangles beneath it that the radius keeps.
  nearestFirst(
      best2, 0.0,
      [&](const Node& n) {
        const Eigen::Vector3d w = offsetTo(0.5 * (n.lo + n.hi));
        const double centre2 = w.squaredNorm();
        const double reach = n.half_diagonal + best;
        if (centre2 >= reach * reach) return inf;
        // The distance between the node's box and the segment's box orders the search.
        const double boxes = (n.lo - hi).cwiseMax(lo - n.hi).cwiseMax(0.0).squaredNorm();
        if (!(centre2 > 0)) return boxes;
        const double len = std::sqrt(centre2);
        const double axis = len - w.cwiseAbs().dot(n.hi - n.lo) * (0.5 / len);
        if (axis >= best) return inf;
        return axis > 0 ? std::max(boxes, axis * axis) : boxes;
      },
      [&](int s) {
        const Tri& tri = tris_[static_cast<std::size_t>(s)];
        const Eigen::Vector3d w = offsetTo(tri.centre);
        const double centre2 = w.squaredNorm();
        const double reach = tri.radius + best;
        if (centre2 >= reach * reach) return;
        if (centre2 > 0) {
          // The vertices' offsets from the centroid along w, times |w|: -(a + b) / 3,
          // (2 a - b) / 3 and (2 b - a) / 3 with a = e1.w, b = e2.w.
          const double len = std::sqrt(centre2);
          const double a = tri.e1.dot(w), b = tri.e2.dot(w);
          if (len + std::min({-(a + b), 2.0 * a - b, 2.0 * b - a}) / (3.0 * len) >= best) return;
        }
        test(s);
      });
  return std::sqrt(best2);
}

}  // namespace graspsynth::geometry::internal
