// An axis-aligned bounding-box tree over the triangles of a mesh, for ray casts (first hit and
// all hits). Internal to the geometry library. Built once, queried concurrently (all const).
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <Eigen/Core>

#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace graspsynth::geometry::internal {

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  struct Hit {
    double t;      ///< ray parameter (distance when the direction is unit)
    int triangle;  ///< index into the mesh's triangles
    double dot;    ///< direction . face normal (< 0 entering from outside)
  };

  /// Nearest hit with 0 <= t <= t_max, std::nullopt when none.
  std::optional<Hit> first(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                           double t_max) const;

  /// Whether the ray crosses any triangle with 0 <= t <= t_max (the search stops at the first
  /// found, not the nearest).
  bool crosses(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max) const;

  /// Nearest t in [0, t_max] at which a shape moving along origin + t * direction first touches a
  /// triangle: node boxes are grown by `grow` (the half extents of the shape's axis-aligned box
  /// about `origin`) and visited nearest entry first; `leaf(triangle, v0, e1, e2, best_t, t)`
  /// tests one triangle (vertices v0, v0 + e1, v0 + e2) and returns true, setting t <= best_t,
  /// when it is hit no later than best_t.
  /// Returns (t, triangle), or std::nullopt when nothing is hit; of triangles hit at the same t
  /// the lowest index (whatever the order of the visit). first() is this with grow = 0.
  template <class Leaf>
  std::optional<std::pair<double, int>> firstSwept(const Eigen::Vector3d& origin,
                                                   const Eigen::Vector3d& direction,
                                                   const Eigen::Vector3d& grow, double t_max,
                                                   Leaf&& leaf) const;

  /// firstSwept for an oriented box (centre `origin`, axes the columns of `axes`, half extents
  /// `half`) holding the swept shape, whose axis-aligned box at t = 0 is [shape_lo, shape_hi]
  /// (the oriented box's own, or tighter: a tilted hull's vertices' extent): a node is entered
  /// no sooner than both its box grown by the shape's axis-aligned one and, along each of the
  /// oriented box's axes, the slab of the node's projection widened by the box's, are reached
  /// (separating axes: exact bounds).
  /// `first`: a triangle index tested before the search (-1 or out of range: none), where a
  /// hit near the first (e.g. where a shape moving with this one touched) lets the search prune
  /// from its start; the result does not depend on it.
  template <class Leaf>
  std::optional<std::pair<double, int>> firstSweptBox(const Eigen::Vector3d& origin,
                                                      const Eigen::Matrix3d& axes,
                                                      const Eigen::Vector3d& half,
                                                      const Eigen::Vector3d& shape_lo,
                                                      const Eigen::Vector3d& shape_hi,
                                                      const Eigen::Vector3d& direction, double t_max,
                                                      int first, Leaf&& leaf) const;

  /// Distance from the segment p0-p1 to the nearest triangle (0 when one intersects it), or
  /// `cap` when every triangle is at least that far (the search prunes beyond it). When the
  /// result is below cap, `s` (if given) gets the segment parameter of the nearest point
  /// (p0 + s (p1 - p0), s in [0, 1]). `triangle`, when given: in, a triangle index measured
  /// before the search (-1 or out of range: none), where a near one (the nearest of the same
  /// shape a moment ago) lets the search prune from its start; out, the nearest triangle,
  /// unchanged when none is below cap.
  double segmentDistance(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, double cap,
                         double* s = nullptr, int* triangle = nullptr) const;

  int triangleCount() const { return static_cast<int>(order_.size()); }

  /// Calls visit(triangle) for every triangle within `radius` of point p, in no order.
  template <class Visit>
  void near(const Eigen::Vector3d& p, double radius, Visit&& visit) const;

  /// Calls visit(hit) for every triangle the ray crosses with 0 <= t <= t_max, in no order.
  template <class Visit>
  void all(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
           Visit&& visit) const;

  /// Depth-first visit of the triangles in every leaf whose box passes `keep(lo, hi)`:
  /// leaf(triangle, v0, e1, e2) returns true to stop the search.
  template <class Keep, class Leaf>
  void overlapping(Keep&& keep, Leaf&& leaf) const;

  /// Nearest-first search: boxes with bound(lo, hi) > best are pruned; leaf(triangle, v0, e1,
  /// e2) may lower best; stops once best <= floor.
  template <class Bound, class Leaf>
  void nearest(double& best, double floor, Bound&& bound, Leaf&& leaf) const {
    nearestFirst(
        best, floor, [&](const Node& n) { return bound(n.lo, n.hi); },
        [&](int s) {
          const Tri& tri = tris_[static_cast<std::size_t>(s)];
          leaf(order_[static_cast<std::size_t>(s)], tri.v0, tri.e1, tri.e2);
        });
  }

  /// Bytes held by the tree (nodes, triangle records, normals, order both ways).
  std::size_t memoryBytes() const {
    return nodes_.capacity() * sizeof(Node) + tris_.capacity() * sizeof(Tri) +
           (order_.capacity() + slot_.capacity()) * sizeof(int) + static_cast<std::size_t>(normals_.size()) * sizeof(double);
  }

  const Eigen::Matrix3Xd& faceNormals() const { return normals_; }

  /// Moeller-Trumbore: the closed triangle (v0, v0 + e1, v0 + e2) is crossed by
  /// origin + t * direction at some 0 <= t <= t_max (set in t).
  static bool rayTriangle(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                          const Eigen::Vector3d& e2, const Eigen::Vector3d& origin,
                          const Eigen::Vector3d& direction, double t_max, double& t);

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left_or_start;  ///< inner: index of the right child (left is this + 1); leaf: start
    int count;          ///< 0 for inner nodes, else triangles in the leaf
    double half_diagonal;  ///< |hi - lo| / 2
  };
  struct Tri {
    Eigen::Vector3d v0, e1, e2;
    Eigen::Vector3d n;           ///< unit normal (zero for a nearly degenerate triangle)
    double e11, e12, e22;        ///< e1.e1, e1.e2, e2.e2
    double inv_det;              ///< 1 / (e11 e22 - e12^2); 0 for a nearly degenerate triangle
    Eigen::Vector3d centre;      ///< centroid
    double radius;               ///< largest vertex distance from the centroid
  };
  /// Squared distance from the segment p0 + s d, s in [0, 1] (dd = d.d), to the triangle:
  /// exact when below bound2, else some value >= bound2; s gets the nearest segment parameter
  /// when the result is below bound2.
  static double segmentTriangle2(const Eigen::Vector3d& p0, const Eigen::Vector3d& d, double dd,
                                 const Tri& tri, double bound2, double& s);
  /// The leaf slot of a triangle index (its record in tris_).
  int slotOf(int triangle) const { return slot_[static_cast<std::size_t>(triangle)]; }

  int build(int begin, int end, const TriangleMesh& mesh, std::vector<Eigen::Vector3d>& centroids);
  /// Depth-first search, nearer child first, of the nodes whose lower bound does not exceed
  /// `best`: bound(node) gives that bound (+inf: nothing in the node counts), leaf(slot) tests
  /// one triangle slot and may lower `best`. Stops once best <= floor.
  template <class Bound, class Leaf>
  void nearestFirst(double& best, double floor, Bound&& bound, Leaf&& leaf) const;
  // The first-hit search behind firstSwept*: node_bound(node) the earliest t a node can be
  // reached (infinity: never), leaf as theirs.
  template <class NodeBound, class Leaf>
  std::optional<std::pair<double, int>> firstBy(double t_max, NodeBound&& node_bound, Leaf&& leaf,
                                                int first = -1) const;
  bool rayBox(const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
              const Eigen::Vector3d& grow, double t_max, double& t_enter) const;
  // The ray's crossings with 0 <= t <= t_max, in tree order: visit(leaf slot, t) returns true to
  // stop (then this returns true).
  template <class Visit>
  bool crossings(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
                 Visit&& visit) const;

  std::vector<Node> nodes_;
  std::vector<int> order_;  ///< leaf slot -> triangle index
  std::vector<int> slot_;   ///< triangle index -> leaf slot
  std::vector<Tri> tris_;   ///< in leaf slot order
  Eigen::Matrix3Xd normals_;
};

