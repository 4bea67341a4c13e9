// Tests of ObjectProximity: closed-form distances, collision, penetration and ray casts, and a
// cross-check of the BVH ray cast against a brute-force loop over all triangles.
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/primitives.hpp"
#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/geometry/sampling.hpp"
#include "graspsynth/geometry/mass_properties.hpp"
#include "convex_sweep.hpp"  // internal: FaceSweep against the GJK ray cast
#include "triangle_bvh.hpp"  // internal: the any-hit ray query against brute force

#include <gtest/gtest.h>

#include "geometry_test_util.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <random>

namespace g = graspsynth::geometry;

namespace {

Eigen::Isometry3d at(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// The pose of a capsule (its axis z) from p0 to p1: at the midpoint, z along p1 - p0 (unrotated
// when they coincide).
Eigen::Isometry3d along(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1) {
  Eigen::Isometry3d X = at(0.5 * (p0 + p1));
  if ((p1 - p0).norm() > 0)
    X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), p1 - p0).toRotationMatrix();
  return X;
}

Eigen::Isometry3d randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q.toRotationMatrix();
  return X;
}

// 0..2: FCL's BVH of that BvType (the reference tree); 3: the library's own AABB tree.
class ProximityBV : public ::testing::TestWithParam<int> {};

g::ProximityOptions treeOptions(int param) {
  g::ProximityOptions options;
  if (param == 3) return options;
  options.object_tree = g::ObjectTree::Fcl;
  options.collision_bv = static_cast<g::BvType>(param);
  options.distance_bv = options.collision_bv == g::BvType::OBB ? g::BvType::OBBRSS : options.collision_bv;
  return options;
}

}  // namespace

// Unit cube object, sphere of radius 0.1 moved along +x: distance = x - 0.5 - 0.1.
TEST_P(ProximityBV, SphereVsCubeDistance) {
  const g::ProximityOptions options = treeOptions(GetParam());
  const g::ObjectProximity object(g::makeBox({1, 1, 1}), options);
  const g::Shape sphere = g::Shape::sphere(0.1);
  for (double x : {0.65, 0.8, 1.5, 3.0}) {
    const Eigen::Vector3d c(x, 0.1, -0.2);
    const g::DistanceResult d = object.distance(sphere, at(c));
    EXPECT_FALSE(d.colliding);
    EXPECT_NEAR(d.distance, x - 0.6, 1e-6) << x;
    EXPECT_TRUE(d.p_object_on_object.isApprox(Eigen::Vector3d(0.5, 0.1, -0.2), 1e-5))
        << d.p_object_on_object.transpose();
    EXPECT_TRUE(d.p_object_on_shape.isApprox(Eigen::Vector3d(x - 0.1, 0.1, -0.2), 1e-5))
        << d.p_object_on_shape.transpose();
    EXPECT_FALSE(object.collides(sphere, at(c)));
  }
  // Diagonal: nearest point is the corner.
  const Eigen::Vector3d c = Eigen::Vector3d::Constant(1.0);
  EXPECT_NEAR(object.distance(sphere, at(c)).distance, std::sqrt(3.0) * 0.5 - 0.1, 1e-6);
}

TEST_P(ProximityBV, CollisionAndPenetration) {
  const g::ProximityOptions options = treeOptions(GetParam());
  const g::ObjectProximity object(g::makeBox({1, 1, 1}), options);
  const g::Shape sphere = g::Shape::sphere(0.1);
  const Eigen::Isometry3d X = at({0.55, 0, 0});  // 5 cm deep into the x+ face
  EXPECT_TRUE(object.collides(sphere, X));
  const g::PenetrationResult pen = object.penetration(sphere, X);
  EXPECT_TRUE(pen.colliding);
  EXPECT_GE(pen.contacts, 1);
  EXPECT_NEAR(pen.depth, 0.05, 1e-6);
  EXPECT_NEAR(std::abs(pen.normal_object.x()), 1.0, 1e-6);
  const g::DistanceResult d = object.distance(sphere, X);
  EXPECT_TRUE(d.colliding);
  EXPECT_NEAR(d.distance, -0.05, 1e-6);
  const g::PenetrationResult none = object.penetration(sphere, at({0.7, 0, 0}));
  EXPECT_FALSE(none.colliding);
  EXPECT_EQ(none.contacts, 0);
}

INSTANTIATE_TEST_SUITE_P(AllTrees, ProximityBV, ::testing::Values(0, 1, 2, 3));

// The own AABB tree (default) against FCL's BVHs (the reference) on a real scan and the bundled
// mug, every primitive shape type at random poses near the surface: the same collision answer,
// the same set of contact triangles and depth, the same distance (both run FCL's narrow phase
// per triangle, so they agree to rounding), nearest points that realise it.
TEST(Proximity, OwnTreeMatchesFclReference) {
  std::vector<g::TriangleMesh> meshes{g::makeMug()};
  const std::string shared = graspsynth::test::sharedMeshesDir();
  if (!shared.empty())
    meshes.push_back(g::loadMesh(shared + "/ycb-like/006_mustard_bottle/textured_simple_reoriented.obj"));
  // Convex shapes: FCL 0.7's BVH traversal misses contact triangles of a convex shape (seen
  // here: 8 of 25 found for a box-shaped hull, collisions missed), so they are checked against
  // the same box as a box primitive on the own tree instead, centred and off-centre in their frame.
  auto boxCorners = [](double z_offset) {
    Eigen::Matrix3Xd corners(3, 8);
    for (int k = 0; k < 8; ++k)
      corners.col(k) = Eigen::Vector3d(k & 1 ? 0.01 : -0.01, k & 2 ? 0.006 : -0.006,
                                       (k & 4 ? 0.0225 : -0.0225) + z_offset);
    return corners;
  };
  const std::vector<g::Shape> shapes{g::Shape::box({0.02, 0.012, 0.05}), g::Shape::sphere(0.008),
                                     g::Shape::capsule(0.007, 0.03), g::Shape::cylinder(0.009, 0.04)};
  const g::Shape box = g::Shape::box({0.02, 0.012, 0.045});
  const std::vector<std::pair<g::Shape, double>> hulls{{g::Shape::convex(boxCorners(0.0)), 0.0},
                                                       {g::Shape::convex(boxCorners(0.004)), 0.004}};
  g::ProximityOptions reference_options;
  reference_options.object_tree = g::ObjectTree::Fcl;
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> offset(-0.01, 0.03);
  int colliding = 0, separated = 0;
  std::vector<double> hull_errors;  // |distance(hull) - distance(box)|: FCL's GJK error
  std::vector<double> gjk_excess;   // reference - own distance for capsules and cylinders
  for (const g::TriangleMesh& mesh : meshes) {
    const g::ObjectProximity own(mesh), reference(mesh, reference_options);
    g::SamplingOptions so;
    so.count = 200;
    so.seed = 23;
    const g::SurfaceSamples samples = g::sampleSurface(mesh, so);
    for (int i = 0; i < samples.points.cols(); ++i)
      for (std::size_t k = 0; k < shapes.size(); ++k) {
        Eigen::Isometry3d X = randomRotation(rng);
        X.translation() = samples.points.col(i) + offset(rng) * samples.normals.col(i);
        if (k == 0)
          for (const auto& [hull, z] : hulls) {
            const Eigen::Isometry3d X_box = X * Eigen::Translation3d(0, 0, z);
            ASSERT_EQ(own.collides(hull, X), own.collides(box, X_box)) << i;
            const g::PenetrationResult a = own.penetration(hull, X, 100000);
            const g::PenetrationResult b = own.penetration(box, X_box, 100000);
            ASSERT_EQ(a.contacts, b.contacts) << i;
            EXPECT_NEAR(a.depth, b.depth, 1e-9) << i;
            const g::DistanceResult da = own.distance(hull, X), db = own.distance(box, X_box);
            ASSERT_EQ(da.colliding, db.colliding) << i;
            if (!da.colliding) hull_errors.push_back(std::abs(da.distance - db.distance));
          }
        const bool hit = own.collides(shapes[k], X);
        ASSERT_EQ(hit, reference.collides(shapes[k], X)) << i << " " << shapes[k].typeName();
        const g::PenetrationResult a = own.penetration(shapes[k], X, 100000);
        const g::PenetrationResult b = reference.penetration(shapes[k], X, 100000);
        ASSERT_EQ(a.colliding, hit);
        ASSERT_EQ(a.contacts, b.contacts) << i << " " << shapes[k].typeName();
        EXPECT_NEAR(a.depth, b.depth, 1e-12) << i << " " << shapes[k].typeName();
        const g::DistanceResult da = own.distance(shapes[k], X), db = reference.distance(shapes[k], X);
        ASSERT_EQ(da.colliding, db.colliding) << i << " " << shapes[k].typeName();
        if (da.colliding) {
          ++colliding;
          continue;
        }
        ++separated;
        const g::Shape::Type type = shapes[k].type();
        if (type == g::Shape::Type::Box || type == g::Shape::Type::Sphere) {
          // The same per-triangle distance (FCL's GJK for boxes; closed form for spheres).
          EXPECT_NEAR(da.distance, db.distance, 1e-12) << i << " " << shapes[k].typeName();
        } else {
          // Round shapes: closed form on the own tree, FCL's GJK in the reference, which stops
          // long of the distance (its witness points are on the shapes: never short of it).
          EXPECT_LE(da.distance, db.distance + 1e-12) << i << " " << shapes[k].typeName();
          gjk_excess.push_back(db.distance - da.distance);
          // The capsule's distance is that of its segment less the radius: distanceLowerBound
          // computes it independently (segment-mesh distance on the tree); for the cylinder,
          // which that capsule holds, it is a lower bound.
          const double capsule = own.distanceLowerBound(shapes[k], X);
          if (type == g::Shape::Type::Capsule)
            EXPECT_NEAR(da.distance, capsule, 1e-12) << i;
          else
            EXPECT_GE(da.distance, capsule - 1e-12) << i;
        }
        EXPECT_NEAR((da.p_object_on_object - da.p_object_on_shape).norm(), da.distance, 1e-6)
            << i << " " << shapes[k].typeName();
      }
  }
  EXPECT_GT(colliding, 150);
  EXPECT_GT(separated, 150);
  ASSERT_GT(hull_errors.size(), 100u);
  std::sort(hull_errors.begin(), hull_errors.end());
  // Measured over 208 separated poses: 90 % agree to 1e-17, the worst by 8e-5 m (FCL's GJK).
  EXPECT_LE(hull_errors[hull_errors.size() * 9 / 10], 1e-9);
  EXPECT_LE(hull_errors.back(), 2e-4);
  ASSERT_GT(gjk_excess.size(), 100u);
  std::sort(gjk_excess.begin(), gjk_excess.end());
  std::printf("GJK excess: median %.3g, max %.3g\n", gjk_excess[gjk_excess.size() / 2], gjk_excess.back());
  EXPECT_LE(gjk_excess.back(), 1e-4);
}

