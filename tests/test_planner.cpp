// planner/: hands (URDF + config, FK in closed form, mimic joints, the Franka hand), candidate
// evaluation and the search (no penetration, contacts on the surface, re-scoring reproduces the
// metrics, determinism), and `graspsynth plan` through the CLI (exit codes 0, 2, 3).
#include "graspsynth/bench/mesh_set.hpp"
#include "graspsynth/core/error.hpp"
#include "graspsynth/core/random.hpp"
#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/primitives.hpp"
#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/geometry/sampling.hpp"
#include "graspsynth/geometry/stable_poses.hpp"
#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/hand_loader.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/planner.hpp"
#include "graspsynth/quality/quality.hpp"

#include "cli_runner.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace graspsynth;
using planner::Hand;

namespace {

using graspsynth::testing::CliResult;
using graspsynth::testing::runGraspsynth;
using graspsynth::testing::sanitized;
using graspsynth::testing::slurp;

const std::string kSource = GRASPSYNTH_SOURCE_DIR;
const std::string kBinary = GRASPSYNTH_BINARY_DIR;
const std::string kFranka = kSource + "/tests/hands/franka_hand.json";
const std::string kAllegro = kSource + "/tests/hands/allegro_hand.json";
const std::string kLinkage = kSource + "/examples/hands/linkage_gripper.json";
const std::string kAllegroUrdf =
    kSource + "/../shared/hands/allegro_hand/kuka_allegro_description/allegro_touch_sensor.urdf";
const std::string kFrankaUrdf =
    kSource + "/../shared/hands/franka_panda_hand/franka_description/robots/franka_panda_gripper.urdf";

std::string tempDir() {
  const fs::path dir = fs::temp_directory_path() / ("graspsynth_planner_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir.string();
}

std::string writeText(const std::string& name, const std::string& text) {
  const std::string path = tempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

CliResult runCli(const std::string& args) { return runGraspsynth(args, tempDir()); }

int lineCount(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

planner::PlanOptions quickOptions(long candidates) {
  planner::PlanOptions o;
  o.time_limit = 0;
  // Sanitized builds run ~10x slower; half the budget still leaves the refinement rounds in.
  o.max_candidates = sanitized() ? std::max(64L, candidates / 2) : candidates;
  o.num_grasps = 5;
  o.seed = 3;
  return o;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Hands
// ---------------------------------------------------------------------------------------------

TEST(Hand, BuiltinsLoad) {
  for (const std::string& name : planner::builtinHandNames()) {
    const Hand hand = planner::loadHand(name);
    EXPECT_EQ(hand.name(), name);
    EXPECT_GE(hand.dof(), 1);
    EXPECT_GT(hand.reach(), 0.05);
  }
}

TEST(Hand, ParallelJawForwardKinematicsClosedForm) {
  const Hand hand = planner::loadHand("parallel-jaw");
  ASSERT_EQ(hand.dof(), 1);
  const int left = hand.linkIndex("left_finger"), right = hand.linkIndex("right_finger");
  const int palm = hand.linkIndex("palm");
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  for (double q : {0.0, 0.013, 0.04}) {
    const auto X = hand.linkPoses(Eigen::VectorXd::Constant(1, q));
    // Finger joints at z = 0.06 on the palm, TCP at z = 0.095: fingers at (0, +-q, -0.035).
    EXPECT_TRUE(X[left].translation().isApprox(Eigen::Vector3d(0, q, -0.035), 1e-12));
    EXPECT_TRUE(X[right].translation().isApprox(Eigen::Vector3d(0, -q, -0.035), 1e-12));
    EXPECT_TRUE(X[palm].translation().isApprox(Eigen::Vector3d(0, 0, -0.095), 1e-12));
    // Mimic: the right joint follows the left one.
    const Eigen::VectorXd v = hand.jointValues(Eigen::VectorXd::Constant(1, q));
    for (size_t j = 0; j < hand.joints().size(); ++j)
      if (hand.joints()[j].name == "right_finger_joint") {
        EXPECT_DOUBLE_EQ(v[j], q);
      }
  }
  // Pad to pad: inner faces of the finger boxes are 2 q apart.
}

TEST(Hand, ThreeFingerForwardKinematicsClosedForm) {
  const Hand hand = planner::loadHand("three-finger");
  ASSERT_EQ(hand.dof(), 3);
  const double kPi = 3.14159265358979323846;
  for (double theta : {-0.2, 0.0, 0.7, 1.6}) {
    const auto X = hand.linkPoses(Eigen::Vector3d::Constant(theta));
    for (int i = 1; i <= 3; ++i) {
      const double alpha = kPi / 2 + (i - 1) * 2 * kPi / 3;
      const Eigen::Vector3d base(0.035 * std::cos(alpha), 0.035 * std::sin(alpha), 0);
      const Eigen::Vector3d inward(-std::cos(alpha), -std::sin(alpha), 0);
      const int prox = hand.linkIndex("f" + std::to_string(i) + "_proximal");
      const int dist = hand.linkIndex("f" + std::to_string(i) + "_distal");
      EXPECT_TRUE(X[prox].translation().isApprox(base, 1e-12));
      // Distal joint 6 cm up the proximal link, which leans inward by theta.
      const Eigen::Vector3d expected = base + 0.06 * (std::sin(theta) * inward + std::cos(theta) * Eigen::Vector3d::UnitZ());
      EXPECT_NEAR((X[dist].translation() - expected).norm(), 0.0, 1e-12) << "finger " << i;
      // Distal link direction: the proximal angle plus the mimic angle 0.7 theta + 0.2.
      const double phi = theta + 0.7 * theta + 0.2;
      const Eigen::Vector3d z = X[dist].linear().col(2);
      EXPECT_NEAR((z - (std::sin(phi) * inward + std::cos(phi) * Eigen::Vector3d::UnitZ())).norm(), 0.0, 1e-12);
    }
  }
}

// The linkage gripper's four-bar per side, written as mimic joints: the finger keeps its
// orientation, its pad moves on the driver's 5 cm arc, the follower's tip stays on the finger's
// tab (the parallelogram closes), over seeded random joint values of both sides.
TEST(Hand, LinkageGripperFourBarClosedForm) {
  const Hand hand = planner::loadHand(kLinkage);
  ASSERT_EQ(hand.dof(), 2);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-0.4, 0.45);
  auto padFace = [](double q) { return 0.036 - 0.05 * std::sin(q) - 0.013; };  // inner face, y
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d q(angle(rng), angle(rng));
    const auto X = hand.linkPoses(q);
    for (int side = 0; side < 2; ++side) {
      const double s = side == 0 ? 1.0 : -1.0;
      const std::string name = side == 0 ? "left" : "right";
      const int finger = hand.linkIndex(name + "_finger");
      const int follower = hand.linkIndex(name + "_follower");
      ASSERT_GE(finger, 0);
      ASSERT_GE(follower, 0);
      // TCP 13.5 cm above the base (1-1.5 cm inside the fingertips); the driver's pivot at (0, 3.6 s, 5.5) cm, 5 cm long.
      const Eigen::Vector3d joint(0, s * (0.036 - 0.05 * std::sin(q[side])), 0.055 + 0.05 * std::cos(q[side]) - 0.135);
      EXPECT_NEAR((X[finger].translation() - joint).norm(), 0.0, 1e-12) << name;
      EXPECT_NEAR((X[finger].linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12) << name;
      const Eigen::Vector3d follower_tip = X[follower] * Eigen::Vector3d(0, 0, 0.05);
      EXPECT_NEAR((follower_tip - (joint + Eigen::Vector3d(0, s * 0.012, 0.012))).norm(), 0.0, 1e-12) << name;
    }
  }
  // Open 8.5 cm between the pads (the config's max_width), closed 2.5 mm.
  const auto Xo = hand.linkPoses(hand.openJoints());
  EXPECT_NEAR(2 * padFace(-0.4), 0.085, 2e-4);
  EXPECT_NEAR(Xo[hand.linkIndex("left_finger")].translation().y() - 0.013, padFace(-0.4), 1e-12);
  EXPECT_NEAR(2 * padFace(0.45), 0.0025, 1e-4);
  EXPECT_DOUBLE_EQ(hand.config().max_width, 0.085);
}

TEST(Hand, FrankaConfigLoadsMeshes) {
  if (!fs::exists(kFrankaUrdf)) GTEST_SKIP() << "shared Franka hand not present: " << kFrankaUrdf;
  const Hand hand = planner::loadHand(kFranka);
  EXPECT_EQ(hand.name(), "franka_hand");
  EXPECT_EQ(hand.tcpLink(), "panda_grip_site");
  EXPECT_EQ(hand.links().front().name, "panda_hand");  // only the hand subtree, not the arm
  EXPECT_LT(hand.links().size(), 12u);
  const int left = hand.linkIndex("panda_leftfinger");
  ASSERT_GE(left, 0);
  ASSERT_FALSE(hand.links()[left].shapes.empty());
  EXPECT_EQ(hand.links()[left].shapes[0].shape.type(), geometry::Shape::Type::Mesh);
  EXPECT_GT(hand.links()[left].shapes[0].shape.triangleMesh()->vertices.cols(), 8);
  EXPECT_EQ(hand.linkIndex("panda_link7"), -1);
  // Finger origin: 0.0584 up the hand, TCP (grip site) at 0.1025; the finger moves along +y.
  const auto X = hand.linkPoses(Eigen::VectorXd::Constant(1, 0.03));
  EXPECT_TRUE(X[left].translation().isApprox(Eigen::Vector3d(0, 0.03, 0.0584 - 0.1025), 1e-9));
  const int right = hand.linkIndex("panda_rightfinger");
  EXPECT_TRUE(X[right].translation().isApprox(Eigen::Vector3d(0, -0.03, 0.0584 - 0.1025), 1e-9));
}

// The Allegro hand of ../shared: revolute fingers with mesh links whose filenames are relative
// to two different folders (the URDF's own, and the asset root above it, given as mesh_dirs),
// a thumb held in opposition by fixed_joints.
TEST(Hand, AllegroConfigLoadsMeshesFromTwoFolders) {
  if (!fs::exists(kAllegroUrdf)) GTEST_SKIP() << "shared Allegro hand not present: " << kAllegroUrdf;
  const Hand hand = planner::loadHand(kAllegro);
  EXPECT_EQ(hand.dof(), 4);
  EXPECT_EQ(hand.links().front().name, "palm_link");  // not the mount above it
  for (const char* name : {"index_link_1", "index_biotac_tip", "thumb_biotac_tip"}) {
    const int l = hand.linkIndex(name);
    ASSERT_GE(l, 0) << name;
    ASSERT_EQ(hand.links()[l].shapes.size(), 1u) << name;
    EXPECT_EQ(hand.links()[l].shapes[0].shape.type(), geometry::Shape::Type::Mesh) << name;
  }
  // fixed_joints hold their value; other unactuated joints sit at 0 clamped into their limits.
  const Eigen::VectorXd v = hand.jointValues(hand.openJoints());
  for (size_t j = 0; j < hand.joints().size(); ++j) {
    const auto& joint = hand.joints()[j];
    if (joint.name == "thumb_joint_0") {
      EXPECT_DOUBLE_EQ(v[j], 1.4);
    }
    if (joint.name == "index_joint_2") {
      EXPECT_DOUBLE_EQ(v[j], 0.3);
    }
    if (joint.name == "index_joint_0") {
      EXPECT_DOUBLE_EQ(v[j], 0.0);
    }
  }
}

TEST(Hand, BadInputsNameTheProblem) {
  auto expectThrow = [](const std::string& arg, const std::string& needle) {
    try {
      planner::loadHand(arg);
      ADD_FAILURE() << "no exception for " << arg;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  expectThrow("no-such-hand", "neither a built-in hand");
  expectThrow(writeText("broken.json", "{\"root_link\": "), "malformed JSON");
  // A palm box 'a', a prismatic finger 'b' with the given geometry, a revolute joint 'k' to 'c'.
  auto tinyHand = [](const std::string& name, const std::string& finger_geometry) {
    const std::string urdf = writeText(name + ".urdf",
        "<robot name='r'><link name='a'><collision><geometry><box size='0.01 0.01 0.01'/></geometry>"
        "</collision></link><link name='b'><collision><geometry>" + finger_geometry +
        "</geometry></collision></link><joint name='j' type='prismatic'><parent link='a'/>"
        "<child link='b'/><axis xyz='0 1 0'/><limit lower='0' upper='0.04' effort='1' velocity='1'/>"
        "</joint><link name='c'/><joint name='k' type='revolute'><parent link='a'/><child link='c'/>"
        "<axis xyz='0 0 1'/><limit lower='-1' upper='1' effort='1' velocity='1'/></joint></robot>");
    return "\"urdf\": \"" + urdf + "\", \"contact_links\": [\"a\"], "
           "\"actuated_joints\": [{\"name\": \"j\", \"open\": 0.04, \"closed\": 0}]";
  };
  const std::string base = tinyHand("tiny_package", "<mesh filename='package://nope/x.obj'/>");
  expectThrow(writeText("c1.json", "{" + base + ", \"root_link\": \"zzz\"}"), "root_link");
  expectThrow(writeText("c2.json", "{" + base + ", \"root_link\": \"a\", \"bogus\": 1}"), "unknown field \"bogus\"");
  expectThrow(writeText("c3.json", "{" + base + ", \"root_link\": \"a\"}"), "package 'nope'");
  expectThrow(writeText("c4.json", "{" + base + ", \"root_link\": \"a\", \"mu\": -1}"), "mu");
  expectThrow(writeText("c5.json", "{\"urdf\": \"/no/such.urdf\", \"root_link\": \"a\"}"), "/no/such.urdf");
  // Relative mesh paths: the folders tried are named.
  const std::string missing = tinyHand("tiny_missing", "<mesh filename='meshes/none.obj'/>") + ", \"root_link\": \"a\"";
  expectThrow(writeText("c7.json", "{" + missing + ", \"mesh_dirs\": [\"/tmp/nowhere\"]}"),
              "mesh 'meshes/none.obj' not found in " + tempDir() + ", /tmp/nowhere");
  expectThrow(writeText("c8.json", "{" + missing + ", \"mesh_dirs\": \"x\"}"), "mesh_dirs: expected an array");
  // fixed_joints.
  const std::string boxes = tinyHand("tiny_boxes", "<box size='0.01 0.01 0.01'/>") + ", \"root_link\": \"a\"";
  expectThrow(writeText("c9.json", "{" + boxes + ", \"fixed_joints\": {\"zz\": 0}}"), "fixed_joints.zz: no joint 'zz'");
  expectThrow(writeText("c10.json", "{" + boxes + ", \"fixed_joints\": {\"j\": 0}}"), "fixed_joints.j: the joint is actuated");
  expectThrow(writeText("c11.json", "{" + boxes + ", \"fixed_joints\": {\"k\": 2}}"), "fixed_joints.k: value 2 outside the URDF limits [-1, 1]");
  expectThrow(writeText("c12.json", "{" + boxes + ", \"fixed_joints\": [1]}"), "fixed_joints: expected an object");
  EXPECT_NO_THROW(planner::loadHand(writeText("c13.json", "{" + boxes + ", \"fixed_joints\": {\"k\": 0.5}}")));
  // Nested objects are validated like the top level; angles in degrees are caught.
  expectThrow(writeText("c14.json", "{" + boxes + ", \"tcp_offset\": {\"xzy\": [0, 0, 0.1]}}"),
              "tcp_offset: unknown field \"xzy\"");
  expectThrow(writeText("c15.json", "{" + boxes + ", \"tcp_offset\": {\"rpy\": [0, 0, 180]}}"),
              "tcp_offset.rpy: 180 is outside [-2 pi, 2 pi]: angles are in radians (degrees given?)");
  expectThrow(writeText("c16.json", "{" + boxes + ", \"approach_axis\": [0, 0, 0]}"), "approach_axis: zero vector");
  expectThrow(writeText("c17.json", "{" + boxes + ", \"pregrasp_distance\": 1e300}"), "pregrasp_distance: 1e+300 is out of range");
  // grip_force [N]: positive and finite (JSON has no NaN: the parser refuses it, as everywhere).
  expectThrow(writeText("c19.json", "{" + boxes + ", \"grip_force\": -1}"), "grip_force: -1 is out of range");
  expectThrow(writeText("c20.json", "{" + boxes + ", \"grip_force\": 0}"), "grip_force: 0 is invalid, expected a grip force > 0 [N]");
  expectThrow(writeText("c21.json", "{" + boxes + ", \"grip_force\": \"strong\"}"), "grip_force: expected a number");
  expectThrow(writeText("c22.json", "{" + boxes + ", \"grip_force\": NaN}"), "malformed JSON");
  // A huge but valid direction is normalised without overflow.
  EXPECT_NO_THROW(planner::loadHand(writeText("c18.json", "{" + boxes + ", \"approach_axis\": [0, 0, 1e300], \"closing_axis\": [0, 1e-300, 0]}")));
}

// Hostile URDFs (../shared/reliability): one error line naming the element, never a crash.
// The examples run from a fresh clone: no file under examples/ names ../shared, and the example
// URDF hand (examples/hands/example_gripper.json: primitives and a mesh of its own) loads with
// its files inside the repository and plans force-closure grasps on the bundled mug.
TEST(Hand, ExamplesNeedNothingOutsideTheRepository) {
  int files = 0;
  for (const auto& e : fs::recursive_directory_iterator(kSource + "/examples")) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    EXPECT_EQ(text.str().find("shared/"), std::string::npos) << e.path();
    ++files;
  }
  EXPECT_GE(files, 8);
  const planner::Hand hand = planner::loadHand(kSource + "/examples/hands/example_gripper.json");
  EXPECT_EQ(hand.config().urdf_path.rfind(fs::weakly_canonical(kSource).string(), 0), 0u) << hand.config().urdf_path;
  EXPECT_EQ(hand.rootLink(), "base_link");
  // The TCP 8.5 cm above the palm (tcp_joint), the fingers' mesh pads 8 cm apart when open.
  EXPECT_NEAR((hand.rootPose().translation() - Eigen::Vector3d(0, 0, -0.085)).norm(), 0.0, 1e-15);
  const auto poses = hand.linkPoses(hand.openJoints());
  const int left = hand.linkIndex("left_finger"), right = hand.linkIndex("right_finger");
  ASSERT_EQ(hand.links()[left].shapes.size(), 1u);
  const auto type = hand.links()[left].shapes[0].shape.type();
  EXPECT_TRUE(type == geometry::Shape::Type::Mesh || type == geometry::Shape::Type::Convex);
  EXPECT_NEAR(poses[left].translation().y() - poses[right].translation().y(), 0.08, 1e-15);
  planner::PlanOptions options;
  options.max_candidates = 400;
  options.time_limit = 0;
  options.num_grasps = 3;
  const planner::PlanResult r = planner::planGrasps(hand, geometry::loadMesh(kSource + "/meshes/mug.obj"), options);
  EXPECT_GE(r.grasps.size(), 1u);
  for (const auto& c : r.grasps) EXPECT_TRUE(c.quality.force_closure);
}

// When no output grasp holds the object's weight in every orientation (gravity_margin < 1 for
// all), the plan says so, with the best margin; an object light enough for the same grasps gets
// no such note. The same search (seed, candidates) with only the mass changed.
TEST(Planner, SaysWhenNoGraspHoldsTheWeight) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const geometry::TriangleMesh mug = geometry::loadMesh(kSource + "/meshes/mug.obj");
  planner::PlanOptions options;
  options.max_candidates = 300;
  options.time_limit = 0;
  options.num_grasps = 3;
  options.robust_samples = 0;
  auto weakNote = [](const planner::PlanResult& r) {
    for (const std::string& n : r.notes)
      if (n.find("no output grasp holds the object's weight") != std::string::npos) return n;
    return std::string();
  };
  options.mass = 0.01;
  const planner::PlanResult light = planner::planGrasps(hand, mug, options);
  ASSERT_FALSE(light.grasps.empty());
  double best = 0;
  for (const auto& g : light.grasps) best = std::max(best, g.gravity_margin);
  ASSERT_GE(best, 1.0);
  EXPECT_EQ(weakNote(light), "");
  // A mass that puts the best margin at 0.5.
  options.mass = 0.01 * best / 0.5;
  const planner::PlanResult heavy = planner::planGrasps(hand, mug, options);
  ASSERT_EQ(heavy.grasps.size(), light.grasps.size());
  const std::string note = weakNote(heavy);
  EXPECT_NE(note.find("the best gravity_margin is 0.50"), std::string::npos) << note;
  EXPECT_NE(note.find("grip_force 70 N"), std::string::npos) << note;
}

// README's table of hand-config fields is the parser's: the same fields; a config without a
// *required* field is refused naming it; giving a field its README default explicitly parses to
// the same config as leaving it out (so the table's default is the code's).
TEST(HandConfig, ReadmeTableIsTheParser) {
  std::ifstream in(kSource + "/README.md");
  std::string line;
  bool inside = false;
  std::vector<std::pair<std::string, std::string>> rows;  // field, required/default column
  while (std::getline(in, line)) {
    if (line == "<!-- hand-config-fields -->") inside = true;
    else if (line == "<!-- /hand-config-fields -->") inside = false;
    else if (inside && line.rfind("| `", 0) == 0) {
      const std::size_t a = line.find('`') + 1, b = line.find('`', a);
      const std::size_t c = line.find('|', b) + 1, d = line.find(" | ", c);
      std::string dflt = line.substr(c, d - c);
      dflt.erase(0, dflt.find_first_not_of(' '));
      rows.emplace_back(line.substr(a, b - a), dflt);
    }
  }
  std::vector<std::string> listed;
  for (const auto& r : rows) listed.push_back(r.first);
  std::vector<std::string> fields = planner::handConfigFields();
  std::sort(listed.begin(), listed.end());
  std::sort(fields.begin(), fields.end());
  ASSERT_EQ(listed, fields);

  const std::string urdf = writeText("table_hand.urdf", planner::builtinHandUrdf("parallel-jaw"));
  const nlohmann::json minimal = {{"urdf", urdf},
                                  {"root_link", "palm"},
                                  {"actuated_joints", {{{"name", "left_finger_joint"}, {"open", 0.04}, {"closed", 0.0}}}},
                                  {"contact_links", {"left_finger"}}};
  auto parse = [&](const nlohmann::json& j) {
    std::string xml;
    std::map<std::string, std::string> packages;
    return planner::parseHandConfig(j.dump(), tempDir(), "table.json", xml, packages);
  };
  // Every member of the parsed config, as text (doubles round-trip exactly).
  auto text = [](const planner::HandConfig& c) {
    std::ostringstream o;
    o.precision(17);
    o << c.name << "|" << c.root_link << "|" << c.urdf_path << "|" << c.tcp_link << "|" << c.X_tcplink_tcp.matrix()
      << "|" << c.approach_axis.transpose() << "|" << c.closing_axis.transpose() << "|" << c.mu << "|" << c.max_width
      << "|" << static_cast<int>(c.contact_model) << "|" << c.torsional_friction << "|" << c.grip_force << "|"
      << c.antipodal << "|" << c.standoff_min << "|" << c.standoff_max << "|" << c.pregrasp_distance << "|"
      << c.symmetry.axis.transpose() << "|" << c.symmetry.order;
    for (const auto& a : c.actuated) o << "|" << a.name << " " << a.open << " " << a.closed;
    for (const auto& l : c.contact_links) o << "|" << l;
    for (const auto& d : c.mesh_dirs) o << "|" << d;
    for (const auto& [k, v] : c.fixed_joints) o << "|" << k << "=" << v;
    return o.str();
  };
  const std::string reference = text(parse(minimal));
  int compared = 0;
  for (const auto& [field, dflt] : rows) {
    SCOPED_TRACE(field);
    if (dflt == "required") {
      ASSERT_TRUE(minimal.contains(field));
      nlohmann::json without = minimal;
      without.erase(field);
      try {
        parse(without);
        ADD_FAILURE() << "no exception without " << field;
      } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find(field + ": missing"), std::string::npos) << e.what();
      }
    } else if (dflt.size() > 2 && dflt.front() == '`' && dflt.back() == '`') {
      EXPECT_FALSE(minimal.contains(field));
      nlohmann::json with = minimal;
      with[field] = nlohmann::json::parse(dflt.substr(1, dflt.size() - 2));
      EXPECT_EQ(text(parse(with)), reference) << "README default " << dflt;
      ++compared;
    }
  }
  EXPECT_GE(compared, 15);
}

TEST(Hand, HostileUrdfsAreOneLineErrors) {
  const std::string rel = kSource + "/../shared/reliability";
  if (!fs::exists(rel)) GTEST_SKIP() << "../shared/reliability not found";
  struct Case { std::string dir, needle; };
  const std::vector<Case> cases = {
      {"urdf_self_loop", "link 'tcp' is reached a second time"},
      {"urdf_cycle", "reached a second time"},
      {"more/urdf_self_loop", "reached a second time"},
      {"more/urdf_cycle", "reached a second time"},
      {"more/urdf_deep_xml", "nested deeper than 64 XML levels"},
      {"more/urdf_diamond", "reached a second time"},
      {"more/urdf_limits_reversed", "lower limit 0.04 is above the upper limit 0"},
      {"more/urdf_multiline_stderr", "URDF does not parse"},
      {"more/joint_origin_huge", "origin must be finite and within 100 m"},
      {"more/mimic_multiplier_huge", "mimic multiplier and offset must be finite"},
      {"more/pregrasp_huge", "pregrasp_distance"},
  };
  for (const Case& c : cases) {
    const std::string config = rel + "/" + c.dir + "/hand.json";
    if (!fs::exists(config)) continue;
    const auto r = runCli("plan " + kSource + "/meshes/box.obj --max-candidates 10 --no-progress --hand " + config);
    EXPECT_EQ(r.code, 2) << c.dir << ": " << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << c.dir << ": " << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.dir << ": " << r.err;
    EXPECT_NE(r.err.find(config), std::string::npos) << c.dir << ": " << r.err;
  }
}

TEST(SupportPlane, Parses) {
  auto p = planner::parseSupportPlane("z=0");
  EXPECT_TRUE(p.normal.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_EQ(p.offset, 0.0);
  p = planner::parseSupportPlane("-z=0.1");
  EXPECT_TRUE(p.normal.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_DOUBLE_EQ(p.offset, -0.1);
  p = planner::parseSupportPlane("0,0,2,0.2");
  EXPECT_DOUBLE_EQ(p.offset, 0.1);
  for (const char* bad : {"", "q=0", "z=abc", "z=", "1,2,3", "0,0,0,1", "z=nan"})
    EXPECT_THROW(planner::parseSupportPlane(bad), std::invalid_argument) << bad;
}

// ---------------------------------------------------------------------------------------------
// Evaluator steps: close, read contacts, score
// ---------------------------------------------------------------------------------------------

namespace {

struct Scene {
  geometry::TriangleMesh mesh;
  geometry::ObjectProximity object;
  geometry::MassProperties mass;
  explicit Scene(const geometry::TriangleMesh& m)
      : mesh(m), object(m), mass(geometry::computeMassProperties(m)) {}
};

}  // namespace

// A 6 x 4 x 6 cm box centred in the jaw (TCP frame = object frame): the pads sweep in from
// +-4 cm, stop stop_distance/2 short of the faces at y = +-2 cm, and touch at the centre of the
// pad patch (x = 0, z = -1 cm: the pads span z in [-3.5, 1.5] cm of the TCP frame).
TEST(Evaluator, BoxBetweenTheJawsClosedForm) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const Scene scene(geometry::makeBox({0.06, 0.04, 0.06}));
  planner::EvaluatorOptions options;
  const planner::GraspEvaluator evaluator(hand, scene.object, scene.mass.center_of_mass,
                                          scene.mass.max_radius, options);
  const double half_stop = 0.5 * options.stop_distance;
  for (const double dy : {0.0, 0.005, -0.012}) {  // the box off-centre: the wrist re-centres
    SCOPED_TRACE(dy);
    const Eigen::Isometry3d X_object_tcp(Eigen::Translation3d(0, -dy, 0));
    const planner::ClosedHand closed = evaluator.close(X_object_tcp);
    EXPECT_NEAR(closed.grasp_joints[0], 0.02 + half_stop, 1e-9);
    EXPECT_NEAR(evaluator.jawWidth(closed.grasp_joints), 0.04 + 2 * half_stop, 1e-9);
    EXPECT_TRUE(closed.X_object_tcp.translation().isApprox(Eigen::Vector3d::Zero(), 1e-9) ||
                closed.X_object_tcp.translation().norm() < 1e-9)
        << closed.X_object_tcp.translation().transpose();
    ASSERT_EQ(closed.swept.size(), 2u);
    for (const planner::SweptShape& w : closed.swept) {
      ASSERT_TRUE(w.hit.has_value());
      EXPECT_NEAR(w.gap, half_stop, 1e-9);
    }
    const std::vector<planner::GraspContact> contacts = evaluator.readContacts(closed);
    ASSERT_EQ(contacts.size(), 2u);
    for (const planner::GraspContact& c : contacts) {
      const double side = c.link == "left_finger" ? 1.0 : -1.0;
      EXPECT_TRUE(c.point.isApprox(Eigen::Vector3d(0, side * 0.02, -0.01), 1e-9)) << c.link << " " << c.point.transpose();
      EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d(0, side, 0), 1e-12)) << c.link << " " << c.normal.transpose();
      EXPECT_NEAR(c.gap, half_stop, 1e-9);
      EXPECT_EQ(c.model, quality::ContactModel::Soft);
    }
    const planner::GraspCandidate cand = evaluator.evaluate(X_object_tcp);
    EXPECT_EQ(cand.status, planner::CandidateStatus::ForceClosure);
    EXPECT_GT(cand.score, 0.0);
    EXPECT_EQ(cand.contacts.size(), 2u);
    const auto rescored = evaluator.score(cand.contacts, quality::kEpsilonL1);
    ASSERT_TRUE(rescored.has_value());
    EXPECT_EQ(rescored->epsilon_l1, cand.quality.epsilon_l1);
  }
  // Wider than the jaw: the pads sweep their whole travel into nothing, no contacts.
  const Scene wide(geometry::makeBox({0.06, 0.2, 0.06}));
  const planner::GraspEvaluator wide_evaluator(hand, wide.object, wide.mass.center_of_mass,
                                               wide.mass.max_radius, options);
  EXPECT_EQ(wide_evaluator.evaluate(Eigen::Isometry3d::Identity()).status,
            planner::CandidateStatus::OpenHandCollides);
}

// Contacts merge per rigid body: a pad fixed to a finger (a URDF fixed joint, as the Franka
// hand's fingertip boxes) that touches where the finger does is the same contact, not a second
// one with its own grip force. The built-in jaw with a copy of each finger's box as a fixed pad
// link: the same two contacts (on the fingers, first in link order) and the same scores as the
// jaw; pads at the finger tips, 2 cm from the fingers' patch centres: four contacts.
TEST(Evaluator, ContactsMergePerRigidBody) {
  const Hand jaw = planner::loadHand("parallel-jaw");
  auto withPads = [](const std::string& name, const std::string& origin_z, const std::string& length) {
    std::string urdf = planner::builtinHandUrdf("parallel-jaw");
    std::string pads;
    for (const std::string side : {"left", "right"})
      pads += "<link name='" + side + "_pad'><collision><origin xyz='0 " + (side == "left" ? "0.006 " : "-0.006 ") +
              origin_z + "'/><geometry><box size='0.02 0.012 " + length + "'/></geometry></collision></link>"
              "<joint name='" + side + "_pad_joint' type='fixed'><parent link='" + side + "_finger'/><child link='" +
              side + "_pad'/></joint>";
    urdf.insert(urdf.rfind("</robot>"), pads);
    const nlohmann::json config = {
        {"urdf", writeText(name + ".urdf", urdf)}, {"root_link", "palm"}, {"tcp_link", "tcp"},
        {"approach_axis", {0, 0, 1}}, {"closing_axis", {0, 1, 0}},
        {"actuated_joints", {{{"name", "left_finger_joint"}, {"open", 0.04}, {"closed", 0.0}}}},
        {"contact_links", {"left_finger", "right_finger", "left_pad", "right_pad"}},
        {"mu", 0.5}, {"max_width", 0.08}, {"contact_model", "soft"}, {"torsional_friction", 0.0025},
        {"grip_force", 70}, {"antipodal", true}};
    return planner::loadHand(writeText(name + ".json", config.dump()));
  };
  const Hand coincident = withPads("pads_on_fingers", "0.025", "0.05");
  const Hand at_tips = withPads("pads_at_tips", "0.045", "0.01");
  const Scene scene(geometry::makeBox({0.06, 0.04, 0.06}));
  const planner::EvaluatorOptions options;
  auto evaluator = [&](const Hand& hand) {
    return planner::GraspEvaluator(hand, scene.object, scene.mass.center_of_mass, scene.mass.max_radius, options);
  };
  const planner::GraspEvaluator plain = evaluator(jaw), merged = evaluator(coincident), apart = evaluator(at_tips);
  for (const double dy : {0.0, 0.005, -0.012}) {
    SCOPED_TRACE(dy);
    const Eigen::Isometry3d X_object_tcp(Eigen::Translation3d(0, -dy, 0));
    const planner::GraspCandidate a = plain.evaluate(X_object_tcp), b = merged.evaluate(X_object_tcp);
    ASSERT_EQ(a.status, planner::CandidateStatus::ForceClosure);
    ASSERT_EQ(b.status, planner::CandidateStatus::ForceClosure);
    ASSERT_EQ(b.contacts.size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(b.contacts[i].link, a.contacts[i].link);
      EXPECT_TRUE(b.contacts[i].point.isApprox(a.contacts[i].point, 1e-12)) << b.contacts[i].point.transpose();
    }
    EXPECT_EQ(b.score, a.score);
    const auto scored_a = plain.score(a.contacts, quality::kGravityResistance);
    const auto scored_b = merged.score(b.contacts, quality::kGravityResistance);
    ASSERT_TRUE(scored_a && scored_b);
    EXPECT_EQ(scored_b->gravity_resistance, scored_a->gravity_resistance);
    // Tip pads touch 2 cm from the fingers' patch centres (z = -1 cm and +1 cm): four contacts.
    const planner::GraspCandidate c = apart.evaluate(X_object_tcp);
    ASSERT_EQ(c.contacts.size(), 4u);
    std::set<std::string> links;
    for (const planner::GraspContact& k : c.contacts) links.insert(k.link);
    EXPECT_EQ(links, (std::set<std::string>{"left_finger", "right_finger", "left_pad", "right_pad"}));
  }
}

// reject_inside: a hand shape wholly inside a closed object touches no triangle, so the closed
// hand's collision check passes; the point tested inside each shape catches it. A jaw whose palm
// (a 6 x 20 x 4 cm box, 1 cm below the fingers) sits wholly inside a slab under a 6 x 4 x 6 cm box
// the fingers close on: GraspCollides with reject_inside, force closure without. One point per
// rigid body where a shape holds the others' (pads fixed inside the fingers' boxes: 3 points for
// 5 shapes), one per shape where it does not (pads beyond the finger tips: 5).
TEST(Evaluator, RejectInsideOnePointPerCoveredShape) {
  auto hand = [](const std::string& name, const std::string& pad_z) {
    std::string pads;
    for (const std::string side : {"left", "right"})
      pads += "<link name='" + side + "_pad'><collision><origin xyz='0 " + (side == "left" ? "0.006 " : "-0.006 ") +
              pad_z + "'/><geometry><box size='0.02 0.012 0.01'/></geometry></collision></link>"
              "<joint name='" + side + "_pad_joint' type='fixed'><parent link='" + side + "_finger'/><child link='" +
              side + "_pad'/></joint>";
    const std::string urdf =
        "<robot name='r'><link name='palm'><collision><origin xyz='0 0 0.025'/><geometry><box size='0.06 0.2 0.04'/></geometry></collision></link>"
        "<link name='left_finger'><collision><origin xyz='0 0.006 0.025'/><geometry><box size='0.02 0.012 0.05'/></geometry></collision></link>"
        "<link name='right_finger'><collision><origin xyz='0 -0.006 0.025'/><geometry><box size='0.02 0.012 0.05'/></geometry></collision></link>"
        "<link name='tcp'/>"
        "<joint name='lj' type='prismatic'><parent link='palm'/><child link='left_finger'/><origin xyz='0 0 0.06'/><axis xyz='0 1 0'/>"
        "<limit lower='0' upper='0.04' effort='1' velocity='1'/></joint>"
        "<joint name='rj' type='prismatic'><parent link='palm'/><child link='right_finger'/><origin xyz='0 0 0.06'/><axis xyz='0 -1 0'/>"
        "<limit lower='0' upper='0.04' effort='1' velocity='1'/><mimic joint='lj'/></joint>"
        "<joint name='tj' type='fixed'><parent link='palm'/><child link='tcp'/><origin xyz='0 0 0.095'/></joint>" +
        pads + "</robot>";
    const nlohmann::json config = {
        {"urdf", writeText(name + ".urdf", urdf)}, {"root_link", "palm"}, {"tcp_link", "tcp"},
        {"approach_axis", {0, 0, 1}}, {"closing_axis", {0, 1, 0}},
        {"actuated_joints", {{{"name", "lj"}, {"open", 0.04}, {"closed", 0.0}}}},
        {"contact_links", {"left_finger", "right_finger", "left_pad", "right_pad"}},
        {"mu", 0.5}, {"max_width", 0.08}, {"contact_model", "soft"}, {"torsional_friction", 0.0025}};
    return planner::loadHand(writeText(name + ".json", config.dump()));
  };
  const Hand covered = hand("inside_pads_covered", "0.04"), beyond = hand("inside_pads_beyond", "0.06");
  // TCP frame: palm z in [-0.09, -0.05], fingers z in [-0.035, 0.015]. The slab z in [-0.3, -0.045]
  // holds the palm and stops 1 cm short of the fingers; the box between the fingers z in [-0.03, 0.03].
  geometry::TriangleMesh slab = geometry::makeBox({0.4, 0.6, 0.255});
  slab.vertices.row(2).array() += -0.3 + 0.1275;
  const Scene scene(geometry::concatenate({slab, geometry::makeBox({0.06, 0.04, 0.06})}));
  for (const Hand* h : {&covered, &beyond}) {
    SCOPED_TRACE(h == &covered ? "covered" : "beyond");
    planner::EvaluatorOptions options;
    const planner::GraspEvaluator rejecting(*h, scene.object, scene.mass.center_of_mass, scene.mass.max_radius, options);
    options.reject_inside = false;
    const planner::GraspEvaluator accepting(*h, scene.object, scene.mass.center_of_mass, scene.mass.max_radius, options);
    EXPECT_EQ(rejecting.insideCheckCount(), h == &covered ? 3u : 5u);
    const Eigen::Isometry3d X_object_tcp = Eigen::Isometry3d::Identity();
    EXPECT_EQ(accepting.evaluate(X_object_tcp).status, planner::CandidateStatus::ForceClosure);
    EXPECT_EQ(rejecting.evaluate(X_object_tcp).status, planner::CandidateStatus::GraspCollides);
  }
  // Without the slab the same pose is force closure either way.
  const Scene bare(geometry::makeBox({0.06, 0.04, 0.06}));
  const planner::GraspEvaluator free_hand(covered, bare.object, bare.mass.center_of_mass, bare.mass.max_radius, {});
  EXPECT_EQ(free_hand.evaluate(Eigen::Isometry3d::Identity()).status, planner::CandidateStatus::ForceClosure);
}

// The closed hand's object check skips the shapes a translating finger swept (GraspEvaluator::
// evaluate): they stopped short of their first contact, so each is clear of the object where it
// ends. Checked with the collision test over random open-hand-free poses at the bundled mug, the
// built-in jaw (boxes) and the Franka hand (hull proxies and fingertip boxes, when present).
TEST(Evaluator, SweptShapesEndClearOfTheObject) {
  const Scene scene(geometry::makeMug());
  geometry::SamplingOptions so;  // 1500 surface points
  so.count = 1500;
  so.seed = 5;
  const geometry::SurfaceSamples samples = geometry::sampleSurface(scene.mesh, so);
  std::vector<std::string> hands = {"parallel-jaw"};
  if (fs::exists(kFrankaUrdf)) hands.push_back(kFranka);
  for (const std::string& name : hands) {
    SCOPED_TRACE(name);
    const Hand hand = planner::loadHand(name);
    const planner::EvaluatorOptions options;
    const planner::GraspEvaluator evaluator(hand, scene.object, scene.mass.center_of_mass,
                                            scene.mass.max_radius, options);
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    int closed_on_two = 0, checked = 0;
    for (int i = 0; i < samples.points.cols(); ++i) {
      const Eigen::Vector3d n = samples.normals.col(i);
      // Approach (TCP z) into the surface, a random turn about it, the TCP 0-2 cm inside.
      const Eigen::Vector3d z = -n;
      const Eigen::Vector3d x0 = z.unitOrthogonal();
      const double a = 2 * M_PI * u01(rng);
      const Eigen::Vector3d x = std::cos(a) * x0 + std::sin(a) * z.cross(x0);
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear().col(0) = x;
      X.linear().col(1) = z.cross(x);
      X.linear().col(2) = z;
      X.translation() = samples.points.col(i) + 0.02 * u01(rng) * z;
      if (evaluator.collides(X, hand.openJoints())) continue;
      const planner::ClosedHand closed = evaluator.close(X);
      int hits = 0;
      for (const planner::SweptShape& w : closed.swept) {
        const planner::LinkShape& s = hand.links()[w.link].search_shapes[w.shape];
        const Eigen::Isometry3d Xs = closed.X_object_tcp * closed.X_tcp_link[w.link] * s.X_link_shape;
        EXPECT_FALSE(scene.object.collides(s.shape, Xs)) << i << " " << hand.links()[w.link].name;
        hits += w.hit.has_value();
        ++checked;
      }
      closed_on_two += hits >= 2;
    }
    EXPECT_GT(closed_on_two, 80);  // measured: jaw 138 (276 shapes), Franka 206 (824)
    EXPECT_GT(checked, 200);
  }
}

// The contact normal at an edge of the mesh is the finger's surface normal, not one of the
// faces': a jaw tilted by 0.3 rad over a cylinder's top rim touches the rim (an edge between
// the cap and the side) with one pad's face; that contact's normal is minus the pad's motion,
// not the cap's (0, 0, 1) or the side's horizontal normal. Face-interior contacts keep the
// face normal.
TEST(Evaluator, ContactNormalAtAnEdgeIsTheFingersNormal) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const Scene scene(geometry::makeCylinder(0.03, 0.1, 48));
  planner::EvaluatorOptions options;
  const planner::GraspEvaluator evaluator(hand, scene.object, scene.mass.center_of_mass,
                                          scene.mass.max_radius, options);
  int rim = 0, faces = 0;
  for (const double theta : {0.2, 0.3, 0.4}) {
    Eigen::Matrix3d R0;  // approach -z, closing +x
    R0 << 0, 1, 0, 1, 0, 0, 0, 0, -1;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitY()).toRotationMatrix() * R0;
    const Eigen::Vector3d approach = X.linear() * Eigen::Vector3d::UnitZ();
    X.translation() = Eigen::Vector3d(0, 0.0013, 0.05) + 0.01 * approach;
    const planner::ClosedHand closed = evaluator.close(X);
    for (const planner::GraspContact& c : evaluator.readContacts(closed)) {
      const auto w = std::find_if(closed.swept.begin(), closed.swept.end(), [&](const planner::SweptShape& s) {
        return hand.links()[s.link].name == c.link;
      });
      ASSERT_NE(w, closed.swept.end());
      const double r = c.point.head<2>().norm();
      if (std::abs(c.point.z() - 0.05) < 2e-5 && std::abs(r - 0.03) < 1e-3) {  // on the rim
        ++rim;
        EXPECT_TRUE(c.normal.isApprox(-w->u, 1e-9)) << theta << ": " << c.normal.transpose() << " vs " << -w->u.transpose();
      } else if (r < 0.029) {  // inside the cap
        ++faces;
        EXPECT_TRUE(c.normal.isApprox(Eigen::Vector3d::UnitZ(), 1e-9)) << c.normal.transpose();
      } else {  // on the side, away from the rim
        ++faces;
        EXPECT_NEAR(c.normal.z(), 0.0, 1e-9) << c.point.transpose();
        EXPECT_GT(c.normal.head<2>().dot(c.point.head<2>()), 0.0);
      }
    }
  }
  EXPECT_GE(rim, 3);
  EXPECT_GE(faces, 1);
}

