// One grasp candidate, end to end: place the open hand at X_object_tcp, close the actuated
// joints until the fingers touch (conservative advancement on FCL distances), read the contacts
// (points on the mesh, outward mesh normals, object frame) and score them with quality/.
#pragma once

#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/quality/quality.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace graspsynth::planner {

/// Half-space n . p >= offset (object frame) the hand must stay in (a table top).
struct SupportPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< unit, pointing to the free side
  double offset = 0.0;
};

/// Parses "z=0", "-z=0.1", "x=-0.02" (axis, optional minus for the free side below) or
/// "nx,ny,nz,d" (free side n . p >= d). Throws std::invalid_argument naming the value.
SupportPlane parseSupportPlane(const std::string& text);

/// The table under an object: the plane with normal `up` (unit) through the mesh's lowest vertex
/// along -up, free side above.
SupportPlane planeBelow(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& up);

/// Parses an up direction: "x", "y", "z", "-x", "-y", "-z" or "nx,ny,nz" (normalised). Throws
/// InputError (field table_up) naming the value.
Eigen::Vector3d parseUp(const std::string& text);

/// Approach directions (the TCP's approach axis in the object frame) at most half_angle from
/// direction.
struct ApproachCone {
  Eigen::Vector3d direction = -Eigen::Vector3d::UnitZ();  ///< unit, object frame
  double half_angle = 0.5;                               ///< rad, in (0, pi]
  bool contains(const Eigen::Vector3d& approach) const;  ///< within half_angle (+1e-9 rad)
};

/// Parses "DX,DY,DZ:DEG" (direction, half angle in degrees, 0 < DEG <= 180), e.g. "0,0,-1:30"
/// for top-down within 30 degrees. Throws InputError (field approach_cone) naming the value.
ApproachCone parseApproachCone(const std::string& text);

struct GraspContact {
  std::string link;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< on the mesh surface, object frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ(); ///< outward unit mesh normal
  double mu = 0.5;
  quality::ContactModel model = quality::ContactModel::Soft;
  double torsional_friction = 0.0;
  double gap = 0.0;  ///< distance pad - surface when closing stopped [m]
  /// The hand's rigid body the contact is on (a link and the links fixed to it), as the index
  /// of its link whose parent joint moves (0 for the root's body); -1 when unknown. The
  /// contacts of one body share its grip force in the physical metrics
  /// (quality::Contact::force_group).
  int body = -1;
};

struct EvaluatorOptions {
  double contact_tolerance = 1.0e-3;  ///< a contact link this close to the surface touches [m]
  double stop_distance = 3.0e-4;      ///< closing stops once a finger is this close [m]
  double penetration_tolerance = 1.0e-3;  ///< allowed hand-plane overlap [m]
  int max_closing_steps = 40;
  double merge_distance = 2.0e-3;     ///< contacts of one rigid body (a link and the links fixed to it) closer than this are merged [m]
  int cone_edges = 8;
  unsigned metrics = quality::kForceClosure | quality::kEpsilonL1;  ///< during the search
  quality::Metric score_metric = quality::kEpsilonL1;
  std::optional<SupportPlane> support_plane;
  quality::Method quality_method = quality::Method::Fast;  ///< GWS method of every score
  /// Reject grasps with a point inside a hand shape (its centre; a hull's vertex mean) inside the
  /// object, one per shape but where a shape of the same rigid body holds two (the collision
  /// tests only see surface crossings, so a shape wholly inside a closed object is no
  /// collision). Only meaningful for closed meshes; planGrasps turns it off when a part of the
  /// mesh is open.
  bool reject_inside = true;
  /// Normal force per rigid body (shared by its contacts) for the physical metrics [N]; 0: the
  /// hand config's grip_force.
  double grip_force = 0.0;
  /// Close and check the links' described shapes (HandLink::shapes) instead of the search's
  /// proxies (HandLink::search_shapes): the exact re-evaluation of the grasps a plan returns.
  bool exact_shapes = false;
};

/// What became of a candidate. ScoringFailed: the quality module could not score its contacts
/// (a numerical failure), counted and reported, never silent.
/// Validates evaluator options (throws InputError naming the field).
void validate(const EvaluatorOptions& options);

