// planGrasps, its options and their validation (the search itself: grasp_search.cpp).
#include "graspsynth/planner/planner.hpp"

#include "grasp_search.hpp"

#include "graspsynth/core/error.hpp"

#include <cmath>
#include <limits>

namespace graspsynth::planner {

namespace {

// The angle of R^T_a R_b R_k for k = 0, 1, ...: R_0 is the identity (rotations()), so its angle
// is R's own.
double turnAngle(const Eigen::Matrix3d& R, const std::vector<Eigen::Matrix3d>& rotations, std::size_t k) {
  return std::abs(Eigen::AngleAxisd(k == 0 ? R : Eigen::Matrix3d(R * rotations[k])).angle());
}

}  // namespace

double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double w,
                    const HandSymmetry& symmetry) {
  return poseDistance(a, b, w, symmetry.rotations());
}

double poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double w,
                    const std::vector<Eigen::Matrix3d>& symmetry_rotations) {
  const Eigen::Matrix3d R = a.linear().transpose() * b.linear();
  double angle = turnAngle(R, symmetry_rotations, 0);
  for (std::size_t k = 1; k < symmetry_rotations.size(); ++k) angle = std::min(angle, turnAngle(R, symmetry_rotations, k));
  return (a.translation() - b.translation()).norm() + w * angle;
}

bool poseCloserThan(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double w,
                    const std::vector<Eigen::Matrix3d>& symmetry_rotations, double distance) {
  // poseDistance's terms in its order, stopping once the answer is known: the translation's
  // distance plus w times the least angle, each term >= 0 (rounding keeps the sums monotone).
  const double t = (a.translation() - b.translation()).norm();
  if (!(t < distance)) return false;
  const Eigen::Matrix3d R = a.linear().transpose() * b.linear();
  double angle = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < std::max<std::size_t>(symmetry_rotations.size(), 1); ++k) {
    angle = std::min(angle, turnAngle(R, symmetry_rotations, k));
    if (t + w * angle < distance) return true;
  }
  return false;
}

const char* toString(StopReason reason) {
  return reason == StopReason::MaxCandidates ? "max_candidates" : "time_limit";
}

void validate(const PlanOptions& o) {
  auto range = [](long v, long lo, long hi, const char* field) {
    if (v < lo || v > hi)
      throw InputError(field, std::to_string(v) + " is out of range, expected " + std::to_string(lo) +
                                  ".." + std::to_string(hi));
  };
  auto finite = [](double v, double lo, const char* field, const char* unit) {
    if (!(std::isfinite(v) && v >= lo))
      throw InputError(field, roundTrip(v) + " is invalid, expected a finite value >= " + roundTrip(lo) + unit);
  };
  range(o.num_grasps, 1, 100000, "num_grasps");
  if (!std::isfinite(o.time_limit) || std::abs(o.time_limit) > 1e9)
    throw InputError("time_limit", roundTrip(o.time_limit) + " is invalid, expected a finite number of seconds (<= 0: none)");
  range(o.max_candidates, 1, kMaxCandidatesLimit, "max_candidates");
  range(o.threads, 1, 256, "threads");
  range(o.batch_size, 1, 1000000, "batch_size");
  range(o.round_batches, 1, 1000000, "round_batches");
  if (!(o.refine_fraction >= 0 && o.refine_fraction <= 1))
    throw InputError("refine_fraction", roundTrip(o.refine_fraction) + " is invalid, expected a value in [0, 1]");
  range(o.elite_count, 1, 100000, "elite_count");
  finite(o.refine_distance, 0, "refine_distance", " m");
  finite(o.min_pose_distance, 0, "min_pose_distance", " m");
  finite(o.elite_distance, 0, "elite_distance", " m");
  if (o.table_up && !(o.table_up->allFinite() && o.table_up->stableNorm() > 0))
    throw InputError("table_up", "expected a finite non-zero direction");
  if (o.approach_cone) {
    const ApproachCone& c = *o.approach_cone;
    if (!c.direction.allFinite() || std::abs(c.direction.norm() - 1) > 1e-9)
      throw InputError("approach_cone", "expected a finite unit direction");
    if (!(c.half_angle > 0 && c.half_angle <= M_PI + 1e-12))
      throw InputError("approach_cone", roundTrip(c.half_angle) + " rad is outside (0, pi]");
  }
  for (std::size_t i = 0; i < o.obstacles.size(); ++i)
    if (o.obstacles[i].triangles.cols() == 0 || !o.obstacles[i].vertices.allFinite())
      throw InputError("obstacles", "mesh " + std::to_string(i) + " has no triangles or a non-finite vertex");
  if (!(std::isfinite(o.rotation_weight) && o.rotation_weight > 0))
    throw InputError("rotation_weight", roundTrip(o.rotation_weight) + " is invalid, expected a finite value > 0 m/rad");
  range(o.surface_samples, 1, 10000000, "surface_samples");
  range(o.sample_attempts, 1, 1000, "sample_attempts");
  range(o.negative_samples, 0, 1000000, "negative_samples");
  validate(o.evaluator);
  auto positive = [](const std::optional<double>& v, const char* field, const char* unit) {
    if (v && !(std::isfinite(*v) && *v > 0 && *v < 1e9))
      throw InputError(field, roundTrip(*v) + " is invalid, expected a finite value > 0" + std::string(unit));
  };
  positive(o.mass, "mass", " kg");
  positive(o.density, "density", " kg/m^3");
  if (o.mass && o.density) throw InputError("mass", "give the mass or the density, not both");
  range(o.robust_samples, 0, 100000, "robust_samples");
  range(o.robust_pool, 0, 100, "robust_pool");
  finite(o.robust_noise.translation, 0, "robust_noise.translation", " m");
  finite(o.robust_noise.rotation, 0, "robust_noise.rotation", " rad");
  finite(o.robust_noise.mu, 0, "robust_noise.mu", "");
  finite(o.robust_noise.center_of_mass, 0, "robust_noise.center_of_mass", " m");
  if (o.output_metrics & ~static_cast<unsigned>(quality::kAllMetrics))
    throw InputError("output_metrics", "unknown metric bits");
}

PlanResult planGrasps(const Hand& hand, const geometry::TriangleMesh& mesh, const PlanOptions& options) {
  validate(options);
  // The object's extent sets the OMPL space's bounds and its 2 mm motion resolution (a fraction
  // of the extent, which must stay representable).
  if (mesh.triangles.cols() == 0 || mesh.vertices.cols() == 0)
    throw InputError("mesh", "no triangles");
  if (!mesh.vertices.allFinite()) throw InputError("mesh", "a vertex coordinate is NaN or infinite");
  const double reach = mesh.vertices.cwiseAbs().maxCoeff();
  if (reach > geometry::kMaxCoordinate)
    throw InputError("mesh", "the object reaches " + roundTrip(reach) + " m from the origin, beyond " +
                                 roundTrip(geometry::kMaxCoordinate) + " m");
  GraspSearch search(hand, mesh, options);
  search.search();
  return search.finish();
}

}  // namespace graspsynth::planner
