// The Python module `graspsynth` (README "Python"): quality, load_mesh / Mesh, Hand.load and
// plan, numpy in and out. Each function takes the options of its command (`graspsynth quality`,
// `graspsynth plan`) under the flag's name with '_' for '-' and the same defaults, builds the
// same library inputs and calls the same library functions, so a plan with the same mesh, hand
// and seed gives the grasps the command line writes. Bad input raises ValueError with the
// message the command line prints (an option named by its Python name), a wrong type TypeError.
#include "graspsynth/core/error.hpp"
#include "graspsynth/core/json.hpp"
#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/stable_poses.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/io/quality_input.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/plan_settings.hpp"
#include "graspsynth/planner/planner.hpp"
#include "graspsynth/quality/quality.hpp"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace py = pybind11;

namespace graspsynth::python {
namespace {

using json::Json;
using json::OrderedJson;

// ---- conversions --------------------------------------------------------------------------

// A Python value (None, bool, int, float, str, sequences, numpy arrays and scalars) as JSON, for
// the library's JSON input readers; `name` names it in a TypeError.
Json toJson(const py::handle& value, const std::string& name) {
  if (value.is_none()) return nullptr;
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>();
  if (py::isinstance<py::int_>(value)) {
    try {
      return value.cast<std::int64_t>();
    } catch (const py::cast_error&) {
      return value.cast<double>();  // beyond 64 bits: the reader's range check names it
    }
  }
  if (py::isinstance<py::float_>(value)) return value.cast<double>();
  if (py::isinstance<py::str>(value)) return value.cast<std::string>();
  if (py::hasattr(value, "tolist")) return toJson(value.attr("tolist")(), name);  // numpy
  if (py::isinstance<py::sequence>(value)) {
    Json array = Json::array();
    for (const py::handle item : value) array.push_back(toJson(item, name));
    return array;
  }
  throw py::type_error(name + ": cannot convert a " + std::string(py::str(py::type::of(value).attr("__name__"))) +
                       " to a number, string or list");
}

// JSON output (the quality metrics) as Python objects.
py::object toPython(const OrderedJson& j) {
  switch (j.type()) {
    case OrderedJson::value_t::null: return py::none();
    case OrderedJson::value_t::boolean: return py::bool_(j.get<bool>());
    case OrderedJson::value_t::number_integer: return py::int_(j.get<std::int64_t>());
    case OrderedJson::value_t::number_unsigned: return py::int_(j.get<std::uint64_t>());
    case OrderedJson::value_t::number_float: return py::float_(j.get<double>());
    case OrderedJson::value_t::string: return py::str(j.get<std::string>());
    case OrderedJson::value_t::array: {
      py::list list;
      for (const OrderedJson& item : j) list.append(toPython(item));
      return std::move(list);
    }
    case OrderedJson::value_t::object: {
      py::dict dict;
      for (auto it = j.begin(); it != j.end(); ++it) dict[py::str(it.key())] = toPython(it.value());
      return std::move(dict);
    }
    default: return py::none();
  }
}

// An N x C array of doubles (a copy), or ValueError naming `name`.
Eigen::MatrixXd rowsOf(const py::handle& value, const std::string& name, int columns) {
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!a) throw py::type_error(name + ": expected an array of numbers (N x " + std::to_string(columns) + ")");
  if (a.ndim() != 2 || a.shape(1) != columns) {
    std::string shape;
    for (py::ssize_t d = 0; d < a.ndim(); ++d) shape += (d ? ", " : "") + std::to_string(a.shape(d));
    throw InputError(name, "expected an N x " + std::to_string(columns) + " array, got shape (" + shape + ")");
  }
  Eigen::MatrixXd m(a.shape(0), columns);
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (int k = 0; k < columns; ++k) m(i, k) = a.at(i, k);
  return m;
}

py::array_t<double> toNumpy(const Eigen::MatrixXd& m) {
  py::array_t<double> a({m.rows(), m.cols()});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index k = 0; k < m.cols(); ++k) r(i, k) = m(i, k);
  return a;
}

