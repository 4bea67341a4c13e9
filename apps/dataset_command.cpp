// graspsynth dataset MANIFEST --hand H [--hand H2 ...] --out DIR [--shard I/N]: one shard of a
// grasp dataset (README "Datasets"); with no --shard, a Slurm job array task shards itself.
// graspsynth dataset merge DIR --out FILE: the merged JSON Lines (HDF5 for FILE.h5), the
// summary on stdout.
// graspsynth dataset status DIR: progress of a running or finished dataset.
// Exit 0 when the shard is done (failed objects are recorded, not fatal), 2 on bad input.
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/dataset/dataset.hpp"
#include "graspsynth/planner/plan_settings.hpp"
#include "graspsynth/planner/grasp.hpp"

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

namespace graspsynth::apps {
namespace {

struct DatasetCli {
  std::string manifest;
  std::vector<std::string> hands;
  std::string out;
  std::string shard;
  unsigned long long seed = 1;
  int negatives = 50;
  // The plan's settings as plan takes them (seed and negatives are per result), with the
  // dataset's defaults.
  planner::PlanSettings plan = [] {
    planner::PlanSettings s;
    s.max_candidates = 2000;
    s.time_limit = 0.0;  // none: a result must not depend on the machine's speed
    s.metric = "epsilon_l1";
    s.min_distance = 0.01;
    return s;
  }();
  bool no_progress = false;
  // merge / status
  std::string folder;
  std::string merged;
};

const FlagNames kDatasetFlags = {
    {"num_grasps", "--num-grasps"},          {"time_limit", "--time-limit"},
    {"max_candidates", "--max-candidates"},  {"threads", "--threads"},
    {"min_pose_distance", "--min-distance"}, {"cone_edges", "--cone-edges"},
    {"support_plane", "--support-plane"},    {"hand", "--hand"},
    {"shard", "--shard"},                    {"negative_samples", "--negatives"},
    {"metric", "--metric"},                  {"score_metric", "--metric"}};

int runDataset(const DatasetCli& cli) {
  dataset::DatasetOptions options;
  options.hands = cli.hands;
  options.seed = cli.seed;
  options.negative_samples = cli.negatives;
  options.plan = planner::planOptions(cli.plan);
  if (!cli.plan.support_plane.empty()) options.support_plane = cli.plan.support_plane;
  dataset::Shard shard;
  if (!cli.shard.empty()) {
    shard = dataset::parseShard(cli.shard);
  } else if (auto slurm = dataset::shardFromSlurm([](const std::string& name) -> std::optional<std::string> {
               const char* v = std::getenv(name.c_str());
               return v ? std::optional<std::string>(v) : std::nullopt;
             })) {
    shard = *slurm;
  }
  const dataset::Manifest manifest = dataset::readManifest(cli.manifest);

  const bool tty = !cli.no_progress && ::isatty(STDERR_FILENO);
  dataset::Progress progress;
  if (tty)
    progress = [](long done, long total, const std::string& id, const std::string& hand, bool) {
      const double f = total > 0 ? static_cast<double>(done) / static_cast<double>(total) : 1.0;
      const int width = 30, filled = static_cast<int>(f * width + 0.5);
      std::fprintf(stderr, "\rdataset [%.*s%*s] %ld/%ld %-30.30s", filled, "##############################",
                   width - filled, "", done, total, (id + " " + hand).c_str());
      std::fflush(stderr);
    };
  const dataset::RunReport r = dataset::runDataset(manifest, options, cli.out, shard, progress);
  if (tty) std::fprintf(stderr, "\r%80s\r", "");
  std::cerr << "graspsynth: dataset shard " << shard.index << "/" << shard.count << ": " << r.results
            << " results, " << r.computed << " computed (" << r.failed << " failed), " << r.skipped
            << " already finished\n";
  return 0;
}

}  // namespace

void addDatasetCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<DatasetCli>();
  CLI::App* sub = app.add_subcommand("dataset", "grasp datasets: plan a manifest of objects x hands, sharded and resumable");
  sub->add_option("MANIFEST", cli->manifest, "a folder of meshes or a JSON Lines manifest (path, units, scale, mass, density, id)");
  sub->add_option("--hand", cli->hands, "built-in hand or hand config JSON; repeat for several hands");
  sub->add_option("--out", cli->out, "dataset folder (created; rerunning the same command resumes it)");
  sub->add_option("--shard", cli->shard, "I/N: every N-th object from the I-th (default: from SLURM_ARRAY_TASK_*, else 0/1)");
  sub->add_option("--seed", cli->seed, "dataset seed; each result's seed derives from it, the object id and the hand (default 1)");
  sub->add_option("--num-grasps", cli->plan.num_grasps, "grasps per object and hand (default 10)");
  sub->add_option("--max-candidates", cli->plan.max_candidates, "candidate budget per object and hand (default 2000)");
  sub->add_option("--time-limit", cli->plan.time_limit, "time cap per object in seconds, <= 0: none (default none; a cap makes results machine-dependent)");
  sub->add_option("--threads", cli->plan.threads, "worker threads per object (default 1; results do not depend on it)");
  sub->add_option("--negatives", cli->negatives, "labelled rejected candidates kept per object and hand (default 50)");
  sub->add_option("--metric", cli->plan.metric, "ranking metric (default epsilon_l1)");
  sub->add_option("--cone-edges", cli->plan.cone_edges, "friction cone edges (default 8)");
  sub->add_option("--min-distance", cli->plan.min_distance, "minimum pose distance between output grasps (default 0.01)");
  sub->add_option("--support-plane", cli->plan.support_plane, "the plane the hand stays above: z=0, -z=0.2 or nx,ny,nz,d; none: no table (default: the table below each object, up z)");
  sub->add_flag("--no-progress", cli->no_progress, "no progress bar even on a terminal");

