// The hand model: a kinematic tree driven by a grasp config, forward kinematics (see hand.hpp).
#include "graspsynth/planner/hand.hpp"

#include "graspsynth/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <string>

namespace graspsynth::planner {
namespace {

// The search's stand-in for one shape: primitives and convex shapes are themselves; a mesh
// becomes its convex hull (a flat or degenerate mesh, whose hull Qhull rejects, stays).
LinkShape searchShape(const LinkShape& s, CollisionProxy proxy) {
  const geometry::TriangleMesh* mesh = s.shape.triangleMesh();
  if (s.shape.type() != geometry::Shape::Type::Mesh || !mesh || proxy == CollisionProxy::None) return s;
  try {
    return LinkShape{geometry::Shape::convex(mesh->vertices), s.X_link_shape};
  } catch (const std::exception&) {
    return s;
  }
}

}  // namespace

const char* toString(CollisionProxy proxy) {
  switch (proxy) {
    case CollisionProxy::Hull: return "hull";
    case CollisionProxy::None: return "none";
  }
  return "?";
}

Hand::Hand(KinematicTree tree, HandConfig config, std::string source)
    : config_(std::move(config)),
      links_(std::move(tree.links)),
      joints_(std::move(tree.joints)),
      source_(std::move(source)) {
  auto fail = [&](const std::string& field, const std::string& problem) {
    throw InputError(field, problem, source_);
  };
  if (links_.empty()) fail("root_link", "the hand has no links");
  auto jointIndex = [&](const std::string& name) {
    for (size_t j = 0; j < joints_.size(); ++j)
      if (joints_[j].name == name) return static_cast<int>(j);
    return -1;
  };
  for (size_t i = 0; i < config_.actuated.size(); ++i) {
    ActuatedJoint& a = config_.actuated[i];
    const std::string f = "actuated_joints[" + std::to_string(i) + "]";
    const int ji = jointIndex(a.name);
    if (ji < 0) fail(f, "no joint '" + a.name + "' below root_link '" + config_.root_link + "'");
    HandJoint& hj = joints_[ji];
    if (hj.type == HandJoint::Type::Fixed) fail(f, "joint '" + a.name + "' is fixed");
    if (hj.mimic_of >= 0) fail(f, "joint '" + a.name + "' is a mimic joint (actuate the joint it mimics)");
    if (hj.actuated >= 0) fail(f, "joint '" + a.name + "' is listed twice");
    for (double v : {a.open, a.closed})
      if (v < hj.lower - 1e-9 || v > hj.upper + 1e-9)
        fail(f, "value " + roundTrip(v) + " outside the URDF limits [" + roundTrip(hj.lower) + ", " +
                    roundTrip(hj.upper) + "] of '" + a.name + "'");
    a.joint = ji;
    hj.actuated = static_cast<int>(i);
  }
  // Joints neither actuated nor mimicking one hold their fixed_joints value, else 0 (clamped
  // into their limits).
  for (HandJoint& hj : joints_) hj.fixed_value = std::clamp(0.0, hj.lower, hj.upper);
  for (const auto& [name, value] : config_.fixed_joints) {
    const std::string f = "fixed_joints." + name;
    const int ji = jointIndex(name);
    if (ji < 0) fail(f, "no joint '" + name + "' below root_link '" + config_.root_link + "'");
    HandJoint& hj = joints_[ji];
    if (hj.type == HandJoint::Type::Fixed) fail(f, "the joint is fixed in the URDF");
    if (hj.actuated >= 0) fail(f, "the joint is actuated");
    if (hj.mimic_of >= 0) fail(f, "the joint is a mimic joint");
    if (value < hj.lower - 1e-9 || value > hj.upper + 1e-9)
      fail(f, "value " + roundTrip(value) + " outside the URDF limits [" + roundTrip(hj.lower) + ", " +
                  roundTrip(hj.upper) + "]");
    hj.fixed_value = value;
  }
  for (size_t i = 0; i < config_.contact_links.size(); ++i) {
    const std::string f = "contact_links[" + std::to_string(i) + "]";
    const int li = linkIndex(config_.contact_links[i]);
    if (li < 0) fail(f, "no link '" + config_.contact_links[i] + "' below root_link");
    if (links_[li].shapes.empty()) fail(f, "link '" + config_.contact_links[i] + "' has no collision geometry");
    links_[li].contact = true;
  }
  // Joint values are computed in an order where every mimic joint follows the joint it mimics
  // (chains of mimics allowed, cycles rejected).
  std::vector<char> placed(joints_.size(), 0);
  for (size_t pass = 0; value_order_.size() < joints_.size(); ++pass) {
    if (pass > joints_.size()) {
      for (size_t j = 0; j < joints_.size(); ++j)
        if (!placed[j]) fail("joint '" + joints_[j].name + "'", "its mimic rules form a cycle");
    }
    for (size_t j = 0; j < joints_.size(); ++j) {
      if (placed[j]) continue;
      const int m = joints_[j].mimic_of;
      if (m >= 0 && !placed[static_cast<size_t>(m)]) continue;
      placed[j] = 1;
      value_order_.push_back(static_cast<int>(j));
    }
  }
  const int tcp = linkIndex(config_.tcp_link);
  if (tcp < 0) fail("tcp_link", "no link '" + config_.tcp_link + "' below root_link");
  // X_root_tcp from FK with the TCP frame at the root (temporarily identity).
  const auto X_root_link = linkPosesFromJoints(jointValues(openJoints()));
  X_root_tcp_ = X_root_link[tcp] * config_.X_tcplink_tcp;
  for (HandLink& link : links_) {
    link.search_shapes.clear();
    for (const LinkShape& s : link.shapes) {
      link.search_shapes.push_back(searchShape(s, config_.collision_proxy));
      has_proxies_ = has_proxies_ || link.search_shapes.back().shape.type() != s.shape.type();
    }
  }
  bool any_shape = false;
  const auto poses = linkPoses(openJoints());
  for (size_t l = 0; l < links_.size(); ++l)
    for (const LinkShape& s : links_[l].search_shapes) {  // a proxy contains its shape
      any_shape = true;
      const Eigen::Isometry3d X = poses[l] * s.X_link_shape;
      reach_ = std::max(reach_, X.translation().norm() + s.shape.boundingRadius());
    }
  if (!any_shape) fail("", "the hand has no collision geometry");
  if (!(reach_ <= kMaxHandReach))
    fail("", "the hand reaches " + roundTrip(reach_) + " m from its TCP, expected at most " +
                 roundTrip(kMaxHandReach) + " m (are the URDF or config lengths in metres?)");
}

int Hand::linkIndex(const std::string& name) const {
  for (size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

Eigen::VectorXd Hand::openJoints() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) q[i] = config_.actuated[i].open;
  return q;
}
Eigen::VectorXd Hand::closedJoints() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i) q[i] = config_.actuated[i].closed;
  return q;
}
Eigen::VectorXd Hand::actuatedLower() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i)
    q[i] = std::min(config_.actuated[i].open, config_.actuated[i].closed);
  return q;
}
Eigen::VectorXd Hand::actuatedUpper() const {
  Eigen::VectorXd q(dof());
  for (int i = 0; i < dof(); ++i)
    q[i] = std::max(config_.actuated[i].open, config_.actuated[i].closed);
  return q;
}