py::array_t<double> toNumpy(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

// Option values of keyword arguments: the option's name in every error.
template <class T>
T optionValue(const py::handle& value, const std::string& name, const char* expected) {
  if constexpr (std::is_integral_v<T>) {
    if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::int_>(value) || py::hasattr(value, "__index__")))
      throw py::type_error(name + ": expected " + expected + ", got " +
                           std::string(py::str(py::type::of(value).attr("__name__"))));
    const py::int_ i = py::reinterpret_borrow<py::object>(value.attr("__index__")());
    try {
      return i.cast<T>();
    } catch (const py::cast_error&) {
      throw InputError(name, py::repr(i).cast<std::string>() + " is out of range, expected " + expected);
    }
  } else if constexpr (std::is_floating_point_v<T>) {
    if (py::isinstance<py::bool_>(value) || !(py::isinstance<py::float_>(value) || py::isinstance<py::int_>(value) ||
                                              py::hasattr(value, "__float__")))
      throw py::type_error(name + ": expected " + expected + ", got " +
                           std::string(py::str(py::type::of(value).attr("__name__"))));
    return py::float_(py::reinterpret_borrow<py::object>(value)).cast<double>();
  } else {
    if (!py::isinstance<py::str>(value))
      throw py::type_error(name + ": expected " + expected + ", got " +
                           std::string(py::str(py::type::of(value).attr("__name__"))));
    return value.cast<std::string>();
  }
}

// ---- meshes and hands ---------------------------------------------------------------------

// A mesh in the object frame (metres), with the file it came from.
struct Mesh {
  geometry::TriangleMesh mesh;
  std::string file;   ///< empty for a mesh made from arrays
  std::string units = "m";
  double scale = 1.0;
};

Mesh loadMesh(const std::string& path, const std::string& units, double scale) {
  const geometry::LoadOptions load = geometry::loadOptions(units, scale);
  Mesh m;
  m.mesh = geometry::loadMesh(path, load);
  m.file = path;
  m.units = geometry::toString(load.units);
  m.scale = scale;
  return m;
}

Mesh meshFromArrays(const py::handle& vertices, const py::handle& triangles) {
  const Eigen::MatrixXd v = rowsOf(vertices, "vertices", 3);
  const auto t = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(triangles);
  if (!t || t.ndim() != 2 || t.shape(1) != 3) throw InputError("triangles", "expected an M x 3 array of vertex indices");
  Mesh m;
  m.mesh.vertices = v.transpose();
  m.mesh.triangles.resize(3, t.shape(0));
  for (py::ssize_t i = 0; i < t.shape(0); ++i)
    for (int k = 0; k < 3; ++k) {
      const std::int64_t index = t.at(i, k);
      if (index < 0 || index >= v.rows())
        throw InputError("triangles[" + std::to_string(i) + "]", "vertex index " + std::to_string(index) +
                                                                   " is out of range, expected 0.." + std::to_string(v.rows() - 1));
      m.mesh.triangles(k, i) = static_cast<int>(index);
    }
  for (Eigen::Index i = 0; i < v.rows(); ++i)
    if (!v.row(i).allFinite()) throw InputError("vertices[" + std::to_string(i) + "]", "expected finite coordinates");
  return m;
}

py::dict massProperties(const Mesh& m) {
  const geometry::MassProperties p = geometry::computeMassProperties(m.mesh);
  py::dict d;
  d["volume"] = p.volume;
  d["center_of_mass"] = toNumpy(p.center_of_mass);
  d["inertia"] = toNumpy(Eigen::MatrixXd(p.inertia));
  d["max_radius"] = p.max_radius;
  d["surface_area"] = p.surface_area;
  d["from"] = p.from;
  d["warnings"] = p.warnings;
  return d;
}

struct Hand {
  std::shared_ptr<const planner::Hand> hand;
};

