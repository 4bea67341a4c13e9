// graspsynth export: the hand's root pose and joint states against closed forms of the hands,
// each format's poses read back, bad input. The YAML formats are read back independently by
// tests/export_roundtrip.py (python3-yaml).
#include "cli_runner.hpp"
#include "graspsynth/exporters/export.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/io/grasps_inputs.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/hand_loader.hpp"
#include "graspsynth/planner/planner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace g = graspsynth;
namespace ex = graspsynth::exporters;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const std::string kSource = GRASPSYNTH_SOURCE_DIR;
const std::string kFranka = kSource + "/tests/hands/franka_hand.json";
const std::string kMug = kSource + "/meshes/mug.obj";

bool haveShared() {
  return fs::exists(kSource + "/../shared/hands/franka_panda_hand/franka_description/robots/franka_panda_gripper.urdf");
}

g::io::GraspsFile planned(const g::planner::Hand& hand, const std::string& mesh_path, long candidates) {
  g::planner::PlanOptions options;
  options.max_candidates = candidates;
  options.time_limit = 0;
  options.num_grasps = 5;
  options.evaluator.support_plane = g::planner::parseSupportPlane("z=0");
  const g::planner::PlanResult result = g::planner::planGrasps(hand, g::geometry::loadMesh(mesh_path), options);
  g::io::PlanInputs inputs;
  inputs.object_file = mesh_path;
  inputs.support_plane_from = "given: z=0";
  return g::io::fromPlan(hand, options, result, inputs);
}

struct Scratch {
  std::string path;
  Scratch() {
    char tmpl[] = "/tmp/graspsynth_export_XXXXXX";
    path = mkdtemp(tmpl);
  }
  ~Scratch() { fs::remove_all(path); }
};

}  // namespace

