// The own mesh readers (OBJ, STL, PLY, OFF) against assimp: the same meshes, bit for bit, on every
// bundled and shared mesh, on the shared polygon meshes rewritten as PLY and OFF, and on random
// number spellings; and their answers to hostile files (the reproducers in
// ../shared/reliability/ are run through the CLI in test_hostile_cli.cpp).
#include "geometry_test_util.hpp"

#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/primitives.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace g = graspsynth::geometry;
namespace fs = std::filesystem;
using graspsynth::test::appendRaw;
using graspsynth::test::sharedMeshesDir;
using graspsynth::test::TempDir;
using graspsynth::test::writeFile;

namespace {

// Loads `path` with the own reader and with assimp; expects identical meshes and warnings.
void expectSameAsAssimp(const std::string& path, const g::LoadOptions& options = {}) {
  SCOPED_TRACE(path);
  std::vector<std::string> own_warnings, assimp_warnings;
  const g::TriangleMesh own = g::loadMesh(path, options, &own_warnings);
  const g::TriangleMesh reference = g::loadMeshWithAssimp(path, options, &assimp_warnings);
  ASSERT_EQ(own.vertices.cols(), reference.vertices.cols());
  ASSERT_EQ(own.triangles.cols(), reference.triangles.cols());
  EXPECT_TRUE(own.triangles == reference.triangles);
  // Bit for bit (== also says -0 == +0, which the memcmp below does not).
  EXPECT_TRUE(own.vertices == reference.vertices);
  EXPECT_EQ(0, std::memcmp(own.vertices.data(), reference.vertices.data(),
                           sizeof(double) * static_cast<std::size_t>(own.vertices.size())));
  EXPECT_EQ(own_warnings, assimp_warnings);
}

std::vector<std::string> filesUnder(const std::string& dir, const std::vector<std::string>& exts) {
  std::vector<std::string> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && std::find(exts.begin(), exts.end(), ext) != exts.end())
      files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The vertex coordinates (as text) and polygon faces (0-based) of an OBJ file's v and f lines.
struct Polygons {
  std::vector<std::array<std::string, 3>> vertices;
  std::vector<std::vector<int>> faces;
};

Polygons readObjPolygons(const std::string& path) {
  Polygons p;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "v") {
      std::array<std::string, 3> v;
      words >> v[0] >> v[1] >> v[2];
      p.vertices.push_back(v);
    } else if (word == "f") {
      std::vector<int> face;
      for (std::string t; words >> t;) face.push_back(std::stoi(t.substr(0, t.find('/'))) - 1);
      p.faces.push_back(face);
    }
  }
  return p;
}

// The polygons as PLY (ascii, binary little- or big-endian) and OFF, with shared vertices. The
// OFF file leaves out faces of more than 9 vertices, which assimp drops.
void writePolygonFormats(const Polygons& p, const std::string& stem) {
  std::ostringstream off;
  const auto small = std::count_if(p.faces.begin(), p.faces.end(), [](const auto& f) { return f.size() <= 9; });
  off << "OFF\n" << p.vertices.size() << " " << small << " 0\n";
  for (const auto& v : p.vertices) off << v[0] << " " << v[1] << " " << v[2] << "\n";
  for (const auto& f : p.faces) {
    if (f.size() > 9) continue;
    off << f.size();
    for (int i : f) off << " " << i;
    off << "\n";
  }
  writeFile(stem + ".off", off.str());
  for (const std::string format : {"ascii", "binary_little_endian", "binary_big_endian"}) {
    std::string ply = "ply\nformat " + format + " 1.0\ncomment polygons\nelement vertex " +
                      std::to_string(p.vertices.size()) +
                      "\nproperty float x\nproperty float y\nproperty float z\nelement face " +
                      std::to_string(p.faces.size()) +
                      "\nproperty list uchar int vertex_indices\nend_header\n";
    const bool big = format == "binary_big_endian";
    auto raw = [&](auto value) {
      std::string bytes;
      appendRaw(bytes, value);
      if (big) std::reverse(bytes.begin(), bytes.end());
      ply += bytes;
    };
    for (const auto& v : p.vertices) {
      if (format == "ascii") {
        ply += v[0] + " " + v[1] + " " + v[2] + "\n";
      } else {
        for (const auto& c : v) raw(std::strtof(c.c_str(), nullptr));
      }
    }
    for (const auto& f : p.faces) {
      if (format == "ascii") {
        ply += std::to_string(f.size());
        for (int i : f) ply += " " + std::to_string(i);
        ply += "\n";
      } else {
        raw(static_cast<std::uint8_t>(f.size()));
        for (int i : f) raw(static_cast<std::int32_t>(i));
      }
    }
    writeFile(stem + "_" + format + ".ply", ply);
  }
}

}  // namespace

