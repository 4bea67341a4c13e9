// The physical metrics: gravity_resistance [N], torque_resistance [N m] and min_friction.
// Closed forms (a box between two soft pads, a tilted planar pair), properties over seeded
// random grasps (linear in the normal-force limit, monotone in mu, invariant under a rigid motion
// of the object frame), and the fast path against the Qhull reference on thousands of grasps.
#include "graspsynth/quality/quality.hpp"
#include "random_grasps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using namespace graspsynth::quality;
using namespace graspsynth::testing;

namespace {

int caseCount(int full) { return std::getenv("GRASPSYNTH_SANITIZED") ? full / 10 : full; }

// Two soft pads squeezing a box of half-width a along y, pad normal force <= F, torque about the
// box centre (the origin), physical units.
std::vector<Contact> padPair(double a, double mu, double tf, double F) {
  Contact c;
  c.model = ContactModel::Soft;
  c.mu = mu;
  c.torsional_friction = tf;
  c.max_normal_force = F;
  std::vector<Contact> cs{c, c};
  cs[0].point = Eigen::Vector3d(0, -a, 0);
  cs[0].normal = Eigen::Vector3d(0, -1, 0);
  cs[1].point = Eigen::Vector3d(0, a, 0);
  cs[1].normal = Eigen::Vector3d(0, 1, 0);
  return cs;
}

QualityResult physical(const std::vector<Contact>& cs, const WrenchOptions& o, Method method = Method::Fast) {
  QualityOptions q;
  q.method = method;
  q.metrics = kForceClosure | kGravityResistance | kTorqueResistance | kMinFriction;
  q.explicit_metrics = true;
  return evaluate(cs, o, q);
}

}  // namespace

// Zero torque about the centre forces T1 = T2 = T (tangential, the pads' 8-gons) and a net force
// (N1 - N2) y + 2T: with the larger normal force at F the other is F - s|d_y|, and
// s |d_t| / 2 <= mu c (F - s |d_y|), c = cos(pi/8) the 8-gon's inradius factor. The worst
// direction gives F / sqrt(1 + (2 mu c)^-2). A pure torque: f1 = -f2, per pad
// |T| / (mu c) + |m| / tf <= F, torque (2 a |T|, 2 |m|): F / sqrt((2 a mu c)^-2 + (2 tf)^-2).
TEST(PhysicalMetrics, BoxBetweenTwoSoftPadsByHand) {
  const double c = std::cos(M_PI / 8);
  for (const double F : {1.0, 10.0, 70.0})
    for (const double mu : {0.3, 0.5, 1.0})
      for (const double a : {0.02, 0.05}) {
        const double tf = 2.0 / 3.0 * mu * 0.0075;
        const auto cs = padPair(a, mu, tf, F);
        const double g = F / std::sqrt(1 + 1 / std::pow(2 * mu * c, 2));
        const double t = F / std::sqrt(1 / std::pow(2 * a * mu * c, 2) + 1 / std::pow(2 * tf, 2));
        for (const Method m : {Method::Fast, Method::Qhull}) {
          const QualityResult r = physical(cs, WrenchOptions{}, m);
          ASSERT_TRUE(r.force_closure);
          EXPECT_NEAR(r.gravity_resistance, g, 1e-9 * F) << "F " << F << " mu " << mu << " " << toString(m);
          EXPECT_NEAR(r.torque_resistance, t, 1e-9 * F) << "F " << F << " mu " << mu << " " << toString(m);
          EXPECT_LT(r.min_friction, 1e-5) << "an antipodal soft pair holds with any friction";
        }
        // The torque scale of the unitless metrics does not enter the physical ones.
        WrenchOptions scaled;
        scaled.torque_scale = 1 / 0.07;
        EXPECT_NEAR(physical(cs, scaled).gravity_resistance, g, 1e-9 * F);
        EXPECT_NEAR(physical(cs, scaled).torque_resistance, t, 1e-9 * F);
      }
}

