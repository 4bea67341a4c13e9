// Candidate evaluation: open-hand check, closing by conservative advancement, contacts, score.
#include "graspsynth/planner/grasp.hpp"

#include "graspsynth/core/error.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace graspsynth::planner {
namespace {

// The whole text as one finite number, nullopt otherwise.
std::optional<double> parseFinite(const std::string& s) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (used != s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// "a,b,c" -> three finite numbers (nullopt when the text is not that).
std::optional<Eigen::Vector3d> parseVector(const std::string& text) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto v = parseFinite(item);
    if (!v) return std::nullopt;
    values.push_back(*v);
  }
  if (values.size() != 3 || (!text.empty() && text.back() == ',')) return std::nullopt;
  return Eigen::Vector3d(values[0], values[1], values[2]);
}

}  // namespace

SupportPlane parseSupportPlane(const std::string& text) {
  const std::string what = "'" + text + "'";
  auto fail = [](const std::string& m) { throw InputError("support_plane", m); };
  SupportPlane plane;
  auto parseNumber = [&](const std::string& s) {
    const auto v = parseFinite(s);
    if (!v) fail(what + ": '" + s + "' is not a finite number (expected e.g. z=0, -z=0.3 or nx,ny,nz,d)");
    return *v;
  };
  const auto eq = text.find('=');
  if (eq != std::string::npos) {
    std::string axis = text.substr(0, eq);
    double sign = 1.0;
    if (!axis.empty() && (axis[0] == '-' || axis[0] == '+')) {
      sign = axis[0] == '-' ? -1.0 : 1.0;
      axis = axis.substr(1);
    }
    Eigen::Vector3d n;
    if (axis == "x") n = Eigen::Vector3d::UnitX();
    else if (axis == "y") n = Eigen::Vector3d::UnitY();
    else if (axis == "z") n = Eigen::Vector3d::UnitZ();
    else fail(what + ": axis must be x, y or z (e.g. z=0)");
    const double v = parseNumber(text.substr(eq + 1));
    plane.normal = sign * n;
    plane.offset = sign * v;
    return plane;
  }
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) values.push_back(parseNumber(item));
  if (values.size() != 4)
    fail(what + ": expected AXIS=VALUE (e.g. z=0) or nx,ny,nz,d");
  const Eigen::Vector3d n(values[0], values[1], values[2]);
  const double len = n.stableNorm();
  if (!(len > 0) || !std::isfinite(len)) fail(what + ": zero normal");
  plane.normal = n / len;
  plane.offset = values[3] / len;
  if (!std::isfinite(plane.offset)) fail(what + ": offset not finite after normalising");
  return plane;
}

SupportPlane planeBelow(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& up) {
  SupportPlane plane;
  plane.normal = up;
  plane.offset = (mesh.vertices.transpose() * up).minCoeff();
  return plane;
}

Eigen::Vector3d parseUp(const std::string& text) {
  std::string axis = text;
  double sign = 1.0;
  if (!axis.empty() && (axis[0] == '-' || axis[0] == '+') && axis.size() == 2) {
    sign = axis[0] == '-' ? -1.0 : 1.0;
    axis = axis.substr(1);
  }
  if (axis == "x") return sign * Eigen::Vector3d::UnitX();
  if (axis == "y") return sign * Eigen::Vector3d::UnitY();
  if (axis == "z") return sign * Eigen::Vector3d::UnitZ();
  const auto v = parseVector(text);
  if (!v) throw InputError("table_up", "'" + text + "': expected x, y, z, -x, -y, -z or nx,ny,nz");
  const double len = v->stableNorm();
  if (!(len > 0) || !std::isfinite(len)) throw InputError("table_up", "'" + text + "': zero direction");
  return *v / len;
}

bool ApproachCone::contains(const Eigen::Vector3d& approach) const {
  const double c = std::clamp(approach.normalized().dot(direction), -1.0, 1.0);
  return std::acos(c) <= half_angle + 1e-9;
}

ApproachCone parseApproachCone(const std::string& text) {
  const std::string what = "'" + text + "'";
  auto fail = [&](const std::string& m) -> ApproachCone { throw InputError("approach_cone", what + ": " + m); };
  const auto colon = text.find(':');
  if (colon == std::string::npos) return fail("expected DX,DY,DZ:DEG (e.g. 0,0,-1:30 for top-down within 30 degrees)");
  const auto d = parseVector(text.substr(0, colon));
  if (!d) return fail("the direction must be three finite numbers DX,DY,DZ (e.g. 0,0,-1:30)");
  const double len = d->stableNorm();
  if (!(len > 0) || !std::isfinite(len)) return fail("zero direction");
  const std::string deg = text.substr(colon + 1);
  const auto parsed = parseFinite(deg);
  if (!parsed) return fail("the angle '" + deg + "' is not a number of degrees");
  const double angle = *parsed;
  if (!(angle > 0 && angle <= 180)) return fail("the angle " + deg + " is outside (0, 180] degrees");
  ApproachCone cone;
  cone.direction = *d / len;
  cone.half_angle = angle * M_PI / 180.0;
  return cone;
}

