// Units, cleanup, topology and OBJ output of triangle meshes.
#include "graspsynth/geometry/mesh.hpp"

#include "graspsynth/core/error.hpp"

#include "mesh_internal.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cerrno>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

namespace graspsynth::geometry {

Units unitsFromString(const std::string& text) {
  if (text == "m") return Units::M;
  if (text == "cm") return Units::CM;
  if (text == "mm") return Units::MM;
  throw InputError("units", "expected m, cm or mm, got '" + text + "'");
}

LoadOptions loadOptions(const std::string& units, double scale) {
  LoadOptions load;
  load.units = unitsFromString(units);
  if (!std::isfinite(scale) || !(scale > 0))
    throw InputError("scale", "expected a finite number > 0, got " + roundTrip(scale));
  load.scale = scale;
  return load;
}

std::string toString(Units units) {
  switch (units) {
    case Units::M: return "m";
    case Units::CM: return "cm";
    case Units::MM: return "mm";
  }
  return "m";
}

double metresPerUnit(Units units) {
  switch (units) {
    case Units::M: return 1.0;
    case Units::CM: return 0.01;
    case Units::MM: return 0.001;
  }
  return 1.0;
}

void saveObj(const TriangleMesh& mesh, const std::string& path, const std::string& comment) {
  std::ostringstream out;
  out.precision(9);
  if (!comment.empty()) {
    std::istringstream lines(comment);
    for (std::string line; std::getline(lines, line);) out << "# " << line << "\n";
  }
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i)
    out << "v " << mesh.vertices(0, i) << " " << mesh.vertices(1, i) << " " << mesh.vertices(2, i)
        << "\n";
  for (Eigen::Index i = 0; i < mesh.triangles.cols(); ++i)
    out << "f " << mesh.triangles(0, i) + 1 << " " << mesh.triangles(1, i) + 1 << " "
        << mesh.triangles(2, i) + 1 << "\n";
  const std::string tmp = path + ".tmp";
  {
    std::ofstream file(tmp, std::ios::binary | std::ios::trunc);
    if (!file)
      throw std::invalid_argument(path + ": cannot write file (" + std::strerror(errno) + ")");
    file << out.str();
    if (!file.flush()) {
      std::remove(tmp.c_str());
      throw std::invalid_argument(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::invalid_argument(path + ": cannot write file (" + std::strerror(errno) + ")");
  }
}

namespace {

struct Vec3Hash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::size_t h = 1469598103934665603ull;
    for (double x : p) {
      if (x == 0.0) x = 0.0;  // -0 and +0 hash alike (they compare equal)
      std::uint64_t bits;
      std::memcpy(&bits, &x, sizeof bits);
      h = (h ^ bits) * 1099511628211ull;
    }
    return h;
  }
};

// One use of an undirected edge (lo, hi) by a triangle, traversed lo->hi (+1) or hi->lo (-1).
struct EdgeUse {
  int lo, hi, direction, triangle;
  bool operator<(const EdgeUse& o) const {
    return std::tie(lo, hi, direction, triangle) < std::tie(o.lo, o.hi, o.direction, o.triangle);
  }
};

// Calls visit(uses, count) once per undirected edge with all the triangles using it.
template <class Visit>
void forEachEdge(const TriangleMesh& mesh, Visit&& visit) {
  std::vector<EdgeUse> edges;
  edges.reserve(static_cast<std::size_t>(3 * mesh.triangles.cols()));
  for (int t = 0; t < static_cast<int>(mesh.triangles.cols()); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = mesh.triangles(k, t), b = mesh.triangles((k + 1) % 3, t);
      edges.push_back(EdgeUse{std::min(a, b), std::max(a, b), a < b ? 1 : -1, t});
    }
  std::sort(edges.begin(), edges.end());
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    visit(&edges[i], j - i);
    i = j;
  }
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

}  // namespace