// The Franka hand's root (panda_hand) sits 0.1025 m behind its TCP (panda_grip_site, URDF joint
// panda_grip_vis_joint, no rotation); panda_finger_joint2 mimics joint1 one to one.
TEST(Export, FrankaRootPoseAndMimicJointClosedForm) {
  if (!haveShared()) GTEST_SKIP() << "../shared/hands not found";
  const g::planner::Hand hand = g::planner::loadHand(kFranka);
  const Eigen::Isometry3d X_tcp_root = hand.rootPose();
  EXPECT_EQ(hand.rootLink(), "panda_hand");
  EXPECT_TRUE(X_tcp_root.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
  EXPECT_NEAR((X_tcp_root.translation() - Eigen::Vector3d(0, 0, -0.1025)).norm(), 0.0, 1e-15);
  const auto state = hand.jointState(Eigen::VectorXd::Constant(1, 0.0123));
  ASSERT_EQ(state.size(), 2u);
  EXPECT_EQ(state[0].first, "panda_finger_joint1");
  EXPECT_EQ(state[1].first, "panda_finger_joint2");
  EXPECT_DOUBLE_EQ(state[0].second, 0.0123);
  EXPECT_DOUBLE_EQ(state[1].second, 0.0123);
  EXPECT_TRUE(fs::path(hand.config().urdf_path).is_absolute());
  EXPECT_TRUE(fs::equivalent(hand.config().urdf_path,
                             kSource + "/../shared/hands/franka_panda_hand/franka_description/robots/franka_panda_gripper.urdf"));
}

// The three-finger hand's distal joints follow the URDF rule 0.7 q + 0.2 of their proximal one.
TEST(Export, ThreeFingerMimicRuleClosedForm) {
  const g::planner::Hand hand = g::planner::loadHand("three-finger");
  Eigen::VectorXd q(hand.dof());
  for (int i = 0; i < hand.dof(); ++i) q(i) = 0.1 + 0.3 * i;
  const auto state = hand.jointState(q);
  ASSERT_EQ(state.size(), 2u * static_cast<std::size_t>(hand.dof()));
  for (int i = 0; i < hand.dof(); ++i) {
    const std::string f = "f" + std::to_string(i + 1);  // fingers f1, f2, f3
    int found = 0;
    for (const auto& [name, value] : state) {
      if (name == f + "_joint1") {
        ++found;
        EXPECT_DOUBLE_EQ(value, q(i));
      }
      if (name == f + "_joint2") {
        ++found;
        EXPECT_NEAR(value, 0.7 * q(i) + 0.2, 1e-15);
      }
    }
    EXPECT_EQ(found, 2) << f;
  }
  EXPECT_TRUE(hand.config().urdf_path.empty());
}

// Every grasp of a plan carries X_object_root with X_object_root * X_root_tcp = X_object_tcp
// (X_root_tcp from the URDF's numbers for the Franka hand, from forward kinematics of the root for
// the built-in), and joint states that hold every moving joint with the URDF's mimic rules; the
// file read back keeps them, an older file without them still reads and exports the same.
TEST(GraspsFileHandState, RootPoseAndJointStatesOfEveryGrasp) {
  struct Case {
    std::string hand, mesh;
  };
  std::vector<Case> cases = {{"parallel-jaw", kSource + "/meshes/box.obj"}};
  if (haveShared()) cases.push_back({kFranka, kMug});
  for (const Case& c : cases) {
    const g::planner::Hand hand = g::planner::loadHand(c.hand);
    const g::io::GraspsFile planned_file = planned(hand, c.mesh, 400);
    ASSERT_FALSE(planned_file.grasps.empty()) << c.hand;
    const std::string text = g::io::toJson(planned_file);
    const g::io::GraspsFile file = g::io::readGraspsFile(text, "planned");
    Eigen::Isometry3d X_root_tcp = hand.linkPoses(hand.closedJoints())[0].inverse();
    if (c.hand == kFranka) {
      X_root_tcp = Eigen::Isometry3d::Identity();
      X_root_tcp.translation() = Eigen::Vector3d(0, 0, 0.1025);
      EXPECT_EQ(*file.hand.urdf, hand.config().urdf_path);
    } else {
      EXPECT_FALSE(file.hand.urdf.has_value());
    }
    EXPECT_EQ(file.hand.root_link, hand.links()[0].name);
    ASSERT_TRUE(file.hand.X_tcp_root.has_value());
    EXPECT_LE((file.hand.X_tcp_root->matrix() * X_root_tcp.matrix() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
    for (const g::io::GraspRecord& r : file.grasps) {
      ASSERT_TRUE(r.X_object_root.has_value());
      EXPECT_LE(((*r.X_object_root * X_root_tcp).matrix() - r.X_object_tcp.matrix()).cwiseAbs().maxCoeff(), 1e-9) << r.rank;
      for (const auto* state : {&r.grasp_joint_state, &r.pregrasp_joint_state}) {
        const auto& actuated = state == &r.grasp_joint_state ? r.grasp_joints : r.pregrasp_joints;
        std::size_t moving = 0;
        for (const g::planner::HandJoint& j : hand.joints()) {
          if (j.type == g::planner::HandJoint::Type::Fixed) continue;
          ASSERT_LT(moving, state->size());
          EXPECT_EQ((*state)[moving].first, j.name);
          const double value = (*state)[moving].second;
          ++moving;
          if (j.mimic_of >= 0) {
            double of = NAN;
            for (const auto& [n, v] : *state)
              if (n == hand.joints()[static_cast<std::size_t>(j.mimic_of)].name) of = v;
            EXPECT_NEAR(value, j.multiplier * of + j.offset, 1e-15) << j.name;
          } else if (j.actuated >= 0) {
            EXPECT_EQ(value, actuated[static_cast<std::size_t>(j.actuated)].second) << j.name;
          }
        }
        EXPECT_EQ(moving, state->size());
      }
    }
    // An older file (no root pose, no joint states): the exports fill them from the hand.
    json old = json::parse(text);
    for (const char* k : {"root_link", "X_tcp_root", "urdf"}) old["hand"].erase(k);
    for (json& gr : old["grasps"])
      for (const char* k : {"X_object_root", "root_position", "root_quat_xyzw", "grasp_joint_state", "pregrasp_joint_state"})
        gr.erase(k);
    const g::io::GraspsFile older = g::io::readGraspsFile(old.dump(), "older");
    EXPECT_FALSE(older.hand.X_tcp_root.has_value());
    for (const ex::Format f : {ex::Format::MoveIt, ex::Format::Isaac, ex::Format::GraspGen})
      EXPECT_EQ(ex::exportGrasps(older, hand, f), ex::exportGrasps(file, hand, f)) << c.hand;
    // Fields that disagree with the ones they derive from are refused, naming the field.
    json bad = json::parse(text);
    bad["grasps"][0]["X_object_root"][0][3] = bad["grasps"][0]["X_object_root"][0][3].get<double>() + 0.01;
    try {
      g::io::readGraspsFile(bad.dump(), "bad");
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("grasps[0].X_object_root: differs from X_object_tcp * hand.X_tcp_root"),
                std::string::npos)
          << e.what();
    }
    bad = json::parse(text);
    bad["grasps"][0]["grasp_joint_state"].erase(file.hand.joint_names[0]);
    EXPECT_THROW(g::io::readGraspsFile(bad.dump(), "bad"), std::invalid_argument);
    // A hand whose TCP differs from the file's is not the file's hand.
    bad = json::parse(text);
    bad["hand"]["X_tcp_root"][2][3] = bad["hand"]["X_tcp_root"][2][3].get<double>() + 0.001;
    for (json& gr : bad["grasps"]) gr.erase("X_object_root");
    try {
      ex::exportGrasps(g::io::readGraspsFile(bad.dump(), "bad"), hand, ex::Format::MoveIt);
      ADD_FAILURE() << "no exception";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("away from the grasps file's hand.X_tcp_root"), std::string::npos) << e.what();
    }
  }
}

// GraspGen's transforms are X_object_root: composed with X_root_tcp they give back X_object_tcp;
// the scale is the object's metres per file unit times its scale.
TEST(Export, GraspGenTransformsComposeToTheTcp) {
  if (!haveShared()) GTEST_SKIP() << "../shared/hands not found";
  const g::planner::Hand hand = g::planner::loadHand(kFranka);
  const g::io::GraspsFile file = planned(hand, kMug, 400);
  ASSERT_FALSE(file.grasps.empty());
  const json j = json::parse(ex::exportGrasps(file, hand, ex::Format::GraspGen));
  EXPECT_EQ(j["object"]["file"], kMug);
  EXPECT_EQ(j["object"]["scale"], 1.0);
  ASSERT_EQ(j["grasps"]["transforms"].size(), file.grasps.size());
  ASSERT_EQ(j["grasps"]["object_in_gripper"].size(), file.grasps.size());
  // X_root_tcp from the URDF's numbers, not from the code under test.
  Eigen::Isometry3d X_root_tcp = Eigen::Isometry3d::Identity();
  X_root_tcp.translation() = Eigen::Vector3d(0, 0, 0.1025);
  for (std::size_t i = 0; i < file.grasps.size(); ++i) {
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) m(r, c) = j["grasps"]["transforms"][i][r][c];
    EXPECT_TRUE(j["grasps"]["object_in_gripper"][i].get<bool>());
    const Eigen::Matrix4d back = m * X_root_tcp.matrix();
    EXPECT_LE((back - file.grasps[i].X_object_tcp.matrix()).cwiseAbs().maxCoeff(), 1e-12) << i;
    EXPECT_NEAR(m.row(3).norm(), 1.0, 0.0);
  }
}

