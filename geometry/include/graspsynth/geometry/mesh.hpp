// Triangle meshes: loading (own bounded readers for OBJ, STL, PLY, OFF; assimp for glTF/GLB,
// COLLADA and the rest), unit conversion, cleanup, topology report and OBJ writing. All
// coordinates in metres after loading. assimp stays inside src/mesh_loader.cpp; nothing here
// pulls it in.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <utility>
#include <vector>

namespace graspsynth::geometry {

/// An indexed triangle mesh in the object frame. Columns of `vertices` are points (metres);
/// columns of `triangles` are vertex indices, counter-clockwise seen from outside, so the face
/// normal (v1 - v0) x (v2 - v0) points out of the object.
struct TriangleMesh {
  Eigen::Matrix3Xd vertices;
  Eigen::Matrix3Xi triangles;
};

/// Length unit of the numbers stored in a mesh file.
enum class Units { M, CM, MM };

/// "m" | "cm" | "mm" -> Units. Throws std::invalid_argument naming the value otherwise.
Units unitsFromString(const std::string& text);
/// Units -> "m" | "cm" | "mm".
std::string toString(Units units);
/// Metres per file unit (1, 0.01, 0.001).
double metresPerUnit(Units units);

/// Largest |coordinate| of a loaded mesh by default, in metres (LoadOptions::max_coordinate; the
/// planner holds objects to it too): no object to grasp is a kilometre across, and coordinates
/// near 1e30 overflow the planner's geometry.
inline constexpr double kMaxCoordinate = 1e6;

/// How to interpret a mesh file. The vertices are multiplied by metresPerUnit(units) * scale.
struct LoadOptions {
  Units units = Units::M;
  double scale = 1.0;  ///< extra uniform scale (finite, > 0)
  /// Largest |coordinate| accepted, in metres after units and scale (finite, > 0): a mesh
  /// reaching farther is rejected.
  double max_coordinate = kMaxCoordinate;
};

/// Load options from a unit name (m, cm, mm) and an extra scale (finite, > 0). Throws
/// InputError naming the field units or scale.
LoadOptions loadOptions(const std::string& units, double scale);

/// Loads every mesh of the file's scene, applies the node transforms, triangulates, joins
/// identical vertices, drops degenerate triangles (repeated vertex or zero area), and flips
/// closed parts whose signed volume is negative so that normals point outward.
/// OBJ, STL, PLY and OFF (by extension, or by a "ply" / "OFF" first line) go to the project's
/// own readers, whose work and memory are bounded by the file size and which give the meshes
/// assimp 5.2 gave for valid files; other formats go to assimp.
/// Throws std::invalid_argument with one line "PATH: problem" for unreadable, empty, truncated,
/// garbage or non-mesh files, header counts the file cannot hold, out-of-range indices,
/// NaN/Inf vertices or vertices beyond max_coordinate, no triangles left, or bad options.
/// Non-fatal problems found along the way (dropped triangles, flipped parts, ...) are appended
/// to `warnings` when it is not null.
TriangleMesh loadMesh(const std::string& path, const LoadOptions& options = {},
                      std::vector<std::string>* warnings = nullptr);

/// loadMesh with every format read by assimp 5.2, the reference the own readers are tested
/// against. Not hardened: a hostile OBJ, STL, PLY or OFF file can crash or hang it.
TriangleMesh loadMeshWithAssimp(const std::string& path, const LoadOptions& options = {},
                                std::vector<std::string>* warnings = nullptr);

/// Writes the mesh as a Wavefront OBJ (vertices with 9 significant digits, 1-based faces).
/// Throws std::invalid_argument when the file cannot be written.
void saveObj(const TriangleMesh& mesh, const std::string& path, const std::string& comment = "");

/// Topology of a mesh after joining identical vertices.
struct MeshTopology {
  bool closed = false;           ///< every edge shared by exactly two triangles (watertight)
  int parts = 0;                 ///< connected components (sharing a vertex connects)
  int boundary_edges = 0;        ///< edges with one triangle
  int non_manifold_edges = 0;    ///< edges with three or more triangles
  int inconsistent_edges = 0;    ///< edges whose two triangles traverse them the same way
  std::vector<int> part_of_triangle;  ///< component index of each triangle, 0..parts-1
  std::vector<bool> part_closed;      ///< per component: closed and consistently oriented
};

/// Edge and component analysis of `mesh`.
MeshTopology analyzeTopology(const TriangleMesh& mesh);

/// Joins vertices with identical coordinates and drops degenerate triangles (repeated index or
/// area below `min_area` m^2). Returns the number of triangles dropped.
int cleanMesh(TriangleMesh& mesh, double min_area = 0.0);

/// Axis-aligned bounds (min, max) of the vertices. Throws std::invalid_argument when empty.
std::pair<Eigen::Vector3d, Eigen::Vector3d> boundingBox(const TriangleMesh& mesh);

/// Distance from p to the nearest edge (boundary) of triangle t [m]: for a point on the
/// triangle, how far it is from the triangle's edges and vertices.
double distanceToTriangleEdges(const TriangleMesh& mesh, int t, const Eigen::Vector3d& p);

/// The mesh expressed in frame B: every vertex p_A becomes X_B_A * p_A (triangles unchanged).
TriangleMesh transformed(const TriangleMesh& mesh_A, const Eigen::Isometry3d& X_B_A);

}  // namespace graspsynth::geometry
