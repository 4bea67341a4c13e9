// What a grasps file names besides itself: the hand it was planned with and the object mesh.
// `view`, `export` (and `validate`) find them here, load the hand and check that it is the
// hand of the file.
#pragma once

#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/hand.hpp"

#include <string>
#include <vector>

namespace graspsynth::io {

/// What the user gave besides the grasps file.
struct GraspsInputs {
  std::string grasps_path;  ///< the grasps file (its folder is the second place to look)
  std::string hand;         ///< built-in name or config path replacing hand.source; empty: none
  std::string mesh;         ///< mesh file replacing object.file; empty: none
};

struct ResolvedInputs {
  std::string hand;  ///< for planner::loadHand: a built-in name or a config path
  std::string mesh;  ///< the object's mesh file
};

/// The hand and mesh of a grasps file: the replacements when given; else hand.source (built-in
/// "hand 'NAME'", or a config path) and object.file, each tried as given (relative to the
/// working directory of the run that wrote the file), then relative to the grasps file's folder.
/// Throws InputError naming the field `hand` or `mesh` when neither exists. `need_mesh` false:
/// the mesh is not looked for (an empty ResolvedInputs::mesh).
ResolvedInputs resolveInputs(const GraspsFile& file, const GraspsInputs& inputs, bool need_mesh = true);

/// The path of each obstacle mesh of the run's scene (run.scene[i].file tried as given, then
/// relative to the grasps file's folder), in order. Throws InputError naming the field
/// `run.scene[i].file` when one exists in neither place.
std::vector<std::string> resolveScene(const GraspsFile& file, const GraspsInputs& inputs);

/// Throws InputError (field `hand`) unless `hand` is the one the grasps were planned with: the
/// same actuated joints in the same order, every link the file names, the same root link and
/// X_tcp_root (within 1e-9) when the file records them.
void checkHandMatches(const GraspsFile& file, const planner::Hand& hand);

/// `file` with the hand fields that older files lack filled from `hand` (checkHandMatches
/// first): hand.root_link, hand.X_tcp_root, each grasp's X_object_root and joint states.
GraspsFile withHandState(GraspsFile file, const planner::Hand& hand);

/// resolveInputs (hand only), planner::loadHand, checkHandMatches.
planner::Hand loadHandOf(const GraspsFile& file, const GraspsInputs& inputs);

}  // namespace graspsynth::io