// Rotating fingers close by conservative advancement: every contact gap is within the stop
// distance, none is negative, and each contact's outward normal points away from the centre of
// a convex object ((p - c) . n > 0).
TEST(Evaluator, RotatingFingersStopWithinTheStopDistance) {
  const Hand hand = planner::loadHand("three-finger");
  const Scene scene(geometry::makeSphere(0.04, 3));
  planner::EvaluatorOptions options;
  const planner::GraspEvaluator evaluator(hand, scene.object, scene.mass.center_of_mass,
                                          scene.mass.max_radius, options);
  int with_contacts = 0;
  for (int k = 0; k < 12; ++k) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::AngleAxisd(0.5 * k, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
    X.translation() = X.linear() * Eigen::Vector3d(0.002 * (k % 3), 0, -0.06);  // palm 2 cm below
    const planner::ClosedHand closed = evaluator.close(X);
    const auto contacts = evaluator.readContacts(closed);
    with_contacts += contacts.size() >= 2;
    for (const planner::GraspContact& c : contacts) {
      EXPECT_GE(c.gap, 0.0);
      EXPECT_LE(c.gap, options.stop_distance + 1e-9);
      EXPECT_GT((c.point - scene.mass.center_of_mass).dot(c.normal), 0.0);
    }
  }
  EXPECT_GE(with_contacts, 10);
}

