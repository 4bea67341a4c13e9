// Small I/O helpers shared by the subcommands.
#pragma once

#include "graspsynth/geometry/mesh.hpp"

#include <string>

namespace graspsynth::apps {

/// Reads a whole file, or stdin for "-". Throws std::invalid_argument naming the file when it
/// cannot be read.
std::string readInput(const std::string& path);

/// Writes content to path atomically: a temporary file in the same folder, then rename, so a
/// reader never sees a partial file. Throws std::invalid_argument when the folder is not
/// writable.
void writeFileAtomic(const std::string& path, const std::string& content);

/// Mesh load options from the --units and --scale command-line values. Throws
/// std::invalid_argument naming the option ("--units: expected m, cm or mm, got 'km'").
geometry::LoadOptions meshLoadOptions(const std::string& units, double scale);

/// Writes to stdout for "-" or an empty path, else writeFileAtomic.
void writeOutput(const std::string& path, const std::string& content);

}  // namespace graspsynth::apps
