// The grasps file: fromPlan, the JSON writer, the reader and the table (see grasps_file.hpp).
#include "graspsynth/io/grasps_file.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/json.hpp"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace graspsynth::io {
namespace {

using json::Field;
using json::OrderedJson;

OrderedJson vec(const Eigen::Vector3d& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }

OrderedJson jointMap(const std::vector<std::pair<std::string, double>>& joints) {
  OrderedJson j = OrderedJson::object();
  for (const auto& [name, value] : joints) j[name] = value;
  return j;
}

std::vector<std::pair<std::string, double>> jointPairs(const planner::Hand& hand,
                                                       const Eigen::VectorXd& q) {
  std::vector<std::pair<std::string, double>> out;
  for (int i = 0; i < hand.dof(); ++i) out.emplace_back(hand.actuated()[i].name, q[i]);
  return out;
}

OrderedJson qualityJson(const GraspRecord& g, double mu) {
  OrderedJson q = OrderedJson::object();
  const quality::QualityResult& r = g.quality;
  for (const quality::MetricInfo& m : quality::metricTable()) {
    if (!(r.computed & m.metric)) continue;
    if (m.boolean) q[m.name] = r.force_closure;
    else q[m.name] = r.*m.value;
    if (m.metric == quality::kEpsilonSampled) q["epsilon_samples"] = r.epsilon_samples;
  }
  q["wrench_count"] = r.wrench_count;
  q["mu"] = mu;
  q["cone_edges"] = g.wrench.cone_edges;
  q["torque_reference"] = vec(g.wrench.torque_reference);
  q["torque_scale"] = g.wrench.torque_scale;
  if (!r.notes.empty()) q["notes"] = r.notes;
  return q;
}

OrderedJson contactJson(const planner::GraspContact& c, bool with_link) {
  OrderedJson j;
  if (with_link) j["link"] = c.link;
  j["point"] = vec(c.point);
  j["normal"] = vec(c.normal);
  j["mu"] = c.mu;
  j["model"] = quality::toString(c.model);
  j["torsional_friction"] = c.torsional_friction;
  if (c.body >= 0) j["force_group"] = c.body;  // the hand's rigid body: its contacts share the grip force
  return j;
}

// A pose as a row-major 4x4 array.
OrderedJson poseJson(const Eigen::Isometry3d& X) {
  const Eigen::Matrix4d m = X.matrix();
  OrderedJson a = OrderedJson::array();
  for (int row = 0; row < 4; ++row) a.push_back(OrderedJson::array({m(row, 0), m(row, 1), m(row, 2), m(row, 3)}));
  return a;
}

// The rotation of X as (x, y, z, w).
OrderedJson quatJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return OrderedJson::array({q.x(), q.y(), q.z(), q.w()});
}

template <typename T>
OrderedJson optional(const std::optional<T>& v) {
  return v ? OrderedJson(*v) : OrderedJson(nullptr);
}

OrderedJson robustJson(const planner::RobustQuality& r, const std::string& metric) {
  OrderedJson j;
  j["samples"] = r.samples;
  j["noise"] = {{"object_translation_sigma", r.noise.translation},
                {"object_rotation_sigma", r.noise.rotation},
                {"mu_sigma", r.noise.mu},
                {"center_of_mass_sigma", r.noise.center_of_mass}};
  j["p_force_closure"] = r.p_force_closure;
  j["p_gravity_margin"] = r.p_gravity_margin;
  j["metric"] = metric;
  j["mean"] = r.mean;
  j["p10"] = r.p10;
  return j;
}

planner::RobustQuality readRobust(const Field& f) {
  f.requireObject("an object");
  planner::RobustQuality r;
  r.samples = static_cast<int>(f.at("samples").integer(0, 1 << 30));
  const Field n = f.at("noise");
  r.noise.translation = n.at("object_translation_sigma").number(0, 1e9);
  r.noise.rotation = n.at("object_rotation_sigma").number(0, 1e9);
  r.noise.mu = n.at("mu_sigma").number(0, 1e9);
  r.noise.center_of_mass = n.at("center_of_mass_sigma").number(0, 1e9);
  r.p_force_closure = f.at("p_force_closure").number(0, 1);
  r.p_gravity_margin = f.at("p_gravity_margin").number(0, 1);
  r.mean = f.at("mean").number();
  r.p10 = f.at("p10").number();
  return r;
}

// ---- reading -----------------------------------------------------------------------------

Eigen::Isometry3d readPose(const Field& f) {
  const Eigen::MatrixXd M = f.matrix(4, 4);
  if (M.row(3).transpose() != Eigen::Vector4d(0, 0, 0, 1)) f.fail("the last row must be [0, 0, 0, 1]");
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0)
    f.fail("the upper-left 3x3 block must be a rotation");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = M.topRightCorner<3, 1>();
  return X;
}