namespace {

// Points of a shape (shape frame) whose convex hull is the shape or, for round shapes, samples of
// its surface in the directions `dirs`: a rigid motion's point speed is convex in the point, so
// its maximum over the shape is at these.
std::vector<Eigen::Vector3d> extremePoints(const geometry::Shape& shape, const std::vector<Eigen::Vector3d>& dirs) {
  std::vector<Eigen::Vector3d> pts;
  switch (shape.type()) {
    case geometry::Shape::Type::Box:
      for (int c = 0; c < 8; ++c)
        pts.push_back(0.5 * shape.boxSize().cwiseProduct(Eigen::Vector3d(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1)));
      break;
    case geometry::Shape::Type::Sphere:
      for (const auto& d : dirs) pts.push_back(shape.radius() * d);
      break;
    case geometry::Shape::Type::Capsule:
      for (const auto& d : dirs)
        pts.push_back(shape.radius() * d + Eigen::Vector3d(0, 0, (d.z() > 0 ? 0.5 : -0.5) * shape.length()));
      break;
    case geometry::Shape::Type::Cylinder:
      for (int i = 0; i < 32; ++i)
        for (double z : {-0.5, 0.5})
          pts.push_back(Eigen::Vector3d(shape.radius() * std::cos(i * 0.19634954084936207),
                                        shape.radius() * std::sin(i * 0.19634954084936207), z * shape.length()));
      break;
    default:
      for (Eigen::Index j = 0; j < shape.triangleMesh()->vertices.cols(); ++j) pts.push_back(shape.triangleMesh()->vertices.col(j));
  }
  return pts;
}

}  // namespace

