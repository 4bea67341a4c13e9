#include "graspsynth/geometry/primitives.hpp"

#include "mesh_internal.hpp"

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

namespace graspsynth::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

TriangleMesh fromLists(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& f) {
  TriangleMesh m;
  m.vertices.resize(3, static_cast<Eigen::Index>(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) m.vertices.col(static_cast<Eigen::Index>(i)) = v[i];
  m.triangles.resize(3, static_cast<Eigen::Index>(f.size()));
  for (std::size_t i = 0; i < f.size(); ++i) m.triangles.col(static_cast<Eigen::Index>(i)) = f[i];
  return m;
}

// Flips every triangle when the (closed) mesh encloses negative volume.
void makeOutward(TriangleMesh& m) {
  std::vector<int> all(static_cast<std::size_t>(m.triangles.cols()));
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  if (internal::signedVolume(m, all) < 0) m.triangles.row(1).swap(m.triangles.row(2));
}

void requirePositive(double value, const char* name) {
  if (!std::isfinite(value) || !(value > 0))
    throw std::invalid_argument(std::string(name) + ": expected a finite number > 0, got " +
                                std::to_string(value));
}

}  // namespace

TriangleMesh makeBox(const Eigen::Vector3d& size) {
  requirePositive(size.minCoeff(), "box size");
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(),
                   (i & 4 ? 0.5 : -0.5) * size.z());
  const std::vector<Eigen::Vector3i> f = {
      {0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},   // z-, z+
      {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},   // y-, y+
      {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};  // x-, x+
  TriangleMesh m = fromLists(v, f);
  makeOutward(m);
  return m;
}

TriangleMesh makeRevolved(const std::vector<std::pair<double, double>>& profile, int segments) {
  if (segments < 3) throw std::invalid_argument("segments: expected >= 3, got " + std::to_string(segments));
  if (profile.size() < 3 || profile.front().first != 0.0 || profile.back().first != 0.0)
    throw std::invalid_argument("profile: expected >= 3 points starting and ending on the axis");
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  // Ring index of each profile point; axis points are single vertices.
  std::vector<int> start(profile.size());
  for (std::size_t i = 0; i < profile.size(); ++i) {
    start[i] = static_cast<int>(v.size());
    const auto [r, z] = profile[i];
    if (r == 0.0) {
      v.emplace_back(0.0, 0.0, z);
      continue;
    }
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * kPi * s / segments;
      v.emplace_back(r * std::cos(a), r * std::sin(a), z);
    }
  }
  auto at = [&](std::size_t i, int s) {
    return profile[i].first == 0.0 ? start[i] : start[i] + (s % segments);
  };
  for (std::size_t i = 0; i + 1 < profile.size(); ++i)
    for (int s = 0; s < segments; ++s) {
      const int a = at(i, s), b = at(i, s + 1), c = at(i + 1, s), d = at(i + 1, s + 1);
      if (a != b) f.emplace_back(a, b, d);
      if (c != d) f.emplace_back(a, d, c);
    }
  TriangleMesh m = fromLists(v, f);
  cleanMesh(m);
  makeOutward(m);
  return m;
}

TriangleMesh makeCylinder(double radius, double height, int segments) {
  requirePositive(radius, "cylinder radius");
  requirePositive(height, "cylinder height");
  return makeRevolved({{0.0, -0.5 * height}, {radius, -0.5 * height}, {radius, 0.5 * height},
                       {0.0, 0.5 * height}},
                      segments);
}