Eigen::VectorXd Hand::jointValues(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (q.size() != dof())
    throw InputError("q", "expected " + std::to_string(dof()) + " actuated joint values, got " +
                              std::to_string(q.size()));
  Eigen::VectorXd v = Eigen::VectorXd::Zero(static_cast<int>(joints_.size()));
  for (size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].actuated >= 0) v[i] = q[joints_[i].actuated];
  for (int i : value_order_) {
    const HandJoint& j = joints_[i];
    if (j.mimic_of >= 0) v[i] = j.multiplier * v[j.mimic_of] + j.offset;
    if (j.actuated < 0 && j.mimic_of < 0) v[i] = j.fixed_value;
  }
  return v;
}

std::vector<Eigen::Isometry3d> Hand::linkPosesFromJoints(
    const Eigen::Ref<const Eigen::VectorXd>& v) const {
  std::vector<Eigen::Isometry3d> X(links_.size(), Eigen::Isometry3d::Identity());
  const Eigen::Isometry3d X_tcp_root = X_root_tcp_.inverse();
  X[0] = X_tcp_root;
  for (size_t l = 1; l < links_.size(); ++l) {
    const HandJoint& j = joints_[links_[l].parent_joint];
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    const double value = v[links_[l].parent_joint];
    if (j.type == HandJoint::Type::Prismatic)
      motion.translation() = value * j.axis;
    else if (j.type != HandJoint::Type::Fixed)
      motion.linear() = Eigen::AngleAxisd(value, j.axis).toRotationMatrix();
    X[l] = X[j.parent_link] * j.X_parent_joint * motion;
  }
  return X;
}

std::vector<std::pair<std::string, double>> Hand::jointState(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const Eigen::VectorXd values = jointValues(q);
  std::vector<std::pair<std::string, double>> state;
  for (std::size_t j = 0; j < joints_.size(); ++j)
    if (joints_[j].type != HandJoint::Type::Fixed) state.emplace_back(joints_[j].name, values(static_cast<Eigen::Index>(j)));
  return state;
}

std::vector<Eigen::Isometry3d> Hand::linkPoses(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return linkPosesFromJoints(jointValues(q));
}

}  // namespace graspsynth::planner
