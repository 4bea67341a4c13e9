// Point sets with closed-form hulls, for GWS tests.
#pragma once

#include <Eigen/Core>

namespace graspsynth::testing {

/// The cross-polytope {+e_i, -e_i}, i = 1..dim: facets at distance 1/sqrt(dim), volume 2^dim/dim!.
inline Eigen::MatrixXd crossPolytope(int dim) {
  Eigen::MatrixXd points(dim, 2 * dim);
  points << Eigen::MatrixXd::Identity(dim, dim), -Eigen::MatrixXd::Identity(dim, dim);
  return points;
}

/// The 2^dim vertices of the cube [-1, 1]^dim: facets at distance 1, volume 2^dim.
inline Eigen::MatrixXd hypercube(int dim) {
  Eigen::MatrixXd points(dim, 1 << dim);
  for (int j = 0; j < (1 << dim); ++j)
    for (int i = 0; i < dim; ++i) points(i, j) = (j >> i) & 1 ? 1.0 : -1.0;
  return points;
}

}  // namespace graspsynth::testing
