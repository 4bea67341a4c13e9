// Proximity queries between one rigid object (a triangle mesh, built once) and hand-link shapes
// placed at a pose in the object frame: collision, distance with nearest points, penetration
// depth, and ray casts onto the object surface. FCL 0.7 + libccd stay inside src/proximity.cpp.
//
// All inputs and outputs are in the object frame, metres. The object is immutable after
// construction; every query is const and safe to call from several threads at once.
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <limits>
#include <memory>
#include <optional>

namespace graspsynth::geometry {

/// A collision shape in its own frame S (FCL conventions):
///  - box: centred at the origin, edge lengths `size` along x, y, z;
///  - sphere: centred at the origin;
///  - capsule: axis z, centred, `length` of the cylindrical segment (total length + 2 radius);
///  - cylinder: axis z, centred, total `length`;
///  - convex: the convex hull of `points`;
///  - mesh: a triangle mesh (BVH), e.g. a finger link's visual mesh.
/// Copies are cheap (shared immutable geometry).
class Shape {
 public:
  enum class Type { Box, Sphere, Capsule, Cylinder, Convex, Mesh };

  static Shape box(const Eigen::Vector3d& size);
  static Shape sphere(double radius);
  static Shape capsule(double radius, double length);
  static Shape cylinder(double radius, double length);
  static Shape convex(const Eigen::Ref<const Eigen::Matrix3Xd>& points);
  static Shape mesh(const TriangleMesh& mesh);

  Type type() const;
  /// "box", "sphere", "capsule", "cylinder", "convex" or "mesh".
  const char* typeName() const;
  /// Radius of a sphere centred at the shape origin enclosing the shape (broad-phase culls).
  double boundingRadius() const;
  /// Support function: max over the shape of d . x, shape frame (d need not be unit).
  double support(const Eigen::Vector3d& d) const;

