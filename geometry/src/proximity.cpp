// Proximity queries. The object's triangles live in the library's own AABB tree (triangle_bvh):
// rays, box and convex sweeps, and collide/distance/penetration of primitive and convex shapes,
// whose per-triangle tests are FCL 0.7's narrow phase (libccd for intersection, FCL's GJK for
// distance), the same calls FCL's own BVH traversal makes, except closed forms for boxes
// (box_sweep) and round shapes, and the library's GJK for convex shapes (convex_sweep). FCL's
// BVHs of the object are built only for mesh-shaped hand links (mesh-mesh) or when
// ProximityOptions::object_tree asks for the FCL reference. The only file that includes FCL.
#include "graspsynth/geometry/proximity.hpp"

#include "graspsynth/geometry/mass_properties.hpp"
#include "box_sweep.hpp"
#include "convex_sweep.hpp"
#include "triangle_bvh.hpp"

#include <Eigen/Eigenvalues>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBB.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/math/bv/RSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/detail/gjk_solver_indep.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <array>
#include <tuple>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

namespace graspsynth::geometry {
namespace {

template <class BV>
std::shared_ptr<fcl::BVHModel<BV>> buildModel(const TriangleMesh& mesh) {
  std::vector<fcl::Vector3d> points(static_cast<std::size_t>(mesh.vertices.cols()));
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i)
    points[static_cast<std::size_t>(i)] = mesh.vertices.col(i);
  std::vector<fcl::Triangle> tris(static_cast<std::size_t>(mesh.triangles.cols()));
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t)
    tris[static_cast<std::size_t>(t)] =
        fcl::Triangle(static_cast<std::size_t>(mesh.triangles(0, t)),
                      static_cast<std::size_t>(mesh.triangles(1, t)),
                      static_cast<std::size_t>(mesh.triangles(2, t)));
  auto model = std::make_shared<fcl::BVHModel<BV>>();
  model->beginModel(static_cast<int>(tris.size()), static_cast<int>(points.size()));
  model->addSubModel(points, tris);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

// One BVH of each bounding-volume type for the same triangles.
struct BvhSet {
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> obbrss;
  std::shared_ptr<fcl::BVHModel<fcl::RSSd>> rss;
  std::shared_ptr<fcl::BVHModel<fcl::OBBd>> obb;

