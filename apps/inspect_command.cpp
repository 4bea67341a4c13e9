// graspsynth inspect MESH [--units m|cm|mm] [--scale S]: loads a mesh and prints one JSON object
// with its size, topology and unit-density mass properties, all in metres.
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"

#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace graspsynth::apps {
namespace {

namespace g = graspsynth::geometry;
using OrderedJson = nlohmann::ordered_json;

struct InspectCommandOptions {
  std::string file;
  std::string units = "m";
  double scale = 1.0;
};

OrderedJson toJson(const Eigen::Vector3d& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }

OrderedJson toJson(const Eigen::Matrix3d& m) {
  OrderedJson rows = OrderedJson::array();
  for (int r = 0; r < 3; ++r) rows.push_back(toJson(Eigen::Vector3d(m.row(r).transpose())));
  return rows;
}

int runInspect(const InspectCommandOptions& cli) {
  const g::LoadOptions load = g::loadOptions(cli.units, cli.scale);
  std::vector<std::string> warnings;
  const g::TriangleMesh mesh = g::loadMesh(cli.file, load, &warnings);
  const g::MeshTopology topo = g::analyzeTopology(mesh);
  const std::string size = sizeWarning(mesh, load);
  if (!size.empty()) {
    printWarning(size);
    warnings.push_back(size);
  }
  for (const std::string& w : topologyWarnings(mesh)) warnings.push_back(w);
  const g::MassProperties mp = namingMeshFile(cli.file, [&] { return g::computeMassProperties(mesh); });
  warnings.insert(warnings.end(), mp.warnings.begin(), mp.warnings.end());
  const auto [lo, hi] = g::boundingBox(mesh);

  OrderedJson out;
  out["file"] = cli.file;
  out["units"] = g::toString(load.units);
  out["vertices"] = mesh.vertices.cols();
  out["triangles"] = mesh.triangles.cols();
  out["bbox_min"] = toJson(lo);
  out["bbox_max"] = toJson(hi);
  out["closed"] = topo.closed;
  out["parts"] = topo.parts;
  out["volume"] = mp.volume;
  out["center_of_mass"] = toJson(mp.center_of_mass);
  out["inertia"] = toJson(mp.inertia);
  out["max_radius"] = mp.max_radius;
  out["surface_area"] = mp.surface_area;
  out["mass_properties_from"] = mp.from;
  out["warnings"] = warnings;
  writeOutput("", out.dump(2) + "\n");
  return 0;
}

}  // namespace

void addInspectCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<InspectCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "inspect",
      "Load a mesh (OBJ, STL, PLY, OFF, glTF/GLB, COLLADA) and print its size, topology and "
      "unit-density mass properties as JSON, in metres.");
  sub->add_option("MESH", cli->file, "mesh file")->required();
  sub->add_option("--units", cli->units, "length unit of the file: m (default), cm or mm");
  sub->add_option("--scale", cli->scale, "extra uniform scale applied after --units (default 1)");
  sub->callback([cli, &runner] {
    runner = [cli] {
      return withFlagNames({{"units", "--units"}, {"scale", "--scale"}}, [&] { return runInspect(*cli); });
    };
  });
}

}  // namespace graspsynth::apps
