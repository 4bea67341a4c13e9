#include "graspsynth/quality/wrench.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/frames.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace graspsynth::quality {
namespace {

std::string fmt(double v) { return roundTrip(v); }

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw InputError(field, what);
}

void requireFinite(const Eigen::Vector3d& v, const std::string& field) {
  if (!v.allFinite()) fail(field, "must be finite (got NaN or Inf)");
}

}  // namespace

const char* toString(ContactModel model) {
  switch (model) {
    case ContactModel::Frictionless: return "frictionless";
    case ContactModel::Point: return "point";
    case ContactModel::Soft: return "soft";
  }
  return "?";
}

ContactModel contactModelFromString(const std::string& name) {
  if (name == "frictionless") return ContactModel::Frictionless;
  if (name == "point") return ContactModel::Point;
  if (name == "soft") return ContactModel::Soft;
  throw InputError("contact_model", "\"" + name + "\" is unknown, expected frictionless, point or soft");
}

void validate(const WrenchOptions& options) {
  if (options.cone_edges < kMinConeEdges || options.cone_edges > kMaxConeEdges)
    fail("cone_edges", std::to_string(options.cone_edges) + " is out of range, expected " +
                           std::to_string(kMinConeEdges) + ".." + std::to_string(kMaxConeEdges));
  if (!std::isfinite(options.torque_scale) || options.torque_scale <= 0)
    fail("torque_scale", fmt(options.torque_scale) + " is invalid, expected a finite value > 0");
  requireFinite(options.torque_reference, "torque_reference");
  if (options.planar && options.torque_reference.z() != 0)
    fail("torque_reference", "planar grasps need z = 0");
}

namespace {

// v / |v|, without overflow or underflow for lengths near 1e308 or below 1e-150 (where |v|^2
// leaves the doubles): such v are first divided by their largest component; bit for bit
// v.normalized() otherwise.
template <class V>
V unitVector(const V& v) {
  const double length = v.norm();
  if (std::isfinite(length) && length > 1e-150) return v / length;
  const V scaled = v / v.cwiseAbs().maxCoeff();
  return scaled / scaled.norm();
}

}  // namespace

void validate(const std::vector<Contact>& contacts, const WrenchOptions& options) {
  validate(options);
  if (contacts.empty()) fail("contacts", "empty, expected at least one contact");
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    const std::string at = "contacts[" + std::to_string(i) + "]";
    requireFinite(c.point, at + ".point");
    requireFinite(c.normal, at + ".normal");
    // Any finite non-zero vector is a direction, whatever its length (1e-300 or 1e300).
    if (!(c.normal.cwiseAbs().maxCoeff() > 0))
      fail(at + ".normal", "zero vector, expected a non-zero outward normal");
    if (!std::isfinite(c.mu) || c.mu < 0)
      fail(at + ".mu", fmt(c.mu) + " is invalid, expected a finite value >= 0");
    if (c.mu > kMaxWrenchFactor)
      fail(at + ".mu", fmt(c.mu) + " is too large, expected at most " + fmt(kMaxWrenchFactor));
    if (!std::isfinite(c.torsional_friction) || c.torsional_friction < 0)
      fail(at + ".torsional_friction",
           fmt(c.torsional_friction) + " is invalid, expected a finite value >= 0 [m]");
    if (!std::isfinite(c.max_normal_force) || !(c.max_normal_force > 0))
      fail(at + ".max_normal_force",
           fmt(c.max_normal_force) + " is invalid, expected a finite value > 0 [N]");
    if (c.max_normal_force > kMaxWrenchFactor)
      fail(at + ".max_normal_force", fmt(c.max_normal_force) + " is too large, expected at most " +
                                         fmt(kMaxWrenchFactor) + " [N]");
    if (c.force_group < -1)
      fail(at + ".force_group", std::to_string(c.force_group) + " is invalid, expected -1 (none) or a group >= 0");
    for (std::size_t j = 0; j < i && c.force_group >= 0; ++j)
      if (contacts[j].force_group == c.force_group && contacts[j].max_normal_force != c.max_normal_force) {
        fail(at + ".max_normal_force", fmt(c.max_normal_force) + " [N] differs from contacts[" + std::to_string(j) +
                                           "]'s " + fmt(contacts[j].max_normal_force) + " in force_group " +
                                           std::to_string(c.force_group) + ", expected one budget per group");
      }
    const double lever = options.torque_scale * (c.point - options.torque_reference).norm();
    if (!(lever <= kMaxWrenchFactor))
      fail(at + ".point", "lever arm |point - torque_reference| * torque_scale = " + fmt(lever) +
                              " is too large, expected at most " + fmt(kMaxWrenchFactor) +
                              " (torque_scale brings levers to ~1)");
    if (c.model == ContactModel::Soft && options.torque_scale * c.torsional_friction > kMaxWrenchFactor)
      fail(at + ".torsional_friction", fmt(c.torsional_friction) +
                                           " [m] times torque_scale is too large, expected at most " +
                                           fmt(kMaxWrenchFactor));
    if (options.planar) {
      if (c.point.z() != 0 || c.normal.z() != 0)
        fail(at, "planar grasps need points and normals in the xy plane (z = 0)");
      if (c.model == ContactModel::Soft)
        fail(at + ".model", "soft contacts are not defined for planar grasps");
    }
  }
}