  const fcl::CollisionGeometryd* get(BvType type) const {
    switch (type) {
      case BvType::OBBRSS: return obbrss.get();
      case BvType::RSS: return rss.get();
      case BvType::OBB: return obb.get();
    }
    return obbrss.get();
  }
};

void validateMesh(const TriangleMesh& mesh, const char* what) {
  if (mesh.triangles.cols() == 0)
    throw std::invalid_argument(std::string(what) + ": mesh has no triangles");
  if (!mesh.vertices.allFinite())
    throw std::invalid_argument(std::string(what) + ": mesh has NaN or infinite vertices");
  if (mesh.triangles.minCoeff() < 0 || mesh.triangles.maxCoeff() >= mesh.vertices.cols())
    throw std::invalid_argument(std::string(what) + ": triangle index out of range");
}

void requirePositive(double value, const char* name) {
  if (!std::isfinite(value) || !(value > 0))
    throw std::invalid_argument(std::string(name) + ": expected a finite number > 0, got " +
                                std::to_string(value));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Shape

struct Shape::Impl {
  Type type = Type::Sphere;
  std::shared_ptr<fcl::CollisionGeometryd> primitive;  // all but Mesh
  BvhSet mesh;                                         // Mesh only
  double bounding_radius = 0.0;
  // Parameters of the support function (shape frame).
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // Box
  double radius = 0.0;                                     // Sphere, Capsule, Cylinder
  double half_length = 0.0;                                // Capsule, Cylinder
  TriangleMesh triangle_mesh;                              // Convex (the hull), Mesh
  internal::ConvexPolytope polytope;                       // Convex: the hull's vertices and edges
  // Convex, Mesh: an enclosing capsule along the principal axis of the points (shape frame),
  // for distanceLowerBound.
  Eigen::Vector3d capsule_a = Eigen::Vector3d::Zero(), capsule_b = Eigen::Vector3d::Zero();
  double capsule_radius = 0.0;
  // Convex: an enclosing box of the vertices (centre, half extents, axes as the columns of
  // box_axes; the smaller of the shape-frame one and the one along the principal axes) and the
  // face planes n . x <= b (unit outward n, one per hull triangle), shape frame, for the sweep.
  Eigen::Vector3d box_centre = Eigen::Vector3d::Zero(), box_half = Eigen::Vector3d::Zero();
  Eigen::Matrix3d box_axes = Eigen::Matrix3d::Identity();
  Eigen::Matrix3Xd face_normals;
  Eigen::VectorXd face_offsets;
  // Convex: the hull's chords through its vertices' mean along the principal axes, longest
  // first (shape frame). A triangle one crosses intersects the hull: a quick yes for collides.
  std::array<std::pair<Eigen::Vector3d, Eigen::Vector3d>, 3> chords;
  // The shape's extent along its own axes, [-support(-e_i), support(e_i)] (setLocalExtents).
  Eigen::Vector3d local_lo = Eigen::Vector3d::Zero(), local_hi = Eigen::Vector3d::Zero();

  void setLocalExtents() {
    for (int i = 0; i < 3; ++i) {
      local_hi[i] = support(Eigen::Vector3d::Unit(i));
      local_lo[i] = -support(-Eigen::Vector3d::Unit(i));
    }
  }

  void fitCapsule() {
    const Eigen::Matrix3Xd& points = triangle_mesh.vertices;
    const Eigen::Vector3d mean = points.rowwise().mean();
    const Eigen::Matrix3Xd centred = points.colwise() - mean;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(centred * centred.transpose());
    const Eigen::Vector3d axis = eig.eigenvectors().col(2);  // largest eigenvalue
    const Eigen::RowVectorXd t = axis.transpose() * centred;
    capsule_a = mean + t.minCoeff() * axis;
    capsule_b = mean + t.maxCoeff() * axis;
    // Every point projects inside the segment, so its distance to the segment is to the line.
    capsule_radius = (centred - axis * t).colwise().norm().maxCoeff();
  }

  // max over the shape of d . x, shape frame.
  double support(const Eigen::Vector3d& d) const {
    switch (type) {
      case Type::Box: return d.cwiseAbs().dot(half_extents);
      case Type::Sphere: return radius * d.norm();
      case Type::Capsule: return radius * d.norm() + half_length * std::abs(d.z());
      case Type::Cylinder: return radius * std::hypot(d.x(), d.y()) + half_length * std::abs(d.z());
      case Type::Convex: return -polytope.least(-d);
      case Type::Mesh: return (d.transpose() * triangle_mesh.vertices).maxCoeff();
    }
    return 0.0;
  }

  const fcl::CollisionGeometryd* geometry(BvType bv) const {
    return type == Type::Mesh ? mesh.get(bv) : primitive.get();
  }
};

Shape::Shape(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}

Shape Shape::box(const Eigen::Vector3d& size) {
  requirePositive(size.minCoeff(), "box size");
  auto impl = std::make_shared<Impl>();
  impl->type = Type::Box;
  impl->primitive = std::make_shared<fcl::Boxd>(size);
  impl->half_extents = 0.5 * size;
  impl->bounding_radius = 0.5 * size.norm();
  impl->setLocalExtents();
  return Shape(impl);
}

Shape Shape::sphere(double radius) {
  requirePositive(radius, "sphere radius");
  auto impl = std::make_shared<Impl>();
  impl->type = Type::Sphere;
  impl->primitive = std::make_shared<fcl::Sphered>(radius);
  impl->radius = radius;
  impl->bounding_radius = radius;
  impl->setLocalExtents();
  return Shape(impl);
}

Shape Shape::capsule(double radius, double length) {
  requirePositive(radius, "capsule radius");
  if (!std::isfinite(length) || length < 0)
    throw std::invalid_argument("capsule length: expected a finite number >= 0, got " +
                                std::to_string(length));
  auto impl = std::make_shared<Impl>();
  impl->type = Type::Capsule;
  impl->primitive = std::make_shared<fcl::Capsuled>(radius, length);
  impl->radius = radius;
  impl->half_length = 0.5 * length;
  impl->bounding_radius = 0.5 * length + radius;
  impl->setLocalExtents();
  return Shape(impl);
}

Shape Shape::cylinder(double radius, double length) {
  requirePositive(radius, "cylinder radius");
  requirePositive(length, "cylinder length");
  auto impl = std::make_shared<Impl>();
  impl->type = Type::Cylinder;
  impl->primitive = std::make_shared<fcl::Cylinderd>(radius, length);
  impl->radius = radius;
  impl->half_length = 0.5 * length;
  impl->bounding_radius = std::hypot(radius, 0.5 * length);
  impl->setLocalExtents();
  return Shape(impl);
}

Shape Shape::convex(const Eigen::Ref<const Eigen::Matrix3Xd>& points) {
  if (!points.allFinite()) throw std::invalid_argument("convex shape: NaN or infinite point");
  const TriangleMesh hull = convexHull(points);  // throws for flat or < 4 points
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>();
  for (Eigen::Index i = 0; i < hull.vertices.cols(); ++i) vertices->push_back(hull.vertices.col(i));
  auto faces = std::make_shared<std::vector<int>>();
  for (Eigen::Index t = 0; t < hull.triangles.cols(); ++t) {
    faces->push_back(3);
    for (int k = 0; k < 3; ++k) faces->push_back(hull.triangles(k, t));
  }
  auto impl = std::make_shared<Impl>();
  impl->type = Type::Convex;
  impl->primitive = std::make_shared<fcl::Convexd>(
      vertices, static_cast<int>(hull.triangles.cols()), faces);
  impl->bounding_radius = hull.vertices.colwise().norm().maxCoeff();
  impl->triangle_mesh = hull;
  impl->polytope = internal::ConvexPolytope(hull);
  impl->fitCapsule();
  const Eigen::Vector3d mean = hull.vertices.rowwise().mean();
  const Eigen::Matrix3Xd centred = hull.vertices.colwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> principal(centred * centred.transpose());
  for (const Eigen::Matrix3d& axes :
       {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), principal.eigenvectors()}) {
    const Eigen::Matrix3Xd local = axes.transpose() * hull.vertices;
    const Eigen::Vector3d lo = local.rowwise().minCoeff(), hi = local.rowwise().maxCoeff();
    if (impl->box_half.prod() > 0 && (hi - lo).prod() >= 8 * impl->box_half.prod()) continue;
    impl->box_axes = axes;
    impl->box_centre = axes * (0.5 * (lo + hi));
    impl->box_half = 0.5 * (hi - lo);
  }
  const Eigen::Vector3d& inside = mean;
  impl->face_normals.resize(3, hull.triangles.cols());
  impl->face_offsets.resize(hull.triangles.cols());
  for (Eigen::Index t = 0; t < hull.triangles.cols(); ++t) {
    const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t));
    Eigen::Vector3d n = (hull.vertices.col(hull.triangles(1, t)) - a)
                            .cross(hull.vertices.col(hull.triangles(2, t)) - a)
                            .normalized();
    if (n.dot(inside - a) > 0) n = -n;
    impl->face_normals.col(t) = n;
    impl->face_offsets[t] = n.dot(a);
  }
  // The mean is inside the hull: from it along d to the nearest face plane ahead.
  const auto boundary = [&](const Eigen::Vector3d& d) {
    double t = std::numeric_limits<double>::infinity();
    for (Eigen::Index f = 0; f < impl->face_normals.cols(); ++f)
      if (const double a = impl->face_normals.col(f).dot(d); a > 0)
        t = std::min(t, (impl->face_offsets[f] - impl->face_normals.col(f).dot(mean)) / a);
    return std::isfinite(t) ? Eigen::Vector3d(mean + t * d) : mean;  // (bounded: always finite)
  };
  for (int k = 0; k < 3; ++k)
    impl->chords[static_cast<std::size_t>(k)] = {boundary(-principal.eigenvectors().col(k)),
                                                 boundary(principal.eigenvectors().col(k))};
  std::stable_sort(impl->chords.begin(), impl->chords.end(), [](const auto& a, const auto& b) {
    return (a.second - a.first).squaredNorm() > (b.second - b.first).squaredNorm();
  });
  impl->setLocalExtents();
  return Shape(impl);
}

Shape Shape::mesh(const TriangleMesh& mesh) {
  validateMesh(mesh, "mesh shape");
  auto impl = std::make_shared<Impl>();
  impl->type = Type::Mesh;
  impl->mesh.obbrss = buildModel<fcl::OBBRSSd>(mesh);
  impl->mesh.rss = buildModel<fcl::RSSd>(mesh);
  impl->mesh.obb = buildModel<fcl::OBBd>(mesh);
  impl->bounding_radius = mesh.vertices.colwise().norm().maxCoeff();
  impl->triangle_mesh = mesh;
  impl->fitCapsule();
  impl->setLocalExtents();
  return Shape(impl);
}

Shape::Type Shape::type() const { return impl_->type; }
double Shape::boundingRadius() const { return impl_->bounding_radius; }
double Shape::support(const Eigen::Vector3d& d) const { return impl_->support(d); }

const char* Shape::typeName() const {
  switch (impl_->type) {
    case Type::Box: return "box";
    case Type::Sphere: return "sphere";
    case Type::Capsule: return "capsule";
    case Type::Cylinder: return "cylinder";
    case Type::Convex: return "convex";
    case Type::Mesh: return "mesh";
  }
  return "?";
}

Eigen::Vector3d Shape::boxSize() const { return 2.0 * impl_->half_extents; }
double Shape::radius() const { return impl_->radius; }
double Shape::length() const { return 2.0 * impl_->half_length; }
const TriangleMesh* Shape::triangleMesh() const {
  return impl_->type == Type::Convex || impl_->type == Type::Mesh ? &impl_->triangle_mesh : nullptr;
}

bool Shape::contains(const Eigen::Vector3d& p, double margin) const {
  const Impl& si = *impl_;
  switch (si.type) {
    case Type::Box: return (si.half_extents - p.cwiseAbs()).minCoeff() > margin;
    case Type::Sphere: return p.norm() < si.radius - margin;
    case Type::Capsule:
      return Eigen::Vector3d(p.x(), p.y(), std::max(0.0, std::abs(p.z()) - si.half_length)).norm() < si.radius - margin;
    case Type::Cylinder:
      return std::hypot(p.x(), p.y()) < si.radius - margin && std::abs(p.z()) < si.half_length - margin;
    case Type::Convex:
      // A degenerate hull triangle's zero normal fails the test: no claim then.
      return ((si.face_normals.transpose() * p - si.face_offsets).array() < -margin).all();
    case Type::Mesh: return false;
  }
  return false;
}