// Box, capsule, cylinder, convex and mesh hand links at known distances from a unit cube.
TEST(Proximity, ShapeTypesClosedForm) {
  const g::ObjectProximity object(g::makeBox({1, 1, 1}));
  struct Case {
    g::Shape shape;
    double half_extent_x;  // along object x, shape placed at x = 0.5 + half + gap
  };
  Eigen::Matrix3Xd tetra(3, 4);
  tetra << -0.1, 0.1, 0, 0, 0, 0, 0.1, 0, 0, 0, 0, 0.1;  // x extent [-0.1, 0.1]
  const std::vector<Case> cases = {{g::Shape::box({0.2, 0.3, 0.4}), 0.1},
                                   {g::Shape::capsule(0.05, 0.3), 0.05},
                                   {g::Shape::cylinder(0.05, 0.3), 0.05},
                                   {g::Shape::convex(tetra), 0.1},
                                   {g::Shape::mesh(g::makeBox({0.2, 0.2, 0.2})), 0.1}};
  for (const Case& c : cases) {
    SCOPED_TRACE(static_cast<int>(c.shape.type()));
    for (double gap : {0.02, 0.3}) {
      const Eigen::Isometry3d X = at({0.5 + c.half_extent_x + gap, 0, 0});
      EXPECT_FALSE(object.collides(c.shape, X));
      EXPECT_NEAR(object.distance(c.shape, X).distance, gap, 1e-5);
    }
    const Eigen::Isometry3d X = at({0.5 + c.half_extent_x - 0.02, 0, 0});
    EXPECT_TRUE(object.collides(c.shape, X));
    EXPECT_TRUE(object.penetration(c.shape, X).colliding);
    EXPECT_LT(object.distance(c.shape, X).distance, 0.0);
    EXPECT_GE(c.shape.boundingRadius(), c.half_extent_x);
  }
}

// Capsules and cylinders at random tilts above the top face of a unit cube (z = 0.5), their
// nearest points over the face: the distance is the lowest point's height, for a capsule the
// lower end of its segment less the radius, for a cylinder its centre less its support along -z.
// To 1e-12: FCL's GJK, which the own tree used before, is off by ~1e-6 here (median).
TEST(Proximity, RoundShapesAboveAFaceClosedForm) {
  const g::ObjectProximity object(g::makeBox({1, 1, 1}));
  const double r = 0.008, len = 0.04;
  const g::Shape capsule = g::Shape::capsule(r, len), cylinder = g::Shape::cylinder(r, len);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> xy(-0.2, 0.2), height(1e-4, 0.02);
  int exact_cylinders = 0;
  for (int i = 0; i < 500; ++i) {
    Eigen::Isometry3d X = randomRotation(rng);
    const Eigen::Vector3d a = X.linear().col(2);  // the axis
    const double gap = height(rng);
    const double capsule_low = 0.5 * len * std::abs(a.z()) + r;
    X.translation() = Eigen::Vector3d(xy(rng), xy(rng), 0.5 + gap + capsule_low);
    EXPECT_NEAR(object.distance(capsule, X).distance, gap, 1e-12) << i;
    // The cylinder's lowest point: its rim, r sqrt(1 - a_z^2) + (len / 2) |a_z| below the centre.
    const double cylinder_low = r * std::sqrt(std::max(0.0, 1 - a.z() * a.z())) + 0.5 * len * std::abs(a.z());
    const double expected = X.translation().z() - 0.5 - cylinder_low;
    const g::DistanceResult d = object.distance(cylinder, X);
    EXPECT_NEAR(d.distance, expected, 1e-4) << i;  // GJK where the rim is nearest
    EXPECT_GE(d.distance, expected - 1e-12) << i;
    // Lying flat (axis within 1e-3 rad of the face): the side is nearest, in closed form.
    Eigen::Isometry3d flat = Eigen::Isometry3d::Identity();
    flat.linear() = Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                    Eigen::AngleAxisd(xy(rng), Eigen::Vector3d::UnitY()).toRotationMatrix();
    flat.translation() = Eigen::Vector3d(xy(rng), xy(rng), 0.5 + gap + r);
    if (std::abs(flat.linear().col(2).z()) < 1e-3) {
      ++exact_cylinders;
      EXPECT_NEAR(object.distance(cylinder, flat).distance, gap, 1e-12) << i;
    }
  }
  EXPECT_GT(exact_cylinders, 400);
}

// Shapes touching the surface within FCL's GJK tolerance (which reports distance 0 and leaves
// its nearest points unset there): distance() still returns points on the contact.
// Shape::support in closed form, and for placed shapes against the vertices of a fine mesh of
// the same solid (the support of a polytope is attained at a vertex).
TEST(Proximity, SupportFunctionClosedForm) {
  const Eigen::Vector3d d = Eigen::Vector3d(1, -2, 2) / 3.0;  // unit
  EXPECT_NEAR(g::Shape::box({1, 2, 3}).support(d), (0.5 * 1 + 1 * 2 + 1.5 * 2) / 3.0, 1e-15);
  EXPECT_NEAR(g::Shape::sphere(0.7).support(d), 0.7, 1e-15);
  EXPECT_NEAR(g::Shape::capsule(0.5, 2).support(d), 0.5 + 1 * 2.0 / 3, 1e-15);
  EXPECT_NEAR(g::Shape::cylinder(0.5, 2).support(d), 0.5 * std::sqrt(5.0) / 3 + 1 * 2.0 / 3, 1e-15);
  EXPECT_EQ(g::Shape::box({1, 2, 3}).boxSize(), Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(g::Shape::cylinder(0.5, 2).radius(), 0.5);
  EXPECT_EQ(g::Shape::cylinder(0.5, 2).length(), 2.0);
  EXPECT_EQ(g::Shape::box({1, 2, 3}).triangleMesh(), nullptr);
  const g::TriangleMesh cylinder = g::makeCylinder(0.5, 2, 400);
  const g::Shape mesh = g::Shape::mesh(cylinder);
  ASSERT_NE(mesh.triangleMesh(), nullptr);
  EXPECT_EQ(mesh.triangleMesh()->vertices.cols(), cylinder.vertices.cols());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> gauss;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(gauss(rng), gauss(rng), gauss(rng), gauss(rng)).normalized().toRotationMatrix();
    X.translation() = Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    const double brute = (u.transpose() * ((X.linear() * cylinder.vertices).colwise() + X.translation())).maxCoeff();
    EXPECT_NEAR(g::support(mesh, X, u), brute, 1e-12);
    // The 400-gon is inside the true cylinder and within r (1 - cos(pi/400)) of it.
    const double exact = g::support(g::Shape::cylinder(0.5, 2), X, u);
    EXPECT_GE(exact, brute - 1e-12);
    EXPECT_LE(exact, brute + 0.5 * (1 - std::cos(M_PI / 400)) + 1e-12);
  }
}

TEST(Proximity, TouchingShapesGetTheirNearestPoints) {
  const g::ObjectProximity object(g::makeBox({1, 1, 1}));
  for (const g::Shape& shape : {g::Shape::capsule(0.1, 0.2), g::Shape::sphere(0.1), g::Shape::box({0.2, 0.2, 0.2})}) {
    for (double gap : {0.0, 1e-7}) {
      SCOPED_TRACE(std::to_string(static_cast<int>(shape.type())) + " gap " + std::to_string(gap));
      const g::DistanceResult r = object.distance(shape, at({0.6 + gap, 0.0, 0.1}));
      EXPECT_LE(std::abs(r.distance), 1e-6);
      EXPECT_NEAR(r.p_object_on_object.x(), 0.5, 1e-6);
      EXPECT_LE(r.p_object_on_object.cwiseAbs().maxCoeff(), 0.5 + 1e-6);
      EXPECT_NEAR(r.p_object_on_shape.x(), 0.5 + gap, 2e-6);
      EXPECT_LE((r.p_object_on_shape - Eigen::Vector3d(0.6, 0, 0.1)).norm(), shape.boundingRadius() + 1e-6);
    }
  }
}

TEST(Proximity, RayHitsCubeFaces) {
  const g::ObjectProximity object(g::makeBox({1, 1, 1}));
  auto hit = object.raycast({-2, 0.1, 0.2}, {1, 0, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 1.5, 1e-12);
  EXPECT_TRUE(hit->p_object_hit.isApprox(Eigen::Vector3d(-0.5, 0.1, 0.2), 1e-12));
  EXPECT_TRUE(hit->n_object_hit.isApprox(Eigen::Vector3d(-1, 0, 0), 1e-12));
  EXPECT_TRUE(hit->entering);
  // Unnormalised direction: distance still in metres.
  hit = object.raycast({0, 0, 3}, {0, 0, -10});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 2.5, 1e-12);
  EXPECT_TRUE(hit->n_object_hit.isApprox(Eigen::Vector3d(0, 0, 1), 1e-12));
  // From inside: the exit face, not entering.
  hit = object.raycast({0, 0, 0}, {0, 1, 0});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 0.5, 1e-12);
  EXPECT_FALSE(hit->entering);
  EXPECT_TRUE(hit->n_object_hit.isApprox(Eigen::Vector3d(0, 1, 0), 1e-12));
  // Misses, too short, zero direction.
  EXPECT_FALSE(object.raycast({-2, 0.6, 0}, {1, 0, 0}));
  EXPECT_FALSE(object.raycast({-2, 0, 0}, {1, 0, 0}, 1.4));
  EXPECT_TRUE(object.raycast({-2, 0, 0}, {1, 0, 0}, 1.5));
  EXPECT_FALSE(object.raycast({-2, 0, 0}, {0, 0, 0}));
  EXPECT_FALSE(object.raycast({-2, 0, 0}, {-1, 0, 0}));
  // Through an edge and a vertex of the tessellation: still a hit.
  EXPECT_TRUE(object.raycast({-2, 0, 0}, {1, 0, 0}));
  EXPECT_TRUE(object.raycast({-2, 0.5, 0.5}, {1, 0, 0}));
}

TEST(Proximity, RayMatchesBruteForce) {
  const g::TriangleMesh mug = g::makeMug();
  const g::ObjectProximity object(mug);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d o = Eigen::Vector3d(0, 0, 0.045) + 0.08 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d d = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const auto expected = g::raycastAllTriangles(mug, o, d);
    const auto hit = object.raycast(o, d);
    ASSERT_EQ(hit.has_value(), expected.has_value()) << i;
    if (hit) {
      ++hits;
      ASSERT_NEAR(hit->distance, expected->distance, 1e-12) << i;
      ASSERT_TRUE(hit->n_object_hit.isApprox(expected->n_object_hit, 1e-9) ||
                  hit->triangle != expected->triangle);
      ASSERT_NEAR(hit->n_object_hit.norm(), 1.0, 1e-12);
      ASSERT_EQ(hit->entering, hit->n_object_hit.dot(d) < 0);
    }
  }
  EXPECT_GT(hits, 100);
}

// Rays shot inward along -normal from points just outside the surface come back to the sample
// with its outward normal, for every bundled shape (the finger-closing use).
TEST(Proximity, InwardRaysFromSamplesReturnOutwardNormals) {
  for (const g::TriangleMesh& m : {g::makeBottle(), g::makeSphere(0.035, 3), g::makeMug()}) {
    const g::ObjectProximity object(m);
    g::SamplingOptions options;
    options.count = 500;
    const g::SurfaceSamples s = g::sampleSurface(m, options);
    for (int i = 0; i < s.points.cols(); ++i) {
      const Eigen::Vector3d start = s.points.col(i) + 1e-3 * s.normals.col(i);
      const auto hit = object.raycast(start, -s.normals.col(i));
      ASSERT_TRUE(hit);
      EXPECT_TRUE(hit->entering);
      EXPECT_NEAR(hit->distance, 1e-3, 1e-9);
      EXPECT_TRUE(hit->n_object_hit.isApprox(s.normals.col(i), 1e-9));
    }
  }
}