TEST(MeshReaders, BundledMeshesAsAssimpReadThem) {
  const auto files = filesUnder(std::string(GRASPSYNTH_SOURCE_DIR) + "/meshes", {".obj"});
  EXPECT_GE(files.size(), 5u);
  for (const auto& f : files) expectSameAsAssimp(f);
}

TEST(MeshReaders, SharedYcbMeshesAsAssimpReadThem) {
  const std::string dir = sharedMeshesDir();
  if (dir.empty()) GTEST_SKIP() << "shared meshes not found";
  const auto files = filesUnder(dir, {".obj", ".stl", ".ply", ".off"});
  EXPECT_GE(files.size(), 29u);
  for (const auto& f : files) {
    g::LoadOptions options;
    if (f.find("025_mug") != std::string::npos) options.units = g::Units::CM;
    expectSameAsAssimp(f, options);
  }
}

TEST(MeshReaders, SharedHandMeshesAsAssimpReadThem) {
  const std::string dir = sharedMeshesDir();
  if (dir.empty()) GTEST_SKIP() << "shared meshes not found";
  const auto files = filesUnder(dir + "/../hands", {".obj", ".stl"});
  EXPECT_GE(files.size(), 30u);
  for (const auto& f : files) expectSameAsAssimp(f);
}

// The shared meshes with quads and 32-gons (and the bundled ones), rewritten with shared vertices
// as OFF and PLY: assimp's quad split, ear clipping and NGON index rotation are reproduced.
TEST(MeshReaders, PolygonMeshesAsPlyAndOffAsAssimpReadThem) {
  std::vector<std::string> sources =
      filesUnder(std::string(GRASPSYNTH_SOURCE_DIR) + "/meshes", {".obj"});
  const std::string dir = sharedMeshesDir();
  if (!dir.empty())
    for (const char* name : {"005_tomato_soup_can", "010_potted_meat_can", "006_mustard_bottle",
                             "001_chips_can", "056_tennis_ball", "016_pear"})
      sources.push_back(dir + "/ycb-like/" + name + "/collision_vhacd.obj");
  TempDir tmp;
  int polygons = 0;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const Polygons p = readObjPolygons(sources[i]);
    for (const auto& f : p.faces) polygons += f.size() > 3;
    const std::string stem = tmp.path() + "/mesh" + std::to_string(i);
    writePolygonFormats(p, stem);
    for (const std::string suffix : {".off", "_ascii.ply", "_binary_little_endian.ply",
                                     "_binary_big_endian.ply"})
      expectSameAsAssimp(stem + suffix);
  }
  if (!dir.empty()) {
    EXPECT_GT(polygons, 1000);
  }
}

// Random spellings of numbers (signs, leading zeros, up to 20 decimals, exponents) parse to the
// float assimp's fast_atof gives: each becomes a vertex of its own triangle.
TEST(MeshReaders, NumberSpellingsAsAssimpReadThem) {
  std::mt19937_64 rng(7);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); };
  auto digits = [&](int n) {
    std::string s;
    for (int i = 0; i < n; ++i) s += static_cast<char>('0' + pick(10));
    return s;
  };
  auto number = [&] {
    std::string s = pick(3) == 0 ? "-" : (pick(8) == 0 ? "+" : "");
    const int form = pick(4);
    if (form == 0) s += digits(1 + pick(8));                                  // integer
    else if (form == 1) s += digits(1 + pick(3)) + "." + digits(1 + pick(20));  // decimal
    else if (form == 2) s += "0.0" + digits(pick(18));                        // small
    else s += digits(1 + pick(2)) + "." + digits(pick(9));                    // with exponent
    if (form == 3 || pick(6) == 0)
      s += std::string(pick(2) ? "e" : "E") + (pick(2) ? "-" : (pick(2) ? "+" : "")) +
           std::to_string(pick(30));  // at most 1e8 * 1e29: floats end at 3.4e38
    return s;
  };
  TempDir tmp;
  std::string obj;
  const int count = 3000;
  for (int i = 0; i < count; ++i) {
    // Three distinct far-apart corners keep every triangle non-degenerate.
    obj += "v " + number() + " " + number() + " " + number() + "\n";
    obj += "v 1e6 " + std::to_string(i) + " 0\nv 0 1e6 " + std::to_string(i) + "\n";
    obj += "f " + std::to_string(3 * i + 1) + " " + std::to_string(3 * i + 2) + " " +
           std::to_string(3 * i + 3) + "\n";
  }
  writeFile(tmp.path() + "/numbers.obj", obj);
  g::LoadOptions options;
  options.max_coordinate = 1e300;
  expectSameAsAssimp(tmp.path() + "/numbers.obj", options);
}

