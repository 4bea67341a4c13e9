// Small I/O helpers shared by the subcommands.
#pragma once

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/output_file.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/planner/planner.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace graspsynth::apps {

/// Reads a whole file, or stdin for "-". Throws std::invalid_argument naming the file when it
/// cannot be read.
std::string readInput(const std::string& path);

/// Library fields -> the command's flags ("num_grasps" -> "--num-grasps"): libraries speak in
/// fields, the command line in flags.
using FlagNames = std::map<std::string, std::string>;

/// Runs a subcommand's body. An InputError without a context (it names an option, not a file)
/// whose field has a flag is rethrown with the flag in its place, so the one error line names
/// what the user typed.
int withFlagNames(const FlagNames& flags, const std::function<int()>& body);

/// The error with its field replaced by the field's flag, when it has one (whatever its context).
InputError withFlagName(const InputError& error, const FlagNames& flags);

/// Runs body; an InputError about the mesh itself (field "mesh", no context) becomes one naming
/// the mesh file instead.
template <class Body>
auto namingMeshFile(const std::string& file, Body&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    if (e.field() == "mesh" && e.context().empty()) throw InputError("", e.problem(), file);
    throw;
  }
}
/// Writes to stdout for "-" or an empty path, else writeFileAtomic.
void writeOutput(const std::string& path, const std::string& content);

/// A warning when the mesh's size is implausible for an object to grasp with the unit given
/// (bounding box larger than 2 m or smaller than 5 mm), naming the size and the --units value
/// that would make it plausible; empty otherwise.
std::string sizeWarning(const geometry::TriangleMesh& mesh, const geometry::LoadOptions& load);

/// The topology problems `inspect` reports: an open surface, non-manifold and inconsistently
/// oriented edges.
std::vector<std::string> topologyWarnings(const geometry::TriangleMesh& mesh);

/// Prints "graspsynth: warning: TEXT" on stderr, one line.
void printWarning(const std::string& text);

}  // namespace graspsynth::apps