TEST(Proximity, InvariantUnderRotationOfTheObjectFrame) {
  std::mt19937_64 rng(9);
  const g::TriangleMesh bottle = g::makeBottle();
  const g::ObjectProximity ref(bottle);
  const g::Shape capsule = g::Shape::capsule(0.01, 0.04);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Isometry3d R = randomRotation(rng);
    const g::ObjectProximity rotated(g::transformed(bottle, R));
    const Eigen::Isometry3d X = at({0.06, 0.01, 0.1}) * randomRotation(rng);
    const g::DistanceResult a = ref.distance(capsule, X);
    const g::DistanceResult b = rotated.distance(capsule, R * X);
    EXPECT_NEAR(a.distance, b.distance, 1e-5);  // libccd's GJK tolerance is 1e-6 relative
    for (const g::DistanceResult& r : {a, b})
      EXPECT_NEAR((r.p_object_on_shape - r.p_object_on_object).norm(), r.distance, 1e-6);
    // A ray that crosses no tessellation edge (y off the vertex columns of the bottle).
    const Eigen::Vector3d o(0.2, 0.0037, 0.1013), d(-1, 0, 0);
    const auto ha = ref.raycast(o, d);
    const auto hb = rotated.raycast(R * o, R.linear() * d);
    ASSERT_TRUE(ha && hb);
    EXPECT_NEAR(ha->distance, hb->distance, 1e-9);
    EXPECT_TRUE((R.linear() * ha->n_object_hit).isApprox(hb->n_object_hit, 1e-9));
  }
}

// Box sweeps in closed form: a box moving at the unit cube along -x, axis-aligned and turned
// 30 degrees about z (its x half-extent is then 0.1 cos 30 + 0.15 sin 30).
TEST(Proximity, SweepClosedForm) {
  const g::ObjectProximity object(g::makeBox({1, 1, 1}));
  const g::Shape box = g::Shape::box({0.2, 0.3, 0.4});
  auto hit = object.sweep(box, at({2, 0.1, 0.2}), {-3, 0, 0}, 5);  // direction need not be unit
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 2 - 0.5 - 0.1, 1e-12);
  EXPECT_NEAR(hit->p_object_contact.x(), 0.5, 1e-12);
  EXPECT_TRUE(hit->n_object.isApprox(Eigen::Vector3d(1, 0, 0), 1e-12));
  // The contact is on the face patch the box covers.
  EXPECT_GE(hit->p_object_contact.y(), 0.1 - 0.15 - 1e-9);
  EXPECT_LE(hit->p_object_contact.y(), 0.1 + 0.15 + 1e-9);
  EXPECT_GE(hit->p_object_contact.z(), 0.2 - 0.2 - 1e-9);
  EXPECT_LE(hit->p_object_contact.z(), 0.5 + 1e-9);
  const double a = M_PI / 6;
  Eigen::Isometry3d X = at({2, 0, 0});
  X.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  hit = object.sweep(box, X, {-1, 0, 0}, 5);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 1.5 - (0.1 * std::cos(a) + 0.15 * std::sin(a)), 1e-12);
  // The leading edge of the turned box (corner (-0.1, 0.15) of its frame) runs along z.
  EXPECT_NEAR(hit->p_object_contact.x(), 0.5, 1e-9);
  EXPECT_NEAR(hit->p_object_contact.y(), 0.15 * std::cos(a) - 0.1 * std::sin(a), 1e-5);
  // Too short, passing beside, moving away, touching at the start.
  EXPECT_FALSE(object.sweep(box, at({2, 0.1, 0.2}), {-1, 0, 0}, 1.39));
  EXPECT_TRUE(object.sweep(box, at({2, 0.1, 0.2}), {-1, 0, 0}, 1.4));
  EXPECT_FALSE(object.sweep(box, at({2, 0.66, 0}), {-1, 0, 0}, 5));
  EXPECT_FALSE(object.sweep(box, at({2, 0, 0}), {1, 0, 0}, 5));
  hit = object.sweep(box, at({0.55, 0, 0}), {0, 1, 0}, 1);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->distance, 0.0);
  EXPECT_FALSE(object.sweep(box, at({2, 0, 0}), {0, 0, 0}, 5));
  // The same box as a convex hull of its corners: exact as well (ray cast), the same contact
  // patch centre; a tetrahedron whose apex leads touches with the apex.
  Eigen::Matrix3Xd corners(3, 8);
  for (int k = 0; k < 8; ++k)
    corners.col(k) = Eigen::Vector3d(k & 1 ? 0.1 : -0.1, k & 2 ? 0.15 : -0.15, k & 4 ? 0.2 : -0.2);
  const g::Shape hull = g::Shape::convex(corners);
  for (const Eigen::Isometry3d& Y : {at({2, 0.1, 0.2}), X}) {
    const auto exact = object.sweep(box, Y, {-1, 0, 0}, 5);
    hit = object.sweep(hull, Y, {-1, 0, 0}, 5);
    ASSERT_TRUE(exact && hit);
    EXPECT_NEAR(hit->distance, exact->distance, 1e-12);
    EXPECT_LE(hit->distance, exact->distance);
    EXPECT_NEAR((hit->p_object_contact - exact->p_object_contact).norm(), 0.0, 1e-7);
    EXPECT_TRUE(hit->n_object.isApprox(exact->n_object, 1e-12));
  }
  EXPECT_FALSE(object.sweep(hull, at({2, 0.1, 0.2}), {-1, 0, 0}, 1.39));
  EXPECT_FALSE(object.sweep(hull, at({2, 0.66, 0}), {-1, 0, 0}, 5));
  EXPECT_FALSE(object.sweep(hull, at({2, 0, 0}), {1, 0, 0}, 5));
  hit = object.sweep(hull, at({0.55, 0, 0}), {0, 1, 0}, 1);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->distance, 0.0);
  const Eigen::Matrix<double, 3, 4> tetra = (Eigen::Matrix<double, 3, 4>() << -0.3, 0.1, 0.1, 0.1,
                                             0.02, 0.2, -0.2, 0.0, -0.01, -0.1, -0.1, 0.2).finished();
  hit = object.sweep(g::Shape::convex(tetra), at({1.5, 0.1, 0.3}), {-1, 0, 0}, 5);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->distance, 1.5 - 0.3 - 0.5, 1e-12);
  // (the centre of the patch within 1 um of the apex: a fraction of a micrometre from it)
  EXPECT_NEAR((hit->p_object_contact - Eigen::Vector3d(0.5, 0.12, 0.29)).norm(), 0.0, 1e-6);
  // Other shapes: conservative advancement to within kSweepTolerance.
  for (const g::Shape& shape : {g::Shape::sphere(0.1), g::Shape::capsule(0.1, 0.2),
                                g::Shape::mesh(g::makeBox({0.2, 0.2, 0.2}))}) {
    hit = object.sweep(shape, at({2, 0, 0.1}), {-1, 0, 0}, 5);
    ASSERT_TRUE(hit);
    EXPECT_LE(hit->distance, 1.4 + 1e-9);
    EXPECT_GE(hit->distance, 1.4 - g::kSweepTolerance - 1e-9);
    EXPECT_NEAR(hit->p_object_contact.x(), 0.5, 1e-6);
    EXPECT_TRUE(hit->n_object.isApprox(Eigen::Vector3d(1, 0, 0), 1e-9));
    EXPECT_FALSE(object.sweep(shape, at({2, 0, 0}), {-1, 0, 0}, 1.3));
  }
}

// `count` seeded area-uniform samples of the mesh's surface (points and outward normals).
g::SurfaceSamples surfaceSamples(const g::TriangleMesh& mesh, int count, std::uint64_t seed) {
  g::SamplingOptions so;
  so.count = count;
  so.seed = seed;
  return g::sampleSurface(mesh, so);
}

// The convex hull of `count` points of a Gaussian cloud with per-axis deviations sigma (a pad, a
// wedge, a sliver), drawn in order.
g::Shape randomHull(std::mt19937_64& rng, const Eigen::Vector3d& sigma, int count) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix3Xd points(3, count);
  for (int k = 0; k < count; ++k)
    for (int r = 0; r < 3; ++r) points(r, k) = sigma[r] * n01(rng);
  return g::Shape::convex(points);
}

// The convex hull of `count` random points on an ellipsoid of semi-axes sigma: every point is a
// vertex (the ellipsoid is strictly convex), so hulls of more than 32 points take the support
// searches' descent over the hull's edges instead of their scan.
g::Shape ellipsoidHull(std::mt19937_64& rng, const Eigen::Vector3d& sigma, int count) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix3Xd points(3, count);
  for (int k = 0; k < count; ++k)
    points.col(k) = sigma.cwiseProduct(Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized());
  return g::Shape::convex(points);
}

// A sweep of `shape` from X along the unit d, checked with the collision test: free at 16 points
// up to the contact (each `before` short of it), in collision `after` past it, free all the way
// on a miss; the contact point on the triangle hit, whose normal it reports.
std::optional<g::SweepHit> checkedSweep(const g::ObjectProximity& object, const g::Shape& shape,
                                        const Eigen::Isometry3d& X, const Eigen::Vector3d& d,
                                        double max_distance, double before, double after, int i) {
  const auto hit = object.sweep(shape, X, d, max_distance);
  auto movedBy = [&](double s) {
    Eigen::Isometry3d Y = X;
    Y.translation() += s * d;
    return Y;
  };
  const double end = hit ? hit->distance : max_distance;
  for (int k = 0; k < 16; ++k)
    EXPECT_FALSE(object.collides(shape, movedBy(std::max(0.0, end * k / 16.0 - before)))) << i << " " << k;
  if (!hit) {
    EXPECT_FALSE(object.collides(shape, movedBy(max_distance))) << i;
    return hit;
  }
  EXPECT_TRUE(object.collides(shape, movedBy(hit->distance + after))) << i << " at " << hit->distance;
  const g::TriangleMesh& mesh = object.mesh();
  const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, hit->triangle));
  const Eigen::Vector3d b = mesh.vertices.col(mesh.triangles(1, hit->triangle));
  const Eigen::Vector3d c = mesh.vertices.col(mesh.triangles(2, hit->triangle));
  EXPECT_NEAR(hit->n_object.dot(hit->p_object_contact - a), 0.0, 1e-9) << i;
  EXPECT_TRUE(g::raycastAllTriangles(mesh, hit->p_object_contact + 1e-7 * hit->n_object, -hit->n_object, 2e-7)) << i;
  EXPECT_TRUE(hit->n_object.isApprox((b - a).cross(c - a).normalized(), 1e-9)) << i;
  return hit;
}

