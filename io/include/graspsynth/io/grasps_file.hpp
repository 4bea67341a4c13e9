// The grasps file, "graspsynth.grasps/1": a first-class type with its writer and its reader in
// one place. `plan` makes one from a plan (fromPlan) and writes it (toJson); `view`, `export`,
// `validate` and `dataset merge` read it (readGraspsFile) and get the same struct back.
// Conventions (README "Output"): SI units; every pose, point and direction in the object frame;
// X_object_tcp = pose of the hand's TCP frame in the object frame; outward contact normals.
#pragma once

#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/planner.hpp"
#include "graspsynth/quality/quality.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace graspsynth::io {

inline constexpr const char* kGraspsSchema = "graspsynth.grasps/1";

/// The object the grasps are for.
struct ObjectInfo {
  std::string file;
  std::string units = "m";      ///< units of the mesh file (converted to metres on load)
  double scale = 1.0;           ///< extra uniform scale applied after the units
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  double max_radius = 0.0;
  std::string mass_properties_from;
  /// kg, and how it was obtained ("mass", "density", "default_density"); absent in files of
  /// graspsynth before grasp strength (then `validate` asks for a re-plan).
  std::optional<double> mass;
  std::string mass_from;
  std::optional<double> density;  ///< kg/m^3
};

/// The hand the grasps are for.
struct HandInfo {
  std::string name;
  std::string source;           ///< built-in name ("hand 'parallel-jaw'") or the config path
  std::string tcp_link;
  /// The hand's root link (empty in files written before it was recorded).
  std::string root_link;
  /// Pose of the root link in the TCP frame (absent in older files: then from the hand).
  std::optional<Eigen::Isometry3d> X_tcp_root;
  /// The hand's URDF file; absent for a built-in hand (or in older files).
  std::optional<std::string> urdf;
  std::vector<std::string> joint_names;  ///< actuated joints, in the order of the joint maps
  std::vector<std::string> contact_links;
  quality::ContactModel contact_model = quality::ContactModel::Soft;
  double mu = 0.5;
  double torsional_friction = 0.0;
  std::optional<double> max_width;
  std::optional<double> grip_force;  ///< N per finger, shared by its contacts (absent in older files)
  Eigen::Vector3d approach_axis_tcp = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d closing_axis_tcp = Eigen::Vector3d::UnitY();
  planner::HandSymmetry symmetry;  ///< the turns min_pose_distance treats as the same grasp
};

/// The support plane a plan used: the hand stayed on the side normal . p >= offset (object frame).
struct PlaneInfo {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;
  std::string from;  ///< how it was chosen: "table below the object (up z)", "given: z=0", ...
};

/// The resting pose a plan assumed (graspsynth stable-poses): the object as it lies on the table.
struct StablePoseInfo {
  int index = 0;
  double probability = 0.0;
  Eigen::Isometry3d X_table_object = Eigen::Isometry3d::Identity();
};

/// One obstacle mesh of the plan's scene: the file, its length unit and its pose in the object
/// frame (identity, or X_object_table with a stable pose: scene files are then in the table frame).
struct SceneInfo {
  std::string file;
  std::string units = "m";
  Eigen::Isometry3d X_object_obstacle = Eigen::Isometry3d::Identity();
};