// The speed bound conservative advancement steps by holds: on random paths (other joints at
// random values within their limits), no extreme point of any shape of a moved link moves faster
// (finite differences of its position) than moverLinkSpeed, for every hand at hand; and for the
// linkage finger, which keeps its orientation, the bound is its pad's arc speed (5 cm x 0.85 rad),
// not the sum over its two joints.
TEST(Evaluator, LinkSpeedBoundsHoldOnRandomPaths) {
  std::vector<std::string> hands = {"parallel-jaw", "three-finger", kLinkage};
  if (fs::exists(kFrankaUrdf)) hands.push_back(kFranka);
  if (fs::exists(kAllegroUrdf)) hands.push_back(kAllegro);
  const Scene scene(geometry::makeSphere(0.04, 2));
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> gauss;
  std::vector<Eigen::Vector3d> dirs;
  for (int i = 0; i < 64; ++i) dirs.push_back(Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized());
  for (const std::string& name : hands) {
    const Hand hand = planner::loadHand(name);
    const planner::GraspEvaluator evaluator(hand, scene.object, scene.mass.center_of_mass, scene.mass.max_radius,
                                            planner::EvaluatorOptions{});
    const Eigen::VectorXd v_open = hand.jointValues(hand.openJoints());
    const Eigen::VectorXd v_closed = hand.jointValues(hand.closedJoints());
    double tightest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < evaluator.moverCount(); ++k) {
      const std::vector<int>& js = evaluator.moverJoints(k);
      for (int trial = 0; trial < 8; ++trial) {
        // The other revolute and prismatic joints anywhere within their limits.
        Eigen::VectorXd v = v_open;
        for (size_t j = 0; j < hand.joints().size(); ++j) {
          const auto& joint = hand.joints()[j];
          if (joint.type != planner::HandJoint::Type::Fixed && joint.upper > joint.lower)
            v[static_cast<Eigen::Index>(j)] = joint.lower + unit(rng) * (joint.upper - joint.lower);
        }
        auto at = [&](double t) {
          Eigen::VectorXd w = v;
          for (int j : js) w[j] = v_open[j] + t * (v_closed[j] - v_open[j]);
          return hand.linkPosesFromJoints(w);
        };
        const double t = unit(rng), h = 1e-6;
        const auto X0 = at(t), X1 = at(t + h);
        for (size_t l = 0; l < hand.links().size(); ++l) {
          const double bound = evaluator.moverLinkSpeed(k, static_cast<int>(l));
          double fastest = 0.0;
          for (const auto& s : hand.links()[l].search_shapes)
            for (const Eigen::Vector3d& p : extremePoints(s.shape, dirs)) {
              const Eigen::Vector3d q = s.X_link_shape * p;
              fastest = std::max(fastest, (X1[l] * q - X0[l] * q).norm() / h);
            }
          if (bound == 0.0) {
            EXPECT_LE(fastest, 1e-6) << name << " mover " << k << " link " << hand.links()[l].name;
            continue;
          }
          EXPECT_LE(fastest, bound * (1 + 1e-4) + 1e-9) << name << " mover " << k << " link " << hand.links()[l].name;
          if (name == kLinkage && hand.links()[l].name == "left_finger") tightest = std::min(tightest, bound);
        }
      }
    }
    if (name == kLinkage) {
      EXPECT_NEAR(tightest, 0.05 * 0.85, 1e-12);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Search
// ---------------------------------------------------------------------------------------------

namespace {

// Distance from p to the surface of `shape` placed at X (0 inside), for the shapes hands use.
double distanceToShape(const geometry::Shape& shape, const Eigen::Isometry3d& X, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = X.inverse() * p;
  switch (shape.type()) {
    case geometry::Shape::Type::Box: return (q.cwiseAbs() - 0.5 * shape.boxSize()).cwiseMax(0.0).norm();
    case geometry::Shape::Type::Sphere: return std::max(0.0, q.norm() - shape.radius());
    case geometry::Shape::Type::Cylinder: {
      const double dr = std::max(0.0, q.head<2>().norm() - shape.radius());
      const double dz = std::max(0.0, std::abs(q.z()) - 0.5 * shape.length());
      return std::hypot(dr, dz);
    }
    default: {
      const geometry::ObjectProximity link(*shape.triangleMesh());
      const auto d = link.distance(geometry::Shape::sphere(1e-7), Eigen::Isometry3d(Eigen::Translation3d(q)));
      return std::max(0.0, d.distance);
    }
  }
}

// Invariants every output grasp must satisfy (documented tolerances in the README).
void checkGrasps(const Hand& hand, const geometry::TriangleMesh& mesh, const planner::PlanResult& result,
                 const planner::PlanOptions& options) {
  const geometry::ObjectProximity object(mesh);
  for (const auto& g : result.grasps) {
    EXPECT_TRUE(g.forceClosure());
    EXPECT_TRUE(g.quality.force_closure);
    EXPECT_GT(g.quality.epsilon_l1, 0.0);
    // No link penetrates the object (penetration depth <= 1e-4 m).
    const auto X = hand.linkPoses(g.grasp_joints);
    for (size_t l = 0; l < hand.links().size(); ++l)
      for (const auto& s : hand.links()[l].shapes) {
        const auto pen = object.penetration(s.shape, g.X_object_tcp * X[l] * s.X_link_shape);
        EXPECT_LE(pen.colliding ? pen.depth : 0.0, 1e-4) << hand.links()[l].name;
        if (result.support_plane) {
          EXPECT_GE(-geometry::support(s.shape, g.X_object_tcp * X[l] * s.X_link_shape,
                                       -result.support_plane->normal),
                    result.support_plane->offset - options.evaluator.penetration_tolerance);
        }
      }
    // The approach: inside the cone when there is one; the open hand from the pre-grasp to the
    // grasp above the support plane (its lowest point moves linearly: the ends decide).
    const Eigen::Vector3d approach = g.X_object_tcp.linear() * hand.config().approach_axis;
    if (options.approach_cone) {
      EXPECT_TRUE(options.approach_cone->contains(approach)) << approach.transpose();
    }
    if (result.support_plane)
      for (const double s : {0.0, 1.0}) {
        const Eigen::Isometry3d X_pre = Eigen::Translation3d(-s * hand.config().pregrasp_distance * approach) * g.X_object_tcp;
        const auto Xo = hand.linkPoses(g.pregrasp_joints);
        for (size_t l = 0; l < hand.links().size(); ++l)
          for (const auto& sh : hand.links()[l].shapes)
            EXPECT_GE(-geometry::support(sh.shape, X_pre * Xo[l] * sh.X_link_shape, -result.support_plane->normal),
                      result.support_plane->offset - options.evaluator.penetration_tolerance)
                << hand.links()[l].name << " at approach fraction " << s;
      }
    EXPECT_NEAR(g.retreat_direction.norm(), 1.0, 1e-12);
    // Contacts lie on the mesh surface (within 1e-6 m) and within the contact tolerance of
    // their finger.
    for (const auto& c : g.contacts) {
      const auto d = object.distance(geometry::Shape::sphere(1e-7), Eigen::Isometry3d(Eigen::Translation3d(c.point)));
      EXPECT_LE(std::abs(d.distance), 1e-6);
      EXPECT_NEAR(c.normal.norm(), 1.0, 1e-9);
      const int l = hand.linkIndex(c.link);
      ASSERT_GE(l, 0) << c.link;
      double to_finger = std::numeric_limits<double>::infinity();
      for (const auto& s : hand.links()[l].shapes)
        to_finger = std::min(to_finger, distanceToShape(s.shape, g.X_object_tcp * X[l] * s.X_link_shape, c.point));
      EXPECT_LE(to_finger, options.evaluator.contact_tolerance + 1e-6) << c.link << " " << c.point.transpose();
    }
    // Re-scoring the contacts reproduces the metrics.
    quality::QualityOptions qo;
    qo.metrics = g.quality.computed;
    const auto r = quality::evaluate(planner::toQualityContacts(g.contacts), result.wrench_options, qo);
    EXPECT_EQ(r.force_closure, g.quality.force_closure);
    EXPECT_NEAR(r.epsilon_l1, g.quality.epsilon_l1, 1e-12);
    EXPECT_NEAR(r.volume_l1, g.quality.volume_l1, 1e-12);
  }
  // Distinct, under the distance that knows the hand's symmetry.
  for (size_t i = 0; i < result.grasps.size(); ++i)
    for (size_t j = i + 1; j < result.grasps.size(); ++j)
      EXPECT_GE(planner::poseDistance(result.grasps[i].X_object_tcp, result.grasps[j].X_object_tcp,
                                      options.rotation_weight, hand.config().symmetry),
                options.min_pose_distance - 1e-12);
  // Ranked: by the robust probability of holding gravity, then the score (robust_pool), else
  // by the score.
  const bool robust_rank = options.robust_samples > 0 && options.robust_pool > 0;
  for (size_t i = 1; i < result.grasps.size(); ++i) {
    const auto& a = result.grasps[i - 1];
    const auto& b = result.grasps[i];
    if (robust_rank) {
      ASSERT_TRUE(a.robust && b.robust);
      EXPECT_GE(a.robust->p_gravity_margin, b.robust->p_gravity_margin);
      if (a.robust->p_gravity_margin == b.robust->p_gravity_margin) {
        EXPECT_GE(a.score, b.score);
      }
    } else {
      EXPECT_GE(a.score, b.score);
    }
  }
}

geometry::TriangleMesh bundled(const std::string& name) {
  return geometry::loadMesh(kSource + "/meshes/" + name);
}

}  // namespace

TEST(Plan, ParallelJawOnBundledMeshes) {
  const Hand hand = planner::loadHand("parallel-jaw");
  for (const char* name : {"box.obj", "cylinder.obj", "sphere.obj", "mug.obj"}) {
    const auto mesh = bundled(name);
    const auto options = quickOptions(2000);
    const auto result = planner::planGrasps(hand, mesh, options);
    EXPECT_GE(result.grasps.size(), 3u) << name;
    checkGrasps(hand, mesh, result, options);
    for (const auto& g : result.grasps) {
      EXPECT_GE(g.width, 0.0);
      EXPECT_LE(g.width, 0.08);
      EXPECT_EQ(g.contacts.size(), 2u);
    }
  }
}

TEST(Plan, ThreeFingerOnBundledMeshes) {
  const Hand hand = planner::loadHand("three-finger");
  for (const char* name : {"cylinder.obj", "sphere.obj"}) {
    const auto mesh = bundled(name);
    const auto options = quickOptions(1500);
    const auto result = planner::planGrasps(hand, mesh, options);
    EXPECT_GE(result.grasps.size(), 1u) << name;
    checkGrasps(hand, mesh, result, options);
  }
  // The mug on a table: fingertips under the rim and along the flat base, where a patch-centre
  // ray from a cylinder's centre used to land centimetres off the finger.
  const auto mug = bundled("mug.obj");
  for (const std::uint64_t seed : {1, 2, 3}) {
    auto options = quickOptions(400);
    options.seed = seed;
    options.num_grasps = 10;
    options.evaluator.support_plane = planner::parseSupportPlane("z=0");
    const auto result = planner::planGrasps(hand, mug, options);
    EXPECT_GE(result.grasps.size(), 1u);
    checkGrasps(hand, mug, result, options);
  }
}

TEST(Plan, FrankaHandFindsGrasps) {
  if (!fs::exists(kFrankaUrdf)) GTEST_SKIP() << "shared Franka hand not present";
  const Hand hand = planner::loadHand(kFranka);
  const auto mesh = bundled("cylinder.obj");
  const auto options = quickOptions(1000);
  const auto result = planner::planGrasps(hand, mesh, options);
  EXPECT_GE(result.grasps.size(), 3u);
  checkGrasps(hand, mesh, result, options);
  // A finger's body and its fingertip box (a fixed joint) are one rigid body: their contacts
  // share the grip force. The payload is that of the contacts grouped by body, at most the
  // ungrouped one (each contact at the full grip force), and lower where a finger touches twice.
  const int left = hand.linkIndex("panda_leftfinger"), right = hand.linkIndex("panda_rightfinger");
  int shared = 0;
  for (const planner::GraspCandidate& g : result.grasps) {
    std::map<int, int> per_body;
    for (const planner::GraspContact& c : g.contacts) {
      const bool left_side = c.link.rfind("panda_leftfinger", 0) == 0;
      EXPECT_EQ(c.body, left_side ? left : right) << c.link;
      ++per_body[c.body];
    }
    std::vector<quality::Contact> qc = planner::toQualityContacts(g.contacts);
    for (quality::Contact& c : qc) c.max_normal_force = hand.config().grip_force;
    quality::QualityOptions qo;
    qo.metrics = quality::kGravityResistance;
    qo.explicit_metrics = true;
    const double grouped = quality::evaluate(qc, result.wrench_options, qo).gravity_resistance;
    for (quality::Contact& c : qc) c.force_group = -1;
    const double each = quality::evaluate(qc, result.wrench_options, qo).gravity_resistance;
    EXPECT_NEAR(g.quality.gravity_resistance, grouped, 1e-9 * grouped);
    EXPECT_NEAR(g.payload_kg, grouped / 9.81, 1e-6 * grouped);
    EXPECT_LE(grouped, each * (1 + 1e-9));
    const bool twice = std::any_of(per_body.begin(), per_body.end(), [](const auto& b) { return b.second > 1; });
    if (twice && grouped < each * (1 - 1e-6)) ++shared;
  }
  EXPECT_GE(shared, 1) << "no grasp where a finger touching twice shares its grip force";
}

TEST(Plan, AllegroHandFindsGrasps) {
  const std::string ball = kSource + "/../shared/meshes/ycb-like/056_tennis_ball/collision_vhacd.obj";
  if (!fs::exists(kAllegroUrdf) || !fs::exists(ball)) GTEST_SKIP() << "shared Allegro hand or tennis ball not present";
  const Hand hand = planner::loadHand(kAllegro);
  const auto mesh = geometry::loadMesh(ball);
  auto options = quickOptions(64);
  // Free-floating: the test is about the hand model. Its big fingers reach below the table of
  // the ball in most of the 64 candidates (~40 candidates/s: a larger budget costs seconds).
  options.table_up.reset();
  const auto result = planner::planGrasps(hand, mesh, options);
  EXPECT_GE(result.grasps.size(), sanitized() ? 1u : 5u);
  checkGrasps(hand, mesh, result, options);
}

// Each side closes until its pad touches: both pads in contact; same grasps with 1 and 2 threads.
TEST(Plan, LinkageGripperFindsGraspsOnTheTable) {
  const Hand hand = planner::loadHand(kLinkage);
  for (const char* name : {"cylinder.obj", "box.obj", "mug.obj"}) {
    const auto mesh = bundled(name);
    auto options = quickOptions(1000);
    const auto result = planner::planGrasps(hand, mesh, options);
    EXPECT_GE(result.grasps.size(), 3u) << name;
    checkGrasps(hand, mesh, result, options);
    for (const auto& g : result.grasps) {  // both pads touch (a pad may touch twice: a mug's rim)
      std::set<std::string> links;
      for (const auto& c : g.contacts) links.insert(c.link);
      EXPECT_EQ(links, (std::set<std::string>{"left_finger", "right_finger"})) << name;
    }
    options.threads = 2;
    const auto two = planner::planGrasps(hand, mesh, options);
    ASSERT_EQ(two.grasps.size(), result.grasps.size()) << name;
    for (size_t i = 0; i < two.grasps.size(); ++i) {
      EXPECT_TRUE(two.grasps[i].X_object_tcp.isApprox(result.grasps[i].X_object_tcp, 0.0)) << name << " " << i;
      EXPECT_EQ(two.grasps[i].score, result.grasps[i].score) << name << " " << i;
    }
  }
}

namespace {

// A shared-hand config from tests/hands with its paths made absolute and `collision_proxy` set,
// written to the test folder.
std::string handConfigWithProxy(const std::string& config, const std::string& proxy) {
  std::ifstream in(config);
  nlohmann::json j = nlohmann::json::parse(in);
  const fs::path dir = fs::path(config).parent_path();
  auto absolute = [&](const std::string& p) { return fs::weakly_canonical(dir / p).string(); };
  j["urdf"] = absolute(j["urdf"].get<std::string>());
  if (j.contains("package_dirs"))
    for (auto& [k, v] : j["package_dirs"].items()) v = absolute(v.get<std::string>());
  if (j.contains("mesh_dirs"))
    for (auto& v : j["mesh_dirs"]) v = absolute(v.get<std::string>());
  j["collision_proxy"] = proxy;
  return writeText(fs::path(config).stem().string() + "_" + proxy + ".json", j.dump(2));
}

}  // namespace

// Every proxy contains its mesh: its support function is at least the mesh's in 400 seeded
// random directions (for convex proxies that is containment of the mesh's hull), for each link
// of the Franka and Allegro hands; "none" keeps the meshes.
TEST(Hand, MeshProxiesContainTheirMeshes) {
  if (!fs::exists(kFrankaUrdf) || !fs::exists(kAllegroUrdf)) GTEST_SKIP() << "shared hands not present";
  Rng rng(5);
  std::vector<Eigen::Vector3d> dirs;
  for (int k = 0; k < 400; ++k) dirs.push_back(Eigen::Vector3d(rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized());
  for (const std::string& config : {kFranka, kAllegro})
    for (const std::string proxy : {"hull", "none"}) {
      const Hand hand = planner::loadHand(handConfigWithProxy(config, proxy));
      EXPECT_EQ(planner::toString(hand.config().collision_proxy), proxy);
      EXPECT_EQ(hand.hasProxies(), proxy != "none") << config;
      int meshes = 0;
      for (const planner::HandLink& link : hand.links()) {
        ASSERT_EQ(link.search_shapes.size(), link.shapes.size()) << link.name;
        for (size_t k = 0; k < link.shapes.size(); ++k) {
          const planner::LinkShape& exact = link.shapes[k];
          const planner::LinkShape& search = link.search_shapes[k];
          if (exact.shape.type() != geometry::Shape::Type::Mesh) continue;
          ++meshes;
          const auto expected = proxy == "hull" ? geometry::Shape::Type::Convex : geometry::Shape::Type::Mesh;
          EXPECT_EQ(search.shape.type(), expected) << link.name;
          const Eigen::Matrix3Xd V = exact.X_link_shape * exact.shape.triangleMesh()->vertices;
          for (const Eigen::Vector3d& d : dirs)
            ASSERT_GE(geometry::support(search.shape, search.X_link_shape, d), (d.transpose() * V).maxCoeff() - 1e-9)
                << link.name << " (" << proxy << ") along " << d.transpose();
        }
      }
      EXPECT_GE(meshes, 3) << config;
    }
  try {
    planner::loadHand(handConfigWithProxy(kFranka, "spheres"));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("collision_proxy: 'spheres' is unknown, expected \"hull\" or \"none\""),
              std::string::npos) << e.what();
  }
}

// The search closes proxies; what a plan returns is the meshes' own grasp: closing the meshes
// again from a returned pose gives force closure and its contacts within the contact tolerance
// (not exactly: the jaw re-centres from a shifted start, a mesh finger's sweep stops anywhere
// within its tolerance, and a flat pad's nearest point may move within the touching patch;
// 0.23 mm seen), and the hulls, closed at that pose, give the same contacts within the contact
// tolerance. Franka hand, on the table.
TEST(Plan, MeshHandGraspsAreClosedOnTheMeshes) {
  if (!fs::exists(kFrankaUrdf)) GTEST_SKIP() << "shared Franka hand not present";
  const auto mesh = bundled("mug.obj");
  const Scene scene(mesh);
  {
    const std::string proxy = "hull";  // the default
    const Hand hand = planner::loadHand(kFranka);
    ASSERT_TRUE(hand.hasProxies());
    auto options = quickOptions(1000);
    options.num_grasps = 10;
    const auto result = planner::planGrasps(hand, mesh, options);
    ASSERT_GE(result.grasps.size(), 3u) << proxy;
    checkGrasps(hand, mesh, result, options);
    planner::EvaluatorOptions eo = options.evaluator;
    eo.support_plane = result.support_plane;
    eo.exact_shapes = true;
    const planner::GraspEvaluator exact(hand, scene.object, scene.mass.center_of_mass, scene.mass.max_radius, eo);
    eo.exact_shapes = false;
    const planner::GraspEvaluator fast(hand, scene.object, scene.mass.center_of_mass, scene.mass.max_radius, eo);
    int agree = 0;
    for (const auto& g : result.grasps) {
      const auto e = exact.evaluate(g.X_object_tcp, true);
      ASSERT_TRUE(e.forceClosure()) << proxy;
      ASSERT_EQ(e.contacts.size(), g.contacts.size()) << proxy;
      for (size_t i = 0; i < g.contacts.size(); ++i)
        EXPECT_LE((e.contacts[i].point - g.contacts[i].point).norm(), options.evaluator.contact_tolerance) << proxy;
      const auto f = fast.evaluate(g.X_object_tcp, true);
      bool same = f.forceClosure() && f.contacts.size() == g.contacts.size();
      for (size_t i = 0; same && i < g.contacts.size(); ++i)
        same = (f.contacts[i].point - g.contacts[i].point).norm() <= options.evaluator.contact_tolerance;
      agree += same;
    }
    std::printf("%s proxies: %d of %zu returned grasps closed on the proxies give the same contacts (1 mm)\n",
                proxy.c_str(), agree, result.grasps.size());
    EXPECT_GE(agree, static_cast<int>(result.grasps.size()) * 8 / 10) << proxy;
  }
}

// Ranking by holding under noise is a re-ordering of the metric's longer list: with robust_pool
// 3 and 6 grasps, the output is the first 6 of the metric's 18 (each with the same robust trials:
// they are seeded by the position in that list) ordered by p_gravity_margin, then the score.
TEST(Plan, RobustPoolReordersTheMetricsLongerList) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("mug.obj");
  auto options = quickOptions(1500);
  options.max_candidates = 1500;  // also sanitized: 18 distinct grasps needed
  options.robust_samples = 12;
  options.robust_pool = 0;
  options.num_grasps = 18;
  options.min_pose_distance = 0.01;
  const auto by_metric = planner::planGrasps(hand, mesh, options);
  ASSERT_EQ(by_metric.grasps.size(), 18u);
  options.robust_pool = 3;
  options.num_grasps = 6;
  const auto robust = planner::planGrasps(hand, mesh, options);
  ASSERT_EQ(robust.grasps.size(), 6u);
  checkGrasps(hand, mesh, robust, options);
  std::vector<planner::GraspCandidate> expected = by_metric.grasps;
  std::stable_sort(expected.begin(), expected.end(), [](const auto& a, const auto& b) {
    return a.robust->p_gravity_margin != b.robust->p_gravity_margin ? a.robust->p_gravity_margin > b.robust->p_gravity_margin
                                                                   : a.score > b.score;
  });
  for (size_t i = 0; i < robust.grasps.size(); ++i) {
    EXPECT_TRUE(robust.grasps[i].X_object_tcp.isApprox(expected[i].X_object_tcp, 1e-12)) << i;
    EXPECT_EQ(robust.grasps[i].robust->p_gravity_margin, expected[i].robust->p_gravity_margin) << i;
    EXPECT_EQ(robust.grasps[i].score, expected[i].score) << i;
  }
  // Not the metric's own order (else the test shows nothing): some grasp moved up.
  bool moved = false;
  for (size_t i = 0; i < robust.grasps.size(); ++i)
    moved = moved || !robust.grasps[i].X_object_tcp.isApprox(by_metric.grasps[i].X_object_tcp, 1e-12);
  EXPECT_TRUE(moved);
}

TEST(Plan, SupportPlaneKeepsHandAbove) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("bottle.obj");  // base on z = 0
  auto options = quickOptions(2000);
  options.evaluator.support_plane = planner::parseSupportPlane("z=0");
  const auto result = planner::planGrasps(hand, mesh, options);
  EXPECT_GE(result.grasps.size(), 3u);
  checkGrasps(hand, mesh, result, options);
}