/// OpenHandCollides, GraspCollides: with the object; PlaneCollides: the closed hand with the
/// support plane; OpenHandHitsPlane, OpenHandHitsObstacle, GraspHitsObstacle: the open hand with
/// the plane, the open or closed hand with an obstacle (each counted only when the hand is clear
/// of the object, and of the plane for obstacles).
enum class CandidateStatus {
  ForceClosure, NotForceClosure, OpenHandCollides, TooFewContacts, GraspCollides, PlaneCollides,
  ScoringFailed, OpenHandHitsPlane, OpenHandHitsObstacle, GraspHitsObstacle
};
inline constexpr int kCandidateStatusCount = 10;
/// "force_closure", "not_force_closure", "open_hand_collides", "too_few_contacts",
/// "grasp_collides", "plane_collides", "scoring_failed", "open_hand_hits_plane",
/// "open_hand_hits_obstacle", "grasp_hits_obstacle".
const char* toString(CandidateStatus status);
/// Every status, in enum order.
const std::array<CandidateStatus, kCandidateStatusCount>& allCandidateStatuses();
/// Candidates per status, indexed by the enum value.
struct StatusCounts {
  std::array<long, kCandidateStatusCount> counts{};
  long& operator[](CandidateStatus s) { return counts[static_cast<std::size_t>(s)]; }
  long operator[](CandidateStatus s) const { return counts[static_cast<std::size_t>(s)]; }
  StatusCounts& operator+=(const StatusCounts& o) {
    for (std::size_t i = 0; i < counts.size(); ++i) counts[i] += o.counts[i];
    return *this;
  }
  long total() const;
};

/// Noise of the robust trials (defaults: Dex-Net's robust Ferrari-Canny parameters, README
/// "Robust quality"): Gaussian, per axis.
struct RobustNoise {
  double translation = 0.01;      ///< object position [m] (Dex-Net sigma_obj_trans)
  double rotation = 0.01;         ///< object orientation about the COM [rad] (sigma_obj_rot)
  double mu = 0.1;                ///< friction coefficient, clamped at 0 (sigma_friction_coef)
  double center_of_mass = 0.005;  ///< centre of mass [m] (Dex-Net's sigma_obj_com is off by default)
};

/// A grasp's perturbed trials: the object displaced by the noise, the hand re-placed and
/// re-closed, contacts re-read and re-scored with the sampled mu and centre of mass.
struct RobustQuality {
  int samples = 0;
  RobustNoise noise;
  double p_force_closure = 0.0;   ///< fraction of trials that are force-closure
  double p_gravity_margin = 0.0;  ///< fraction with gravity_margin >= 1
  double mean = 0.0, p10 = 0.0;   ///< of the ranking metric (0 in a failed trial); p10 = 10th percentile
};

/// What a trial changes in scoring: each contact's mu (torsional friction scaled with it) and the
/// torque reference (the centre of mass).
struct ScoringOverrides {
  std::optional<double> mu;
  std::optional<Eigen::Vector3d> center_of_mass;
};

struct GraspCandidate {
  CandidateStatus status = CandidateStatus::TooFewContacts;
  Eigen::Isometry3d X_object_tcp = Eigen::Isometry3d::Identity();  ///< at the grasp
  Eigen::VectorXd pregrasp_joints;  ///< actuated, open
  Eigen::VectorXd grasp_joints;     ///< actuated, after closing
  std::vector<GraspContact> contacts;
  quality::QualityResult quality;
  double score = 0.0;
  double width = -1.0;              ///< parallel jaw opening at the grasp [m]; < 0 n/a
  double quality_s = 0.0;           ///< time evaluate() spent scoring the contacts [s]
  /// Unit, object frame: how the closed hand leaves with the object (planGrasps sets it: up along
  /// the support plane's normal when there is one, else back along -approach).
  Eigen::Vector3d retreat_direction = Eigen::Vector3d::Zero();
  /// gravity_resistance / 9.81 with each rigid body's contacts sharing the hand's grip_force
  /// [kg]; < 0 n/a.
  double payload_kg = -1.0;
  double gravity_margin = -1.0;     ///< payload_kg / object mass; >= 1 holds in any orientation
  std::optional<RobustQuality> robust;
  bool forceClosure() const { return status == CandidateStatus::ForceClosure; }
};

/// The first contact of a translating finger shape, found by sweeping it along its straight
/// closing path (GraspEvaluator::close). Object frame, so still valid after the hand re-centres.
struct SweptShape {
  int link = -1, shape = -1;          ///< index into Hand::links() and that link's shapes
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  ///< unit sweep direction, object frame
  double travel = 0.0;                ///< length of the full sweep (open -> closed) [m]
  /// The first contact, none when the path is free up to where it matters: the mover's stop
  /// plus max(stop_distance / 2, contact_tolerance) (a contact beyond changes nothing).
  std::optional<geometry::SweepHit> hit;
  double gap = 0.0;                   ///< distance left along the sweep after closing [m]
};