void validate(const EvaluatorOptions& o) {
  quality::WrenchOptions w;
  w.cone_edges = o.cone_edges;
  quality::validate(w);
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0)) throw InputError(field, roundTrip(v) + " is invalid, expected a finite value > 0 [m]");
  };
  positive(o.contact_tolerance, "contact_tolerance");
  positive(o.stop_distance, "stop_distance");
  if (!(std::isfinite(o.grip_force) && o.grip_force >= 0 && o.grip_force <= 1e5))
    throw InputError("grip_force", roundTrip(o.grip_force) + " is invalid, expected a finite force > 0 [N] (0: the hand's)");
  if (!(std::isfinite(o.penetration_tolerance) && o.penetration_tolerance >= 0))
    throw InputError("penetration_tolerance", roundTrip(o.penetration_tolerance) + " is invalid, expected a finite value >= 0 [m]");
  if (!(std::isfinite(o.merge_distance) && o.merge_distance >= 0))
    throw InputError("merge_distance", roundTrip(o.merge_distance) + " is invalid, expected a finite value >= 0 [m]");
  if (o.max_closing_steps < 1 || o.max_closing_steps > 100000)
    throw InputError("max_closing_steps", std::to_string(o.max_closing_steps) + " is out of range, expected 1..100000");
  if (o.score_metric == 0 || (o.score_metric & (o.score_metric - 1)) != 0 || !(o.score_metric & quality::kAllMetrics))
    throw InputError("score_metric", "expected exactly one metric");
  if (o.score_metric == quality::kTaskResistance)
    throw InputError("score_metric", "task_resistance needs a task wrench, which the planner does not have");
  if (o.support_plane) {
    const SupportPlane& p = *o.support_plane;
    if (!p.normal.allFinite() || std::abs(p.normal.norm() - 1) > 1e-9 || !std::isfinite(p.offset))
      throw InputError("support_plane", "expected a finite unit normal and a finite offset");
  }
}

const char* toString(CandidateStatus status) {
  switch (status) {
    case CandidateStatus::ForceClosure: return "force_closure";
    case CandidateStatus::NotForceClosure: return "not_force_closure";
    case CandidateStatus::OpenHandCollides: return "open_hand_collides";
    case CandidateStatus::TooFewContacts: return "too_few_contacts";
    case CandidateStatus::GraspCollides: return "grasp_collides";
    case CandidateStatus::PlaneCollides: return "plane_collides";
    case CandidateStatus::ScoringFailed: return "scoring_failed";
    case CandidateStatus::OpenHandHitsPlane: return "open_hand_hits_plane";
    case CandidateStatus::OpenHandHitsObstacle: return "open_hand_hits_obstacle";
    case CandidateStatus::GraspHitsObstacle: return "grasp_hits_obstacle";
  }
  return "?";
}

const std::array<CandidateStatus, kCandidateStatusCount>& allCandidateStatuses() {
  using S = CandidateStatus;
  static const std::array<S, kCandidateStatusCount> all = {
      S::ForceClosure, S::NotForceClosure, S::OpenHandCollides, S::TooFewContacts,
      S::GraspCollides, S::PlaneCollides, S::ScoringFailed, S::OpenHandHitsPlane,
      S::OpenHandHitsObstacle, S::GraspHitsObstacle};
  return all;
}

long StatusCounts::total() const {
  long n = 0;
  for (long c : counts) n += c;
  return n;
}

quality::WrenchOptions wrenchOptionsFor(const Eigen::Vector3d& com, double max_radius,
                                        int cone_edges) {
  quality::WrenchOptions w;
  w.cone_edges = cone_edges;
  w.torque_reference = com;
  w.torque_scale = max_radius > 0 ? 1.0 / max_radius : 1.0;
  return w;
}

std::vector<quality::Contact> toQualityContacts(const std::vector<GraspContact>& contacts) {
  std::vector<quality::Contact> out;
  out.reserve(contacts.size());
  for (const GraspContact& c : contacts) {
    quality::Contact q;
    q.point = c.point;
    q.normal = c.normal;
    q.mu = c.mu;
    q.model = c.model;
    q.torsional_friction = c.model == quality::ContactModel::Soft ? c.torsional_friction : 0.0;
    q.force_group = c.body;
    out.push_back(q);
  }
  return out;
}