// Pads off the centre of mass by e (the grasp line misses the torque reference): a force along
// the line's normal now needs a torque the pads can only give through torsion, so the payload
// drops, while the unitless epsilon_l1 with torque / max_radius barely moves.
TEST(PhysicalMetrics, OffCentreGraspLosesPayload) {
  const auto cs = padPair(0.035, 0.5, 0.0025, 10.0);
  double last = 1e9;
  for (const double e : {0.0, 0.005, 0.01, 0.02}) {
    WrenchOptions o;
    o.torque_reference = Eigen::Vector3d(0, 0, e);
    const double g = physical(cs, o).gravity_resistance;
    EXPECT_LT(g, last);
    last = g;
  }
  // At 2 cm a force along x is a torque 0.02 F_x about y (the pad axis): torsion only, at most
  // 2 tf F = 0.05 N m, so F_x <= 2.5 N.
  WrenchOptions o;
  o.torque_reference = Eigen::Vector3d(0, 0, 0.02);
  EXPECT_LE(physical(cs, o).gravity_resistance, 2 * 0.0025 * 10 / 0.02 + 1e-9);
}

// A force group's contacts share one normal-force budget. Closed forms: a contact repeated in
// its own group changes nothing (conv(0, C, C) = conv(0, C)); repeated without a group it
// doubles everything (C + C = 2 C for a convex C containing 0). Two different contacts of one
// group lie between the two budgets: conv(0, A, B) holds (A + B) / 2 and lies in A + B, so the
// grouped metric is between half the ungrouped one and the ungrouped one. Both methods, the
// groups' contacts not adjacent.
TEST(PhysicalMetrics, ForceGroupsShareTheGripForce) {
  const double c = std::cos(M_PI / 8);
  for (const double F : {1.0, 70.0}) {
    const auto pair = padPair(0.03, 0.5, 0.0025, F);
    const double g = F / std::sqrt(1 + 1 / std::pow(2 * 0.5 * c, 2));
    // Pad 0 twice (in group 7, the copy last), pad 1 once.
    auto grouped = pair;
    grouped.push_back(pair[0]);
    grouped[0].force_group = grouped[2].force_group = 7;
    auto separate = grouped;
    separate[0].force_group = separate[2].force_group = -1;
    auto both = separate;  // each pad twice, no groups: twice the pair
    both.push_back(pair[1]);
    for (const Method m : {Method::Fast, Method::Qhull}) {
      const QualityResult r = physical(grouped, WrenchOptions{}, m), one = physical(pair, WrenchOptions{}, m);
      EXPECT_NEAR(r.gravity_resistance, g, 1e-9 * F) << toString(m);
      EXPECT_NEAR(r.torque_resistance, one.torque_resistance, 1e-9 * F) << toString(m);
    }
    // (Four soft contacts exceed the Qhull reference's default Minkowski budget: fast only.)
    const QualityResult one = physical(pair, WrenchOptions{}), two = physical(both, WrenchOptions{});
    EXPECT_NEAR(two.gravity_resistance, 2 * g, 2e-9 * F);
    EXPECT_NEAR(two.torque_resistance, 2 * one.torque_resistance, 2e-9 * F);
    // Without the group pad 0 may push 2F, but pad 1 still limits both metrics (the worst force
    // direction and a pure torque load the two pads alike): the pair's values.
    const QualityResult s = physical(separate, WrenchOptions{});
    EXPECT_NEAR(s.gravity_resistance, g, 1e-9 * F);
    EXPECT_NEAR(s.torque_resistance, one.torque_resistance, 1e-9 * F);
  }
  std::mt19937_64 rng(77);
  int checked = 0;
  for (int i = 0; i < caseCount(300); ++i) {
    auto cs = randomGeneralGrasp(rng, 3 + i % 2);
    const double F = 1 + 20 * std::abs(randomUnit(rng).x());
    for (auto& x : cs) x.max_normal_force = F, x.model = i % 2 ? ContactModel::Soft : ContactModel::Point, x.torsional_friction = 0.05;
    WrenchOptions o;
    o.cone_edges = 4;
    o.torque_reference = 0.2 * randomUnit(rng);
    auto grouped = cs;
    grouped[0].force_group = grouped.back().force_group = 0;
    const QualityResult u = physical(cs, o), r = physical(grouped, o);
    const double tol = 1e-7 * (1 + u.gravity_resistance);
    if (cs.size() == 3 && i % 4 < 2) {  // the Qhull reference (Minkowski enumeration): small grasps
      const QualityResult q = physical(grouped, o, Method::Qhull);
      EXPECT_NEAR(r.gravity_resistance, q.gravity_resistance, tol) << i;
      EXPECT_NEAR(r.torque_resistance, q.torque_resistance, 1e-7 * (1 + u.torque_resistance)) << i;
    }
    EXPECT_LE(r.gravity_resistance, u.gravity_resistance + tol) << i;
    EXPECT_GE(r.gravity_resistance, 0.5 * u.gravity_resistance - tol) << i;
    EXPECT_LE(r.torque_resistance, u.torque_resistance + tol) << i;
    EXPECT_GE(r.torque_resistance, 0.5 * u.torque_resistance - tol) << i;
    // The unitless metrics do not see the groups.
    QualityOptions qo;
    qo.metrics = kEpsilonL1 | kEpsilonLinf;
    qo.explicit_metrics = true;
    const QualityResult a = evaluate(cs, o, qo), b = evaluate(grouped, o, qo);
    EXPECT_EQ(a.epsilon_l1, b.epsilon_l1) << i;
    EXPECT_EQ(a.epsilon_linf, b.epsilon_linf) << i;
    checked += u.gravity_resistance > 0 && r.gravity_resistance < u.gravity_resistance * (1 - 1e-6);
  }
  EXPECT_GT(checked, caseCount(300) / 20) << "too few grasps where the group lowers the metric";
}

