// Robot hands for grasp planning: the hand model, a kinematic tree (links with collision
// shapes, joints) plus a grasp config naming the TCP, approach and closing axes, actuated joints
// with open/closed values, the links that may touch the object, friction and the pad contact
// model. Where the tree and config come from (URDF via urdfdom, JSON) is hand_loader.hpp's
// business; loadHand() below is the one-call entry.
//
// Frames: every link pose the hand returns is X_tcp_link, the pose of the link in the TCP frame.
// The TCP frame is the config's tcp_link (optionally offset); approach_axis and closing_axis are
// unit vectors in the TCP frame. Joint values are SI (rad for revolute, m for prismatic).
#pragma once

#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/quality/wrench.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace graspsynth::planner {

/// One collision shape of a link, placed in the link frame.
struct LinkShape {
  geometry::Shape shape;
  Eigen::Isometry3d X_link_shape = Eigen::Isometry3d::Identity();
};

struct HandLink {
  std::string name;
  int parent_joint = -1;        ///< index into Hand::joints(); -1 for the root link
  std::vector<LinkShape> shapes;  ///< the collision geometry as described (URDF)
  /// What the planner's search closes and collision-checks: `shapes` with every mesh shape
  /// replaced by its conservative proxy (HandConfig::collision_proxy), which contains it. The
  /// grasps a plan returns are re-evaluated on `shapes` (README "Mesh hands").
  std::vector<LinkShape> search_shapes;
  bool contact = false;         ///< listed in contact_links: may touch the object
};

struct HandJoint {
  enum class Type { Fixed, Revolute, Continuous, Prismatic };
  std::string name;
  Type type = Type::Fixed;
  int parent_link = -1, child_link = -1;
  Eigen::Isometry3d X_parent_joint = Eigen::Isometry3d::Identity();  ///< joint origin
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                    ///< unit, joint frame
  double lower = 0.0, upper = 0.0;
  int mimic_of = -1;            ///< index of the joint this one mimics, -1 if none
  double multiplier = 1.0, offset = 0.0;
  int actuated = -1;            ///< index into Hand::actuated() when this joint is actuated
  double fixed_value = 0.0;     ///< value when neither actuated nor mimicking (config fixed_joints)
};

struct ActuatedJoint {
  std::string name;
  int joint = -1;               ///< index into Hand::joints()
  double open = 0.0, closed = 0.0;
};

/// Turns of the TCP frame that leave the hand the same (a parallel jaw after a half turn about
/// its approach axis, a three-finger hand after a third): rotations by 2 pi k / order, k = 0 ..
/// order-1, about `axis` (unit, TCP frame, through the TCP). Grasps that differ by one of them
/// are the same grasp (poseDistance). order 1: no symmetry.
struct HandSymmetry {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int order = 1;
  /// R_k = rotation by 2 pi k / order about axis, k = 0 .. order-1 (identity first).
  std::vector<Eigen::Matrix3d> rotations() const;
};

/// Stand-in for a mesh collision shape during the search (config "collision_proxy"); each
/// contains the mesh, so a proxy clear of the object means the mesh is clear.
enum class CollisionProxy {
  Hull,  ///< the mesh's convex hull (default)
  None,  ///< the mesh itself (exact throughout, slow)
};
const char* toString(CollisionProxy proxy);

/// Grasp config: the part of a hand description that URDF does not hold.
struct HandConfig {
  std::string name;
  std::string root_link;
  /// The URDF file the config names (absolute, as resolved against the config's folder);
  /// empty for a built-in hand.
  std::string urdf_path;
  std::string tcp_link;                                       ///< empty = root_link
  Eigen::Isometry3d X_tcplink_tcp = Eigen::Isometry3d::Identity();  ///< optional tcp offset
  Eigen::Vector3d approach_axis = Eigen::Vector3d::UnitZ();   ///< TCP frame
  Eigen::Vector3d closing_axis = Eigen::Vector3d::UnitY();    ///< TCP frame, normal to approach
  std::vector<ActuatedJoint> actuated;                         ///< name, open, closed
  std::vector<std::string> contact_links;
  double mu = 0.5;
  double max_width = 0.0;      ///< parallel jaw: largest opening between the pads [m]; 0 = n/a
  quality::ContactModel contact_model = quality::ContactModel::Soft;
  double torsional_friction = 0.005;  ///< soft pads: max torsion / normal force [m]
  /// Normal force each finger (rigid body) presses with at closing [N] (a gripper's grasping
  /// force): the max_normal_force its contacts share in the physical metrics (payload_kg) and
  /// the force limit of `validate`.
  double grip_force = 10.0;
  bool antipodal = false;             ///< candidate generation uses antipodal pairs
  double standoff_min = 0.0, standoff_max = 0.03;  ///< TCP to surface point along approach [m]
  double pregrasp_distance = 0.05;    ///< pre-grasp: backed off along -approach [m]
  /// Folders searched, in order, for relative mesh filenames of the URDF: the URDF file's folder,
  /// then the config's `mesh_dirs` (relative to the config file).
  std::vector<std::string> mesh_dirs;
  /// Values of joints that are neither actuated nor mimic joints (others of those stay at 0,
  /// clamped into their limits), e.g. a thumb's opposition or a finger spread.
  std::map<std::string, double> fixed_joints;
  HandSymmetry symmetry;              ///< config "symmetry": {"axis": "approach", "order": 2}
  CollisionProxy collision_proxy = CollisionProxy::Hull;  ///< config "collision_proxy"
};