namespace {

bool isAncestorJoint(const Hand& hand, int joint, int link) {
  for (int l = link; l >= 0;) {
    const int pj = hand.links()[l].parent_joint;
    if (pj < 0) return false;
    if (pj == joint) return true;
    l = hand.joints()[pj].parent_link;
  }
  return false;
}

// Largest distance from joint j's origin to a point of link l (below j), for any configuration
// of revolute joints in between: the chain of joint offsets plus the link's shape extents.
double linkRadius(const Hand& hand, int j, int l) {
  double r = 0.0;
  for (const LinkShape& s : hand.links()[l].search_shapes)  // a proxy contains its shape
    r = std::max(r, s.X_link_shape.translation().norm() + s.shape.boundingRadius());
  for (int cur = l; cur >= 0;) {
    const int pj = hand.links()[cur].parent_joint;
    if (pj < 0 || pj == j) break;
    const HandJoint& joint = hand.joints()[pj];
    r += joint.X_parent_joint.translation().norm();
    if (joint.type == HandJoint::Type::Prismatic)
      r += std::max(std::abs(joint.lower), std::abs(joint.upper)) < 10 ? std::max(std::abs(joint.lower), std::abs(joint.upper)) : 1.0;
    cur = joint.parent_link;
  }
  return r;
}

// Sum of the joint-origin offsets from joint `from`'s origin up the chain to joint `to`'s
// (an ancestor): bounds their distance in any configuration.
double chainOffset(const Hand& hand, int from, int to) {
  double r = 0.0;
  for (int j = from; j >= 0 && j != to;) {
    const HandJoint& joint = hand.joints()[j];
    r += joint.X_parent_joint.translation().norm();
    j = hand.links()[joint.parent_link].parent_joint;
  }
  return r;
}

// A point p of link l moved by revolute joints j_1..j_K (root to leaf, rates r_k per unit of the
// closing parameter, unit axes a_k, origins c_k) has the velocity
//   v = Omega x (p - c_K) + sum_{m<K} P_m x (c_{m+1} - c_m),  P_m = sum_{k<=m} r_k a_k, Omega = P_K,
// so |v| <= |Omega| R_K + sum_m |P_m| |c_{m+1} - c_m|. Where the joints of a sum have parallel
// axes (they stay parallel: a turn about one of them turns the others' directions not at all)
// |P_m| is |sum r_k s_k| with the signs of the axes; else sum |r_k|. Much tighter than
// sum |r_k| R_k when turns cancel (a linkage finger that keeps its orientation: Omega = 0).
// +inf when a prismatic joint is in the chain (the caller keeps its other bound).
// `chain`: (joint, rate) pairs, root to leaf.
double chainSpeedBound(const Hand& hand, const std::vector<std::pair<int, double>>& chain, int link,
                       const std::vector<Eigen::Isometry3d>& X_tcp_link) {
  const auto& joints = hand.joints();
  std::vector<Eigen::Vector3d> axes;
  for (const auto& [j, rate] : chain) {
    if (joints[j].type == HandJoint::Type::Prismatic) return std::numeric_limits<double>::infinity();
    axes.push_back(X_tcp_link[joints[j].parent_link].linear() * joints[j].X_parent_joint.linear() * joints[j].axis);
  }
  double bound = 0.0, signed_sum = 0.0, abs_sum = 0.0;
  bool parallel = true;
  for (size_t m = 0; m < chain.size(); ++m) {
    const double rate = chain[m].second;
    parallel = parallel && axes[m].cross(axes[0]).norm() < 1e-9;
    signed_sum += rate * (axes[m].dot(axes[0]) > 0 ? 1.0 : -1.0);
    abs_sum += std::abs(rate);
    const double p = parallel ? std::abs(signed_sum) : abs_sum;
    const int j = chain[m].first;
    bound += p * (m + 1 < chain.size() ? chainOffset(hand, chain[m + 1].first, j) : linkRadius(hand, j, link));
  }
  return bound;
}

// Only prismatic and fixed joints between the link and the root: the link never turns.
bool translatingChainToRoot(const Hand& hand, int link) {
  for (int l = link; l > 0;) {
    const HandJoint& j = hand.joints()[hand.links()[l].parent_joint];
    if (j.type != HandJoint::Type::Fixed && j.type != HandJoint::Type::Prismatic) return false;
    l = j.parent_link;
  }
  return true;
}

// A point inside the shape (shape frame): a hull's vertex mean, other solids' centre; a mesh's
// frame origin (a mesh need not hold its vertex mean).
Eigen::Vector3d interiorPoint(const geometry::Shape& shape) {
  if (shape.type() == geometry::Shape::Type::Convex) return shape.triangleMesh()->vertices.rowwise().mean();
  return Eigen::Vector3d::Zero();
}

bool fixedChainToRoot(const Hand& hand, int link) {
  for (int l = link; l > 0;) {
    const HandJoint& j = hand.joints()[hand.links()[l].parent_joint];
    if (j.type != HandJoint::Type::Fixed) return false;
    l = j.parent_link;
  }
  return true;
}

}  // namespace