Hand handOf(const py::handle& value) {
  if (py::isinstance<Hand>(value)) return value.cast<Hand>();
  const std::string name = optionValue<std::string>(value, "hand", "a Hand or a hand name or config path");
  return Hand{std::make_shared<const planner::Hand>(planner::loadHand(name))};
}

// ---- quality ------------------------------------------------------------------------------

// Fields of one `graspsynth quality` input object that quality() takes as keywords.
const std::set<std::string> kQualityInputKeys = {
    "contact_model", "torsional_friction", "max_normal_force", "cone_edges", "edge_normalization",
    "torque_reference", "torque_scale", "task_wrench", "planar", "wrench_metric"};

// The metrics of `graspsynth quality` for contacts given as arrays: points and outward normals
// N x 3 (N x 2 planar, m), friction one mu or one per contact; keywords: the input fields above
// and the command's options (method, metrics, samples, seed, max_hull_points,
// max_qhull_wrenches). Returns the command's output object as a dict.
py::dict qualityOf(const py::handle& points, const py::handle& normals, const py::handle& friction, const py::kwargs& kwargs) {
  namespace q = quality;
  Json input = Json::object();
  q::QualityOptions base;
  std::string method = "fast", metrics = "all";
  bool metrics_given = false;
  std::optional<py::handle> force_group;  // one integer per contact
  for (const auto& [key, value] : kwargs) {
    const std::string name = key.cast<std::string>();
    if (name == "force_group") {
      force_group = value;
    } else if (kQualityInputKeys.count(name)) {
      input[name] = toJson(value, name);
    } else if (name == "method") {
      method = optionValue<std::string>(value, name, "fast or qhull");
      if (method != "fast" && method != "qhull") throw InputError("method", "expected fast or qhull, got '" + method + "'");
    } else if (name == "metrics") {
      metrics = optionValue<std::string>(value, name, "a comma list of metric names");
      metrics_given = metrics != "all";
    } else if (name == "samples") {
      base.epsilon_samples = optionValue<int>(value, name, "an integer in 1..10000000");
      if (base.epsilon_samples < 1 || base.epsilon_samples > 10000000)
        throw InputError("samples", std::to_string(base.epsilon_samples) + " is out of range, expected 1..10000000");
    } else if (name == "seed") {
      base.seed = optionValue<unsigned long>(value, name, "an integer >= 0");
    } else if (name == "max_hull_points") {
      base.max_hull_points = optionValue<long>(value, name, "an integer in 1..100000000");
      if (base.max_hull_points < 1 || base.max_hull_points > 100000000)
        throw InputError(name, std::to_string(base.max_hull_points) + " is out of range, expected 1..100000000");
    } else if (name == "max_qhull_wrenches") {
      base.max_qhull_wrenches = optionValue<long>(value, name, "an integer in 1..100000");
      if (base.max_qhull_wrenches < 1 || base.max_qhull_wrenches > 100000)
        throw InputError(name, std::to_string(base.max_qhull_wrenches) + " is out of range, expected 1..100000");
    } else {
      throw py::type_error("quality() got an unexpected keyword argument '" + name + "'");
    }
  }
  base.method = method == "qhull" ? q::Method::Qhull : q::Method::Fast;
  base.metrics = q::parseMetrics(metrics);
  base.explicit_metrics = metrics_given;

  const int columns = input.contains("planar") && input["planar"] == true ? 2 : 3;
  const Eigen::MatrixXd p = rowsOf(points, "points", columns), n = rowsOf(normals, "normals", columns);
  if (p.rows() != n.rows())
    throw InputError("normals", std::to_string(n.rows()) + " rows, expected one per point (" + std::to_string(p.rows()) + ")");
  std::vector<double> mu;
  const auto f = py::array_t<double, py::array::forcecast>::ensure(friction);
  if (!f) throw py::type_error("friction: expected a number or one number per contact");
  if (f.ndim() == 0) {
    input["mu"] = toJson(friction, "friction");
  } else if (f.ndim() == 1 && f.shape(0) == p.rows()) {
    for (py::ssize_t i = 0; i < f.shape(0); ++i) mu.push_back(f.at(i));
  } else {
    throw InputError("friction", "expected a number or one per contact (" + std::to_string(p.rows()) + ")");
  }
  std::vector<long> groups;
  if (force_group) {
    const auto g = py::array_t<long, py::array::forcecast>::ensure(*force_group);
    if (!g || g.ndim() != 1 || g.shape(0) != p.rows())
      throw InputError("force_group", "expected one integer per contact (" + std::to_string(p.rows()) + ")");
    for (py::ssize_t i = 0; i < g.shape(0); ++i) groups.push_back(g.at(i));
  }
  Json contacts = Json::array();
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    Json c = Json::object();
    if (!groups.empty()) c["force_group"] = groups[static_cast<std::size_t>(i)];
    c["point"] = Json::array();
    c["normal"] = Json::array();
    for (int k = 0; k < columns; ++k) {
      c["point"].push_back(p(i, k));
      c["normal"].push_back(n(i, k));
    }
    if (!mu.empty()) c["mu"] = mu[static_cast<std::size_t>(i)];
    contacts.push_back(c);
  }
  input["contacts"] = contacts;

  const io::QualityInput parsed = io::parseQualityInput(input, base);
  const q::QualityResult result = q::evaluate(parsed.set, parsed.options);
  return toPython(io::qualityOutputJson(parsed, result));
}

