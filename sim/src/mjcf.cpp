// The MJCF model of one grasp (see validate.hpp): the object as a free body of convex parts (or
// a shell of triangle prisms for a non-convex part), the hand's URDF tree as bodies posed at the
// grasp, mimic joints as joint equalities, one motor per actuated joint.
#include "graspsynth/sim/validate.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/geometry/mass_properties.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <sstream>

namespace graspsynth::sim {
namespace {

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

std::string vec3(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }

// pos="..." quat="w x y z" of a pose.
std::string poseAttrs(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return "pos=\"" + vec3(X.translation()) + "\" quat=\"" + num(q.w()) + " " + num(q.x()) + " " + num(q.y()) +
         " " + num(q.z()) + "\"";
}

std::string vertexList(const std::vector<Eigen::Vector3d>& points) {
  std::string s;
  s.reserve(points.size() * 36);
  for (const Eigen::Vector3d& p : points) {
    if (!s.empty()) s += ' ';
    s += vec3(p);
  }
  return s;
}

double closedVolume(const geometry::TriangleMesh& part) {
  return std::abs(geometry::integrateClosedMesh(part).volume);
}

// The part's triangles and vertices as a mesh of its own.
geometry::TriangleMesh subMesh(const geometry::TriangleMesh& mesh, const std::vector<int>& triangles) {
  std::map<int, int> index;
  geometry::TriangleMesh out;
  out.triangles.resize(3, static_cast<Eigen::Index>(triangles.size()));
  std::vector<Eigen::Vector3d> verts;
  for (std::size_t t = 0; t < triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles(k, triangles[t]);
      auto [it, fresh] = index.emplace(v, static_cast<int>(verts.size()));
      if (fresh) verts.push_back(mesh.vertices.col(v));
      out.triangles(k, static_cast<Eigen::Index>(t)) = it->second;
    }
  out.vertices.resize(3, static_cast<Eigen::Index>(verts.size()));
  for (std::size_t i = 0; i < verts.size(); ++i) out.vertices.col(static_cast<Eigen::Index>(i)) = verts[i];
  return out;
}

struct Friction {
  int condim = 4;
  std::string friction;
};

Friction frictionOf(const planner::HandConfig& cfg) {
  Friction f;
  switch (cfg.contact_model) {
    case quality::ContactModel::Frictionless: f.condim = 1; break;
    case quality::ContactModel::Point: f.condim = 3; break;
    case quality::ContactModel::Soft: f.condim = 4; break;
  }
  f.friction = num(cfg.mu) + " " + num(std::max(cfg.torsional_friction, 1e-6)) + " 0.0001";
  return f;
}

// Each joint's lever: 1 for prismatic, for revolute the largest distance from the axis to a
// contact on a link it moves (5 cm when none).
std::vector<double> jointLevers(const planner::Hand& hand, const std::vector<Eigen::Isometry3d>& X,
                                const io::GraspRecord& grasp) {
  const auto& joints = hand.joints();
  std::vector<double> levers(joints.size(), 1.0);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const planner::HandJoint& jt = joints[j];
    if (jt.type == planner::HandJoint::Type::Prismatic) continue;
    const Eigen::Isometry3d X_object_joint = grasp.X_object_tcp * X[static_cast<std::size_t>(jt.parent_link)] * jt.X_parent_joint;
    const Eigen::Vector3d o = X_object_joint.translation();
    const Eigen::Vector3d axis = (X_object_joint.linear() * jt.axis).normalized();
    double lever = 0.0;
    for (const planner::GraspContact& c : grasp.contacts) {
      int l = hand.linkIndex(c.link);
      bool below = false;
      while (l > 0 && !below) {
        const int pj = hand.links()[static_cast<std::size_t>(l)].parent_joint;
        below = pj == static_cast<int>(j);
        l = joints[static_cast<std::size_t>(pj)].parent_link;
      }
      if (!below) continue;
      const Eigen::Vector3d r = c.point - o;
      lever = std::max(lever, (r - r.dot(axis) * axis).norm());
    }
    levers[j] = lever > 0 ? lever : 0.05;
  }
  return levers;
}

// The generalized force of an actuated joint's motor: grip_force times, over the joint and its
// mimics, |multiplier| x lever, so each driven finger presses about grip_force.
double motorForce(const planner::Hand& hand, int actuated, const std::vector<double>& levers, double grip_force) {
  const auto& joints = hand.joints();
  const int a = hand.actuated()[static_cast<std::size_t>(actuated)].joint;
  double total = 0.0;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    double mult = 1.0;
    int cur = static_cast<int>(j);
    while (cur != a && joints[static_cast<std::size_t>(cur)].mimic_of >= 0) {
      mult *= joints[static_cast<std::size_t>(cur)].multiplier;
      cur = joints[static_cast<std::size_t>(cur)].mimic_of;
    }
    if (cur != a) continue;
    total += std::abs(mult) * levers[j];
  }
  return grip_force * std::max(total, 1e-9);
}

}  // namespace