TEST(Plan, SameSeedSameOutputAcrossThreadCounts) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("mug.obj");
  auto options = quickOptions(1200);
  options.num_grasps = 8;
  auto strip = [](std::string json) {
    auto j = nlohmann::json::parse(json);
    return j["grasps"].dump();
  };
  io::PlanInputs info;
  const auto a = planner::planGrasps(hand, mesh, options);
  const auto b = planner::planGrasps(hand, mesh, options);
  options.threads = 2;
  const auto c = planner::planGrasps(hand, mesh, options);
  options.threads = 1;
  options.seed = 4;
  const auto d = planner::planGrasps(hand, mesh, options);
  const std::string ja = strip(io::toJson(io::fromPlan(hand, options, a, info)));
  EXPECT_FALSE(a.grasps.empty());
  EXPECT_EQ(ja, strip(io::toJson(io::fromPlan(hand, options, b, info))));
  EXPECT_EQ(ja, strip(io::toJson(io::fromPlan(hand, options, c, info))));
  EXPECT_EQ(a.candidates_evaluated, c.candidates_evaluated);
  EXPECT_EQ(a.force_closure_count, c.force_closure_count);
  EXPECT_NE(ja, strip(io::toJson(io::fromPlan(hand, options, d, info))));
}

TEST(Plan, TooLargeObjectFindsNothing) {
  const Hand hand = planner::loadHand("parallel-jaw");
  geometry::LoadOptions load;
  load.scale = 10.0;  // 0.5 x 0.4 x 1 m box, the jaw opens 8 cm
  const auto mesh = geometry::loadMesh(kSource + "/meshes/box.obj", load);
  const auto result = planner::planGrasps(hand, mesh, quickOptions(500));
  EXPECT_TRUE(result.grasps.empty());
  EXPECT_EQ(result.force_closure_count, 0);
}

