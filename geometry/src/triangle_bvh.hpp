// An axis-aligned bounding-box tree over the triangles of a mesh, for ray casts (first hit and
// all hits). Internal to the geometry library. Built once, queried concurrently (all const).
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace graspsynth::geometry::internal {

class TriangleBvh {
 public:
  explicit TriangleBvh(const TriangleMesh& mesh);

  struct Hit {
    double t;      ///< ray parameter (distance when the direction is unit)
    int triangle;  ///< index into the mesh's triangles
    double dot;    ///< direction . face normal (< 0 entering from outside)
  };

  /// Nearest hit with 0 <= t <= t_max, std::nullopt when none.
  std::optional<Hit> first(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                           double t_max) const;

  /// Calls visit(hit) for every triangle the ray crosses with 0 <= t <= t_max, in no order.
  template <class Visit>
  void all(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_max,
           Visit&& visit) const;

  const Eigen::Matrix3Xd& faceNormals() const { return normals_; }

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int left_or_start;  ///< inner: index of the right child (left is this + 1); leaf: start
    int count;          ///< 0 for inner nodes, else triangles in the leaf
  };
  struct Tri {
    Eigen::Vector3d v0, e1, e2;
  };

  int build(int begin, int end, std::vector<Eigen::Vector3d>& centroids);
  bool rayBox(const Node& node, const Eigen::Vector3d& origin, const Eigen::Vector3d& inv_dir,
              double t_max, double& t_enter) const;
  bool rayTriangle(int slot, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                   double t_max, double& t) const;

  std::vector<Node> nodes_;
  std::vector<int> order_;  ///< leaf slot -> triangle index
  std::vector<Tri> tris_;   ///< in leaf slot order
  Eigen::Matrix3Xd normals_;
};

template <class Visit>
void TriangleBvh::all(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                      double t_max, Visit&& visit) const {
  if (nodes_.empty()) return;
  const Eigen::Vector3d inv = direction.cwiseInverse();
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    double t_enter;
    if (!rayBox(node, origin, inv, t_max, t_enter)) continue;
    if (node.count > 0) {
      for (int s = node.left_or_start; s < node.left_or_start + node.count; ++s) {
        double t;
        if (rayTriangle(s, origin, direction, t_max, t)) {
          const int tri = order_[static_cast<std::size_t>(s)];
          visit(Hit{t, tri, direction.dot(normals_.col(tri))});
        }
      }
    } else {
      const int self = static_cast<int>(&node - nodes_.data());
      stack[top++] = node.left_or_start;
      stack[top++] = self + 1;
    }
  }
}

}  // namespace graspsynth::geometry::internal
