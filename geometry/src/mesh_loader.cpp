// loadMesh: the only file that includes assimp.
#include "graspsynth/geometry/mesh.hpp"

#include "mesh_internal.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspsynth::geometry {
namespace {

// Assimp messages can span lines; the CLI promises one.
std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw std::invalid_argument(path + ": " + oneLine(problem));
}

Eigen::Matrix4d toEigen(const aiMatrix4x4& m) {
  Eigen::Matrix4d out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2,
      m.d3, m.d4;
  return out;
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, const LoadOptions& options,
                      std::vector<std::string>* warnings) {
  auto warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(w);
  };
  if (!std::isfinite(options.scale) || !(options.scale > 0.0))
    throw std::invalid_argument("scale: expected a finite number > 0, got " +
                                std::to_string(options.scale));
  {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) fail(path, "cannot open file (is a directory)");
    std::ifstream probe(path, std::ios::binary | std::ios::ate);
    if (!probe) fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
    const auto size = probe.tellg();
    if (size < 0) fail(path, "cannot read file (is it a directory?)");
    if (size == 0) fail(path, "file is empty");
  }

  Assimp::Importer importer;
  // Points and lines are removed by SortByPType; we keep only triangles and do our own
  // degenerate/duplicate cleanup afterwards (in metres).
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const unsigned flags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                         aiProcess_SortByPType | aiProcess_ValidateDataStructure;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFile(path, flags);
  } catch (const std::exception& e) {
    fail(path, std::string("cannot read mesh (") + e.what() + ")");
  }
  if (!scene) {
    std::string why = importer.GetErrorString();
    if (why.empty()) why = "unknown error";
    // SortByPType removed every point/line mesh: the file has no surface.
    if (why.find("No meshes remaining") != std::string::npos ||
        why.find("contains no faces") != std::string::npos)
      fail(path, "no triangles (points or lines only)");
    if (why.find("mNumMeshes is 0") != std::string::npos) fail(path, "no meshes in file");
    fail(path, "cannot read mesh (" + why + ")");
  }
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) fail(path, "incomplete scene (truncated file?)");
  if (scene->mNumMeshes == 0 || !scene->mRootNode) fail(path, "no meshes in file");

  const double unit = metresPerUnit(options.units) * options.scale;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  long skipped_faces = 0;
  bool nonfinite = false;
  std::vector<bool> used(scene->mNumMeshes, false);

  // Depth-first over the node tree with accumulated transforms (column-vector convention).
  std::function<void(const aiNode*, const Eigen::Matrix4d&, int)> visit =
      [&](const aiNode* node, const Eigen::Matrix4d& X_parent, int depth) {
        if (depth > 1000) fail(path, "scene graph too deep");
        const Eigen::Matrix4d X = X_parent * toEigen(node->mTransformation);
        for (unsigned mi = 0; mi < node->mNumMeshes; ++mi) {
          const unsigned index = node->mMeshes[mi];
          if (index >= scene->mNumMeshes) continue;
          used[index] = true;
          const aiMesh* m = scene->mMeshes[index];
          const int base = static_cast<int>(vertices.size());
          for (unsigned v = 0; v < m->mNumVertices; ++v) {
            const Eigen::Vector4d p(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z, 1.0);
            const Eigen::Vector3d q = (X * p).head<3>() * unit;
            if (!q.allFinite()) nonfinite = true;
            vertices.push_back(q);
          }
          for (unsigned f = 0; f < m->mNumFaces; ++f) {
            const aiFace& face = m->mFaces[f];
            if (face.mNumIndices != 3) {
              ++skipped_faces;
              continue;
            }
            bool ok = true;
            for (int k = 0; k < 3; ++k) ok = ok && face.mIndices[k] < m->mNumVertices;
            if (!ok) {
              ++skipped_faces;
              continue;
            }
            triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                   base + static_cast<int>(face.mIndices[1]),
                                   base + static_cast<int>(face.mIndices[2]));
          }
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c)
          visit(node->mChildren[c], X, depth + 1);
      };
  visit(scene->mRootNode, Eigen::Matrix4d::Identity(), 0);

  if (nonfinite) fail(path, "vertex coordinates are NaN or infinite");
  if (triangles.empty()) fail(path, "no triangles (points, lines or empty meshes only)");
  if (skipped_faces > 0) warn("skipped " + std::to_string(skipped_faces) + " non-triangle faces");
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    if (!used[i]) {
      warn("mesh " + std::to_string(i) + " is not referenced by any scene node; ignored");
    }

  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(vertices.size()));
  for (std::size_t i = 0; i < vertices.size(); ++i)
    mesh.vertices.col(static_cast<Eigen::Index>(i)) = vertices[i];
  mesh.triangles.resize(3, static_cast<Eigen::Index>(triangles.size()));
  for (std::size_t i = 0; i < triangles.size(); ++i)
    mesh.triangles.col(static_cast<Eigen::Index>(i)) = triangles[i];

  const int dropped = cleanMesh(mesh, 0.0);
  if (dropped > 0) warn("dropped " + std::to_string(dropped) + " degenerate triangles");
  if (mesh.triangles.cols() == 0) fail(path, "no triangles left after dropping degenerate ones");

  const internal::OrientReport orient = internal::orientOutward(mesh);
  if (orient.reoriented_triangles > 0)
    warn("made the winding of " + std::to_string(orient.reoriented_triangles) +
         " triangles consistent with their neighbours");
  if (orient.flipped_patches > 0)
    warn("flipped " + std::to_string(orient.flipped_patches) +
         " inward-facing surface patches to point outward");
  if (orient.non_orientable) warn("surface is not orientable; normals may be inconsistent");
  return mesh;
}

}  // namespace graspsynth::geometry
