// Where hands come from: the JSON grasp config and the URDF (urdfdom) that together describe a
// hand (README "Hands"), read into the hand model of hand.hpp. urdfdom stays inside
// src/urdf_reader.cpp; the JSON is read with core's JSON kit.
#pragma once

#include "graspsynth/planner/hand.hpp"

#include <map>
#include <string>
#include <vector>

namespace graspsynth::planner {

/// The top-level fields a grasp config may have (any other is an error).
const std::vector<std::string>& handConfigFields();

/// Parses a grasp config JSON text (README "Hands" lists the fields). `base_dir` resolves
/// relative paths; returns the config and fills urdf_xml (read from the config's "urdf" file;
/// left as given when the config has no "urdf") and package_dirs. Throws InputError (context
/// `source`) naming the field.
HandConfig parseHandConfig(const std::string& json_text, const std::string& base_dir,
                           const std::string& source, std::string& urdf_xml,
                           std::map<std::string, std::string>& package_dirs);

/// Where the meshes a URDF names are found: package://NAME/... through package_dirs; relative
/// paths in the first folder of mesh_dirs, then base_dir, that holds the file.
struct MeshSearch {
  std::map<std::string, std::string> package_dirs;
  std::vector<std::string> mesh_dirs;
  std::string base_dir;
};

/// Largest XML nesting depth, and number of links, a URDF may have.
inline constexpr int kMaxUrdfDepth = 64;
inline constexpr int kMaxUrdfLinks = 10000;

/// The subtree of `root_link` of a URDF: links (collision shapes in SI units, meshes loaded and
/// scaled), joints (origins, axes, limits, mimic rules). Rejects, with one line naming the
/// element: XML nested deeper than kMaxUrdfDepth, a link with two parent joints, a joint whose
/// parent is its own child or descendant, reversed limits, non-finite or out-of-range numbers.
/// Throws InputError (context `source`).
KinematicTree readUrdf(const std::string& urdf_xml, const std::string& root_link,
                       const MeshSearch& meshes, const std::string& source);

/// Parses `urdf_xml` and builds the hand of `config` on it (readUrdf, then the Hand model).
Hand loadHandFromUrdf(const std::string& urdf_xml, const HandConfig& config,
                      const std::map<std::string, std::string>& package_dirs,
                      const std::string& base_dir, const std::string& source);

}  // namespace graspsynth::planner