/// Largest distance from the TCP to any collision geometry of an open hand [m]: a larger hand
/// is taken for a unit error (millimetres read as metres).
inline constexpr double kMaxHandReach = 10.0;

/// A kinematic tree: links[0] is the root, parents come before children; each joint's
/// parent_link/child_link index into links, each non-root link's parent_joint into joints.
struct KinematicTree {
  std::vector<HandLink> links;
  std::vector<HandJoint> joints;
};

/// Immutable hand model: kinematic tree of the root link's subtree, collision shapes, config.
class Hand {
 public:
  /// The model of `tree` driven by `config`: resolves the config's joint and link names in the
  /// tree (actuated joints within their limits and not mimic/fixed, fixed_joints values,
  /// contact links with geometry, the TCP link), then the TCP frame and the reach. Throws
  /// InputError (context `source`) naming the field.
  Hand(KinematicTree tree, HandConfig config, std::string source);

  const std::string& name() const { return config_.name; }
  const HandConfig& config() const { return config_; }
  const std::vector<HandLink>& links() const { return links_; }     ///< parents before children
  const std::vector<HandJoint>& joints() const { return joints_; }
  const std::vector<ActuatedJoint>& actuated() const { return config_.actuated; }
  int dof() const { return static_cast<int>(config_.actuated.size()); }
  const std::string& tcpLink() const { return config_.tcp_link; }
  const std::string& source() const { return source_; }
  int linkIndex(const std::string& name) const;  ///< -1 when absent

  Eigen::VectorXd openJoints() const;
  Eigen::VectorXd closedJoints() const;
  /// Lower/upper bounds of each actuated joint (min/max of open, closed and URDF limits).
  Eigen::VectorXd actuatedLower() const;
  Eigen::VectorXd actuatedUpper() const;

  /// Values of every joint (Hand::joints() order) for the actuated values q (mimic applied).
  Eigen::VectorXd jointValues(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// X_tcp_link of every link for full joint values (from jointValues()).
  std::vector<Eigen::Isometry3d> linkPosesFromJoints(
      const Eigen::Ref<const Eigen::VectorXd>& joint_values) const;
  /// X_tcp_link of every link for actuated values q.
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// The root link (links()[0]) and its pose in the TCP frame, X_tcp_root: constant, the TCP
  /// frame is fixed to the root link (placed at the open configuration if the TCP link moves).
  const std::string& rootLink() const { return links_.front().name; }
  Eigen::Isometry3d rootPose() const { return X_root_tcp_.inverse(); }
  /// Name and value of every moving joint (revolute, continuous, prismatic; mimic joints
  /// included, value = multiplier * mimicked + offset) for actuated values q, in joints() order
  /// [rad, m].
  std::vector<std::pair<std::string, double>> jointState(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// True when some link's search_shapes differ from its shapes (a mesh link with a proxy).
  bool hasProxies() const { return has_proxies_; }

  /// Bounding radius of all collision geometry about the TCP at the open configuration [m].
  double reach() const { return reach_; }

 private:
  HandConfig config_;
  std::vector<HandLink> links_;
  std::vector<HandJoint> joints_;
  std::vector<int> value_order_;  ///< joints, each mimic after the joint it mimics
  Eigen::Isometry3d X_root_tcp_ = Eigen::Isometry3d::Identity();
  std::string source_;
  double reach_ = 0.0;
  bool has_proxies_ = false;
};

/// Names of the built-in hands ("parallel-jaw", "three-finger").
std::vector<std::string> builtinHandNames();

/// The URDF of a built-in hand (its kinematics and collision geometry, metres and radians), as
/// `graspsynth hand urdf` writes it. Throws InputError (field "hand") for another name.
std::string builtinHandUrdf(const std::string& name);

/// Loads a built-in hand by name, or a JSON grasp config file (its "urdf" path and
/// "package_dirs" are relative to the config file). Throws InputError (field "hand" when the
/// name is neither; else context the config file) naming the problem.
Hand loadHand(const std::string& name_or_config_path);


}  // namespace graspsynth::planner