int cleanMesh(TriangleMesh& mesh, double min_area) {
  // Join identical positions.
  const Eigen::Index nv = mesh.vertices.cols();
  std::unordered_map<std::array<double, 3>, int, Vec3Hash> index;
  index.reserve(static_cast<std::size_t>(nv));
  std::vector<int> remap(static_cast<std::size_t>(nv));
  std::vector<int> first_of;  // new index -> old index
  for (Eigen::Index i = 0; i < nv; ++i) {
    const std::array<double, 3> key{mesh.vertices(0, i), mesh.vertices(1, i), mesh.vertices(2, i)};
    auto [it, inserted] = index.emplace(key, static_cast<int>(first_of.size()));
    if (inserted) first_of.push_back(static_cast<int>(i));
    remap[static_cast<std::size_t>(i)] = it->second;
  }
  // Keep non-degenerate triangles.
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(static_cast<std::size_t>(mesh.triangles.cols()));
  int dropped = 0;
  for (Eigen::Index t = 0; t < mesh.triangles.cols(); ++t) {
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) tri[k] = remap[static_cast<std::size_t>(mesh.triangles(k, t))];
    bool degenerate = tri[0] == tri[1] || tri[1] == tri[2] || tri[0] == tri[2];
    if (!degenerate) {
      const Eigen::Vector3d a = mesh.vertices.col(first_of[tri[0]]);
      const Eigen::Vector3d b = mesh.vertices.col(first_of[tri[1]]);
      const Eigen::Vector3d c = mesh.vertices.col(first_of[tri[2]]);
      const double area = 0.5 * (b - a).cross(c - a).norm();
      degenerate = !(area > min_area);
    }
    if (degenerate) {
      ++dropped;
      continue;
    }
    kept.push_back(tri);
  }
  // Compact: only referenced vertices, in first-use order.
  std::vector<int> new_index(first_of.size(), -1);
  std::vector<int> order;
  for (auto& tri : kept)
    for (int k = 0; k < 3; ++k) {
      int& ni = new_index[static_cast<std::size_t>(tri[k])];
      if (ni < 0) {
        ni = static_cast<int>(order.size());
        order.push_back(first_of[static_cast<std::size_t>(tri[k])]);
      }
      tri[k] = ni;
    }
  Eigen::Matrix3Xd vertices(3, static_cast<Eigen::Index>(order.size()));
  for (std::size_t i = 0; i < order.size(); ++i)
    vertices.col(static_cast<Eigen::Index>(i)) = mesh.vertices.col(order[i]);
  Eigen::Matrix3Xi triangles(3, static_cast<Eigen::Index>(kept.size()));
  for (std::size_t t = 0; t < kept.size(); ++t)
    triangles.col(static_cast<Eigen::Index>(t)) = kept[t];
  mesh.vertices = std::move(vertices);
  mesh.triangles = std::move(triangles);
  return dropped;
}

MeshTopology analyzeTopology(const TriangleMesh& mesh) {
  MeshTopology topo;
  const int nt = static_cast<int>(mesh.triangles.cols());
  const int nv = static_cast<int>(mesh.vertices.cols());
  // Components: union-find over vertices, then triangles take their first vertex's root.
  std::vector<int> parent(static_cast<std::size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  for (int t = 0; t < nt; ++t)
    for (int k = 1; k < 3; ++k) {
      const int a = findRoot(parent, mesh.triangles(0, t));
      const int b = findRoot(parent, mesh.triangles(k, t));
      if (a != b) parent[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
    }
  std::vector<int> part_of_root(static_cast<std::size_t>(nv), -1);
  topo.part_of_triangle.resize(static_cast<std::size_t>(nt));
  for (int t = 0; t < nt; ++t) {
    const int r = findRoot(parent, mesh.triangles(0, t));
    int& p = part_of_root[static_cast<std::size_t>(r)];
    if (p < 0) p = topo.parts++;
    topo.part_of_triangle[static_cast<std::size_t>(t)] = p;
  }
  topo.part_closed.assign(static_cast<std::size_t>(topo.parts), true);
  forEachEdge(mesh, [&](const EdgeUse* edges, std::size_t count) {
    const std::size_t i = 0, j = count;
    bool bad = false;
    if (count == 1) {
      ++topo.boundary_edges;
      bad = true;
    } else if (count > 2) {
      ++topo.non_manifold_edges;
      bad = true;
    } else if (edges[0].direction == edges[1].direction) {
      ++topo.inconsistent_edges;
      bad = true;
    }
    if (bad)
      for (std::size_t k = i; k < j; ++k)
        topo.part_closed[static_cast<std::size_t>(
            topo.part_of_triangle[static_cast<std::size_t>(edges[k].triangle)])] = false;
  });
  topo.closed = nt > 0 && topo.boundary_edges == 0 && topo.non_manifold_edges == 0;
  return topo;
}

std::pair<Eigen::Vector3d, Eigen::Vector3d> boundingBox(const TriangleMesh& mesh) {
  if (mesh.vertices.cols() == 0) throw std::invalid_argument("mesh: no vertices");
  return {mesh.vertices.rowwise().minCoeff(), mesh.vertices.rowwise().maxCoeff()};
}

double distanceToTriangleEdges(const TriangleMesh& mesh, int t, const Eigen::Vector3d& p) {
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(k, t));
    const Eigen::Vector3d b = mesh.vertices.col(mesh.triangles((k + 1) % 3, t));
    const Eigen::Vector3d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double s = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + s * ab - p).norm());
  }
  return best;
}

