// The grasp search (internal to the planner; planGrasps in planner.hpp is its entry): setup,
// rounds of seeded batches on worker threads, elites for refinement, and the final selection.
// planner.hpp states the determinism contract this keeps.
#pragma once

#include "grasp_sampler.hpp"

#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/geometry/sampling.hpp"
#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/planner.hpp"

#include <ompl/base/SpaceInformation.h>

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace graspsynth::planner {

class GraspSearch {
 public:
  /// Setup (timed as setup_time_s): mass properties, the object's tree, the evaluator, the
  /// seeded surface pool and the OMPL space with its validity checker and motion validator.
  /// `options` must be valid (planGrasps validates them).
  GraspSearch(const Hand& hand, const geometry::TriangleMesh& mesh, const PlanOptions& options);

  /// Rounds of options.round_batches batches until the candidate budget is spent or the time
  /// limit stops a round (then only its completed prefix of batches counts).
  void search();

  /// The best distinct force-closure grasps whose approach is free, re-scored with the output
  /// metrics, and the run's counts and timings.
  PlanResult finish();

 private:
  struct Found {
    GraspCandidate cand;
    long index = 0;     ///< candidate index: ties in the ranking go to the earlier one
    double time_s = 0;  ///< since the search started (the planGrasps call)
  };
  /// A sampled negative: its key (a hash of seed and candidate index) orders the bottom-k sample.
  struct Negative {
    std::uint64_t key = 0;
    long index = 0;
    GraspCandidate cand;
  };
  struct BatchResult {
    long evaluated = 0;
    std::vector<Found> fc;
    std::vector<Negative> negatives;  ///< this batch's bottom-k, sorted by key
    StatusCounts counts;
    PlanResult::PhaseTimes times;
  };

  double elapsed() const;
  /// Candidates of batch b (the RNG seeded by (seed, b); refinement around `elites`).
  BatchResult runBatch(long b, const std::vector<Eigen::Isometry3d>& elites, ompl::base::State* state,
                       ompl::base::State* elite_state) const;
  /// Batches [first, first + count) on the worker threads; the results of the completed
  /// prefix, in batch order. A worker's exception is rethrown here once all have joined.
  std::vector<BatchResult> runRound(long first, long count);
  /// Adds a round's batches to the result and the ranking (best first, ties by index).
  void merge(std::vector<BatchResult>& batches);
  /// The best distinct force-closure grasps so far.
  void updateElites();
  /// Runs the robust trials of every output grasp (options.robust_samples each) on the worker
  /// threads; trial k of grasp i draws from an Rng seeded by (seed, i, k), so the result does
  /// not depend on the thread count.
  void robustTrials();
  /// One trial: the object displaced by the noise, the hand re-placed, re-closed and re-scored.
  /// Returns {force closure, gravity_margin >= 1, ranking value (0 / worst when failed)}.
  struct Trial {
    bool force_closure = false, holds_gravity = false;
    double value = 0.0;
  };
  Trial robustTrial(const GraspCandidate& grasp, std::size_t rank, int trial) const;
  /// Offers a rejected candidate to a bottom-k sample sorted by key (kept when its key is
  /// among the negative_samples smallest).
  void offerNegative(std::vector<Negative>& sample, long index, const GraspCandidate& cand) const;
  /// At least `distance` from every pose in `chosen` (poseDistance with the hand's symmetry).
  bool farFromAll(const std::vector<Eigen::Isometry3d>& chosen, const Eigen::Isometry3d& X,
                  double distance) const;
  /// The closed hand holding the object, moved along g.retreat_direction by pregrasp_distance:
  /// clear of the obstacles (hand and object) at every ~2 mm step.
  bool retreatIsFree(const GraspCandidate& g) const;

  const Hand& hand_;
  const PlanOptions& options_;
  const std::vector<Eigen::Matrix3d> symmetry_rotations_;  ///< the hand's, for poseCloserThan
  const std::chrono::steady_clock::time_point t0_;
  PlanResult result_;
  geometry::MassProperties mass_;
  EvaluatorOptions evaluator_options_;  // before object_: the topology pass then runs before
                                        // the object's tree exists (peak memory)
  geometry::ObjectProximity object_;
  std::optional<geometry::ObjectProximity> obstacles_;  ///< all scene meshes, one BVH
  std::optional<geometry::Shape> scene_shape_;          ///< the same as a shape (object vs scene)
  std::optional<GraspEvaluator> evaluator_;
  /// On the links' described shapes, when the search closes proxies (Hand::hasProxies): the
  /// grasps finish() returns are re-evaluated with it.
  std::optional<GraspEvaluator> exact_evaluator_;
  geometry::SurfaceSamples pool_;
  std::optional<SamplerContext> ctx_;
  std::shared_ptr<ompl::base::CompoundStateSpace> space_;
  std::shared_ptr<ompl::base::SpaceInformation> si_;

  std::vector<Found> found_;
  std::vector<Negative> negatives_;  ///< bottom-k over the merged batches, sorted by key
  std::vector<size_t> ranked_;  ///< indices into found_, best first
  std::vector<Eigen::Isometry3d> elites_;
  long next_batch_ = 0;
  long total_batches_ = 0;
};

}  // namespace graspsynth::planner
