// The ACRONYM export (HDF5 through io::Hdf5Image), see export.hpp.
#pragma once

#include "graspsynth/io/grasps_file.hpp"

#include <Eigen/Geometry>

#include <string>

namespace graspsynth::exporters {

/// ACRONYM's gripper frame in the TCP frame: origin at the root link's origin, z = the approach
/// axis, x = the closing axis (the direction the fingers part), y = z x x. `hand.X_tcp_root` set.
Eigen::Isometry3d acronymGripperInTcp(const io::HandInfo& hand);

/// The HDF5 file image of `file` (hand fields filled, io::withHandState). Throws InputError when
/// built without HDF5.
std::string acronym(const io::GraspsFile& file);

}  // namespace graspsynth::exporters
