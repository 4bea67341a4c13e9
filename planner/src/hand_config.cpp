// Grasp configs (JSON, read with core's JSON kit) and loadHand, the one-call entry that joins a
// config to its URDF (see hand_loader.hpp).
#include "graspsynth/planner/hand_loader.hpp"

#include "builtin_hands.hpp"
#include "graspsynth/core/error.hpp"
#include "graspsynth/core/json.hpp"

#include <Eigen/Geometry>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace graspsynth::planner {
namespace {

namespace fs = std::filesystem;
using json::Field;

constexpr double kPi = 3.14159265358979323846;

const std::vector<std::string> kConfigFields = {  // README "Hand config fields" has one row each
    "name", "urdf", "package_dirs", "root_link", "tcp_link", "tcp_offset", "approach_axis",
    "closing_axis", "actuated_joints", "contact_links", "mu", "max_width", "contact_model",
    "torsional_friction", "antipodal", "standoff", "pregrasp_distance", "mesh_dirs",
    "fixed_joints", "description", "symmetry", "grip_force", "collision_proxy"};

Eigen::Isometry3d xyzRpy(const Eigen::Vector3d& xyz, const Eigen::Vector3d& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = xyz;
  X.linear() = (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
                   .toRotationMatrix();
  return X;
}

std::string readFile(const std::string& path, const std::string& field, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(field, path + ": cannot open " + what + " (" + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A relative path of the config resolved against the config's folder.
std::string resolved(const std::string& path, const std::string& base_dir) {
  fs::path p = path;
  if (p.is_relative() && !base_dir.empty()) p = fs::path(base_dir) / p;
  return p.lexically_normal().string();
}

// A unit direction in the TCP frame: finite, non-zero (normalised with a scaled norm, so that
// huge or tiny entries neither overflow nor vanish).
Eigen::Vector3d direction(const Field& f) {
  const Eigen::Vector3d v = f.vec3();
  const double len = v.stableNorm();
  if (!(len > 0) || !std::isfinite(len)) f.fail("zero vector, expected a direction");
  return v / len;
}

// Angles in radians: a value beyond 2 pi is almost certainly degrees.
Eigen::Vector3d angles(const Field& f) {
  const Eigen::Vector3d v = f.vec3();
  for (int i = 0; i < 3; ++i)
    if (std::abs(v[i]) > 2 * kPi + 1e-9)
      f.fail(roundTrip(v[i]) + " is outside [-2 pi, 2 pi]: angles are in radians (degrees given?)");
  return v;
}

std::string nonEmptyString(const Field& f) {
  const std::string s = f.string();
  if (s.empty()) f.fail("empty, expected a name");
  return s;
}

}  // namespace

const std::vector<std::string>& handConfigFields() { return kConfigFields; }

HandConfig parseHandConfig(const std::string& json_text, const std::string& base_dir,
                           const std::string& source, std::string& urdf_xml,
                           std::map<std::string, std::string>& package_dirs) {
  const json::Json doc = json::parse(json_text, source);
  HandConfig c;
  try {
    const Field root(doc, "");
    if (!doc.is_object()) throw InputError("", "expected a JSON object, got " + json::typeName(doc));
    root.onlyKeys(kConfigFields);
    c.name = root.has("name") ? nonEmptyString(root.at("name")) : fs::path(source).stem().string();
    if (auto f = root.find("package_dirs"))
      for (const auto& [package, dir] : f->requireObject("an object {package: folder}").members())
        package_dirs[package] = resolved(dir.string(), base_dir);
    if (auto f = root.find("urdf")) {
      const std::string path = resolved(f->string(), base_dir);
      c.urdf_path = fs::absolute(path).lexically_normal().string();
      urdf_xml = readFile(path, "urdf", "the URDF file");
      c.mesh_dirs.push_back(fs::absolute(path).lexically_normal().parent_path().string());
    } else if (urdf_xml.empty()) {
      throw InputError("urdf", "missing (path of the hand's URDF file)");
    }
    if (auto f = root.find("mesh_dirs")) {
      f->requireArray(-1, "folders");
      for (std::size_t i = 0; i < f->size(); ++i) c.mesh_dirs.push_back(resolved((*f)[i].string(), base_dir));
    }
    if (auto f = root.find("fixed_joints"))
      for (const auto& [joint, value] : f->requireObject("an object {joint: value}").members())
        c.fixed_joints[joint] = value.number();
    c.root_link = nonEmptyString(root.at("root_link"));
    c.tcp_link = root.has("tcp_link") ? nonEmptyString(root.at("tcp_link")) : c.root_link;
    if (auto f = root.find("tcp_offset")) {
      f->requireObject("{\"xyz\": [x, y, z], \"rpy\": [r, p, y]}");
      f->onlyKeys({"xyz", "rpy"});
      const Eigen::Vector3d xyz = f->has("xyz") ? f->at("xyz").vec3() : Eigen::Vector3d::Zero();
      if (!(xyz.cwiseAbs().maxCoeff() <= kMaxHandReach))
        f->at("xyz").fail("beyond " + roundTrip(kMaxHandReach) + " m (lengths are in metres)");
      const Eigen::Vector3d rpy = f->has("rpy") ? angles(f->at("rpy")) : Eigen::Vector3d::Zero();
      c.X_tcplink_tcp = xyzRpy(xyz, rpy);
    }
    if (auto f = root.find("approach_axis")) c.approach_axis = direction(*f);
    if (auto f = root.find("closing_axis")) c.closing_axis = direction(*f);
    if (std::abs(c.approach_axis.dot(c.closing_axis)) > 1e-6)
      throw InputError("closing_axis", "must be perpendicular to approach_axis");
    const Field actuated = root.at("actuated_joints", "a non-empty array of {\"name\", \"open\", \"closed\"}");
    actuated.requireArray(-1, "{\"name\", \"open\", \"closed\"}");
    if (actuated.size() == 0) actuated.fail("empty, expected at least one joint");
    for (std::size_t i = 0; i < actuated.size(); ++i) {
      const Field a = actuated[i];
      a.requireObject("{\"name\", \"open\", \"closed\"}");
      a.onlyKeys({"name", "open", "closed"});
      ActuatedJoint aj;
      aj.name = nonEmptyString(a.at("name"));
      aj.open = a.at("open").number();
      aj.closed = a.at("closed").number();
      if (aj.open == aj.closed) a.fail("open equals closed");
      c.actuated.push_back(aj);
    }
    const Field contacts = root.at("contact_links", "a non-empty array of link names");
    contacts.requireArray(-1, "link names");
    if (contacts.size() == 0) contacts.fail("empty, expected at least one link");
    for (std::size_t i = 0; i < contacts.size(); ++i) c.contact_links.push_back(nonEmptyString(contacts[i]));
    if (auto f = root.find("mu")) c.mu = f->number(0, 100);
    if (auto f = root.find("max_width")) c.max_width = f->number(0, kMaxHandReach);
    if (auto f = root.find("contact_model")) {
      try {
        c.contact_model = quality::contactModelFromString(f->string());
      } catch (const InputError& e) {
        f->fail(e.problem());
      }
    }
    if (auto f = root.find("torsional_friction")) c.torsional_friction = f->number(0, 1);
    if (auto f = root.find("grip_force")) {
      c.grip_force = f->number(0, 1e5);
      if (!(c.grip_force > 0)) f->fail("0 is invalid, expected a grip force > 0 [N]");
    }
    if (auto f = root.find("antipodal")) c.antipodal = f->boolean();
    if (auto f = root.find("standoff")) {
      f->requireArray(2, "numbers [min, max] in metres");
      c.standoff_min = (*f)[0].number(-kMaxHandReach, kMaxHandReach);
      c.standoff_max = (*f)[1].number(-kMaxHandReach, kMaxHandReach);
      if (c.standoff_min > c.standoff_max) f->fail("min > max");
    }
    if (auto f = root.find("pregrasp_distance")) c.pregrasp_distance = f->number(0, kMaxHandReach);
    if (auto f = root.find("collision_proxy")) {
      const std::string name = f->string();
      if (name == "hull") c.collision_proxy = CollisionProxy::Hull;
      else if (name == "none") c.collision_proxy = CollisionProxy::None;
      else f->fail("'" + name + "' is unknown, expected \"hull\" or \"none\"");
    }
    if (auto f = root.find("symmetry")) {
      f->requireObject("{\"axis\": \"approach\" | \"closing\" | [x, y, z], \"order\": N}");
      f->onlyKeys({"axis", "order"});
      c.symmetry.order = static_cast<int>(f->at("order").integer(1, 12));
      const Field axis = f->at("axis");
      if (axis.value().is_string()) {
        const std::string name = axis.string();
        if (name == "approach") c.symmetry.axis = c.approach_axis;
        else if (name == "closing") c.symmetry.axis = c.closing_axis;
        else axis.fail("'" + name + "' is unknown, expected \"approach\", \"closing\" or [x, y, z]");
      } else {
        c.symmetry.axis = direction(axis);
      }
    }
  } catch (const InputError& e) {
    throw e.within(source);
  }
  return c;
}

Hand loadHandFromUrdf(const std::string& urdf_xml, const HandConfig& config,
                      const std::map<std::string, std::string>& package_dirs,
                      const std::string& base_dir, const std::string& source) {
  MeshSearch meshes{package_dirs, config.mesh_dirs, base_dir};
  return Hand(readUrdf(urdf_xml, config.root_link, meshes, source), config, source);
}

std::vector<Eigen::Matrix3d> HandSymmetry::rotations() const {
  std::vector<Eigen::Matrix3d> out;
  for (int k = 0; k < std::max(order, 1); ++k)
    out.push_back(Eigen::AngleAxisd(2 * kPi * k / std::max(order, 1), axis.normalized()).toRotationMatrix());
  return out;
}

std::vector<std::string> builtinHandNames() { return {"parallel-jaw", "three-finger"}; }

namespace {

std::string builtinNames() {
  std::string names;
  for (const auto& n : builtinHandNames()) names += (names.empty() ? "" : ", ") + n;
  return names;
}

}  // namespace

std::string builtinHandUrdf(const std::string& name) {
  std::string urdf_xml, config_json;
  if (!builtinHand(name, urdf_xml, config_json))
    throw InputError("hand", "'" + name + "' is not a built-in hand (" + builtinNames() + ")");
  return urdf_xml;
}

Hand loadHand(const std::string& name_or_path) {
  std::string urdf_xml, config_json;
  std::string base_dir, source = name_or_path;
  if (builtinHand(name_or_path, urdf_xml, config_json)) {
    source = "hand '" + name_or_path + "'";
  } else {
    std::error_code ec;
    if (!fs::is_regular_file(name_or_path, ec)) {
      throw InputError("hand", "'" + name_or_path + "' is neither a built-in hand (" + builtinNames() +
                                   ") nor a readable config file");
    }
    try {
      config_json = readFile(name_or_path, "", "the hand config");
    } catch (const InputError& e) {
      throw InputError("hand", e.problem());
    }
    base_dir = fs::absolute(fs::path(name_or_path)).parent_path().string();
  }
  std::map<std::string, std::string> package_dirs;
  const HandConfig config = parseHandConfig(config_json, base_dir, source, urdf_xml, package_dirs);
  return loadHandFromUrdf(urdf_xml, config, package_dirs, base_dir, source);
}

}  // namespace graspsynth::planner