Eigen::Vector3d Shape::faceNormalAt(const Eigen::Vector3d& p, double tolerance) const {
  const Impl& si = *impl_;
  if (si.type == Type::Box) {
    const Eigen::Vector3d& h = si.half_extents;
    int on = -1, faces = 0;
    for (int i = 0; i < 3; ++i)
      if (std::abs(std::abs(p[i]) - h[i]) <= tolerance) on = i, ++faces;
    if (faces != 1) return Eigen::Vector3d::Zero();
    for (int j = 0; j < 3; ++j)
      if (j != on && !(std::abs(p[j]) < h[j] - tolerance)) return Eigen::Vector3d::Zero();
    return (p[on] > 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(on);
  }
  if (si.type != Type::Convex) return Eigen::Vector3d::Zero();
  Eigen::Vector3d on = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < si.face_normals.cols(); ++t) {
    if (std::abs(si.face_normals.col(t).dot(p) - si.face_offsets[t]) > tolerance) continue;
    if (on.isZero()) on = si.face_normals.col(t);
    else if ((si.face_normals.col(t) - on).norm() > 1e-9) return Eigen::Vector3d::Zero();
  }
  return on;
}

double support(const Shape& shape, const Eigen::Isometry3d& X, const Eigen::Vector3d& d) {
  return d.dot(X.translation()) + shape.support(X.linear().transpose() * d);
}

// ---------------------------------------------------------------------------------------------
// ObjectProximity

namespace {

Eigen::Vector3d vertex(const TriangleMesh& mesh, int triangle, int k) {
  return mesh.vertices.col(mesh.triangles(k, triangle));
}

// Calls f with the shape's concrete FCL primitive (every type but Mesh).
template <class F>
bool withFclShape(const Shape::Impl& si, F&& f) {
  switch (si.type) {
    case Shape::Type::Box: return f(static_cast<const fcl::Boxd&>(*si.primitive));
    case Shape::Type::Sphere: return f(static_cast<const fcl::Sphered&>(*si.primitive));
    case Shape::Type::Capsule: return f(static_cast<const fcl::Capsuled&>(*si.primitive));
    case Shape::Type::Cylinder: return f(static_cast<const fcl::Cylinderd&>(*si.primitive));
    case Shape::Type::Convex: return f(static_cast<const fcl::Convexd&>(*si.primitive));
    case Shape::Type::Mesh: break;
  }
  throw std::logic_error("withFclShape: mesh shapes go through FCL's BVH");
}

// The extent of the shape rotated by R (its frame's origin fixed) along the object frame's axes:
// hulls by ConvexPolytope::least along the six directions (the vectorised scan up to kScanBelow
// vertices, descent to the extreme vertices above: a few dozen visited instead of a Franka palm's
// 102), meshes in one pass over their vertices (R v), others by their support function.
void rotatedExtent(const Shape::Impl& si, const Eigen::Matrix3d& R, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  if (si.type == Shape::Type::Convex) {
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = R.row(i).transpose();
      lo[i] = si.polytope.least(d);
      hi[i] = -si.polytope.least(-d);
    }
    return;
  }
  if (si.type == Shape::Type::Mesh) {
    const Eigen::Matrix3Xd& V = si.triangle_mesh.vertices;
    lo = hi = R * V.col(0);
    for (Eigen::Index j = 1; j < V.cols(); ++j) {
      const Eigen::Vector3d p = R * V.col(j);
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    return;
  }
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d d_shape = R.row(i).transpose();
    hi[i] = si.support(d_shape);
    lo[i] = -si.support(-d_shape);
  }
}

// A shape placed in the object frame, for separating-axis tests against the tree's boxes and
// triangles: its extent [lo_i, hi_i] along six unit axes (the object frame's and the shape's
// own). The largest gap along them is a lower bound of the Euclidean distance (> 0: disjoint).
struct PlacedShape {
  // Rows: the object frame's axes (identity, so left out of the products), then the shape's.
  Eigen::Matrix3d Rt, abs_Rt;
  Eigen::Matrix<double, 6, 1> lo, hi;

  PlacedShape(const Shape::Impl& si, const Eigen::Isometry3d& X) {
    const Eigen::Matrix3d R = X.linear();
    const Eigen::Vector3d& t = X.translation();
    Rt = R.transpose();
    abs_Rt = Rt.cwiseAbs();
    Eigen::Vector3d vmin, vmax;
    // Large hulls (a palm), placed once per collision test: the object-frame box of their
    // enclosing box (cheaper than six descents, a little looser: the bounds stay sound).
    if (si.type == Shape::Type::Convex && si.polytope.vertices.cols() > internal::ConvexPolytope::kScanBelow) {
      const Eigen::Vector3d centre = R * si.box_centre, half = (R * si.box_axes).cwiseAbs() * si.box_half;
      vmin = centre - half;
      vmax = centre + half;
    } else {
      rotatedExtent(si, R, vmin, vmax);
    }
    hi.head<3>() = t + vmax;
    lo.head<3>() = t + vmin;
    const Eigen::Vector3d c = Rt * t;
    hi.tail<3>() = c + si.local_hi;
    lo.tail<3>() = c + si.local_lo;
  }
  double boxGap(const Eigen::Vector3d& box_lo, const Eigen::Vector3d& box_hi) const {
    return std::max(objectAxesGap(box_lo, box_hi), shapeAxesGap(box_lo, box_hi));
  }
  /// boxGap where it is <= 0 (the box overlaps the shape on all six axes), else some positive
  /// lower bound of it: the object-frame axes alone when they separate (the rotated ones, most
  /// of the cost, then skipped). For overlap tests, not for distance bounds.
  double boxOverlap(const Eigen::Vector3d& box_lo, const Eigen::Vector3d& box_hi) const {
    const double gap = objectAxesGap(box_lo, box_hi);
    return gap > 0 ? gap : std::max(gap, shapeAxesGap(box_lo, box_hi));
  }
  double objectAxesGap(const Eigen::Vector3d& box_lo, const Eigen::Vector3d& box_hi) const {
    return (box_lo - hi.head<3>()).cwiseMax(lo.head<3>() - box_hi).maxCoeff();
  }
  double shapeAxesGap(const Eigen::Vector3d& box_lo, const Eigen::Vector3d& box_hi) const {
    const Eigen::Vector3d centre = 0.5 * (box_lo + box_hi), half = 0.5 * (box_hi - box_lo);
    const Eigen::Vector3d c = Rt * centre, r = abs_Rt * half;
    return ((c - r) - hi.tail<3>()).cwiseMax(lo.tail<3>() - (c + r)).maxCoeff();
  }
  double triangleGap(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                     const Eigen::Vector3d& e2) const {
    const Eigen::Vector3d w1 = v0 + e1, w2 = v0 + e2;
    const Eigen::Vector3d p0 = Rt * v0, p1 = p0 + Rt * e1, p2 = p0 + Rt * e2;
    return std::max((v0.cwiseMin(w1).cwiseMin(w2) - hi.head<3>()).cwiseMax(lo.head<3>() - v0.cwiseMax(w1).cwiseMax(w2)).maxCoeff(),
                    (p0.cwiseMin(p1).cwiseMin(p2) - hi.tail<3>()).cwiseMax(lo.tail<3>() - p0.cwiseMax(p1).cwiseMax(p2)).maxCoeff());
  }
};