TriangleMesh makeSphere(double radius, int subdivisions) {
  requirePositive(radius, "sphere radius");
  if (subdivisions < 0 || subdivisions > 7)
    throw std::invalid_argument("sphere subdivisions: expected 0..7, got " +
                                std::to_string(subdivisions));
  const double g = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Eigen::Vector3d> v = {{-1, g, 0}, {1, g, 0}, {-1, -g, 0}, {1, -g, 0},
                                    {0, -1, g}, {0, 1, g}, {0, -1, -g}, {0, 1, -g},
                                    {g, 0, -1}, {g, 0, 1}, {-g, 0, -1}, {-g, 0, 1}};
  std::vector<Eigen::Vector3i> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                    {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                    {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                    {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p.normalize();
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back((v[static_cast<std::size_t>(a)] + v[static_cast<std::size_t>(b)]).normalized());
      return mid[key] = static_cast<int>(v.size()) - 1;
    };
    std::vector<Eigen::Vector3i> next;
    for (const auto& t : f) {
      const int a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.emplace_back(t[0], a, c);
      next.emplace_back(t[1], b, a);
      next.emplace_back(t[2], c, b);
      next.emplace_back(a, b, c);
    }
    f = std::move(next);
  }
  for (auto& p : v) p *= radius;
  TriangleMesh m = fromLists(v, f);
  makeOutward(m);
  return m;
}

TriangleMesh concatenate(const std::vector<TriangleMesh>& meshes) {
  Eigen::Index nv = 0, nt = 0;
  for (const auto& m : meshes) {
    nv += m.vertices.cols();
    nt += m.triangles.cols();
  }
  TriangleMesh out;
  out.vertices.resize(3, nv);
  out.triangles.resize(3, nt);
  Eigen::Index v = 0, t = 0;
  for (const auto& m : meshes) {
    out.vertices.middleCols(v, m.vertices.cols()) = m.vertices;
    out.triangles.middleCols(t, m.triangles.cols()) =
        m.triangles.array() + static_cast<int>(v);
    v += m.vertices.cols();
    t += m.triangles.cols();
  }
  return out;
}

namespace {

// A closed tube of radius `radius` swept along the polyline `path` (in the xz plane), with
// flat end caps perpendicular to the first and last path segments.
TriangleMesh sweepTube(const std::vector<Eigen::Vector3d>& path, double radius, int sides) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> f;
  const Eigen::Vector3d binormal = Eigen::Vector3d::UnitY();
  const int n = static_cast<int>(path.size());
  for (int i = 0; i < n; ++i) {
    Eigen::Vector3d tangent;
    if (i == 0) tangent = path[1] - path[0];
    else if (i == n - 1) tangent = path[static_cast<std::size_t>(n - 1)] - path[static_cast<std::size_t>(n - 2)];
    else
      tangent = (path[static_cast<std::size_t>(i + 1)] - path[static_cast<std::size_t>(i)]).normalized() +
                (path[static_cast<std::size_t>(i)] - path[static_cast<std::size_t>(i - 1)]).normalized();
    tangent.normalize();
    const Eigen::Vector3d normal = binormal.cross(tangent);
    for (int s = 0; s < sides; ++s) {
      const double a = 2.0 * kPi * s / sides;
      v.push_back(path[static_cast<std::size_t>(i)] +
                  radius * (std::cos(a) * normal + std::sin(a) * binormal));
    }
  }
  for (int i = 0; i + 1 < n; ++i)
    for (int s = 0; s < sides; ++s) {
      const int a = i * sides + s, b = i * sides + (s + 1) % sides;
      const int c = a + sides, d = b + sides;
      f.emplace_back(a, b, d);
      f.emplace_back(a, d, c);
    }
  const int c0 = static_cast<int>(v.size());
  v.push_back(path.front());
  const int c1 = static_cast<int>(v.size());
  v.push_back(path.back());
  for (int s = 0; s < sides; ++s) {
    f.emplace_back(c0, (s + 1) % sides, s);
    f.emplace_back(c1, (n - 1) * sides + s, (n - 1) * sides + (s + 1) % sides);
  }
  TriangleMesh m = fromLists(v, f);
  makeOutward(m);
  return m;
}

}  // namespace

TriangleMesh makeMug() {
  const double R = 0.035, H = 0.09, wall = 0.004, bottom = 0.006;
  TriangleMesh body = makeRevolved(
      {{0.0, 0.0}, {R, 0.0}, {R, H}, {R - wall, H}, {R - wall, bottom}, {0.0, bottom}}, 64);
  // Handle: out from the wall at z1, a half circle, back to the wall at z2.
  const double z1 = 0.025, z2 = 0.07, gap = 0.001, reach = 0.01, tube = 0.005;
  const double rho = 0.5 * (z2 - z1), zc = 0.5 * (z1 + z2);
  std::vector<Eigen::Vector3d> path;
  path.emplace_back(R + gap, 0.0, z1);
  for (int i = 0; i <= 16; ++i) {
    const double a = -0.5 * kPi + kPi * i / 16.0;
    path.emplace_back(R + reach + rho * std::cos(a), 0.0, zc + rho * std::sin(a));
  }
  path.emplace_back(R + gap, 0.0, z2);
  return concatenate({body, sweepTube(path, tube, 12)});
}

TriangleMesh makeBottle() {
  std::vector<std::pair<double, double>> profile = {{0.0, 0.0}, {0.027, 0.0}, {0.03, 0.003}};
  profile.emplace_back(0.03, 0.14);
  // Shoulder: a quarter-cosine blend from r = 3 cm at 14 cm to 1.3 cm at 17.5 cm.
  for (int i = 1; i <= 8; ++i) {
    const double s = i / 8.0;
    profile.emplace_back(0.013 + 0.017 * 0.5 * (1.0 + std::cos(kPi * s)), 0.14 + 0.035 * s);
  }
  profile.emplace_back(0.013, 0.2);
  profile.emplace_back(0.0, 0.2);
  return makeRevolved(profile, 48);
}

}  // namespace graspsynth::geometry
