// Primitive wrenches, contact frames and the grasp map: closed forms and bad input.
#include "graspsynth/quality/quality.hpp"
#include "graspsynth/quality/wrench.hpp"
#include "random_grasps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace graspsynth::quality;
using graspsynth::testing::randomUnit;

namespace {

void expectThrowsWith(const std::function<void()>& f, const std::string& fragment) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument containing \"" << fragment << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message \"" << e.what() << "\" lacks \"" << fragment << "\"";
  }
}

}  // namespace

TEST(ContactFrame, OrthonormalRightHandedZIsInwardNormal) {
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d out = randomUnit(rng) * (0.1 + i % 7);
    const Eigen::Matrix3d R = contactFrame(out);
    EXPECT_TRUE((R.transpose() * R).isIdentity(1e-12));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
    EXPECT_TRUE(R.col(2).isApprox(-out.normalized(), 1e-12));
  }
}

TEST(ContactFrame, TangentConvention) {
  // n = -z (outward +z): a = (1,0,0) is orthogonal, so x = (1,0,0), y = n x x = (0,-1,0).
  Eigen::Matrix3d R = contactFrame(Eigen::Vector3d::UnitZ());
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE(R.col(1).isApprox(-Eigen::Vector3d::UnitY()));
  // n = -x: |a.n| = 1 > 0.9, so a = (0,1,0): x = (0,1,0), y = (-1,0,0) x (0,1,0) = (0,0,-1).
  R = contactFrame(Eigen::Vector3d::UnitX());
  EXPECT_TRUE(R.col(0).isApprox(Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(R.col(1).isApprox(-Eigen::Vector3d::UnitZ()));
}

TEST(PrimitiveWrenches, PointContactEdgesHaveUnitNormalComponent) {
  Contact c;
  c.point = Eigen::Vector3d(0.1, -0.2, 0.3);
  c.normal = Eigen::Vector3d(0.3, 0.4, -1.0);
  c.mu = 0.7;
  WrenchOptions o;
  o.cone_edges = 7;
  o.torque_reference = Eigen::Vector3d(0.05, 0.0, -0.1);
  o.torque_scale = 2.5;
  const WrenchSet s = primitiveWrenches({c}, o);
  ASSERT_EQ(s.dim, 6);
  ASSERT_EQ(s.size(), 7);
  ASSERT_EQ(s.contact_begin, (std::vector<int>{0, 7}));
  const Eigen::Matrix3d R = contactFrame(c.normal);
  const Eigen::Vector3d n = R.col(2);
  for (int j = 0; j < 7; ++j) {
    const Eigen::Vector3d f = s.wrenches.block<3, 1>(0, j);
    EXPECT_NEAR(f.dot(n), 1.0, 1e-12);
    EXPECT_NEAR((f - n).norm(), 0.7, 1e-12);
    const double t = 2 * M_PI * j / 7;
    EXPECT_TRUE(f.isApprox(n + 0.7 * (std::cos(t) * R.col(0) + std::sin(t) * R.col(1)), 1e-12));
    const Eigen::Vector3d tau = 2.5 * (c.point - o.torque_reference).cross(f);
    EXPECT_TRUE((s.wrenches.block<3, 1>(3, j).isApprox(tau, 1e-12)));
  }
  o.edge_normalization = EdgeNormalization::UnitLength;
  const WrenchSet u = primitiveWrenches({c}, o);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR((u.wrenches.block<3, 1>(0, j).norm()), 1.0, 1e-12);
}

TEST(PrimitiveWrenches, SoftAndFrictionlessContacts) {
  Contact soft;
  soft.point = Eigen::Vector3d(1, 0, 0);
  soft.normal = Eigen::Vector3d(1, 0, 0);
  soft.mu = 0.5;
  soft.model = ContactModel::Soft;
  soft.torsional_friction = 0.01;
  Contact fl;
  fl.point = Eigen::Vector3d(0, 1, 0);
  fl.normal = Eigen::Vector3d(0, 2, 0);
  fl.model = ContactModel::Frictionless;
  WrenchOptions o;
  o.cone_edges = 4;
  const WrenchSet s = primitiveWrenches({soft, fl}, o);
  ASSERT_EQ(s.contact_begin, (std::vector<int>{0, 6, 7}));
  const Eigen::Vector3d n(-1, 0, 0);
  // The two torsion wrenches: force n, moment p x n +/- 0.01 n (p x n = 0 here).
  EXPECT_TRUE(s.wrenches.col(4).isApprox((Eigen::Matrix<double, 6, 1>() << n, 0.01 * n).finished()));
  EXPECT_TRUE(s.wrenches.col(5).isApprox((Eigen::Matrix<double, 6, 1>() << n, -0.01 * n).finished()));
  EXPECT_TRUE(s.wrenches.col(6).isApprox((Eigen::Matrix<double, 6, 1>() << 0, -1, 0, 0, 0, 0).finished()));
}

TEST(PrimitiveWrenches, PlanarConeIsItsTwoEdges) {
  Contact c;
  c.point = Eigen::Vector3d(1, 0, 0);
  c.normal = Eigen::Vector3d(1, 0, 0);
  c.mu = 0.5;
  WrenchOptions o;
  o.planar = true;
  const WrenchSet s = primitiveWrenches({c}, o);
  ASSERT_EQ(s.dim, 3);
  ASSERT_EQ(s.size(), 2);
  // n = (-1, 0), t = (0, -1): edges (-1, -0.5) and (-1, 0.5), tau_z = x fy - y fx.
  EXPECT_TRUE(s.wrenches.col(0).isApprox(Eigen::Vector3d(-1, -0.5, -0.5)));
  EXPECT_TRUE(s.wrenches.col(1).isApprox(Eigen::Vector3d(-1, 0.5, 0.5)));
}

TEST(GraspMap, MapsContactForcesToPrimitiveWrenches) {
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    auto cs = graspsynth::testing::randomGeneralGrasp(rng, 1 + trial % 4);
    for (std::size_t i = 0; i < cs.size(); ++i)
      cs[i].model = static_cast<ContactModel>((trial + i) % 3), cs[i].torsional_friction = 0.02;
    WrenchOptions o;
    o.cone_edges = 3 + trial % 6;
    o.torque_reference = randomUnit(rng);
    o.torque_scale = 0.5 + (trial % 3);
    const WrenchSet s = primitiveWrenches(cs, o);
    const Eigen::MatrixXd G = graspMap(cs, o);
    int gcol = 0;
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const int first = s.contact_begin[i];
      const int count = s.contact_begin[i + 1] - first;
      const int gdim = cs[i].model == ContactModel::Frictionless ? 1 : cs[i].model == ContactModel::Point ? 3 : 4;
      const Eigen::MatrixXd Gi = G.middleCols(gcol, gdim);
      gcol += gdim;
      for (int j = 0; j < count; ++j) {
        Eigen::VectorXd f = Eigen::VectorXd::Zero(gdim);
        if (cs[i].model == ContactModel::Frictionless) {
          f << 1;
        } else if (j < o.cone_edges) {
          const double t = 2 * M_PI * j / o.cone_edges;
          f.head<3>() << cs[i].mu * std::cos(t), cs[i].mu * std::sin(t), 1;
        } else {
          f.head<3>() << 0, 0, 1;
          f[3] = (j == o.cone_edges ? 1 : -1) * cs[i].torsional_friction;
        }
        EXPECT_TRUE((Gi * f).isApprox(s.wrenches.col(first + j), 1e-10)) << "trial " << trial;
      }
    }
    EXPECT_EQ(gcol, G.cols());
  }
}