// Nguyen: two point contacts in the plane whose normals are tilted by alpha off their common
// line are force-closure iff alpha < atan(mu): min_friction = tan(alpha).
TEST(PhysicalMetrics, MinFrictionOfATiltedPlanarPair) {
  for (const double alpha : {0.05, 0.2, 0.4, 0.7}) {
    Contact c;
    c.mu = 0.9;
    std::vector<Contact> cs{c, c};
    cs[0].point = Eigen::Vector3d(-1, 0, 0);
    cs[0].normal = Eigen::Vector3d(-std::cos(alpha), std::sin(alpha), 0);
    cs[1].point = Eigen::Vector3d(1, 0, 0);
    cs[1].normal = Eigen::Vector3d(std::cos(alpha), std::sin(alpha), 0);
    WrenchOptions o;
    o.planar = true;
    for (const Method m : {Method::Fast, Method::Qhull}) {
      const QualityResult r = physical(cs, o, m);
      EXPECT_EQ(r.force_closure, std::tan(alpha) < 0.9);
      if (std::tan(alpha) < kMaxFriction) {
        EXPECT_NEAR(r.min_friction, std::tan(alpha), 2e-6) << alpha << " " << toString(m);
      }
    }
  }
  // Frictionless and not force-closure at mu = 0: nothing to scale, a note instead of a value.
  Contact c;
  c.mu = 0;
  std::vector<Contact> cs{c, c};
  cs[1].point = Eigen::Vector3d(0, 0, 1);
  const QualityResult r = physical(cs, WrenchOptions{});
  EXPECT_FALSE(r.computed & kMinFriction);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_NE(r.notes.back().find("min_friction"), std::string::npos);
}