// Shapes with a core point or segment and a radius: the closed-form distances below.
bool isRound(Shape::Type type) {
  return type == Shape::Type::Sphere || type == Shape::Type::Capsule || type == Shape::Type::Cylinder;
}

// The core segment of a placed round shape (a sphere's: one point twice), object frame.
std::pair<Eigen::Vector3d, Eigen::Vector3d> coreSegment(const Shape::Impl& si, const Eigen::Isometry3d& X) {
  const Eigen::Vector3d axis = si.half_length * X.linear().col(2);
  return {X.translation() - axis, X.translation() + axis};
}

// The triangle's first vertex and its two edges from it, as the tree's leaves pass them.
template <class F>
auto withTriangle(const TriangleMesh& mesh, int t, F&& f) {
  const Eigen::Vector3d v0 = vertex(mesh, t, 0);
  return f(v0, Eigen::Vector3d(vertex(mesh, t, 1) - v0), Eigen::Vector3d(vertex(mesh, t, 2) - v0));
}

// Exact distance from a placed sphere, capsule or cylinder to one triangle, in closed form
// instead of GJK (which converges slowly on round shapes: up to 5e-5 m long of the distance, and
// it once missed a 3 um overlap of a capsule):
// - spheres, capsules: the closest points of the core point or segment and the triangle, less
//   the radius;
// - cylinders: the same for the capsule of the cylinder's axis and radius, which holds the
//   cylinder and touches it along its side: exact when the segment's closest point is inside the
//   segment (the shortest line is then perpendicular to the axis and meets the side) or the
//   line is perpendicular to the axis anyway (an axis parallel to a face); otherwise (a cap or
//   the rim nearest) a lower bound only.
// For round shapes only (isRound). operator() returns false where that does not settle it (the
// caller uses GJK), with `lower` a lower bound of the distance; the distance it returns is <= 0 when a
// sphere or capsule intersects the triangle. Boxes and hulls: measured slower than
// GJK when their cheap exact cases (a face over a vertex, a vertex over a face) are tried
// first, since most triangles near a pad are neither.
class RoundTriangleDistance {
 public:
  RoundTriangleDistance(const Shape::Impl& si, const Eigen::Isometry3d& X) : si_(si) {
    std::tie(seg0_, seg1_) = coreSegment(si, X);
  }

  bool operator()(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                  double& lower, double& distance, Eigen::Vector3d& on_shape,
                  Eigen::Vector3d& on_triangle) const {
    double s;
    Eigen::Vector3d p, q;
    const double d = std::sqrt(internal::closestOnSegmentTriangle(seg0_, seg1_, v0, e1, e2, s, p, q));
    lower = d - si_.radius;
    // Spheres and capsules: exact, also when <= 0 (they intersect; GJK can miss a shallow
    // intersection of round shapes).
    // A cylinder's segment end is nearest where the shortest line, perpendicular to the axis
    // (to 1e-9 rad: the point it meets is off the rim by r 1e-18), meets the rim.
    if (si_.type == Shape::Type::Cylinder &&
        (!(lower > 0) || (!(s > 0 && s < 1) &&
                          !(std::abs((q - p).dot(seg1_ - seg0_)) <= 1e-9 * d * (seg1_ - seg0_).norm()))))
      return false;
    distance = lower;
    on_triangle = q;
    on_shape = d > 0 ? Eigen::Vector3d(p + si_.radius / d * (q - p)) : q;
    return true;
  }

 private:
  const Shape::Impl& si_;
  Eigen::Vector3d seg0_, seg1_;
};

}  // namespace


struct ObjectProximity::Impl {
  TriangleMesh mesh;
  ProximityOptions options;
  mutable BvhSet models;  // FCL's BVHs of the object, each built on first use
  mutable std::once_flag built[3];
  internal::TriangleBvh rays;
  Eigen::Vector3d lo, hi;  // the vertices' bounding box

  Impl(const TriangleMesh& m, const ProximityOptions& o) : mesh(m), options(o), rays(m) {
    std::tie(lo, hi) = boundingBox(m);
  }
  const fcl::CollisionGeometryd* fclModel(BvType bv) const;
  // FCL's BVH answers this shape's queries (mesh shapes, or the FCL reference asked for).
  bool useFcl(const Shape& shape) const {
    return options.object_tree == ObjectTree::Fcl || shape.type() == Shape::Type::Mesh;
  }
  // Contact triangles (index, contact point) of the shape at X, at most max_contacts.
  std::vector<std::pair<int, Eigen::Vector3d>> contacts(const Shape& shape,
                                                        const Eigen::Isometry3d& X,
                                                        std::size_t max_contacts) const;
  // Unsigned distance (FCL's conventions: -1 or 0 when touching within GJK's tolerance, the
  // nearest points then unset), the object triangle, the nearest points as FCL returns them.
  /// `hint`: as distance()'s (a triangle to measure first; out: the nearest), or nullptr.
  fcl::DistanceResultd rawDistance(const Shape& shape, const Eigen::Isometry3d& X, int* hint = nullptr) const;
};

ObjectProximity::ObjectProximity(const TriangleMesh& mesh, const ProximityOptions& options) {
  validateMesh(mesh, "object");
  if (options.distance_bv == BvType::OBB)
    throw std::invalid_argument("distance_bv: OBB does not support distance queries in FCL; "
                                "use OBBRSS or RSS");
  impl_ = std::make_unique<Impl>(mesh, options);
}

const fcl::CollisionGeometryd* ObjectProximity::Impl::fclModel(BvType bv) const {
  std::call_once(built[static_cast<int>(bv)], [&] {
    switch (bv) {
      case BvType::OBBRSS: models.obbrss = buildModel<fcl::OBBRSSd>(mesh); break;
      case BvType::RSS: models.rss = buildModel<fcl::RSSd>(mesh); break;
      case BvType::OBB: models.obb = buildModel<fcl::OBBd>(mesh); break;
    }
  });
  return models.get(bv);
}

ObjectProximity::~ObjectProximity() = default;
ObjectProximity::ObjectProximity(ObjectProximity&&) noexcept = default;
ObjectProximity& ObjectProximity::operator=(ObjectProximity&&) noexcept = default;

const TriangleMesh& ObjectProximity::mesh() const { return impl_->mesh; }
const Eigen::Matrix3Xd& ObjectProximity::faceNormals() const { return impl_->rays.faceNormals(); }

Eigen::Vector3d ObjectProximity::meanNormalNear(const Eigen::Vector3d& p, double radius) const {
  const TriangleMesh& m = impl_->mesh;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  impl_->rays.near(p, radius, [&](int t) {
    const Eigen::Vector3d a = m.vertices.col(m.triangles(0, t));
    sum += (m.vertices.col(m.triangles(1, t)) - a).cross(m.vertices.col(m.triangles(2, t)) - a);
  });
  const double len = sum.norm();
  return len > 0 ? Eigen::Vector3d(sum / len) : Eigen::Vector3d::Zero();
}