GraspEvaluator::GraspEvaluator(const Hand& hand, const geometry::ObjectProximity& object,
                               const Eigen::Vector3d& com, double max_radius,
                               const EvaluatorOptions& options,
                               const geometry::ObjectProximity* obstacles)
    : hand_(hand), object_(object), obstacles_(obstacles), options_(options),
      wrench_options_(wrenchOptionsFor(com, max_radius, options.cone_edges)) {
  validate(options);
  open_q_ = hand.openJoints();
  open_poses_ = hand.linkPoses(open_q_);
  const auto& joints = hand.joints();
  body_.resize(hand.links().size());
  for (size_t l = 0; l < body_.size(); ++l) {
    int b = static_cast<int>(l);
    while (b > 0 && joints[hand.links()[b].parent_joint].type == HandJoint::Type::Fixed)
      b = joints[hand.links()[b].parent_joint].parent_link;
    body_[l] = b;
  }
  // The points reject_inside tests, one inside each shape; a point is left out when a shape of
  // the same rigid body holds both it and a point kept before: the closed hand touches no
  // surface, so the segment between them crosses none and both lie on the same side.
  {
    const std::vector<Eigen::Isometry3d> X = hand.linkPoses(hand.openJoints());
    struct Placed {
      int body;
      const geometry::Shape* shape;
      Eigen::Isometry3d X_shape_tcp;
    };
    std::vector<Placed> placed;
    for (size_t l = 0; l < hand.links().size(); ++l)
      for (const LinkShape& s : shapesOf(l))
        placed.push_back(Placed{body_[l], &s.shape, (X[l] * s.X_link_shape).inverse()});
    constexpr double kMargin = 1e-9;
    auto holdBoth = [&](int body, const Eigen::Vector3d& p_tcp, const Eigen::Vector3d& q_tcp) {
      return std::any_of(placed.begin(), placed.end(), [&](const Placed& a) {
        return a.body == body && a.shape->contains(a.X_shape_tcp * p_tcp, kMargin) &&
               a.shape->contains(a.X_shape_tcp * q_tcp, kMargin);
      });
    };
    for (size_t l = 0; l < hand.links().size(); ++l)
      for (const LinkShape& s : shapesOf(l)) {
        const Eigen::Vector3d p_link = s.X_link_shape * interiorPoint(s.shape);
        const bool covered = std::any_of(inside_checks_.begin(), inside_checks_.end(), [&](const InsideCheck& c) {
          return body_[c.link] == body_[l] && holdBoth(body_[l], X[l] * p_link, X[c.link] * c.p_link);
        });
        if (!covered) inside_checks_.push_back(InsideCheck{static_cast<int>(l), p_link});
      }
  }
  const Eigen::VectorXd v_open = hand.jointValues(hand.openJoints());
  const Eigen::VectorXd v_closed = hand.jointValues(hand.closedJoints());
  for (int a = 0; a < hand.dof(); ++a) {
    // Joints driven by actuated joint a: itself and (transitively) its mimics.
    std::vector<int> driven{hand.actuated()[a].joint};
    for (bool grew = true; grew;) {
      grew = false;
      for (size_t j = 0; j < joints.size(); ++j)
        if (joints[j].mimic_of >= 0 &&
            std::find(driven.begin(), driven.end(), joints[j].mimic_of) != driven.end() &&
            std::find(driven.begin(), driven.end(), static_cast<int>(j)) == driven.end()) {
          driven.push_back(static_cast<int>(j));
          grew = true;
        }
    }
    auto makeMover = [&](const std::vector<int>& js) {
      Mover m;
      m.joints = js;
      for (int j : js) {
        m.v_open.push_back(v_open[j]);
        m.v_closed.push_back(v_closed[j]);
      }
      const auto X_open = hand.linkPosesFromJoints(v_open);
      for (size_t l = 0; l < hand.links().size(); ++l) {
        double b = 0.0;
        bool moves = false;
        std::vector<std::pair<int, double>> chain;  // (joint, rate): the mover's joints above l
        for (size_t i = 0; i < js.size(); ++i)
          if (isAncestorJoint(hand, js[i], static_cast<int>(l))) {
            moves = true;
            const double rate = std::abs(m.v_closed[i] - m.v_open[i]);
            b += joints[js[i]].type == HandJoint::Type::Prismatic
                     ? rate
                     : rate * linkRadius(hand, js[i], static_cast<int>(l));
            chain.push_back({js[i], m.v_closed[i] - m.v_open[i]});
          }
        if (moves) {
          // Root to leaf: an ancestor of another joint of the chain comes first.
          std::sort(chain.begin(), chain.end(), [&](const auto& x, const auto& y) {
            return x.first != y.first && isAncestorJoint(hand, x.first, joints[y.first].child_link);
          });
          b = std::min(b, chainSpeedBound(hand, chain, static_cast<int>(l), X_open));
          m.links.push_back(static_cast<int>(l));
          m.link_speed.push_back(std::max(b, 1e-9));
        }
      }
      m.translates = !m.links.empty();
      for (int l : m.links) m.translates = m.translates && translatingChainToRoot(hand, l);
      if (m.translates) {
        Eigen::VectorXd v_end = v_open;
        for (size_t i = 0; i < js.size(); ++i) v_end[js[i]] = m.v_closed[i];
        const auto X0 = hand.linkPosesFromJoints(v_open);
        const auto X1 = hand.linkPosesFromJoints(v_end);
        for (int l : m.links) m.link_travel.push_back(X1[l].translation() - X0[l].translation());
      }
      return m;
    };
    // Opposed prismatic pair (a parallel jaw whose second finger mimics the first): close the
    // fingers separately, then re-centre the hand along the closing line (a compliant wrist).
    if (driven.size() == 2) {
      const HandJoint& ja = joints[driven[0]];
      const HandJoint& jb = joints[driven[1]];
      if (ja.type == HandJoint::Type::Prismatic && jb.type == HandJoint::Type::Prismatic &&
          ja.parent_link == jb.parent_link && fixedChainToRoot(hand, ja.parent_link) &&
          jb.mimic_of == driven[0] && std::abs(jb.multiplier) > 1e-9) {
        const Eigen::Vector3d axis_a = ja.X_parent_joint.linear() * ja.axis;
        const Eigen::Vector3d axis_b = jb.X_parent_joint.linear() * jb.axis;
        if ((jb.multiplier * axis_b + axis_a).norm() < 1e-6) {
          const auto X = hand.linkPoses(hand.openJoints());
          Pair p;
          p.mover_a = static_cast<int>(movers_.size());
          p.mover_b = p.mover_a + 1;
          p.actuated = a;
          p.joint_a = driven[0];
          p.joint_b = driven[1];
          p.axis_tcp = X[ja.parent_link].linear() * axis_a;
          movers_.push_back(makeMover({driven[0]}));
          movers_.push_back(makeMover({driven[1]}));
          pairs_.push_back(p);
          continue;
        }
      }
    }
    movers_.push_back(makeMover(driven));
  }
}

double GraspEvaluator::linkDistance(int link, const std::vector<Eigen::Isometry3d>& X_tcp_link,
                                    const Eigen::Isometry3d& X_object_tcp,
                                    geometry::DistanceResult* nearest, int* shape,
                                    std::vector<int>* hints) const {
  double best = std::numeric_limits<double>::infinity();
  const auto& shapes = shapesOf(link);
  if (hints) hints->resize(shapes.size(), -1);
  for (size_t s = 0; s < shapes.size(); ++s) {
    const Eigen::Isometry3d X = X_object_tcp * X_tcp_link[link] * shapes[s].X_link_shape;
    const geometry::DistanceResult r = object_.distance(shapes[s].shape, X, hints ? &(*hints)[s] : nullptr);
    const double d = r.colliding ? std::min(r.distance, -1e-9) : r.distance;
    if (d < best) {
      best = d;
      if (nearest) *nearest = r;
      if (shape) *shape = static_cast<int>(s);
    }
  }
  return best;
}