/// The hand after closing at a pose (GraspEvaluator::close).
struct ClosedHand {
  Eigen::Isometry3d X_object_tcp = Eigen::Isometry3d::Identity();  ///< after re-centring
  Eigen::VectorXd joint_values;        ///< every joint (Hand::joints() order)
  Eigen::VectorXd grasp_joints;        ///< actuated joints
  std::vector<Eigen::Isometry3d> X_tcp_link;  ///< link poses at joint_values
  std::vector<SweptShape> swept;       ///< shapes of translating fingers
  /// Per link: its distance to the object when closing measured it at the final joint values
  /// (rotating fingers), else -inf (unknown).
  std::vector<double> link_gap;
  /// Per link and shape: the nearest object triangle closing last measured (empty or -1:
  /// none), the proximity queries' hint for reading the contacts.
  std::vector<std::vector<int>> nearest_triangle;
};

/// Wrench options used for every score: torque about the COM, scaled by 1/max_radius.
quality::WrenchOptions wrenchOptionsFor(const Eigen::Vector3d& center_of_mass, double max_radius,
                                        int cone_edges);

/// Quality contacts from grasp contacts.
std::vector<quality::Contact> toQualityContacts(const std::vector<GraspContact>& contacts);


/// Immutable evaluator of candidates for one hand and one object; all methods are const and
/// thread-safe (the hand, object and options are shared read-only).
class GraspEvaluator {
 public:
  /// `obstacles` (object frame; may be null): scene meshes the hand must not touch.
  GraspEvaluator(const Hand& hand, const geometry::ObjectProximity& object,
                 const Eigen::Vector3d& center_of_mass, double max_radius,
                 const EvaluatorOptions& options,
                 const geometry::ObjectProximity* obstacles = nullptr);