// Properties over seeded random grasps: gravity and torque resistance are positively
// homogeneous in the normal-force limits, non-decreasing in mu, and invariant under a rigid
// motion of the object frame (contacts and torque reference moved together); min_friction is
// the threshold of force closure.
TEST(PhysicalMetrics, PropertiesOverRandomGrasps) {
  std::mt19937_64 rng(2024);
  int checked = 0;
  for (int i = 0; i < caseCount(400); ++i) {
    auto cs = randomGeneralGrasp(rng, 2 + i % 3);
    for (auto& c : cs) {
      c.model = i % 2 ? ContactModel::Soft : ContactModel::Point;
      c.torsional_friction = 0.05;
      c.max_normal_force = 5 + 10 * std::abs(randomUnit(rng).x());
    }
    WrenchOptions o;
    o.cone_edges = 4 + i % 5;
    o.torque_reference = 0.2 * randomUnit(rng);
    const QualityResult r = physical(cs, o);
    if (!r.force_closure) {
      EXPECT_EQ(r.gravity_resistance, 0.0);
      EXPECT_EQ(r.torque_resistance, 0.0);
      continue;
    }
    ++checked;
    const double tol = 1e-7 * (1 + r.gravity_resistance);
    // Linear in the grip force.
    auto scaled = cs;
    for (auto& c : scaled) c.max_normal_force *= 3.5;
    const QualityResult s = physical(scaled, o);
    EXPECT_NEAR(s.gravity_resistance, 3.5 * r.gravity_resistance, 3.5 * tol) << i;
    EXPECT_NEAR(s.torque_resistance, 3.5 * r.torque_resistance, 3.5 * tol) << i;
    EXPECT_NEAR(s.min_friction, r.min_friction, 1e-5) << i;
    // Monotone in mu.
    auto more = cs;
    for (auto& c : more) c.mu *= 1.3;
    const QualityResult m = physical(more, o);
    EXPECT_GE(m.gravity_resistance, r.gravity_resistance - tol) << i;
    EXPECT_GE(m.torque_resistance, r.torque_resistance - tol) << i;
    // Moving the object frame: a translation changes nothing (the contact frames' tangents are
    // fixed axes, README "Contact frame"); a rotation turns the linearized cones about their
    // normals. A k-gon cone of mu lies between the circular cones of mu cos(pi/k) and mu, in any
    // orientation, so the rotated grasp's metrics lie between the unrotated ones at
    // mu cos(pi/k) and mu / cos(pi/k) (the metrics are monotone in mu).
    auto moved = cs;
    const Eigen::Vector3d shift = 0.5 * randomUnit(rng);
    for (auto& c : moved) c.point += shift;
    WrenchOptions om = o;
    om.torque_reference += shift;
    const QualityResult t = physical(moved, om);
    EXPECT_NEAR(t.gravity_resistance, r.gravity_resistance, tol) << i;
    EXPECT_NEAR(t.torque_resistance, r.torque_resistance, tol) << i;
    EXPECT_NEAR(t.min_friction, r.min_friction, 1e-5) << i;
    if (i % 4 == 0) {
      const Eigen::Isometry3d X = randomPose(rng);
      auto turned = cs;
      for (auto& c : turned) {
        c.point = X * c.point;
        c.normal = X.linear() * c.normal;
      }
      WrenchOptions o64 = o, ot = o;
      o64.cone_edges = ot.cone_edges = 64;
      ot.torque_reference = X * o.torque_reference;
      const double c = std::cos(M_PI / 64);
      auto lo = cs, hi = cs;
      for (auto& x : lo) x.mu *= c;
      for (auto& x : hi) x.mu /= c;
      const QualityResult a = physical(lo, o64), z = physical(hi, o64), b = physical(turned, ot);
      EXPECT_GE(b.gravity_resistance, a.gravity_resistance - tol) << i;
      EXPECT_LE(b.gravity_resistance, z.gravity_resistance + tol) << i;
      EXPECT_GE(b.torque_resistance, a.torque_resistance - tol) << i;
      EXPECT_LE(b.torque_resistance, z.torque_resistance + tol) << i;
    }
    // min_friction is the threshold: force-closure just above it, not just below.
    double mu_max = 0;
    for (const auto& x : cs) mu_max = std::max(mu_max, x.mu);
    auto frictionAt = [&](double mu) {
      auto f = cs;
      for (auto& c : f) {
        c.torsional_friction *= mu / mu_max;
        c.mu *= mu / mu_max;
      }
      QualityOptions q;
      q.metrics = kForceClosure;
      return evaluate(f, o, q).force_closure;
    };
    EXPECT_LE(r.min_friction, mu_max + 1e-9);
    EXPECT_TRUE(frictionAt(r.min_friction * (1 + 1e-4) + 1e-6)) << i;
    if (r.min_friction > 1e-3) {
      EXPECT_FALSE(frictionAt(r.min_friction * (1 - 1e-3))) << i;
    }
  }
  EXPECT_GT(checked, caseCount(400) / 10);
}

