// Contacts, linearized friction cones and primitive wrenches.
//
// Conventions (see README "Conventions"):
//  - Contact normals are OUTWARD surface normals; the finger pushes along the inward normal
//    n = -normal/|normal|, which is the z axis of the contact frame.
//  - Contact frame tangents: a = (1,0,0), or (0,1,0) when |a.n| > 0.9;
//    x = normalize(a - (a.n) n), y = n cross x.
//  - Cone edge j (of k) = n + mu (cos t_j x + sin t_j y), t_j = 2 pi j / k: unit normal
//    component (Ferrari-Canny, GraspIt!). EdgeNormalization::UnitLength rescales each edge to
//    length 1 instead.
//  - A wrench is (force; torque_scale * (p - torque_reference) x force). Rows 0-2 force, 3-5
//    scaled torque. Planar grasps use (fx, fy, torque_scale * tau_z).
//  - Soft contact (linearized): the k point-contact edges plus two pure-torsion wrenches,
//    force n and moment (p - r) x n +/- torsional_friction * n (before torque scaling).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace graspsynth::quality {

enum class ContactModel { Frictionless, Point, Soft };

/// Name used in JSON ("frictionless", "point", "soft").
const char* toString(ContactModel model);
/// Parses a model name; throws InputError (field contact_model) naming the value otherwise.
ContactModel contactModelFromString(const std::string& name);

enum class EdgeNormalization { UnitNormal, UnitLength };

struct Contact {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< contact point, object frame [m]
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< OUTWARD surface normal (any length > 0)
  double mu = 0.5;                                    ///< Coulomb friction coefficient
  ContactModel model = ContactModel::Point;
  double torsional_friction = 0.0;                    ///< soft contacts: max torsion / normal force [m]
  /// Largest normal force of this contact [N] (a finger's grip force): scales this contact's
  /// wrenches in the physical metrics (gravity_resistance, torque_resistance) only.
  double max_normal_force = 1.0;
  /// Contacts with the same force_group >= 0 share one normal-force budget in the physical
  /// metrics: the sum of their normal forces is at most max_normal_force (which they must give
  /// alike), as the contacts of one rigid finger share its grip force. -1: a budget of its own.
  /// The unitless metrics (L-infinity GWS, Ferrari-Canny) keep one unit budget per contact.
  int force_group = -1;
};

/// Range of cone_edges accepted.
constexpr int kMinConeEdges = 3;
constexpr int kMaxConeEdges = 256;
/// Largest friction coefficient, scaled lever arm torque_scale * |point - torque_reference| and
/// scaled torsion torque_scale * torsional_friction accepted. Beyond, the wrenches' squares and
/// W W^T overflow toward Inf (mu = 1e308 gave NaN sigma_min and force_closure false); physical
/// grasps stay far below (the planner scales levers to at most ~1).
constexpr double kMaxWrenchFactor = 1e6;

struct WrenchOptions {
  int cone_edges = 8;
  EdgeNormalization edge_normalization = EdgeNormalization::UnitNormal;
  Eigen::Vector3d torque_reference = Eigen::Vector3d::Zero();  ///< object frame [m]
  double torque_scale = 1.0;  ///< multiplies torques; the planner passes 1/max_radius
  bool planar = false;        ///< 2D grasp: points/normals in the xy plane, wrench (fx, fy, tau_z)
};

/// The primitive wrenches of a grasp: a dim x N matrix, columns grouped by contact.
struct WrenchSet {
  int dim = 6;                       ///< 6, or 3 for planar grasps
  Eigen::MatrixXd wrenches;          ///< dim x N, force rows first, scaled torque rows last
  std::vector<int> contact_begin;    ///< size m+1: contact i owns columns [begin[i], begin[i+1])
  double torque_scale = 1.0;         ///< the scale applied to the torque rows
  /// Per contact: its max_normal_force [N] and mu (empty: 1 and unknown, as for a set built by
  /// hand). Per column: the normal component of the column's force (1 for unit-normal edges;
  /// empty: 1). They let the physical metrics and min_friction work from the set alone.
  std::vector<double> max_normal_force, mu;
  /// Per contact: its Contact::force_group (empty, or not one per contact: every contact a
  /// budget of its own).
  std::vector<int> force_group;
  Eigen::RowVectorXd normal_force;
  int contactCount() const { return static_cast<int>(contact_begin.size()) - 1; }
  int size() const { return static_cast<int>(wrenches.cols()); }
};

/// Validates the options; throws InputError naming the field ("cone_edges", "torque_scale").
void validate(const WrenchOptions& options);
/// Validates contacts and options; throws InputError naming the offending field
/// ("contacts[2].normal", "cone_edges").
void validate(const std::vector<Contact>& contacts, const WrenchOptions& options);

/// Contact frame (columns x, y, n) for an OUTWARD normal (n = inward unit normal), by the
/// tangent-frame convention of core/frames.hpp.
Eigen::Matrix3d contactFrame(const Eigen::Vector3d& outward_normal);

/// Primitive wrenches of all contacts (validates first).
/// Planar grasps: per point contact exactly the two cone edges n +/- mu t (t = (-n_y, n_x)),
/// frictionless one column; soft contacts are not defined in the plane (rejected).
WrenchSet primitiveWrenches(const std::vector<Contact>& contacts, const WrenchOptions& options);

/// Grasp map G (dim x sum of contact force dimensions): maps contact-frame force components
/// (x, y, n per point contact; plus torsion about n for soft; n only for frictionless) to object
/// wrenches, with the same torque reference and scale as primitiveWrenches.
Eigen::MatrixXd graspMap(const std::vector<Contact>& contacts, const WrenchOptions& options);

}  // namespace graspsynth::quality