// Mutation fuzzing in miniature (the seam issue's libFuzzer harnesses do it at scale): seeded
// byte flips, insertions, deletions, repeated chunks and numbers swapped for extremes (2^31,
// 2^32, -1, 1e308, nan) applied to small valid files of every own format. Every mutant loads or
// throws std::invalid_argument (one line naming the file); nothing else escapes, nothing crashes,
// and a loaded mesh has finite vertices within max_coordinate. Under the sanitizers
// (scripts/test.sh) this also checks every access.
TEST(MeshReaders, MutatedFilesLoadOrFailCleanly) {
  TempDir tmp;
  std::vector<std::string> seeds;
  for (const auto& [file, centre] : graspsynth::test::writeBoxInAllFormats(tmp.path(), g::makeBox({0.05, 0.04, 0.1}))) {
    const std::string ext = fs::path(file).extension().string();
    if (ext == ".obj" || ext == ".stl" || ext == ".ply" || ext == ".off") seeds.push_back(file);
  }
  Polygons quads;  // a cube of quads: polygons in PLY and OFF too
  for (int v = 0; v < 8; ++v)
    quads.vertices.push_back({std::to_string(v & 1), std::to_string((v >> 1) & 1), std::to_string((v >> 2) & 1)});
  quads.faces = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  writePolygonFormats(quads, tmp.path() + "/quads");
  for (const std::string suffix : {".off", "_ascii.ply", "_binary_little_endian.ply", "_binary_big_endian.ply"})
    seeds.push_back(tmp.path() + "/quads" + suffix);
  ASSERT_EQ(seeds.size(), 9u);

  std::mt19937_64 rng(2024);
  auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng() % std::max<std::size_t>(n, 1)); };
  const std::vector<std::string> extremes = {"2147483648", "4294967296", "4294967295", "-1", "0",
                                             "1e308", "-1e39", "nan", "inf", "99999999999999999999"};
  int loaded = 0, rejected = 0;
  for (const std::string& seed : seeds) {
    std::ifstream in(seed, std::ios::binary);
    const std::string original((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (int round = 0; round < 250; ++round) {
      std::string bytes = original;
      for (int edits = 1 + static_cast<int>(pick(4)); edits > 0 && !bytes.empty(); --edits) {
        const std::size_t at = pick(bytes.size());
        switch (pick(5)) {
          case 0: bytes[at] = static_cast<char>(rng()); break;
          case 1: bytes.insert(at, 1, static_cast<char>(rng())); break;
          case 2: bytes.erase(at, 1 + pick(16)); break;
          case 3: bytes.insert(at, bytes.substr(at, 1 + pick(64))); break;
          default: {  // replace the number at or after `at`
            const std::size_t b = bytes.find_first_of("0123456789", at);
            if (b == std::string::npos) break;
            const std::size_t e = bytes.find_first_not_of("0123456789.e-", b);
            bytes.replace(b, (e == std::string::npos ? bytes.size() : e) - b, extremes[pick(extremes.size())]);
          }
        }
      }
      const std::string path = tmp.path() + "/mutant" + fs::path(seed).extension().string();
      writeFile(path, bytes);
      try {
        const g::TriangleMesh m = g::loadMesh(path);
        EXPECT_TRUE(m.vertices.allFinite()) << seed << " round " << round;
        EXPECT_LE(m.vertices.cwiseAbs().maxCoeff(), g::kMaxCoordinate);
        ++loaded;
      } catch (const std::invalid_argument& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind(path + ": ", 0), 0u) << what;
        EXPECT_EQ(what.find('\n'), std::string::npos) << what;
        ++rejected;
      }
    }
  }
  // Both outcomes occur: the mutations neither all break the files nor all leave them valid.
  EXPECT_GT(loaded, 100);
  EXPECT_GT(rejected, 100);
}

namespace {

// A COLLADA file of one triangle list with the given up axis and vertex coordinates (metres).
std::string colladaFile(const std::string& up_axis, const std::vector<Eigen::Vector3d>& vertices,
                        const std::vector<std::array<int, 3>>& triangles) {
  std::ostringstream pos, idx;
  pos.precision(17);
  for (const auto& v : vertices) pos << v.x() << " " << v.y() << " " << v.z() << " ";
  for (const auto& t : triangles) idx << t[0] << " " << t[1] << " " << t[2] << " ";
  std::ostringstream dae;
  dae << "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      << "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      << "  <asset><unit name=\"meter\" meter=\"1\"/><up_axis>" << up_axis << "</up_axis></asset>\n"
      << "  <library_geometries><geometry id=\"g\"><mesh>\n"
      << "    <source id=\"p\"><float_array id=\"pa\" count=\"" << 3 * vertices.size() << "\">" << pos.str()
      << "</float_array><technique_common><accessor source=\"#pa\" count=\"" << vertices.size()
      << "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
      << "<param name=\"Z\" type=\"float\"/></accessor></technique_common></source>\n"
      << "    <vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/></vertices>\n"
      << "    <triangles count=\"" << triangles.size() << "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>"
      << idx.str() << "</p></triangles>\n"
      << "  </mesh></geometry></library_geometries>\n"
      << "  <library_visual_scenes><visual_scene id=\"s\"><node id=\"n\"><instance_geometry url=\"#g\"/></node>"
      << "</visual_scene></library_visual_scenes>\n"
      << "  <scene><instance_visual_scene url=\"#s\"/></scene>\n</COLLADA>\n";
  return dae.str();
}

std::string objFile(const std::vector<Eigen::Vector3d>& vertices, const std::vector<std::array<int, 3>>& triangles) {
  std::ostringstream obj;
  obj.precision(17);
  for (const auto& v : vertices) obj << "v " << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& t : triangles) obj << "f " << t[0] + 1 << " " << t[1] + 1 << " " << t[2] + 1 << "\n";
  return obj.str();
}