bool ObjectProximity::collides(const Shape& shape, const Eigen::Isometry3d& X_object_shape) const {
  if (impl_->useFcl(shape)) {
    const BvType bv = impl_->options.collision_bv;
    fcl::CollisionRequestd request;
    fcl::CollisionResultd result;
    fcl::collide(impl_->fclModel(bv), fcl::Transform3d::Identity(), shape.impl().geometry(bv),
                 X_object_shape, request, result);
    return result.isCollision();
  }
  const Shape::Impl& si = shape.impl();
  if (isRound(si.type)) {
    // The core segment (a sphere's point) farther than the radius from every triangle: the
    // capsule of that radius, which holds the shape, touches nothing (the search prunes at the
    // radius, so a clear shape costs little). Otherwise the per-triangle test below decides.
    const auto [a, b] = coreSegment(si, X_object_shape);
    if (impl_->rays.segmentDistance(a, b, si.radius) >= si.radius) return false;
  }
  const bool convex = si.type == Shape::Type::Convex;
  // Large hulls (a palm: the open-hand check's costliest shape, colliding half the time): the
  // surface crossing a chord settles it with three ray casts (3 in 4 of a Franka palm's
  // collisions on the mustard bottle) before the per-triangle tests.
  if (convex && si.polytope.vertices.cols() > internal::ConvexPolytope::kScanBelow)
    for (const auto& [p0, p1] : si.chords) {
      const Eigen::Vector3d a = X_object_shape * p0, b = X_object_shape * p1;
      const double len = (b - a).norm();
      if (len > 0 && impl_->rays.crosses(a, (b - a) / len, len)) return true;
    }
  const PlacedShape placed(si, X_object_shape);
  const fcl::detail::GJKSolver_libccd<double> solver;
  const Eigen::Matrix3d Rt = X_object_shape.linear().transpose();
  const Eigen::Vector3d c = X_object_shape.translation();
  bool hit = false;
  // Convex shapes: the last triangle's separating plane (a node wholly behind it holds no
  // triangle the hull touches).
  internal::SeparatingAxis axis(si.polytope, X_object_shape.linear(), c);
  // The nodes the shape's box overlaps most first (where a touching triangle is likeliest: a
  // collision is found after fewer narrow-phase tests); `open` drops to -inf at a hit, which
  // ends the search.
  double open = 0.0;
  impl_->rays.nearest(
      open, -std::numeric_limits<double>::infinity(),
      [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
        const double gap = placed.boxOverlap(lo, hi);
        return gap <= 0 && !(convex && axis.separatesBox(lo, hi, kConvexSweepTolerance))
                   ? gap
                   : std::numeric_limits<double>::infinity();
      },
      [&](int t, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
        if (hit || placed.triangleGap(v0, e1, e2) > 0) return;
        if (convex) {
          // The GJK of the convex sweep, held at the start (libccd's is several times slower),
          // after the previous triangle's separating plane.
          if (axis.separates(Eigen::Vector3d::Zero(), v0, e1, e2, 0.0, kConvexSweepTolerance)) return;
          hit = internal::convexTouchesTriangle(si.polytope, Rt * (v0 - c), Rt * e1, Rt * e2,
                                                kConvexSweepTolerance, axis.slot());
        } else if (si.type == Shape::Type::Box) {
          // Separating axes, exact (a sweep of zero length: the 13 axes at the start), in place
          // of libccd's GJK (2.5x the instructions per triangle).
          double s;
          hit = internal::sweepBoxTriangle(si.half_extents, Eigen::Vector3d::UnitX(), Rt * (v0 - c),
                                           Rt * e1, Rt * e2, 0.0, s);
        } else {
          hit = withFclShape(si, [&](const auto& fs) {
            return solver.shapeTriangleIntersect(fs, X_object_shape, vertex(impl_->mesh, t, 0),
                                                 vertex(impl_->mesh, t, 1), vertex(impl_->mesh, t, 2),
                                                 fcl::Transform3d::Identity(), nullptr, nullptr,
                                                 nullptr);
          });
        }
        if (hit) open = -std::numeric_limits<double>::infinity();
      });
  return hit;
}

