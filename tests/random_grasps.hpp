// Seeded random grasps for property tests and cross-checks.
#pragma once

#include "graspsynth/quality/wrench.hpp"

#include <Eigen/Geometry>

#include <random>
#include <vector>

namespace graspsynth::testing {

inline Eigen::Vector3d randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Vector3d v;
  do {
    v = Eigen::Vector3d(g(rng), g(rng), g(rng));
  } while (v.norm() < 1e-6);
  return v.normalized();
}

/// m contacts at random on the unit sphere (outward normal = the point), mu in [0.2, 1].
inline std::vector<quality::Contact> randomSphereGrasp(std::mt19937_64& rng, int m, double mu = -1) {
  std::uniform_real_distribution<double> umu(0.2, 1.0);
  std::vector<quality::Contact> cs(m);
  for (auto& c : cs) {
    c.point = randomUnit(rng);
    c.normal = c.point;
    c.mu = mu >= 0 ? mu : umu(rng);
  }
  return cs;
}

/// Contacts on a random smooth-ish convex blob: points scattered with non-radial normals.
inline std::vector<quality::Contact> randomGeneralGrasp(std::mt19937_64& rng, int m) {
  std::uniform_real_distribution<double> u(-1.0, 1.0), umu(0.1, 1.0);
  std::vector<quality::Contact> cs(m);
  for (auto& c : cs) {
    c.point = randomUnit(rng) * (0.5 + 0.5 * std::abs(u(rng)));
    c.normal = (c.point.normalized() + 0.6 * randomUnit(rng)).normalized();
    c.mu = umu(rng);
  }
  return cs;
}

inline Eigen::Isometry3d randomPose(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d axis = randomUnit(rng);
  X.linear() = Eigen::AngleAxisd(u(rng) * 1.5, axis).toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

}  // namespace graspsynth::testing
