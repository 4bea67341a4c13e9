// Finding the hand and mesh a grasps file names (grasps_inputs.hpp).
#include "graspsynth/io/grasps_inputs.hpp"

#include "graspsynth/core/error.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace graspsynth::io {
namespace {

namespace fs = std::filesystem;

// `given` as it is, else relative to `folder`; empty when neither names a file.
std::string locate(const std::string& given, const std::string& folder, std::vector<std::string>& tried) {
  std::error_code ec;
  tried.push_back(given);
  if (fs::is_regular_file(given, ec)) return given;
  if (fs::path(given).is_relative() && !folder.empty()) {
    const std::string beside = (fs::path(folder) / given).lexically_normal().string();
    tried.push_back(beside);
    if (fs::is_regular_file(beside, ec)) return beside;
  }
  return "";
}

std::string quotedList(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i)
    s += (i == 0 ? "'" : i + 1 == items.size() ? " nor '" : ", '") + items[i] + "'";
  return s;
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return "[" + s + "]";
}

}  // namespace

ResolvedInputs resolveInputs(const GraspsFile& file, const GraspsInputs& inputs, bool need_mesh) {
  const std::string folder =
      inputs.grasps_path.empty() ? "" : fs::path(inputs.grasps_path).parent_path().string();
  ResolvedInputs r;
  const std::string& source = file.hand.source;
  const std::string prefix = "hand '";
  if (!inputs.hand.empty()) {
    r.hand = inputs.hand;
  } else if (source.size() > prefix.size() + 1 && source.compare(0, prefix.size(), prefix) == 0 &&
             source.back() == '\'') {
    r.hand = source.substr(prefix.size(), source.size() - prefix.size() - 1);
  } else {
    std::vector<std::string> tried;
    r.hand = locate(source, folder, tried);
    if (r.hand.empty())
      throw InputError("hand", "the grasps file's hand config (hand.source) was not found as " +
                                   quotedList(tried) + "; name the hand config to use");
  }
  if (!need_mesh) return r;
  if (!inputs.mesh.empty()) {
    r.mesh = inputs.mesh;
  } else {
    std::vector<std::string> tried;
    r.mesh = locate(file.object.file, folder, tried);
    if (r.mesh.empty())
      throw InputError("mesh", "the grasps file's object mesh (object.file) was not found as " +
                                   quotedList(tried) + "; name the mesh file to use");
  }
  return r;
}

std::vector<std::string> resolveScene(const GraspsFile& file, const GraspsInputs& inputs) {
  const std::string folder =
      inputs.grasps_path.empty() ? "" : fs::path(inputs.grasps_path).parent_path().string();
  std::vector<std::string> paths;
  for (std::size_t i = 0; i < file.run.scene.size(); ++i) {
    std::vector<std::string> tried;
    paths.push_back(locate(file.run.scene[i].file, folder, tried));
    if (paths.back().empty())
      throw InputError("run.scene[" + std::to_string(i) + "].file",
                       "the obstacle mesh was not found as " + quotedList(tried));
  }
  return paths;
}

void checkHandMatches(const GraspsFile& file, const planner::Hand& hand) {
  std::vector<std::string> names;
  for (const auto& a : hand.actuated()) names.push_back(a.name);
  const std::string which = "the hand '" + hand.name() + "' (" + hand.source() + ")";
  if (names != file.hand.joint_names)
    throw InputError("hand", which + " has the actuated joints " + joined(names) +
                                 ", the grasps file's hand '" + file.hand.name + "' has " +
                                 joined(file.hand.joint_names));
  std::vector<std::string> links = file.hand.contact_links;
  for (const auto& g : file.grasps)
    for (const auto& c : g.contacts) links.push_back(c.link);
  for (const auto& l : links)
    if (hand.linkIndex(l) < 0)
      throw InputError("hand", which + " has no link '" + l + "', which the grasps file names");
  if (!file.hand.root_link.empty() && file.hand.root_link != hand.rootLink())
    throw InputError("hand", which + " has the root link '" + hand.rootLink() + "', the grasps file's hand '" +
                                 file.hand.root_link + "'");
  if (file.hand.X_tcp_root) {
    const double d = (file.hand.X_tcp_root->matrix() - hand.rootPose().matrix()).cwiseAbs().maxCoeff();
    if (!(d <= 1e-9))
      throw InputError("hand", which + " places its root link " + roundTrip(d) +
                                   " away from the grasps file's hand.X_tcp_root (another TCP or URDF?)");
  }
}

GraspsFile withHandState(GraspsFile file, const planner::Hand& hand) {
  checkHandMatches(file, hand);
  file.hand.root_link = hand.rootLink();
  if (!file.hand.X_tcp_root) file.hand.X_tcp_root = hand.rootPose();
  const auto actuated = [&](const std::vector<std::pair<std::string, double>>& joints) {
    if (joints.size() != static_cast<std::size_t>(hand.dof()))
      throw InputError("hand", "a grasp's joint map does not list the hand's actuated joints");
    Eigen::VectorXd q(hand.dof());
    for (int i = 0; i < hand.dof(); ++i) q(i) = joints[static_cast<std::size_t>(i)].second;
    return q;
  };
  for (GraspRecord& g : file.grasps) {
    if (!g.X_object_root) g.X_object_root = g.X_object_tcp * *file.hand.X_tcp_root;
    if (g.grasp_joint_state.empty()) g.grasp_joint_state = hand.jointState(actuated(g.grasp_joints));
    if (g.pregrasp_joint_state.empty()) g.pregrasp_joint_state = hand.jointState(actuated(g.pregrasp_joints));
  }
  return file;
}

planner::Hand loadHandOf(const GraspsFile& file, const GraspsInputs& inputs) {
  planner::Hand hand = planner::loadHand(resolveInputs(file, inputs, false).hand);
  checkHandMatches(file, hand);
  return hand;
}

}  // namespace graspsynth::io