TriangleMesh transformed(const TriangleMesh& mesh_A, const Eigen::Isometry3d& X_B_A) {
  TriangleMesh out;
  out.vertices = (X_B_A.linear() * mesh_A.vertices).colwise() + X_B_A.translation();
  out.triangles = mesh_A.triangles;
  return out;
}

namespace internal {

double signedVolume(const TriangleMesh& mesh, const std::vector<int>& tris) {
  if (tris.empty()) return 0.0;
  // About the patch centroid: origin-free for closed patches, a fair guess for open ones.
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (int t : tris)
    for (int k = 0; k < 3; ++k) o += mesh.vertices.col(mesh.triangles(k, t));
  o /= 3.0 * static_cast<double>(tris.size());
  double v6 = 0.0;
  for (int t : tris) {
    const Eigen::Vector3d a = mesh.vertices.col(mesh.triangles(0, t)) - o;
    const Eigen::Vector3d b = mesh.vertices.col(mesh.triangles(1, t)) - o;
    const Eigen::Vector3d c = mesh.vertices.col(mesh.triangles(2, t)) - o;
    v6 += a.dot(b.cross(c));
  }
  return v6 / 6.0;
}

OrientReport orientOutward(TriangleMesh& mesh) {
  OrientReport report;
  const int nt = static_cast<int>(mesh.triangles.cols());
  // Triangle adjacency across manifold edges, with "same traversal direction" flags.
  std::vector<std::vector<std::pair<int, bool>>> adj(static_cast<std::size_t>(nt));
  forEachEdge(mesh, [&](const EdgeUse* edges, std::size_t count) {
    if (count != 2) return;
    const int t0 = edges[0].triangle, t1 = edges[1].triangle;
    const bool same = edges[0].direction == edges[1].direction;
    adj[static_cast<std::size_t>(t0)].emplace_back(t1, same);
    adj[static_cast<std::size_t>(t1)].emplace_back(t0, same);
  });
  // Breadth-first propagation of a consistent orientation inside each edge-connected patch.
  std::vector<int> flip(static_cast<std::size_t>(nt), -1);
  std::vector<std::vector<int>> patches;
  for (int seed = 0; seed < nt; ++seed) {
    if (flip[static_cast<std::size_t>(seed)] >= 0) continue;
    std::vector<int> patch{seed};
    flip[static_cast<std::size_t>(seed)] = 0;
    for (std::size_t q = 0; q < patch.size(); ++q) {
      const int t = patch[q];
      for (auto [u, same] : adj[static_cast<std::size_t>(t)]) {
        const int want = flip[static_cast<std::size_t>(t)] ^ (same ? 1 : 0);
        if (flip[static_cast<std::size_t>(u)] < 0) {
          flip[static_cast<std::size_t>(u)] = want;
          patch.push_back(u);
        } else if (flip[static_cast<std::size_t>(u)] != want) {
          report.non_orientable = true;  // Moebius-like: keep the first choice
        }
      }
    }
    patches.push_back(std::move(patch));
  }
  // Flip the minority of each patch, so the count says how many triangles disagreed.
  for (const auto& patch : patches) {
    std::size_t ones = 0;
    for (int t : patch) ones += static_cast<std::size_t>(flip[static_cast<std::size_t>(t)]);
    if (2 * ones > patch.size())
      for (int t : patch) flip[static_cast<std::size_t>(t)] ^= 1;
  }
  for (int t = 0; t < nt; ++t)
    if (flip[static_cast<std::size_t>(t)] == 1) {
      std::swap(mesh.triangles(1, t), mesh.triangles(2, t));
      ++report.reoriented_triangles;
    }
  // Each patch: make the signed volume (about the patch's own first vertex) positive.
  for (const auto& patch : patches) {
    if (signedVolume(mesh, patch) < 0.0) {
      for (int t : patch) std::swap(mesh.triangles(1, t), mesh.triangles(2, t));
      ++report.flipped_patches;
    }
  }
  return report;
}

}  // namespace internal
}  // namespace graspsynth::geometry
