// Exact translational sweep of a convex polytope against one triangle: GJK ray casting on their
// Minkowski difference (van den Bergen, "Ray casting against general convex objects with
// application to continuous collision detection", 2004). Internal to the geometry library
// (ObjectProximity::sweep of convex shapes).
//
// Everything is in the polytope's frame: its vertices are the columns of `polytope.vertices`, the
// triangle's are v0, v0 + e1, v0 + e2.
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <Eigen/Core>

#include <limits>
#include <vector>

namespace graspsynth::geometry::internal {

/// A convex polytope's vertices and, from its hull's triangles, each vertex's neighbours, for
/// support queries: the vertex minimising d . x. A linear function on a convex polytope has no
/// local minimum among its vertices that is not global (the simplex method's optimality; the
/// triangles' edges are the polytope's edges and diagonals of its faces), so descent along the
/// neighbours from any start finds it; the steps go to the best neighbour, ties to the lowest
/// index. Polytopes of at most kScanBelow vertices are scanned instead. Where no start is known,
/// descent starts from the lowest vertex along the centre of d's cell on the unit cube's faces
/// (kCells x kCells per face, tabulated once): a step or two from the answer instead of the
/// polytope's diameter.
struct ConvexPolytope {
  static constexpr int kScanBelow = 32;
  static constexpr int kCells = 8;
  Eigen::Matrix3Xd vertices;
  std::vector<int> neighbour_start;  ///< neighbours of vertex i: [start[i], start[i + 1])
  std::vector<int> neighbours;
  std::vector<int> cell_lowest;  ///< descended polytopes: the start for each direction cell
  /// Scanned polytopes: the vertices' x, y, z coordinates in three runs of a multiple of 4
  /// (padded with vertex 0), for the scan's products four (AVX2) or two (SSE2) at a time.
  std::vector<double> columns;
  ConvexPolytope() = default;
  explicit ConvexPolytope(const TriangleMesh& hull);
  /// Index of a vertex minimising d . x, descending from `start` (< 0: from d's cell's vertex;
  /// scanned: the first such).
  int lowest(const Eigen::Vector3d& d, int start = -1) const;
  /// min d . x over the vertices: scanned polytopes, the scan's least product, exactly Eigen's
  /// (d.transpose() * vertices).minCoeff() (the products in its order, no FMA); descended ones,
  /// d . x at the vertex lowest() descends to (the minimum, to rounding).
  double least(const Eigen::Vector3d& d) const;

 private:
  static int cellOf(const Eigen::Vector3d& d);  // -1 for a zero or non-finite d
};

/// Smallest s in [s_start, s_max] at which the polytope translated by s * u touches the closed
/// triangle (within `tolerance`), for an s_start no later than that (0, or a lower bound such as
/// the sweep of an enclosing box); false when it does not within s_max.
///
/// The ray s * u is cast at M = triangle - polytope: each step either advances s to the plane of
/// M's support along the current direction (every point of M is behind it, so s never passes
/// the first contact) or refines a simplex of support points of M, until the ray's point is
/// within `tolerance` of it. After numerical trouble (no progress within the step limit) it
/// reports a contact at the s reached: never later than the true one. When false and
/// `separating` is given, writes the unit normal of the plane that settled it (M behind it, the
/// ray's last point in front), for SeparatingAxis to try on the next triangle.
bool sweepConvexTriangle(const ConvexPolytope& polytope, const Eigen::Vector3d& u,
                         const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                         const Eigen::Vector3d& e2, double s_start, double s_max,
                         double tolerance, double& s, Eigen::Vector3d* separating = nullptr);

/// Separating axes of one polytope's sweep along u (its frame) that settle most triangles
/// without GJK: the polytope's face normals and the triangle's normal. Along each, the triangle
/// comes within `tolerance` of the polytope's side of the plane at one time (a face it moves
/// into), or leaves it at one (a face it moves out of): the latest of the first kind is a lower
/// bound of the first contact, the earliest of the second an upper bound of any, so a triangle
/// is missed when the bounds cross or the lower one is past s_max. The exact lower bound (the
/// planes themselves) is the first contact when the triangle's vertex that reaches that face's
/// plane first is then inside (within `tolerance` of) every other face plane, or, along the
/// triangle's normal, when the polytope's leading vertex lands inside the triangle: a
/// vertex-face contact, which most are (the plane separates them at every earlier s). Edge-edge
/// contacts, overlaps at the start and what the axes leave open are GJK's, from the lower bound.
/// For scanned polytopes (at most kScanBelow vertices) only: every triangle is kUnknown for
/// larger ones. A triangle's answer does not depend on s_max but for kNone past it (so a sweep's
/// result does not depend on the order of its triangles).
class FaceSweep {
 public:
  static constexpr int kMaxFaces = 2 * ConvexPolytope::kScanBelow;
  enum class Result { kContact, kNone, kUnknown };
  /// `normals`, `offsets`: the polytope's face planes n . x <= b (unit outward n).
  FaceSweep(const ConvexPolytope& polytope, const Eigen::Matrix3Xd& normals,
            const Eigen::VectorXd& offsets, const Eigen::Vector3d& u, double tolerance);
  /// For the triangle v0, v0 + e1, v0 + e2 and a lower bound s of its first contact (0, or the
  /// enclosing box's): kContact with the first contact in s, the time the vertex meets the face
  /// (apart before it, touching at it, or within the tolerance when the vertex passes just
  /// outside an edge; possibly past s_max); kNone when there is no contact in [0, s_max], with
  /// the separating plane's unit normal in `separating` where one axis settled it (for
  /// SeparatingAxis); kUnknown with a lower bound of the contact in s, not below the one given.
  Result classify(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                  double s_max, double& s, Eigen::Vector3d* separating = nullptr) const;
  /// The first contact, in [s, s_max], of the triangle's three edges (vertices included) with
  /// the polytope, and of its inside with the polytope's leading vertex along the triangle's
  /// normal: exact where classify leaves the triangle undecided (a first contact inside the
  /// triangle is that vertex's; anywhere else it is on an edge). Per edge a linear program in
  /// (edge parameter, time): each face plane gives a line over the edge that the time must be
  /// above (faces the edge moves into) or below (faces it moves out of); its least feasible time
  /// by cutting planes over the edge, then Newton's steps where the earliest entry lies outside
  /// the polytope. Parallel faces (and only they) count within the tolerance. `s` in: a lower
  /// bound (classify's); out: the contact (kContact; its time depends on the triangle and the
  /// sweep, not on s_max), or kNone when there is none by s_max; kUnknown when a program did not
  /// settle (numerical trouble: GJK's turn).
  Result edges(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
               double s_max, double& s) const;

