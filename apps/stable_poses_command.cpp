// graspsynth stable-poses MESH: the poses the object can rest in on a table, with their
// quasi-static probabilities and transforms (geometry/stable_poses.hpp), most likely first.
// `plan --stable-pose K` plans for pose K of this list.
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/stable_poses.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <memory>
#include <sstream>
#include <string>

namespace graspsynth::apps {
namespace {

namespace g = graspsynth::geometry;
using OrderedJson = nlohmann::ordered_json;

struct StablePosesCli {
  std::string file;
  std::string units = "m";
  double scale = 1.0;
  double min_probability = 0.0;
  std::string format = "json";
  std::string out;
};

OrderedJson vec(const Eigen::Vector3d& v) { return OrderedJson::array({v.x(), v.y(), v.z()}); }

int runStablePoses(const StablePosesCli& cli) {
  if (cli.format != "json" && cli.format != "table")
    throw InputError("--format", "expected json or table, got '" + cli.format + "'");
  if (!(cli.min_probability >= 0 && cli.min_probability <= 1))
    throw InputError("--min-probability", roundTrip(cli.min_probability) + " is invalid, expected a value in [0, 1]");
  const g::LoadOptions load = g::loadOptions(cli.units, cli.scale);
  const g::TriangleMesh mesh = g::loadMesh(cli.file, load);
  const std::string size = sizeWarning(mesh, load);
  if (!size.empty()) printWarning(size);
  const g::MassProperties mp = g::computeMassProperties(mesh);
  if (mp.from != "mesh")  // the centre of mass is then approximate
    for (const std::string& w : mp.warnings) printWarning(w + " (" + cli.file + ")");
  g::StablePoseOptions options;
  options.min_probability = cli.min_probability;
  std::vector<g::StablePose> poses;
  try {
    poses = g::stablePoses(mesh, mp.center_of_mass, options);
  } catch (const std::invalid_argument& e) {
    throw InputError("", e.what(), cli.file);
  }

  std::string text;
  if (cli.format == "json") {
    OrderedJson out;
    out["file"] = cli.file;
    out["units"] = g::toString(load.units);
    out["scale"] = cli.scale;
    out["center_of_mass"] = vec(mp.center_of_mass);
    out["mass_properties_from"] = mp.from;
    out["frames"] = "X_table_object: the object on the table, table frame z up, the table is z = 0, "
                    "the centre of mass above the origin; normal_object: outward normal of the resting face";
    OrderedJson list = OrderedJson::array();
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const g::StablePose& p = poses[k];
      OrderedJson j;
      j["index"] = k;
      j["probability"] = p.probability;
      j["normal_object"] = vec(p.normal_object);
      j["up_object"] = vec(-p.normal_object);
      j["com_height"] = p.com_height;
      j["faces"] = p.faces;
      OrderedJson X = OrderedJson::array();
      const auto m = p.X_table_object.matrix();
      for (int row = 0; row < 4; ++row) X.push_back(OrderedJson::array({m(row, 0), m(row, 1), m(row, 2), m(row, 3)}));
      j["X_table_object"] = X;
      j["position"] = vec(p.X_table_object.translation());
      const Eigen::Quaterniond q(p.X_table_object.linear());
      j["quat_xyzw"] = OrderedJson::array({q.x(), q.y(), q.z(), q.w()});
      list.push_back(j);
    }
    out["poses"] = list;
    text = out.dump(2) + "\n";
  } else {
    std::ostringstream t;
    char line[256];
    std::snprintf(line, sizeof line, "%s: %zu stable poses\n%5s  %11s  %-26s %10s  %s\n", cli.file.c_str(),
                  poses.size(), "index", "probability", "up (object frame)", "com_height", "faces");
    t << line;
    for (std::size_t k = 0; k < poses.size(); ++k) {
      const Eigen::Vector3d up = -poses[k].normal_object;
      std::snprintf(line, sizeof line, "%5zu  %11.4f  (%6.3f, %6.3f, %6.3f)     %8.4f m  %d\n", k,
                    poses[k].probability, up.x(), up.y(), up.z(), poses[k].com_height, poses[k].faces);
      t << line;
    }
    text = t.str();
  }
  writeOutput(cli.out, text);
  return 0;
}

}  // namespace

void addStablePosesCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<StablePosesCli>();
  CLI::App* sub = app.add_subcommand(
      "stable-poses",
      "The poses a mesh can rest in on a table (faces of its convex hull that hold its centre of "
      "mass) with their quasi-static probabilities and transforms, most likely first.");
  sub->add_option("MESH", cli->file, "mesh file")->required();
  sub->add_option("--units", cli->units, "length unit of the file: m (default), cm or mm");
  sub->add_option("--scale", cli->scale, "extra uniform scale applied after --units (default 1)");
  sub->add_option("--min-probability", cli->min_probability, "leave out poses less likely than this (default 0)");
  sub->add_option("--format", cli->format, "json (default) or table");
  sub->add_option("--out", cli->out, "output file, written atomically (default stdout)");
  sub->callback([cli, &runner] {
    runner = [cli] {
      return withFlagNames({{"units", "--units"}, {"scale", "--scale"}}, [&] { return runStablePoses(*cli); });
    };
  });
}

}  // namespace graspsynth::apps