// Far from the object the cheap enclosing-capsule bound of ObjectProximity drives the
// advancement (any lower bound keeps it conservative); within geometry::kExactDistanceBelow the
// exact distance takes over, so the stop test (<= stop_distance) is on the true distance. Where
// the bound is the distance (spheres, capsules, a cylinder's side) it is that already.
double GraspEvaluator::linkDistanceBound(int link, const std::vector<Eigen::Isometry3d>& X_tcp_link,
                                         const Eigen::Isometry3d& X_object_tcp, std::vector<int>& hints) const {
  double bound = std::numeric_limits<double>::infinity();
  bool exact = false;  // the least bound is its shape's distance (then the link's too)
  const std::vector<LinkShape>& shapes = shapesOf(link);
  hints.resize(shapes.size(), -1);
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const LinkShape& s = shapes[k];
    bool e;
    const double b = object_.distanceLowerBound(s.shape, X_object_tcp * X_tcp_link[link] * s.X_link_shape, bound, &e, &hints[k]);
    if (b < bound) bound = b, exact = e;
  }
  if (exact || bound > geometry::kExactDistanceBelow) return bound;
  return linkDistance(link, X_tcp_link, X_object_tcp, nullptr, nullptr, &hints);
}

const std::vector<Eigen::Isometry3d>& GraspEvaluator::posesAt(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                              std::vector<Eigen::Isometry3d>& storage) const {
  if (q.size() == open_q_.size() && q == open_q_) return open_poses_;
  storage = hand_.linkPoses(q);
  return storage;
}

bool GraspEvaluator::planeViolated(const std::vector<Eigen::Isometry3d>& X_tcp_link,
                                   const Eigen::Isometry3d& X_object_tcp) const {
  if (!options_.support_plane) return false;
  const SupportPlane& p = *options_.support_plane;
  for (size_t l = 0; l < hand_.links().size(); ++l)
    for (const LinkShape& s : shapesOf(l))
      if (-geometry::support(s.shape, X_object_tcp * X_tcp_link[l] * s.X_link_shape, -p.normal) <
          p.offset - options_.penetration_tolerance)
        return true;
  return false;
}

// Object first, then the plane, then obstacles: a status names the plane or an obstacle only
// when they alone cost the candidate.
GraspEvaluator::Hit GraspEvaluator::hit(const Eigen::Isometry3d& X_object_tcp,
                                        const Eigen::Ref<const Eigen::VectorXd>& q,
                                        bool with_obstacles, const std::vector<SweptShape>* swept) const {
  std::vector<Eigen::Isometry3d> storage;
  const std::vector<Eigen::Isometry3d>& X = posesAt(q, storage);
  for (size_t l = 0; l < hand_.links().size(); ++l) {
    const std::vector<LinkShape>& shapes = shapesOf(l);
    for (size_t k = 0; k < shapes.size(); ++k) {
      if (swept && std::any_of(swept->begin(), swept->end(), [&](const SweptShape& w) {
            return w.link == static_cast<int>(l) && w.shape == static_cast<int>(k);
          }))
        continue;
      if (object_.collides(shapes[k].shape, X_object_tcp * X[l] * shapes[k].X_link_shape)) return Hit::Object;
    }
  }
  if (planeViolated(X, X_object_tcp)) return Hit::Plane;
  if (with_obstacles && obstacles_)
    for (size_t l = 0; l < hand_.links().size(); ++l)
      for (const LinkShape& s : shapesOf(l))
        if (obstacles_->collides(s.shape, X_object_tcp * X[l] * s.X_link_shape)) return Hit::Obstacle;
  return Hit::None;
}

bool GraspEvaluator::collides(const Eigen::Isometry3d& X_object_tcp,
                              const Eigen::Ref<const Eigen::VectorXd>& q) const {
  return hit(X_object_tcp, q) != Hit::None;
}

bool GraspEvaluator::hitsObstacle(const Eigen::Isometry3d& X_object_tcp,
                                  const Eigen::Ref<const Eigen::VectorXd>& q) const {
  if (!obstacles_) return false;
  std::vector<Eigen::Isometry3d> storage;
  const std::vector<Eigen::Isometry3d>& X = posesAt(q, storage);
  for (size_t l = 0; l < hand_.links().size(); ++l)
    for (const LinkShape& s : shapesOf(l))
      if (obstacles_->collides(s.shape, X_object_tcp * X[l] * s.X_link_shape)) return true;
  return false;
}

std::optional<quality::QualityResult> GraspEvaluator::score(const std::vector<GraspContact>& contacts,
                                                            unsigned metrics, std::string* error,
                                                            const ScoringOverrides* overrides) const {
  quality::QualityOptions qo;
  qo.metrics = metrics;
  qo.method = options_.quality_method;
  std::vector<quality::Contact> qc = toQualityContacts(contacts);
  quality::WrenchOptions wo = wrench_options_;
  for (quality::Contact& c : qc) {
    c.max_normal_force = options_.grip_force > 0 ? options_.grip_force : hand_.config().grip_force;
    if (overrides && overrides->mu) {
      c.torsional_friction = c.mu > 0 ? c.torsional_friction * *overrides->mu / c.mu : c.torsional_friction;
      c.mu = *overrides->mu;
    }
  }
  if (overrides && overrides->center_of_mass) wo.torque_reference = *overrides->center_of_mass;
  try {
    quality::QualityResult r = quality::evaluate(qc, wo, qo);
    // Force closure or the score metric skipped by quality (a Qhull failure or limit, with a
    // note) is a scoring failure; other metrics may be missing (their notes say why).
    const unsigned required = metrics & (quality::kForceClosure | options_.score_metric);
    if ((r.computed & required) != required) {
      if (error) *error = r.notes.empty() ? "a metric was not computed" : r.notes.front();
      return std::nullopt;
    }
    return r;
  } catch (const NumericalError& e) {
    if (error) *error = e.what();
    return std::nullopt;
  }
}