std::vector<std::pair<std::string, double>> readJoints(const Field& f) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, value] : f.requireObject("an object {joint: value}").members())
    out.emplace_back(name, value.number());
  return out;
}

quality::ContactModel readModel(const Field& f) {
  try {
    return quality::contactModelFromString(f.string());
  } catch (const InputError& e) {
    f.fail(e.problem());
  }
}

std::optional<double> optionalNumber(const Field& parent, const std::string& key) {
  const auto f = parent.find(key);
  if (!f || f->value().is_null()) return std::nullopt;
  return f->number();
}

planner::GraspContact readContact(const Field& f) {
  f.requireObject("a contact object");
  planner::GraspContact c;
  c.link = f.at("link").string();
  c.point = f.at("point").vec3();
  c.normal = f.at("normal").vec3();
  if (!(c.normal.stableNorm() > 0)) f.at("normal").fail("zero vector, expected the outward normal");
  c.mu = f.at("mu").number(0, 1e9);
  c.model = readModel(f.at("model"));
  c.torsional_friction = f.at("torsional_friction").number(0, 1e9);
  if (const auto g = f.find("force_group")) c.body = static_cast<int>(g->integer(-1, 1 << 30));
  return c;
}

GraspRecord readGrasp(const Field& f, int expected_rank) {
  f.requireObject("a grasp object");
  GraspRecord g;
  g.rank = static_cast<int>(f.at("rank").integer(1, 1 << 30));
  if (g.rank != expected_rank) f.at("rank").fail("expected " + std::to_string(expected_rank) + " (grasps are listed best first)");
  g.score = f.at("score").number();
  g.payload_kg = optionalNumber(f, "payload_kg");
  g.gravity_margin = optionalNumber(f, "gravity_margin");
  if (const auto r = f.find("robust")) g.robust = readRobust(*r);
  const Field q = f.at("quality");
  q.requireObject();
  for (const quality::MetricInfo& m : quality::metricTable()) {
    const auto v = q.find(m.name);
    if (!v || v->value().is_null()) continue;
    quality::setMetricValue(g.quality, m.metric, m.boolean ? (v->boolean() ? 1.0 : 0.0) : v->number());
  }
  if (const auto v = q.find("epsilon_samples")) g.quality.epsilon_samples = static_cast<int>(v->integer(0, 1 << 30));
  g.quality.wrench_count = static_cast<int>(q.at("wrench_count").integer(0, 1 << 30));
  g.wrench.cone_edges = static_cast<int>(q.at("cone_edges").integer(quality::kMinConeEdges, quality::kMaxConeEdges));
  g.wrench.torque_reference = q.at("torque_reference").vec3();
  g.wrench.torque_scale = q.at("torque_scale").number();
  if (const auto notes = q.find("notes"))
    for (std::size_t i = 0; i < notes->size(); ++i) g.quality.notes.push_back((*notes)[i].string());
  g.X_object_tcp = readPose(f.at("X_object_tcp"));
  if (const auto root = f.find("X_object_root")) g.X_object_root = readPose(*root);
  g.pregrasp_joints = readJoints(f.at("pregrasp_joints"));
  g.grasp_joints = readJoints(f.at("grasp_joints"));
  if (const auto s = f.find("pregrasp_joint_state")) g.pregrasp_joint_state = readJoints(*s);
  if (const auto s = f.find("grasp_joint_state")) g.grasp_joint_state = readJoints(*s);
  const Field approach = f.at("approach");
  g.approach_direction = approach.at("direction").vec3();
  if (std::abs(g.approach_direction.stableNorm() - 1) > 1e-6) approach.at("direction").fail("expected a unit vector");
  g.approach_distance = approach.at("distance").number(0, 1e9);
  g.retreat_direction = -g.approach_direction;
  if (const auto retreat = f.find("retreat")) {
    g.retreat_direction = retreat->at("direction").vec3();
    if (std::abs(g.retreat_direction.stableNorm() - 1) > 1e-6) retreat->at("direction").fail("expected a unit vector");
  }
  g.width = optionalNumber(f, "width");
  const Field contacts = f.at("contacts");
  for (std::size_t i = 0; i < contacts.size(); ++i) g.contacts.push_back(readContact(contacts[i]));
  return g;
}