template <class Visit>
bool TriangleBvh::crossings(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                            double t_max, Visit&& visit) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d inv = direction.cwiseInverse();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    double t_enter;
    if (!rayBox(node, origin, inv, Eigen::Vector3d::Zero(), t_max, t_enter)) continue;
    if (node.count > 0) {
      for (int s = node.left_or_start; s < node.left_or_start + node.count; ++s) {
        double t;
        const Tri& tri = tris_[static_cast<std::size_t>(s)];
        if (rayTriangle(tri.v0, tri.e1, tri.e2, origin, direction, t_max, t) && visit(s, t)) return true;
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.left_or_start;
      stack[top++] = self + 1;
    }
  }
  return false;
}

template <class Visit>
void TriangleBvh::all(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      double t_max, Visit&& visit) const {
  crossings(origin, direction, t_max, [&](int s, double t) {
    const int tri = order_[static_cast<std::size_t>(s)];
    visit(Hit{t, tri, direction.dot(normals_.col(tri))});
    return false;
  });
}

/// Closest point to p on the triangle (a, b, c) (Ericson 5.1.5).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// Closest points p1 + s (q1 - p1) and p2 + t (q2 - p2) of two segments, s, t in [0, 1]
/// (Ericson 5.1.9); returns their squared distance.
double closestOnSegments(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                         const Eigen::Vector3d& p2, const Eigen::Vector3d& q2, double& s, double& t);