// Random box sweeps at the bundled mug (holes, handle, thin walls), checked against FCL's
// collision test: free at every sampled point before the contact, in collision just after it,
// free all the way on a miss; the contact point lies on the mesh and on the box.
TEST(Proximity, SweepMatchesCollisionChecks) {
  const g::TriangleMesh mug = g::makeMug();
  const g::ObjectProximity object(mug);
  const g::SurfaceSamples samples = surfaceSamples(mug, 1000, 5);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  int hits = 0, misses = 0;
  std::vector<double> reference_gaps;  // box travel - convex hull travel
  for (int i = 0; i < samples.points.cols(); ++i) {
    const Eigen::Vector3d size(0.005 + 0.03 * u01(rng), 0.005 + 0.03 * u01(rng), 0.005 + 0.05 * u01(rng));
    const g::Shape box = g::Shape::box(size);
    const Eigen::Vector3d n = samples.normals.col(i);
    Eigen::Isometry3d X = randomRotation(rng);
    X.translation() = samples.points.col(i) + (0.04 + 0.03 * u01(rng)) * n;
    if (object.collides(box, X)) continue;
    const Eigen::Vector3d d = (-n + 0.6 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng))).normalized();
    const double max_distance = 0.12;
    const auto hit = checkedSweep(object, box, X, d, max_distance, 1e-6, 2e-4, i);
    if (!hit) {
      ++misses;
      continue;
    }
    ++hits;
    // On the box (within the 1 um patch margin).
    Eigen::Isometry3d Y = X;
    Y.translation() += hit->distance * d;
    const Eigen::Vector3d p_box = Y.inverse() * hit->p_object_contact;
    EXPECT_TRUE((p_box.cwiseAbs() - 0.5 * size).maxCoeff() <= 2e-6) << i << " " << p_box.transpose();
    // The same box as a convex hull (GJK ray cast per triangle, a different algorithm): the
    // same first contact, never later, and the same patch centre and triangle. Its corners are
    // given turned by Q in the hull's frame (the hull's pose X Q^-1), so that the hull's
    // enclosing box, whose sweep starts the ray cast, is not the box itself.
    const Eigen::Isometry3d Q = randomRotation(rng);
    Eigen::Matrix3Xd corners(3, 8);
    for (int k = 0; k < 8; ++k)
      corners.col(k) = Q * (0.5 * Eigen::Vector3d((k & 1 ? 1 : -1) * size.x(), (k & 2 ? 1 : -1) * size.y(),
                                                  (k & 4 ? 1 : -1) * size.z()));
    const auto ref = object.sweep(g::Shape::convex(corners), X * Q.inverse(), d, max_distance);
    ASSERT_TRUE(ref) << i;
    EXPECT_LE(ref->distance, hit->distance + 1e-12) << i;
    EXPECT_GE(ref->distance, hit->distance - 1e-8) << i;
    reference_gaps.push_back(hit->distance - ref->distance);
    if (ref->triangle == hit->triangle) {
      EXPECT_LE((ref->p_object_contact - hit->p_object_contact).norm(), 1e-6) << i;
    }
  }
  EXPECT_GT(hits, 400);
  EXPECT_GT(misses, 20);
  // The ray cast stops within kConvexSweepTolerance (1e-9 m) of the contact (measured over 403
  // sweeps: median 1.5e-15 m short of the box's, 90 % within 1.7e-13 m, worst 1.9e-11 m).
  std::sort(reference_gaps.begin(), reference_gaps.end());
  EXPECT_LE(reference_gaps[reference_gaps.size() / 2], 1e-12);
  EXPECT_LE(reference_gaps.back(), 1e-8);
}

// Random convex hulls (20 points of a flattened Gaussian cloud: pads, wedges, slivers; every
// third 90 points on an ellipsoid) swept at the bundled mug along random directions towards it,
// checked with the collision test alone:
// free at every sampled point before the contact, in collision just after it, free all the way
// on a miss; the contact point on the triangle hit and within 1 um of the hull there.
TEST(Proximity, ConvexSweepMatchesCollisionChecks) {
  const g::TriangleMesh mug = g::makeMug();
  const g::ObjectProximity object(mug);
  const g::SurfaceSamples samples = surfaceSamples(mug, 500, 9);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  int hits = 0, misses = 0;
  for (int i = 0; i < samples.points.cols(); ++i) {
    const Eigen::Vector3d sigma(0.003 + 0.02 * u01(rng), 0.001 + 0.01 * u01(rng), 0.005 + 0.03 * u01(rng));
    // Every third hull of 90 vertices (support by descent over their edges).
    const g::Shape hull = i % 3 == 2 ? ellipsoidHull(rng, sigma, 90) : randomHull(rng, sigma, 20);
    const Eigen::Vector3d n = samples.normals.col(i);
    Eigen::Isometry3d X = randomRotation(rng);
    X.translation() = samples.points.col(i) + (0.04 + 0.03 * u01(rng)) * n;
    if (object.collides(hull, X)) continue;
    const Eigen::Vector3d d = (-n + 0.6 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng))).normalized();
    const double max_distance = 0.12;
    const auto hit = checkedSweep(object, hull, X, d, max_distance, 1e-7, 1e-6, i);
    if (!hit) {
      ++misses;
      continue;
    }
    ++hits;
    // Within 1 um of the hull: no face plane of it more than that below the point.
    const g::TriangleMesh& faces = *hull.triangleMesh();
    Eigen::Isometry3d Y = X;
    Y.translation() += hit->distance * d;
    const Eigen::Vector3d p = Y.inverse() * hit->p_object_contact;
    const Eigen::Vector3d inside = faces.vertices.rowwise().mean();
    double out = -std::numeric_limits<double>::infinity();
    for (Eigen::Index t = 0; t < faces.triangles.cols(); ++t) {
      const Eigen::Vector3d f0 = faces.vertices.col(faces.triangles(0, t));
      Eigen::Vector3d fn = (faces.vertices.col(faces.triangles(1, t)) - f0).cross(faces.vertices.col(faces.triangles(2, t)) - f0).normalized();
      if (fn.dot(inside - f0) > 0) fn = -fn;
      out = std::max(out, fn.dot(p - f0));
    }
    EXPECT_LE(out, 1.1e-6) << i;
  }
  EXPECT_GT(hits, 150);
  EXPECT_GT(misses, 10);
}

// The sweep's face test (FaceSweep: the polytope's face normals and the triangle's normal as
// separating axes, vertex-face contacts proved by them) against the GJK ray cast it saves, on
// random hulls of 6 to 32 points (flattened Gaussian clouds) and random triangles from small to
// larger than the hull, swept towards each other: a contact it proves is GJK's to 1e-7 m (GJK
// stops within 1e-9 m of the polytope, earlier on grazing motions), never before GJK's, free
// 1e-6 m before it and within the tolerance at it; a miss it proves is GJK's, and the plane it
// reports separates; an undecided triangle gets a lower bound of GJK's contact, and the edges'
// programs (FaceSweep::edges, what the sweep runs before GJK) settle it: GJK's contact to 1e-7 m
// and within the tolerance at it, or GJK's miss. All three outcomes occur, contacts through the
// triangle's normal and through the polytope's faces, the edges' contacts and misses.
TEST(Proximity, FaceSweepAgreesWithGjk) {
  namespace gi = graspsynth::geometry::internal;
  using Result = gi::FaceSweep::Result;
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double tol = g::kConvexSweepTolerance;
  int contacts = 0, misses = 0, unknown = 0, by_triangle = 0;
  int edge_contacts = 0, edge_misses = 0, edges_unsettled = 0;
  for (int q = 0; q < 4000; ++q) {
    const Eigen::Vector3d sigma(0.003 + 0.02 * u01(rng), 0.001 + 0.01 * u01(rng), 0.005 + 0.03 * u01(rng));
    const int count = 6 + static_cast<int>(rng() % 27);
    Eigen::Matrix3Xd points(3, count);
    for (int k = 0; k < count; ++k)
      for (int r = 0; r < 3; ++r) points(r, k) = sigma[r] * n01(rng);
    const g::TriangleMesh hull = g::convexHull(points);
    const gi::ConvexPolytope polytope(hull);
    ASSERT_LE(polytope.vertices.cols(), gi::ConvexPolytope::kScanBelow);
    const Eigen::Vector3d inside = hull.vertices.rowwise().mean();
    Eigen::Matrix3Xd normals(3, hull.triangles.cols());
    Eigen::VectorXd offsets(hull.triangles.cols());
    for (Eigen::Index t = 0; t < hull.triangles.cols(); ++t) {
      const Eigen::Vector3d a = hull.vertices.col(hull.triangles(0, t));
      Eigen::Vector3d n = (hull.vertices.col(hull.triangles(1, t)) - a).cross(hull.vertices.col(hull.triangles(2, t)) - a).normalized();
      if (n.dot(inside - a) > 0) n = -n;
      normals.col(t) = n;
      offsets[t] = n.dot(a);
    }
    // A triangle 3 to 8 cm away in a random direction, the sweep towards it give or take 35 deg.
    const Eigen::Vector3d toward = Eigen::Vector3d(n01(rng), n01(rng), n01(rng)).normalized();
    const double size = 0.002 + 0.06 * u01(rng) * u01(rng);
    const Eigen::Vector3d centre = (0.03 + 0.05 * u01(rng)) * toward;
    Eigen::Vector3d v[3];
    for (Eigen::Vector3d& x : v) x = centre + size * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
    const Eigen::Vector3d e1 = v[1] - v[0], e2 = v[2] - v[0];
    if (e1.cross(e2).norm() < 1e-10) continue;
    const Eigen::Vector3d u = (toward + 0.35 * Eigen::Vector3d(n01(rng), n01(rng), n01(rng))).normalized();
    const double s_max = 0.05 + 0.1 * u01(rng);
    double gjk_s = 0;
    Eigen::Vector3d on_p, on_t;
    if (gi::convexTriangleDistance(polytope, v[0], e1, e2, on_p, on_t) <= tol) continue;  // overlapping at the start
    const bool gjk = gi::sweepConvexTriangle(polytope, u, v[0], e1, e2, 0.0, s_max, tol, gjk_s);
    const gi::FaceSweep faces(polytope, normals, offsets, u, tol);
    double s = 0;
    Eigen::Vector3d separating = Eigen::Vector3d::Zero();
    switch (faces.classify(v[0], e1, e2, s_max, s, &separating)) {
      case Result::kContact: {
        if (s > s_max) {  // proved, but past s_max: GJK finds none within it or one within 1e-7 m of s_max
          EXPECT_TRUE(!gjk || gjk_s >= s_max - 1e-7) << q;
          break;
        }
        ++contacts;
        ASSERT_TRUE(gjk) << q;
        EXPECT_LE(gjk_s, s + 1e-12) << q;
        EXPECT_GE(gjk_s, s - 1e-7) << q;
        // At s within the tolerance (the polytope moved by s u: the triangle by -s u), free before.
        EXPECT_LE(gi::convexTriangleDistance(polytope, v[0] - s * u, e1, e2, on_p, on_t), tol * (1 + 1e-6)) << q;
        if (s > 1e-6) {
          EXPECT_GT(gi::convexTriangleDistance(polytope, v[0] - (s - 1e-6) * u, e1, e2, on_p, on_t), 0.0) << q;
        }
        // Through the triangle's normal when the polytope's nearest point is a vertex at the contact.
        const double d = gi::convexTriangleDistance(polytope, v[0] - (s - 1e-7) * u, e1, e2, on_p, on_t);
        by_triangle += d > 0 && (polytope.vertices.colwise() - on_p).colwise().norm().minCoeff() < 1e-12;
        break;
      }
      case Result::kNone:
        ++misses;
        EXPECT_FALSE(gjk) << q << " GJK: " << gjk_s;
        if (!separating.isZero()) {  // the plane it wrote separates, as SeparatingAxis takes it
          gi::SeparatingAxis axis(polytope, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero());
          *axis.slot() = separating;
          EXPECT_TRUE(axis.separates(u, v[0], e1, e2, s_max, tol)) << q;
        }
        break;
      case Result::kUnknown: {
        ++unknown;
        if (gjk) {
          EXPECT_LE(s, gjk_s + 1e-12) << q;
        }
        // The edges' programs settle what classify left: GJK's contact to 1e-7 m, or its miss.
        double se = s;
        const Result r = faces.edges(v[0], e1, e2, s_max, se);
        if (r == Result::kUnknown) {
          ++edges_unsettled;
          break;
        }
        if (r == Result::kContact) {
          ++edge_contacts;
          ASSERT_TRUE(gjk) << q << " edges: " << se;
          EXPECT_NEAR(se, gjk_s, 1e-7) << q;
          EXPECT_LE(gi::convexTriangleDistance(polytope, v[0] - se * u, e1, e2, on_p, on_t), tol * (1 + 1e-6)) << q;
        } else {
          ++edge_misses;
          EXPECT_TRUE(!gjk || gjk_s >= s_max - 1e-7) << q << " GJK: " << gjk_s;
        }
        break;
      }
    }
  }
  EXPECT_GT(edge_contacts, 500);
  EXPECT_GT(edge_misses, 100);
  EXPECT_LE(edges_unsettled, 5);
  EXPECT_GT(contacts, 300);
  EXPECT_GT(misses, 300);
  EXPECT_GT(unknown, 100);
  EXPECT_GT(by_triangle, 20);
  EXPECT_GT(contacts - by_triangle, 100);
  std::printf("face sweep: %d contacts (%d by the triangle's normal), %d misses, %d undecided (edges: %d contacts, %d misses, %d unsettled)\n",
              contacts, by_triangle, misses, unknown, edge_contacts, edge_misses, edges_unsettled);
}