// Every YCB-like object of ../shared (the mesh `graspsynth bench` picks: collision_vhacd.obj,
// the mug's mug_collision.obj in cm), each resting on the default table in its file's pose: the
// parallel jaw finds >= 10 distinct force-closure grasps on every object that fits it. The budget
// is a candidate count, so the test is deterministic: 5000 (the `plan` default, 0.1-0.3 s here)
// but 20000 for the mug and the scissors, where the table leaves few poses (the scissors lie
// flat, 1.8 cm thick: only top-down pinches fit between the fingertips and the table; 66
// force-closure candidates in 5000, 3875 in 20000; the mug: 174 and 1250). The three-finger hand
// (>= 5 grasps in 400 candidates) is planned free-floating (no table): its open fingers span a
// 16 cm circle 9.5 cm ahead of the palm, and on the table no pose clear of it reaches the five
// objects that lie flat (banana, strawberry, scissors, hammer, clamp: none in 2000 candidates
// either; README). Timing itself is measured in the benchmarks, not asserted here.
namespace {

const char* const kYcbObjects[] = {
    "001_chips_can",  "002_master_chef_can", "003_cracker_box", "005_tomato_soup_can",
    "006_mustard_bottle", "009_gelatin_box", "010_potted_meat_can", "011_banana",
    "012_strawberry", "016_pear", "025_mug", "035_power_drill", "037_scissors", "048_hammer",
    "050_medium_clamp", "056_tennis_ball", "061_foam_brick"};

// Smallest extent of the vertices over 4000 directions (Fibonacci sphere): an upper bound on
// the object's minimum width, good to a fraction of a millimetre at these sizes.
double minimumWidth(const geometry::TriangleMesh& mesh) {
  double best = std::numeric_limits<double>::infinity();
  const int n = 4000;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (i + 0.5) / n, r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
    const Eigen::VectorXd proj = mesh.vertices.transpose() * d;
    best = std::min(best, proj.maxCoeff() - proj.minCoeff());
  }
  return best;
}

class YcbObject : public ::testing::TestWithParam<const char*> {
 protected:
  void plan(const std::string& hand_name, long candidates, size_t want, bool on_table) {
    const std::string dir = kSource + "/../shared/meshes/ycb-like";
    if (!fs::exists(dir)) GTEST_SKIP() << "shared YCB meshes not present: " << dir;
    // Under the sanitizers (~10x slower) a quarter of the objects.
    const auto index = std::find_if(std::begin(kYcbObjects), std::end(kYcbObjects),
                                    [&](const char* n) { return std::string(n) == GetParam(); }) -
                       std::begin(kYcbObjects);
    if (sanitized() && index % 4 != 0) GTEST_SKIP() << "sanitized run: every 4th object";
    const auto meshes = bench::collectMeshes(dir, "m,025_mug=cm");
    const auto it = std::find_if(meshes.begin(), meshes.end(),
                                 [&](const auto& m) { return m.name == GetParam(); });
    ASSERT_NE(it, meshes.end()) << GetParam();
    geometry::LoadOptions load;
    load.units = it->units;
    const auto mesh = geometry::loadMesh(it->path, load);
    const Hand hand = planner::loadHand(hand_name);
    planner::PlanOptions options;
    options.num_grasps = static_cast<int>(want);
    options.time_limit = 0;
    options.max_candidates = candidates;
    options.seed = 11;
    if (!on_table) options.table_up.reset();
    const auto result = planner::planGrasps(hand, mesh, options);
    const double width = minimumWidth(mesh);
    if (hand.config().max_width > 0 && std::string(GetParam()) == "002_master_chef_can") {
      // The one object that does not fit the jaw: a convex can wider than the 8 cm opening in
      // every direction, so nothing can be found.
      EXPECT_GT(width, hand.config().max_width);
      EXPECT_TRUE(result.grasps.empty()) << GetParam() << " is " << width << " m wide";
      return;
    }
    EXPECT_GE(result.grasps.size(), want)
        << GetParam() << " (" << width << " m wide): " << result.force_closure_count
        << " force-closure of " << result.candidates_evaluated << " candidates";
    checkGrasps(hand, mesh, result, options);
  }
};

}  // namespace

TEST_P(YcbObject, ParallelJawTenGraspsOnTheTable) {
  const std::string name = GetParam();
  plan("parallel-jaw", name == "025_mug" || name == "037_scissors" ? 20000 : 5000, 10, true);
}
TEST_P(YcbObject, ThreeFingerFiveGraspsFreeFloating) { plan("three-finger", 400, 5, false); }
TEST_P(YcbObject, LinkageGripperFiveGraspsFreeFloating) { plan(kLinkage, 600, 5, false); }

INSTANTIATE_TEST_SUITE_P(Shared, YcbObject, ::testing::ValuesIn(kYcbObjects),
                         [](const ::testing::TestParamInfo<const char*>& info) {
                           return std::string(info.param);
                         });

// ---------------------------------------------------------------------------------------------
// CLI
// ---------------------------------------------------------------------------------------------

TEST(PlanCli, JsonSchemaAndRescoringThroughQualityCommand) {
  const std::string out = tempDir() + "/grasps.json";
  const auto r = runCli("plan " + kSource + "/meshes/cylinder.obj --hand parallel-jaw --time-limit 0 "
                        "--max-candidates 600 --num-grasps 3 --seed 5 --out " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.out.empty());
  const auto doc = nlohmann::json::parse(slurp(out));
  EXPECT_EQ(doc["schema"], "graspsynth.grasps/1");
  for (const char* key : {"units", "conventions", "object", "hand", "run", "grasps"}) EXPECT_TRUE(doc.contains(key)) << key;
  for (const char* key : {"file", "units", "center_of_mass", "max_radius"}) EXPECT_TRUE(doc["object"].contains(key)) << key;
  for (const char* key : {"name", "tcp_link", "joint_names"}) EXPECT_TRUE(doc["hand"].contains(key)) << key;
  for (const char* key : {"seed", "time_s", "candidates_evaluated", "force_closure_rate"}) EXPECT_TRUE(doc["run"].contains(key)) << key;
  ASSERT_FALSE(doc["grasps"].empty());
  for (const auto& g : doc["grasps"]) {
    for (const char* key : {"rank", "score", "quality", "X_object_tcp", "position", "quat_xyzw",
                            "pregrasp_joints", "grasp_joints", "approach", "retreat", "width", "contacts"})
      EXPECT_TRUE(g.contains(key)) << key;
    for (const char* key : {"mu", "cone_edges", "torque_reference", "torque_scale", "epsilon_l1", "force_closure"})
      EXPECT_TRUE(g["quality"].contains(key)) << key;
    for (const auto& c : g["contacts"])
      for (const char* key : {"link", "point", "normal", "mu", "model", "torsional_friction"})
        EXPECT_TRUE(c.contains(key)) << key;
    // Rebuild the quality input from the documented mapping and score it with the CLI.
    nlohmann::json in;
    in["contacts"] = nlohmann::json::array();
    for (const auto& c : g["contacts"])
      in["contacts"].push_back({{"point", c["point"]}, {"normal", c["normal"]}, {"mu", c["mu"]},
                                {"model", c["model"]}, {"torsional_friction", c["torsional_friction"]}});
    in["mu"] = g["quality"]["mu"];
    in["cone_edges"] = g["quality"]["cone_edges"];
    in["torque_reference"] = g["quality"]["torque_reference"];
    in["torque_scale"] = g["quality"]["torque_scale"];
    const std::string qfile = writeText("quality_in.json", in.dump());
    const auto q = runCli("quality " + qfile);
    ASSERT_EQ(q.code, 0) << q.err;
    const auto qo = nlohmann::json::parse(q.out);
    for (const char* m : {"force_closure", "epsilon_l1", "epsilon_linf", "volume_l1", "isotropy",
                          "sigma_min", "det_ggt", "epsilon_sampled"}) {
      ASSERT_TRUE(qo.contains(m)) << m;
      if (qo[m].is_boolean()) {
        EXPECT_EQ(qo[m], g["quality"][m]) << m;
      } else {
        EXPECT_NEAR(qo[m].get<double>(), g["quality"][m].get<double>(), 1e-9 * (1 + std::abs(qo[m].get<double>()))) << m;
      }
    }
    // The ready-made quality_input gives the same, gravity_resistance (it carries each contact's
    // max_normal_force = the hand's grip_force) included.
    const auto q2 = runCli("quality " + writeText("quality_in2.json", g["quality_input"].dump()));
    ASSERT_EQ(q2.code, 0) << q2.err;
    const auto qo2 = nlohmann::json::parse(q2.out);
    EXPECT_NEAR(qo2["epsilon_l1"].get<double>(), g["quality"]["epsilon_l1"].get<double>(), 1e-12);
    EXPECT_NEAR(qo2["gravity_resistance"].get<double>(), g["quality"]["gravity_resistance"].get<double>(),
                1e-9 * g["quality"]["gravity_resistance"].get<double>());
    // The default ranking metric is gravity_resistance [N] at the hand's grip force.
    EXPECT_EQ(g["score"].get<double>(), g["quality"]["gravity_resistance"].get<double>());
  }
  EXPECT_EQ(doc["run"]["metric"], "gravity_resistance");
  EXPECT_EQ(doc["run"]["robust_pool"], 0);
  for (std::size_t i = 1; i < doc["grasps"].size(); ++i)
    EXPECT_GE(doc["grasps"][i - 1]["score"].get<double>(), doc["grasps"][i]["score"].get<double>());
  // epsilon_l1 stays available.
  const auto e = runCli("plan " + kSource + "/meshes/cylinder.obj --time-limit 0 --max-candidates 600 "
                        "--num-grasps 3 --seed 5 --metric epsilon_l1 --robust-samples 0");
  ASSERT_EQ(e.code, 0) << e.err;
  const auto edoc = nlohmann::json::parse(e.out);
  EXPECT_EQ(edoc["run"]["metric"], "epsilon_l1");
  for (const auto& g : edoc["grasps"]) EXPECT_EQ(g["score"].get<double>(), g["quality"]["epsilon_l1"].get<double>());
}

TEST(PlanCli, TableFormat) {
  const auto r = runCli("plan " + kSource + "/meshes/box.obj --time-limit 0 --max-candidates 300 --format table");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("rank"), std::string::npos);
}

TEST(PlanCli, BadInputsExitTwoWithOneLine) {
  const std::string box = kSource + "/meshes/box.obj";
  const std::string garbage = writeText("garbage.obj", "this is not a mesh\n\x01\x02\x03");
  const std::string broken = writeText("broken_hand.json", "{\"root_link\": ");
  for (const std::string& args : std::vector<std::string>{
        "plan " + box + " --hand no-such-hand", "plan " + box + " --hand " + broken,
        "plan " + garbage, "plan /no/such/mesh.obj", "plan " + box + " --support-plane q=1",
        "plan " + box + " --support-plane z=abc", "plan " + box + " --metric nope",
        "plan " + box + " --threads 0", "plan " + box + " --units furlongs"}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("error"), std::string::npos) << r.err;
  }
  const auto units = runCli("plan " + box + " --units furlongs");
  EXPECT_EQ(units.err, "graspsynth: error: --units: expected m, cm or mm, got 'furlongs'\n");
  const auto scale = runCli("plan " + box + " --scale 0");
  EXPECT_EQ(scale.code, 2);
  EXPECT_EQ(scale.err.rfind("graspsynth: error: --scale: expected a finite number > 0", 0), 0u) << scale.err;
}

// Every option at and beyond its bounds, with 1 and 2 threads: exit 2, one line naming the flag
// (issue: `--cone-edges 300 --threads 2` used to abort from inside a worker thread).
TEST(PlanCli, OptionsBeyondTheirBoundsExitTwoNamingTheFlag) {
  const std::string box = kSource + "/meshes/box.obj --max-candidates 64 --time-limit 0 --no-progress";
  struct Case { std::string args, flag; };
  const std::vector<Case> cases = {
      {"--cone-edges 300", "--cone-edges"}, {"--cone-edges 2", "--cone-edges"},
      {"--cone-edges -1", "--cone-edges"}, {"--num-grasps 0", "--num-grasps"},
      {"--num-grasps 100001", "--num-grasps"}, {"--max-candidates 0", "--max-candidates"},
      {"--max-candidates -7", "--max-candidates"},
      {"--max-candidates 9223372036854775807", "--max-candidates"},
      {"--max-candidates 99999999999999999999", "--max-candidates"},
      {"--time-limit nan", "--time-limit"}, {"--time-limit inf", "--time-limit"},
      {"--time-limit 1e300", "--time-limit"}, {"--min-distance -0.1", "--min-distance"},
      {"--min-distance nan", "--min-distance"}, {"--threads 257", "--threads"},
      {"--scale -1", "--scale"}, {"--scale nan", "--scale"}, {"--metric task_resistance", "--metric"},
      {"--metric epsilon_l1,isotropy", "--metric"}, {"--output-metrics nope", "--output-metrics"},
      {"--format xml", "--format"}, {"--support-plane 0,0,0,1", "--support-plane"},
      {"--support-plane 1e308,1e308,0,1e308", ""}, {"--seed abc", "--seed"},
      {"--mass -1", "--mass: -1 is invalid"}, {"--mass 0", "--mass: 0 is invalid"},
      {"--mass nan", "--mass: nan"}, {"--mass inf", "--mass: inf"},
      {"--density -5", "--density: -5 is invalid"}, {"--density 0", "--density: 0 is invalid"},
      {"--density nan", "--density: nan"}, {"--grip-force -1", "--grip-force: -1 is invalid"},
      {"--grip-force 0", "--grip-force: 0 is invalid"}, {"--grip-force nan", "--grip-force: nan"},
      {"--grip-force 1e9", "--grip-force: 1e+09 is invalid"}, {"--robust-samples=-1", "--robust-samples"},
      {"--robust-samples 100001", "--robust-samples"}, {"--robust-pool=-1", "--robust-pool: -1 is out of range"},
      {"--robust-pool 101", "--robust-pool"}};
  for (const Case& c : cases)
    for (const char* threads : {"1", "2"}) {
      if (c.args.rfind("--threads", 0) == 0 && std::string(threads) == "2") continue;
      const std::string args = "plan " + box + " --threads " + threads + " " + c.args;
      const auto r = runCli(args);
      if (c.flag.empty()) {  // a valid extreme value: no crash, a plan or a clean "no grasp"
        EXPECT_TRUE(r.code == 0 || r.code == 3) << args << "\n" << r.err;
        continue;
      }
      EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
      EXPECT_EQ(lineCount(r.err), 1) << args << "\n" << r.err;
      EXPECT_EQ(r.err.rfind("graspsynth: error: ", 0), 0u) << args << "\n" << r.err;
      EXPECT_NE(r.err.find(c.flag), std::string::npos) << args << "\n" << r.err;
      EXPECT_TRUE(r.out.empty()) << args;
    }
}

