// The grasp search: an OMPL compound space SE(3) x R^n (hand pose x actuated joints), an FCL
// state validity checker (hand vs object and the support plane), a surface-guided state sampler
// (approach along the inward normal of a sampled surface point with sampled roll and standoff;
// antipodal pairs for parallel jaws), refinement by sampling near the best candidates, and an
// approach check (pre-grasp -> grasp) with OMPL's DiscreteMotionValidator.
//
// Determinism: candidates are generated in fixed-size batches; batch b uses an RNG seeded from
// (seed, b) and rounds of `round_batches` batches end in a barrier after which the elite set
// used for refinement is updated from the merged results. Results are merged in batch order, so
// for a given seed the output depends only on the number of candidates evaluated, not on the
// thread count or timing. When the time limit stops the run, only the completed prefix of
// batches counts: the output equals that of a run with --max-candidates = candidates_evaluated.
#pragma once

#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/hand.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace graspsynth::planner {

struct PlanOptions {
  int num_grasps = 10;
  double time_limit = 2.0;          ///< s; <= 0 means no limit (then max_candidates stops)
  long max_candidates = 20000;
  int threads = 1;
  std::uint64_t seed = 1;
  int batch_size = 32;              ///< candidates per batch (the unit of determinism)
  int round_batches = 16;           ///< batches between elite updates (512 candidates)
  double refine_fraction = 0.5;     ///< share of a batch sampled near elites once some exist
  int elite_count = 8;
  double refine_distance = 0.01;    ///< m: size of the neighbourhood sampled around an elite
  /// Output grasps are at least this far apart [m] in poseDistance (with the hand's symmetry).
  /// It only chooses among the grasps found: the search (elites included) does not depend on it.
  /// 0.025: grasps 1 cm and 15 degrees apart (0.01 + 0.05 x 0.26) are one.
  double min_pose_distance = 0.025;
  double elite_distance = 0.01;     ///< m: fixed spacing of the elites refinement samples around
  double rotation_weight = 0.05;    ///< m per rad in the pose distance
  /// The table: unless evaluator.support_plane is given, the hand stays above the plane with
  /// normal table_up (object frame) through the mesh's lowest point along -table_up; nullopt
  /// and no support_plane: no plane. PlanResult::support_plane is the plane used.
  std::optional<Eigen::Vector3d> table_up = Eigen::Vector3d::UnitZ();
  /// Approach directions sampled inside this cone (object frame); none: any.
  std::optional<ApproachCone> approach_cone;
  /// Scene meshes (object frame, m): the hand at the grasp, along the approach and along the
  /// retreat, and the object carried along the retreat, stay clear of them (FCL).
  std::vector<geometry::TriangleMesh> obstacles;
  int surface_samples = 4000;       ///< size of the seeded surface point pool
  /// States drawn per candidate: the first with a collision-free open hand is closed and
  /// scored (the candidate counts as an open-hand collision when all collide).
  int sample_attempts = 4;
  /// Candidate sampler. Default: approach along the inward normal of a pool point, antipodal
  /// pairs when the hand config says `antipodal` (what `plan` does). Normal: normal approach
  /// only. Uniform: a pool point approached from a direction uniform over the inward
  /// hemisphere (the baseline). Antipodal: antipodal pairs whatever the config (max_width > 0).
  enum class Sampler { Default, Normal, Uniform, Antipodal };
  Sampler sampler = Sampler::Default;
  bool check_approach = true;       ///< OMPL motion validator from pre-grasp to grasp
  /// Metrics reported for output grasps. volume_linf is left out by default: its Qhull
  /// enumeration of the Minkowski sum costs ~0.12 s per two-pad grasp (the whole search budget
  /// for 10 grasps); `--output-metrics all` brings it back.
  unsigned output_metrics = quality::kAllMetrics & ~static_cast<unsigned>(quality::kVolumeLinf);
  EvaluatorOptions evaluator;       ///< score_metric is the ranking metric
  /// Object mass [kg], or density [kg/m^3] x the mesh volume; neither: kDefaultDensity.
  std::optional<double> mass, density;
  /// Perturbed trials per output grasp (RobustQuality; 0: none) and their noise.
  int robust_samples = 25;
  RobustNoise robust_noise;
  /// Ranking by holding under noise: with robust trials, they run on the best robust_pool x
  /// num_grasps distinct grasps by the metric, and the output is the num_grasps of them with the
  /// highest robust p_gravity_margin (ties: the metric). 0 (default): the metric alone ranks
  /// (the trials run on the output grasps only). Measured, it did not raise the top-10 hold rate
  /// (README "Ranking that means something").
  int robust_pool = 0;
  /// Rejected candidates (status other than ForceClosure) kept as labelled negatives in
  /// PlanResult::negatives: a seeded uniform sample without replacement of this size (bottom-k
  /// of a hash of (seed, candidate index)), so it depends on the seed and the candidates
  /// evaluated, not on the thread count. 0: none kept (no cost).
  int negative_samples = 0;
  /// Called on the calling thread after each batch with the fraction of the budget used.
  std::function<void(double)> progress;
};