// ---- plan ---------------------------------------------------------------------------------

// Library fields -> plan()'s option names (as apps/plan_command.cpp maps them to flags).
const std::map<std::string, std::string> kPlanOptionNames = {
    {"min_pose_distance", "min_distance"}, {"score_metric", "metric"}, {"table_up", "up"},
    {"obstacles", "scene"}};

// plan()'s keywords: the plan's settings (planner::PlanSettings, the defaults of `graspsynth
// plan`) and the scene.
struct PlanArgs {
  planner::PlanSettings plan;
  std::vector<std::string> scene;
  std::string scene_units = "m";
};

PlanArgs planArgs(const py::kwargs& kwargs) {
  PlanArgs a;
  for (const auto& [key, value] : kwargs) {
    const std::string n = key.cast<std::string>();
    if (n == "seed") a.plan.seed = optionValue<std::uint64_t>(value, n, "an integer >= 0");
    else if (n == "num_grasps") a.plan.num_grasps = optionValue<int>(value, n, "an integer");
    else if (n == "max_candidates") a.plan.max_candidates = optionValue<long>(value, n, "an integer");
    else if (n == "time_limit") a.plan.time_limit = optionValue<double>(value, n, "seconds");
    else if (n == "threads") a.plan.threads = optionValue<int>(value, n, "an integer");
    else if (n == "cone_edges") a.plan.cone_edges = optionValue<int>(value, n, "an integer");
    else if (n == "robust_samples") a.plan.robust_samples = optionValue<int>(value, n, "an integer");
    else if (n == "robust_pool") a.plan.robust_pool = optionValue<int>(value, n, "an integer");
    else if (n == "min_distance") a.plan.min_distance = optionValue<double>(value, n, "a distance in m");
    else if (n == "metric") a.plan.metric = optionValue<std::string>(value, n, "a metric name");
    else if (n == "output_metrics") a.plan.output_metrics = optionValue<std::string>(value, n, "a comma list of metric names");
    else if (n == "support_plane") a.plan.support_plane = optionValue<std::string>(value, n, "a plane such as 'z=0' or 'none'");
    else if (n == "up") a.plan.up = optionValue<std::string>(value, n, "a direction such as 'z' or '0,0,1'");
    else if (n == "approach_cone") a.plan.approach_cone = optionValue<std::string>(value, n, "'DX,DY,DZ:DEG'");
    else if (n == "scene_units") a.scene_units = optionValue<std::string>(value, n, "m, cm or mm");
    else if (n == "stable_pose") a.plan.stable_pose = optionValue<int>(value, n, "a pose index >= 0");
    else if (n == "mass") a.plan.mass = optionValue<double>(value, n, "a mass in kg");
    else if (n == "density") a.plan.density = optionValue<double>(value, n, "a density in kg/m^3");
    else if (n == "grip_force") a.plan.grip_force = optionValue<double>(value, n, "a force in N");
    else if (n == "scene") {
      if (py::isinstance<py::str>(value)) a.scene = {value.cast<std::string>()};
      else
        for (const py::handle item : value) a.scene.push_back(optionValue<std::string>(item, n, "mesh file paths"));
    } else {
      throw py::type_error("plan() got an unexpected keyword argument '" + n + "'");
    }
  }
  return a;
}

