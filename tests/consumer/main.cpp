// Uses the installed graspsynth: the epsilon of a closed-form grasp through graspsynth::quality,
// and a built-in hand through graspsynth::planner (which pulls in geometry, core and the
// private dependencies of the static libraries). Exit 0 when both are right.
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/quality/quality.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  namespace q = graspsynth::quality;
  // Planar antipodal grasp at (+-1, 0) with outward normals, mu 0.5: the L1 grasp wrench space
  // is a tetrahedron whose four facets lie at mu / sqrt(2 + mu^2) from the origin.
  const double mu = 0.5;
  q::Contact a, b;
  a.point = Eigen::Vector3d(1, 0, 0);
  a.normal = Eigen::Vector3d(1, 0, 0);
  b.point = Eigen::Vector3d(-1, 0, 0);
  b.normal = Eigen::Vector3d(-1, 0, 0);
  a.mu = b.mu = mu;
  q::WrenchOptions wrench;
  wrench.planar = true;
  q::QualityOptions options;
  options.metrics = q::kForceClosure | q::kEpsilonL1;
  const q::QualityResult r = q::evaluate(std::vector<q::Contact>{a, b}, wrench, options);
  const double expected = mu / std::sqrt(2 + mu * mu);
  std::printf("epsilon_l1 %.17g, closed form %.17g\n", r.epsilon_l1, expected);
  if (!r.force_closure || std::abs(r.epsilon_l1 - expected) > 1e-12) return 1;

  const graspsynth::planner::Hand hand = graspsynth::planner::loadHand("parallel-jaw");
  std::printf("hand %s: %d actuated joint(s)\n", hand.name().c_str(), hand.dof());
  return hand.dof() == 1 ? 0 : 1;
}