/// Density used when neither mass nor density is given [kg/m^3] (README "Physical inputs").
inline constexpr double kDefaultDensity = 400.0;
/// Standard gravity [m/s^2] (payload_kg = gravity_resistance / kGravity).
inline constexpr double kGravity = 9.81;

/// Why the search stopped.
enum class StopReason { MaxCandidates, TimeLimit };
/// "max_candidates" or "time_limit".
const char* toString(StopReason reason);

struct PlanResult {
  std::vector<GraspCandidate> grasps;  ///< ranked best first, distinct, force-closure
  long candidates_evaluated = 0;
  long force_closure_count = 0;
  double time_s = 0.0;                  ///< whole call
  double setup_time_s = 0.0;            ///< mass properties, the object's tree, surface pool, OMPL space
  double search_time_s = 0.0;           ///< candidate generation and evaluation only (wall)
  double first_force_closure_s = -1.0;  ///< wall time to the first force-closure candidate
  StopReason stop_reason = StopReason::MaxCandidates;
  StatusCounts status_counts;           ///< candidates per CandidateStatus
  long approach_rejected = 0;           ///< force-closure grasps whose approach collides
  long retreat_rejected = 0;            ///< ... whose retreat (with the object) hits an obstacle
  /// ... that were force closure on the search's proxies of mesh links but not when closed again
  /// on the meshes themselves (HandLink::search_shapes vs shapes)
  long exact_rejected = 0;
  std::optional<SupportPlane> support_plane;  ///< the plane used (given or the table), if any
  std::vector<std::string> notes;       ///< what the caller should know (cone coverage, ...)
  Eigen::Vector3d center_of_mass = Eigen::Vector3d::Zero();
  double max_radius = 0.0;
  std::string mass_properties_from;
  double mass = 0.0;                    ///< kg
  std::string mass_from;                ///< "mass", "density" or "default_density"
  double density = 0.0;                 ///< kg/m^3 (mass / volume)
  double grip_force = 0.0;              ///< the hand's, N
  double robust_time_s = 0.0;           ///< wall time of the robust trials
  quality::WrenchOptions wrench_options;
  /// Search time per phase, summed over candidates and threads [s] (exceeds search_time_s with
  /// threads > 1): sampling states, open-hand collision check, closing (closing the fingers,
  /// contacts, closed-hand check), quality (scoring the contacts).
  struct PhaseTimes {
    double sampling_s = 0.0, collision_s = 0.0, closing_s = 0.0, quality_s = 0.0;
  };
  PhaseTimes phase_times;
  /// The sampled rejected candidates (PlanOptions::negative_samples), in candidate order. An
  /// open-hand collision carries the pose of its last drawn state and the open joints (no
  /// contacts, no quality); the others are as the evaluator returned them.
  std::vector<GraspCandidate> negatives;
};

/// Pose distance used for distinctness: |p1 - p2| + rotation_weight * angle(R1^T R2 R_k),
/// minimised over the hand's symmetry rotations R_k (TCP frame; none: R_0 = I only).
double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double rotation_weight,
                    const HandSymmetry& symmetry = {});
/// poseDistance with the symmetry's rotations() given (HandSymmetry::rotations(), the identity
/// first): the same value, without recomputing them, for loops over many poses.
double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double rotation_weight,
                    const std::vector<Eigen::Matrix3d>& symmetry_rotations);
/// poseDistance(a, b, rotation_weight, symmetry_rotations) < distance, exactly, its terms
/// computed only as far as the answer needs (the translation first, then one angle at a time).
bool poseCloserThan(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double rotation_weight,
                    const std::vector<Eigen::Matrix3d>& symmetry_rotations, double distance);

/// Largest max_candidates accepted (so that budget arithmetic cannot overflow).
inline constexpr long kMaxCandidatesLimit = 1000000000000L;

/// Validates options (throws InputError naming the field: "num_grasps", "cone_edges", ...).
void validate(const PlanOptions& options);

/// Plans grasps of `mesh` (object frame, metres) with `hand`. Throws InputError (field mesh) for
/// a mesh without triangles, with non-finite vertices or reaching beyond
/// geometry::kMaxCoordinate from the origin (the search space would have no finite resolution).
PlanResult planGrasps(const Hand& hand, const geometry::TriangleMesh& mesh, const PlanOptions& options);

}  // namespace graspsynth::planner
