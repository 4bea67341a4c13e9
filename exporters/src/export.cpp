// The exporters (export.hpp): YAML written by hand (block style, numbers round-trip exactly,
// strings double-quoted), GraspGen's JSON with nlohmann.
#include "graspsynth/exporters/export.hpp"

#include "acronym.hpp"
#include "graspsynth/core/error.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/io/grasps_inputs.hpp"

#include <nlohmann/json.hpp>

#include <sstream>

namespace graspsynth::exporters {
namespace {

struct FormatName {
  Format format;
  const char* name;
};
constexpr FormatName kFormats[] = {
    {Format::MoveIt, "moveit"}, {Format::Isaac, "isaac"}, {Format::GraspGen, "graspgen"}, {Format::Acronym, "acronym"}};

// Shortest exact spelling, always a YAML float ("1.0", not the integer "1").
std::string num(double v) {
  std::string s = roundTrip(v);
  if (s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

// A YAML double-quoted scalar.
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string list(const std::vector<double>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + num(values[i]);
  return s + "]";
}

std::string xyz(const Eigen::Vector3d& v) {
  return "{x: " + num(v.x()) + ", y: " + num(v.y()) + ", z: " + num(v.z()) + "}";
}

// Quaternion with w >= 0 (of the two that represent a rotation).
Eigen::Quaterniond quaternion(const Eigen::Isometry3d& X) {
  Eigen::Quaterniond q(X.linear());
  q.normalize();
  if (q.w() < 0) q.coeffs() *= -1.0;
  return q;
}

std::string header(const std::string& frame) {
  return "{stamp: {sec: 0, nanosec: 0}, frame_id: " + quoted(frame) + "}";
}

void posture(std::ostringstream& out, const char* name, const std::string& frame,
             const std::vector<std::pair<std::string, double>>& state) {
  std::vector<std::string> names;
  std::vector<double> values;
  for (const auto& [n, v] : state) {
    names.push_back(quoted(n));
    values.push_back(v);
  }
  std::string joined;
  for (std::size_t i = 0; i < names.size(); ++i) joined += (i ? ", " : "") + names[i];
  out << "  " << name << ":\n"
      << "    header: " << header(frame) << "\n"
      << "    joint_names: [" << joined << "]\n"
      << "    points:\n"
      << "      - positions: " << list(values) << "\n"
      << "        velocities: []\n        accelerations: []\n        effort: []\n"
      << "        time_from_start: {sec: 1, nanosec: 0}\n";
}

void gripperTranslation(std::ostringstream& out, const char* name, const std::string& frame,
                        const Eigen::Vector3d& direction, double distance, const ExportOptions& o) {
  out << "  " << name << ":\n"
      << "    direction:\n"
      << "      header: " << header(frame) << "\n"
      << "      vector: " << xyz(direction) << "\n"
      << "    desired_distance: " << num(distance) << "\n"
      << "    min_distance: " << num(o.min_distance_fraction * distance) << "\n";
}

std::string moveit(const io::GraspsFile& file, const ExportOptions& o) {
  const std::string& root = file.hand.root_link;
  std::ostringstream out;
  out << "# moveit_msgs/msg/Grasp list written by graspsynth export from a " << file.schema
      << " file, the hand '" << file.hand.name << "', " << file.grasps.size() << " grasp"
      << (file.grasps.size() == 1 ? "" : "s") << ", best first.\n# grasp_pose: the hand's root link '" << root << "' in the frame '"
      << o.object_frame << "' (the object frame); directions in that frame.\n";
  if (file.grasps.empty()) out << "[]\n";
  for (const io::GraspRecord& g : file.grasps) {
    const Eigen::Isometry3d& X_object_root = *g.X_object_root;
    const Eigen::Quaterniond q = quaternion(X_object_root);
    out << "- id: " << quoted("grasp_" + std::to_string(g.rank)) << "\n";
    posture(out, "pre_grasp_posture", root, g.pregrasp_joint_state);
    posture(out, "grasp_posture", root, g.grasp_joint_state);
    out << "  grasp_pose:\n"
        << "    header: " << header(o.object_frame) << "\n"
        << "    pose:\n"
        << "      position: " << xyz(X_object_root.translation()) << "\n"
        << "      orientation: {x: " << num(q.x()) << ", y: " << num(q.y()) << ", z: " << num(q.z())
        << ", w: " << num(q.w()) << "}\n"
        << "  grasp_quality: " << num(g.score) << "\n";
    gripperTranslation(out, "pre_grasp_approach", o.object_frame, g.approach_direction, g.approach_distance, o);
    gripperTranslation(out, "post_grasp_retreat", o.object_frame, -g.approach_direction, g.approach_distance, o);
    gripperTranslation(out, "post_place_retreat", o.object_frame, -g.approach_direction, g.approach_distance, o);
    out << "  max_contact_force: 0.0\n"
        << "  allowed_touch_objects: [" << quoted(o.object_frame) << "]\n";
  }
  return out.str();
}

std::string isaac(const io::GraspsFile& file, const ExportOptions& o) {
  double best = 0.0;
  for (const io::GraspRecord& g : file.grasps) best = std::max(best, g.score);
  std::ostringstream out;
  out << "# isaac_grasp written by graspsynth export: the gripper frame is the hand's root link;\n"
      << "# confidence = score / best score of the file (metric " << file.run.metric << ").\n"
      << "format: isaac_grasp\nformat_version: 1.0\n"
      << "object_frame: " << quoted(o.object_frame) << "\n"
      << "gripper_frame: " << quoted(file.hand.root_link) << "\n";
  if (file.grasps.empty()) {
    out << "grasps: {}\n";
    return out.str();
  }
  out << "grasps:\n";
  auto joints = [&](const char* name, const std::vector<std::pair<std::string, double>>& values) {
    out << "    " << name << ":" << (values.empty() ? " {}" : "") << "\n";
    for (const auto& [n, v] : values) out << "      " << quoted(n) << ": " << num(v) << "\n";
  };
  for (const io::GraspRecord& g : file.grasps) {
    const Eigen::Isometry3d& X_object_root = *g.X_object_root;
    const Eigen::Quaterniond q = quaternion(X_object_root);
    const Eigen::Vector3d p = X_object_root.translation();
    out << "  " << quoted("grasp_" + std::to_string(g.rank)) << ":\n"
        << "    confidence: " << num(best > 0 ? std::max(0.0, g.score) / best : 0.0) << "\n"
        << "    position: " << list({p.x(), p.y(), p.z()}) << "\n"
        << "    orientation: {w: " << num(q.w()) << ", xyz: " << list({q.x(), q.y(), q.z()}) << "}\n";
    joints("cspace_position", g.grasp_joints);
    joints("pregrasp_cspace_position", g.pregrasp_joints);
  }
  return out.str();
}

std::string graspgen(const io::GraspsFile& file) {
  nlohmann::ordered_json transforms = nlohmann::ordered_json::array(), mask = nlohmann::ordered_json::array(),
                         scores = nlohmann::ordered_json::array();
  for (const io::GraspRecord& g : file.grasps) {
    const Eigen::Matrix4d m = g.X_object_root->matrix();
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    transforms.push_back(rows);
    mask.push_back(true);
    scores.push_back(g.score);
  }
  nlohmann::ordered_json j;
  j["object"] = {{"file", file.object.file},
                 {"scale", geometry::metresPerUnit(geometry::unitsFromString(file.object.units)) * file.object.scale}};
  j["grasps"] = {{"transforms", transforms}, {"object_in_gripper", mask}};
  j["graspsynth"] = {{"schema", file.schema},
                     {"hand", file.hand.name},
                     {"base_link", file.hand.root_link},
                     {"metric", file.run.metric},
                     {"scores", scores}};
  return j.dump(1) + "\n";
}

}  // namespace

Format formatFromString(const std::string& name) {
  for (const FormatName& f : kFormats)
    if (name == f.name) return f.format;
  throw InputError("format", "'" + name + "' is unknown, expected one of " + formatNames());
}

std::string formatNames() {
  std::string s;
  for (const FormatName& f : kFormats) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

std::string exportGrasps(const io::GraspsFile& file, const planner::Hand& hand, Format format,
                         const ExportOptions& options) {
  const io::GraspsFile full = io::withHandState(file, hand);
  if (!(options.min_distance_fraction >= 0 && options.min_distance_fraction <= 1))
    throw InputError("min_distance_fraction", num(options.min_distance_fraction) + " is invalid, expected 0..1");
  switch (format) {
    case Format::MoveIt: return moveit(full, options);
    case Format::Isaac: return isaac(full, options);
    case Format::GraspGen: return graspgen(full);
    case Format::Acronym: return acronym(full);
  }
  return "";
}

}  // namespace graspsynth::exporters