TEST(PrimitiveWrenches, BadInputNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  Contact good;
  good.normal = Eigen::Vector3d(0, 0, 1);
  WrenchOptions o;
  auto with = [&](auto change) {
    std::vector<Contact> cs{good, good};
    WrenchOptions oo = o;
    change(cs, oo);
    return [cs, oo] { primitiveWrenches(cs, oo); };
  };
  expectThrowsWith(with([](auto& cs, auto&) { cs[1].normal.setZero(); }), "contacts[1].normal: zero vector");
  expectThrowsWith(with([&](auto& cs, auto&) { cs[0].point.x() = nan; }), "contacts[0].point: must be finite");
  expectThrowsWith(with([&](auto& cs, auto&) { cs[1].normal.y() = inf; }), "contacts[1].normal: must be finite");
  expectThrowsWith(with([](auto& cs, auto&) { cs[1].mu = -0.1; }), "contacts[1].mu: -0.1");
  expectThrowsWith(with([&](auto& cs, auto&) { cs[0].mu = nan; }), "contacts[0].mu");
  expectThrowsWith(with([](auto& cs, auto&) { cs[0].torsional_friction = -1; }), "contacts[0].torsional_friction");
  expectThrowsWith(with([](auto& cs, auto&) { cs[1].max_normal_force = -2; }),
                   "contacts[1].max_normal_force: -2 is invalid, expected a finite value > 0 [N]");
  expectThrowsWith(with([](auto& cs, auto&) { cs[0].max_normal_force = 0; }), "contacts[0].max_normal_force: 0 is invalid");
  expectThrowsWith(with([&](auto& cs, auto&) { cs[0].max_normal_force = nan; }), "contacts[0].max_normal_force");
  expectThrowsWith(with([&](auto& cs, auto&) { cs[1].max_normal_force = inf; }), "contacts[1].max_normal_force");
  expectThrowsWith(with([](auto& cs, auto&) { cs[1].force_group = -2; }),
                   "contacts[1].force_group: -2 is invalid, expected -1 (none) or a group >= 0");
  expectThrowsWith(with([](auto& cs, auto&) { cs[0].force_group = cs[1].force_group = 3, cs[1].max_normal_force = 20; }),
                   "contacts[1].max_normal_force: 20 [N] differs from contacts[0]'s 1 in force_group 3, expected one budget per group");
  expectThrowsWith(with([](auto&, auto& oo) { oo.cone_edges = 2; }), "cone_edges: 2 is out of range, expected 3..256");
  expectThrowsWith(with([](auto&, auto& oo) { oo.cone_edges = 1000; }), "cone_edges: 1000");
  expectThrowsWith(with([](auto&, auto& oo) { oo.torque_scale = 0; }), "torque_scale");
  expectThrowsWith(with([&](auto&, auto& oo) { oo.torque_reference.z() = nan; }), "torque_reference");
  expectThrowsWith(with([](auto& cs, auto&) { cs.clear(); }), "contacts: empty");
  expectThrowsWith(with([](auto& cs, auto& oo) {
                     oo.planar = true;
                     cs[0].normal = Eigen::Vector3d(1, 0, 0);
                     cs[1].normal = Eigen::Vector3d(-1, 0, 0);
                     cs[1].model = ContactModel::Soft;
                   }),
                   "contacts[1].model: soft contacts are not defined for planar grasps");
  expectThrowsWith(with([](auto&, auto& oo) { oo.planar = true; }), "contacts[0]: planar grasps need");
  expectThrowsWith([] { contactModelFromString("hard"); }, "\"hard\" is unknown");
  // Magnitudes whose wrenches would overflow W W^T (found by fuzz_quality: mu 1e308 gave a NaN
  // sigma_min and force_closure false).
  expectThrowsWith(with([](auto& cs, auto&) { cs[1].mu = 1e308; }), "contacts[1].mu: 1e+308 is too large");
  expectThrowsWith(with([](auto& cs, auto& oo) {
                     oo.torque_scale = 1e300;
                     cs[1].point = Eigen::Vector3d(0.5, 0, 0);
                   }),
                   "contacts[1].point: lever arm |point - torque_reference| * torque_scale = 5e+299 is too large");
  expectThrowsWith(with([](auto& cs, auto& oo) {
                     cs[0].point = Eigen::Vector3d(1e308, 1e308, 0);  // |point| overflows
                     oo.torque_reference = Eigen::Vector3d(-1e308, 0, 0);
                   }),
                   "contacts[0].point: lever arm |point - torque_reference| * torque_scale = inf");
  expectThrowsWith(with([](auto& cs, auto&) {
                     cs[0].model = ContactModel::Soft;
                     cs[0].torsional_friction = 2e6;
                   }),
                   "contacts[0].torsional_friction: 2e+06 [m] times torque_scale is too large");
}