double GraspEvaluator::moverLinkSpeed(int k, int link) const {
  const Mover& m = movers_.at(static_cast<std::size_t>(k));
  const auto it = std::find(m.links.begin(), m.links.end(), link);
  return it == m.links.end() ? 0.0 : m.link_speed[static_cast<std::size_t>(it - m.links.begin())];
}

double GraspEvaluator::jawWidth(const Eigen::Ref<const Eigen::VectorXd>& q) const {
  const HandConfig& cfg = hand_.config();
  if (!(cfg.max_width > 0) || hand_.dof() != 1) return -1.0;
  const ActuatedJoint& aj = hand_.actuated()[0];
  return cfg.max_width * std::abs(q[0] - aj.closed) / std::abs(aj.open - aj.closed);
}

ClosedHand GraspEvaluator::close(const Eigen::Isometry3d& X_object_tcp_open) const {
  ClosedHand closed;
  Eigen::VectorXd v = hand_.jointValues(hand_.openJoints());
  Eigen::Isometry3d X_object_tcp = X_object_tcp_open;
  std::vector<Eigen::Isometry3d> X;
  std::vector<SweptShape>& swept = closed.swept;
  std::vector<double>& link_gap = closed.link_gap;
  link_gap.assign(hand_.links().size(), -std::numeric_limits<double>::infinity());
  closed.nearest_triangle.assign(hand_.links().size(), {});
  for (const Mover& m : movers_) {
    auto setT = [&](double t) {
      for (size_t i = 0; i < m.joints.size(); ++i)
        v[m.joints[i]] = m.v_open[i] + t * (m.v_closed[i] - m.v_open[i]);
    };
    if (m.translates) {
      // Exact first contact of every moving shape along its straight path, then back off by
      // half the stop distance. A shape's sweep only needs to reach the stop so far plus what
      // still matters (half the stop distance, the contact tolerance): a contact beyond lowers
      // no stop and is no contact after it, so it counts as none. Boxes and round shapes first:
      // their sweeps (separating axes, closed-form distances) are cheap and bound the hulls'
      // and meshes'.
      X = hand_.linkPosesFromJoints(v);
      const size_t first = swept.size();
      double t_stop = 1.0;
      int first_triangle = -1;  // where the mover's earliest contact so far is: its other shapes test it first
      const double reach = std::max(0.5 * options_.stop_distance, options_.contact_tolerance) + 1e-9;
      for (const bool cheap : {true, false})
        for (size_t i = 0; i < m.links.size(); ++i) {
          const int l = m.links[i];
          const Eigen::Vector3d w = X_object_tcp.linear() * m.link_travel[i];
          const double len = w.norm();
          if (!(len > 1e-12)) continue;
          const auto& shapes = shapesOf(l);
          for (size_t k = 0; k < shapes.size(); ++k) {
            const geometry::Shape::Type type = shapes[k].shape.type();
            if (cheap != (type != geometry::Shape::Type::Convex && type != geometry::Shape::Type::Mesh)) continue;
            const Eigen::Isometry3d Xs = X_object_tcp * X[l] * shapes[k].X_link_shape;
            const double limit = std::min(len, std::clamp(t_stop, 0.0, 1.0) * len + reach);
            const auto hit = object_.sweep(shapes[k].shape, Xs, w, limit, first_triangle);
            swept.push_back(SweptShape{l, static_cast<int>(k), w / len, len, hit, 0.0});
            if (hit && (hit->distance - 0.5 * options_.stop_distance) / len < t_stop) {
              t_stop = (hit->distance - 0.5 * options_.stop_distance) / len;
              first_triangle = hit->triangle;
            }
          }
        }
      const double t = std::clamp(t_stop, 0.0, 1.0);
      setT(t);
      for (size_t i = first; i < swept.size(); ++i)
        swept[i].gap = swept[i].hit ? swept[i].hit->distance - t * swept[i].travel
                                    : std::numeric_limits<double>::infinity();
      continue;
    }
    // Conservative advancement over the mover's links. A link's distance measured at t_at
    // bounds it later by d_at - speed (t - t_at) (no point moves faster): a link is measured
    // again only once that bound has used half its clearance or reaches the stop distance, so
    // links far from the object cost one query, not one per step.
    double t = 0.0, t_safe = 0.0;
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> link_d(m.links.size(), inf), d_at(m.links.size(), inf), t_at(m.links.size(), -1.0);
    for (int it = 0; it < options_.max_closing_steps; ++it) {
      setT(t);
      bool posed = false;
      double d = inf, step = inf;
      for (size_t i = 0; i < m.links.size(); ++i) {
        if (shapesOf(m.links[i]).empty()) continue;
        const double lb = t_at[i] < 0 ? -inf : d_at[i] - m.link_speed[i] * (t - t_at[i]);
        if (lb < std::max(0.5 * d_at[i], options_.stop_distance)) {
          if (!posed) X = hand_.linkPosesFromJoints(v), posed = true;
          d_at[i] = linkDistanceBound(m.links[i], X, X_object_tcp, closed.nearest_triangle[m.links[i]]);
          t_at[i] = t;
          link_d[i] = d_at[i];
        } else {
          link_d[i] = lb;
        }
        d = std::min(d, link_d[i]);
        step = std::min(step, (link_d[i] - 0.5 * options_.stop_distance) / m.link_speed[i]);
      }
      if (d < 0) {  // overshoot (should not happen: the advancement is conservative)
        t = t_safe;
        break;
      }
      t_safe = t;
      if (d <= options_.stop_distance || t >= 1.0) {
        // Distances (or lower bounds) at the final t: links farther than the contact tolerance
        // touch nothing.
        for (size_t i = 0; i < m.links.size(); ++i) link_gap[m.links[i]] = link_d[i];
        break;
      }
      t = std::min(1.0, t + step);
    }
    setT(t);
  }
  // Re-centre opposed prismatic pairs: same finger positions, equal joint values (mimic holds).
  for (const Pair& p : pairs_) {
    const HandJoint& jb = hand_.joints()[p.joint_b];
    const double qa = v[p.joint_a], qb = v[p.joint_b];
    const double q = 0.5 * (qa + (qb - jb.offset) / jb.multiplier);
    X_object_tcp = X_object_tcp * Eigen::Translation3d((qa - q) * p.axis_tcp);
    v[p.joint_a] = q;
    v[p.joint_b] = jb.multiplier * q + jb.offset;
  }
  closed.X_object_tcp = X_object_tcp;
  closed.joint_values = v;
  closed.grasp_joints.resize(hand_.dof());
  for (int a = 0; a < hand_.dof(); ++a) closed.grasp_joints[a] = v[hand_.actuated()[a].joint];
  closed.X_tcp_link = hand_.linkPosesFromJoints(v);
  return closed;
}