TEST(Export, FormatsAndBadInputNameTheProblem) {
  EXPECT_EQ(ex::formatFromString("moveit"), ex::Format::MoveIt);
  EXPECT_EQ(ex::formatFromString("isaac"), ex::Format::Isaac);
  EXPECT_EQ(ex::formatFromString("graspgen"), ex::Format::GraspGen);
  try {
    ex::formatFromString("urdf");
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("format: 'urdf' is unknown, expected one of moveit, isaac, graspgen, acronym"),
              std::string::npos)
        << e.what();
  }
  // The hand must be the file's hand.
  const g::planner::Hand jaw = g::planner::loadHand("parallel-jaw");
  const g::planner::Hand three = g::planner::loadHand("three-finger");
  const g::io::GraspsFile file = planned(jaw, kSource + "/meshes/box.obj", 300);
  EXPECT_THROW(ex::exportGrasps(file, three, ex::Format::Isaac), std::invalid_argument);
  ex::ExportOptions bad;
  bad.min_distance_fraction = 2;
  EXPECT_THROW(ex::exportGrasps(file, jaw, ex::Format::MoveIt, bad), std::invalid_argument);
}

// The command: one line and exit 2 for an unknown format, a file of another schema, a missing
// file and an output that is a folder; nothing written.
TEST(ExportCli, BadInputIsOneLine) {
  Scratch s;
  const std::string grasps = s.path + "/g.json";
  const g::planner::Hand jaw = g::planner::loadHand("parallel-jaw");
  {
    std::ofstream out(grasps);
    out << g::io::toJson(planned(jaw, kSource + "/meshes/box.obj", 300));
  }
  {
    std::ofstream out(s.path + "/other.json");
    out << R"({"schema": "graspsynth.grasps/9", "grasps": []})";
  }
  fs::create_directory(s.path + "/folder");
  struct Case {
    std::string args, fragment;
  };
  const Case cases[] = {
      {grasps + " --format urdf --out " + s.path + "/x", "--format: 'urdf' is unknown, expected one of moveit, isaac, graspgen, acronym"},
      {s.path + "/other.json --format isaac --out " + s.path + "/x", "schema"},
      {s.path + "/missing.json --format isaac --out " + s.path + "/x", "missing.json"},
      {grasps + " --format isaac --out " + s.path + "/folder", "folder"},
      {grasps + " --format isaac --hand three-finger --out " + s.path + "/x", "--hand"},
  };
  for (const Case& c : cases) {
    const auto r = g::testing::runGraspsynth("export " + c.args, s.path);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(c.fragment), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(s.path + "/x")) << c.args;
  }
  const auto ok = g::testing::runGraspsynth("export " + grasps + " --format graspgen --out " + s.path + "/x", s.path);
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(fs::exists(s.path + "/x"));
}