// Fast path against the Qhull reference (the Minkowski enumeration: small grasps only), both in
// physical units with random normal-force limits, thousands of grasps.
void physicalCrossCheck(int m, int cases, unsigned seed) {
  std::mt19937_64 rng(seed);
  int fc = 0;
  for (int i = 0; i < cases; ++i) {
    auto cs = i % 3 ? randomSphereGrasp(rng, m) : randomGeneralGrasp(rng, m);
    if (m == 2 && i % 2) {  // a near-antipodal pair (two random sphere points rarely close)
      cs[1].point = (-cs[0].point + 0.3 * randomUnit(rng)).normalized();
      cs[1].normal = cs[1].point;
    }
    for (auto& c : cs) c.max_normal_force = 1 + 20 * std::abs(randomUnit(rng).x());
    if (i % 2 == 0)
      for (auto& c : cs) c.model = ContactModel::Soft, c.torsional_friction = 0.1;
    WrenchOptions o;
    o.cone_edges = m == 2 ? 4 + i % 3 : 3 + i % 2;  // the Minkowski enumeration grows as (k+3)^m
    o.torque_reference = 0.3 * randomUnit(rng);
    if (i % 7 == 0) o.edge_normalization = EdgeNormalization::UnitLength;
    if (i % 5 == 0) o.torque_scale = 0.1;
    const WrenchSet phys = physicalWrenches(primitiveWrenches(cs, o));
    const double scale = phys.wrenches.colwise().norm().maxCoeff();
    const std::string what = "m=" + std::to_string(m) + " case " + std::to_string(i);
    const double gf = gravityResistanceFast(phys), gq = gravityResistanceQhull(phys, 200000);
    const double tf = torqueResistanceFast(phys), tq = torqueResistanceQhull(phys, 200000);
    EXPECT_NEAR(gf, gq, 1e-6 * std::max(gq, 1e-3 * scale)) << what << " gravity";
    EXPECT_NEAR(tf, tq, 1e-6 * std::max(tq, 1e-3 * scale)) << what << " torque";
    // Given the primitive wrenches' force closure (evaluate's: the physical set's too), the same
    // values.
    const bool closure = forceClosureFast(primitiveWrenches(cs, o).wrenches);
    EXPECT_EQ(closure, gq > 0) << what;
    EXPECT_NEAR(gravityResistanceFast(phys, {}, closure), gq, 1e-6 * std::max(gq, 1e-3 * scale)) << what;
    EXPECT_NEAR(torqueResistanceFast(phys, {}, closure), tq, 1e-6 * std::max(tq, 1e-3 * scale)) << what;
    if (i % 4 == 0) {
      const WrenchSet set = primitiveWrenches(cs, o);
      const MinFriction a = minFriction(set, false), b = minFriction(set, true);
      EXPECT_EQ(a.found, b.found) << what;
      if (a.found && b.found) {
        EXPECT_NEAR(a.mu, b.mu, 1e-5) << what << " min_friction";
      }
    }
    fc += gq > 0;
  }
  // About 5 % of these random grasps are force-closure (61+ of 1200; 4 of the sanitizer run's 120).
  EXPECT_GE(fc, std::max(3, cases / 40)) << "too few force-closure grasps exercised";
}