  /// Parameters, shape frame [m]: box edge lengths (0 for other shapes).
  Eigen::Vector3d boxSize() const;
  /// Sphere, capsule, cylinder radius (0 for other shapes).
  double radius() const;
  /// Cylinder total length, capsule segment length (0 for other shapes).
  double length() const;
  /// Convex: its hull as a closed mesh; mesh: the mesh itself; nullptr for primitives.
  const TriangleMesh* triangleMesh() const;
  /// Box and convex shapes: the outward unit normal of the one flat face that the point p
  /// (shape frame) lies on within `tolerance` (a hull's coplanar triangles count as one face);
  /// zero on an edge or corner, off the surface, and for other shapes.
  Eigen::Vector3d faceNormalAt(const Eigen::Vector3d& p, double tolerance) const;
  /// Whether the point p (shape frame) lies inside the shape by more than `margin` (every
  /// face plane of a box or hull, a round shape's surface, farther than that). Mesh shapes,
  /// which need not be closed or convex: false.
  bool contains(const Eigen::Vector3d& p, double margin = 0.0) const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  explicit Shape(std::shared_ptr<const Impl> impl);
  std::shared_ptr<const Impl> impl_;
};

/// Support function of `shape` placed at X_frame_shape: max over it of d . p, p in the frame
/// of the caller. The lowest point along n is -support(shape, X, -n).
double support(const Shape& shape, const Eigen::Isometry3d& X_frame_shape, const Eigen::Vector3d& d);

/// Bounding-volume type of the object's FCL BVH (see README for the measurements).
enum class BvType { OBBRSS, RSS, OBB };

/// Which tree answers collide/distance/penetration for primitive and convex shapes.
/// Own: the library's AABB tree over the triangles (~150 bytes per triangle, also used for rays
/// and box sweeps) with FCL's per-triangle narrow phase; Fcl: FCL's BVHModel of collision_bv /
/// distance_bv (the reference; ~300 bytes per triangle per tree). Mesh shapes always use FCL's
/// BVHs (built on their first query).
enum class ObjectTree { Own, Fcl };

/// FCL's trees default to one OBBRSS tree for both kinds of query: the mesh links' exact check
/// (the only default user of FCL's trees) asks a few of each, and one OBBRSS tree costs less to
/// build than an OBB and an RSS tree (303 M against 441 M instructions on the mustard scan) with
/// the same query costs there. Many primitive collide queries on the FCL reference tree run about
/// 2x faster on OBB (README table, benchmarks/bench_geometry.cpp); distance is on par.
struct ProximityOptions {
  ObjectTree object_tree = ObjectTree::Own;
  BvType collision_bv = BvType::OBBRSS;  ///< BVH used for collide/penetration
  BvType distance_bv = BvType::OBBRSS;   ///< BVH used for distance (OBB not allowed: no distance)
  /// Absolute error allowed in distance() for separated shapes, m (FCL abs_err: the BVH
  /// traversal may stop when it cannot improve by more). 0 = exact. 1e-4 measured no faster on
  /// the YCB meshes, so the default is exact.
  double distance_tolerance = 0.0;
};

/// Result of distance(): for separated shapes the exact distance and the nearest points; for
/// intersecting shapes distance = -penetration depth (see penetration()) and both points are the
/// deepest contact point.
struct DistanceResult {
  double distance = 0.0;                                        ///< m, < 0 when colliding
  Eigen::Vector3d p_object_on_object = Eigen::Vector3d::Zero();  ///< nearest point on the object
  Eigen::Vector3d p_object_on_shape = Eigen::Vector3d::Zero();   ///< nearest point on the shape
  bool colliding = false;
  int triangle = -1;  ///< object triangle of the nearest (or deepest contact) point, -1 unknown
};

/// Result of penetration(): contact summary when the shape intersects the object. FCL finds the
/// contact triangles; the depth is how far the shape reaches past the plane of a contact
/// triangle (support function), the largest over the contacts: exact for a face contact, an
/// upper bound near edges and corners.
struct PenetrationResult {
  bool colliding = false;
  double depth = 0.0;        ///< largest penetration depth over the contacts, m (>= 0)
  Eigen::Vector3d p_object_contact = Eigen::Vector3d::Zero();  ///< contact point of that contact
  Eigen::Vector3d normal_object = Eigen::Vector3d::Zero();     ///< unit, from object into shape
  int contacts = 0;          ///< number of contacts FCL reported (capped by max_contacts)
  int triangle = -1;         ///< object triangle of that contact
};

/// Gap at which sweep()'s conservative advancement (round shapes and meshes) stops, m.
constexpr double kSweepTolerance = 1.0e-5;

/// Gap within which sweep()'s ray cast of a convex shape counts as contact, m.
constexpr double kConvexSweepTolerance = 1.0e-9;

/// Conservative advancement (sweep(), the planner's closing of rotating fingers) steps on the
/// cheap distanceLowerBound() while it exceeds this, on the exact distance() below it, m.
constexpr double kExactDistanceBelow = 0.6e-3;

/// First contact of a translating shape (sweep()).
struct SweepHit {
  double distance = 0.0;  ///< travel along the unit direction to the first contact, m
  Eigen::Vector3d p_object_contact = Eigen::Vector3d::Zero();  ///< contact point on the object
  Eigen::Vector3d n_object = Eigen::Vector3d::Zero();  ///< outward unit normal of its triangle
  int triangle = -1;                                   ///< index into mesh().triangles
};

/// First hit of a ray on the object surface.
struct RayHit {
  double distance = 0.0;                                 ///< along the unit direction, m
  Eigen::Vector3d p_object_hit = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_object_hit = Eigen::Vector3d::Zero();  ///< outward unit face normal
  int triangle = -1;                                    ///< index into mesh().triangles
  bool entering = true;  ///< ray direction opposes the outward normal (hits from outside)
};

/// One rigid object for proximity queries. Build once, query many times.
class ObjectProximity {
 public:
  /// Builds the library's AABB tree (FCL's BVHs, when used, on their first query). Throws
  /// std::invalid_argument for a mesh without triangles or with non-finite vertices.
  explicit ObjectProximity(const TriangleMesh& mesh, const ProximityOptions& options = {});
  ~ObjectProximity();
  ObjectProximity(ObjectProximity&&) noexcept;
  ObjectProximity& operator=(ObjectProximity&&) noexcept;
  ObjectProximity(const ObjectProximity&) = delete;
  ObjectProximity& operator=(const ObjectProximity&) = delete;

  /// True when `shape` placed at X_object_shape intersects the object surface. Note: a shape
  /// entirely inside a closed object does not touch the surface and is not reported.
  bool collides(const Shape& shape, const Eigen::Isometry3d& X_object_shape) const;

  /// Distance between the surface and the shape, with nearest points (object frame).
  /// `hint`, when given: in, a triangle index measured first (-1: none), such as the nearest
  /// one of the same shape a moment ago, so that the search prunes from its start; out, the
  /// result's triangle. The distance does not depend on it (the nearest points may, where
  /// several triangles are equally near).
  DistanceResult distance(const Shape& shape, const Eigen::Isometry3d& X_object_shape,
                          int* hint = nullptr) const;

