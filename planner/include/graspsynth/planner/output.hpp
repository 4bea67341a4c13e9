// The "graspsynth.grasps/1" document (JSON) and the human-readable summary table.
#pragma once

#include "graspsynth/planner/planner.hpp"

#include <optional>
#include <string>

namespace graspsynth::planner {

/// What the output says about the inputs (the planner does not know file names).
struct OutputInfo {
  std::string object_file;
  std::string units = "m";
  double scale = 1.0;
  std::optional<std::string> support_plane;  ///< as given on the command line
};

/// The JSON document (pretty-printed, trailing newline). Doubles round-trip exactly, so the
/// `quality_input` of a grasp fed to `graspsynth quality` reproduces its `quality` numbers.
std::string graspsToJson(const Hand& hand, const PlanOptions& options, const PlanResult& result,
                         const OutputInfo& info);

/// A short table: rank, score, force closure, epsilon, width, contacts, position.
std::string graspsToTable(const Hand& hand, const PlanOptions& options, const PlanResult& result,
                          const OutputInfo& info);

}  // namespace graspsynth::planner