// What plan() returns: the grasps file of the plan (as `graspsynth plan` writes it) and its
// grasps as Python objects.
struct PlanOutput {
  io::GraspsFile file;
};

// Plans as `graspsynth plan` does (apps/plan_command.cpp): the same options from the same
// settings, the same support plane and table frame, the scene in that frame.
PlanOutput planWith(const Mesh& m, const planner::Hand& hand, const PlanArgs& a) {
  planner::PlanOptions options = planner::planOptions(a.plan);
  geometry::LoadOptions scene_load;
  try {
    scene_load.units = geometry::unitsFromString(a.scene_units);
  } catch (const InputError& e) {
    throw e.renamed("scene_units");
  }
  io::PlanInputs info;
  info.object_file = m.file;
  info.units = m.units;
  info.scale = m.scale;
  const planner::PlanSupport support =
      planner::planSupport(a.plan, m.mesh, m.file.empty() ? "the mesh" : m.file, options);
  info.support_plane_from = support.from;
  if (support.stable_pose)
    info.stable_pose = io::StablePoseInfo{*a.plan.stable_pose, support.stable_pose->probability,
                                          support.stable_pose->X_table_object};
  for (const std::string& file : a.scene) {
    geometry::TriangleMesh obstacle;
    try {
      obstacle = geometry::loadMesh(file, scene_load);
    } catch (const InputError& e) {
      throw e.within("scene");
    } catch (const std::invalid_argument& e) {
      throw InputError("scene", e.what());
    }
    options.obstacles.push_back(geometry::transformed(obstacle, support.X_object_table));
    info.scene.push_back(io::SceneInfo{file, a.scene_units, support.X_object_table});
  }

  planner::PlanResult result;
  {
    py::gil_scoped_release release;  // the search runs without the GIL
    try {
      result = planner::planGrasps(hand, m.mesh, options);
    } catch (const InputError& e) {  // the mesh itself, named by its file as plan does
      if (e.field() == "mesh" && e.context().empty() && !m.file.empty()) throw InputError("", e.problem(), m.file);
      throw;
    }
  }
  return PlanOutput{io::fromPlan(hand, options, result, info)};
}

template <class T>
py::object optional(const std::optional<T>& v) {
  return v ? py::cast(*v) : py::none();
}

// The grasps of the file as dicts: each grasp of the grasps file `graspsynth plan` writes, field
// for field (from its JSON text, so the numbers are the file's), with X_object_tcp (4 x 4),
// position, quat_xyzw and the approach and retreat directions as numpy arrays, plus
// contact_points and contact_normals (N x 3 arrays, object frame).
py::list graspDicts(const io::GraspsFile& file) {
  const py::module_ np = py::module_::import("numpy");
  const OrderedJson doc = OrderedJson::parse(io::toJson(file));
  py::list grasps;
  for (const OrderedJson& g : doc.at("grasps")) {
    py::dict d = toPython(g);
    for (const char* key : {"X_object_tcp", "position", "quat_xyzw"})
      if (d.contains(key)) d[key] = np.attr("array")(d[key], "float64");
    for (const char* key : {"approach", "retreat"})
      if (d.contains(key) && py::isinstance<py::dict>(d[key]) && d[key].contains("direction"))
        d[key]["direction"] = np.attr("array")(d[key]["direction"], "float64");
    py::list points, normals;
    for (const OrderedJson& c : g.at("contacts")) {
      points.append(toPython(c.at("point")));
      normals.append(toPython(c.at("normal")));
    }
    d["contact_points"] = np.attr("array")(points, "float64").attr("reshape")(-1, 3);
    d["contact_normals"] = np.attr("array")(normals, "float64").attr("reshape")(-1, 3);
    grasps.append(d);
  }
  return grasps;
}