  /// A cheap lower bound of distance(): the distance from the surface to a capsule enclosing
  /// the shape (the shape itself for spheres and capsules; a cylinder's axis with its radius; a
  /// box's longest axis with the half-diagonal of the other two; for convex and mesh shapes a
  /// capsule along the principal axis of their points),
  /// 0 when that capsule touches the surface, on the library's AABB tree. Boxes, cylinders
  /// and convex shapes (unless the capsule is already their distance) also get the largest
  /// separating-axis gap (object and shape axes) to the nearest triangle, used when it exceeds
  /// both the capsule's and kExactDistanceBelow (a flat pad facing the surface: the distance
  /// itself, where the capsule, half a diagonal wide, may touch already). Results >= cap
  /// only mean "at least cap" (the search prunes there). `exact`, when given, is set true when
  /// the result is distance() itself, > 0 and below cap: for spheres and capsules, and for a
  /// cylinder whose axis is nearest the surface at an inner point (its side is nearest).
  /// `hint`, when given, carries the capsule's nearest triangle from one call to the next
  /// (in: a triangle index, -1 for none; out: the capsule's nearest, unchanged when none is
  /// below cap): a query of the same shape moved a little then prunes from the start. The
  /// distance does not depend on it. The same hint may be passed to distance().
  double distanceLowerBound(const Shape& shape, const Eigen::Isometry3d& X_object_shape,
                            double cap = std::numeric_limits<double>::infinity(),
                            bool* exact = nullptr, int* hint = nullptr) const;

  /// Collision with contacts and the largest penetration depth (max_contacts caps the work and
  /// the number of contact triangles the depth is taken over).
  PenetrationResult penetration(const Shape& shape, const Eigen::Isometry3d& X_object_shape,
                                int max_contacts = 16) const;

  /// First contact of `shape` moved from X_object_shape by s * direction (direction need not be
  /// unit; s in metres along the unit direction), 0 <= s <= max_distance; std::nullopt when the
  /// path is free. distance = 0 when the shape touches or intersects the object at the start.
  /// Boxes are exact (separating axes per triangle on the library's AABB tree, nearest entry
  /// first) and the contact point is the centre of the touching patch on the first triangle.
  /// Convex shapes are exact too (per triangle a GJK ray cast on the Minkowski difference,
  /// after the sweep of the shape's enclosing box, which skips triangles and starts the cast):
  /// the first s at which the shape is within kConvexSweepTolerance of a triangle, never later
  /// than the contact; the contact point is the centre of the touching patch as for boxes.
  /// Spheres, capsules, cylinders and meshes use conservative
  /// advancement on distance() and report the first s found at which the shape is within
  /// kSweepTolerance of the surface (its nearest point as contact); FCL's GJK distance of
  /// capsule shapes runs up to ~3e-5 m long, so such a stop may overlap the surface by that
  /// much. `hint`: a triangle index (-1: none) near where the shape may touch first, e.g. where
  /// another shape moving with it touched: tested first, it lets the search prune from its
  /// start; the result does not depend on it.
  std::optional<SweepHit> sweep(const Shape& shape, const Eigen::Isometry3d& X_object_shape,
                                const Eigen::Vector3d& direction_object,
                                double max_distance, int hint = -1) const;

  /// First surface hit of the ray p_object_origin + s * direction_object, 0 <= s <= max_distance
  /// (direction need not be unit; s is measured in metres along the unit direction). Hits from
  /// both sides count; RayHit::entering tells which. std::nullopt when nothing is hit.
  std::optional<RayHit> raycast(
      const Eigen::Vector3d& p_object_origin, const Eigen::Vector3d& direction_object,
      double max_distance = std::numeric_limits<double>::infinity()) const;

  /// Area-weighted mean of the outward normals of the triangles within `radius` of p (unit):
  /// the surface normal at an edge or vertex, averaged over the faces that meet there. Zero
  /// when no triangle is that close.
  Eigen::Vector3d meanNormalNear(const Eigen::Vector3d& p_object, double radius) const;

  /// True when the point is inside the closed surface: the majority of three ray-parity votes
  /// along fixed skew lines, each ray on the side of the point away from the bounding box's
  /// centre (the third only when the first two disagree); false outside the vertices' bounding
  /// box. Meaningful only for closed meshes.
  bool contains(const Eigen::Vector3d& p_object) const;

  const TriangleMesh& mesh() const;
  /// Outward unit normal of each triangle (3 x T).
  const Eigen::Matrix3Xd& faceNormals() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Reference ray cast: the same query as ObjectProximity::raycast by a loop over every
/// triangle, no BVH (O(triangles)); for cross-checks and benchmarks.
std::optional<RayHit> raycastAllTriangles(
    const TriangleMesh& mesh, const Eigen::Vector3d& p_object_origin,
    const Eigen::Vector3d& direction_object,
    double max_distance = std::numeric_limits<double>::infinity());

}  // namespace graspsynth::geometry