  /// What the hand at X_object_tcp with actuated values q hits first of: the object, the support
  /// half-space (beyond penetration_tolerance), the obstacles (when `with_obstacles`).
  enum class Hit { None, Object, Plane, Obstacle };
  /// `swept` (may be null): shapes a closing swept to their pose at q (ClosedHand::swept),
  /// clear of the object by the exact sweep, whose object check is skipped.
  Hit hit(const Eigen::Isometry3d& X_object_tcp, const Eigen::Ref<const Eigen::VectorXd>& q,
          bool with_obstacles = true, const std::vector<SweptShape>* swept = nullptr) const;
  /// hit() != None.
  bool collides(const Eigen::Isometry3d& X_object_tcp, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// True when the hand touches an obstacle (false without obstacles).
  bool hitsObstacle(const Eigen::Isometry3d& X_object_tcp, const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// Closing moves the TCP (opposed prismatic pairs re-centre), so obstacles are checked for the
  /// open hand at the closed pose, in evaluate(), not at the sampled one.
  bool recentres() const { return !pairs_.empty(); }

  /// Full evaluation of a grasp pose (hand open there, then closed): close, readContacts, the
  /// closed-hand collision checks, score. check_open_hand = false skips the open-hand
  /// collision test when the caller (the OMPL validity checker) did it (obstacles included,
  /// unless the hand recentres(): then the open hand is checked against them at the closed pose);
  /// the closed-hand check relies on it for the shapes the closing swept (clear at the start,
  /// clear along the sweep).
  GraspCandidate evaluate(const Eigen::Isometry3d& X_object_tcp, bool check_open_hand = true,
                          const ScoringOverrides* overrides = nullptr) const;

  /// Closes every actuated joint from open until its fingers touch (translating fingers by an
  /// exact sweep, stopping stop_distance/2 short; rotating ones by conservative advancement to
  /// within stop_distance), then re-centres opposed prismatic pairs along their closing line.
  ClosedHand close(const Eigen::Isometry3d& X_object_tcp) const;

  /// The contacts of a closed hand: each contact-link shape within contact_tolerance of the
  /// surface, at the centre of its touching patch (object frame), with the outward normal of
  /// the face touched; at an edge or vertex of the mesh, the finger's own surface normal there
  /// (README "How a candidate is made and scored").
  std::vector<GraspContact> readContacts(const ClosedHand& closed) const;

  /// Pad opening of a one-joint jaw with max_width for actuated values q [m]; -1 otherwise.
  double jawWidth(const Eigen::Ref<const Eigen::VectorXd>& q) const;

  /// Scores contacts with the given metrics (e.g. all, for the output), the contacts of each
  /// rigid body (GraspContact::body) sharing the hand's grip_force as their max_normal_force
  /// (quality::Contact::force_group); nullopt when the quality module fails
  /// numerically (a NumericalError: then `error`, when given, holds its message).
  std::optional<quality::QualityResult> score(const std::vector<GraspContact>& contacts,
                                              unsigned metrics, std::string* error = nullptr,
                                              const ScoringOverrides* overrides = nullptr) const;

  /// The closing motions, one per actuated joint (two for an opposed prismatic pair): mover k
  /// moves `moverJoints(k)` linearly from the open to the closed values as t goes 0 -> 1, and no
  /// point of link l moves faster than moverLinkSpeed(k, l) [m per unit t] whatever the other
  /// joints' values (0: the mover does not move the link). Conservative advancement steps by it.
  int moverCount() const { return static_cast<int>(movers_.size()); }
  const std::vector<int>& moverJoints(int k) const { return movers_[k].joints; }
  double moverLinkSpeed(int k, int link) const;

  /// How many points reject_inside tests per candidate (one per shape, less those a shape of
  /// the same rigid body covers: EvaluatorOptions::reject_inside).
  std::size_t insideCheckCount() const { return inside_checks_.size(); }

  const Hand& hand() const { return hand_; }
  const geometry::ObjectProximity& object() const { return object_; }
  const quality::WrenchOptions& wrenchOptions() const { return wrench_options_; }
  const EvaluatorOptions& options() const { return options_; }

 private:
  // One independently closing finger: its joints move from v_open to v_closed as t goes 0 -> 1.
  struct Mover {
    std::vector<int> joints;
    std::vector<double> v_open, v_closed;
    std::vector<int> links;     ///< links whose pose depends on the mover's joints
    std::vector<double> link_speed;  ///< per link: max point speed per unit t [m]
    /// Every moved link only translates (only prismatic and fixed joints up to the root): the
    /// mover closes by sweeping its shapes along link_travel (TCP frame, t = 0 -> 1) instead of
    /// conservative advancement.
    bool translates = false;
    std::vector<Eigen::Vector3d> link_travel;
  };
  Eigen::Vector3d contactNormal(int triangle, const Eigen::Vector3d& p, const Eigen::Vector3d& dir,
                                double gap, double edge_tolerance, const geometry::Shape& shape,
                                const Eigen::Isometry3d& X_object_shape) const;
  /// `hints`, when given: one per shape of the link, carried between calls (the proximity
  /// queries' hint: the nearest triangle).
  double linkDistance(int link, const std::vector<Eigen::Isometry3d>& X_tcp_link,
                      const Eigen::Isometry3d& X_object_tcp,
                      geometry::DistanceResult* nearest, int* shape,
                      std::vector<int>* hints = nullptr) const;
  double linkDistanceBound(int link, const std::vector<Eigen::Isometry3d>& X_tcp_link,
                           const Eigen::Isometry3d& X_object_tcp, std::vector<int>& hints) const;
  bool planeViolated(const std::vector<Eigen::Isometry3d>& X_tcp_link,
                     const Eigen::Isometry3d& X_object_tcp) const;
  /// The link poses at actuated values q: the open hand's computed once (every open-hand check
  /// is at them), others into `storage`.
  const std::vector<Eigen::Isometry3d>& posesAt(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                std::vector<Eigen::Isometry3d>& storage) const;
  /// The shapes this evaluator closes and checks for link l (options.exact_shapes).
  const std::vector<LinkShape>& shapesOf(std::size_t l) const {
    return options_.exact_shapes ? hand_.links()[l].shapes : hand_.links()[l].search_shapes;
  }

  const Hand& hand_;
  const geometry::ObjectProximity& object_;
  const geometry::ObjectProximity* obstacles_ = nullptr;
  EvaluatorOptions options_;
  quality::WrenchOptions wrench_options_;
  std::vector<Mover> movers_;
  // Per link: the rigid body it belongs to, the nearest link up the tree (itself included) whose
  // parent joint moves (0, the root, when none does). Contacts merge per body.
  std::vector<int> body_;
  // reject_inside's points (link frame), one inside each shape but those another one covers.
  struct InsideCheck {
    int link;
    Eigen::Vector3d p_link;
  };
  std::vector<InsideCheck> inside_checks_;
  // Opposed prismatic pairs (parallel jaws with a mimic finger): re-centred after closing.
  struct Pair { int mover_a, mover_b, actuated, joint_a, joint_b; Eigen::Vector3d axis_tcp; };
  std::vector<Pair> pairs_;
  Eigen::VectorXd open_q_;                     // the hand's open actuated values
  std::vector<Eigen::Isometry3d> open_poses_;  // and its link poses there
};

}  // namespace graspsynth::planner
