// Helpers for the geometry tests: temp dirs, exception-message checks, test files in every
// format, and broken files with the problem each must report.
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <unistd.h>

namespace graspsynth::test {

using geometry::TriangleMesh;

/// A fresh directory under the system temp dir, removed with its contents at scope exit.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "graspsynth_test_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

/// Expects f() to throw std::invalid_argument whose message contains `expected`.
template <class F>
void expectThrowsMessage(F&& f, const std::string& expected) {
  try {
    f();
    ADD_FAILURE() << "expected std::invalid_argument containing '" << expected << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos)
        << "message: " << e.what() << "\nexpected to contain: " << expected;
  }
}

/// The shared mesh folder (../shared/meshes next to the source tree, or /work/shared/meshes),
/// empty when absent.
inline std::string sharedMeshesDir() {
  for (const std::string& dir : {std::string(GRASPSYNTH_SOURCE_DIR) + "/../shared/meshes",
                                std::string("/work/shared/meshes")})
    if (std::filesystem::is_directory(dir)) return dir;
  return "";
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
}

template <class T>
void appendRaw(std::string& s, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  s.append(bytes, sizeof(T));
}

inline std::string binaryStl(const TriangleMesh& m, std::uint32_t claimed_facets) {
  std::string s(80, ' ');
  s.replace(0, 6, "binary");
  appendRaw<std::uint32_t>(s, claimed_facets);
  for (Eigen::Index t = 0; t < m.triangles.cols(); ++t) {
    for (int k = 0; k < 3; ++k) appendRaw<float>(s, 0.0f);
    for (int v = 0; v < 3; ++v)
      for (int k = 0; k < 3; ++k)
        appendRaw<float>(s, static_cast<float>(m.vertices(k, m.triangles(v, t))));
    appendRaw<std::uint16_t>(s, 0);
  }
  return s;
}

/// Writes `box` (closed, centred at 0) as OBJ, STL ascii and binary, PLY, OFF, glTF, GLB and
/// COLLADA (Z_UP, so its coordinates are the others': loadMesh maps COLLADA's up axis to +z);
/// the glTF, GLB and COLLADA place it under a node translated by (1, 2, 3).
/// Returns (file, expected centre of mass).
inline std::vector<std::pair<std::string, Eigen::Vector3d>> writeBoxInAllFormats(
    const std::string& dir, const TriangleMesh& box) {
  std::vector<std::pair<std::string, Eigen::Vector3d>> files;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero(), offset(1, 2, 3);
  const Eigen::Index nv = box.vertices.cols(), nt = box.triangles.cols();
  std::ostringstream obj, stl, ply, off;
  obj.precision(17);
  stl.precision(17);
  ply.precision(17);
  off.precision(17);
  for (Eigen::Index i = 0; i < nv; ++i)
    obj << "v " << box.vertices.col(i).transpose() << "\n";
  for (Eigen::Index t = 0; t < nt; ++t) obj << "f " << (box.triangles.col(t).array() + 1).transpose() << "\n";
  writeFile(dir + "/box.obj", obj.str());
  files.emplace_back(dir + "/box.obj", zero);

  stl << "solid box\n";
  for (Eigen::Index t = 0; t < nt; ++t) {
    stl << " facet normal 0 0 0\n  outer loop\n";
    for (int v = 0; v < 3; ++v) stl << "   vertex " << box.vertices.col(box.triangles(v, t)).transpose() << "\n";
    stl << "  endloop\n endfacet\n";
  }
  stl << "endsolid box\n";
  writeFile(dir + "/box_ascii.stl", stl.str());
  files.emplace_back(dir + "/box_ascii.stl", zero);
  writeFile(dir + "/box_binary.stl", binaryStl(box, static_cast<std::uint32_t>(nt)));
  files.emplace_back(dir + "/box_binary.stl", zero);

  ply << "ply\nformat ascii 1.0\nelement vertex " << nv
      << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << nt
      << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (Eigen::Index i = 0; i < nv; ++i) ply << box.vertices.col(i).transpose() << "\n";
  for (Eigen::Index t = 0; t < nt; ++t) ply << "3 " << box.triangles.col(t).transpose() << "\n";
  writeFile(dir + "/box.ply", ply.str());
  files.emplace_back(dir + "/box.ply", zero);

  off << "OFF\n" << nv << " " << nt << " 0\n";
  for (Eigen::Index i = 0; i < nv; ++i) off << box.vertices.col(i).transpose() << "\n";
  for (Eigen::Index t = 0; t < nt; ++t) off << "3 " << box.triangles.col(t).transpose() << "\n";
  writeFile(dir + "/box.off", off.str());
  files.emplace_back(dir + "/box.off", zero);

  // glTF: float32 positions then uint16 indices in one buffer.
  std::string bin;
  for (Eigen::Index i = 0; i < nv; ++i)
    for (int k = 0; k < 3; ++k) appendRaw<float>(bin, static_cast<float>(box.vertices(k, i)));
  const std::size_t index_offset = bin.size();
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int k = 0; k < 3; ++k) appendRaw<std::uint16_t>(bin, static_cast<std::uint16_t>(box.triangles(k, t)));
  while (bin.size() % 4) bin.push_back('\0');
  const Eigen::Vector3d lo = box.vertices.rowwise().minCoeff(), hi = box.vertices.rowwise().maxCoeff();
  auto gltfJson = [&](const std::string& uri) {
    std::ostringstream j;
    j.precision(9);
    j << R"({"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],)"
      << R"("nodes":[{"children":[1],"translation":[1,2,3]},{"mesh":0}],)"
      << R"("meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1,"mode":4}]}],)"
      << R"("buffers":[{"byteLength":)" << bin.size() << uri << "}],"
      << R"("bufferViews":[{"buffer":0,"byteOffset":0,"byteLength":)" << index_offset
      << R"(},{"buffer":0,"byteOffset":)" << index_offset
      << R"(,"byteLength":)" << 6 * nt << "}],"
      << R"("accessors":[{"bufferView":0,"componentType":5126,"count":)" << nv
      << R"(,"type":"VEC3","min":[)" << lo.x() << "," << lo.y() << "," << lo.z() << R"(],"max":[)"
      << hi.x() << "," << hi.y() << "," << hi.z() << "]},"
      << R"({"bufferView":1,"componentType":5123,"count":)" << 3 * nt << R"(,"type":"SCALAR"}]})";
    return j.str();
  };
  writeFile(dir + "/box.bin", bin);
  writeFile(dir + "/box.gltf", gltfJson(R"(,"uri":"box.bin")"));
  files.emplace_back(dir + "/box.gltf", offset);
  std::string json = gltfJson("");
  while (json.size() % 4) json.push_back(' ');
  std::string glb = "glTF";
  appendRaw<std::uint32_t>(glb, 2);
  appendRaw<std::uint32_t>(glb, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  appendRaw<std::uint32_t>(glb, static_cast<std::uint32_t>(json.size()));
  appendRaw<std::uint32_t>(glb, 0x4E4F534Au);
  glb += json;
  appendRaw<std::uint32_t>(glb, static_cast<std::uint32_t>(bin.size()));
  appendRaw<std::uint32_t>(glb, 0x004E4942u);
  glb += bin;
  writeFile(dir + "/box.glb", glb);
  files.emplace_back(dir + "/box.glb", offset);

  std::ostringstream dae;
  dae.precision(17);
  dae << R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
 <asset><unit name="meter" meter="1"/><up_axis>Z_UP</up_axis></asset>
 <library_geometries><geometry id="box-mesh"><mesh>
  <source id="box-pos"><float_array id="box-pos-array" count=")" << 3 * nv << "\">";
  for (Eigen::Index i = 0; i < nv; ++i) dae << box.vertices.col(i).transpose() << " ";
  dae << R"(</float_array>
   <technique_common><accessor source="#box-pos-array" count=")" << nv << R"(" stride="3">
    <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
   </accessor></technique_common></source>
  <vertices id="box-vtx"><input semantic="POSITION" source="#box-pos"/></vertices>
  <triangles count=")" << nt << R"("><input semantic="VERTEX" source="#box-vtx" offset="0"/><p>)";
  for (Eigen::Index t = 0; t < nt; ++t) dae << box.triangles.col(t).transpose() << " ";
  dae << R"(</p></triangles>
 </mesh></geometry></library_geometries>
 <library_visual_scenes><visual_scene id="Scene"><node id="box"><translate>1 2 3</translate>
  <instance_geometry url="#box-mesh"/></node></visual_scene></library_visual_scenes>
 <scene><instance_visual_scene url="#Scene"/></scene>