// A square grid of n x n cells of side h at z = 0, two triangles per cell; every fifth vertex
// lifted by up to `bump` (so that some faces are coplanar and some are not).
g::TriangleMesh gridPlane(int n, double h, double bump, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  g::TriangleMesh mesh;
  mesh.vertices.resize(3, (n + 1) * (n + 1));
  mesh.triangles.resize(3, 2 * n * n);
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const int v = j * (n + 1) + i;
      mesh.vertices.col(v) = Eigen::Vector3d((i - 0.5 * n) * h, (j - 0.5 * n) * h, v % 5 == 0 ? bump * u01(rng) : 0.0);
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int v = j * (n + 1) + i, c = 2 * (j * n + i);
      mesh.triangles.col(c) = Eigen::Vector3i(v, v + 1, v + n + 2);
      mesh.triangles.col(c + 1) = Eigen::Vector3i(v, v + n + 2, v + n + 1);
    }
  return mesh;
}

// The tree's sweep of a polytope (box or convex hull) is the earliest contact over all triangles,
// the lowest triangle index among equally early ones, whichever way the tree is visited: it
// equals, bit for bit, the minimum of (distance, index) over one-triangle objects, on a grid
// with coplanar faces (a pad flat on them meets many at once: ties) and on the mug; the boxes and
// hulls tilted at random or (every third) square to the grid, the directions random downwards.
// The same with a hint triangle tested first (sweep's `hint`), whichever.
TEST(Proximity, SweepIsTheEarliestTriangleLowestIndexOnTies) {
  std::mt19937_64 rng(51), hint_rng(52);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  int hits = 0, ties = 0;
  for (const g::TriangleMesh& mesh : {gridPlane(24, 0.004, 0.002, rng), g::makeMug()}) {
    const g::ObjectProximity object(mesh);
    std::vector<g::ObjectProximity> single;
    for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
      g::TriangleMesh one;
      one.vertices.resize(3, 3);
      for (int k = 0; k < 3; ++k) one.vertices.col(k) = mesh.vertices.col(mesh.triangles(k, t));
      one.triangles = Eigen::Vector3i(0, 1, 2);
      single.emplace_back(one);
    }
    const auto [lo, hi] = g::boundingBox(mesh);
    for (int q = 0; q < 150; ++q) {
      const Eigen::Vector3d size(0.004 + 0.02 * u01(rng), 0.004 + 0.02 * u01(rng), 0.004 + 0.03 * u01(rng));
      const bool square = q % 3 == 0;
      const g::Shape shape = q % 2 == 0   ? g::Shape::box(size)
                             : q % 4 == 1 ? randomHull(rng, 0.4 * size, 16)
                                          : ellipsoidHull(rng, 0.5 * size, 80);
      Eigen::Isometry3d X = square ? Eigen::Isometry3d::Identity() : randomRotation(rng);
      X.translation() = Eigen::Vector3d(lo.x() + (hi.x() - lo.x()) * u01(rng), lo.y() + (hi.y() - lo.y()) * u01(rng),
                                        hi.z() + 0.03 + 0.02 * u01(rng));
      if (object.collides(shape, X)) continue;
      const Eigen::Vector3d d = square ? Eigen::Vector3d(-Eigen::Vector3d::UnitZ())
                                       : Eigen::Vector3d(0.5 * n01(rng), 0.5 * n01(rng), -1.0).normalized();
      const double max_distance = 0.2;
      const auto hit = object.sweep(shape, X, d, max_distance);
      std::optional<std::pair<double, int>> brute;
      int at_best = 0;
      for (std::size_t t = 0; t < single.size(); ++t) {
        const auto h = single[t].sweep(shape, X, d, max_distance);
        if (!h) continue;
        if (!brute || h->distance < brute->first) brute = std::make_pair(h->distance, static_cast<int>(t)), at_best = 0;
        at_best += h->distance == brute->first;
      }
      ASSERT_EQ(hit.has_value(), brute.has_value()) << q;
      // A hint (the answer, a random triangle, none, out of range) changes nothing, bit for bit.
      for (const int hint : {brute ? brute->second : 0, static_cast<int>(hint_rng() % single.size()), -5, 1 << 30}) {
        const auto hinted = object.sweep(shape, X, d, max_distance, hint);
        ASSERT_EQ(hinted.has_value(), hit.has_value()) << q << " hint " << hint;
        if (!hit) continue;
        ASSERT_EQ(hinted->distance, hit->distance) << q << " hint " << hint;
        ASSERT_EQ(hinted->triangle, hit->triangle) << q << " hint " << hint;
        ASSERT_TRUE(hinted->p_object_contact == hit->p_object_contact) << q << " hint " << hint;
      }
      if (!hit) continue;
      ++hits;
      ties += at_best > 1;
      ASSERT_EQ(hit->distance, brute->first) << q;
      ASSERT_EQ(hit->triangle, brute->second) << q << " (" << at_best << " triangles as early)";
    }
  }
  EXPECT_GT(hits, 200);
  EXPECT_GT(ties, 20);
}

// Closed form on the unit cube: a capsule tilted over the +x face, a sphere off a corner.
TEST(Proximity, DistanceLowerBoundClosedForm) {
  const g::ObjectProximity cube(g::makeBox({1, 1, 1}));
  const double a = 0.3;  // tilt of the capsule axis from z towards x
  Eigen::Isometry3d X = at({0.5 + 0.2, 0.1, 0.05});
  X.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
  // Lower end of the segment (half length 0.1) at x = 0.7 - 0.1 sin a; minus the radius 0.05.
  EXPECT_NEAR(cube.distanceLowerBound(g::Shape::capsule(0.05, 0.2), X), 0.2 - 0.1 * std::sin(a) - 0.05, 1e-12);
  EXPECT_NEAR(cube.distanceLowerBound(g::Shape::sphere(0.1), at({0.8, 0.9, 0.5})), std::hypot(0.3, 0.4) - 0.1, 1e-12);
  EXPECT_EQ(cube.distanceLowerBound(g::Shape::sphere(0.1), at({0.55, 0, 0})), 0.0);
  EXPECT_EQ(cube.distanceLowerBound(g::Shape::capsule(0.01, 2.0), at({0, 0, 0})), 0.0);  // crosses two faces
  // Box: its longest axis with the half-diagonal of the others (0.05 x 0.1 x 0.4 box, z up)
  // gives 0.3 - hypot(0.05, 0.1); the separating axis x gives more, the distance 0.25 itself.
  EXPECT_NEAR(cube.distanceLowerBound(g::Shape::box({0.1, 0.2, 0.8}), at({0.8, 0, 0})), 0.25, 1e-12);
  // A pad (thin along x) 2 mm off the +x face: its capsule (half-diagonal 12.5 mm) touches the
  // face, the separating axis x gives the distance; 0.4 mm off, below kExactDistanceBelow, the
  // capsule's 0 (the caller then asks for the exact distance).
  const g::Shape pad = g::Shape::box({0.012, 0.022, 0.045});
  EXPECT_NEAR(cube.distanceLowerBound(pad, at({0.5 + 0.002 + 0.006, 0.1, 0.2})), 0.002, 1e-12);
  const double capped = cube.distanceLowerBound(pad, at({0.5 + 0.002 + 0.006, 0.1, 0.2}), 0.001);
  EXPECT_GE(capped, 0.001);  // "at least the cap"
  EXPECT_LE(capped, 0.002 + 1e-12);
  EXPECT_EQ(cube.distanceLowerBound(pad, at({0.5 + 0.0004 + 0.006, 0.1, 0.2})), 0.0);
}

// The segment-triangle distance behind capsules and spheres, case by case on a unit square
// (z = 0) with a degenerate triangle of three collinear points beside it and one of a repeated
// point: endpoints above a face, a segment in the plane, crossing, over the shared diagonal,
// tilted, near the degenerate triangles. distanceLowerBound (segment-mesh distance on the tree)
// and distance (the closed form per triangle, separately written) both give the closed form.
TEST(Proximity, CapsuleDistanceCaseByCase) {
  g::TriangleMesh mesh;
  mesh.vertices.resize(3, 8);
  mesh.vertices << 0, 1, 1, 0, 2, 3, 4, 5,  //
      0, 0, 1, 1, 0, 0, 0, 5,               //
      0, 0, 0, 0, 0, 0, 0, 0;
  mesh.triangles.resize(3, 4);
  mesh.triangles << 0, 0, 4, 7,  //
      1, 2, 5, 7,                //
      2, 3, 6, 7;
  const g::ObjectProximity object(mesh);
  const double r = 0.05;
  struct Case {
    const char* what;
    Eigen::Vector3d p0, p1;
    double distance;  // of the segment
  };
  const std::vector<Case> cases{
      {"parallel above a face, both ends over it", {0.2, 0.5, 0.3}, {0.8, 0.5, 0.3}, 0.3},
      {"over the shared diagonal", {0.1, 0.1, 0.4}, {0.9, 0.9, 0.4}, 0.4},
      {"in the plane, beside an edge", {1.5, 0.5, 0}, {1.5, 0.8, 0}, 0.5},
      {"tilted, one end over the face", {0.5, 0.5, 0.2}, {1.5, 0.5, 0.6}, 0.2},
      {"tilted, the other end over the face", {1.5, 0.5, 0.6}, {0.5, 0.5, 0.2}, 0.2},
      {"crossing the face", {0.5, 0.4, -0.5}, {0.5, 0.4, 0.5}, 0.0},
      {"across an edge, below its level", {0.5, -1, -0.3}, {0.5, 2, -0.3}, 0.3},
      {"above the collinear triangle", {3, 1, 0.5}, {3, 1, 1.5}, std::hypot(1.0, 0.5)},
      {"past a corner, in the plane", {1.3, 1.4, 0}, {1.3, 1.4 + 1e-9, 0}, 0.5},
      {"over the repeated point", {5, 5, 0.7}, {5.5, 5, 1.2}, 0.7},
  };
  for (const Case& c : cases) {
    const double len = (c.p1 - c.p0).norm();
    const g::Shape capsule = g::Shape::capsule(r, len);
    const Eigen::Isometry3d X = along(c.p0, c.p1);
    const double expected = c.distance - r;
    bool exact = false;
    const double bound = object.distanceLowerBound(capsule, X, std::numeric_limits<double>::infinity(), &exact);
    if (expected > 0) {
      EXPECT_NEAR(bound, expected, 1e-12) << c.what;
      EXPECT_TRUE(exact) << c.what;
      const g::DistanceResult d = object.distance(capsule, X);
      EXPECT_NEAR(d.distance, expected, 1e-12) << c.what;
      EXPECT_NEAR((d.p_object_on_object - d.p_object_on_shape).norm(), expected, 1e-12) << c.what;
    } else {
      EXPECT_EQ(bound, 0.0) << c.what;
      EXPECT_TRUE(object.collides(capsule, X)) << c.what;
    }
  }
  // Spheres: the zero-length segment.
  EXPECT_NEAR(object.distanceLowerBound(g::Shape::sphere(r), at({0.3, 0.6, 0.25})), 0.25 - r, 1e-12);
  EXPECT_NEAR(object.distanceLowerBound(g::Shape::sphere(r), at({3.5, -0.2, 0})), 0.2 - r, 1e-12);
  EXPECT_NEAR(object.distanceLowerBound(g::Shape::sphere(r), at({5, 5.3, 0.4})), 0.5 - r, 1e-12);
}

