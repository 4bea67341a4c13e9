// sim/: graspsynth validate in MuJoCo. A grasp through the centre of mass of a box must hold
// against gravity from every direction and the shake; the same jaw 12 cm off the centre of a
// long bar must drop (its pads resist the 1.2 N m of the bar's weight only by torsion, 0.35 N m
// at 70 N). Simulated time only: nothing here depends on the machine's speed. Skipped, with a
// message, when built without MuJoCo; the command's bad-input lines are tested either way.
#include "graspsynth/core/error.hpp"
#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/primitives.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/hand.hpp"
#include "cli_runner.hpp"

#ifdef GRASPSYNTH_HAVE_MUJOCO
#include "graspsynth/sim/validate.hpp"
#endif

#include <gtest/gtest.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

using namespace graspsynth;

namespace {

// A top-down parallel-jaw grasp of `mesh` at (x, 0, z): approach -z, closing along y, evaluated by
// the planner's evaluator so contacts and joints are the planner's.
io::GraspsFile jawGrasp(const geometry::TriangleMesh& mesh, double x, double mass) {
  const planner::Hand hand = planner::loadHand("parallel-jaw");
  const geometry::ObjectProximity object(mesh);
  const geometry::MassProperties mp = geometry::computeMassProperties(mesh);
  planner::EvaluatorOptions eo;
  const planner::GraspEvaluator evaluator(hand, object, mp.center_of_mass, mp.max_radius, eo);
  io::GraspsFile f;
  f.object.mass = mass;
  f.object.mass_from = "mass";
  f.object.center_of_mass = mp.center_of_mass;
  f.hand.name = hand.name();
  f.hand.grip_force = hand.config().grip_force;
  for (const auto& a : hand.actuated()) f.hand.joint_names.push_back(a.name);
  for (double z : {0.0, 0.005, 0.01, 0.015, 0.02, 0.03}) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear().col(2) = -Eigen::Vector3d::UnitZ();  // approach
    X.linear().col(1) = Eigen::Vector3d::UnitY();   // closing
    X.linear().col(0) = X.linear().col(1).cross(X.linear().col(2));
    X.translation() = Eigen::Vector3d(x, 0, z);
    const planner::GraspCandidate c = evaluator.evaluate(X);
    if (!c.forceClosure()) continue;
    io::GraspRecord g;
    g.rank = 1;
    g.X_object_tcp = c.X_object_tcp;
    for (int i = 0; i < hand.dof(); ++i) g.grasp_joints.emplace_back(hand.actuated()[i].name, c.grasp_joints[i]);
    g.pregrasp_joints = g.grasp_joints;
    g.approach_direction = -Eigen::Vector3d::UnitZ();
    g.contacts = c.contacts;
    f.grasps.push_back(g);
    return f;
  }
  ADD_FAILURE() << "no force-closure jaw pose found";
  return f;
}