// graspsynth hand urdf: the file read back as a URDF is the built-in hand: the same links and
// joints, the same joint origins, axes and limits; an unknown name is one line, exit 2.
TEST(ExportCli, HandUrdfIsTheBuiltInHand) {
  Scratch s;
  for (const std::string& name : g::planner::builtinHandNames()) {
    const std::string path = s.path + "/" + name + ".urdf";
    const auto r = g::testing::runGraspsynth("hand urdf " + name + " --out " + path, s.path);
    ASSERT_EQ(r.code, 0) << r.err;
    const g::planner::Hand hand = g::planner::loadHand(name);
    const g::planner::KinematicTree tree =
        g::planner::readUrdf(g::testing::slurp(path), hand.links().front().name, {}, path);
    ASSERT_EQ(tree.links.size(), hand.links().size()) << name;
    ASSERT_EQ(tree.joints.size(), hand.joints().size()) << name;
    for (std::size_t i = 0; i < tree.joints.size(); ++i) {
      const auto& a = tree.joints[i];
      const auto& b = hand.joints()[i];
      EXPECT_EQ(a.name, b.name);
      EXPECT_EQ(a.type, b.type) << a.name;
      EXPECT_TRUE(a.X_parent_joint.isApprox(b.X_parent_joint, 1e-15)) << a.name;
      EXPECT_TRUE(a.axis.isApprox(b.axis, 1e-15)) << a.name;
      EXPECT_EQ(a.lower, b.lower) << a.name;
      EXPECT_EQ(a.upper, b.upper) << a.name;
    }
    for (std::size_t i = 0; i < tree.links.size(); ++i) {
      EXPECT_EQ(tree.links[i].name, hand.links()[i].name);
      EXPECT_EQ(tree.links[i].shapes.size(), hand.links()[i].shapes.size()) << tree.links[i].name;
    }
  }
  const auto bad = g::testing::runGraspsynth("hand urdf franka --out " + s.path + "/x.urdf", s.path);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("NAME: 'franka' is not a built-in hand (parallel-jaw, three-finger)"), std::string::npos)
      << bad.err;
  EXPECT_FALSE(fs::exists(s.path + "/x.urdf"));
}