// The fields a grasp derives from others agree with them: X_object_root = X_object_tcp *
// hand.X_tcp_root, and each joint state holds the actuated joints at their joint-map values.
void checkHandState(const Field& f, const GraspRecord& g, const HandInfo& hand) {
  if (g.X_object_root && hand.X_tcp_root) {
    const Eigen::Matrix4d d = (g.X_object_tcp * *hand.X_tcp_root).matrix() - g.X_object_root->matrix();
    if (!(d.cwiseAbs().maxCoeff() <= 1e-6))
      f.at("X_object_root").fail("differs from X_object_tcp * hand.X_tcp_root by " + roundTrip(d.cwiseAbs().maxCoeff()));
  }
  const auto check = [&](const char* name, const std::vector<std::pair<std::string, double>>& state,
                         const std::vector<std::pair<std::string, double>>& actuated) {
    if (state.empty()) return;
    for (const auto& [joint, value] : actuated) {
      bool found = false;
      for (const auto& [n, v] : state)
        if (n == joint) {
          found = true;
          if (!(std::abs(v - value) <= 1e-12 * std::max(1.0, std::abs(value))))
            f.at(name).fail("'" + joint + "' is " + roundTrip(v) + ", its joint map says " + roundTrip(value));
        }
      if (!found) f.at(name).fail("misses the actuated joint '" + joint + "'");
    }
  };
  check("grasp_joint_state", g.grasp_joint_state, g.grasp_joints);
  check("pregrasp_joint_state", g.pregrasp_joint_state, g.pregrasp_joints);
}

planner::StatusCounts readCounts(const Field& f) {
  planner::StatusCounts counts;
  for (const auto& [name, value] : f.requireObject().members()) {
    bool known = false;
    for (planner::CandidateStatus s : planner::allCandidateStatuses())
      if (name == planner::toString(s)) {
        counts[s] = static_cast<long>(value.integer(0, planner::kMaxCandidatesLimit));
        known = true;
      }
    if (!known) value.fail("unknown candidate status");
  }
  return counts;
}

}  // namespace

GraspsFile fromPlan(const planner::Hand& hand, const planner::PlanOptions& options,
                    const planner::PlanResult& result, const PlanInputs& inputs) {
  const planner::HandConfig& cfg = hand.config();
  const planner::PlanResult& r = result;
  GraspsFile f;
  f.object.file = inputs.object_file;
  f.object.units = inputs.units;
  f.object.scale = inputs.scale;
  f.object.center_of_mass = result.center_of_mass;
  f.object.max_radius = result.max_radius;
  f.object.mass_properties_from = result.mass_properties_from;
  f.object.mass = result.mass;
  f.object.mass_from = result.mass_from;
  f.object.density = result.density;

  f.hand.name = hand.name();
  f.hand.source = hand.source();
  f.hand.tcp_link = hand.tcpLink();
  f.hand.root_link = hand.rootLink();
  f.hand.X_tcp_root = hand.rootPose();
  if (!cfg.urdf_path.empty()) f.hand.urdf = cfg.urdf_path;
  for (const auto& a : hand.actuated()) f.hand.joint_names.push_back(a.name);
  f.hand.contact_links = cfg.contact_links;
  f.hand.contact_model = cfg.contact_model;
  f.hand.mu = cfg.mu;
  f.hand.torsional_friction = cfg.torsional_friction;
  if (cfg.max_width > 0) f.hand.max_width = cfg.max_width;
  f.hand.grip_force = result.grip_force > 0 ? result.grip_force : cfg.grip_force;
  f.hand.approach_axis_tcp = cfg.approach_axis;
  f.hand.closing_axis_tcp = cfg.closing_axis;
  f.hand.symmetry = cfg.symmetry;

  RunInfo& run = f.run;
  run.seed = options.seed;
  run.threads = options.threads;
  run.time_limit = options.time_limit;
  run.max_candidates = options.max_candidates;
  run.num_grasps = options.num_grasps;
  run.metric = quality::metricName(options.evaluator.score_metric);
  run.robust_pool = options.robust_samples > 0 ? options.robust_pool : 0;
  run.batch_size = options.batch_size;
  run.min_pose_distance = options.min_pose_distance;
  run.rotation_weight = options.rotation_weight;
  run.cone_edges = options.evaluator.cone_edges;
  run.contact_tolerance = options.evaluator.contact_tolerance;
  run.elite_distance = options.elite_distance;
  if (r.support_plane) run.support_plane = PlaneInfo{r.support_plane->normal, r.support_plane->offset, inputs.support_plane_from};
  run.approach_cone = options.approach_cone;
  run.scene = inputs.scene;
  run.stable_pose = inputs.stable_pose;
  run.time_s = r.time_s;
  run.setup_time_s = r.setup_time_s;
  run.search_time_s = r.search_time_s;
  run.robust_time_s = r.robust_time_s;
  run.candidates_evaluated = r.candidates_evaluated;
  run.force_closure_candidates = r.force_closure_count;
  run.force_closure_rate = r.candidates_evaluated > 0 ? static_cast<double>(r.force_closure_count) /
                                                            static_cast<double>(r.candidates_evaluated)
                                                      : 0.0;
  run.candidates_per_second = r.search_time_s > 0 ? r.candidates_evaluated / r.search_time_s : 0.0;
  if (r.first_force_closure_s >= 0) run.first_force_closure_s = r.first_force_closure_s;
  run.stop_reason = r.stop_reason;
  run.approach_rejected = r.approach_rejected;
  run.retreat_rejected = r.retreat_rejected;
  run.exact_rejected = r.exact_rejected;
  run.status_counts = r.status_counts;
  run.notes = r.notes;

  for (std::size_t i = 0; i < r.grasps.size(); ++i) {
    const planner::GraspCandidate& c = r.grasps[i];
    GraspRecord g;
    g.rank = static_cast<int>(i + 1);
    g.score = c.score;
    g.quality = c.quality;
    g.wrench = r.wrench_options;
    g.X_object_tcp = c.X_object_tcp;
    g.X_object_root = c.X_object_tcp * *f.hand.X_tcp_root;
    g.pregrasp_joints = jointPairs(hand, c.pregrasp_joints);
    g.grasp_joints = jointPairs(hand, c.grasp_joints);
    g.pregrasp_joint_state = hand.jointState(c.pregrasp_joints);
    g.grasp_joint_state = hand.jointState(c.grasp_joints);
    g.approach_direction = c.X_object_tcp.linear() * cfg.approach_axis;
    g.approach_distance = cfg.pregrasp_distance;
    g.retreat_direction = c.retreat_direction.squaredNorm() > 0 ? c.retreat_direction : Eigen::Vector3d(-g.approach_direction);
    if (c.width >= 0) g.width = c.width;
    g.contacts = c.contacts;
    if (c.payload_kg >= 0) g.payload_kg = c.payload_kg;
    if (c.gravity_margin >= 0) g.gravity_margin = c.gravity_margin;
    g.robust = c.robust;
    f.grasps.push_back(std::move(g));
  }
  return f;
}