// Segment-triangle distance written plainly for the test: the distance from a point to the
// triangle (its plane inside, else the nearest edge) is convex along the segment; a golden-section
// search finds its minimum.
double bruteSegmentTriangle(const Eigen::Vector3d& p0, const Eigen::Vector3d& p1, const Eigen::Vector3d& a,
                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  auto pointSegment = [](const Eigen::Vector3d& p, const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
    const double l2 = (v - u).squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - u).dot(v - u) / l2, 0.0, 1.0) : 0.0;
    return (u + t * (v - u) - p).norm();
  };
  auto pointTriangle = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d n = (b - a).cross(c - a);
    double best = std::min({pointSegment(p, a, b), pointSegment(p, b, c), pointSegment(p, c, a)});
    if (n.norm() > 1e-12) {
      const Eigen::Vector3d u = n.normalized();
      const Eigen::Vector3d q = p - u.dot(p - a) * u;  // projection
      const bool in = (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 &&
                      (a - c).cross(q - c).dot(n) >= 0;
      if (in) best = std::min(best, std::abs(u.dot(p - a)));
    }
    return best;
  };
  double lo = 0, hi = 1;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (pointTriangle(p0 + m1 * (p1 - p0)) < pointTriangle(p0 + m2 * (p1 - p0))) hi = m2; else lo = m1;
  }
  return std::min({pointTriangle(p0), pointTriangle(p1), pointTriangle(p0 + 0.5 * (lo + hi) * (p1 - p0))});
}

// Random soups of triangles (slivers and degenerate ones among them) and random segments (long,
// short, of zero length): the capsule's distance on the tree equals the plain brute force, with
// or without a hint.
TEST(Proximity, CapsuleDistanceMatchesBruteForce) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto point = [&] { return Eigen::Vector3d(u(rng), u(rng), u(rng)); };
  const double r = 1e-6;
  int compared = 0;
  for (int soup = 0; soup < 20; ++soup) {
    g::TriangleMesh mesh;
    const int nt = 40;
    mesh.vertices.resize(3, 3 * nt);
    mesh.triangles.resize(3, nt);
    for (int t = 0; t < nt; ++t) {
      const Eigen::Vector3d a = point(), e = 0.3 * point(), f = 0.3 * point();
      mesh.vertices.col(3 * t) = a;
      mesh.vertices.col(3 * t + 1) = a + e;
      // Every seventh degenerate (collinear), every fifth a sliver, every third thin.
      const double w = t % 7 == 0 ? 0.0 : t % 5 == 0 ? 1e-7 : t % 3 == 0 ? 1e-2 : 1.0;
      mesh.vertices.col(3 * t + 2) = w == 1.0 ? Eigen::Vector3d(a + f) : Eigen::Vector3d(a + 0.5 * e + w * f);
      mesh.triangles.col(t) = Eigen::Vector3i(3 * t, 3 * t + 1, 3 * t + 2);
    }
    const g::ObjectProximity object(mesh);
    int hint = -1;
    for (int q = 0; q < 30; ++q) {
      const Eigen::Vector3d p0 = 1.5 * point();
      const Eigen::Vector3d p1 = q % 10 == 0 ? p0 : Eigen::Vector3d(p0 + (q % 3 == 0 ? 2.0 : 0.2) * point());
      double brute = std::numeric_limits<double>::infinity();
      for (int t = 0; t < nt; ++t)
        brute = std::min(brute, bruteSegmentTriangle(p0, p1, mesh.vertices.col(3 * t), mesh.vertices.col(3 * t + 1),
                                                     mesh.vertices.col(3 * t + 2)));
      if (!(brute > 10 * r)) continue;
      const double len = (p1 - p0).norm();
      const Eigen::Isometry3d X = along(p0, p1);
      const g::Shape shape = len > 0 ? g::Shape::capsule(r, len) : g::Shape::sphere(r);
      const double bound = object.distanceLowerBound(shape, X);
      ASSERT_NEAR(bound + r, brute, 1e-9) << soup << " " << q;
      // A hint (the previous query's nearest triangle; out of range: ignored) changes nothing.
      int stale = q % 4 == 0 ? 1000000 : hint;
      ASSERT_EQ(object.distanceLowerBound(shape, X, std::numeric_limits<double>::infinity(), nullptr, &hint), bound);
      ASSERT_EQ(object.distanceLowerBound(shape, X, std::numeric_limits<double>::infinity(), nullptr, &stale), bound);
      ASSERT_NEAR(object.distance(shape, X).distance + r, brute, 1e-9) << soup << " " << q;
      ++compared;
    }
  }
  EXPECT_GT(compared, 400);
}

// Finger-sized capsules lying along a tessellated cylinder (a curved surface whose facets
// beneath the capsule are all nearly as near as the nearest: the case the tree's separating-axis
// bounds prune), nearly parallel to its axis or tilted, 0.1-5 mm off the surface: the capsule's
// distance on the tree equals the brute force over all triangles.
TEST(Proximity, CapsuleAlongCurvedSurfaceMatchesBruteForce) {
  const double R = 0.03, r = 0.009, len = 0.06;
  const g::TriangleMesh mesh = g::makeCylinder(R, 0.12, 96);
  const g::ObjectProximity object(mesh);
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int hint = -1;
  for (int q = 0; q < 150; ++q) {
    const double azimuth = 2 * M_PI * u01(rng), gap = 1e-4 + 5e-3 * u01(rng);
    const double tilt = (q % 3 == 0 ? 0.6 : 0.05) * (u01(rng) - 0.5);
    const Eigen::Vector3d radial(std::cos(azimuth), std::sin(azimuth), 0.0);
    const Eigen::Vector3d tangent(-radial.y(), radial.x(), 0.0);
    const Eigen::Vector3d axis = (Eigen::Vector3d::UnitZ() + tilt * (u01(rng) < 0.5 ? radial : tangent)).normalized();
    // The capsule's centre at the gap above the facets' plane (inscribed radius R cos(pi / 96)
    // below R) plus what the tilt lifts: the brute force says how far it really is.
    const Eigen::Vector3d centre = (R + r + gap + 0.5 * len * std::abs(axis.dot(radial))) * radial +
                                   Eigen::Vector3d(0, 0, 0.04 * (u01(rng) - 0.5));
    const Eigen::Vector3d p0 = centre - 0.5 * len * axis, p1 = centre + 0.5 * len * axis;
    double brute = std::numeric_limits<double>::infinity();
    for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t)
      brute = std::min(brute, bruteSegmentTriangle(p0, p1, mesh.vertices.col(mesh.triangles(0, t)),
                                                   mesh.vertices.col(mesh.triangles(1, t)),
                                                   mesh.vertices.col(mesh.triangles(2, t))));
    ASSERT_GT(brute, r) << q;
    const Eigen::Isometry3d X = along(p0, p1);
    const g::Shape capsule = g::Shape::capsule(r, len);
    ASSERT_NEAR(object.distanceLowerBound(capsule, X), brute - r, 1e-9) << q;
    ASSERT_NEAR(object.distanceLowerBound(capsule, X, std::numeric_limits<double>::infinity(), nullptr, &hint), brute - r, 1e-9) << q;
    ASSERT_NEAR(object.distance(capsule, X).distance, brute - r, 1e-9) << q;
  }
}

// The cheap distance bound never exceeds FCL's distance, and equals it for spheres and capsules
// (the shapes whose enclosing capsule is the shape itself).
TEST(Proximity, DistanceLowerBound) {
  const g::TriangleMesh mug = g::makeMug();
  const g::ObjectProximity object(mug);
  Eigen::Matrix3Xd tetra(3, 4);
  tetra << -0.01, 0.01, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0.01;
  const std::vector<g::Shape> shapes = {g::Shape::sphere(0.008), g::Shape::capsule(0.006, 0.03),
                                        g::Shape::cylinder(0.009, 0.06), g::Shape::box({0.02, 0.012, 0.05}),
                                        g::Shape::convex(tetra)};
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n(0.0, 1.0);
  int compared = 0;
  std::map<int, int> exact_count;  // by shape type
  std::vector<int> hints(shapes.size(), -1);
  for (int i = 0; i < 600; ++i) {
    const g::Shape& shape = shapes[static_cast<std::size_t>(i) % shapes.size()];
    Eigen::Isometry3d X = randomRotation(rng);
    X.translation() = Eigen::Vector3d(0, 0, 0.045) + 0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const g::DistanceResult exact = object.distance(shape, X);
    bool is_exact = false;
    const double bound = object.distanceLowerBound(shape, X, std::numeric_limits<double>::infinity(), &is_exact);
    // Hints carried from the previous pose of the same shape (as closing does): same distances.
    int& hint = hints[static_cast<std::size_t>(i) % shapes.size()];
    ASSERT_EQ(object.distanceLowerBound(shape, X, std::numeric_limits<double>::infinity(), nullptr, &hint), bound) << i;
    const g::DistanceResult hinted = object.distance(shape, X, &hint);
    ASSERT_EQ(hinted.colliding, exact.colliding) << i;
    ASSERT_NEAR(hinted.distance, exact.distance, 1e-9) << i << " " << shape.typeName();
    ASSERT_GE(bound, 0.0);
    ASSERT_LE(bound, std::max(0.0, exact.distance) + 1e-7) << i;
    // Exact where it says so: spheres and capsules clear of the mug always, cylinders when
    // their side is nearest; never boxes and hulls (separating-axis bounds).
    const g::Shape::Type type = shape.type();
    if (is_exact) {
      ++exact_count[static_cast<int>(type)];
      ASSERT_NEAR(bound, exact.distance, 1e-12) << i << " " << shape.typeName();
    }
    if (!exact.colliding && exact.distance > 0 && (type == g::Shape::Type::Sphere || type == g::Shape::Type::Capsule)) {
      ASSERT_TRUE(is_exact) << i;
    }
    if (type == g::Shape::Type::Box || type == g::Shape::Type::Convex) {
      ASSERT_FALSE(is_exact) << i;
    }
    if (!exact.colliding && (shape.type() == g::Shape::Type::Sphere || shape.type() == g::Shape::Type::Capsule)) {
      // Reference: point distances (FCL, a 1e-7 m sphere) at 201 points of the segment, minus
      // the radius (FCL's own capsule distance is up to ~3e-5 m long: GJK on a curved shape).
      const bool capsule = shape.type() == g::Shape::Type::Capsule;
      const Eigen::Vector3d half = X.linear() * Eigen::Vector3d(0, 0, capsule ? 0.015 : 0.0);
      double sampled = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 200; ++k) {
        const Eigen::Vector3d p = X.translation() - half + (k / 100.0) * half;
        sampled = std::min(sampled, object.distance(g::Shape::sphere(1e-7), at(p)).distance + 1e-7);
      }
      sampled -= capsule ? 0.006 : 0.008;
      ASSERT_LE(bound, sampled + 1e-7) << i;
      ASSERT_GE(bound, sampled - (capsule ? 1e-4 : 1e-7)) << i;  // 0.15 mm sample spacing
      ++compared;
    }
    // A cap prunes: the result is the bound or at least the cap.
    const double capped = object.distanceLowerBound(shape, X, 0.5 * bound);
    ASSERT_GE(capped, 0.5 * bound - 1e-12) << i;
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(exact_count[static_cast<int>(g::Shape::Type::Sphere)], 50);
  EXPECT_GT(exact_count[static_cast<int>(g::Shape::Type::Capsule)], 50);
  EXPECT_GT(exact_count[static_cast<int>(g::Shape::Type::Cylinder)], 10);
}

