// loadMesh: the project's own bounded readers for OBJ, STL, PLY and OFF (mesh_readers.hpp), and
// assimp for every other format (the only file that includes assimp). Both end in the same
// checks and cleanup.
//
// Why own readers: mutation fuzzing crashed, aborted or hung assimp 5.2 on small OBJ, PLY, OFF
// and STL files (out-of-range indices, header counts of 10^9, lists claiming 2^32 items), and
// none of that can be caught from outside the library. The readers reproduce assimp's vertices
// (32-bit floats rounded as assimp rounds them), triangulation and triangle order, so for every
// file assimp read correctly the loaded mesh is the same (tested against loadMeshWithAssimp on
// the bundled and shared meshes), and they are faster (README, bench_geometry).
#include "graspsynth/geometry/mesh.hpp"

#include "graspsynth/core/error.hpp"

#include "mesh_internal.hpp"
#include "mesh_readers.hpp"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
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

// A mesh before cleanup: vertices in metres (file units times metresPerUnit * scale).
struct Loaded {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
};

void checkOptions(const LoadOptions& options) {
  if (!std::isfinite(options.scale) || !(options.scale > 0.0))
    throw InputError("scale", "expected a finite number > 0, got " + roundTrip(options.scale));
  if (!std::isfinite(options.max_coordinate) || !(options.max_coordinate > 0.0))
    throw InputError("max_coordinate",
                     "expected a finite number > 0, got " + roundTrip(options.max_coordinate));
}

// Size of a regular, non-empty file; fails with the reason otherwise.
std::uintmax_t probeFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "cannot open file (is a directory)");
  std::ifstream probe(path, std::ios::binary | std::ios::ate);
  if (!probe) fail(path, std::string("cannot open file (") + std::strerror(errno) + ")");
  const auto size = probe.tellg();
  if (size < 0) fail(path, "cannot read file (is it a directory?)");
  if (size == 0) fail(path, "file is empty");
  return static_cast<std::uintmax_t>(size);
}

std::string readBytes(const std::string& path, std::uintmax_t size) {
  std::string bytes;
  try {
    bytes.resize(static_cast<std::size_t>(size));
  } catch (const std::exception&) {
    fail(path, "cannot read file (" + std::to_string(size) + " bytes do not fit in memory)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size)))
    fail(path, "read error (the file changed while being read?)");
  return bytes;
}

enum class Reader { Obj, Stl, Ply, Off, Assimp };

// By extension; files with another extension whose first bytes name one of the simple formats
// go to that reader too.
// The file's extension in lower case (".obj").
std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

Reader readerFor(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".obj") return Reader::Obj;
  if (ext == ".stl") return Reader::Stl;
  if (ext == ".ply") return Reader::Ply;
  if (ext == ".off") return Reader::Off;
  char head[5] = {};
  std::ifstream in(path, std::ios::binary);
  in.read(head, 4);
  if (std::strncmp(head, "ply\n", 4) == 0 || std::strncmp(head, "ply\r", 4) == 0) return Reader::Ply;
  if (std::strncmp(head, "OFF", 3) == 0 && std::isspace(static_cast<unsigned char>(head[3])))
    return Reader::Off;
  return Reader::Assimp;
}

void readOwn(const std::string& path, Reader reader, std::uintmax_t size, double unit, Loaded& out,
             const std::function<void(const std::string&)>& warn) {
  const std::string bytes = readBytes(path, size);
  internal::RawMesh raw;
  try {
    switch (reader) {
      case Reader::Obj: raw = internal::readObj(bytes); break;
      case Reader::Stl: raw = internal::readStl(bytes); break;
      case Reader::Ply: raw = internal::readPly(bytes); break;
      case Reader::Off: raw = internal::readOff(bytes); break;
      case Reader::Assimp: break;
    }
  } catch (const internal::ReadError& e) {
    fail(path, e.what());
  } catch (const std::bad_alloc&) {
    fail(path, "the mesh does not fit in memory");
  }
  if (raw.triangles.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()) ||
      raw.vertexCount() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    fail(path, "more than 2^31 vertices or triangles");
  out.vertices.resize(raw.vertexCount());
  for (std::size_t i = 0; i < out.vertices.size(); ++i) {
    const float* p = raw.xyz.data() + 3 * i;
    // "+ 0.0" turns -0 into +0, as the identity node transform did on the assimp path.
    out.vertices[i] = Eigen::Vector3d(p[0] + 0.0, p[1] + 0.0, p[2] + 0.0) * unit;
  }
  out.triangles.reserve(raw.triangles.size());
  for (const auto& t : raw.triangles)
    out.triangles.emplace_back(static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2]));
  if (raw.short_faces > 0)
    warn("skipped " + std::to_string(raw.short_faces) + " faces with fewer than 3 vertices");
  if (raw.fan_faces > 0)
    warn("triangulated " + std::to_string(raw.fan_faces) +
         " polygons as fans from their first vertex (more than " +
         std::to_string(internal::PolygonTriangulator::kMaxEarClipVertices) +
         " vertices, or too irregular for ear clipping)");
  if (raw.unclipped_polygons > 0)
    warn(std::to_string(raw.unclipped_polygons) +
         " polygons are not simple (no ear to clip): only part of each was triangulated");
}