std::string toJson(const GraspsFile& f) {
  OrderedJson doc;
  doc["schema"] = f.schema;
  doc["units"] = {{"length", "m"}, {"angle", "rad"}, {"force", "N"}, {"time", "s"}};
  doc["conventions"] = {
      {"frames", "every pose, point and direction is in the object frame (the mesh file's frame "
                 "after object.units and object.scale)"},
      {"X_object_tcp", "pose of the hand's TCP frame in the object frame, row-major 4x4"},
      {"quaternion", "quat_xyzw = rotation of X_object_tcp, (x, y, z, w)"},
      {"X_object_root", "pose of the hand's root link (hand.root_link) in the object frame, row-major "
                        "4x4 = X_object_tcp * hand.X_tcp_root; root_position, root_quat_xyzw its parts"},
      {"joint_states", "grasp_joint_state and pregrasp_joint_state: every moving joint of the hand, "
                       "mimic joints included (multiplier * value + offset) [rad, m]; grasp_joints and "
                       "pregrasp_joints: the actuated joints only"},
      {"normals", "contact normals point out of the object; fingers push along -normal"},
      {"approach_axis_tcp", vec(f.hand.approach_axis_tcp)},
      {"closing_axis_tcp", vec(f.hand.closing_axis_tcp)},
      {"pregrasp", "X_object_tcp translated by -approach.distance along approach.direction, "
                   "joints pregrasp_joints"},
      {"wrenches", "torque about quality.torque_reference (the centre of mass) times "
                   "quality.torque_scale (1/max_radius); soft contacts add two torsion wrenches"},
      {"rescoring", "quality_input is a ready 'graspsynth quality' input reproducing quality"}};
  doc["object"] = {{"file", f.object.file},
                   {"units", f.object.units},
                   {"scale", f.object.scale},
                   {"center_of_mass", vec(f.object.center_of_mass)},
                   {"max_radius", f.object.max_radius},
                   {"mass_properties_from", f.object.mass_properties_from}};
  if (f.object.mass) {
    doc["object"]["mass"] = *f.object.mass;
    doc["object"]["mass_from"] = f.object.mass_from;
    doc["object"]["density"] = optional(f.object.density);
  }
  doc["hand"] = {{"name", f.hand.name},
                 {"source", f.hand.source},
                 {"tcp_link", f.hand.tcp_link},
                 {"root_link", f.hand.root_link},
                 {"X_tcp_root", f.hand.X_tcp_root ? poseJson(*f.hand.X_tcp_root) : OrderedJson(nullptr)},
                 {"urdf", optional(f.hand.urdf)},
                 {"joint_names", f.hand.joint_names},
                 {"contact_links", f.hand.contact_links},
                 {"contact_model", quality::toString(f.hand.contact_model)},
                 {"mu", f.hand.mu},
                 {"torsional_friction", f.hand.torsional_friction}};
  if (f.hand.max_width) doc["hand"]["max_width"] = *f.hand.max_width;
  doc["hand"]["symmetry"] = {{"axis", vec(f.hand.symmetry.axis)}, {"order", f.hand.symmetry.order}};
  if (f.hand.grip_force) doc["hand"]["grip_force"] = *f.hand.grip_force;
  const RunInfo& r = f.run;
  OrderedJson run;
  run["seed"] = r.seed;
  run["threads"] = r.threads;
  run["time_limit"] = r.time_limit;
  run["max_candidates"] = r.max_candidates;
  run["num_grasps"] = r.num_grasps;
  run["metric"] = r.metric;
  run["robust_pool"] = r.robust_pool;
  run["batch_size"] = r.batch_size;
  run["min_pose_distance"] = r.min_pose_distance;
  run["rotation_weight"] = r.rotation_weight;
  run["cone_edges"] = r.cone_edges;
  run["contact_tolerance"] = r.contact_tolerance;
  run["elite_distance"] = r.elite_distance;
  run["support_plane"] = r.support_plane ? OrderedJson{{"normal", vec(r.support_plane->normal)},
                                                        {"offset", r.support_plane->offset},
                                                        {"from", r.support_plane->from}}
                                         : OrderedJson(nullptr);
  run["approach_cone"] = r.approach_cone ? OrderedJson{{"direction", vec(r.approach_cone->direction)},
                                                        {"half_angle", r.approach_cone->half_angle}}
                                         : OrderedJson(nullptr);
  OrderedJson scene = OrderedJson::array();
  for (const SceneInfo& s : r.scene)
    scene.push_back({{"file", s.file}, {"units", s.units}, {"X_object_obstacle", poseJson(s.X_object_obstacle)}});
  run["scene"] = scene;
  if (r.stable_pose) {
    run["stable_pose"] = {{"index", r.stable_pose->index},
                          {"probability", r.stable_pose->probability},
                          {"X_table_object", poseJson(r.stable_pose->X_table_object)}};
  } else {
    run["stable_pose"] = nullptr;
  }
  run["time_s"] = r.time_s;
  run["setup_time_s"] = r.setup_time_s;
  run["search_time_s"] = r.search_time_s;
  run["robust_time_s"] = r.robust_time_s;
  run["candidates_evaluated"] = r.candidates_evaluated;
  run["force_closure_candidates"] = r.force_closure_candidates;
  run["force_closure_rate"] = r.force_closure_rate;
  run["candidates_per_second"] = r.candidates_per_second;
  run["first_force_closure_s"] = optional(r.first_force_closure_s);
  run["stop_reason"] = planner::toString(r.stop_reason);
  run["approach_rejected"] = r.approach_rejected;
  run["retreat_rejected"] = r.retreat_rejected;
  run["exact_rejected"] = r.exact_rejected;
  OrderedJson counts = OrderedJson::object();
  for (planner::CandidateStatus s : planner::allCandidateStatuses())
    if (r.status_counts[s] > 0) counts[planner::toString(s)] = r.status_counts[s];
  run["status_counts"] = counts;
  run["notes"] = r.notes;
  doc["run"] = run;

  OrderedJson grasps = OrderedJson::array();
  for (const GraspRecord& g : f.grasps) {
    OrderedJson j;
    j["rank"] = g.rank;
    j["score"] = g.score;
    if (g.payload_kg) j["payload_kg"] = *g.payload_kg;
    if (g.gravity_margin) j["gravity_margin"] = *g.gravity_margin;
    if (g.robust) j["robust"] = robustJson(*g.robust, f.run.metric);
    j["quality"] = qualityJson(g, f.hand.mu);
    j["X_object_tcp"] = poseJson(g.X_object_tcp);
    j["position"] = vec(g.X_object_tcp.translation());
    j["quat_xyzw"] = quatJson(g.X_object_tcp);
    if (g.X_object_root) {
      j["X_object_root"] = poseJson(*g.X_object_root);
      j["root_position"] = vec(g.X_object_root->translation());
      j["root_quat_xyzw"] = quatJson(*g.X_object_root);
    }
    j["pregrasp_joints"] = jointMap(g.pregrasp_joints);
    j["grasp_joints"] = jointMap(g.grasp_joints);
    j["pregrasp_joint_state"] = jointMap(g.pregrasp_joint_state);
    j["grasp_joint_state"] = jointMap(g.grasp_joint_state);
    j["approach"] = {{"direction", vec(g.approach_direction)}, {"distance", g.approach_distance}};
    j["retreat"] = {{"direction", vec(g.retreat_direction)}, {"distance", g.approach_distance}};
    j["width"] = optional(g.width);
    OrderedJson contacts = OrderedJson::array(), qcontacts = OrderedJson::array();
    for (const planner::GraspContact& c : g.contacts) {
      contacts.push_back(contactJson(c, true));
      qcontacts.push_back(contactJson(c, false));
    }
    j["contacts"] = contacts;
    j["quality_input"] = {{"contacts", qcontacts},
                          {"mu", f.hand.mu},
                          {"cone_edges", g.wrench.cone_edges},
                          {"contact_model", quality::toString(f.hand.contact_model)},
                          {"torsional_friction", f.hand.torsional_friction},
                          {"torque_reference", vec(g.wrench.torque_reference)},
                          {"torque_scale", g.wrench.torque_scale}};
    if (f.hand.grip_force) j["quality_input"]["max_normal_force"] = *f.hand.grip_force;
    grasps.push_back(j);
  }
  doc["grasps"] = grasps;
  return doc.dump(2) + "\n";
}