 private:
  // The polytope's vertex leading along the triangle's normal m = e1 x e2 oriented along u (n),
  // where it reaches the triangle's plane: at time gap / abs_mu. valid false when u is parallel
  // to the plane (|m . u| <= 1e-12 |m|).
  struct Leading {
    bool valid = false;
    Eigen::Vector3d m, n, lead;
    double mn = 0, abs_mu = 0, gap = 0;
    double time() const { return gap / abs_mu; }
    // Whether the vertex, at time `at` (moved by at u), lies in the closed triangle w = v0,
    // v0 + e1, v0 + e2 (on the inner side of each edge).
    bool landsInside(const Eigen::Vector3d* w, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                     const Eigen::Vector3d& u, double at) const;
  };
  Leading leading(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) const;

  const ConvexPolytope& polytope_;
  const Eigen::Vector3d u_;
  const double tolerance_;
  // Face planes by the sign of a = n . u: entering (a > 0) in [0, entering_), leaving (a < 0)
  // in [entering_, leaving_), parallel ones in [leaving_, count_); 1 / a and tolerance / a for
  // the first two groups. Runs of padded_ (count_ rounded up to 4; zeros beyond count_) for the
  // four-at-a-time products.
  int entering_ = 0, leaving_ = 0, count_ = -1, padded_ = 0;  // count_ < 0: no face test
  alignas(32) double nx_[kMaxFaces], ny_[kMaxFaces], nz_[kMaxFaces], b_[kMaxFaces], inv_a_[kMaxFaces],
      tol_inv_a_[kMaxFaces];
};

/// Whether the polytope and the closed triangle intersect or come within `tolerance` (the ray
/// cast above held at s = 0: any separating plane it finds says no). Numerical trouble says yes.
/// `separating` as above.
bool convexTouchesTriangle(const ConvexPolytope& polytope, const Eigen::Vector3d& v0,
                           const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double tolerance,
                           Eigen::Vector3d* separating = nullptr);

/// The last separating plane of one query (a collision test or a sweep of one polytope over
/// many triangles), tried on the next triangle (and tree node) before GJK: the tree visits
/// neighbouring triangles in turn, and a plane that separates a shape from one surface triangle
/// usually separates it from the next (a cached separating axis). The tests are sound for any
/// axis (a plane that separates proves it); the cache only makes them likely to succeed. The
/// polytope is placed at x -> R x + c; the tests take object-frame triangles and boxes, so a
/// triangle the plane rejects costs three dot products. Starts empty.
class SeparatingAxis {
 public:
  SeparatingAxis(const ConvexPolytope& polytope, const Eigen::Matrix3d& R, const Eigen::Vector3d& c)
      : polytope_(polytope), R_(R), c_(c) {}
  /// Where GJK writes a new plane's unit normal (polytope frame).
  Eigen::Vector3d* slot() { return &axis_; }
  /// Whether the triangle (object frame) lies more than `tolerance` behind the plane through
  /// the polytope's lowest point along the axis, translated by s u (object frame), for every s
  /// in [0, s_max]: then the sweep (held at 0 for a collision test: u = 0) cannot touch it.
  bool separates(const Eigen::Vector3d& u, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                 const Eigen::Vector3d& e2, double s_max, double tolerance);
  /// Whether the box [lo, hi] (object frame) lies more than `tolerance` behind the plane.
  bool separatesBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double tolerance);

 private:
  bool refresh();  // false when there is no axis; else a_ and low_ measured along it
  const ConvexPolytope& polytope_;
  const Eigen::Matrix3d R_;
  const Eigen::Vector3d c_;
  Eigen::Vector3d axis_ = Eigen::Vector3d::Zero();      // unit, polytope frame, or zero: none yet
  Eigen::Vector3d measured_ = Eigen::Vector3d::Zero();  // the axis a_ and low_ belong to
  Eigen::Vector3d a_ = Eigen::Vector3d::Zero();         // the axis in the object frame
  double low_ = 0.0;                                    // the placed polytope's lowest a_ . x
  int vertex_ = -1;                                     // its lowest vertex (-1: none yet)
};

/// Distance between the polytope and the closed triangle (0 when they intersect), by GJK with
/// the same simplex routines, to a relative error of 1e-10; the nearest points of each (in the
/// same frame) when positive. Once GJK's lower bound reaches `cutoff` (a nearer triangle is
/// known: this one cannot be nearer) it stops and returns that bound, >= cutoff, with both
/// points zero.
double convexTriangleDistance(const ConvexPolytope& polytope, const Eigen::Vector3d& v0,
                              const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                              Eigen::Vector3d& on_polytope, Eigen::Vector3d& on_triangle,
                              double cutoff = std::numeric_limits<double>::infinity());

}  // namespace graspsynth::geometry::internal