  CLI::App* merge = sub->add_subcommand("merge", "merge a dataset folder into one JSON Lines file; summary JSON on stdout");
  merge->add_option("DIR", cli->folder, "dataset folder")->required();
  merge->add_option("--out", cli->merged, "merged file, written atomically: JSON Lines, or HDF5 in ACRONYM's layout when it ends in .h5 or .hdf5")->required();
  CLI::App* status = sub->add_subcommand("status", "progress of a running or finished dataset");
  status->add_option("DIR", cli->folder, "dataset folder")->required();

  merge->callback([cli, &runner] {
    runner = [cli] {
      const dataset::Summary s = dataset::summarize(cli->folder);
      const std::string& out = cli->merged;
      const auto ends = [&](const std::string& tail) {
        return out.size() >= tail.size() && out.compare(out.size() - tail.size(), tail.size(), tail) == 0;
      };
      writeFileAtomic(out, ends(".h5") || ends(".hdf5") ? dataset::mergeHdf5(cli->folder) : dataset::mergeJsonLines(cli->folder));
      if (s.total.pending > 0)
        std::cerr << "graspsynth: note: " << s.total.pending << " of " << s.results
                  << " results are pending; the merged file holds the finished ones\n";
      writeStdout(dataset::summaryJson(s));
      return 0;
    };
  });
  status->callback([cli, &runner] {
    runner = [cli] {
      writeStdout(dataset::statusText(dataset::summarize(cli->folder)));
      return 0;
    };
  });
  sub->callback([cli, merge, status, &runner] {
    if (merge->parsed() || status->parsed()) return;
    if (cli->manifest.empty()) throw CLI::RequiredError("MANIFEST");
    if (cli->hands.empty()) throw CLI::RequiredError("--hand");
    if (cli->out.empty()) throw CLI::RequiredError("--out");
    runner = [cli] { return withFlagNames(kDatasetFlags, [&] { return runDataset(*cli); }); };
  });
}

}  // namespace graspsynth::apps