TEST(PlanCli, TooLargeObjectExitsThree) {
  const auto r = runCli("plan " + kSource + "/meshes/box.obj --scale 10 --time-limit 0 --max-candidates 300");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("no grasp found"), std::string::npos) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  EXPECT_TRUE(doc["grasps"].empty());
}

// ---------------------------------------------------------------------------------------------
// Grasps a robot can execute: the table, approach cones, obstacles, distinct grasps, stable
// poses, failures explained
// ---------------------------------------------------------------------------------------------

TEST(SupportPlane, ParsesUpAndApproachCones) {
  EXPECT_TRUE(planner::parseUp("z").isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(planner::parseUp("-y").isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE(planner::parseUp("0,0,3").isApprox(Eigen::Vector3d::UnitZ()));
  for (const char* bad : {"", "w", "0,0,0", "1,2", "1,2,3,", "nan,0,1"})
    EXPECT_THROW(planner::parseUp(bad), InputError) << bad;
  const planner::ApproachCone cone = planner::parseApproachCone("0,0,-2:30");
  EXPECT_TRUE(cone.direction.isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(cone.half_angle, M_PI / 6, 1e-15);
  EXPECT_TRUE(cone.contains(Eigen::Vector3d(std::sin(0.52), 0, -std::cos(0.52))));
  EXPECT_FALSE(cone.contains(Eigen::Vector3d(std::sin(0.53), 0, -std::cos(0.53))));
  EXPECT_NEAR(planner::parseApproachCone("1,0,0:180").half_angle, M_PI, 1e-15);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"0,0,-1", "expected DX,DY,DZ:DEG"}, {"0,0:30", "three finite numbers"},
      {"0,0,0:30", "zero direction"}, {"0,0,-1:0", "outside (0, 180]"},
      {"0,0,-1:181", "outside (0, 180]"}, {"0,0,-1:-5", "outside (0, 180]"},
      {"0,0,-1:abc", "not a number of degrees"}, {"a,b,c:30", "three finite numbers"}};
  for (const auto& [text, needle] : bad) {
    try {
      planner::parseApproachCone(text);
      ADD_FAILURE() << text;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "approach_cone");
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  }
}

// The table by default: every grasp of the bundled mug keeps the whole hand above the mug's base
// plane, open and closed at the grasp and along the approach (checkGrasps against the hand's
// shapes), the output names the plane used, and the retreat lifts the mug off the table.
TEST(Plan, MugWithDefaultsStaysAboveTheTable) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("mug.obj");
  planner::PlanOptions options;
  options.time_limit = 0;
  options.max_candidates = sanitized() ? 1000 : 5000;  // the plan default
  const auto result = planner::planGrasps(hand, mesh, options);
  ASSERT_TRUE(result.support_plane.has_value());
  EXPECT_TRUE(result.support_plane->normal.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(result.support_plane->offset, mesh.vertices.row(2).minCoeff(), 1e-15);
  EXPECT_GE(result.grasps.size(), sanitized() ? 3u : 10u);
  checkGrasps(hand, mesh, result, options);
  for (const auto& g : result.grasps) EXPECT_TRUE(g.retreat_direction.isApprox(Eigen::Vector3d::UnitZ()));
  // Without the plane the hand goes below the base in some grasps: the check has teeth.
  options.table_up.reset();
  const auto free = planner::planGrasps(hand, mesh, options);
  EXPECT_FALSE(free.support_plane.has_value());
  int below = 0;
  for (const auto& g : free.grasps) {
    const auto X = hand.linkPoses(g.grasp_joints);
    for (size_t l = 0; l < hand.links().size(); ++l)
      for (const auto& s : hand.links()[l].shapes)
        below += -geometry::support(s.shape, g.X_object_tcp * X[l] * s.X_link_shape, -Eigen::Vector3d::UnitZ()) < -1e-3;
  }
  EXPECT_GT(below, 0);
}

// Approach cones: sampled inside, so every returned approach lies in the cone (refinement rounds
// included: budgets beyond the first 512 candidates), for both built-in hands and many seeds.
TEST(Plan, ApproachConeHoldsOverManySeeds) {
  struct Case { std::string hand, mesh, cone; long candidates; };
  const std::vector<Case> cases = {{"parallel-jaw", "bottle.obj", "0,0,-1:30", 1200},
                                   {"parallel-jaw", "mug.obj", "0,1,0:30", 1200},
                                   {"parallel-jaw", "bottle.obj", "1,0,0:45", 1200},
                                   {"parallel-jaw", "box.obj", "0,0,-1:10", 1200},
                                   {"three-finger", "sphere.obj", "0,0,-1:40", 600}};
  const int seeds = sanitized() ? 2 : 5;
  for (const Case& c : cases) {
    const Hand hand = planner::loadHand(c.hand);
    const auto mesh = bundled(c.mesh);
    int found = 0;
    for (int seed = 1; seed <= seeds; ++seed) {
      auto options = quickOptions(c.candidates);
      options.seed = static_cast<std::uint64_t>(seed);
      options.approach_cone = planner::parseApproachCone(c.cone);
      const auto result = planner::planGrasps(hand, mesh, options);
      found += static_cast<int>(result.grasps.size());
      SCOPED_TRACE(c.hand + " " + c.mesh + " " + c.cone + " seed " + std::to_string(seed));
      checkGrasps(hand, mesh, result, options);
      ASSERT_FALSE(result.notes.empty());
      EXPECT_NE(result.notes[0].find("approach_cone"), std::string::npos);
    }
    EXPECT_GE(found, seeds) << c.hand << " " << c.mesh << " " << c.cone;
  }
}

namespace {

// An axis-aligned box mesh between lo and hi.
geometry::TriangleMesh boxBetween(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return geometry::transformed(geometry::makeBox(hi - lo), Eigen::Isometry3d(Eigen::Translation3d(0.5 * (lo + hi))));
}

// Whether the hand of grasp g touches `scene` (FCL, independently of the planner): open and
// closed at the grasp, open along the approach from the pre-grasp, closed along the retreat
// with the object carried along (0.25 mm steps).
bool handHitsScene(const Hand& hand, const geometry::TriangleMesh& object, const geometry::ObjectProximity& scene,
                   const planner::GraspCandidate& g) {
  auto hits = [&](const Eigen::Isometry3d& X_object_tcp, const Eigen::VectorXd& q) {
    const auto X = hand.linkPoses(q);
    for (size_t l = 0; l < hand.links().size(); ++l)
      for (const auto& s : hand.links()[l].shapes)
        if (scene.collides(s.shape, X_object_tcp * X[l] * s.X_link_shape)) return true;
    return false;
  };
  const double D = hand.config().pregrasp_distance;
  const Eigen::Vector3d approach = g.X_object_tcp.linear() * hand.config().approach_axis;
  const geometry::Shape object_shape = geometry::Shape::mesh(object);
  const int steps = static_cast<int>(D / 0.00025);
  for (int k = 0; k <= steps; ++k) {
    const double s = D * k / steps;
    if (hits(Eigen::Translation3d(-s * approach) * g.X_object_tcp, g.pregrasp_joints)) return true;
    if (hits(Eigen::Translation3d(s * g.retreat_direction) * g.X_object_tcp, g.grasp_joints)) return true;
    if (k > 0 && scene.collides(object_shape, Eigen::Isometry3d(Eigen::Translation3d(s * g.retreat_direction)))) return true;
  }
  return false;
}

}  // namespace

// Obstacles: a wall beside the bottle and a shelf board above it remove exactly the grasps whose
// hand would hit them (at the grasp, along the approach, or lifting the bottle along the retreat),
// checked here with FCL independently of the planner. One round of candidates (no refinement)
// and one state per candidate, so the candidate stream is the same with and without the scene;
// the obstacle statuses count exactly the candidates the scene cost.
TEST(Plan, SceneRemovesExactlyTheGraspsItsObstaclesHit) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("bottle.obj");  // r 3 cm, 20 cm tall, base on z = 0
  planner::PlanOptions options;
  options.time_limit = 0;
  options.max_candidates = 2048;
  options.round_batches = 64;  // one round: no elites, no refinement
  options.sample_attempts = 1;
  options.num_grasps = 100000;
  options.min_pose_distance = 0;
  options.seed = 5;
  const auto free = planner::planGrasps(hand, mesh, options);
  options.obstacles = {boxBetween({0.1, -0.3, 0.0}, {0.12, 0.3, 0.3}),     // wall at x = 10 cm
                       boxBetween({-0.3, -0.3, 0.27}, {0.3, 0.3, 0.29})};  // shelf at z = 27 cm
  const auto walled = planner::planGrasps(hand, mesh, options);
  const geometry::ObjectProximity scene(geometry::concatenate(options.obstacles));
  std::vector<const planner::GraspCandidate*> kept;
  for (const auto& g : free.grasps)
    if (!handHitsScene(hand, mesh, scene, g)) kept.push_back(&g);
  ASSERT_GT(kept.size(), 10u);
  ASSERT_LT(kept.size(), free.grasps.size() - 10);
  ASSERT_EQ(walled.grasps.size(), kept.size());
  for (size_t i = 0; i < kept.size(); ++i) {
    EXPECT_TRUE(walled.grasps[i].X_object_tcp.isApprox(kept[i]->X_object_tcp, 0)) << i;
    EXPECT_EQ(walled.grasps[i].score, kept[i]->score) << i;
  }
  // Status counts: the same candidates; the obstacle statuses are what the scene cost.
  using S = planner::CandidateStatus;
  EXPECT_EQ(walled.candidates_evaluated, free.candidates_evaluated);
  const long cost = walled.status_counts[S::OpenHandHitsObstacle] + walled.status_counts[S::GraspHitsObstacle];
  EXPECT_GT(walled.status_counts[S::OpenHandHitsObstacle], 0);
  long lost = 0;
  for (S s : planner::allCandidateStatuses()) {
    if (s == S::OpenHandHitsObstacle || s == S::GraspHitsObstacle) continue;
    EXPECT_LE(walled.status_counts[s], free.status_counts[s]) << planner::toString(s);
    lost += free.status_counts[s] - walled.status_counts[s];
  }
  EXPECT_EQ(lost, cost);
  EXPECT_GT(walled.retreat_rejected, 0);  // the shelf stops some lifts
}

// Symmetric pose distance: a parallel jaw after a half turn about its approach axis is the same
// grasp (distance 0), a three-finger hand after a third of a turn; other turns count the angle to
// the nearest symmetric copy. Over random poses.
TEST(Distinct, PoseDistanceKnowsTheHandsSymmetry) {
  const Hand jaw = planner::loadHand("parallel-jaw");
  const Hand three = planner::loadHand("three-finger");
  EXPECT_EQ(jaw.config().symmetry.order, 2);
  EXPECT_EQ(three.config().symmetry.order, 3);
  Rng rng(17);
  const double w = 0.05;
  for (int trial = 0; trial < 200; ++trial) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(rng.gaussian(), rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized().toRotationMatrix();
    X.translation() = Eigen::Vector3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    const double t = rng.uniform(-0.5, 0.5);  // rad beyond the symmetric turn
    const Eigen::Vector3d dp(rng.uniform(-0.01, 0.01), 0, 0);
    for (const Hand* hand : {&jaw, &three}) {
      const auto& sym = hand->config().symmetry;
      const double turn = 2 * M_PI / sym.order;
      Eigen::Isometry3d Y = X * Eigen::AngleAxisd(turn + t, sym.axis);
      Y.translation() += dp;
      EXPECT_NEAR(planner::poseDistance(X, Y, w, sym), dp.norm() + w * std::abs(t), 1e-9);
      EXPECT_NEAR(planner::poseDistance(Y, X, w, sym), dp.norm() + w * std::abs(t), 1e-9);
      EXPECT_NEAR(planner::poseDistance(X, Y, w), dp.norm() + w * std::abs(turn + t > M_PI ? 2 * M_PI - turn - t : turn + t), 1e-9);
    }
  }
  // The issue's pair: 2.3 mm apart, a 166-degree roll of the symmetric jaw: 14 degrees apart.
  Eigen::Isometry3d Y = Eigen::Isometry3d(Eigen::AngleAxisd(166 * M_PI / 180, Eigen::Vector3d::UnitZ()));
  Y.translation() = Eigen::Vector3d(0.0023, 0, 0);
  EXPECT_NEAR(planner::poseDistance(Eigen::Isometry3d::Identity(), Y, w, jaw.config().symmetry),
              0.0023 + w * 14 * M_PI / 180, 1e-12);
  EXPECT_LT(planner::poseDistance(Eigen::Isometry3d::Identity(), Y, w, jaw.config().symmetry), 0.025);
}