std::string mjcfModel(const planner::Hand& hand, const geometry::TriangleMesh& mesh, double mass,
                      double grip_force, const io::GraspRecord& grasp, const ValidateOptions& o,
                      std::vector<std::string>* warnings, std::string* collision, int* object_geoms) {
  const planner::HandConfig& cfg = hand.config();
  const Friction fr = frictionOf(cfg);
  std::ostringstream assets, world, equality, actuators;
  // Soft-constraint time constant of 2 steps (MuJoCo's stable minimum) keeps the squeezed
  // fingers from sinking into the object.
  const std::string solver = "solref=\"" + num(2 * o.timestep) + " 1\" solimp=\"0.95 0.99 0.001\"";

  // ---- object ----------------------------------------------------------------------------
  const geometry::MassProperties mp = geometry::computeMassProperties(mesh);
  const double density = mp.volume > 0 ? mass / mp.volume : 0.0;
  const Eigen::Matrix3d I = mp.inertia * density;
  const geometry::MeshTopology topo = geometry::analyzeTopology(mesh);
  std::vector<std::vector<int>> parts(static_cast<std::size_t>(std::max(topo.parts, 0)));
  for (std::size_t t = 0; t < topo.part_of_triangle.size(); ++t)
    parts[static_cast<std::size_t>(topo.part_of_triangle[t])].push_back(static_cast<int>(t));
  world << "    <body name=\"object\">\n      <freejoint name=\"object_free\"/>\n"
        << "      <inertial pos=\"" << vec3(mp.center_of_mass) << "\" mass=\"" << num(mass) << "\" fullinertia=\""
        << num(I(0, 0)) << " " << num(I(1, 1)) << " " << num(I(2, 2)) << " " << num(I(0, 1)) << " "
        << num(I(0, 2)) << " " << num(I(1, 2)) << "\"/>\n";
  int geoms = 0, convex_parts = 0, shell_parts = 0, hull_parts = 0, prisms = 0;
  const std::string object_geom = " contype=\"2\" conaffinity=\"1\" condim=\"" + std::to_string(fr.condim) +
                                  "\" friction=\"" + fr.friction + "\" " + solver;
  for (std::size_t p = 0; p < parts.size(); ++p) {
    const geometry::TriangleMesh part = subMesh(mesh, parts[p]);
    bool convex = true;
    if (part.vertices.cols() >= 4) {
      try {
        const double hull = closedVolume(geometry::convexHull(part.vertices));
        const double vol = topo.part_closed[p] ? closedVolume(part) : 0.0;
        convex = hull > 0 && vol >= o.convex_fraction * hull;
      } catch (const std::invalid_argument&) {
        convex = true;  // flat: its hull is the part
      }
    }
    if (convex || static_cast<int>(parts[p].size()) > o.max_shell_triangles) {
      if (!convex) {
        ++hull_parts;
        if (warnings)
          warnings->push_back("object part " + std::to_string(p) + " is not convex and has " +
                              std::to_string(parts[p].size()) + " triangles (> " + std::to_string(o.max_shell_triangles) +
                              "): MuJoCo collides with its convex hull");
      } else {
        ++convex_parts;
      }
      std::vector<Eigen::Vector3d> pts;
      for (Eigen::Index v = 0; v < part.vertices.cols(); ++v) pts.push_back(part.vertices.col(v));
      assets << "    <mesh name=\"o" << geoms << "\" vertex=\"" << vertexList(pts) << "\"/>\n";
      world << "      <geom type=\"mesh\" mesh=\"o" << geoms << "\"" << object_geom << "/>\n";
      ++geoms;
      continue;
    }
    // A shell of prisms: each triangle extruded shell_thickness along its inward normal.
    ++shell_parts;
    for (Eigen::Index t = 0; t < part.triangles.cols(); ++t) {
      const Eigen::Vector3d a = part.vertices.col(part.triangles(0, t));
      const Eigen::Vector3d b = part.vertices.col(part.triangles(1, t));
      const Eigen::Vector3d c = part.vertices.col(part.triangles(2, t));
      const Eigen::Vector3d n = (b - a).cross(c - a);
      const double area2 = n.norm();
      if (!(area2 > 2e-9)) continue;  // below 1 mm^2 / 1000: too thin for MuJoCo's hull
      const Eigen::Vector3d d = o.shell_thickness * n / area2;
      assets << "    <mesh name=\"o" << geoms << "\" vertex=\"" << vertexList({a, b, c, a - d, b - d, c - d}) << "\"/>\n";
      world << "      <geom type=\"mesh\" mesh=\"o" << geoms << "\"" << object_geom << "/>\n";
      ++geoms;
      ++prisms;
    }
  }
  world << "    </body>\n";
  if (object_geoms) *object_geoms = geoms;
  if (collision) {
    std::string s = std::to_string(convex_parts) + " convex part" + (convex_parts == 1 ? "" : "s");
    if (shell_parts) s += ", " + std::to_string(shell_parts) + " non-convex part(s) as " + std::to_string(prisms) + " prisms";
    if (hull_parts) s += ", " + std::to_string(hull_parts) + " non-convex part(s) as hulls";
    *collision = s;
  }

  // ---- hand --------------------------------------------------------------------------------
  Eigen::VectorXd q(hand.dof());
  for (int i = 0; i < hand.dof(); ++i) {
    const std::string& name = hand.actuated()[static_cast<std::size_t>(i)].name;
    bool found = false;
    for (const auto& [n, v] : grasp.grasp_joints)
      if (n == name) q[i] = v, found = true;
    if (!found) throw InputError("grasp_joints", "no value for the hand's joint " + name);
  }
  const Eigen::VectorXd values = hand.jointValues(q);
  const std::vector<Eigen::Isometry3d> X_tcp_link = hand.linkPosesFromJoints(values);
  const std::vector<double> levers = jointLevers(hand, X_tcp_link, grasp);
  const auto& links = hand.links();
  const auto& joints = hand.joints();
  const std::string hand_geom = " contype=\"1\" conaffinity=\"2\" condim=\"" + std::to_string(fr.condim) +
                                "\" friction=\"" + fr.friction + "\" " + solver;
  int mesh_count = 0;
  // Bodies, depth first from the root (links are ordered parents first).
  std::function<void(int, int)> body = [&](int l, int depth) {
    const std::string pad(static_cast<std::size_t>(4 + 2 * depth), ' ');
    world << pad << "  <inertial pos=\"0 0 0\" mass=\"0.05\" diaginertia=\"1e-5 1e-5 1e-5\"/>\n";
    for (const planner::LinkShape& s : links[static_cast<std::size_t>(l)].shapes) {
      const std::string at = poseAttrs(s.X_link_shape);
      switch (s.shape.type()) {
        case geometry::Shape::Type::Box: {
          // MuJoCo 2.2 gives one contact point per pair of convex geoms: a pad on a face would
          // pivot on that point. A contact link's box is a grid of boxes of at most pad_cell
          // (same volume) across its two longer sides, one contact each: the pad presses as a
          // patch. Its thickness (the shortest side, the pad's normal) stays whole.
          const Eigen::Vector3d size = s.shape.boxSize();
          Eigen::Vector3i n = Eigen::Vector3i::Ones();
          int thin;
          size.minCoeff(&thin);
          if (links[static_cast<std::size_t>(l)].contact)
            for (int k = 0; k < 3; ++k)
              if (k != thin) n[k] = std::clamp(static_cast<int>(std::ceil(size[k] / o.pad_cell - 1e-9)), 1, 8);
          const Eigen::Vector3d cell = size.cwiseQuotient(n.cast<double>());
          for (int i = 0; i < n[0]; ++i)
            for (int j = 0; j < n[1]; ++j)
              for (int k = 0; k < n[2]; ++k) {
                const Eigen::Vector3d c = (Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5).cwiseProduct(cell) - size / 2);
                Eigen::Isometry3d X = s.X_link_shape;
                X.translate(c);
                world << pad << "  <geom type=\"box\" size=\"" << vec3(cell / 2) << "\" " << poseAttrs(X) << hand_geom << "/>\n";
              }
          break;
        }
        case geometry::Shape::Type::Sphere:
          world << pad << "  <geom type=\"sphere\" size=\"" << num(s.shape.radius()) << "\" " << at << hand_geom << "/>\n";
          break;
        case geometry::Shape::Type::Capsule:
          world << pad << "  <geom type=\"capsule\" size=\"" << num(s.shape.radius()) << " " << num(s.shape.length() / 2)
                << "\" " << at << hand_geom << "/>\n";
          break;
        case geometry::Shape::Type::Cylinder:
          world << pad << "  <geom type=\"cylinder\" size=\"" << num(s.shape.radius()) << " " << num(s.shape.length() / 2)
                << "\" " << at << hand_geom << "/>\n";
          break;
        case geometry::Shape::Type::Convex:
        case geometry::Shape::Type::Mesh: {
          const geometry::TriangleMesh* tm = s.shape.triangleMesh();
          std::vector<Eigen::Vector3d> pts;
          for (Eigen::Index v = 0; tm && v < tm->vertices.cols(); ++v) pts.push_back(tm->vertices.col(v));
          if (pts.size() < 4) break;
          assets << "    <mesh name=\"h" << mesh_count << "\" vertex=\"" << vertexList(pts) << "\"/>\n";
          world << pad << "  <geom type=\"mesh\" mesh=\"h" << mesh_count << "\" " << at << hand_geom << "/>\n";
          ++mesh_count;
          break;
        }
      }
    }
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const planner::HandJoint& jt = joints[j];
      if (jt.parent_link != l) continue;
      const bool moving = jt.actuated >= 0 || jt.mimic_of >= 0;
      Eigen::Isometry3d X = jt.X_parent_joint;
      if (!moving && jt.type != planner::HandJoint::Type::Fixed) {  // held at its value: baked in
        const double v = values[static_cast<Eigen::Index>(j)];
        if (jt.type == planner::HandJoint::Type::Prismatic) X.translate(v * jt.axis);
        else X.rotate(Eigen::AngleAxisd(v, jt.axis.normalized()));
      }
      world << pad << "  <body name=\"l_" << links[static_cast<std::size_t>(jt.child_link)].name << "\" " << poseAttrs(X) << ">\n";
      if (moving && jt.type != planner::HandJoint::Type::Fixed) {
        const bool slide = jt.type == planner::HandJoint::Type::Prismatic;
        world << pad << "    <joint name=\"j_" << jt.name << "\" type=\"" << (slide ? "slide" : "hinge") << "\" axis=\""
              << vec3(jt.axis.normalized()) << "\"";
        if (jt.type != planner::HandJoint::Type::Continuous)
          world << " limited=\"true\" range=\"" << num(jt.lower) << " " << num(jt.upper) << "\"";
        // Damping grip_force x lever^2 / closing_speed: pressed with grip_force, the joint's
        // fingertip moves at most closing_speed (the motor's force is shared by the joint and
        // its mimics, whose damping adds up the same way).
        const double lever = levers[j];
        world << " damping=\"" << num(grip_force * lever * lever / o.closing_speed) << "\" armature=\"0.001\"/>\n";
        if (jt.mimic_of >= 0)
          equality << "    <joint joint1=\"j_" << jt.name << "\" joint2=\"j_" << joints[static_cast<std::size_t>(jt.mimic_of)].name
                   << "\" polycoef=\"" << num(jt.offset) << " " << num(jt.multiplier) << " 0 0 0\" " << solver << "/>\n";
      }
      body(jt.child_link, depth + 1);
      world << pad << "  </body>\n";
    }
  };
  const Eigen::Isometry3d X_object_root = grasp.X_object_tcp * X_tcp_link[0];
  world << "    <body name=\"l_" << links[0].name << "\" " << poseAttrs(X_object_root) << ">\n";
  body(0, 0);
  world << "    </body>\n";
  for (int i = 0; i < hand.dof(); ++i) {
    const planner::ActuatedJoint& a = hand.actuated()[static_cast<std::size_t>(i)];
    const double F = motorForce(hand, i, levers, grip_force);
    actuators << "    <motor name=\"m_" << a.name << "\" joint=\"j_" << a.name << "\" ctrllimited=\"true\" ctrlrange=\""
              << num(-F) << " " << num(F) << "\"/>\n";
  }

  std::ostringstream xml;
  xml << "<mujoco model=\"graspsynth\">\n"
      << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n"
      << "  <option timestep=\"" << num(o.timestep) << "\" gravity=\"0 0 0\" cone=\"elliptic\" impratio=\"10\""
      << " noslip_iterations=\"4\" jacobian=\"sparse\"/>\n"
      << "  <size nconmax=\"300\" njmax=\"1500\"/>\n"
      << "  <asset>\n" << assets.str() << "  </asset>\n"
      << "  <worldbody>\n" << world.str() << "  </worldbody>\n";
  if (!equality.str().empty()) xml << "  <equality>\n" << equality.str() << "  </equality>\n";
  xml << "  <actuator>\n" << actuators.str() << "  </actuator>\n</mujoco>\n";
  return xml.str();
}

}  // namespace graspsynth::sim