// 1200 + 300 + 1000 (planar) grasps.
TEST(PhysicalCrossCheck, TwoContacts) { physicalCrossCheck(2, caseCount(1200), 301); }
TEST(PhysicalCrossCheck, ThreeContacts) { physicalCrossCheck(3, caseCount(300), 302); }
TEST(PhysicalCrossCheck, PlanarGrasps) {
  std::mt19937_64 rng(303);
  for (int i = 0; i < caseCount(1000); ++i) {
    const int m = 2 + i % 3;
    std::vector<Contact> cs(m);
    std::uniform_real_distribution<double> u(-1, 1), umu(0.05, 1);
    for (auto& c : cs) {
      c.point = Eigen::Vector3d(u(rng), u(rng), 0);
      c.normal = Eigen::Vector3d(c.point.x() + 0.5 * u(rng), c.point.y() + 0.5 * u(rng), 0);
      c.mu = umu(rng);
      c.max_normal_force = 1 + 5 * std::abs(u(rng));
    }
    WrenchOptions o;
    o.planar = true;
    const WrenchSet phys = physicalWrenches(primitiveWrenches(cs, o));
    EXPECT_NEAR(gravityResistanceFast(phys), gravityResistanceQhull(phys, 200000), 1e-6) << i;
    EXPECT_NEAR(torqueResistanceFast(phys), torqueResistanceQhull(phys, 200000), 1e-6) << i;
  }
}

// The fast path of 6-D sets (the slice's epsilon over its LP support) against the 6-D inner
// polytope it replaced, on grasps too large for the Qhull enumeration: 3-6 contacts, hard and
// soft, 8 cone edges, random force limits, torque references and scales. Both are exact, so they
// agree to the facet tolerance; about half of the grasps are force-closure.
TEST(PhysicalCrossCheck, SliceMethodAgainstInnerPolytope) {
  std::mt19937_64 rng(304);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int fc = 0, cases = caseCount(1500);
  for (int i = 0; i < cases; ++i) {
    const int m = 3 + i % 4;
    auto cs = i % 2 ? randomSphereGrasp(rng, m) : randomGeneralGrasp(rng, m);
    for (auto& c : cs) {
      c.max_normal_force = 1 + 40 * u01(rng);
      if (i % 3 != 0) c.model = ContactModel::Soft, c.torsional_friction = 0.2 * u01(rng);
    }
    WrenchOptions o;
    o.cone_edges = 8;
    o.torque_reference = 0.2 * randomUnit(rng);
    if (i % 5 == 0) o.torque_scale = 0.1;
    const WrenchSet phys = physicalWrenches(primitiveWrenches(cs, o));
    const std::string what = "case " + std::to_string(i) + " (" + std::to_string(m) + " contacts)";
    for (const bool force : {true, false}) {
      const double fast = force ? gravityResistanceFast(phys) : torqueResistanceFast(phys);
      const double ref = detail::physicalGaugeInnerPolytope(phys, force);
      const Eigen::Index r0 = force ? 0 : 3;
      const double scale = phys.wrenches.middleRows(r0, 3).colwise().norm().maxCoeff();
      EXPECT_NEAR(fast, ref, 1e-9 * std::max(ref, 1e-3 * scale)) << what << (force ? " gravity" : " torque");
    }
    fc += gravityResistanceFast(phys) > 0;
  }
  EXPECT_GE(fc, cases / 4) << "too few force-closure grasps exercised";
  EXPECT_LE(fc, cases - cases / 10) << "too few grasps that are not force-closure";
}
