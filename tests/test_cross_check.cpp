// The fast exact path against the Qhull reference on >= 10,000 seeded grasps, 2-6 contacts and
// 4-16 cone edges, degenerate ones included. Sharded by contact count so ctest runs them in
// parallel. Under the sanitizers (GRASPSYNTH_SANITIZED=1) a tenth of the cases run.
#include "graspsynth/quality/quality.hpp"
#include "random_grasps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>

using namespace graspsynth::quality;
using namespace graspsynth::testing;

namespace {

int caseCount(int full) { return std::getenv("GRASPSYNTH_SANITIZED") ? full / 10 : full; }

// Relative agreement to 1e-6 (absolute near zero, relative to the wrench scale).
void expectAgree(double fast, double ref, double scale, const std::string& what) {
  EXPECT_NEAR(fast, ref, 1e-6 * std::max(std::abs(ref), 1e-3 * scale)) << what;
}

// Grasp family for case i: random sphere, random general, and degenerate constructions.
std::vector<Contact> makeGrasp(std::mt19937_64& rng, int m, int i) {
  switch (i % 8) {
    case 0: case 1: case 2: return randomSphereGrasp(rng, m);
    case 3: case 4: return randomGeneralGrasp(rng, m);
    case 5: {  // antipodal pairs (plus random contacts when m is odd)
      auto cs = randomSphereGrasp(rng, m);
      for (int j = 1; j < m; j += 2) {
        cs[j] = cs[j - 1];
        cs[j].point = -cs[j - 1].point;
        cs[j].normal = -cs[j - 1].normal;
      }
      return cs;
    }
    case 6: {  // duplicated contacts
      auto cs = randomSphereGrasp(rng, m);
      cs[m - 1] = cs[0];
      return cs;
    }
    default: {  // coplanar: all points and normals in the z = 0 plane
      auto cs = randomSphereGrasp(rng, m);
      for (auto& c : cs) {
        c.point.z() = 0;
        if (c.point.norm() < 1e-3) c.point.x() = 1;
        c.point.normalize();
        c.normal = c.point;
      }
      return cs;
    }
  }
}

void crossCheck(int m, int cases, unsigned seed) {
  std::mt19937_64 rng(seed);
  int fc_count = 0;
  for (int i = 0; i < cases; ++i) {
    auto cs = makeGrasp(rng, m, i);
    WrenchOptions o;
    o.cone_edges = 4 + (i * 7 + m) % 13;  // 4..16
    if (i % 17 == 0) o.edge_normalization = EdgeNormalization::UnitLength;
    if (i % 11 == 0)
      for (auto& c : cs) c.model = ContactModel::Soft, c.torsional_friction = 0.2;
    if (i % 23 == 0) cs[0].model = ContactModel::Frictionless;
    if (i % 13 == 0) o.torque_scale = 0.25;
    const WrenchSet s = primitiveWrenches(cs, o);
    const double scale = s.wrenches.colwise().norm().maxCoeff();
    const std::string what = "m=" + std::to_string(m) + " case " + std::to_string(i) +
                             " k=" + std::to_string(o.cone_edges);
    const double ef = epsilonL1Fast(s.wrenches);
    const double eq = epsilonL1Qhull(s.wrenches);
    expectAgree(ef, eq, scale, what + " epsilon_l1");
    const bool ff = forceClosureFast(s.wrenches);
    // The Qhull force-closure test builds the hull again: check it on a subset.
    const bool fq = i % 10 == 0 ? forceClosureQhull(s.wrenches) : eq > 0;
    // Force closure may differ only when the origin is within tolerance of the boundary.
    if (ff != fq) {
      EXPECT_LT(std::max(ef, eq), 1e-8 * scale) << what << " force_closure";
    }
    fc_count += fq;
    if (fq && i % 5 == 0) {
      Eigen::VectorXd u = Eigen::VectorXd::Random(6);
      expectAgree(taskResistanceFast(s.wrenches, u), taskResistanceQhull(s.wrenches, u), scale,
                  what + " task_resistance");
    }
    // L-infinity through the Qhull Minkowski enumeration is expensive: a subset of small cases.
    if (i % 10 == 0 && m <= 3 && o.cone_edges <= 6) {
      expectAgree(epsilonLinfFast(s), epsilonLinfQhull(s, 200000), scale, what + " epsilon_linf");
    }
  }
  if (cases >= 100) {
    EXPECT_GT(fc_count, m == 2 ? cases / 100 : cases / 10) << "too few force-closure grasps exercised";
  }
}

}  // namespace