TEST(Proximity, Contains) {
  const g::ObjectProximity mug(g::makeMug());
  EXPECT_TRUE(mug.contains({0.033, 0, 0.05}));   // in the wall
  EXPECT_FALSE(mug.contains({0, 0, 0.05}));      // in the cup's hollow
  EXPECT_TRUE(mug.contains({0, 0, 0.003}));      // in the bottom
  EXPECT_FALSE(mug.contains({0.2, 0, 0.05}));
  EXPECT_TRUE(mug.contains({0.035 + 0.01 + 0.0225, 0, 0.0475}));  // in the handle tube
}

// Inside a box iff every |p_i| < h_i, over random points in and around it (those within 1 um
// of a face plane skipped); a point outside an open mesh's bounding box is outside, whatever
// its rays' parity.
TEST(Proximity, ContainsClosedFormAndOutsideTheBoundingBox) {
  const Eigen::Vector3d size(0.04, 0.06, 0.1), h = 0.5 * size;
  const g::TriangleMesh box = g::makeBox(size);
  const g::ObjectProximity object(box);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int inside = 0, outside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d p(u(rng) * h.x(), u(rng) * h.y(), u(rng) * h.z());
    if (((p.cwiseAbs() - h).cwiseAbs().array() < 1e-6).any()) continue;
    const bool expected = (p.cwiseAbs().array() < h.array()).all();
    EXPECT_EQ(object.contains(p), expected) << p.transpose();
    (expected ? inside : outside) += 1;
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 1500);
  // An open mesh, a flat square at z = 0: points under it are outside its bounding box (two of
  // their three rays cross the square once, an odd parity).
  g::TriangleMesh square;
  square.vertices.resize(3, 4);
  square.vertices << -0.5, 0.5, 0.5, -0.5, -0.5, -0.5, 0.5, 0.5, 0, 0, 0, 0;
  square.triangles.resize(3, 2);
  square.triangles << 0, 0, 1, 2, 2, 3;
  const g::ObjectProximity sheet(square);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d p(0.05 * u(rng), 0.05 * u(rng), -0.01 - 0.05 * std::abs(u(rng)));
    EXPECT_FALSE(sheet.contains(p)) << p.transpose();
  }
}

TEST(Proximity, BadInput) {
  auto expectThrow = [](auto f, const std::string& text) {
    try {
      f();
      ADD_FAILURE() << "no throw, expected " << text;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    }
  };
  expectThrow([] { g::ObjectProximity o{g::TriangleMesh{}}; }, "object: mesh has no triangles");
  g::TriangleMesh bad = g::makeBox({1, 1, 1});
  bad.vertices(0, 0) = std::nan("");
  expectThrow([&] { g::ObjectProximity o{bad}; }, "NaN or infinite");
  expectThrow([] { g::Shape::sphere(-1); }, "sphere radius: expected a finite number > 0");
  expectThrow([] { g::Shape::box({1, 0, 1}); }, "box size");
  expectThrow([] { g::Shape::capsule(0.1, -1); }, "capsule length");
  expectThrow([] { g::Shape::cylinder(0.1, INFINITY); }, "cylinder length");
  g::ProximityOptions options;
  options.distance_bv = g::BvType::OBB;
  expectThrow([&] { g::ObjectProximity o(g::makeBox({1, 1, 1}), options); },
              "distance_bv: OBB does not support distance");
}

// Collision of convex shapes (the convex sweep's GJK held at the start) against FCL's mesh-mesh
// collision of the same hull as a mesh, at random poses across the bundled mug's surface (from
// 2 cm behind it to 4 cm in front), and of a hull barely clear of or into a face.
TEST(Proximity, ConvexCollidesMatchesMeshCollision) {
  const g::TriangleMesh mug = g::makeMug();
  const g::ObjectProximity object(mug);
  const g::SurfaceSamples samples = surfaceSamples(mug, 1500, 4);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  // The hull at sample i, 2 cm behind to 4 cm in front of the surface: whether it collides, as
  // the same hull as a mesh says.
  auto collides = [&](const g::Shape& hull, int i) {
    const g::Shape mesh = g::Shape::mesh(*hull.triangleMesh());
    Eigen::Isometry3d X = randomRotation(rng);
    X.translation() = samples.points.col(i) + 0.06 * (u01(rng) - 0.3) * samples.normals.col(i);
    const bool hit = object.collides(hull, X);
    EXPECT_EQ(hit, object.collides(mesh, X)) << i;
    return hit;
  };
  int colliding = 0;
  for (int i = 0; i < samples.points.cols(); ++i)
    colliding += collides(randomHull(rng, Eigen::Vector3d(0.01, 0.003, 0.02), 16), i) ? 1 : 0;
  EXPECT_GT(colliding, 300);
  EXPECT_LT(colliding, 1300);  // measured: 1119 of 1500
  // Hulls of 100 vertices (support by descent over their edges), the same check.
  int large_colliding = 0;
  for (int i = 0; i < 400; ++i) {
    const g::Shape hull = ellipsoidHull(rng, Eigen::Vector3d(0.01, 0.003, 0.02), 100);
    ASSERT_EQ(hull.triangleMesh()->vertices.cols(), 100);
    large_colliding += collides(hull, i) ? 1 : 0;
  }
  EXPECT_GT(large_colliding, 80);
  EXPECT_LT(large_colliding, 380);
  // A tetrahedron with its apex 1 um above / below the cube's +x face.
  const g::ObjectProximity cube(g::makeBox({1, 1, 1}));
  const Eigen::Matrix<double, 3, 4> tetra = (Eigen::Matrix<double, 3, 4>() << 0, 0.1, 0.1, 0.1,
                                             0, 0.1, -0.1, 0, 0, -0.1, -0.1, 0.1).finished();
  EXPECT_FALSE(cube.collides(g::Shape::convex(tetra), at({0.5 + 1e-6, 0.2, 0.1})));
  EXPECT_TRUE(cube.collides(g::Shape::convex(tetra), at({0.5 - 1e-6, 0.2, 0.1})));
}

// The hull of a prism on a regular polygon of `sides` (radius 1 cm, 3 cm tall): flat caps of
// tied vertices along +-z.
g::TriangleMesh prismHull(int sides) {
  Eigen::Matrix3Xd points(3, 2 * sides);
  for (int k = 0; k < 2 * sides; ++k) {
    const double a = 2 * M_PI * (k % sides) / sides;
    points.col(k) = Eigen::Vector3d(0.01 * std::cos(a), 0.01 * std::sin(a), k < sides ? -0.015 : 0.015);
  }
  return g::convexHull(points);
}

// Support by descent from the tabulated start of a direction's cell: the minimum of d . x over
// the vertices, as a scan finds it, for hulls of 40-300 vertices (random on ellipsoids, and a
// box's 8 corners with points on its faces: flat faces, many ties), random directions at scales
// from 1e-200 to 1e200, the cube's axes and diagonals (cell boundaries) and a zero or NaN
// direction (a valid vertex, no crash).
TEST(Proximity, DescentFromDirectionCellsFindsTheScanMinimum) {
  namespace gi = graspsynth::geometry::internal;
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::vector<Eigen::Vector3d> fixed;
  for (int x = -1; x <= 1; ++x)
    for (int y = -1; y <= 1; ++y)
      for (int z = -1; z <= 1; ++z)
        if (x || y || z) fixed.emplace_back(x, y, z);
  int descended = 0;
  for (int h = 0; h < 60; ++h) {
    const int count = 40 + static_cast<int>(u01(rng) * 260);
    g::TriangleMesh hull;
    if (h % 2 == 0) {
      hull = *ellipsoidHull(rng, Eigen::Vector3d(0.01, 0.003, 0.02), count).triangleMesh();
    } else {
      hull = prismHull(count / 2);
    }
    const gi::ConvexPolytope polytope(hull);
    if (polytope.vertices.cols() <= gi::ConvexPolytope::kScanBelow) continue;
    ++descended;
    std::vector<Eigen::Vector3d> directions = fixed;
    for (int k = 0; k < 300; ++k)
      directions.push_back(std::pow(10.0, 400 * u01(rng) - 200) * Eigen::Vector3d(n01(rng), n01(rng), n01(rng)));
    for (const Eigen::Vector3d& d : directions) {
      const Eigen::RowVectorXd x = d.transpose() * polytope.vertices;
      const double tol = 1e-14 * d.norm() * polytope.vertices.cwiseAbs().maxCoeff();
      for (int start : {-1, 0, static_cast<int>(polytope.vertices.cols()) - 1}) {
        const int j = polytope.lowest(d, start);
        ASSERT_GE(j, 0);
        ASSERT_LT(j, polytope.vertices.cols());
        ASSERT_LE(x[j] - x.minCoeff(), tol) << "hull " << h << " start " << start << " d " << d.transpose();
      }
    }
    for (const Eigen::Vector3d& d : {Eigen::Vector3d::Zero().eval(), Eigen::Vector3d::Constant(std::nan("")).eval()}) {
      const int j = polytope.lowest(d);
      EXPECT_GE(j, 0);
      EXPECT_LT(j, polytope.vertices.cols());
    }
  }
  EXPECT_GE(descended, 50);
}