std::vector<std::pair<int, Eigen::Vector3d>> ObjectProximity::Impl::contacts(
    const Shape& shape, const Eigen::Isometry3d& X, std::size_t max_contacts) const {
  std::vector<std::pair<int, Eigen::Vector3d>> out;
  if (useFcl(shape)) {
    const BvType bv = options.collision_bv;
    fcl::CollisionRequestd request(max_contacts, true);
    fcl::CollisionResultd result;
    fcl::collide(fclModel(bv), fcl::Transform3d::Identity(), shape.impl().geometry(bv), X,
                 request, result);
    for (std::size_t i = 0; i < result.numContacts(); ++i) {
      const fcl::Contactd& c = result.getContact(i);
      if (c.b1 >= 0 && c.b1 < mesh.triangles.cols()) out.emplace_back(c.b1, c.pos);
    }
    return out;
  }
  const Shape::Impl& si = shape.impl();
  const PlacedShape placed(si, X);
  const fcl::detail::GJKSolver_libccd<double> solver;
  rays.overlapping(
      [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { return placed.boxOverlap(lo, hi) <= 0; },
      [&](int t, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
        if (placed.triangleGap(v0, e1, e2) > 0) return false;
        Eigen::Vector3d p;
        double depth;
        Eigen::Vector3d normal;
        if (withFclShape(si, [&](const auto& fs) {
              return solver.shapeTriangleIntersect(fs, X, vertex(mesh, t, 0), vertex(mesh, t, 1),
                                                   vertex(mesh, t, 2), fcl::Transform3d::Identity(),
                                                   &p, &depth, &normal);
            }))
          out.emplace_back(t, p);
        return out.size() >= max_contacts;
      });
  return out;
}

// FCL 0.7 finds the contact triangles but reports penetration depth 0 for mesh-vs-shape pairs.
// The depth is computed here instead: for each contact triangle (plane n . x = n . a, n the
// outward face normal), how far the shape reaches past that plane, n . a + h_shape(-n) with h the
// support function; the largest over the contacts. This is exact for a face contact and an upper
// bound near edges and corners (where the shape could also escape sideways).
PenetrationResult ObjectProximity::penetration(const Shape& shape,
                                               const Eigen::Isometry3d& X_object_shape,
                                               int max_contacts) const {
  const auto contacts =
      impl_->contacts(shape, X_object_shape, static_cast<std::size_t>(std::max(1, max_contacts)));
  PenetrationResult out;
  out.colliding = !contacts.empty();
  out.contacts = static_cast<int>(contacts.size());
  const Eigen::Matrix3Xd& normals = impl_->rays.faceNormals();
  const Eigen::Matrix3d R_shape_object = X_object_shape.linear().transpose();
  double best = -std::numeric_limits<double>::infinity();
  for (const auto& [t, pos] : contacts) {
    const Eigen::Vector3d n = normals.col(t);
    const Eigen::Vector3d a = impl_->mesh.vertices.col(impl_->mesh.triangles(0, t));
    // min over the shape of n . x = n . p_shape - h(-n), in the object frame.
    const double lowest =
        n.dot(X_object_shape.translation()) - shape.impl().support(R_shape_object * -n);
    const double depth = n.dot(a) - lowest;
    if (depth > best) {
      best = depth;
      out.depth = std::max(0.0, depth);
      out.p_object_contact = pos;
      out.normal_object = n;
      out.triangle = t;
    }
  }
  return out;
}

fcl::DistanceResultd ObjectProximity::Impl::rawDistance(const Shape& shape,
                                                        const Eigen::Isometry3d& X, int* hint) const {
  fcl::DistanceResultd result;
  if (useFcl(shape)) {
    const BvType bv = options.distance_bv;
    fcl::DistanceRequestd request(true);
    // FCL's own GJK is ~20 % faster than libccd here; abs_err lets the BVH traversal prune
    // bounding volumes that cannot improve the distance by more than the tolerance.
    request.gjk_solver_type = fcl::GST_INDEP;
    request.abs_err = options.distance_tolerance;
    fcl::distance(fclModel(bv), fcl::Transform3d::Identity(), shape.impl().geometry(bv), X,
                  request, result);
    return result;
  }
  // Nearest first on the AABB tree; a box (or triangle) is pruned when its separating-axis
  // gap to the shape, a lower bound of their distance, cannot improve the best by more than the
  // tolerance. Per triangle: convex shapes the library's GJK (convex_sweep), round shapes their
  // closed form where it applies, else FCL's GJK (the solver and tolerance fcl::distance uses
  // above).
  const Shape::Impl& si = shape.impl();
  const PlacedShape placed(si, X);
  const bool round = isRound(si.type);
  const RoundTriangleDistance exact(si, X);
  if (round) {
    // The core segment's nearest triangle (segment-mesh distance on the tree) is the shape's
    // for spheres and capsules, and for a cylinder whose side is nearest there (the capsule that
    // holds it touches it there): the closed form on that one triangle is the result. Else (a
    // cylinder's cap or rim nearest) the search below.
    const auto [a, b] = coreSegment(si, X);
    int t = hint ? *hint : -1;
    rays.segmentDistance(a, b, std::numeric_limits<double>::infinity(), nullptr, &t);
    double lower, d;
    Eigen::Vector3d on_shape, on_triangle;
    if (t >= 0 && withTriangle(mesh, t, [&](const auto& v0, const auto& e1, const auto& e2) {
          return exact(v0, e1, e2, lower, d, on_shape, on_triangle);
        })) {
      result.min_distance = d;
      result.b1 = t;
      result.nearest_points[0] = on_triangle;
      result.nearest_points[1] = on_shape;
      if (hint) *hint = t;
      return result;
    }
  }
  fcl::detail::GJKSolver_indep<double> solver;
  solver.gjk_tolerance = fcl::DistanceRequestd().distance_tolerance;
  const Eigen::Matrix3d R = X.linear(), Rt = R.transpose();
  const Eigen::Vector3d c = X.translation();
  const double tol = options.distance_tolerance;
  double best = std::numeric_limits<double>::infinity();
  auto test = [&](int t, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
    if (std::max(0.0, placed.triangleGap(v0, e1, e2)) + tol > best) return;
    double d = -1, lower = -std::numeric_limits<double>::infinity();
    Eigen::Vector3d on_shape, on_triangle;
    if (si.type == Shape::Type::Convex) {
      // The GJK of the convex sweep, in the shape's frame (its nearest point stays there, as
      // FCL's does), stopped once its lower bound shows the triangle no nearer than the best
      // (~60 triangles pass the separating-axis gaps per query of an Allegro link near a scan).
      d = internal::convexTriangleDistance(si.polytope, Rt * (v0 - c), Rt * e1,
                                           Rt * e2, on_shape, on_triangle, best);
      on_triangle = c + R * on_triangle;
    } else if (!round || !exact(v0, e1, e2, lower, d, on_shape, on_triangle)) {
      if (std::max(0.0, lower) + tol > best) return;
      withFclShape(si, [&](const auto& fs) {
        return solver.shapeTriangleDistance(fs, X, vertex(mesh, t, 0), vertex(mesh, t, 1),
                                            vertex(mesh, t, 2), fcl::Transform3d::Identity(), &d,
                                            &on_shape, &on_triangle);
      });
    }
    if (d < best) {
      best = d;
      result.min_distance = d;
      result.b1 = t;
      result.nearest_points[0] = on_triangle;
      result.nearest_points[1] = on_shape;
    }
  };
  // The hint's triangle first: the search then prunes from its start.
  if (hint && *hint >= 0 && *hint < rays.triangleCount())
    withTriangle(mesh, *hint, [&](const auto& v0, const auto& e1, const auto& e2) { test(*hint, v0, e1, e2); });
  rays.nearest(
      best, 0.0,
      [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
        return std::max(0.0, placed.boxGap(lo, hi)) + tol;
      },
      test);
  if (hint && result.b1 >= 0) *hint = static_cast<int>(result.b1);
  return result;
}

DistanceResult ObjectProximity::distance(const Shape& shape,
                                         const Eigen::Isometry3d& X_object_shape, int* hint) const {
  DistanceResult out;
  // Round and convex shapes on the own tree: the distance search stops at the first triangle
  // the shape touches (the closed form of round shapes, a lower bound where GJK takes over, is
  // <= 0 there; the convex GJK is 0), so a positive result is the distance of disjoint shapes,
  // without a collision query.
  const Shape::Type type = shape.type();
  std::optional<fcl::DistanceResultd> separated;
  if (!impl_->useFcl(shape) && (isRound(type) || type == Shape::Type::Convex)) {
    separated = impl_->rawDistance(shape, X_object_shape, hint);
    if (!(separated->min_distance > 0)) separated.reset();
  }
  // Otherwise collision first: FCL's distance traversal is unsigned and slow when the shapes
  // intersect (it cannot prune), while the collision query stops early.
  const PenetrationResult pen = separated ? PenetrationResult{} : penetration(shape, X_object_shape, 4);
  if (pen.colliding) {
    out.colliding = true;
    out.distance = -pen.depth;
    out.p_object_on_object = pen.p_object_contact;
    out.p_object_on_shape = pen.p_object_contact;
    out.triangle = pen.triangle;
    return out;
  }
  const fcl::DistanceResultd result = separated ? *separated : impl_->rawDistance(shape, X_object_shape, hint);
  out.distance = std::max(0.0, result.min_distance);
  out.p_object_on_object = result.nearest_points[0];
  if (result.b1 >= 0 && result.b1 < impl_->mesh.triangles.cols()) out.triangle = result.b1;
  // FCL 0.7 returns the shape's nearest point in the shape frame for BVH-vs-primitive pairs and
  // in the object frame for BVH-vs-BVH (and for spheres): take whichever is consistent with the
  // distance.
  auto shapePoint = [](const fcl::DistanceResultd& r, const Eigen::Isometry3d& X) {
    const Eigen::Vector3d local = X * r.nearest_points[1], world = r.nearest_points[1];
    const double d = std::max(0.0, r.min_distance);
    return std::abs((local - r.nearest_points[0]).norm() - d) <=
                   std::abs((world - r.nearest_points[0]).norm() - d)
               ? local
               : world;
  };
  out.p_object_on_shape = shapePoint(result, X_object_shape);
  // Touching within FCL's GJK tolerance (distance reported 0 or -1, no penetration): FCL 0.7
  // leaves the nearest points unset. Measure again 10 um off the touched triangle (clear of that
  // tolerance) and move the shape's point back.
  if (!(result.min_distance > 0.0) && out.triangle >= 0) {
    constexpr double kLift = 1e-5;
    const Eigen::Vector3d n = impl_->rays.faceNormals().col(out.triangle);
    Eigen::Isometry3d lifted = X_object_shape;
    lifted.translation() += kLift * n;
    const fcl::DistanceResultd again = impl_->rawDistance(shape, lifted);
    out.p_object_on_object = again.nearest_points[0];
    out.p_object_on_shape = shapePoint(again, lifted) - kLift * n;
  }
  return out;
}

double ObjectProximity::distanceLowerBound(const Shape& shape,
                                          const Eigen::Isometry3d& X_object_shape,
                                          double cap, bool* exact, int* hint) const {
  if (exact) *exact = false;
  const Shape::Impl& si = shape.impl();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::Zero();  // shape frame
  double radius = si.bounding_radius;
  switch (si.type) {
    case Shape::Type::Sphere: radius = si.radius; break;
    case Shape::Type::Capsule:
    case Shape::Type::Cylinder:
      axis = Eigen::Vector3d(0, 0, si.half_length);
      radius = si.radius;
      break;
    case Shape::Type::Box: {
      int k;
      si.half_extents.maxCoeff(&k);
      axis[k] = si.half_extents[k];
      radius = std::sqrt(si.half_extents.squaredNorm() - axis[k] * axis[k]);
      break;
    }
    case Shape::Type::Convex:
    case Shape::Type::Mesh:
      centre = 0.5 * (si.capsule_a + si.capsule_b);
      axis = 0.5 * (si.capsule_b - si.capsule_a);
      radius = si.capsule_radius;
      break;
  }
  const Eigen::Vector3d c = X_object_shape * centre, a = X_object_shape.linear() * axis;
  double s = 0;
  const double d = impl_->rays.segmentDistance(c - a, c + a, cap + radius, &s, hint);
  const double capsule = std::max(0.0, d - radius);
  // The capsule is the shape (RoundTriangleDistance: the same closed form as distance()), or
  // holds a cylinder that it touches along the side nearest an inner point of the axis.
  if (exact && capsule > 0 && capsule < cap && !impl_->useFcl(shape))
    *exact = si.type == Shape::Type::Sphere || si.type == Shape::Type::Capsule ||
             (si.type == Shape::Type::Cylinder && s > 0 && s < 1);
  // The capsule is loose for flat shapes (a box pad's half-diagonal against its half-thickness:
  // millimetres), which shortens the advancement's steps and, within kExactDistanceBelow, sends
  // the caller to the exact distance. The separating-axis gap of the shape itself to each
  // triangle (object and shape axes) is a lower bound too, cheap on the same tree: where it is
  // larger it is the bound. Spheres and capsules are their own capsule; meshes go through FCL.
  if (capsule >= cap || si.type == Shape::Type::Sphere || si.type == Shape::Type::Capsule ||
      impl_->useFcl(shape) || (exact && *exact))
    return capsule;
  const PlacedShape placed(si, X_object_shape);
  // Only a gap above the capsule's (and above kExactDistanceBelow) improves on it: the search
  // stops once the best falls to that floor. Pruned at the cap only above the floor, so that a
  // stop there always means "some triangle is nearer than it".
  const double floor = std::max(capsule, kExactDistanceBelow);
  double best = cap > floor ? cap : std::numeric_limits<double>::infinity();
  impl_->rays.nearest(
      best, floor,
      [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { return std::max(0.0, placed.boxGap(lo, hi)); },
      [&](int, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2) {
        best = std::min(best, std::max(0.0, placed.triangleGap(v0, e1, e2)));
      });
  return best > floor ? std::max(capsule, best) : capsule;
}

std::optional<SweepHit> ObjectProximity::sweep(const Shape& shape,
                                               const Eigen::Isometry3d& X_object_shape,
                                               const Eigen::Vector3d& direction_object,
                                               double max_distance, int hint) const {
  const double len = direction_object.norm();
  if (!(len > 0.0) || !std::isfinite(len) || !X_object_shape.matrix().allFinite() ||
      std::isnan(max_distance) || max_distance < 0)
    return std::nullopt;
  const Eigen::Vector3d u = direction_object / len;
  const Eigen::Matrix3Xd& normals = impl_->rays.faceNormals();
  const Shape::Impl& si = shape.impl();
  if (si.type == Shape::Type::Box || si.type == Shape::Type::Convex) {
    // Polytopes, exact. Boxes: separating axes per triangle. Convex shapes: per triangle the
    // last separating plane, then the sweep of their enclosing box on its 4 face axes (it
    // reaches every triangle no later than the shape: a triangle it misses within the best so
    // far is skipped, and its contact is a lower bound), then the hull's face axes and the
    // triangle's normal (FaceSweep: most contacts and misses), then, for what they leave open,
    // the GJK ray cast from their lower bound.
    const bool box = si.type == Shape::Type::Box;
    const Eigen::Matrix3d R = X_object_shape.linear();
    const Eigen::Matrix3d Rt = R.transpose();
    const Eigen::Vector3d c = X_object_shape.translation();
    const Eigen::Vector3d u_shape = Rt * u;
    // The box swept first: the shape itself, or the convex shape's enclosing one.
    const Eigen::Vector3d& h = box ? si.half_extents : si.box_half;
    const Eigen::Matrix3d Rb = box ? R : Eigen::Matrix3d(R * si.box_axes);
    const Eigen::Matrix3d Rbt = Rb.transpose();
    const Eigen::Vector3d cb = box ? c : Eigen::Vector3d(c + R * si.box_centre);
    const Eigen::Vector3d u_box = Rbt * u;
    internal::SeparatingAxis axis(si.polytope, R, c);  // convex shapes: the last triangle's separating plane
    std::optional<internal::FaceSweep> faces;  // convex shapes: their face axes along the sweep
    if (!box) faces.emplace(si.polytope, si.face_normals, si.face_offsets, u_shape, kConvexSweepTolerance);
    // The shape's axis-aligned box (a hull's: its vertices', tighter than its enclosing box's
    // when tilted), widened by a relative 1e-12 against their rounding.
    Eigen::Vector3d lo, hi;
    rotatedExtent(si, R, lo, hi);
    const Eigen::Vector3d pad = Eigen::Vector3d::Constant(1e-12 * (lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff()));
    lo += c - pad;
    hi += c + pad;
    const auto hit = impl_->rays.firstSweptBox(
        cb, Rb, h, lo, hi, u, max_distance, hint,
        [&](int, const Eigen::Vector3d& v0, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
            double best, double& t) {
          if (box) return internal::sweepBoxTriangle(h, u_box, Rbt * (v0 - cb), Rbt * e1, Rbt * e2, best, t);
          if (axis.separates(u, v0, e1, e2, best, kConvexSweepTolerance)) return false;
          if (!internal::sweepBoxTriangle(h, u_box, Rbt * (v0 - cb), Rbt * e1, Rbt * e2, best, t, true))
            return false;
          const Eigen::Vector3d a = Rt * (v0 - c), b1 = Rt * e1, b2 = Rt * e2;
          switch (faces->classify(a, b1, b2, best, t, axis.slot())) {  // t: the box's bound in, theirs out
            case internal::FaceSweep::Result::kContact: return t <= best;
            case internal::FaceSweep::Result::kNone: return false;
            case internal::FaceSweep::Result::kUnknown: break;
          }
          switch (faces->edges(a, b1, b2, best, t)) {  // t: classify's bound in, the contact out
            case internal::FaceSweep::Result::kContact: return t <= best;
            case internal::FaceSweep::Result::kNone: return false;
            case internal::FaceSweep::Result::kUnknown: break;
          }
          return internal::sweepConvexTriangle(si.polytope, u_shape, a, b1, b2,
                                               t, best, kConvexSweepTolerance, t, axis.slot());
        });
    if (!hit) return std::nullopt;
    SweepHit out;
    out.distance = hit->first;
    out.triangle = hit->second;
    out.n_object = normals.col(hit->second);
    const TriangleMesh& m = impl_->mesh;
    const Eigen::Vector3d v0 = m.vertices.col(m.triangles(0, hit->second));
    const Eigen::Vector3d a = Rt * (v0 - c);
    const Eigen::Vector3d e1 = Rt * (m.vertices.col(m.triangles(1, hit->second)) - v0);
    const Eigen::Vector3d e2 = Rt * (m.vertices.col(m.triangles(2, hit->second)) - v0);
    const Eigen::Vector3d at = out.distance * u_shape;
    // The centre of the patch of the first triangle within 1 um of the shape at the contact (a
    // flat pad on a flat face touches a whole patch; never empty in exact arithmetic; the
    // nearest vertex otherwise).
    Eigen::Vector3d p_shape;
    if (!(box ? internal::boxTrianglePatch(h, at, a, e1, e2, 1e-6, p_shape)
              : internal::polytopeTrianglePatch(si.face_normals, si.face_offsets, at, a, e1, e2,
                                                1e-6, p_shape))) {
      p_shape = a;
      for (const Eigen::Vector3d& v : {Eigen::Vector3d(a + e1), Eigen::Vector3d(a + e2)})
        if ((v - at).norm() < (p_shape - at).norm()) p_shape = v;
    }
    out.p_object_contact = c + R * p_shape;
    return out;
  }
  // Conservative advancement: moving by less than the distance cannot reach the surface. Far
  // from it the cheap enclosing-capsule bound sets the step, within kExactDistanceBelow FCL's.
  // A grazing motion that has not come within the tolerance after 200 steps stops where it is.
  Eigen::Isometry3d X = X_object_shape;
  double s = 0.0;
  for (int it = 0;; ++it) {
    X.translation() = X_object_shape.translation() + s * u;
    const double bound = distanceLowerBound(shape, X, std::numeric_limits<double>::infinity(), nullptr, &hint);
    if (bound > kExactDistanceBelow && it < 200) {
      s += bound - 0.5 * kSweepTolerance;
      if (s > max_distance) return std::nullopt;
      continue;
    }
    const DistanceResult r = distance(shape, X);
    if (r.colliding || r.distance <= kSweepTolerance || it == 200) {
      SweepHit out;
      out.distance = s;
      out.p_object_contact = r.p_object_on_object;
      out.triangle = r.triangle;
      out.n_object = r.triangle >= 0 ? Eigen::Vector3d(normals.col(r.triangle)) : Eigen::Vector3d(-u);
      return out;
    }
    s += r.distance - 0.5 * kSweepTolerance;
    if (s > max_distance) return std::nullopt;
  }
}

std::optional<RayHit> ObjectProximity::raycast(const Eigen::Vector3d& p_object_origin,
                                               const Eigen::Vector3d& direction_object,
                                               double max_distance) const {
  const double len = direction_object.norm();
  if (!(len > 0.0) || !std::isfinite(len) || !p_object_origin.allFinite() ||
      std::isnan(max_distance) || max_distance < 0)
    return std::nullopt;
  const Eigen::Vector3d d = direction_object / len;
  const auto hit = impl_->rays.first(p_object_origin, d, max_distance);
  if (!hit) return std::nullopt;
  RayHit out;
  out.distance = hit->t;
  out.p_object_hit = p_object_origin + hit->t * d;
  out.n_object_hit = impl_->rays.faceNormals().col(hit->triangle);
  out.triangle = hit->triangle;
  out.entering = hit->dot < 0.0;
  return out;
}

std::optional<RayHit> raycastAllTriangles(const TriangleMesh& mesh,
                                          const Eigen::Vector3d& p_object_origin,
                                          const Eigen::Vector3d& direction_object,
                                          double max_distance) {
  const double len = direction_object.norm();
  if (!(len > 0.0) || !std::isfinite(len) || !p_object_origin.allFinite() ||
      std::isnan(max_distance) || max_distance < 0)
    return std::nullopt;
  const Eigen::Vector3d d = direction_object / len;
  std::optional<RayHit> best;
  double best_t = max_distance;
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t));
    const Eigen::Vector3d e1 = mesh.vertices.col(mesh.triangles(1, t)) - a;
    const Eigen::Vector3d e2 = mesh.vertices.col(mesh.triangles(2, t)) - a;
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (det == 0.0) continue;
    const Eigen::Vector3d s = p_object_origin - a;
    const double u = s.dot(p) / det;
    if (u < 0.0 || u > 1.0) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    const double hit_t = e2.dot(q) / det;
    if (v < 0.0 || u + v > 1.0 || hit_t < 0.0 || hit_t > best_t) continue;
    best_t = hit_t;
    RayHit hit;
    hit.distance = hit_t;
    hit.p_object_hit = p_object_origin + hit_t * d;
    hit.n_object_hit = e1.cross(e2).normalized();
    hit.triangle = static_cast<int>(t);
    hit.entering = hit.n_object_hit.dot(d) < 0.0;
    best = hit;
  }
  return best;
}