// poseCloserThan, the search's shortcut for poseDistance < d, answers exactly as the full
// distance does: over random pose pairs near and far for the three symmetry orders, at
// thresholds around the distance and at the distance itself (never closer than itself).
TEST(Distinct, PoseCloserThanAgreesWithPoseDistance) {
  Rng rng(29);
  const double w = 0.05;
  long closer = 0, farther = 0;
  for (const char* name : {"parallel-jaw", "three-finger"}) {
    const planner::HandSymmetry sym = planner::loadHand(name).config().symmetry;
    for (const planner::HandSymmetry& s : {sym, planner::HandSymmetry{}}) {
      const std::vector<Eigen::Matrix3d> rotations = s.rotations();
      for (int trial = 0; trial < 2000; ++trial) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity(), Y = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::Quaterniond(rng.gaussian(), rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized().toRotationMatrix();
        X.translation() = Eigen::Vector3d(rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1), rng.uniform(-0.1, 0.1));
        // Y: a small or large turn of X (about its symmetry axis or any), a small or large shift.
        const Eigen::Vector3d axis = trial % 2 ? s.axis : Eigen::Vector3d(rng.gaussian(), rng.gaussian(), rng.gaussian()).normalized();
        const double turn = (trial % 3 ? 2 * M_PI / std::max(1, s.order) : 0.0) + rng.uniform(-0.3, 0.3);
        Y.linear() = X.linear() * Eigen::AngleAxisd(turn, axis).toRotationMatrix();
        const double reach = trial % 4 ? 0.02 : 0.2;
        Y.translation() = X.translation() + Eigen::Vector3d(rng.uniform(-reach, reach), rng.uniform(-reach, reach), rng.uniform(-reach, reach));
        const double d = planner::poseDistance(X, Y, w, s);
        EXPECT_EQ(planner::poseDistance(X, Y, w, rotations), d);
        for (const double threshold : {d, std::nextafter(d, 0.0), std::nextafter(d, 1.0), 0.5 * d, 2 * d,
                                       rng.uniform(0.0, 0.05), 0.025}) {
          const bool expected = d < threshold;
          EXPECT_EQ(planner::poseCloserThan(X, Y, w, rotations, threshold), expected) << "trial " << trial;
          (expected ? closer : farther) += 1;
        }
      }
    }
  }
  EXPECT_GT(closer, 5000);
  EXPECT_GT(farther, 5000);
}

// --min-distance chooses among the grasps found and does not change the search: the candidate
// stream (counts, force-closure candidates, the best grasp) is the same for two spacings; no two
// returned grasps are closer than the spacing under the symmetric distance; fewer grasps than
// asked for come with a note saying why.
TEST(Distinct, MinDistanceDoesNotChangeTheSearch) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("mug.obj");
  auto options = quickOptions(2000);
  options.num_grasps = 10;
  options.min_pose_distance = 0.01;
  const auto a = planner::planGrasps(hand, mesh, options);
  options.min_pose_distance = 0.08;
  const auto b = planner::planGrasps(hand, mesh, options);
  EXPECT_EQ(a.candidates_evaluated, b.candidates_evaluated);
  EXPECT_EQ(a.force_closure_count, b.force_closure_count);
  EXPECT_EQ(a.status_counts.counts, b.status_counts.counts);
  ASSERT_FALSE(a.grasps.empty());
  ASSERT_FALSE(b.grasps.empty());
  EXPECT_TRUE(a.grasps[0].X_object_tcp.isApprox(b.grasps[0].X_object_tcp, 0));
  EXPECT_EQ(a.grasps[0].score, b.grasps[0].score);
  options.min_pose_distance = 0.01;
  checkGrasps(hand, mesh, a, options);
  options.min_pose_distance = 0.08;
  checkGrasps(hand, mesh, b, options);
  ASSERT_LT(b.grasps.size(), 10u);
  ASSERT_FALSE(b.notes.empty());
  EXPECT_NE(b.notes.back().find("within min_pose_distance (0.08 m) of a better grasp"), std::string::npos) << b.notes.back();
}

// plan --stable-pose: the table is the resting face of the pose; grasps stay on its free side.
TEST(Plan, StablePoseTableIsTheRestingFace) {
  const Hand hand = planner::loadHand("parallel-jaw");
  const auto mesh = bundled("box.obj");
  const auto poses = geometry::stablePoses(mesh, geometry::computeMassProperties(mesh).center_of_mass);
  ASSERT_EQ(poses.size(), 6u);
  auto options = quickOptions(1000);
  options.evaluator.support_plane = planner::SupportPlane{-poses[2].normal_object, -poses[2].offset};
  const auto result = planner::planGrasps(hand, mesh, options);
  ASSERT_TRUE(result.support_plane.has_value());
  EXPECT_TRUE(result.support_plane->normal.isApprox(-poses[2].normal_object));
  // The plane is the table of the pose: z = 0 of X_table_object.
  for (Eigen::Index i = 0; i < mesh.vertices.cols(); ++i) {
    const Eigen::Vector3d p = mesh.vertices.col(i);
    EXPECT_NEAR(result.support_plane->normal.dot(p) - result.support_plane->offset, (poses[2].X_table_object * p).z(), 1e-12);
  }
  EXPECT_GE(result.grasps.size(), 3u);
  checkGrasps(hand, mesh, result, options);
}

// Bad input for the new options: one line, exit 2, naming the flag or the file.
TEST(PlanCli, ConeSceneAndStablePoseErrorsExitTwo) {
  const std::string box = kSource + "/meshes/box.obj --max-candidates 64 --time-limit 0 --no-progress";
  const std::string garbage = writeText("scene_garbage.obj", "not a mesh\n\x01\x02");
  struct Case { std::string args, needle; };
  const std::vector<Case> cases = {
      {"--approach-cone 0,0,-1", "--approach-cone: '0,0,-1': expected DX,DY,DZ:DEG"},
      {"--approach-cone 0,0,0:30", "--approach-cone: '0,0,0:30': zero direction"},
      {"--approach-cone 0,0,-1:0", "outside (0, 180] degrees"},
      {"--approach-cone 0,0,-1:200", "outside (0, 180] degrees"},
      {"--approach-cone x:30", "three finite numbers"},
      {"--scene /no/such/scene.obj", "--scene: /no/such/scene.obj"},
      {"--scene " + garbage, "--scene: " + garbage},
      {"--scene-units feet", "--scene-units"},
      {"--stable-pose 6", "--stable-pose: 6 is out of range"},
      {"--stable-pose -3", "--stable-pose: -3 is invalid"},
      {"--up w", "--up: 'w'"},
      {"--stable-pose 1 --up y", "excludes"}};
  for (const Case& c : cases) {
    const auto r = runCli("plan " + box + " " + c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(lineCount(r.err), 1) << c.args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("graspsynth: error: ", 0), 0u) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << c.args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args;
  }
}

// The output names the plane used and how it was chosen; --support-plane none turns it off;
// a stable pose and an approach cone and a scene are written down.
TEST(PlanCli, OutputNamesThePlaneConeSceneAndPose) {
  const std::string mug = kSource + "/meshes/mug.obj --max-candidates 600 --time-limit 0 --no-progress --num-grasps 3";
  auto run = [&](const std::string& args) {
    const auto r = runCli("plan " + mug + " " + args);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    return nlohmann::json::parse(r.out)["run"];
  };
  const auto table = run("");
  EXPECT_EQ(table["support_plane"]["normal"], nlohmann::json::parse("[0.0, 0.0, 1.0]"));
  EXPECT_EQ(table["support_plane"]["offset"], 0.0);
  EXPECT_EQ(table["support_plane"]["from"], "table below the object (up z)");
  EXPECT_TRUE(run("--support-plane none")["support_plane"].is_null());
  EXPECT_EQ(run("--support-plane z=-0.01")["support_plane"]["from"], "given: z=-0.01");
  const auto y_up = run("--up y");
  EXPECT_EQ(y_up["support_plane"]["normal"], nlohmann::json::parse("[0.0, 1.0, 0.0]"));
  const std::string scene_file = writeText("far_box.obj", "v 1 1 1\nv 1.1 1 1\nv 1 1.1 1\nv 1 1 1.1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const auto scened = run("--approach-cone 0,0,-1:45 --scene " + scene_file + " --scene-units m");
  ASSERT_EQ(scened["scene"].size(), 1u);
  EXPECT_EQ(scened["scene"][0]["file"], scene_file);
  EXPECT_EQ(scened["scene"][0]["units"], "m");
  EXPECT_EQ(scened["scene"][0]["X_object_obstacle"], nlohmann::json::parse("[[1.0,0.0,0.0,0.0],[0.0,1.0,0.0,0.0],[0.0,0.0,1.0,0.0],[0.0,0.0,0.0,1.0]]"));
  EXPECT_NEAR(scened["approach_cone"]["half_angle"].get<double>(), M_PI / 4, 1e-15);
  const auto posed = run("--stable-pose 2");
  EXPECT_EQ(posed["stable_pose"]["index"], 2);
  EXPECT_EQ(posed["support_plane"]["from"], "resting face of stable pose 2");
}

// No grasp: exit 3 names the dominant reasons with counts and a likely cause only where the
// numbers support it.
TEST(PlanCli, NoGraspNamesReasonsAndLikelyCauses) {
  const std::string flags = " --time-limit 0 --max-candidates 300 --no-progress";
  const auto big = runCli("plan " + kSource + "/meshes/box.obj --scale 10" + flags);
  EXPECT_EQ(big.code, 3) << big.err;
  EXPECT_NE(big.err.find("the open hand collides with the object in 2"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find("likely cause: the object is 40 cm wide or more across every face of its hull, wider than the hand opens (8 cm)"),
            std::string::npos) << big.err;
  const auto cut = runCli("plan " + kSource + "/meshes/bottle.obj --support-plane z=0.25" + flags);
  EXPECT_EQ(cut.code, 3) << cut.err;
  EXPECT_NE(cut.err.find("below the support plane in"), std::string::npos) << cut.err;
  EXPECT_NE(cut.err.find("likely cause: the support plane lies 25 cm above the object's lowest point"), std::string::npos) << cut.err;
  EXPECT_EQ(cut.err.find("wider than the hand"), std::string::npos) << cut.err;
  // A mesh in metres read as millimetres: a size warning (exit code unchanged) and the cause.
  const auto tiny = runCli("plan " + kSource + "/meshes/mug.obj --units mm" + flags);
  EXPECT_NE(tiny.err.find("graspsynth: warning: the object is 0.107 mm across"), std::string::npos) << tiny.err;
  EXPECT_NE(tiny.err.find("did you mean --units m (10.7 cm)?"), std::string::npos) << tiny.err;
  if (tiny.code == 3) {
    EXPECT_NE(tiny.err.find("likely cause: the object's size is implausible"), std::string::npos) << tiny.err;
  }
  // A hand whose TCP sits 30 cm beyond its fingers: they close on nothing.
  const std::string far_tcp = writeText("far_tcp.json", R"({"urdf": ")" + writeText("far_tcp.urdf",
      "<robot name='r'><link name='palm'><collision><geometry><box size='0.02 0.02 0.02'/></geometry></collision></link>"
      "<link name='f'><collision><origin xyz='0 0 0.03'/><geometry><box size='0.01 0.01 0.02'/></geometry></collision></link>"
      "<link name='tcp'/><joint name='j' type='prismatic'><parent link='palm'/><child link='f'/><axis xyz='0 1 0'/>"
      "<limit lower='0' upper='0.04' effort='1' velocity='1'/></joint>"
      "<joint name='t' type='fixed'><parent link='palm'/><child link='tcp'/><origin xyz='0 0 -0.3'/></joint></robot>") +
      R"(", "root_link": "palm", "tcp_link": "tcp", "contact_links": ["f"], "standoff": [0, 0.01],
         "actuated_joints": [{"name": "j", "open": 0.04, "closed": 0}]})");
  const auto lost = runCli("plan " + kSource + "/meshes/box.obj --support-plane none --hand " + far_tcp + flags);
  EXPECT_EQ(lost.code, 3) << lost.err;
  EXPECT_NE(lost.err.find("fewer than two contacts after closing in"), std::string::npos) << lost.err;
  EXPECT_NE(lost.err.find("likely cause: the fingers close without touching the object"), std::string::npos) << lost.err;
}

// Warnings: plan warns on an open mesh as inspect does, and both on an implausible size.
TEST(PlanCli, WarnsOnOpenMeshesAndImplausibleSizes) {
  const std::string open_mesh = writeText("open_box.obj",
      "v 0 0 0\nv 0.05 0 0\nv 0.05 0.04 0\nv 0 0.04 0\nv 0 0 0.1\nv 0.05 0 0.1\nv 0.05 0.04 0.1\nv 0 0.04 0.1\n"
      "f 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\nf 1 4 3\nf 1 3 2\n");  // no top
  const auto r = runCli("plan " + open_mesh + " --time-limit 0 --max-candidates 64 --no-progress");
  EXPECT_NE(r.err.find("graspsynth: warning: surface is open: 4 boundary edges"), std::string::npos) << r.err;
  const std::string scan = kSource + "/../shared/meshes/ycb-like/025_mug/textured.obj";
  if (!fs::exists(scan)) GTEST_SKIP() << scan;
  const auto inspect = runCli("inspect " + scan);
  EXPECT_EQ(inspect.code, 0);
  EXPECT_NE(inspect.err.find("graspsynth: warning: the object is 11.7 m across"), std::string::npos) << inspect.err;
  EXPECT_NE(inspect.err.find("did you mean --units cm (11.7 cm)?"), std::string::npos) << inspect.err;
  EXPECT_NE(nlohmann::json::parse(inspect.out)["warnings"].dump().find("11.7 m across"), std::string::npos);
}

// graspsynth stable-poses: the box's six poses with the closed-form probabilities, through the CLI.
TEST(StablePosesCli, BoxPosesAndErrors) {
  const auto r = runCli("stable-poses " + kSource + "/meshes/box.obj");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto doc = nlohmann::json::parse(r.out);
  ASSERT_EQ(doc["poses"].size(), 6u);
  double total = 0;
  for (const auto& p : doc["poses"]) {
    total += p["probability"].get<double>();
    for (const char* key : {"index", "probability", "normal_object", "up_object", "com_height", "faces", "X_table_object", "position", "quat_xyzw"})
      EXPECT_TRUE(p.contains(key)) << key;
  }
  EXPECT_NEAR(total, 1.0, 1e-12);
  // box.obj is 5 x 4 x 10 cm: resting on a 5 x 10 face (d = 2 cm) is the most likely.
  const double a = 0.05, b = 0.1, d = 0.02;
  EXPECT_NEAR(doc["poses"][0]["probability"].get<double>(),
              std::asin(a * b / std::sqrt((a * a + 4 * d * d) * (b * b + 4 * d * d))) / M_PI, 1e-6);
  const auto table = runCli("stable-poses " + kSource + "/meshes/cylinder.obj --format table");
  EXPECT_EQ(table.code, 0);
  EXPECT_NE(table.out.find("3 stable poses"), std::string::npos) << table.out;
  for (const std::string& args : {std::string("stable-poses /no/such.obj"), "stable-poses " + kSource + "/meshes/box.obj --min-probability 2",
                                  "stable-poses " + kSource + "/meshes/box.obj --format xml"}) {
    const auto bad = runCli(args);
    EXPECT_EQ(bad.code, 2) << args;
    EXPECT_EQ(lineCount(bad.err), 1) << bad.err;
  }
}
