// graspsynth export GRASPS.json --format moveit|isaac|graspgen|acronym --out FILE: the grasps of a
// grasps file in another tool's format (exporters/export.hpp); graspsynth hand urdf NAME: a
// built-in hand's URDF. Exit 0, or 2 on bad input (one line naming the file, field or value;
// nothing written).
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/exporters/export.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/io/grasps_inputs.hpp"

#include <memory>
#include <string>

namespace graspsynth::apps {
namespace {

struct ExportCli {
  std::string input;
  std::string format;
  std::string out;
  std::string hand;
  exporters::ExportOptions options;
};

const FlagNames kExportFlags = {{"format", "--format"}, {"hand", "--hand"}, {"object_frame", "--object-frame"}};

int runExport(const ExportCli& cli) {
  const exporters::Format format = exporters::formatFromString(cli.format);
  const io::GraspsFile file = io::loadGraspsFile(cli.input);
  io::GraspsInputs inputs;
  inputs.grasps_path = cli.input;
  inputs.hand = cli.hand;
  const planner::Hand hand = io::loadHandOf(file, inputs);
  writeOutput(cli.out, exporters::exportGrasps(file, hand, format, cli.options));
  return 0;
}

struct HandUrdfCli {
  std::string name;
  std::string out = "-";
};

}  // namespace

void addExportCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<ExportCli>();
  CLI::App* sub = app.add_subcommand(
      "export", "write the grasps of a grasps file for MoveIt (moveit_msgs/Grasp YAML), Isaac "
                "(isaac_grasp YAML 1.0), GraspGen (dataset JSON) or ACRONYM (HDF5)");
  sub->add_option("GRASPS", cli->input, "grasps file written by graspsynth plan")->required();
  sub->add_option("--format", cli->format, "moveit, isaac, graspgen or acronym (HDF5: a build with GRASPSYNTH_HDF5)")->required();
  sub->add_option("--out", cli->out, "the file to write (atomically; '-' for stdout)")->required();
  sub->add_option("--hand", cli->hand,
                  "built-in hand or hand config JSON, when the file's hand.source is not found "
                  "(as given, or beside the grasps file)");
  sub->add_option("--object-frame", cli->options.object_frame,
                  "name of the object frame (MoveIt header.frame_id, Isaac object_frame)")
      ->capture_default_str();
  sub->callback([cli, &runner] {
    runner = [cli] { return withFlagNames(kExportFlags, [&] { return runExport(*cli); }); };
  });

  // graspsynth hand urdf NAME: the URDF a built-in hand is made of (for other tools: a GraspGen
  // gripper asset, MoveIt, a simulator).
  auto hand_cli = std::make_shared<HandUrdfCli>();
  CLI::App* hand = app.add_subcommand("hand", "the built-in hands' files");
  hand->require_subcommand(1);
  CLI::App* urdf = hand->add_subcommand("urdf", "write the URDF of a built-in hand (parallel-jaw, three-finger)");
  urdf->add_option("NAME", hand_cli->name, "built-in hand")->required();
  urdf->add_option("--out", hand_cli->out, "the file to write (atomically; '-' for stdout)")->capture_default_str();
  urdf->callback([hand_cli, &runner] {
    runner = [hand_cli] {
      return withFlagNames({{"hand", "NAME"}}, [&] {
        writeOutput(hand_cli->out, planner::builtinHandUrdf(hand_cli->name));
        return 0;
      });
    };
  });
}

}  // namespace graspsynth::apps
