// Helpers shared by the geometry sources; not installed, not part of the API.
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <vector>

namespace graspsynth::geometry::internal {

/// Signed volume enclosed by the given triangles (m^3, positive for outward orientation).
double signedVolume(const TriangleMesh& mesh, const std::vector<int>& triangles);

struct OrientReport {
  int reoriented_triangles = 0;  ///< flipped to agree with their edge neighbours
  int flipped_patches = 0;       ///< edge-connected patches flipped to positive volume
  bool non_orientable = false;
};

/// Makes the winding consistent across manifold edges and each edge-connected patch
/// outward (positive signed volume). For open patches "outward" is a best guess.
OrientReport orientOutward(TriangleMesh& mesh);

}  // namespace graspsynth::geometry::internal