/// How the run went (the plan's options and outcome).
struct RunInfo {
  std::uint64_t seed = 1;
  int threads = 1;
  double time_limit = 0.0;
  long max_candidates = 0;
  int num_grasps = 0;
  std::string metric = "epsilon_l1";
  int robust_pool = 0;  ///< PlanOptions::robust_pool (0 in files written before it)
  int batch_size = 0;
  double min_pose_distance = 0.0, rotation_weight = 0.0;
  int cone_edges = 8;
  double contact_tolerance = 0.0;
  double elite_distance = 0.0;
  std::optional<PlaneInfo> support_plane;    ///< none: no plane
  std::optional<planner::ApproachCone> approach_cone;
  std::vector<SceneInfo> scene;              ///< obstacle meshes
  std::optional<StablePoseInfo> stable_pose;
  double time_s = 0.0, setup_time_s = 0.0, search_time_s = 0.0;
  double robust_time_s = 0.0;  ///< the robust trials after the search (not bounded by time_limit)
  long candidates_evaluated = 0, force_closure_candidates = 0;
  double force_closure_rate = 0.0, candidates_per_second = 0.0;
  std::optional<double> first_force_closure_s;
  planner::StopReason stop_reason = planner::StopReason::MaxCandidates;
  long approach_rejected = 0, retreat_rejected = 0;
  long exact_rejected = 0;  ///< force closure on the mesh links' proxies, not on the meshes
  planner::StatusCounts status_counts;
  std::vector<std::string> notes;
};

/// One ranked grasp.
struct GraspRecord {
  int rank = 0;
  double score = 0.0;
  quality::QualityResult quality;       ///< computed metrics (QualityResult::computed) and notes
  quality::WrenchOptions wrench;        ///< cone_edges, torque reference and scale of `quality`
  Eigen::Isometry3d X_object_tcp = Eigen::Isometry3d::Identity();
  /// Pose of the hand's root link in the object frame, X_object_tcp * HandInfo::X_tcp_root
  /// (absent in older files).
  std::optional<Eigen::Isometry3d> X_object_root;
  /// Actuated joint name -> value, in HandInfo::joint_names order.
  std::vector<std::pair<std::string, double>> pregrasp_joints, grasp_joints;
  /// Every moving joint of the hand (mimic joints included) -> value [rad, m], in the hand's
  /// joint order; empty in older files.
  std::vector<std::pair<std::string, double>> pregrasp_joint_state, grasp_joint_state;
  Eigen::Vector3d approach_direction = Eigen::Vector3d::UnitZ();  ///< unit, object frame
  double approach_distance = 0.0;       ///< pre-grasp back-off along -approach_direction [m]
  /// Unit, object frame: the closed hand leaves with the object along it (approach_distance).
  Eigen::Vector3d retreat_direction = -Eigen::Vector3d::UnitZ();
  std::optional<double> width;          ///< pad opening of one-joint jaws [m]
  std::vector<planner::GraspContact> contacts;  ///< points on the mesh, outward normals
  std::optional<double> payload_kg, gravity_margin;  ///< at hand.grip_force, object.mass
  std::optional<planner::RobustQuality> robust;      ///< the perturbed trials
};

struct GraspsFile {
  std::string schema = kGraspsSchema;
  ObjectInfo object;
  HandInfo hand;
  RunInfo run;
  std::vector<GraspRecord> grasps;  ///< best first
};

/// What the document says about the inputs that the planner does not know (file names).
struct PlanInputs {
  std::string object_file;
  std::string units = "m";
  double scale = 1.0;
  std::string support_plane_from;            ///< how the plan's support plane was chosen
  std::vector<SceneInfo> scene;              ///< obstacle meshes
  std::optional<StablePoseInfo> stable_pose;
};

/// The document of a plan.
GraspsFile fromPlan(const planner::Hand& hand, const planner::PlanOptions& options,
                    const planner::PlanResult& result, const PlanInputs& inputs);

/// The JSON text (pretty-printed, trailing newline). Doubles round-trip exactly, so each grasp's
/// `quality_input` fed to `graspsynth quality` reproduces its `quality` numbers.
std::string toJson(const GraspsFile& file);

/// Reads a grasps file's text. Throws InputError (context `source`) naming the field when it is
/// not a grasps file of this schema or a field is missing or malformed.
GraspsFile readGraspsFile(const std::string& text, const std::string& source);
/// Reads the file at `path` (InputError naming the path when it cannot be read).
GraspsFile loadGraspsFile(const std::string& path);

/// A short human-readable table: rank, score, epsilon, width, contacts, position.
std::string toTable(const GraspsFile& file);

}  // namespace graspsynth::io