// One folder per test process: ctest runs the cases in parallel, and runGraspsynth captures
// each command's output in files there (a shared folder once gave one case the other's stderr).
std::string scratch() {
  const std::string d = std::string(GRASPSYNTH_BINARY_DIR) + "/test_sim_scratch/" + std::to_string(::getpid());
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace

#ifdef GRASPSYNTH_HAVE_MUJOCO
TEST(Validate, CentredGraspOnABoxHolds) {
  const geometry::TriangleMesh box = geometry::makeBox(Eigen::Vector3d(0.06, 0.05, 0.10));
  const io::GraspsFile f = jawGrasp(box, 0.0, 0.3);
  ASSERT_EQ(f.grasps.size(), 1u);
  const sim::ValidationResult r = sim::validateGrasps(planner::loadHand("parallel-jaw"), box, f);
  ASSERT_EQ(r.grasps.size(), 1u);
  const sim::GraspValidation& v = r.grasps[0];
  EXPECT_TRUE(v.held) << "failed: " << v.failed << ", shift " << v.max_shift << " m";
  EXPECT_EQ(v.gravity_directions_held, 6);
  EXPECT_LT(v.max_shift, 0.005);
  EXPECT_EQ(r.object_geoms, 1);  // a box: one convex part
  EXPECT_NEAR(r.sim_time_s, 0.3 + 6 * 0.5 + 3 * 1.0, 0.01);
}

TEST(Validate, OffCentreGraspOnALongBarDrops) {
  const geometry::TriangleMesh bar = geometry::makeBox(Eigen::Vector3d(0.30, 0.03, 0.03));
  const planner::Hand hand = planner::loadHand("parallel-jaw");
  const io::GraspsFile centred = jawGrasp(bar, 0.0, 1.0);
  const io::GraspsFile off = jawGrasp(bar, 0.12, 1.0);
  ASSERT_EQ(off.grasps.size(), 1u);
  const sim::ValidationResult rc = sim::validateGrasps(hand, bar, centred);
  const sim::ValidationResult ro = sim::validateGrasps(hand, bar, off);
  EXPECT_TRUE(rc.grasps[0].held_gravity) << rc.grasps[0].failed;
  EXPECT_FALSE(ro.grasps[0].held_gravity);
  EXPECT_FALSE(ro.grasps[0].held);
  EXPECT_GT(ro.grasps[0].max_shift, 0.01);
  // Gravity along the bar (x) and along the jaw's closing axis (y) put no torque about the pads'
  // axis: those hold; +-z (a torque about y, the pad axis) drops it.
  for (const sim::PhaseResult& p : ro.grasps[0].phases)
    if (p.name == "gravity +z" || p.name == "gravity -z") {
      EXPECT_FALSE(p.held) << p.name;
    }
}

TEST(Validate, ThinPlatePinchHolds) {
  // A 2 mm plate pinched across its thickness: each pad presses as a patch (pad_cell) and holds
  // it. One box per pad (one contact point each, pad_cell beyond the pad) lets it pivot and drop.
  const geometry::TriangleMesh plate = geometry::makeBox(Eigen::Vector3d(0.06, 0.002, 0.06));
  const io::GraspsFile f = jawGrasp(plate, 0.0, 0.05);
  ASSERT_EQ(f.grasps.size(), 1u);
  const planner::Hand hand = planner::loadHand("parallel-jaw");
  sim::ValidateOptions o;
  o.shake = false;
  const sim::ValidationResult r = sim::validateGrasps(hand, plate, f, o);
  EXPECT_TRUE(r.grasps[0].held_gravity) << r.grasps[0].failed;
  EXPECT_LT(r.grasps[0].settle_shift, 0.01);
  sim::ValidateOptions point = o;
  point.pad_cell = 1.0;
  EXPECT_FALSE(sim::validateGrasps(hand, plate, f, point).grasps[0].held_gravity);
  o.pad_cell = 0.0;
  EXPECT_THROW(sim::validateGrasps(hand, plate, f, o), InputError);
}

TEST(Validate, ClosingFingersDoNotThrowTheObject) {
  // The three-finger hand's five best grasps of the bundled cylinder: closing at closing_speed
  // (0.05 m/s at the fingertips) moves the object by millimetres. At 3.5 m/s (a 20 N motor
  // on lightly damped joints, the former model) fingers hit it hard enough to throw it
  // decimetres before any gravity is applied.
  const std::string dir = scratch();
  graspsynth::testing::CliResult r = graspsynth::testing::runGraspsynth(
      "plan " + std::string(GRASPSYNTH_SOURCE_DIR) + "/meshes/cylinder.obj --hand three-finger --max-candidates 1000 "
      "--num-grasps 5 --robust-samples 0 --no-progress --out " + dir + "/cyl.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const io::GraspsFile f = io::loadGraspsFile(dir + "/cyl.json");
  ASSERT_EQ(f.grasps.size(), 5u);
  const planner::Hand hand = planner::loadHand("three-finger");
  const geometry::TriangleMesh mesh = geometry::loadMesh(std::string(GRASPSYNTH_SOURCE_DIR) + "/meshes/cylinder.obj");
  sim::ValidateOptions o;
  o.shake = false;
  o.gravity_time = 0.01;  // the closing is what is tested
  double slow = 0, fast = 0;
  for (const sim::GraspValidation& v : sim::validateGrasps(hand, mesh, f, o).grasps) slow = std::max(slow, v.settle_shift);
  o.closing_speed = 3.5;
  for (const sim::GraspValidation& v : sim::validateGrasps(hand, mesh, f, o).grasps) fast = std::max(fast, v.settle_shift);
  EXPECT_LT(slow, 0.01);
  EXPECT_GT(fast, 0.05);
}

TEST(Validate, PlannedPinchesOfAFoamBrickHold) {
  // The shared foam brick (a V-HACD mesh of flat faces, 82 g at 400 kg/m^3): the planner's five
  // best jaw grasps, every one with a gravity margin above 10, pinch it between flat faces at
  // 70 N. Each pad presses as a patch (pad_cell): with one contact point per pad the brick
  // pivoted on it and turned by more than 10 degrees under gravity along x.
  const std::string mesh = std::string(GRASPSYNTH_SOURCE_DIR) + "/../shared/meshes/ycb-like/061_foam_brick/collision_vhacd.obj";
  if (!std::filesystem::exists(mesh)) GTEST_SKIP() << "../shared/meshes not found";
  const std::string dir = scratch();
  graspsynth::testing::CliResult r = graspsynth::testing::runGraspsynth(
      "plan " + mesh + " --num-grasps 5 --robust-samples 0 --no-progress --out " + dir + "/brick.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = graspsynth::testing::runGraspsynth("validate " + dir + "/brick.json --no-shake --out " + dir + "/brick_v.json", dir);
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json plan = nlohmann::json::parse(std::ifstream(dir + "/brick.json"));
  const nlohmann::json v = nlohmann::json::parse(std::ifstream(dir + "/brick_v.json"));
  ASSERT_EQ(v["grasps"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_GT(plan["grasps"][i]["gravity_margin"].get<double>(), 10.0);
    EXPECT_TRUE(v["grasps"][i]["held_gravity"].get<bool>()) << "grasp " << i + 1 << ": " << v["grasps"][i]["failed"];
  }
}

TEST(Validate, NonConvexPartBecomesAShell) {
  // The bundled mug: its open-top cup is one closed part far from convex (hollow): prisms.
  const geometry::TriangleMesh mug = geometry::makeMug();
  planner::Hand hand = planner::loadHand("parallel-jaw");
  io::GraspRecord g;
  g.rank = 1;
  g.grasp_joints = {{hand.actuated()[0].name, 0.04}};
  std::string collision;
  int geoms = 0;
  const std::string xml = sim::mjcfModel(hand, mug, 0.3, 70, g, sim::ValidateOptions{}, nullptr, &collision, &geoms);
  EXPECT_NE(collision.find("prisms"), std::string::npos) << collision;
  EXPECT_GT(geoms, 100);
}
#else
TEST(Validate, SkippedWithoutMuJoCo) {
  GTEST_SKIP() << "built without MuJoCo (GRASPSYNTH_WITH_MUJOCO off): apt-get install libmujoco-dev and rebuild";
}
#endif

TEST(ValidateCli, BadGraspsFilesAreOneLineNamingTheField) {
  const std::string dir = scratch();
  const geometry::TriangleMesh box = geometry::makeBox(Eigen::Vector3d(0.06, 0.05, 0.10));
  geometry::saveObj(box, dir + "/box.obj");
  io::GraspsFile f = jawGrasp(box, 0.0, 0.3);
  f.object.file = dir + "/box.obj";
  f.hand.source = "hand 'parallel-jaw'";
  const nlohmann::json good = nlohmann::json::parse(io::toJson(f));
  auto write = [&](const nlohmann::json& j) {
    std::ofstream(dir + "/g.json") << j.dump();
    return graspsynth::testing::runGraspsynth("validate " + dir + "/g.json", dir);
  };
  nlohmann::json j = good;
  j["grasps"][0].erase("contacts");
  graspsynth::testing::CliResult r = write(j);
#ifdef GRASPSYNTH_HAVE_MUJOCO
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("grasps[0].contacts: missing"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  j = good;
  j["schema"] = "graspsynth.validation/1";
  r = write(j);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("schema: \"graspsynth.validation/1\" is not supported"), std::string::npos) << r.err;
  j = good;
  j["object"].erase("mass");
  r = write(j);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("object.mass: missing"), std::string::npos) << r.err;
  j = good;
  j["grasps"][0]["contacts"] = nlohmann::json::array();
  r = write(j);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("grasps[0].contacts: empty"), std::string::npos) << r.err;
  r = write(good);
  EXPECT_EQ(r.code, 0) << r.err;
  const nlohmann::json out = nlohmann::json::parse(r.out);
  EXPECT_EQ(out["schema"], "graspsynth.validation/1");
  EXPECT_EQ(out["grasps"].size(), 1u);
  EXPECT_NE(r.err.find("grasps held"), std::string::npos) << r.err;
#else
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("apt-get install libmujoco-dev"), std::string::npos) << r.err;
#endif
}
