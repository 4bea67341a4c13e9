// graspsynth validate GRASPS.json: every grasp of a grasps file simulated in MuJoCo (sim/):
// held or dropped under gravity from 6 directions and a shake, with the largest shift and turn.
// Built without MuJoCo the command exists and exits 1 with one line saying how to get it: the
// input is fine, this build cannot do the work (2 would tell the user to fix the input).
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/core/json.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/io/grasps_inputs.hpp"
#include "graspsynth/planner/hand.hpp"

#ifdef GRASPSYNTH_HAVE_MUJOCO
#include "graspsynth/sim/validate.hpp"
#endif

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

namespace graspsynth::apps {
namespace {

struct ValidateCli {
  std::string grasps;
  std::string hand, mesh, units;
  double scale = 0.0;
  std::string out, format = "json";
  int max_grasps = 0;
  bool no_shake = false;
};

#ifdef GRASPSYNTH_HAVE_MUJOCO
std::string tableOf(const io::GraspsFile& f, const sim::ValidationResult& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%4s  %-6s %8s %8s %9s  %s\n", "rank", "held", "shift_mm", "turn_deg", "gravity", "failed");
  out += line;
  for (const sim::GraspValidation& g : r.grasps) {
    std::snprintf(line, sizeof line, "%4d  %-6s %8.2f %8.2f %7d/6  %s\n", g.rank, g.held ? "yes" : "no",
                  g.max_shift * 1000, g.max_turn * 180 / M_PI, g.gravity_directions_held, g.failed.c_str());
    out += line;
  }
  (void)f;
  return out;
}

int runValidate(const ValidateCli& cli) {
  if (cli.format != "json" && cli.format != "table")
    throw InputError("--format", "expected json or table, got '" + cli.format + "'");
  if (cli.max_grasps < 0) throw InputError("--max-grasps", std::to_string(cli.max_grasps) + " is invalid, expected >= 0 (0: all)");
  io::GraspsFile file = io::loadGraspsFile(cli.grasps);
  if (!file.object.mass)
    throw InputError("object.mass", "missing: the grasps file predates grasp strength; re-run plan", cli.grasps);
  if (!file.hand.grip_force)
    throw InputError("hand.grip_force", "missing: the grasps file predates grasp strength; re-run plan", cli.grasps);
  for (std::size_t i = 0; i < file.grasps.size(); ++i)
    if (file.grasps[i].contacts.empty())
      throw InputError("grasps[" + std::to_string(i) + "].contacts", "empty, expected the grasp's contacts", cli.grasps);
  if (cli.max_grasps > 0 && static_cast<int>(file.grasps.size()) > cli.max_grasps) file.grasps.resize(static_cast<std::size_t>(cli.max_grasps));
  // The file's hand and mesh (or the flags'), found and checked as view and export do.
  const io::ResolvedInputs inputs = io::resolveInputs(file, io::GraspsInputs{cli.grasps, cli.hand, cli.mesh});
  const planner::Hand hand = planner::loadHand(inputs.hand);
  io::checkHandMatches(file, hand);
  const std::string& mesh_file = inputs.mesh;
  const geometry::LoadOptions load =
      geometry::loadOptions(cli.units.empty() ? file.object.units : cli.units, cli.scale > 0 ? cli.scale : file.object.scale);
  const geometry::TriangleMesh mesh = geometry::loadMesh(mesh_file, load);
  sim::ValidateOptions options;
  options.shake = !cli.no_shake;
  const sim::ValidationResult r = sim::validateGrasps(hand, mesh, file, options);

  int held = 0, gravity = 0;
  for (const sim::GraspValidation& g : r.grasps) held += g.held, gravity += g.held_gravity;
  json::OrderedJson doc;
  doc["schema"] = "graspsynth.validation/1";
  doc["units"] = {{"length", "m"}, {"angle", "rad"}, {"time", "s"}};
  doc["grasps_file"] = cli.grasps;
  doc["engine"] = sim::engineVersion();
  doc["object"] = {{"file", mesh_file}, {"mass", *file.object.mass}, {"collision", r.object_collision},
                   {"geoms", r.object_geoms}};
  doc["hand"] = {{"name", hand.name()}, {"grip_force", *file.hand.grip_force}};
  doc["test"] = {{"timestep", options.timestep},       {"settle_time", options.settle_time},
                 {"gravity", options.gravity},         {"gravity_time", options.gravity_time},
                 {"shake", options.shake},             {"shake_time", options.shake_time},
                 {"shake_frequency", options.shake_frequency}, {"shake_amplitude", options.shake_amplitude},
                 {"held_shift", options.held_shift},   {"held_turn", options.held_turn},
                 {"closing_speed", options.closing_speed}, {"pad_cell", options.pad_cell}};
  json::OrderedJson grasps = json::OrderedJson::array();
  for (const sim::GraspValidation& g : r.grasps) {
    json::OrderedJson j;
    j["rank"] = g.rank;
    j["held"] = g.held;
    j["held_gravity"] = g.held_gravity;
    j["gravity_directions_held"] = g.gravity_directions_held;
    j["max_shift_mm"] = g.max_shift * 1000;
    j["max_turn_deg"] = g.max_turn * 180 / M_PI;
    j["settle_shift_mm"] = g.settle_shift * 1000;
    j["failed"] = g.failed.empty() ? json::OrderedJson(nullptr) : json::OrderedJson(g.failed);
    json::OrderedJson phases = json::OrderedJson::array();
    for (const sim::PhaseResult& p : g.phases)
      phases.push_back({{"name", p.name}, {"held", p.held}, {"max_shift_mm", p.max_shift * 1000},
                        {"max_turn_deg", p.max_turn * 180 / M_PI}});
    j["phases"] = phases;
    grasps.push_back(j);
  }
  doc["grasps"] = grasps;
  doc["summary"] = {{"grasps", r.grasps.size()}, {"held", held}, {"held_gravity", gravity},
                    {"sim_time_s", r.sim_time_s}, {"wall_time_s", r.wall_time_s}};
  if (!r.warnings.empty()) doc["warnings"] = r.warnings;
  writeOutput(cli.out, cli.format == "json" ? doc.dump(2) + "\n" : tableOf(file, r));
  std::fprintf(stderr, "graspsynth: validate: %d of %zu grasps held (gravity from 6 directions%s), %d held gravity alone; %.1f s simulated in %.1f s\n",
               held, r.grasps.size(), options.shake ? " and a shake" : "", gravity, r.sim_time_s, r.wall_time_s);
  return 0;
}
#endif

}  // namespace

void addValidateCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<ValidateCli>();
  CLI::App* sub = app.add_subcommand("validate", "simulate each grasp of a grasps file in MuJoCo: does it hold?");
  sub->add_option("GRASPS", cli->grasps, "grasps file written by graspsynth plan")->required();
  sub->add_option("--hand", cli->hand, "hand (default: the file's hand.source)");
  sub->add_option("--mesh", cli->mesh, "object mesh (default: the file's object.file)");
  sub->add_option("--units", cli->units, "mesh units (default: the file's object.units)");
  sub->add_option("--scale", cli->scale, "mesh scale (default: the file's object.scale)");
  sub->add_option("--max-grasps", cli->max_grasps, "validate only the first N grasps (default 0: all)");
  sub->add_flag("--no-shake", cli->no_shake, "gravity from 6 directions only, no shake");
  sub->add_option("--format", cli->format, "json (default) or table");
  sub->add_option("--out", cli->out, "output file, written atomically (default stdout)");
  sub->callback([cli, &runner] {
    runner = [cli]() -> int {
#ifdef GRASPSYNTH_HAVE_MUJOCO
      return withFlagNames({{"units", "--units"}, {"scale", "--scale"}, {"hand", "--hand"}, {"mesh", "--mesh"}}, [&] { return runValidate(*cli); });
#else
      std::cerr << "graspsynth: error: validate needs MuJoCo, and this graspsynth was built without it: "
                   "apt-get install libmujoco-dev, then rebuild (bash scripts/setup.sh)\n";
      return 1;
#endif
    };
  });
}

}  // namespace graspsynth::apps
