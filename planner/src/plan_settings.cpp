#include "graspsynth/planner/plan_settings.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/quality/quality.hpp"

namespace graspsynth::planner {

void setScoreMetric(PlanOptions& options, const std::string& metric) {
  unsigned bits = 0;
  try {
    bits = quality::parseMetrics(metric);
  } catch (const InputError& e) {
    throw e.renamed("metric");
  }
  if ((bits & (bits - 1)) != 0)
    throw InputError("metric", "expected one metric name (e.g. epsilon_l1), got '" + metric + "'");
  options.evaluator.score_metric = static_cast<quality::Metric>(bits);
  options.evaluator.metrics = quality::kForceClosure | bits;
}

PlanOptions planOptions(const PlanSettings& s) {
  PlanOptions options;
  options.num_grasps = s.num_grasps;
  options.time_limit = s.time_limit;
  options.max_candidates = s.max_candidates;
  options.threads = s.threads;
  options.seed = s.seed;
  options.min_pose_distance = s.min_distance;
  options.evaluator.cone_edges = s.cone_edges;
  options.mass = s.mass;
  options.density = s.density;
  options.robust_samples = s.robust_samples;
  options.robust_pool = s.robust_pool;
  if (s.grip_force) {
    if (!(*s.grip_force > 0 && *s.grip_force <= 1e5))
      throw InputError("grip_force", roundTrip(*s.grip_force) + " is invalid, expected a force in (0, 1e5] N");
    options.evaluator.grip_force = *s.grip_force;
  }
  setScoreMetric(options, s.metric);
  if (!s.output_metrics.empty()) {
    try {
      options.output_metrics = quality::parseMetrics(s.output_metrics);
    } catch (const InputError& e) {
      throw e.renamed("output_metrics");
    }
  }
  if (!s.approach_cone.empty()) options.approach_cone = parseApproachCone(s.approach_cone);
  if (!s.support_plane.empty() && s.support_plane != "none")
    options.evaluator.support_plane = parseSupportPlane(s.support_plane);
  const Eigen::Vector3d up = parseUp(s.up.empty() ? "z" : s.up);
  if (s.stable_pose && *s.stable_pose < 0)
    throw InputError("stable_pose", std::to_string(*s.stable_pose) + " is invalid, expected a pose index >= 0");
  if (s.stable_pose && !s.up.empty())
    throw InputError("stable_pose", "excludes up: the resting face is the table");
  options.table_up = up;
  if (s.stable_pose || s.support_plane == "none") options.table_up.reset();
  validate(options);
  return options;
}

PlanSupport planSupport(const PlanSettings& s, const geometry::TriangleMesh& mesh, const std::string& mesh_name,
                        PlanOptions& options) {
  PlanSupport support;
  if (s.stable_pose) {
    const int index = *s.stable_pose;
    const auto poses = geometry::stablePoses(mesh, geometry::computeMassProperties(mesh).center_of_mass);
    if (index >= static_cast<int>(poses.size()))
      throw InputError("stable_pose", std::to_string(index) + " is out of range: " + mesh_name + " has " +
                                          std::to_string(poses.size()) + " stable poses (0.." +
                                          std::to_string(poses.size() - 1) + ", see graspsynth stable-poses)");
    const geometry::StablePose& pose = poses[static_cast<std::size_t>(index)];
    support.stable_pose = pose;
    support.X_object_table = pose.X_table_object.inverse();
    if (s.support_plane.empty()) options.evaluator.support_plane = SupportPlane{-pose.normal_object, -pose.offset};
    support.from = "resting face of stable pose " + std::to_string(index);
  } else {
    support.from = "table below the object (up " + (s.up.empty() ? std::string("z") : s.up) + ")";
  }
  if (!s.support_plane.empty() && s.support_plane != "none") support.from = "given: " + s.support_plane;
  if (options.approach_cone)
    options.approach_cone->direction = support.X_object_table.linear() * options.approach_cone->direction;
  return support;
}

}  // namespace graspsynth::planner