// Runs body; an InputError naming a library field without context (an option) names plan()'s
// option instead.
template <class Body>
auto withOptionNames(Body&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    if (!e.context().empty()) throw;
    const auto it = kPlanOptionNames.find(e.field());
    throw it == kPlanOptionNames.end() ? e : e.renamed(it->second);
  }
}

}  // namespace
}  // namespace graspsynth::python

PYBIND11_MODULE(graspsynth, m) {
  using namespace graspsynth;
  using namespace graspsynth::python;
  m.doc() = "graspsynth: grasp quality and sampling-based grasp planning (SI units, outward normals).";
  m.attr("__version__") = GRASPSYNTH_VERSION;
  // InputError is a std::invalid_argument: pybind11 raises ValueError with its one line.

  m.def("quality", &qualityOf, py::arg("points"), py::arg("normals"), py::arg("friction") = 0.5,
        "Grasp-wrench-space metrics of contacts (points, outward normals: N x 3 arrays in m; friction: mu, "
        "one or per contact), as `graspsynth quality` prints them. Keywords: the quality input fields "
        "(contact_model, torsional_friction, max_normal_force, cone_edges, edge_normalization, torque_reference, "
        "torque_scale, task_wrench, planar, wrench_metric), force_group (one integer per contact: contacts of one "
        "group >= 0 share max_normal_force in the physical metrics, -1 none) and the command's options (method, "
        "metrics, samples, seed, max_hull_points, max_qhull_wrenches).");

  py::class_<Mesh>(m, "Mesh", "A triangle mesh in the object frame (metres).")
      .def(py::init(&meshFromArrays), py::arg("vertices"), py::arg("triangles"),
           "A mesh from arrays: vertices N x 3 (m), triangles M x 3 vertex indices, counter-clockwise seen from "
           "outside.")
      .def_property_readonly("vertices", [](const Mesh& s) { return toNumpy(Eigen::MatrixXd(s.mesh.vertices.transpose())); })
      .def_property_readonly("triangles", [](const Mesh& s) {
        py::array_t<std::int32_t> a({s.mesh.triangles.cols(), Eigen::Index(3)});
        auto r = a.mutable_unchecked<2>();
        for (Eigen::Index i = 0; i < s.mesh.triangles.cols(); ++i)
          for (int k = 0; k < 3; ++k) r(i, k) = s.mesh.triangles(k, i);
        return a;
      })
      .def_readonly("file", &Mesh::file)
      .def_readonly("units", &Mesh::units)
      .def_readonly("scale", &Mesh::scale)
      .def("mass_properties", &massProperties,
           "Volume (m^3), center_of_mass (m), inertia about it at unit density (m^5), max_radius, surface_area, "
           "from (the rule used) and warnings.")
      .def("__repr__", [](const Mesh& s) {
        return "<graspsynth.Mesh " + (s.file.empty() ? std::string("from arrays") : "'" + s.file + "'") + ": " +
               std::to_string(s.mesh.vertices.cols()) + " vertices, " + std::to_string(s.mesh.triangles.cols()) +
               " triangles>";
      });
  m.def("load_mesh", &loadMesh, py::arg("path"), py::arg("units") = "m", py::arg("scale") = 1.0,
        "Loads a mesh file (OBJ, STL, PLY, OFF, glTF, COLLADA) as `graspsynth plan` does: units m, cm or mm, "
        "then an extra uniform scale.");

  py::class_<Hand>(m, "Hand", "A robot hand: a built-in one or a hand config JSON with its URDF.")
      .def_static("load", [](const std::string& name) { return Hand{std::make_shared<const planner::Hand>(planner::loadHand(name))}; },
                  py::arg("name_or_config"), "A built-in hand (parallel-jaw, three-finger) or a hand config file.")
      .def_static("builtin_names", &planner::builtinHandNames)
      .def_property_readonly("name", [](const Hand& h) { return h.hand->name(); })
      .def_property_readonly("source", [](const Hand& h) { return h.hand->source(); })
      .def_property_readonly("tcp_link", [](const Hand& h) { return h.hand->tcpLink(); })
      .def_property_readonly("dof", [](const Hand& h) { return h.hand->dof(); })
      .def_property_readonly("joint_names", [](const Hand& h) {
        std::vector<std::string> names;
        for (const planner::ActuatedJoint& j : h.hand->actuated()) names.push_back(j.name);
        return names;
      })
      .def("__repr__", [](const Hand& h) { return "<graspsynth.Hand '" + h.hand->name() + "'>"; });

  py::class_<PlanOutput>(m, "PlanResult", "The grasps of a plan and how the search went.")
      .def_property_readonly("grasps", [](const PlanOutput& o) { return graspDicts(o.file); },
                             "The grasps, best first: dicts with the fields of the grasps file's grasps, X_object_tcp "
                             "(4 x 4), position, quat_xyzw and directions as numpy arrays, contact_points and "
                             "contact_normals (N x 3)")
      .def_property_readonly("candidates_evaluated", [](const PlanOutput& o) { return o.file.run.candidates_evaluated; })
      .def_property_readonly("force_closure_candidates", [](const PlanOutput& o) { return o.file.run.force_closure_candidates; })
      .def_property_readonly("stop_reason", [](const PlanOutput& o) { return std::string(planner::toString(o.file.run.stop_reason)); })
      .def_property_readonly("time_s", [](const PlanOutput& o) { return o.file.run.time_s; })
      .def_property_readonly("notes", [](const PlanOutput& o) { return o.file.run.notes; })
      .def_property_readonly("mass", [](const PlanOutput& o) { return optional(o.file.object.mass); })
      .def("to_json", [](const PlanOutput& o) { return io::toJson(o.file); },
           "The grasps file (graspsynth.grasps/1) `graspsynth plan` writes for this plan.")
      .def("__len__", [](const PlanOutput& o) { return o.file.grasps.size(); });

  m.def(
      "plan",
      [](const py::object& mesh, const py::object& hand, const py::kwargs& kwargs) {
        const PlanArgs args = withOptionNames([&] { return planArgs(kwargs); });
        const Hand h = handOf(hand);
        Mesh loaded;
        const Mesh* mp = nullptr;
        if (py::isinstance<Mesh>(mesh)) mp = &mesh.cast<const Mesh&>();
        else {
          loaded = loadMesh(optionValue<std::string>(mesh, "mesh", "a Mesh or a mesh file path"), "m", 1.0);
          mp = &loaded;
        }
        return withOptionNames([&] { return planWith(*mp, *h.hand, args); });
      },
      py::arg("mesh"), py::arg("hand") = "parallel-jaw",
      "Ranked force-closure grasps of a mesh (a Mesh or a file path in m) for a hand (a Hand, or a built-in "
      "name or config path), as `graspsynth plan` plans them: options seed, num_grasps, max_candidates, "
      "time_limit, threads, metric, output_metrics, cone_edges, min_distance, support_plane, up, stable_pose, "
      "approach_cone, scene, scene_units, mass, density, grip_force, robust_samples, robust_pool with the command's "
      "defaults. The GIL is released while planning.");
}