</COLLADA>
)";
  writeFile(dir + "/box.dae", dae.str());
  files.emplace_back(dir + "/box.dae", offset);
  return files;
}

/// Broken mesh files and a fragment of the message each must produce.
inline std::vector<std::pair<std::string, std::string>> writeBrokenFiles(const std::string& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  auto add = [&](const std::string& name, const std::string& bytes, const std::string& problem) {
    writeFile(dir + "/" + name, bytes);
    files.emplace_back(dir + "/" + name, problem);
  };
  files.emplace_back(dir + "/missing.obj", "cannot open file");
  add("empty.obj", "", "file is empty");
  add("empty.stl", "", "file is empty");
  std::mt19937_64 rng(1);
  std::string garbage(4096, '\0');
  for (char& c : garbage) c = static_cast<char>(rng() & 0xff);
  add("garbage.stl", garbage, "neither ASCII STL");
  add("garbage.ply", garbage, "not a PLY file");
  add("garbage.bin", garbage, "cannot read mesh");
  add("notes.txt", "this is not a mesh\njust some text\n", "cannot read mesh");
  add("data.json", "{\"contacts\": []}\n", "cannot read mesh");
  TriangleMesh tri;
  tri.vertices.resize(3, 3);
  tri.vertices << 0, 1, 0, 0, 0, 1, 0, 0, 0;
  tri.triangles.resize(3, 1);
  tri.triangles << 0, 1, 2;
  std::string stl = binaryStl(tri, 100);  // claims 100 facets, holds 1
  add("truncated.stl", stl, "claims 100 facets");
  add("truncated.ply",
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\nproperty float y\n"
      "property float z\nelement face 12\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n",
      "truncated");
  add("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN or infinite");
  add("inf.obj", "v 1e999 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "NaN or infinite");
  add("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n", "no triangles");
  add("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n", "no triangles");
  add("degenerate.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n",
      "no triangles left after dropping degenerate ones");
  std::filesystem::create_directory(dir + "/folder.obj");
  files.emplace_back(dir + "/folder.obj", "cannot open file (is a directory)");
  add("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "vertex index 4 is out of range (3 vertices)");
  return files;
}

}  // namespace graspsynth::test