// 2 + 2.5 + 2 + 2 + 1.5 thousand = 10,000 grasps in all.
TEST(CrossCheck, TwoContacts) { crossCheck(2, caseCount(2000), 102); }
TEST(CrossCheck, ThreeContacts) { crossCheck(3, caseCount(2500), 103); }
TEST(CrossCheck, FourContacts) { crossCheck(4, caseCount(2000), 104); }
TEST(CrossCheck, FiveContacts) { crossCheck(5, caseCount(2000), 105); }
TEST(CrossCheck, SixContacts) { crossCheck(6, caseCount(1500), 106); }

TEST(CrossCheck, PlanarGrasps) {
  std::mt19937_64 rng(107);
  const int cases = caseCount(2000);
  for (int i = 0; i < cases; ++i) {
    const int m = 2 + i % 4;
    std::vector<Contact> cs(m);
    std::uniform_real_distribution<double> u(-1, 1), umu(0, 1);
    for (auto& c : cs) {
      c.point = Eigen::Vector3d(u(rng), u(rng), 0);
      c.normal = Eigen::Vector3d(c.point.x() + 0.5 * u(rng), c.point.y() + 0.5 * u(rng), 0);
      c.mu = umu(rng);
    }
    WrenchOptions o;
    o.planar = true;
    const WrenchSet s = primitiveWrenches(cs, o);
    const double scale = s.wrenches.colwise().norm().maxCoeff();
    expectAgree(epsilonL1Fast(s.wrenches), epsilonL1Qhull(s.wrenches), scale, "planar " + std::to_string(i));
    expectAgree(epsilonLinfFast(s), epsilonLinfQhull(s, 200000), scale, "planar linf " + std::to_string(i));
  }
}

TEST(CrossCheck, WeightedNormThroughEvaluate) {
  std::mt19937_64 rng(108);
  for (int i = 0; i < caseCount(300); ++i) {
    auto cs = randomSphereGrasp(rng, 3 + i % 2);
    Eigen::MatrixXd B = Eigen::MatrixXd::Random(6, 6);
    QualityOptions q;
    q.metrics = kEpsilonL1 | kForceClosure;
    q.wrench_metric = B * B.transpose() + 0.5 * Eigen::MatrixXd::Identity(6, 6);
    const QualityResult f = evaluate(cs, WrenchOptions{}, q);
    q.method = Method::Qhull;
    const QualityResult r = evaluate(cs, WrenchOptions{}, q);
    expectAgree(f.epsilon_l1, r.epsilon_l1, 1.0, "weighted " + std::to_string(i));
    // The facet form min_i b_i / sqrt(a_i^T A^-1 a_i) on the unweighted hull gives the same.
    const WrenchSet s = primitiveWrenches(cs, WrenchOptions{});
    const HullFacets h = qhullFacets(s.wrenches);
    if (!h.flat && r.force_closure) {
      const Eigen::MatrixXd Ainv = q.wrench_metric->inverse();
      double best = 1e300;
      for (int j = 0; j < h.normals.cols(); ++j)
        best = std::min(best, h.offsets[j] / std::sqrt(h.normals.col(j).dot(Ainv * h.normals.col(j))));
      expectAgree(f.epsilon_l1, best, 1.0, "facet form " + std::to_string(i));
    }
  }
}
