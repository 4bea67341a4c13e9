#include "common.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/output_file.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

namespace graspsynth::apps {

std::string readInput(const std::string& path) {
  if (path == "-") {
    std::ostringstream ss;
    ss << std::cin.rdbuf();
    return ss.str();
  }
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("", "is a folder, expected a file", path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("", std::string("cannot open file (") + std::strerror(errno) + ")", path);
  std::string content;
  try {
    content.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  } catch (const std::ios_base::failure& e) {
    throw InputError("", std::string("read error (") + e.what() + ")", path);
  }
  if (in.bad()) throw InputError("", "read error", path);
  return content;
}

void writeOutput(const std::string& path, const std::string& content) {
  if (path.empty() || path == "-") {
    writeStdout(content);
    return;
  }
  writeFileAtomic(path, content);
}

std::string sizeWarning(const geometry::TriangleMesh& mesh, const geometry::LoadOptions& load) {
  constexpr double kSmallest = 0.005, kLargest = 2.0;  // m: plausible objects to grasp
  const auto [lo, hi] = geometry::boundingBox(mesh);
  const double size = (hi - lo).maxCoeff();
  if (size >= kSmallest && size <= kLargest) return "";
  auto metres = [](double v) {
    char text[64];
    if (v >= 1) std::snprintf(text, sizeof text, "%.3g m", v);
    else if (v >= 0.01) std::snprintf(text, sizeof text, "%.3g cm", v * 100);
    else std::snprintf(text, sizeof text, "%.3g mm", v * 1000);
    return std::string(text);
  };
  // The unit under which the file's numbers give a size nearest 10 cm (a typical object).
  std::string best;
  double best_size = 0, best_score = 1e300;
  for (geometry::Units u : {geometry::Units::M, geometry::Units::CM, geometry::Units::MM}) {
    if (u == load.units) continue;
    const double s = size / geometry::metresPerUnit(load.units) * geometry::metresPerUnit(u);
    const double score = std::abs(std::log(s / 0.1));
    if (s >= kSmallest && s <= kLargest && score < best_score) {
      best = geometry::toString(u);
      best_size = s;
      best_score = score;
    }
  }
  std::string text = "the object is " + metres(size) + " across (largest bounding-box side) with --units " +
                     geometry::toString(load.units) + ", implausible for an object to grasp (5 mm to 2 m)";
  if (!best.empty()) text += ": did you mean --units " + best + " (" + metres(best_size) + ")?";
  else text += ": check --units and --scale";
  return text;
}

std::vector<std::string> topologyWarnings(const geometry::TriangleMesh& mesh) {
  std::vector<std::string> warnings;
  const geometry::MeshTopology topo = geometry::analyzeTopology(mesh);
  if (topo.boundary_edges > 0)
    warnings.push_back("surface is open: " + std::to_string(topo.boundary_edges) + " boundary edges");
  if (topo.non_manifold_edges > 0)
    warnings.push_back(std::to_string(topo.non_manifold_edges) +
                       " non-manifold edges (shared by 3 or more triangles)");
  if (topo.inconsistent_edges > 0)
    warnings.push_back(std::to_string(topo.inconsistent_edges) +
                       " edges with inconsistent triangle orientation");
  return warnings;
}

void printWarning(const std::string& text) { std::cerr << "graspsynth: warning: " << text << "\n"; }

InputError withFlagName(const InputError& error, const FlagNames& flags) {
  const auto it = flags.find(error.field());
  return it == flags.end() ? error : error.renamed(it->second);
}

int withFlagNames(const FlagNames& flags, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    if (!e.context().empty()) throw;
    throw withFlagName(e, flags);
  }
}

}  // namespace graspsynth::apps