// At the largest accepted magnitudes the wrenches and every metric stay finite.
TEST(PrimitiveWrenches, LargestAcceptedMagnitudesGiveFiniteMetrics) {
  for (const ContactModel model : {ContactModel::Point, ContactModel::Soft}) {
    std::vector<Contact> cs(3);
    for (int i = 0; i < 3; ++i) {
      const double a = 2 * M_PI * i / 3;
      cs[i].normal = Eigen::Vector3d(std::cos(a), std::sin(a), 0.1 * i);
      cs[i].point = cs[i].normal.normalized() * 999.0;  // lever just under 1e6 with scale 1e3
      cs[i].mu = kMaxWrenchFactor;
      cs[i].model = model;
      cs[i].torsional_friction = kMaxWrenchFactor / 1e3;
    }
    WrenchOptions o;
    o.torque_scale = 1e3;
    QualityOptions q;
    q.metrics = kAllMetrics & ~(kVolumeL1 | kVolumeLinf);
    q.task_wrench = Eigen::VectorXd::Constant(6, 1.0);
    q.epsilon_samples = 50;
    // Named explicitly: soft contacts at these magnitudes send torque_resistance's fast path to
    // its Qhull fallback (1254 Minkowski points), which the default set's 1000-point limit skips.
    q.explicit_metrics = true;
    const WrenchSet set = primitiveWrenches(cs, o);
    ASSERT_TRUE(set.wrenches.allFinite());
    const QualityResult r = evaluate(set, q);
    for (const MetricInfo& m : metricTable())
      if (r.computed & m.metric) {
        EXPECT_TRUE(std::isfinite(metricValue(r, m.metric))) << m.name << " " << toString(model);
      }
    EXPECT_EQ(r.computed & q.metrics, q.metrics);
  }
}