GraspsFile readGraspsFile(const std::string& text, const std::string& source) {
  // `plan --format table` writes a text table, not this file: say so (a JSON parse error at its
  // first letter would not).
  if (const auto first = text.find_first_not_of(" \t\r\n"); first != std::string::npos && text[first] != '{' &&
                                                               text[first] != '[') {
    const std::string line = text.substr(first, text.find('\n', first) - first);
    if (line.find(" grasps, ") != std::string::npos && line.find(" candidates in ") != std::string::npos)
      throw InputError("", "not a grasps file but plan's text table (the grasps file is plan's JSON output, "
                           "its default format)", source);
  }
  const json::Json doc = json::parse(text, source);
  try {
    const Field root(doc, "");
    if (!doc.is_object()) throw InputError("", "not a grasps file (expected a JSON object, got " + json::typeName(doc) + ")");
    if (!doc.contains("schema"))
      throw InputError("schema", "missing: not a grasps file (expected \"" + std::string(kGraspsSchema) + "\")");
    GraspsFile f;
    f.schema = root.at("schema").string();
    if (f.schema != kGraspsSchema)
      root.at("schema").fail("\"" + f.schema + "\" is not supported, expected \"" + kGraspsSchema + "\"");
    const Field conventions = root.at("conventions");
    f.hand.approach_axis_tcp = conventions.at("approach_axis_tcp").vec3();
    f.hand.closing_axis_tcp = conventions.at("closing_axis_tcp").vec3();

    const Field object = root.at("object");
    f.object.file = object.at("file").string();
    f.object.units = object.at("units").string();
    f.object.scale = object.at("scale").number();
    f.object.center_of_mass = object.at("center_of_mass").vec3();
    f.object.max_radius = object.at("max_radius").number(0, 1e12);
    f.object.mass_properties_from = object.at("mass_properties_from").string();
    if (const auto m = object.find("mass")) {
      const double mass = m->number(0, 1e9);
      if (!(mass > 0)) m->fail("0 is invalid, expected a mass > 0 [kg]");
      f.object.mass = mass;
      f.object.mass_from = object.at("mass_from").string();
      f.object.density = optionalNumber(object, "density");
    }

    const Field hand = root.at("hand");
    f.hand.name = hand.at("name").string();
    f.hand.source = hand.at("source").string();
    f.hand.tcp_link = hand.at("tcp_link").string();
    if (const auto v = hand.find("root_link")) f.hand.root_link = v->string();
    if (const auto v = hand.find("X_tcp_root"); v && !v->value().is_null()) f.hand.X_tcp_root = readPose(*v);
    if (const auto v = hand.find("urdf"); v && !v->value().is_null()) f.hand.urdf = v->string();
    const Field names = hand.at("joint_names");
    for (std::size_t i = 0; i < names.size(); ++i) f.hand.joint_names.push_back(names[i].string());
    const Field links = hand.at("contact_links");
    for (std::size_t i = 0; i < links.size(); ++i) f.hand.contact_links.push_back(links[i].string());
    f.hand.contact_model = readModel(hand.at("contact_model"));
    f.hand.mu = hand.at("mu").number(0, 1e9);
    f.hand.torsional_friction = hand.at("torsional_friction").number(0, 1e9);
    f.hand.max_width = optionalNumber(hand, "max_width");
    if (const auto sym = hand.find("symmetry")) {
      f.hand.symmetry.axis = sym->at("axis").vec3();
      if (std::abs(f.hand.symmetry.axis.stableNorm() - 1) > 1e-6) sym->at("axis").fail("expected a unit vector");
      f.hand.symmetry.order = static_cast<int>(sym->at("order").integer(1, 12));
    }
    if (const auto g = hand.find("grip_force")) {
      const double grip = g->number(0, 1e5);
      if (!(grip > 0)) g->fail("0 is invalid, expected a grip force > 0 [N]");
      f.hand.grip_force = grip;
    }

    const Field run = root.at("run");
    RunInfo& r = f.run;
    r.seed = static_cast<std::uint64_t>(run.at("seed").value().is_number_unsigned()
                                            ? run.at("seed").value().get<std::uint64_t>()
                                            : static_cast<std::uint64_t>(run.at("seed").integer(0, INT64_MAX)));
    r.threads = static_cast<int>(run.at("threads").integer(1, 1 << 20));
    r.time_limit = run.at("time_limit").number();
    r.max_candidates = static_cast<long>(run.at("max_candidates").integer(0, planner::kMaxCandidatesLimit));
    r.num_grasps = static_cast<int>(run.at("num_grasps").integer(0, 1 << 30));
    r.metric = run.at("metric").string();
    if (!quality::findMetric(r.metric)) run.at("metric").fail("unknown metric \"" + r.metric + "\"");
    if (const auto v = run.find("robust_pool")) r.robust_pool = static_cast<int>(v->integer(0, 100));
    r.batch_size = static_cast<int>(run.at("batch_size").integer(0, 1 << 30));
    r.min_pose_distance = run.at("min_pose_distance").number();
    r.rotation_weight = run.at("rotation_weight").number();
    r.cone_edges = static_cast<int>(run.at("cone_edges").integer(quality::kMinConeEdges, quality::kMaxConeEdges));
    r.contact_tolerance = run.at("contact_tolerance").number();
    if (const auto v = run.find("elite_distance")) r.elite_distance = v->number(0, 1e9);
    if (const auto plane = run.find("support_plane"); plane && !plane->value().is_null()) {
      PlaneInfo p;
      if (plane->value().is_string()) {  // older files: the text given on the command line
        p.from = "given: " + plane->string();
        try {
          const planner::SupportPlane parsed = planner::parseSupportPlane(plane->string());
          p.normal = parsed.normal;
          p.offset = parsed.offset;
        } catch (const InputError& e) {
          plane->fail(e.problem());
        }
      } else {
        plane->requireObject("{\"normal\", \"offset\", \"from\"}");
        p.normal = plane->at("normal").vec3();
        if (std::abs(p.normal.stableNorm() - 1) > 1e-6) plane->at("normal").fail("expected a unit vector");
        p.offset = plane->at("offset").number();
        p.from = plane->at("from").string();
      }
      r.support_plane = p;
    }
    if (const auto cone = run.find("approach_cone"); cone && !cone->value().is_null()) {
      planner::ApproachCone c;
      c.direction = cone->at("direction").vec3();
      if (std::abs(c.direction.stableNorm() - 1) > 1e-6) cone->at("direction").fail("expected a unit vector");
      c.half_angle = cone->at("half_angle").number(1e-12, M_PI + 1e-9);
      r.approach_cone = c;
    }
    if (const auto scene = run.find("scene"))
      for (std::size_t i = 0; i < scene->size(); ++i) {
        const Field o = (*scene)[i];
        o.requireObject("{\"file\", \"units\", \"X_object_obstacle\"}");
        SceneInfo info;
        info.file = o.at("file").string();
        info.units = o.at("units").string();
        info.X_object_obstacle = readPose(o.at("X_object_obstacle"));
        r.scene.push_back(info);
      }
    if (const auto pose = run.find("stable_pose"); pose && !pose->value().is_null()) {
      StablePoseInfo info;
      info.index = static_cast<int>(pose->at("index").integer(0, 1 << 30));
      info.probability = pose->at("probability").number(0, 1);
      info.X_table_object = readPose(pose->at("X_table_object"));
      r.stable_pose = info;
    }
    r.time_s = run.at("time_s").number();
    r.setup_time_s = run.at("setup_time_s").number();
    r.search_time_s = run.at("search_time_s").number();
    if (const auto robust = run.find("robust_time_s")) r.robust_time_s = robust->number(0, 1e9);
    r.candidates_evaluated = static_cast<long>(run.at("candidates_evaluated").integer(0, planner::kMaxCandidatesLimit));
    r.force_closure_candidates = static_cast<long>(run.at("force_closure_candidates").integer(0, planner::kMaxCandidatesLimit));
    r.force_closure_rate = run.at("force_closure_rate").number(0, 1);
    r.candidates_per_second = run.at("candidates_per_second").number();
    r.first_force_closure_s = optionalNumber(run, "first_force_closure_s");
    const std::string stop = run.at("stop_reason").string();
    if (stop == planner::toString(planner::StopReason::MaxCandidates)) r.stop_reason = planner::StopReason::MaxCandidates;
    else if (stop == planner::toString(planner::StopReason::TimeLimit)) r.stop_reason = planner::StopReason::TimeLimit;
    else run.at("stop_reason").fail("\"" + stop + "\" is unknown, expected max_candidates or time_limit");
    r.approach_rejected = static_cast<long>(run.at("approach_rejected").integer(0, planner::kMaxCandidatesLimit));
    if (const auto v = run.find("retreat_rejected")) r.retreat_rejected = static_cast<long>(v->integer(0, planner::kMaxCandidatesLimit));
    if (const auto v = run.find("exact_rejected")) r.exact_rejected = static_cast<long>(v->integer(0, planner::kMaxCandidatesLimit));
    r.status_counts = readCounts(run.at("status_counts"));
    if (const auto notes = run.find("notes"))
      for (std::size_t i = 0; i < notes->size(); ++i) r.notes.push_back((*notes)[i].string());

    const Field grasps = root.at("grasps");
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      GraspRecord g = readGrasp(grasps[i], static_cast<int>(i + 1));
      if (g.pregrasp_joints.size() != f.hand.joint_names.size() ||
          g.grasp_joints.size() != f.hand.joint_names.size())
        grasps[i].fail("joint maps must name every joint of hand.joint_names");
      for (std::size_t k = 0; k < g.grasp_joints.size(); ++k)
        if (g.grasp_joints[k].first != f.hand.joint_names[k] || g.pregrasp_joints[k].first != f.hand.joint_names[k])
          grasps[i].fail("joint maps must list hand.joint_names in order");
      checkHandState(grasps[i], g, f.hand);
      f.grasps.push_back(std::move(g));
    }
    return f;
  } catch (const InputError& e) {
    throw e.within(source);
  }
}

