// Grasp datasets at scale: a manifest of objects x a list of hands, planned object by object into
// one result file per (object, hand), sharded across processes, resumable, merged at the end.
//
// Layout of a dataset folder (README "Datasets"):
//   dataset.json                  what the dataset is: hands, seed, plan options, objects
//   results/ID/HAND.json          one result per object and hand ("graspsynth.dataset_result/1"),
//                                 written atomically; byte-identical whichever shard, machine or
//                                 thread count computed it (timings are not in it)
//   timings.jsonl                 one record per computed result: time, peak memory, host, shard
//   shards/I-of-N/                the lock of a running shard
// Seeds: object (id, hand) is planned with deriveSeed(deriveSeed(seed, hash(id)), hash(hand)).
#pragma once

#include "graspsynth/planner/planner.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace graspsynth::dataset {

inline constexpr const char* kDatasetSchema = "graspsynth.dataset/1";
inline constexpr const char* kResultSchema = "graspsynth.dataset_result/1";
inline constexpr const char* kMergedSchema = "graspsynth.dataset_merged/1";

/// One object of a manifest.
struct ManifestEntry {
  std::string id;          ///< unique; names its result files (letters, digits, . _ + - and /)
  std::string path;        ///< the mesh file as the process opens it
  std::string file;        ///< as the manifest gives it (relative to the manifest)
  std::string units = "m";
  double scale = 1.0;
  std::optional<double> mass;     ///< kg, recorded with the results
  std::optional<double> density;  ///< kg/m^3, recorded with the results
};

struct Manifest {
  std::string source;
  std::vector<ManifestEntry> entries;  ///< in manifest order (a folder: sorted by path)
};

/// Reads a manifest: a folder of meshes (bench's folder rules: every mesh file, or one mesh per
/// URDF object folder; id = the relative name, units m) or a JSON Lines file, one object a line
/// with keys path (relative to the manifest), optional units (m, cm, mm), scale (> 0), mass or
/// density (> 0, not both), id (default: the file's stem). Blank lines and lines starting with
/// # are skipped. Throws InputError naming the row ("FILE:LINE") and the field: a missing mesh
/// file, bad units, a duplicate id, an unknown key, malformed JSON.
Manifest readManifest(const std::string& path);

/// Shard I of N: the objects whose manifest index i has i % N == I.
struct Shard {
  long index = 0;
  long count = 1;
};
/// "I/N" with 0 <= I < N. Throws InputError (field `shard`) otherwise ("5/4", "0/0", "-1/3").
Shard parseShard(const std::string& text);
/// The shard of a Slurm job array task from SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_MIN,
/// SLURM_ARRAY_TASK_COUNT (and SLURM_ARRAY_TASK_STEP) as `env` returns them; nullopt when they
/// are not set. Throws InputError naming the variable when they are set but inconsistent.
std::optional<Shard> shardFromSlurm(const std::function<std::optional<std::string>(const std::string&)>& env);

/// What a dataset is made of. Two runs into one folder must agree on all of it (threads aside).
struct DatasetOptions {
  std::vector<std::string> hands;      ///< built-in names or hand config files
  std::uint64_t seed = 1;
  planner::PlanOptions plan;           ///< seed and negative_samples are set per result
  std::optional<std::string> support_plane;  ///< as given (also in plan.evaluator)
  int negative_samples = 50;           ///< labelled negatives kept per result
};

/// Seed of the result for (object id, hand name), independent of shards and order.
std::uint64_t objectSeed(std::uint64_t seed, const std::string& id, const std::string& hand);

/// Called after each result of the shard: results handled so far, results in the shard, the
/// object id and hand, and whether it was computed (false: already finished and skipped).
using Progress = std::function<void(long done, long total, const std::string& id, const std::string& hand, bool computed)>;

struct RunReport {
  long results = 0;   ///< (object, hand) pairs in the shard
  long computed = 0;  ///< planned in this run
  long skipped = 0;   ///< finished before (same dataset), left as they were
  long failed = 0;    ///< of the computed, recorded as failed
};

/// Plans shard `shard` of the dataset into `out` (created when absent). Refuses (InputError,
/// context: the folder or file) a folder holding another dataset (other hands, seed, options or
/// objects), a folder holding other files, a result file of another dataset, or a shard that
/// another process is running; nothing existing is modified then. A failing object (unreadable
/// mesh, planner error, no grasp) is recorded as a failed result with its reason.
RunReport runDataset(const Manifest& manifest, const DatasetOptions& options, const std::string& out,
                     Shard shard, const Progress& progress = {});

/// One (object, hand) of a dataset folder as summarised.
struct ResultInfo {
  std::string id, hand;
  std::string status;        ///< "done", "failed" or "pending" (no result file yet)
  std::string failure_kind;  ///< failed: "mesh", "no_grasp" or "planner"
  std::string reason;        ///< failed: the message
  long grasps = 0, negatives = 0;
  std::optional<double> time_s;  ///< from timings.jsonl (the last record of this result)
};

struct HandTotals {
  long done = 0, failed = 0, pending = 0, grasps = 0, negatives = 0;
  double time_s = 0.0;  ///< summed over the timed results
  long timed = 0;
};

struct Summary {
  std::string folder;
  long objects = 0, results = 0;  ///< manifest objects, objects x hands
  HandTotals total;
  std::map<std::string, HandTotals> per_hand;
  std::map<std::string, long> failures;  ///< failure kind -> count
  std::vector<ResultInfo> items;         ///< manifest order, then hand order
  double peak_rss_mb = 0.0;              ///< largest over the timing records
};

/// Reads a dataset folder (dataset.json, the result files, timings.jsonl). Throws InputError
/// (context: the file) when it is not a dataset folder or a result file is not one of its own.
Summary summarize(const std::string& folder);
/// The summary as JSON (one object, pretty-printed).
std::string summaryJson(const Summary& summary);
/// Progress as text: results done/failed/pending, per hand, failures by kind, time per object.
std::string statusText(const Summary& summary);

/// The merged dataset as JSON Lines: a header line (schema, the dataset's hands, seed, options,
/// objects, counts) then one line per finished result in manifest order, each the result file's
/// document. Deterministic: equal datasets give equal text whatever their sharding.
std::string mergeJsonLines(const std::string& folder);

/// The merged dataset as an HDF5 file image in ACRONYM's layout, one group per finished result
/// results/ID/HAND: object/file, object/units, object/scale (object/mass, object/density when
/// given), grasps/transforms (N x 4 x 4, X_object_tcp, positives in rank order then negatives),
/// grasps/status (N, CandidateStatus codes, names in its attribute), grasps/qualities/graspsynth/
/// force_closure (N, 1 or 0: ACRONYM's flex/object_in_gripper), score and each metric (N, NaN where
/// not computed); the dataset.json text in /dataset_json. Throws InputError without HDF5
/// (io::hdf5Supported()).
std::string mergeHdf5(const std::string& folder);

}  // namespace graspsynth::dataset
