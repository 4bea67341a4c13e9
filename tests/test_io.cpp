// io/: the grasps file round-trips through its reader and writer unchanged, and a file that is
// not a grasps file of this schema, or has a broken field, is one error naming the field.
#include "graspsynth/core/error.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/io/quality_input.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/planner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstdio>
#include <string>

using namespace graspsynth;

namespace {

// A plan written as a grasps file, with every optional run field filled: a plane, an approach
// cone, a scene, a stable pose, notes (the cone's).
std::string planText(const std::string& hand_name, const std::string& mesh_name, long candidates) {
  const planner::Hand hand = planner::loadHand(hand_name);
  const geometry::TriangleMesh mesh =
      geometry::loadMesh(std::string(GRASPSYNTH_SOURCE_DIR) + "/meshes/" + mesh_name);
  planner::PlanOptions options;
  options.time_limit = 0;
  options.max_candidates = candidates;
  options.num_grasps = 4;
  options.evaluator.support_plane = planner::parseSupportPlane("z=-1");
  options.approach_cone = planner::parseApproachCone("0,0,-1:89");
  options.obstacles.push_back(geometry::transformed(mesh, Eigen::Isometry3d(Eigen::Translation3d(1, 0, 0))));
  const planner::PlanResult result = planner::planGrasps(hand, mesh, options);
  io::PlanInputs inputs;
  inputs.object_file = mesh_name;
  inputs.support_plane_from = "given: z=-1";
  Eigen::Isometry3d X = Eigen::Isometry3d(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  X.translation() = Eigen::Vector3d(0.1, 0.2, 0.3);
  inputs.scene = {io::SceneInfo{"far.obj", "cm", X.inverse()}};
  inputs.stable_pose = io::StablePoseInfo{2, 0.25, X};
  return io::toJson(io::fromPlan(hand, options, result, inputs));
}

void expectInputError(const std::string& text, const std::string& needle) {
  try {
    io::readGraspsFile(text, "g.json");
    ADD_FAILURE() << "no error for " << needle;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("g.json: ", 0), 0u) << what;
    EXPECT_NE(what.find(needle), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

}  // namespace

TEST(GraspsFile, RoundTripsThroughReaderAndWriter) {
  for (const auto& [hand, mesh] : {std::pair{"parallel-jaw", "mug.obj"}, {"three-finger", "bottle.obj"}}) {
    const std::string text = planText(hand, mesh, hand == std::string("parallel-jaw") ? 600 : 100);
    const io::GraspsFile file = io::readGraspsFile(text, "plan");
    ASSERT_FALSE(file.grasps.empty()) << hand;
    EXPECT_EQ(io::toJson(file), text) << hand;
    ASSERT_TRUE(file.run.support_plane.has_value());
    EXPECT_EQ(file.run.support_plane->from, "given: z=-1");
    EXPECT_EQ(file.run.support_plane->offset, -1.0);
    ASSERT_TRUE(file.run.approach_cone.has_value());
    ASSERT_EQ(file.run.scene.size(), 1u);
    ASSERT_TRUE(file.run.stable_pose.has_value());
    EXPECT_EQ(file.run.scene[0].file, "far.obj");
    EXPECT_EQ(file.run.scene[0].units, "cm");
    EXPECT_TRUE(file.run.scene[0].X_object_obstacle.isApprox(file.run.stable_pose->X_table_object.inverse(), 1e-12));
    ASSERT_TRUE(file.run.stable_pose.has_value());
    EXPECT_EQ(file.run.stable_pose->index, 2);
    EXPECT_FALSE(file.run.notes.empty());
    EXPECT_EQ(file.hand.symmetry.order, hand == std::string("parallel-jaw") ? 2 : 3);
    ASSERT_TRUE(file.object.mass && file.hand.grip_force);
    EXPECT_EQ(file.object.mass_from, "default_density");
    EXPECT_NEAR(*file.object.mass / *file.object.density, *file.object.mass / planner::kDefaultDensity, 1e-12);
    EXPECT_EQ(*file.hand.grip_force, hand == std::string("parallel-jaw") ? 70.0 : 20.0);
    for (const io::GraspRecord& g : file.grasps) {
      EXPECT_TRUE(g.quality.force_closure);
      EXPECT_EQ(g.grasp_joints.size(), file.hand.joint_names.size());
      EXPECT_NEAR(g.approach_direction.norm(), 1.0, 1e-12);
      EXPECT_TRUE((g.X_object_tcp.linear() * file.hand.approach_axis_tcp).isApprox(g.approach_direction, 1e-12));
      EXPECT_TRUE(g.retreat_direction.isApprox(Eigen::Vector3d::UnitZ(), 1e-12));  // lift off the plane
      ASSERT_TRUE(g.payload_kg && g.gravity_margin && g.robust);
      EXPECT_NEAR(*g.payload_kg, g.quality.gravity_resistance / planner::kGravity, 1e-12);
      EXPECT_NEAR(*g.gravity_margin, *g.payload_kg / *file.object.mass, 1e-12);
      EXPECT_EQ(g.robust->samples, 25);
      EXPECT_GE(g.robust->p_force_closure, g.robust->p_gravity_margin);
      EXPECT_LE(g.robust->p10, g.robust->mean + 1e-12);
    }
  }
}

// Every candidate status round-trips through status_counts, and older files (the support plane
// as the text given on the command line, no cone, scene, pose, notes, retreat fields) still read.
TEST(GraspsFile, NewStatusesAndOlderFilesRead) {
  const std::string text = planText("parallel-jaw", "box.obj", 300);
  nlohmann::json j = nlohmann::json::parse(text);
  long k = 1;
  for (planner::CandidateStatus s : planner::allCandidateStatuses()) j["run"]["status_counts"][planner::toString(s)] = k++;
  const io::GraspsFile all = io::readGraspsFile(j.dump(), "all");
  k = 1;
  for (planner::CandidateStatus s : planner::allCandidateStatuses()) EXPECT_EQ(all.run.status_counts[s], k++) << planner::toString(s);
  for (const char* key : {"approach_cone", "scene", "stable_pose", "notes", "retreat_rejected", "elite_distance"}) j["run"].erase(key);
  j["run"]["support_plane"] = "-z=0.1";
  for (auto& g : j["grasps"]) g.erase("retreat");
  j["hand"].erase("symmetry");
  const io::GraspsFile old = io::readGraspsFile(j.dump(), "old");
  ASSERT_TRUE(old.run.support_plane.has_value());
  EXPECT_TRUE(old.run.support_plane->normal.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_DOUBLE_EQ(old.run.support_plane->offset, -0.1);
  EXPECT_EQ(old.run.support_plane->from, "given: -z=0.1");
  EXPECT_FALSE(old.run.approach_cone.has_value());
  EXPECT_EQ(old.hand.symmetry.order, 1);
  for (const io::GraspRecord& g : old.grasps) EXPECT_TRUE(g.retreat_direction.isApprox(-g.approach_direction));
  j["run"]["support_plane"] = "q=1";
  expectInputError(j.dump(), "run.support_plane");
}

// The table's first line gives the whole run's time and the search's rate, the JSON's
// run.candidates_per_second (candidates over the search time, as bench_planner's), not
// candidates over the whole time.
TEST(GraspsFile, TableHeaderGivesTheSearchRate) {
  const io::GraspsFile f = io::readGraspsFile(planText("parallel-jaw", "box.obj", 300), "plan");
  ASSERT_GT(f.run.search_time_s, 0.0);
  ASSERT_GT(f.run.time_s, f.run.search_time_s);
  const std::string table = io::toTable(f);
  const std::string header = table.substr(0, table.find('\n'));
  char expected[160];
  std::snprintf(expected, sizeof expected, "%ld candidates in %.2f s (the search %.2f s, %.0f candidates/s)",
                f.run.candidates_evaluated, f.run.time_s, f.run.search_time_s, f.run.candidates_per_second);
  EXPECT_NE(header.find(expected), std::string::npos) << header;
  EXPECT_NEAR(f.run.candidates_per_second, f.run.candidates_evaluated / f.run.search_time_s,
              1e-6 * f.run.candidates_per_second);
}

TEST(GraspsFile, BadFilesNameTheField) {
  const std::string text = planText("parallel-jaw", "box.obj", 300);
  const nlohmann::json good = nlohmann::json::parse(text);
  auto edited = [&](auto edit) {
    nlohmann::json j = good;
    edit(j);
    return j.dump();
  };
  expectInputError("{not json", "malformed JSON");
  // plan's table written with --out: named as such, not as malformed JSON.
  expectInputError(io::toTable(io::readGraspsFile(text, "table")), "not a grasps file but plan's text table (the grasps file is plan's JSON output");
  expectInputError("meshes/mug.obj with parallel-jaw: oops", "malformed JSON");
  expectInputError("[1, 2]", "not a grasps file");
  expectInputError(R"({"contacts": []})", "schema: missing: not a grasps file");
  expectInputError(edited([](auto& j) { j["schema"] = "graspsynth.grasps/0"; }), "schema: \"graspsynth.grasps/0\" is not supported");
  expectInputError(edited([](auto& j) { j["object"].erase("center_of_mass"); }), "object.center_of_mass: missing");
  expectInputError(edited([](auto& j) { j["run"]["stop_reason"] = "tired"; }), "run.stop_reason");
  expectInputError(edited([](auto& j) { j["run"]["status_counts"]["bored"] = 1; }), "run.status_counts.bored");
  expectInputError(edited([](auto& j) { j["run"]["support_plane"]["normal"] = {0, 0, 2}; }), "run.support_plane.normal: expected a unit vector");
  expectInputError(edited([](auto& j) { j["run"]["approach_cone"]["half_angle"] = 4; }), "run.approach_cone.half_angle");
  expectInputError(edited([](auto& j) { j["run"]["stable_pose"]["X_table_object"][0][0] = 3; }), "run.stable_pose.X_table_object");
  expectInputError(edited([](auto& j) { j["grasps"][0]["retreat"]["direction"] = {0, 0, 0}; }), "grasps[0].retreat.direction");
  expectInputError(edited([](auto& j) { j["grasps"][0]["X_object_tcp"][3][3] = 2; }), "grasps[0].X_object_tcp");
  expectInputError(edited([](auto& j) { j["grasps"][0]["X_object_tcp"][0][0] = 3; }), "rotation");
  expectInputError(edited([](auto& j) { j["grasps"][0]["contacts"][0].erase("normal"); }), "grasps[0].contacts[0].normal: missing");
  expectInputError(edited([](auto& j) { j["grasps"][0]["contacts"][0]["normal"] = {0, 0, 0}; }), "grasps[0].contacts[0].normal: zero vector");
  expectInputError(edited([](auto& j) { j["grasps"][0]["rank"] = 2; }), "grasps[0].rank");
  expectInputError(edited([](auto& j) { j["grasps"][0]["quality"]["epsilon_l1"] = "big"; }), "grasps[0].quality.epsilon_l1: expected a number");
  expectInputError(edited([](auto& j) { j["grasps"][0]["grasp_joints"] = nlohmann::json::object(); }), "grasps[0]: joint maps");
  expectInputError(edited([](auto& j) { j["grasps"][0].erase("contacts"); }), "grasps[0].contacts: missing");
  expectInputError(edited([](auto& j) { j["object"]["mass"] = -1; }), "object.mass: -1 is out of range");
  expectInputError(edited([](auto& j) { j["object"]["mass"] = 0; }), "object.mass: 0 is invalid");
  expectInputError(edited([](auto& j) { j["hand"]["grip_force"] = 0; }), "hand.grip_force: 0 is invalid");
  expectInputError(edited([](auto& j) { j["hand"]["grip_force"] = -3; }), "hand.grip_force: -3 is out of range");
  expectInputError(edited([](auto& j) { j["grasps"][0]["robust"]["p_force_closure"] = 2; }), "grasps[0].robust.p_force_closure");
}

TEST(QualityInput, DeeplyNestedJsonIsRejectedNotRecursedInto) {
  std::string deep = R"({"contacts": [{"point": [1,0,0], "normal": [1,0,0]}], "id": )";
  for (int i = 0; i < 100000; ++i) deep += "[";
  for (int i = 0; i < 100000; ++i) deep += "]";
  deep += "}";
  try {
    io::splitQualityInputs(deep, "deep.json");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nested deeper than"), std::string::npos) << e.what();
  }
}

// Found while fuzzing: cone_edges 1e300 was "out of range, expected -2147483648..2147483647".
TEST(QualityInput, ConeEdgesOutOfRangeNamesTheAcceptedRange) {
  const std::string contacts = R"("contacts": [{"point": [1,0,0], "normal": [1,0,0]}])";
  for (const std::string value : {"1e300", "300", "2"}) {
    const auto raw = io::splitQualityInputs("{" + contacts + R"(, "cone_edges": )" + value + "}", "in.json");
    try {
      io::parseQualityInput(raw.at(0).value, {});
      FAIL() << value << ": no error";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "cone_edges");
      EXPECT_NE(std::string(e.what()).find("is out of range, expected 3..256"), std::string::npos) << e.what();
    }
  }
}

// 2^63 as a double passed the range check against (double)INT64_MAX, which rounds up to it, and
// its conversion to int64 was undefined (UBSan: float-cast-overflow).
TEST(JsonField, IntegerFromDoubleAtTheInt64EdgeIsRangeChecked) {
  const json::Json two63 = json::Json::parse("9223372036854775808.0");
  EXPECT_THROW(json::Field(two63, "seed").integer(0, INT64_MAX), InputError);
  EXPECT_THROW(json::Field(json::Json::parse("-1e19"), "seed").integer(INT64_MIN, INT64_MAX), InputError);
  EXPECT_EQ(json::Field(json::Json::parse("4611686018427387904.0"), "seed").integer(0, INT64_MAX),
            std::int64_t{1} << 62);
  EXPECT_EQ(json::Field(json::Json::parse("-9223372036854775808.0"), "seed").integer(INT64_MIN, 0), INT64_MIN);
}