// The outward contact normal at `p` on `triangle` (README "Contact normals"): inside a face, the
// face's normal. On an edge or vertex of the mesh (within `edge_tolerance`), where the mesh has
// no normal, the finger's: for a box pad whose face lies on p, minus that face's normal; for a
// box touching with its own edge or corner (edge on edge), the mean of the mesh normals there;
// for other shapes (smooth fingers, meshes) minus the direction of the nearest points, dir.
// `gap` is how far the finger stopped short of p, along dir (its face was there, gap back).
Eigen::Vector3d GraspEvaluator::contactNormal(int triangle, const Eigen::Vector3d& p, const Eigen::Vector3d& dir,
                                              double gap, double edge_tolerance, const geometry::Shape& shape,
                                              const Eigen::Isometry3d& X_object_shape) const {
  const double len = dir.norm();
  const bool have_dir = len > 1e-12;
  const Eigen::Vector3d u = have_dir ? Eigen::Vector3d(dir / len) : Eigen::Vector3d::Zero();
  if (triangle < 0) return have_dir ? Eigen::Vector3d(-u) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d face = object_.faceNormals().col(triangle);
  if (!have_dir || geometry::distanceToTriangleEdges(object_.mesh(), triangle, p) > edge_tolerance) return face;
  const geometry::Shape::Type type = shape.type();
  if (type != geometry::Shape::Type::Box && type != geometry::Shape::Type::Convex) return -u;
  // Flat-faced fingers: minus the normal of the finger's face that p is on as it touched (the
  // finger then backed off by `gap` along -dir); on an edge or corner of the finger too, the
  // mean of the object's faces there.
  const Eigen::Vector3d local = X_object_shape.inverse() * (p - std::max(gap, 0.0) * u);
  constexpr double kOnFace = 1e-6;
  const Eigen::Vector3d on = shape.faceNormalAt(local, kOnFace);
  if (!on.isZero()) return -(X_object_shape.linear() * on);
  const Eigen::Vector3d mean = object_.meanNormalNear(p, edge_tolerance);
  return mean.squaredNorm() > 0 ? mean : face;
}

