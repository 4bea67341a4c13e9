// The built-in hands, embedded as URDF + grasp-config strings so the binary works anywhere.
#pragma once

#include <string>

namespace graspsynth::planner {

/// Fills the URDF and config JSON of a built-in hand; false when `name` is not built in.
bool builtinHand(const std::string& name, std::string& urdf_xml, std::string& config_json);

}  // namespace graspsynth::planner