GraspsFile loadGraspsFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("", std::string("cannot open the grasps file (") + std::strerror(errno) + ")", path);
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw InputError("", "read error", path);
  return readGraspsFile(ss.str(), path);
}

std::string toTable(const GraspsFile& f) {
  std::ostringstream out;
  char line[512];
  const RunInfo& r = f.run;
  std::snprintf(line, sizeof line,
                "%s with %s: %zu grasps, %ld candidates in %.2f s (the search %.2f s, %.0f candidates/s), "
                "force-closure rate %.3f\n",
                f.object.file.c_str(), f.hand.name.c_str(), f.grasps.size(), r.candidates_evaluated,
                r.time_s, r.search_time_s, r.candidates_per_second, r.force_closure_rate);
  out << line;
  if (r.support_plane) {
    const Eigen::Vector3d& n = r.support_plane->normal;
    std::snprintf(line, sizeof line, "support plane: (%.3g, %.3g, %.3g) . p >= %.4g m (%s)\n", n.x(), n.y(),
                  n.z(), r.support_plane->offset, r.support_plane->from.c_str());
    out << line;
  }
  if (f.object.mass) {
    std::snprintf(line, sizeof line, "object mass %.3f kg (%s), grip force %.3g N per finger\n",
                  *f.object.mass, f.object.mass_from.c_str(), f.hand.grip_force.value_or(0.0));
    out << line;
  }
  std::snprintf(line, sizeof line, "%4s  %-12s %11s %10s %7s %9s %8s  %-24s %s   (score = %s)\n", "rank", "score",
                "epsilon_l1", "payload_kg", "margin", "width_mm", "contacts", "position_mm", "approach", r.metric.c_str());
  out << line;
  for (const GraspRecord& g : f.grasps) {
    const Eigen::Vector3d p = g.X_object_tcp.translation() * 1000.0;
    char width[32];
    if (g.width) std::snprintf(width, sizeof width, "%.1f", *g.width * 1000.0);
    else std::snprintf(width, sizeof width, "-");
    char payload[32] = "-", margin[32] = "-";
    if (g.payload_kg) std::snprintf(payload, sizeof payload, "%.3g", *g.payload_kg);
    if (g.gravity_margin) std::snprintf(margin, sizeof margin, "%.3g", *g.gravity_margin);
    char position[64];
    std::snprintf(position, sizeof position, "(%.1f, %.1f, %.1f)", p.x(), p.y(), p.z());
    const Eigen::Vector3d& a = g.approach_direction;
    std::snprintf(line, sizeof line, "%4d  %-12.6g %11.6g %10s %7s %9s %8zu  %-24s (%.2f, %.2f, %.2f)\n", g.rank,
                  g.score, g.quality.epsilon_l1, payload, margin, width, g.contacts.size(), position, a.x(), a.y(),
                  a.z());
    out << line;
  }
  return out.str();
}

}  // namespace graspsynth::io