// A normal is a direction: scaled by any power of ten the doubles hold (1e-300..1e300), it gives
// the same wrenches and metrics as the unit normal (the length of 1e-300 or 1e300 has no square
// in the doubles; found by the second fuzzing pass: 1e308 turned force closure false, 1e-170 was
// a "zero vector").
TEST(PrimitiveWrenches, NormalLengthDoesNotMatter) {
  std::mt19937_64 rng(23);
  QualityOptions qo;
  qo.metrics = kForceClosure | kEpsilonL1 | kIsotropy | kSigmaMin;
  WrenchOptions wo;
  wo.cone_edges = 6;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Contact> unit = graspsynth::testing::randomSphereGrasp(rng, 2 + trial % 4);
    for (Contact& c : unit) c.normal.normalize();
    const WrenchSet w_unit = primitiveWrenches(unit, wo);
    const QualityResult q_unit = evaluate(w_unit, qo);
    for (int e = -300; e <= 300; e += 25) {
      std::vector<Contact> scaled = unit;
      for (Contact& c : scaled) c.normal *= std::pow(10.0, e);
      const WrenchSet w = primitiveWrenches(scaled, wo);
      ASSERT_EQ(w.wrenches.cols(), w_unit.wrenches.cols());
      EXPECT_LE((w.wrenches - w_unit.wrenches).cwiseAbs().maxCoeff(), 1e-14) << trial << " 1e" << e;
      const QualityResult q = evaluate(w, qo);
      EXPECT_EQ(q.force_closure, q_unit.force_closure) << trial << " 1e" << e;
      EXPECT_NEAR(q.epsilon_l1, q_unit.epsilon_l1, 1e-12) << trial << " 1e" << e;
      EXPECT_NEAR(q.sigma_min, q_unit.sigma_min, 1e-12) << trial << " 1e" << e;
    }
  }
  // Only a vector of zeros (signed or not) is no direction.
  std::vector<Contact> zero = graspsynth::testing::randomSphereGrasp(rng, 3);
  zero[2].normal = Eigen::Vector3d(0, -0.0, 0);
  expectThrowsWith([&] { primitiveWrenches(zero, wo); }, "contacts[2].normal: zero vector");
}
