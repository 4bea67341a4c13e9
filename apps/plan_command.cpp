// graspsynth plan MESH --hand NAME|CONFIG: ranked force-closure grasps of a mesh as
// "graspsynth.grasps/1" JSON (or a table). Exit 0 with grasps, 2 on bad input, 3 when no
// force-closure grasp was found (empty list written, reason on stderr).
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/core/convex_hull.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/plan_settings.hpp"
#include "graspsynth/planner/planner.hpp"
#include "graspsynth/quality/quality.hpp"
#include "graspsynth/viewer/page.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>

namespace graspsynth::apps {
namespace {

// The flags of plan: the plan's settings (planner::PlanSettings: the defaults of the flags) and
// what only the command has.
struct PlanCli {
  std::string mesh;
  std::string hand = "parallel-jaw";
  std::string units = "m";
  double scale = 1.0;
  std::string out;
  std::string format = "json";
  std::vector<std::string> scene;
  std::string scene_units = "m";
  std::string view;  // --view FILE.html: the grasps page, written after the JSON
  bool no_progress = false;
  planner::PlanSettings plan;
};

// What a failed status means, for the exit-3 message.
const char* reason(planner::CandidateStatus s) {
  using S = planner::CandidateStatus;
  switch (s) {
    case S::OpenHandCollides: return "the open hand collides with the object";
    case S::OpenHandHitsPlane: return "the open hand reaches below the support plane";
    case S::OpenHandHitsObstacle: return "the open hand hits an obstacle";
    case S::TooFewContacts: return "fewer than two contacts after closing";
    case S::NotForceClosure: return "the contacts are not force-closure";
    case S::GraspCollides: return "the closed hand collides with the object";
    case S::PlaneCollides: return "the closed hand reaches below the support plane";
    case S::GraspHitsObstacle: return "the closed hand hits an obstacle";
    case S::ScoringFailed: return "scoring failed numerically";
    case S::ForceClosure: break;
  }
  return "force-closure";
}

std::string centimetres(double metres) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g cm", metres * 100);
  return text;
}

// Smallest width of the mesh across the facet planes of its convex hull [m]: the narrowest way a
// jaw could close on it is at least about this (it is exact unless edge-to-edge is narrower).
double hullWidth(const geometry::TriangleMesh& mesh) {
  const Eigen::Matrix3Xd local = mesh.vertices.colwise() - mesh.vertices.rowwise().mean();
  ConvexHullOptions o;
  o.volume = false;
  const ConvexHull hull = convexHull(local, o);
  double width = std::numeric_limits<double>::infinity();
  for (Eigen::Index f = 0; f < hull.normals.cols(); ++f) {
    const Eigen::VectorXd proj = local.transpose() * Eigen::Vector3d(hull.normals.col(f));
    width = std::min(width, proj.maxCoeff() - proj.minCoeff());
  }
  return width;
}

// The exit-3 message: the dominant reasons with their counts, and a likely cause only where the
// numbers support it.
std::string explainNoGrasp(const planner::PlanResult& r, const planner::Hand& hand,
                           const geometry::TriangleMesh& mesh, const std::string& size_warning,
                           double time_limit) {
  if (r.candidates_evaluated == 0) {  // setup alone spent the time limit
    char text[256];
    std::snprintf(text, sizeof text,
                  "setup took %.2f s of the %.3g s time limit (mass properties, the object's tree, surface pool) and no "
                  "candidate was evaluated: raise --time-limit",
                  r.setup_time_s, time_limit);
    return text;
  }
  using S = planner::CandidateStatus;
  const planner::StatusCounts& c = r.status_counts;
  const long n = std::max(1L, r.candidates_evaluated);
  auto pct = [&](long k) { return std::to_string((100 * k + n / 2) / n) + " %"; };
  std::string why;
  std::vector<std::string> causes;
  if (r.force_closure_count == 0) {
    std::vector<S> order;
    for (S s : planner::allCandidateStatuses())
      if (s != S::ForceClosure && c[s] > 0) order.push_back(s);
    std::stable_sort(order.begin(), order.end(), [&](S a, S b) { return c[a] > c[b]; });
    why = "no force-closure grasp among " + std::to_string(r.candidates_evaluated) + " candidates: ";
    for (std::size_t i = 0; i < order.size() && i < 4; ++i) {
      if (i > 0 && c[order[i]] * 20 < n) break;  // below 5 %: not a dominant reason
      why += std::string(i ? "; " : "") + reason(order[i]) + " in " + std::to_string(c[order[i]]) + " (" + pct(c[order[i]]) + ")";
    }
    const long object = c[S::OpenHandCollides];
    const long obstacle = c[S::OpenHandHitsObstacle] + c[S::GraspHitsObstacle];
    const double max_width = hand.config().max_width;
    if (!size_warning.empty())  // nothing fits an object of an implausible size
      causes.push_back("the object's size is implausible for its --units (see the warning above)");
    if (object * 10 >= n * 9 && max_width > 0 && size_warning.empty()) {
      const double width = hullWidth(mesh);
      if (width > max_width)
        causes.push_back("the object is " + centimetres(width) + " wide or more across every face of its hull, wider than the hand opens (" +
                         centimetres(max_width) + ")");
      else
        causes.push_back("the open hand collides although the object fits its " + centimetres(max_width) +
                         " opening: check the hand's approach_axis, closing_axis, TCP (tcp_link, tcp_offset) and standoff, and that its meshes load in the orientation of the URDF");
    }
    if (r.support_plane) {  // a plane through the object is wrong however few it cost
      const double lowest = (mesh.vertices.transpose() * r.support_plane->normal).minCoeff();
      if (r.support_plane->offset > lowest + 1e-3)
        causes.push_back("the support plane lies " + centimetres(r.support_plane->offset - lowest) +
                         " above the object's lowest point along its normal: it cuts the object (check --support-plane or --up)");
    }
    if (obstacle * 2 >= n) causes.push_back("the --scene obstacles block the hand at most poses");
    if (c[S::TooFewContacts] * 10 >= n * 9 && size_warning.empty())
      causes.push_back("the fingers close without touching the object: check that the TCP lies between the fingers (tcp_link, tcp_offset) and the standoff");
  } else {
    why = std::to_string(r.force_closure_count) + " force-closure candidates, but the approach from the pre-grasp collides for " +
          std::to_string(r.approach_rejected) + " of those tried and the retreat for " + std::to_string(r.retreat_rejected);
    if (r.retreat_rejected > r.approach_rejected && !r.notes.empty())
      causes.push_back("the object cannot leave the scene along the retreat (see the notes above)");
  }
  for (const std::string& cause : causes) why += "; likely cause: " + cause;
  return why;
}

int runPlan(const PlanCli& cli) {
  if (cli.format != "json" && cli.format != "table")
    throw InputError("--format", "expected json or table, got '" + cli.format + "'");
  planner::PlanOptions options = planner::planOptions(cli.plan);
  geometry::LoadOptions scene_load;
  try {
    scene_load.units = geometry::unitsFromString(cli.scene_units);
  } catch (const InputError& e) {
    throw e.renamed("--scene-units");
  }

  const geometry::LoadOptions load = geometry::loadOptions(cli.units, cli.scale);
  io::PlanInputs info;
  info.object_file = cli.mesh;
  info.units = geometry::toString(load.units);
  info.scale = cli.scale;
  const planner::Hand hand = planner::loadHand(cli.hand);
  const geometry::TriangleMesh mesh = geometry::loadMesh(cli.mesh, load);
  const std::string size_warning = sizeWarning(mesh, load);
  if (!size_warning.empty()) printWarning(size_warning);
  for (const std::string& w : topologyWarnings(mesh)) printWarning(w + " (" + cli.mesh + ")");

  // The support plane: given, none, the resting face of a stable pose, or the table below.
  const planner::PlanSupport support = planner::planSupport(cli.plan, mesh, cli.mesh, options);
  info.support_plane_from = support.from;
  if (support.stable_pose)
    info.stable_pose = io::StablePoseInfo{*cli.plan.stable_pose, support.stable_pose->probability,
                                          support.stable_pose->X_table_object};
  const Eigen::Isometry3d& X_object_table = support.X_object_table;  // scene and cone frame
  viewer::PageOptions page;  // for --view: the scene as the grasps file records it
  for (const std::string& file : cli.scene) {
    geometry::TriangleMesh obstacle;
    try {
      obstacle = geometry::loadMesh(file, scene_load);
    } catch (const InputError& e) {
      throw e.within("--scene");
    } catch (const std::invalid_argument& e) {  // the mesh loader's "FILE: problem"
      throw InputError("--scene", e.what());
    }
    options.obstacles.push_back(geometry::transformed(obstacle, X_object_table));
    page.obstacles.push_back(viewer::Obstacle{file, obstacle, X_object_table});
    info.scene.push_back(io::SceneInfo{file, cli.scene_units, X_object_table});
  }

  const bool tty = !cli.no_progress && ::isatty(STDERR_FILENO);
  if (tty)
    options.progress = [](double f) {
      const int width = 30, filled = static_cast<int>(f * width + 0.5);
      std::fprintf(stderr, "\rplanning [%.*s%*s] %3d%%", filled,
                   "##############################", width - filled, "",
                   static_cast<int>(f * 100 + 0.5));
      std::fflush(stderr);
    };
  const planner::PlanResult result =
      namingMeshFile(cli.mesh, [&] { return planner::planGrasps(hand, mesh, options); });
  if (tty) std::fprintf(stderr, "\r%60s\r", "");

  const io::GraspsFile file = io::fromPlan(hand, options, result, info);
  const std::string text = cli.format == "json" ? io::toJson(file) : io::toTable(file);
  writeOutput(cli.out, text);
  for (const std::string& note : result.notes) std::cerr << "graspsynth: note: " << note << "\n";
  if (!cli.view.empty()) writeFileAtomic(cli.view, viewer::graspsPage(file, hand, mesh, page));
  if (result.stop_reason == planner::StopReason::TimeLimit && result.candidates_evaluated > 0)
    std::cerr << "graspsynth: note: --time-limit stopped the search after " << result.candidates_evaluated
              << " candidates; rerun with --max-candidates " << result.candidates_evaluated
              << " --time-limit 0 to reproduce this output exactly\n";
  // The robust trials run after the search and are not cut by the time limit (cutting them
  // would make the output depend on timing): say so when they cost more than a third of it.
  if (options.time_limit > 0 && result.robust_time_s > options.time_limit / 3)
    std::cerr << "graspsynth: note: the robust trials took " << std::fixed << std::setprecision(1)
              << result.robust_time_s << " s after the search (" << options.robust_samples
              << " per grasp on up to " << std::max(1, options.robust_pool) * options.num_grasps
              << " grasps; --robust-samples 0 skips them, --robust-pool 0 runs them on the output grasps only)\n";
  if (result.grasps.empty()) {
    std::cerr << "graspsynth: no grasp found: " << explainNoGrasp(result, hand, mesh, size_warning, options.time_limit) << "\n";
    return 3;
  }
  return 0;
}

// Fields of PlanOptions and friends that have a flag of their own.
const FlagNames kPlanFlags = {
    {"num_grasps", "--num-grasps"},         {"time_limit", "--time-limit"},
    {"max_candidates", "--max-candidates"}, {"threads", "--threads"},
    {"min_pose_distance", "--min-distance"}, {"cone_edges", "--cone-edges"},
    {"support_plane", "--support-plane"},   {"score_metric", "--metric"},
    {"hand", "--hand"},                     {"units", "--units"},
    {"scale", "--scale"},                   {"table_up", "--up"},
    {"approach_cone", "--approach-cone"},   {"obstacles", "--scene"},
    {"mass", "--mass"},                     {"density", "--density"},
    {"robust_samples", "--robust-samples"}, {"robust_pool", "--robust-pool"}, {"grip_force", "--grip-force"},
    {"metric", "--metric"},                 {"output_metrics", "--output-metrics"},
    {"stable_pose", "--stable-pose"}};

}  // namespace

void addPlanCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<PlanCli>();
  CLI::App* sub = app.add_subcommand("plan", "ranked force-closure grasps of a mesh for a hand");
  sub->add_option("MESH", cli->mesh, "object mesh file (OBJ, STL, PLY, OFF, glTF, COLLADA)")->required();
  sub->add_option("--hand", cli->hand,
                  "built-in hand (parallel-jaw, three-finger) or a hand config JSON file "
                  "(default parallel-jaw)");
  sub->add_option("--units", cli->units, "length unit of the mesh file: m (default), cm or mm");
  sub->add_option("--scale", cli->scale, "extra uniform scale applied after --units (default 1)");
  sub->add_option("--out", cli->out, "output file, written atomically (default stdout)");
  sub->add_option("--format", cli->format, "json (default) or table");
  sub->add_option("--metric", cli->plan.metric, "ranking metric (default gravity_resistance; epsilon_l1, ... as in quality)");
  sub->add_option("--output-metrics", cli->plan.output_metrics,
                  "metrics reported per grasp (default all but volume_linf; 'all' for every one)");
  sub->add_option("--num-grasps", cli->plan.num_grasps, "grasps to output (default 10)");
  sub->add_option("--time-limit", cli->plan.time_limit, "safety cap on the search time in seconds, <= 0: none (default 30)");
  sub->add_option("--max-candidates", cli->plan.max_candidates, "candidate budget, the reproducible stop (default 5000)");
  sub->add_option("--threads", cli->plan.threads, "worker threads (default 1)");
  sub->add_option("--seed", cli->plan.seed, "random seed (default 1)");
  sub->add_option("--cone-edges", cli->plan.cone_edges, "friction cone edges (default 8)");
  sub->add_option("--min-distance", cli->plan.min_distance,
                  "output grasps differ by at least |dp| + 0.05 m/rad x angle, minimised over the "
                  "hand's symmetries (default 0.025: 1 cm and 15 degrees apart are one grasp); chooses among the grasps found, the search is the same");
  sub->add_option("--support-plane", cli->plan.support_plane,
                  "keep the hand on the free side of a plane: z=0, -z=0.2 or nx,ny,nz,d; 'none': no "
                  "plane (default: the table below the object's lowest point along --up)");
  auto* up = sub->add_option("--up", cli->plan.up,
                  "the table's up direction in the mesh file: x, y, z (default), -x, -y, -z or nx,ny,nz");
  sub->add_option("--stable-pose", cli->plan.stable_pose,
                  "plan for the object resting in this pose of 'graspsynth stable-poses' (0 = most likely); "
                  "--approach-cone and --scene are then in its table frame")
      ->excludes(up);
  sub->add_option("--approach-cone", cli->plan.approach_cone,
                  "approach directions within DEG degrees of DX,DY,DZ, e.g. 0,0,-1:30 (top-down)");
  sub->add_option("--scene", cli->scene, "obstacle mesh in the object frame (repeatable)")->allow_extra_args(false);
  sub->add_option("--scene-units", cli->scene_units, "length unit of the --scene files: m (default), cm or mm");
  sub->add_option("--mass", cli->plan.mass, "object mass in kg (default: density x mesh volume)");
  sub->add_option("--density", cli->plan.density, "object density in kg/m^3 when no --mass (default 400)");
  sub->add_option("--grip-force", cli->plan.grip_force, "normal force per finger in N, shared by its contacts (default: the hand's grip_force)");
  sub->add_option("--robust-samples", cli->plan.robust_samples,
                  "perturbed trials per output grasp for its robust quality, 0: none (default 25)");
  sub->add_option("--robust-pool", cli->plan.robust_pool,
                  "rank by holding under noise: the robust trials run on the best K x --num-grasps grasps by "
                  "--metric, the output is those most likely to hold gravity (ties: --metric); 0: rank by --metric "
                  "alone (default 0)");
  sub->add_option("--view", cli->view, "also write the grasps page (as graspsynth view) to this HTML file");
  sub->add_flag("--no-progress", cli->no_progress, "no progress bar even on a terminal");
  sub->callback([cli, &runner] {
    runner = [cli] { return withFlagNames(kPlanFlags, [&] { return runPlan(*cli); }); };
  });
}

}  // namespace graspsynth::apps