bool ObjectProximity::contains(const Eigen::Vector3d& p_object) const {
  // Majority of three parity votes along skew directions (a ray through an edge or vertex can
  // miscount; three independent rays rarely all do).
  static const Eigen::Vector3d kDirs[3] = {Eigen::Vector3d(0.5377, 0.7131, 0.4497).normalized(),
                                           Eigen::Vector3d(-0.6211, 0.2463, 0.7442).normalized(),
                                           Eigen::Vector3d(0.3119, -0.8627, -0.3981).normalized()};
  // Outside the bounding box: outside (no ray needed; for an open mesh, whose parity can be
  // odd from anywhere, also the right answer).
  if ((p_object.array() < impl_->lo.array()).any() || (p_object.array() > impl_->hi.array()).any())
    return false;
  // Each ray along the half of its line that leaves the box sooner (away from the box's
  // centre): for a closed surface either half has the same parity, and the shorter one meets
  // fewer tree nodes.
  const Eigen::Vector3d away = p_object - 0.5 * (impl_->lo + impl_->hi);
  int votes = 0;
  for (int k = 0; k < 3; ++k) {
    int crossings = 0;
    const Eigen::Vector3d d = kDirs[k].dot(away) < 0 ? Eigen::Vector3d(-kDirs[k]) : kDirs[k];
    impl_->rays.all(p_object, d, std::numeric_limits<double>::infinity(),
                    [&](const internal::TriangleBvh::Hit&) { ++crossings; });
    votes += crossings % 2;
    if (k == 1 && votes != 1) break;  // two votes agree: the third cannot change the majority
  }
  return votes >= 2;
}

}  // namespace graspsynth::geometry