Eigen::Matrix3d contactFrame(const Eigen::Vector3d& outward_normal) {
  return tangentFrame(-unitVector(outward_normal));
}

namespace {

// Appends one 6-D wrench (force f, extra pure moment tau applied at p) as a column.
void put6(Eigen::MatrixXd& W, int col, const Eigen::Vector3d& r, const Eigen::Vector3d& f,
          const Eigen::Vector3d& extra_moment, double scale) {
  W.block<3, 1>(0, col) = f;
  W.block<3, 1>(3, col) = scale * (r.cross(f) + extra_moment);
}

int columnsOf(const Contact& c, const WrenchOptions& o) {
  switch (c.model) {
    case ContactModel::Frictionless: return 1;
    case ContactModel::Point: return o.planar ? 2 : o.cone_edges;
    case ContactModel::Soft: return o.cone_edges + 2;
  }
  return 0;
}

}  // namespace

WrenchSet primitiveWrenches(const std::vector<Contact>& contacts, const WrenchOptions& options) {
  validate(contacts, options);
  WrenchSet set;
  set.dim = options.planar ? 3 : 6;
  set.torque_scale = options.torque_scale;
  set.contact_begin.assign(1, 0);
  for (const Contact& c : contacts) set.contact_begin.push_back(set.contact_begin.back() + columnsOf(c, options));
  set.wrenches.resize(set.dim, set.contact_begin.back());
  set.normal_force = Eigen::RowVectorXd::Ones(set.contact_begin.back());
  for (const Contact& c : contacts) {
    set.max_normal_force.push_back(c.max_normal_force);
    set.mu.push_back(c.mu);
    set.force_group.push_back(c.force_group);
  }
  const bool unit_length = options.edge_normalization == EdgeNormalization::UnitLength;
  const double s = options.torque_scale;

  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Contact& c = contacts[i];
    int col = set.contact_begin[i];
    if (options.planar) {
      const Eigen::Vector2d n = -unitVector(Eigen::Vector2d(c.normal.head<2>()));
      const Eigen::Vector2d t(-n.y(), n.x());
      const Eigen::Vector2d r = c.point.head<2>() - options.torque_reference.head<2>();
      auto put = [&](Eigen::Vector2d f) {
        if (unit_length) {
          set.normal_force[col] = 1.0 / f.norm();
          f.normalize();
        }
        set.wrenches.col(col++) << f.x(), f.y(), s * (r.x() * f.y() - r.y() * f.x());
      };
      if (c.model == ContactModel::Frictionless) {
        put(n);
      } else {
        put(n + c.mu * t);
        put(n - c.mu * t);
      }
      continue;
    }
    const Eigen::Matrix3d R = contactFrame(c.normal);
    const Eigen::Vector3d n = R.col(2);
    const Eigen::Vector3d r = c.point - options.torque_reference;
    if (c.model == ContactModel::Frictionless) {
      put6(set.wrenches, col, r, n, Eigen::Vector3d::Zero(), s);
      continue;
    }
    const int k = options.cone_edges;
    for (int j = 0; j < k; ++j) {
      const double t = 2.0 * M_PI * j / k;
      Eigen::Vector3d f = n + c.mu * (std::cos(t) * R.col(0) + std::sin(t) * R.col(1));
      if (unit_length) {
        set.normal_force[col] = 1.0 / f.norm();
        f.normalize();
      }
      put6(set.wrenches, col++, r, f, Eigen::Vector3d::Zero(), s);
    }
    if (c.model == ContactModel::Soft) {
      put6(set.wrenches, col++, r, n, c.torsional_friction * n, s);
      put6(set.wrenches, col++, r, n, -c.torsional_friction * n, s);
    }
  }
  return set;
}

Eigen::MatrixXd graspMap(const std::vector<Contact>& contacts, const WrenchOptions& options) {
  validate(contacts, options);
  const int dim = options.planar ? 3 : 6;
  int cols = 0;
  for (const Contact& c : contacts) {
    if (c.model == ContactModel::Frictionless) cols += 1;
    else if (options.planar) cols += 2;
    else cols += c.model == ContactModel::Soft ? 4 : 3;
  }
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(dim, cols);
  const double s = options.torque_scale;
  int col = 0;
  for (const Contact& c : contacts) {
    if (options.planar) {
      const Eigen::Vector2d n = -unitVector(Eigen::Vector2d(c.normal.head<2>()));
      const Eigen::Vector2d t(-n.y(), n.x());
      const Eigen::Vector2d r = c.point.head<2>() - options.torque_reference.head<2>();
      auto put = [&](const Eigen::Vector2d& f) {
        G.col(col++) << f.x(), f.y(), s * (r.x() * f.y() - r.y() * f.x());
      };
      if (c.model != ContactModel::Frictionless) put(t);
      put(n);
      continue;
    }
    const Eigen::Matrix3d R = contactFrame(c.normal);
    const Eigen::Vector3d r = c.point - options.torque_reference;
    const int first = c.model == ContactModel::Frictionless ? 2 : 0;
    for (int a = first; a < 3; ++a) {
      G.block<3, 1>(0, col) = R.col(a);
      G.block<3, 1>(3, col) = s * r.cross(R.col(a));
      ++col;
    }
    if (c.model == ContactModel::Soft) {
      G.block<3, 1>(3, col) = s * R.col(2);
      ++col;
    }
  }
  return G;
}

}  // namespace graspsynth::quality