// The vertices as sorted columns (loaders may reorder them).
std::vector<std::array<double, 3>> sortedVertices(const g::TriangleMesh& m) {
  std::vector<std::array<double, 3>> v;
  for (Eigen::Index i = 0; i < m.vertices.cols(); ++i) v.push_back({m.vertices(0, i), m.vertices(1, i), m.vertices(2, i)});
  std::sort(v.begin(), v.end());
  return v;
}

}  // namespace

// COLLADA's up axis: a finger-like box written as OBJ and as a Z_UP DAE (the same coordinates), a
// Y_UP DAE and an X_UP DAE (the coordinates each up axis implies by the COLLADA 1.4 spec's
// right/up/in axes) load as the same geometry, within float precision.
TEST(MeshReaders, ColladaUpAxisGivesTheObjGeometry) {
  TempDir dir;
  // An asymmetric box (0.02 x 0.01 x 0.05 m, off the origin): any turn shows.
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i)
    v.emplace_back(0.003 + 0.02 * (i & 1), -0.004 + 0.01 * ((i >> 1) & 1), 0.01 + 0.05 * ((i >> 2) & 1));
  const std::vector<std::array<int, 3>> t = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                                             {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  writeFile(dir.path() + "/finger.obj", objFile(v, t));
  writeFile(dir.path() + "/finger_z.dae", colladaFile("Z_UP", v, t));
  // Y_UP: the file's y is up; the Z-up geometry (x, y, z) is stored as (x, z, -y).
  std::vector<Eigen::Vector3d> y_up, x_up;
  for (const auto& p : v) {
    y_up.emplace_back(p.x(), p.z(), -p.y());
    x_up.emplace_back(p.z(), -p.x(), -p.y());  // X_UP: right = -y, up = x, in = z (COLLADA 1.4 spec)
  }
  writeFile(dir.path() + "/finger_y.dae", colladaFile("Y_UP", y_up, t));
  writeFile(dir.path() + "/finger_x.dae", colladaFile("X_UP", x_up, t));
  const auto reference = sortedVertices(g::loadMesh(dir.path() + "/finger.obj"));
  ASSERT_EQ(reference.size(), 8u);
  for (const char* name : {"finger_z.dae", "finger_y.dae", "finger_x.dae"}) {
    const auto got = sortedVertices(g::loadMesh(dir.path() + "/" + name));
    ASSERT_EQ(got.size(), reference.size()) << name;
    for (std::size_t i = 0; i < got.size(); ++i)
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[i][k], reference[i][k], 1e-8) << name << " vertex " << i;
  }
}

// The Franka's visual finger (COLLADA, Z_UP) and its collision finger (OBJ) are two meshes of the
// same finger: their bounding boxes agree within 5 mm (turned 90 degrees they would differ by cm).
TEST(MeshReaders, FrankaColladaFingerLiesLikeItsObj) {
  const std::string dir = sharedMeshesDir();
  if (dir.empty()) GTEST_SKIP() << "shared meshes not found";
  const std::string meshes = dir + "/../hands/franka_panda_hand/franka_description/meshes/";
  const g::TriangleMesh dae = g::loadMesh(meshes + "visual/finger.dae");
  const g::TriangleMesh obj = g::loadMesh(meshes + "collision/finger.obj");
  const Eigen::Vector3d dae_min = dae.vertices.rowwise().minCoeff(), dae_max = dae.vertices.rowwise().maxCoeff();
  const Eigen::Vector3d obj_min = obj.vertices.rowwise().minCoeff(), obj_max = obj.vertices.rowwise().maxCoeff();
  EXPECT_LE((dae_min - obj_min).cwiseAbs().maxCoeff(), 0.005) << dae_min.transpose() << " vs " << obj_min.transpose();
  EXPECT_LE((dae_max - obj_max).cwiseAbs().maxCoeff(), 0.005) << dae_max.transpose() << " vs " << obj_max.transpose();
}