std::vector<GraspContact> GraspEvaluator::readContacts(const ClosedHand& closed) const {
  std::vector<GraspContact> contacts;
  const HandConfig& cfg = hand_.config();
  const Eigen::Isometry3d& X_object_tcp = closed.X_object_tcp;
  const std::vector<Eigen::Isometry3d>& X = closed.X_tcp_link;
  const std::vector<SweptShape>& swept = closed.swept;
  const std::vector<double>& link_gap = closed.link_gap;
  // Contacts: every contact-link shape within contact_tolerance of the surface (for translating
  // fingers: along their sweep, where the closing pressed them).
  for (size_t l = 0; l < hand_.links().size(); ++l) {
    const HandLink& link = hand_.links()[l];
    if (!link.contact || link_gap[l] > options_.contact_tolerance) continue;
    const std::vector<LinkShape>& shapes = shapesOf(l);
    for (size_t k = 0; k < shapes.size(); ++k) {
      const LinkShape& s = shapes[k];
      const Eigen::Isometry3d Xs = X_object_tcp * X[l] * s.X_link_shape;
      GraspContact c;
      Eigen::Vector3d dir;  // from the shape towards the contact
      const auto it = std::find_if(swept.begin(), swept.end(), [&](const SweptShape& w) {
        return w.link == static_cast<int>(l) && w.shape == static_cast<int>(k);
      });
      int triangle = -1;
      // How close to a triangle's edge counts as on it [m]: the sweep's patch centre and FCL's
      // nearest points are good to ~1e-5 m; a face point that close to an edge gets the
      // finger's normal, which there differs from the face's by that error over the finger's
      // size at most.
      const double edge_tolerance = 2e-5;
      if (it != swept.end()) {
        if (!it->hit || it->gap > options_.contact_tolerance) continue;
        c.point = it->hit->p_object_contact;
        triangle = it->hit->triangle;
        c.gap = it->gap;
        dir = it->u;
      } else {
        int hint = -1;  // where closing last found this shape nearest
        if (l < closed.nearest_triangle.size() && k < closed.nearest_triangle[l].size()) hint = closed.nearest_triangle[l][k];
        const geometry::DistanceResult r = object_.distance(s.shape, Xs, &hint);
        if (r.colliding || r.distance > options_.contact_tolerance) continue;
        c.point = r.p_object_on_object;
        triangle = r.triangle;
        c.gap = r.distance;
        dir = r.p_object_on_object - r.p_object_on_shape;
      }
      c.normal = contactNormal(triangle, c.point, dir, c.gap, edge_tolerance, s.shape, Xs);
      c.link = link.name;
      c.body = body_[l];
      c.mu = cfg.mu;
      c.model = cfg.contact_model;
      c.torsional_friction = cfg.contact_model == quality::ContactModel::Soft ? cfg.torsional_friction : 0.0;
      // Flat pads (boxes): the patch centre, where the line from the pad's centre along the
      // contact direction meets a face, when that point is within the contact tolerance of the
      // pad itself (a flat pad on a flat face touches a whole patch; the nearest or
      // first-contact point is an arbitrary point of it). Smooth fingers keep the nearest point.
      if (dir.norm() > 1e-7 && s.shape.type() == geometry::Shape::Type::Box) {
        const Eigen::Vector3d u = dir.normalized();
        const Eigen::Vector3d centre = Xs.translation();
        const double extent = geometry::support(s.shape, Xs, u) - u.dot(centre);
        const auto hit = object_.raycast(centre, u, extent + options_.contact_tolerance + 1e-4);
        if (hit && hit->n_object_hit.dot(u) < -0.5) {
          const Eigen::Vector3d local = Xs.inverse() * hit->p_object_hit;
          const Eigen::Vector3d beyond = local.cwiseAbs() - 0.5 * s.shape.boxSize();
          const double to_pad = beyond.cwiseMax(0.0).norm();  // 0 on or inside the pad
          if (beyond.maxCoeff() >= -1e-6 && to_pad <= options_.contact_tolerance) {
            c.point = hit->p_object_hit;
            c.normal = hit->n_object_hit;
          }
        }
      }
      // One rigid body (a link and the links fixed to it, e.g. a finger and its pad) touching
      // at one place is one contact, whichever of its shapes reported it.
      bool merged = false;
      for (size_t i = 0; i < contacts.size() && !merged; ++i)
        merged = contacts[i].body == c.body && (contacts[i].point - c.point).norm() < options_.merge_distance;
      if (!merged) contacts.push_back(std::move(c));
    }
  }
  return contacts;
}

GraspCandidate GraspEvaluator::evaluate(const Eigen::Isometry3d& X_object_tcp_in,
                                        bool check_open_hand, const ScoringOverrides* overrides) const {
  GraspCandidate cand;
  cand.X_object_tcp = X_object_tcp_in;
  cand.pregrasp_joints = hand_.openJoints();
  cand.grasp_joints = hand_.openJoints();
  if (check_open_hand) {
    const Hit h = hit(X_object_tcp_in, cand.pregrasp_joints, !recentres());
    if (h != Hit::None) {
      cand.status = h == Hit::Object  ? CandidateStatus::OpenHandCollides
                    : h == Hit::Plane ? CandidateStatus::OpenHandHitsPlane
                                      : CandidateStatus::OpenHandHitsObstacle;
      return cand;
    }
  }
  const ClosedHand closed = close(X_object_tcp_in);
  // The grasp pose is the closed one: the open hand there must be clear of obstacles too.
  if (recentres() && hitsObstacle(closed.X_object_tcp, cand.pregrasp_joints)) {
    cand.status = CandidateStatus::OpenHandHitsObstacle;
    return cand;
  }
  cand.X_object_tcp = closed.X_object_tcp;
  cand.grasp_joints = closed.grasp_joints;
  cand.width = jawWidth(closed.grasp_joints);
  cand.contacts = readContacts(closed);
  const Eigen::Isometry3d& X_object_tcp = closed.X_object_tcp;
  const std::vector<Eigen::Isometry3d>& X = closed.X_tcp_link;
  if (cand.contacts.size() < 2) {
    cand.status = CandidateStatus::TooFewContacts;
    return cand;
  }
  // The swept shapes stopped short of their first contact: only the others are checked against
  // the object (the palm moved if the hand re-centred).
  if (const Hit h = hit(X_object_tcp, cand.grasp_joints, true, &closed.swept); h != Hit::None) {
    cand.status = h == Hit::Object  ? CandidateStatus::GraspCollides
                  : h == Hit::Plane ? CandidateStatus::PlaneCollides
                                    : CandidateStatus::GraspHitsObstacle;
    return cand;
  }
  if (options_.reject_inside)
    for (const InsideCheck& c : inside_checks_)
      if (object_.contains(X_object_tcp * X[c.link] * c.p_link)) {
        cand.status = CandidateStatus::GraspCollides;
        return cand;
      }
  const auto t_quality = std::chrono::steady_clock::now();
  const unsigned metrics = options_.metrics | options_.score_metric | quality::kForceClosure |
                           (overrides ? static_cast<unsigned>(quality::kGravityResistance) : 0u);
  const auto scored = score(cand.contacts, metrics, nullptr, overrides);
  cand.quality_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_quality).count();
  if (!scored) {
    cand.status = CandidateStatus::ScoringFailed;
    return cand;
  }
  cand.quality = *scored;
  cand.score = quality::metricValue(cand.quality, options_.score_metric);
  cand.status = cand.quality.force_closure ? CandidateStatus::ForceClosure
                                           : CandidateStatus::NotForceClosure;
  return cand;
}

}  // namespace graspsynth::planner
