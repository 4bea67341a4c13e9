// The options of one plan as a user gives them: the flags of `graspsynth plan` and the keywords
// of the Python module's plan() are these fields (with '-' for '_' on the command line) with
// these defaults, turned into PlanOptions here, so that both plan alike for the same values.
#pragma once

#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/stable_poses.hpp"
#include "graspsynth/planner/planner.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <string>

namespace graspsynth::planner {

struct PlanSettings {
  int num_grasps = 10;
  /// s, <= 0: none. A safety cap: the candidate budget is the default stop, so the same inputs
  /// and seed give the same grasps (a run the time limit stops is reproducible only through
  /// max_candidates = candidates_evaluated).
  double time_limit = 30.0;
  long max_candidates = 5000;
  int threads = 1;
  std::uint64_t seed = 1;
  int cone_edges = 8;
  double min_distance = 0.025;  ///< m (PlanOptions::min_pose_distance)
  /// The ranking metric: the best predictor of holding in MuJoCo (README "Ranking that means
  /// something").
  std::string metric = "gravity_resistance";
  std::string output_metrics;   ///< comma list; empty: PlanOptions::output_metrics' default
  /// Empty: the table below the object along `up`; "none": no plane; else parseSupportPlane.
  std::string support_plane;
  std::string up;               ///< empty: z (parseUp)
  /// Plan for the object resting in this pose of geometry::stablePoses (its resting face is the
  /// table; the approach cone and scene are then in its table frame). Excludes `up`.
  std::optional<int> stable_pose;
  std::string approach_cone;    ///< empty: any approach (parseApproachCone)
  std::optional<double> mass, density;  ///< kg, kg/m^3 (PlanOptions)
  std::optional<double> grip_force;     ///< N per finger (rigid body), shared by its contacts; none: the hand's
  int robust_samples = 25;
  int robust_pool = 0;  ///< PlanOptions::robust_pool
};

/// Sets the ranking metric from one metric name: the search computes force closure and that
/// metric. Throws InputError (field metric) for an unknown name or a list.
void setScoreMetric(PlanOptions& options, const std::string& metric);

/// The options of `settings`, validated: everything but what depends on the mesh (the table
/// below it, a stable pose's face; planSupport adds those) and the obstacles. Throws InputError
/// naming the field: metric, output_metrics, grip_force, stable_pose, or validate()'s
/// (num_grasps, min_pose_distance, table_up, approach_cone, ...).
PlanOptions planOptions(const PlanSettings& settings);

/// What planSupport chose.
struct PlanSupport {
  /// How the support plane was chosen: "table below the object (up z)", "given: z=0",
  /// "resting face of stable pose 2".
  std::string from;
  /// The table frame in the object frame: scene files and the approach cone are given in it
  /// (identity unless a stable pose).
  Eigen::Isometry3d X_object_table = Eigen::Isometry3d::Identity();
  std::optional<geometry::StablePose> stable_pose;  ///< settings.stable_pose's pose
};

/// Completes planOptions(settings) for `mesh`: the stable pose's resting face as support plane
/// (unless one is given or "none"), and the approach cone turned from the table frame into the
/// object frame. Throws InputError (field stable_pose, naming `mesh_name`) for a pose index the
/// mesh does not have.
PlanSupport planSupport(const PlanSettings& settings, const geometry::TriangleMesh& mesh,
                        const std::string& mesh_name, PlanOptions& options);

}  // namespace graspsynth::planner