// The scan of small polytopes (at most 32 vertices, four or two at a time): the first vertex of
// the least d . x exactly as a scalar loop over Eigen's dot finds it (the same values, the same
// tie-break), for random hulls of 4-32 points and prisms (tied caps), random and axis directions.
TEST(Proximity, VertexScanIsTheScalarScan) {
  namespace gi = graspsynth::geometry::internal;
  std::mt19937_64 rng(22);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int ties = 0;
  for (int h = 0; h < 200; ++h) {
    g::TriangleMesh hull;
    if (h % 4 == 3) {
      hull = prismHull(3 + h % 14);
    } else {
      hull = *randomHull(rng, Eigen::Vector3d(0.01, 0.003, 0.02), 4 + h % 29).triangleMesh();
    }
    const gi::ConvexPolytope polytope(hull);
    ASSERT_LE(polytope.vertices.cols(), gi::ConvexPolytope::kScanBelow);
    std::vector<Eigen::Vector3d> directions{Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                            Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()};
    for (int k = 0; k < 100; ++k) directions.emplace_back(n01(rng), n01(rng), n01(rng));
    for (const Eigen::Vector3d& d : directions) {
      int expected = 0;
      double least = d.dot(polytope.vertices.col(0));
      int at_least = 1;
      for (Eigen::Index j = 1; j < polytope.vertices.cols(); ++j) {
        const double x = d.dot(polytope.vertices.col(j));
        if (x < least) least = x, expected = static_cast<int>(j), at_least = 1;
        else if (x == least) ++at_least;
      }
      ties += at_least > 1 ? 1 : 0;
      ASSERT_EQ(polytope.lowest(d), expected) << "hull " << h << " d " << d.transpose();
    }
  }
  EXPECT_GT(ties, 50);  // the prisms' caps along +-z
}

// A hull's least d . x (ConvexPolytope::least) and its support (Shape::support, the largest):
// exactly Eigen's minCoeff / maxCoeff of the products for scanned hulls (4-32 vertices), the
// minimum to rounding for descended ones (40-300), over random hulls, prisms (tied caps) and
// random and axis directions; the sweeps' and collision tests' extents (rotatedExtent) use it.
TEST(Proximity, LeastProductIsTheVertexMinimum) {
  namespace gi = graspsynth::geometry::internal;
  std::mt19937_64 rng(35);
  std::normal_distribution<double> n01(0.0, 1.0);
  int scanned = 0, descended = 0;
  for (int h = 0; h < 120; ++h) {
    const int count = h < 60 ? 4 + h % 29 : 40 + 4 * (h - 60);
    const g::Shape shape = h % 5 == 4 ? g::Shape::convex(prismHull(count / 2 + 2).vertices)
                           : h < 60  ? randomHull(rng, Eigen::Vector3d(0.01, 0.003, 0.02), count)
                                     : ellipsoidHull(rng, Eigen::Vector3d(0.01, 0.003, 0.02), count);
    const gi::ConvexPolytope polytope(*shape.triangleMesh());
    const bool scan = polytope.vertices.cols() <= gi::ConvexPolytope::kScanBelow;
    (scan ? scanned : descended) += 1;
    std::vector<Eigen::Vector3d> directions{Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitZ(),
                                            Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY()};
    for (int k = 0; k < 100; ++k) directions.emplace_back(n01(rng), n01(rng), n01(rng));
    for (const Eigen::Vector3d& d : directions) {
      const Eigen::RowVectorXd x = d.transpose() * polytope.vertices;
      const double tol = scan ? 0.0 : 1e-14 * d.norm() * polytope.vertices.cwiseAbs().maxCoeff();
      const double least = polytope.least(d);
      ASSERT_GE(least, x.minCoeff()) << "hull " << h << " d " << d.transpose();
      ASSERT_LE(least, x.minCoeff() + tol) << "hull " << h << " d " << d.transpose();
      const double support = shape.support(d);
      ASSERT_LE(support, x.maxCoeff()) << "hull " << h << " d " << d.transpose();
      ASSERT_GE(support, x.maxCoeff() - tol) << "hull " << h << " d " << d.transpose();
    }
  }
  EXPECT_GE(scanned, 50);
  EXPECT_GE(descended, 50);
}

// The any-hit ray query (collides' chords) against every triangle: true exactly when the nearest
// crossing is within the length, over 3000 random segments about the mug (lengths 0 to 10 cm).
TEST(Proximity, RayCrossesMatchesBruteForce) {
  const g::TriangleMesh mug = g::makeMug();
  const graspsynth::geometry::internal::TriangleBvh tree(mug);
  std::mt19937_64 rng(34);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int crossing = 0, compared = 0;
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3d o = Eigen::Vector3d(0, 0, 0.045) + 0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    const Eigen::Vector3d d = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    const double len = 0.1 * u01(rng);
    const auto nearest = g::raycastAllTriangles(mug, o, d);
    if (nearest && std::abs(nearest->distance - len) < 1e-12) continue;  // a tie with the end
    ++compared;
    const bool expected = nearest && nearest->distance <= len;
    ASSERT_EQ(tree.crosses(o, d, len), expected) << i;
    crossing += expected ? 1 : 0;
  }
  EXPECT_GT(compared, 2990);
  EXPECT_GT(crossing, 300);  // measured: 493
  EXPECT_LT(crossing, 2000);
}

// Distance of convex shapes (the library's GJK per triangle) against FCL's mesh-mesh distance
// of the same hull as a mesh (triangle-triangle distances, exact), at random poses up to 3 cm in
// front of the bundled mug's surface: the same distance, nearest points that far apart, the
// object's on the triangle reported.
TEST(Proximity, ConvexDistanceMatchesMeshDistance) {
  const g::TriangleMesh mug = g::makeMug();
  const g::ObjectProximity object(mug);
  const g::SurfaceSamples samples = surfaceSamples(mug, 400, 6);
  std::mt19937_64 rng(10);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int separated = 0;
  for (int i = 0; i < samples.points.cols(); ++i) {
    // Every other hull of 60 vertices (support by descent over their edges).
    const Eigen::Vector3d sigma(0.005, 0.002, 0.01);
    const g::Shape hull = i % 2 == 0 ? randomHull(rng, sigma, 16) : ellipsoidHull(rng, sigma, 60);
    const g::Shape mesh = g::Shape::mesh(*hull.triangleMesh());
    Eigen::Isometry3d X = randomRotation(rng);
    X.translation() = samples.points.col(i) + (0.005 + 0.03 * u01(rng)) * samples.normals.col(i);
    const g::DistanceResult a = object.distance(hull, X), b = object.distance(mesh, X);
    ASSERT_EQ(a.colliding, b.colliding) << i;
    if (a.colliding) continue;
    ++separated;
    EXPECT_NEAR(a.distance, b.distance, 1e-9) << i;
    EXPECT_NEAR((a.p_object_on_object - a.p_object_on_shape).norm(), a.distance, 1e-9) << i;
    ASSERT_GE(a.triangle, 0);
    const Eigen::Vector3d v = mug.vertices.col(mug.triangles(0, a.triangle));
    EXPECT_NEAR(object.faceNormals().col(a.triangle).dot(a.p_object_on_object - v), 0.0, 1e-12) << i;
  }
  EXPECT_GT(separated, 200);
}

// The flat face a point of a box or convex shape lies on: its outward normal inside a face (a
// hull's coplanar triangles are one face), zero on an edge or corner, off the surface, and for
// round shapes.
TEST(Proximity, FaceNormalAt) {
  const g::Shape box = g::Shape::box({0.2, 0.4, 0.6});
  Eigen::Matrix3Xd corners(3, 8);
  for (int k = 0; k < 8; ++k)
    corners.col(k) = Eigen::Vector3d(k & 1 ? 0.1 : -0.1, k & 2 ? 0.2 : -0.2, k & 4 ? 0.3 : -0.3);
  const g::Shape hull = g::Shape::convex(corners);
  for (const g::Shape* s : {&box, &hull}) {
    EXPECT_TRUE(s->faceNormalAt({0.1, 0.05, -0.1}, 1e-6).isApprox(Eigen::Vector3d::UnitX(), 1e-12))
        << s->typeName();
    EXPECT_TRUE(
        s->faceNormalAt({0.03, -0.2 + 5e-7, 0.29}, 1e-6).isApprox(-Eigen::Vector3d::UnitY(), 1e-12));
    // Across the diagonal of the face's two triangles: still the face.
    EXPECT_TRUE(s->faceNormalAt({-0.05, 0.1, 0.3}, 1e-6).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
    EXPECT_TRUE(s->faceNormalAt({0.1, 0.2, 0.0}, 1e-6).isZero());       // an edge
    EXPECT_TRUE(s->faceNormalAt({0.1, -0.2, 0.3}, 1e-6).isZero());      // a corner
    EXPECT_TRUE(s->faceNormalAt({0.0, 0.0, 0.0}, 1e-6).isZero());       // inside
    EXPECT_TRUE(s->faceNormalAt({0.1 + 1e-5, 0.0, 0.0}, 1e-6).isZero());  // off the surface
  }
  EXPECT_TRUE(g::Shape::sphere(0.1).faceNormalAt({0.1, 0, 0}, 1e-6).isZero());
}

// Shape::contains against each shape's closed form on 4000 random points of its bounding box
// (and a margin's band: a point 1 mm inside a face is held with margin 0.5 mm, not with 2 mm);
// a hull of a box's corners holds what the box holds; a mesh shape holds nothing.
TEST(Proximity, ShapeContainsClosedForm) {
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  const double r = 0.1, half = 0.1;
  const g::Shape box = g::Shape::box({0.2, 0.3, 0.4});
  Eigen::Matrix3Xd corners(3, 8);
  for (int k = 0; k < 8; ++k)
    corners.col(k) = Eigen::Vector3d(k & 1 ? 0.1 : -0.1, k & 2 ? 0.15 : -0.15, k & 4 ? 0.2 : -0.2);
  const g::Shape hull = g::Shape::convex(corners);
  const g::Shape sphere = g::Shape::sphere(r), capsule = g::Shape::capsule(r, 2 * half),
                 cylinder = g::Shape::cylinder(r, 2 * half);
  int inside[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Vector3d p(u(rng), u(rng), u(rng));
    const double m = i % 2 ? 0.0 : 0.01;
    const bool in_box = (Eigen::Vector3d(0.1, 0.15, 0.2) - p.cwiseAbs()).minCoeff() > m;
    EXPECT_EQ(box.contains(p, m), in_box) << i;
    EXPECT_EQ(hull.contains(p, m), in_box) << i;
    const bool in_sphere = p.norm() < r - m;
    EXPECT_EQ(sphere.contains(p, m), in_sphere) << i;
    const double axial = std::max(0.0, std::abs(p.z()) - half);
    const bool in_capsule = std::hypot(std::hypot(p.x(), p.y()), axial) < r - m;
    EXPECT_EQ(capsule.contains(p, m), in_capsule) << i;
    const bool in_cylinder = std::hypot(p.x(), p.y()) < r - m && std::abs(p.z()) < half - m;
    EXPECT_EQ(cylinder.contains(p, m), in_cylinder) << i;
    inside[0] += in_box, inside[1] += in_sphere, inside[2] += in_capsule, inside[3] += in_cylinder;
  }
  for (int k = 0; k < 4; ++k) EXPECT_GT(inside[k], 20) << k;  // both answers were asked for
  for (const g::Shape* s : {&box, &hull}) {
    EXPECT_TRUE(s->contains({0.099, 0.0, 0.0}, 0.0005)) << s->typeName();
    EXPECT_FALSE(s->contains({0.099, 0.0, 0.0}, 0.002)) << s->typeName();
  }
  EXPECT_TRUE(capsule.contains({0.0, 0.0, half + 0.09}, 0.005));   // in the cap
  EXPECT_FALSE(capsule.contains({0.0, 0.0, half + 0.09}, 0.02));
  EXPECT_FALSE(cylinder.contains({0.0, 0.0, half + 0.04}, 0.0));   // beyond the flat end
  EXPECT_FALSE(g::Shape::mesh(*hull.triangleMesh()).contains(Eigen::Vector3d::Zero()));
}