/// Closest points of the segment p0-p1 and the triangle (v0, v0 + e1, v0 + e2): on_segment =
/// p0 + s (p1 - p0), on_triangle; returns their squared distance (0 when the segment crosses
/// the triangle; then both points are the crossing).
double closestOnSegmentTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                                const Eigen::Vector3d& e2, double& s, Eigen::Vector3d& on_segment,
                                Eigen::Vector3d& on_triangle);

template <class Visit>
void TriangleBvh::near(const Eigen::Vector3d& p, double radius, Visit&& visit) const {
  double bound2 = radius * radius;  // never lowered: every triangle within the radius counts
  nearestFirst(
      bound2, -1.0,
      [&](const Node& n) { return (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0).squaredNorm(); },
      [&](int s) {
        const Tri& tri = tris_[static_cast<std::size_t>(s)];
        if ((closestOnTriangle(p, tri.v0, tri.v0 + tri.e1, tri.v0 + tri.e2) - p).squaredNorm() <= bound2)
          visit(order_[static_cast<std::size_t>(s)]);
      });
}

template <class Keep, class Leaf>
void TriangleBvh::overlapping(Keep&& keep, Leaf&& leaf) const {
  if (nodes_.empty()) return;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    if (!keep(node.lo, node.hi)) continue;
    if (node.count > 0) {
      for (int s = node.left_or_start; s < node.left_or_start + node.count; ++s) {
        const Tri& tri = tris_[static_cast<std::size_t>(s)];
        if (leaf(order_[static_cast<std::size_t>(s)], tri.v0, tri.e1, tri.e2)) return;
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.left_or_start;
      stack[top++] = self + 1;
    }
  }
}

template <class Bound, class Leaf>
void TriangleBvh::nearestFirst(double& best, double floor, Bound&& bound, Leaf&& leaf) const {
  if (nodes_.empty()) return;
  struct Entry {
    int node;
    double bound;
  };
  Entry stack[128];
  int top = 0;
  stack[top++] = Entry{0, bound(nodes_[0])};
  while (top > 0 && best > floor) {
    const Entry e = stack[--top];
    if (e.bound > best) continue;
    const Node& node = nodes_[static_cast<std::size_t>(e.node)];
    if (node.count > 0) {
      for (int s = node.left_or_start; s < node.left_or_start + node.count; ++s) leaf(s);
      continue;
    }
    const int l = e.node + 1, r = node.left_or_start;
    const double bl = bound(nodes_[static_cast<std::size_t>(l)]);
    const double br = bound(nodes_[static_cast<std::size_t>(r)]);
    // Push the farther child first so the nearer is popped first.
    const Entry near = bl < br ? Entry{l, bl} : Entry{r, br};
    const Entry far = bl < br ? Entry{r, br} : Entry{l, bl};
    if (far.bound <= best) stack[top++] = far;
    if (near.bound <= best) stack[top++] = near;
  }
}

