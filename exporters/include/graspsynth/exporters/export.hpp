// `graspsynth export`: a grasps file in the formats other tools read.
//
//   moveit    a YAML list of moveit_msgs/msg/Grasp (ROS 2 field names); each item is the message
//             `ros2 topic pub TOPIC moveit_msgs/msg/Grasp "ITEM"` takes. grasp_pose = the pose of
//             the hand's root link (MoveIt's end-effector parent link) in the object frame.
//   isaac     isaac_grasp YAML, format_version 1.0 (Isaac ROS / Isaac Sim grasp editor): the
//             gripper frame = the hand's root link; orientation {w, xyz}; cspace_position and
//             pregrasp_cspace_position = the actuated joints.
//   graspgen  GraspGen's dataset JSON: object file and scale, grasps.transforms = 4x4 poses of the
//             gripper's base link (the hand's root link, in its URDF frame: GraspGen's loader
//             multiplies them by the gripper config's transform_offset_from_asset_to_graspgen_
//             convention), grasps.object_in_gripper = true for every grasp of the file.
//   acronym   HDF5 in ACRONYM's layout (NVlabs/acronym): object/file, object/scale (metres per
//             file unit), object/mass, grasps/transforms N x 4 x 4 = the gripper frame in the
//             object frame (origin at the root link, z = approach, x = closing axis: the Franka
//             hand of ACRONYM's create_gripper_marker), grasps/qualities/graspsynth/*, and
//             graspsynth/X_gripper_tcp. A binary image; InputError when built without HDF5.
//
// Frames: the grasps file's X_object_root (= X_object_tcp * hand.X_tcp_root, the hand's root link
// in the object frame) and joint states (every moving joint of the hand, mimic joints included);
// older files without them get them from the hand (io::withHandState).
#pragma once

#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/hand.hpp"

#include <Eigen/Geometry>

#include <string>
#include <utility>
#include <vector>

namespace graspsynth::exporters {

enum class Format { MoveIt, Isaac, GraspGen, Acronym };

/// "moveit", "isaac", "graspgen", "acronym"; InputError (field `format`) naming the choices otherwise.
Format formatFromString(const std::string& name);
/// The names formatFromString accepts, comma-separated.
std::string formatNames();

struct ExportOptions {
  /// Name of the object frame: MoveIt's header.frame_id, Isaac's object_frame.
  std::string object_frame = "object";
  /// MoveIt: min_distance of the approach and retreat = this fraction of desired_distance.
  double min_distance_fraction = 0.5;
};

/// The text of `file` in `format`. `hand` must be the hand of the file (io::checkHandMatches);
/// it fills the fields older files lack (io::withHandState).
std::string exportGrasps(const io::GraspsFile& file, const planner::Hand& hand, Format format,
                         const ExportOptions& options = {});

}  // namespace graspsynth::exporters