void readWithAssimp(const std::string& path, double unit, Loaded& out,
                    const std::function<void(const std::string&)>& warn) {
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

  long skipped_faces = 0;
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
          const int base = static_cast<int>(out.vertices.size());
          for (unsigned v = 0; v < m->mNumVertices; ++v) {
            const Eigen::Vector4d p(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z, 1.0);
            out.vertices.push_back((X * p).head<3>() * unit);
          }
          for (unsigned f = 0; f < m->mNumFaces; ++f) {
            const aiFace& face = m->mFaces[f];
            bool ok = face.mNumIndices == 3;
            for (unsigned k = 0; ok && k < 3; ++k) ok = face.mIndices[k] < m->mNumVertices;
            if (!ok) {
              ++skipped_faces;
              continue;
            }
            out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                       base + static_cast<int>(face.mIndices[1]),
                                       base + static_cast<int>(face.mIndices[2]));
          }
        }
        for (unsigned c = 0; c < node->mNumChildren; ++c)
          visit(node->mChildren[c], X, depth + 1);
      };
  // Assimp turns every COLLADA scene Y-up (it rotates a Z_UP or X_UP asset's root node); meshes
  // here live in Z-up frames (URDF links, objects on a z-up table), so COLLADA's up axis is mapped
  // to +z instead: a quarter turn about x after assimp's conversion (Y_UP y -> z; Z_UP unchanged).
  Eigen::Matrix4d X_root = Eigen::Matrix4d::Identity();
  if (lowerExtension(path) == ".dae") X_root.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  visit(scene->mRootNode, X_root, 0);
  if (skipped_faces > 0) warn("skipped " + std::to_string(skipped_faces) + " non-triangle faces");
  for (unsigned i = 0; i < scene->mNumMeshes; ++i)
    if (!used[i]) warn("mesh " + std::to_string(i) + " is not referenced by any scene node; ignored");
}

// The checks and cleanup after either reader: finite coordinates within max_coordinate, joined
// vertices, no degenerate triangles, outward winding.
TriangleMesh finish(const std::string& path, const LoadOptions& options, Loaded& loaded,
                    const std::function<void(const std::string&)>& warn) {
  for (std::size_t i = 0; i < loaded.vertices.size(); ++i) {
    const Eigen::Vector3d& q = loaded.vertices[i];
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(q[k]))
        fail(path, "vertex " + std::to_string(i + 1) + " has a NaN or infinite coordinate (" +
                       roundTrip(q[k]) + ")");
      if (std::abs(q[k]) > options.max_coordinate)
        fail(path, "vertex " + std::to_string(i + 1) + " has coordinate " + roundTrip(q[k]) +
                       " m (after units and scale), beyond max_coordinate = " +
                       roundTrip(options.max_coordinate) + " m");
    }
  }
  if (loaded.triangles.empty()) fail(path, "no triangles (points, lines or empty meshes only)");

  TriangleMesh mesh;
  mesh.vertices.resize(3, static_cast<Eigen::Index>(loaded.vertices.size()));
  for (std::size_t i = 0; i < loaded.vertices.size(); ++i)
    mesh.vertices.col(static_cast<Eigen::Index>(i)) = loaded.vertices[i];
  mesh.triangles.resize(3, static_cast<Eigen::Index>(loaded.triangles.size()));
  for (std::size_t i = 0; i < loaded.triangles.size(); ++i)
    mesh.triangles.col(static_cast<Eigen::Index>(i)) = loaded.triangles[i];
  loaded = Loaded{};

  const double span = (mesh.vertices.rowwise().maxCoeff() - mesh.vertices.rowwise().minCoeff()).maxCoeff();
  const int dropped = cleanMesh(mesh, 0.0);
  if (dropped > 0) warn("dropped " + std::to_string(dropped) + " degenerate triangles");
  if (mesh.triangles.cols() == 0)
    fail(path, "no triangles left after dropping degenerate ones (zero area; the mesh spans " +
                   roundTrip(span) + " m)");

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

TriangleMesh load(const std::string& path, const LoadOptions& options,
                  std::vector<std::string>* warnings, bool assimp_only) {
  checkOptions(options);
  auto warn = [&](const std::string& w) {
    if (warnings) warnings->push_back(w);
  };
  const std::uintmax_t size = probeFile(path);
  const double unit = metresPerUnit(options.units) * options.scale;
  Loaded loaded;
  const Reader reader = assimp_only ? Reader::Assimp : readerFor(path);
  if (reader == Reader::Assimp) readWithAssimp(path, unit, loaded, warn);
  else readOwn(path, reader, size, unit, loaded, warn);
  return finish(path, options, loaded, warn);
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, const LoadOptions& options,
                      std::vector<std::string>* warnings) {
  return load(path, options, warnings, false);
}

TriangleMesh loadMeshWithAssimp(const std::string& path, const LoadOptions& options,
                                std::vector<std::string>* warnings) {
  return load(path, options, warnings, true);
}

}  // namespace graspsynth::geometry