template <class Leaf>
std::optional<std::pair<double, int>> TriangleBvh::firstSwept(const Eigen::Vector3d& origin,
                                                              const Eigen::Vector3d& direction,
                                                              const Eigen::Vector3d& grow,
                                                              double t_max, Leaf&& leaf) const {
  const Eigen::Vector3d inv = direction.cwiseInverse();
  return firstBy(
      t_max,
      [&](const Node& node) {
        double t;
        return rayBox(node, origin, inv, grow, std::numeric_limits<double>::infinity(), t)
                   ? t - 1e-12 * (1.0 + t)  // as in firstSweptBox
                   : std::numeric_limits<double>::infinity();
      },
      leaf);
}

template <class Leaf>
std::optional<std::pair<double, int>> TriangleBvh::firstSweptBox(const Eigen::Vector3d& origin,
                                                                 const Eigen::Matrix3d& axes,
                                                                 const Eigen::Vector3d& half,
                                                                 const Eigen::Vector3d& shape_lo,
                                                                 const Eigen::Vector3d& shape_hi,
                                                                 const Eigen::Vector3d& direction,
                                                                 double t_max, int first, Leaf&& leaf) const {
  const Eigen::Vector3d inv = direction.cwiseInverse();
  const Eigen::Matrix3d At = axes.transpose(), abs_At = At.cwiseAbs();
  const Eigen::Vector3d aabb_centre = 0.5 * (shape_lo + shape_hi), grow = 0.5 * (shape_hi - shape_lo);
  const Eigen::Vector3d speed = At * direction, box_at = At * origin;
  // Reciprocals instead of 6 divisions per node: a product differs from the quotient by an ulp or
  // two, inside the slack below (4 eps on the exit time, 1e-12 relative on the entry).
  const Eigen::Vector3d inv_speed = speed.cwiseInverse();
  constexpr double inf = std::numeric_limits<double>::infinity();
  return firstBy(
      t_max,
      [&](const Node& node) {
        double t0;
        if (!rayBox(node, aabb_centre, inv, grow, inf, t0)) return inf;
        double t1 = inf;
        // Along box axis k the node projects to c_k +- its radius, the box at t to
        // box_at_k + t speed_k +- half_k: they overlap while |box_at_k + t speed_k - c_k| <= r_k,
        // the sum of the two radii.
        const Eigen::Vector3d c = At * (0.5 * (node.lo + node.hi));
        const Eigen::Vector3d r = abs_At * (0.5 * (node.hi - node.lo)) + half;
        for (int k = 0; k < 3; ++k) {
          const double p = box_at[k] - c[k];
          if (std::abs(speed[k]) < 1e-300) {
            if (std::abs(p) > r[k]) return inf;
            continue;
          }
          double a = (-r[k] - p) * inv_speed[k], b = (r[k] - p) * inv_speed[k];
          if (a > b) std::swap(a, b);
          t0 = std::max(t0, a);
          t1 = std::min(t1, b * (1.0 + 4.0 * std::numeric_limits<double>::epsilon()));
          if (t0 > t1 || t1 < 0) return inf;
        }
        // Less the rounding of the projections: a triangle on the node's boundary hit at t must
        // not be pruned by a bound a few ulps above t (ties go to the lowest index).
        return t0 - 1e-12 * (1.0 + t0);
      },
      leaf, first);
}

template <class NodeBound, class Leaf>
std::optional<std::pair<double, int>> TriangleBvh::firstBy(double t_max, NodeBound&& node_bound,
                                                           Leaf&& leaf, int first) const {
  std::optional<std::pair<double, int>> best;
  double best_t = t_max;
  auto test = [&](int s) {
    const Tri& tri = tris_[static_cast<std::size_t>(s)];
    const int triangle = order_[static_cast<std::size_t>(s)];
    double t;
    // Equal times (a flat pad meeting coplanar triangles at once): the lowest index, so the
    // triangle reported does not depend on the order the tree is visited in.
    if (leaf(triangle, tri.v0, tri.e1, tri.e2, best_t, t) &&
        (t < best_t || (t == best_t && (!best || triangle < best->second)))) {
      best_t = t;
      best = std::make_pair(t, triangle);
    }
  };
  const int first_slot = first >= 0 && first < triangleCount() ? slotOf(first) : -1;
  if (first_slot >= 0) test(first_slot);
  nearestFirst(best_t, -std::numeric_limits<double>::infinity(), node_bound, [&](int s) {
    if (s != first_slot) test(s);
  });
  return best;
}

}  // namespace graspsynth::geometry::internal
