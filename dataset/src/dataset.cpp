// Planning a dataset shard into result files, resume, summaries and the merged JSON Lines.
#include "graspsynth/dataset/dataset.hpp"

#include "graspsynth/bench/peak_rss.hpp"
#include "graspsynth/core/error.hpp"
#include "graspsynth/core/json.hpp"
#include "graspsynth/core/output_file.hpp"
#include "graspsynth/core/random.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/quality/quality.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <unistd.h>

namespace graspsynth::dataset {
namespace fs = std::filesystem;
using json::Json;
using json::OrderedJson;

namespace {

// FNV-1a, 64 bits: a stable hash of ids and hand names (seeds) and of the dataset's identity.
std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

std::string hex(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("", "cannot read the file", path.string());
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path resultPath(const fs::path& dir, const std::string& id, const std::string& hand) {
  return dir / "results" / id / (hand + ".json");
}

std::string shardName(Shard s) { return std::to_string(s.index) + "-of-" + std::to_string(s.count); }

// The dataset's identity: everything a result depends on. `fingerprint` hashes all of it but the
// object list, so that a result file names the parameters it was computed with.
OrderedJson identity(const Manifest& manifest, const DatasetOptions& o, const std::vector<planner::Hand>& hands) {
  OrderedJson id;
  id["schema"] = kDatasetSchema;
  OrderedJson hs = OrderedJson::array();
  for (const planner::Hand& h : hands) hs.push_back(h.name());
  id["hands"] = hs;
  id["seed"] = o.seed;
  id["negative_samples"] = o.negative_samples;
  const planner::PlanOptions& p = o.plan;
  id["plan"] = {{"num_grasps", p.num_grasps},
                {"max_candidates", p.max_candidates},
                {"time_limit", p.time_limit},
                {"metric", quality::metricName(p.evaluator.score_metric)},
                {"output_metrics", p.output_metrics},
                {"cone_edges", p.evaluator.cone_edges},
                {"min_pose_distance", p.min_pose_distance},
                {"support_plane", o.support_plane ? OrderedJson(*o.support_plane) : OrderedJson(nullptr)}};
  id["fingerprint"] = hex(fnv1a(id.dump()));
  OrderedJson objects = OrderedJson::array();
  for (const ManifestEntry& e : manifest.entries) {
    OrderedJson j = {{"id", e.id}, {"file", e.file}, {"units", e.units}, {"scale", e.scale}};
    if (e.mass) j["mass"] = *e.mass;
    if (e.density) j["density"] = *e.density;
    objects.push_back(j);
  }
  id["objects"] = objects;
  return id;
}

// What differs between a folder's dataset.json and this run's, for the refusal.
std::string difference(const Json& theirs, const Json& ours) {
  for (const char* key : {"schema", "hands", "seed", "negative_samples", "plan", "objects"}) {
    const Json a = theirs.contains(key) ? theirs[key] : Json(nullptr);
    const Json& b = ours[key];
    if (a == b) continue;
    std::string what = std::string(key) + " ";
    if (std::string(key) == "objects")
      what += "(" + std::to_string(a.is_array() ? a.size() : 0) + " objects there, " + std::to_string(b.size()) +
              " in this manifest, or other files, units or scales)";
    else
      what += a.dump() + ", this run's " + b.dump();
    return what;
  }
  return "fingerprint";
}

// The folder's dataset.json is this run's (else InputError); written when the folder is new.
void claimFolder(const fs::path& dir, const OrderedJson& ident) {
  const fs::path file = dir / "dataset.json";
  const std::string ours = ident.dump(2) + "\n";
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError("", "exists and is not a folder", dir.string());
  if (fs::exists(file)) {
    const Json theirs = json::parse(readText(file), file.string());
    const Json mine = Json::parse(ours);
    if (theirs != mine)
      throw InputError("", "holds another dataset (" + difference(theirs, mine) +
                               "): use another output folder, or the same hands, seed, options and manifest",
                       file.string());
    return;
  }
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) {
      const std::string name = e.path().filename().string();
      if (name[0] == '.' || name == "results" || name == "shards" || name == "timings.jsonl") continue;
      throw InputError("", "holds '" + name + "', which is not part of a graspsynth dataset: use an empty or new folder",
                       dir.string());
    }
  fs::create_directories(dir);
  writeFileAtomic(file.string(), ours);
}

struct Failure {
  std::string kind, message;
};

// The result document of one (object, hand): the plan's grasps file with its timings left out
// (they go to timings.jsonl, so that the document is the same wherever it was computed) and the
// labelled negatives, written by the same writer as the positives.
std::string resultDocument(const std::string& fingerprint, const ManifestEntry& e, const planner::Hand& hand,
                           std::uint64_t seed, const planner::PlanOptions* options, const planner::PlanResult* result,
                           const std::optional<std::string>& support_plane, const std::optional<Failure>& failure) {
  OrderedJson doc;
  doc["schema"] = kResultSchema;
  doc["dataset"] = fingerprint;
  doc["id"] = e.id;
  doc["hand"] = hand.name();
  OrderedJson object = {{"file", e.file}, {"units", e.units}, {"scale", e.scale}};
  if (e.mass) object["mass"] = *e.mass;
  if (e.density) object["density"] = *e.density;
  doc["object"] = object;
  doc["seed"] = seed;
  doc["status"] = failure ? "failed" : "done";
  if (failure) doc["failure"] = {{"kind", failure->kind}, {"message", failure->message}};
  if (result) {
    io::PlanInputs inputs;
    inputs.object_file = e.file;
    inputs.units = e.units;
    inputs.scale = e.scale;
    if (support_plane)
      inputs.support_plane_from = "given: " + *support_plane;
    else if (options->table_up)
      inputs.support_plane_from = "table below the object (up " + roundTrip(options->table_up->x()) + "," +
                                  roundTrip(options->table_up->y()) + "," + roundTrip(options->table_up->z()) + ")";
    io::GraspsFile file = io::fromPlan(hand, *options, *result, inputs);
    file.run.time_s = file.run.setup_time_s = file.run.search_time_s = file.run.robust_time_s = file.run.candidates_per_second = 0.0;
    file.run.first_force_closure_s.reset();
    file.run.threads = 1;  // the search does not depend on it (planner.hpp); a dataset's runs may differ
    doc["grasps_file"] = OrderedJson::parse(io::toJson(file));
    // The negatives as grasp records (pose, joints, contacts, metrics), labelled with their status.
    planner::PlanResult rejected;
    rejected.wrench_options = result->wrench_options;
    rejected.grasps = result->negatives;
    io::GraspsFile negatives = io::fromPlan(hand, *options, rejected, inputs);
    OrderedJson list = OrderedJson::array();
    const OrderedJson records = OrderedJson::parse(io::toJson(negatives))["grasps"];
    for (size_t i = 0; i < records.size(); ++i) {
      OrderedJson n;
      n["status"] = planner::toString(result->negatives[i].status);
      for (const auto& [key, value] : records[i].items())
        if (key != "rank") n[key] = value;
      list.push_back(n);
    }
    doc["negatives"] = list;
  }
  return doc.dump() + "\n";
}

// A result file of this dataset that is finished: true; absent: false; of another dataset:
// InputError (it is left as it is).
bool finished(const fs::path& path, const std::string& fingerprint) {
  if (!fs::exists(path)) return false;
  const auto doc = json::tryParse(readText(path));
  if (!doc || !doc->is_object()) return false;  // unreadable: computed again
  const Json& d = *doc;
  if (d.value("schema", "") != kResultSchema || d.value("dataset", "") != fingerprint)
    throw InputError("", "is a result of another dataset (dataset " + d.value("dataset", std::string("?")) +
                             ", this one " + fingerprint + "): use another output folder",
                     path.string());
  return true;
}

std::string hostName() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  return host;
}

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Replaces every occurrence of `from` in `text` (the mesh path as opened) by `to` (as listed).
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  if (from.empty()) return text;
  for (size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}

std::string noGraspReason(const planner::PlanResult& r) {
  if (r.force_closure_count == 0)
    return "no force-closure grasp among " + std::to_string(r.candidates_evaluated) + " candidates (" +
           std::to_string(r.status_counts[planner::CandidateStatus::OpenHandCollides]) + " with the open hand colliding)";
  return std::to_string(r.force_closure_count) + " force-closure candidates, but every approach from the pre-grasp collides";
}

}  // namespace

std::uint64_t objectSeed(std::uint64_t seed, const std::string& id, const std::string& hand) {
  return deriveSeed(deriveSeed(seed, fnv1a(id)), fnv1a(hand));
}

RunReport runDataset(const Manifest& manifest, const DatasetOptions& options, const std::string& out, Shard shard,
                     const Progress& progress) {
  if (options.hands.empty()) throw InputError("hand", "at least one hand is needed");
  if (shard.count < 1 || shard.index < 0 || shard.index >= shard.count)
    throw InputError("shard", std::to_string(shard.index) + "/" + std::to_string(shard.count) + " is not a shard");
  if (options.negative_samples < 0 || options.negative_samples > 100000)
    throw InputError("negative_samples", std::to_string(options.negative_samples) + " is out of range, expected 0..100000");
  planner::validate(options.plan);
  std::vector<planner::Hand> hands;
  std::set<std::string> names;
  for (const std::string& h : options.hands) {
    hands.push_back(planner::loadHand(h));
    const std::string& name = hands.back().name();
    if (!names.insert(name).second) throw InputError("hand", "hand '" + name + "' is given twice");
    if (name.empty() || name.find_first_of("/\\") != std::string::npos || name[0] == '.')
      throw InputError("hand", "hand name '" + name + "' is not usable as a file name");
  }
  const OrderedJson ident = identity(manifest, options, hands);
  const std::string fingerprint = ident["fingerprint"];
  const fs::path dir(out);
  claimFolder(dir, ident);
  const fs::path lock_dir = dir / "shards" / shardName(shard);
  fs::create_directories(lock_dir);
  const std::string shard_text = std::to_string(shard.index) + "/" + std::to_string(shard.count);
  const FolderLock lock(lock_dir.string(), "graspsynth dataset shard " + shard_text + " of " + out);
  const std::string host = hostName();

  RunReport report;
  for (size_t i = 0; i < manifest.entries.size(); ++i)
    if (static_cast<long>(i % static_cast<size_t>(shard.count)) == shard.index)
      report.results += static_cast<long>(hands.size());
  long handled = 0;
  for (size_t i = 0; i < manifest.entries.size(); ++i) {
    if (static_cast<long>(i % static_cast<size_t>(shard.count)) != shard.index) continue;
    const ManifestEntry& e = manifest.entries[i];
    std::optional<geometry::TriangleMesh> mesh;
    std::optional<Failure> mesh_failure;
    double load_s = 0.0;
    for (const planner::Hand& hand : hands) {
      const fs::path path = resultPath(dir, e.id, hand.name());
      if (finished(path, fingerprint)) {
        ++report.skipped;
        if (progress) progress(++handled, report.results, e.id, hand.name(), false);
        continue;
      }
      const auto t0 = std::chrono::steady_clock::now();
      if (!mesh && !mesh_failure) {
        try {
          geometry::LoadOptions load;
          load.units = geometry::unitsFromString(e.units);
          load.scale = e.scale;
          mesh = geometry::loadMesh(e.path, load);
        } catch (const std::invalid_argument& err) {
          mesh_failure = Failure{"mesh", replaced(err.what(), e.path, e.file)};
        }
        load_s = secondsSince(t0);
      }
      const auto t1 = std::chrono::steady_clock::now();
      const std::uint64_t seed = objectSeed(options.seed, e.id, hand.name());
      planner::PlanOptions plan = options.plan;
      plan.seed = seed;
      plan.negative_samples = options.negative_samples;
      plan.progress = nullptr;
      std::optional<planner::PlanResult> result;
      std::optional<Failure> failure = mesh_failure;
      if (!failure) {
        try {
          result = planner::planGrasps(hand, *mesh, plan);
          if (result->grasps.empty()) failure = Failure{"no_grasp", noGraspReason(*result)};
        } catch (const std::exception& err) {
          failure = Failure{"planner", err.what()};
          result.reset();
        }
      }
      const std::string text = resultDocument(fingerprint, e, hand, seed, &plan, result ? &*result : nullptr,
                                              options.support_plane, failure);
      fs::create_directories(path.parent_path());
      writeFileAtomic(path.string(), text);
      ++report.computed;
      if (failure) ++report.failed;
      OrderedJson record = {{"id", e.id},
                            {"hand", hand.name()},
                            {"status", failure ? "failed" : "done"},
                            {"time_s", secondsSince(t1) + load_s},
                            {"peak_rss_mb", bench::peakRssMb()},
                            {"host", host},
                            {"pid", static_cast<long>(::getpid())},
                            {"shard", shard_text}};
      load_s = 0.0;  // the mesh is loaded once, its time counted with the first hand
      appendRecord((dir / "timings.jsonl").string(), record.dump() + "\n");
      if (progress) progress(++handled, report.results, e.id, hand.name(), true);
    }
  }
  return report;
}

Summary summarize(const std::string& folder) {
  const fs::path dir(folder);
  const fs::path file = dir / "dataset.json";
  if (!fs::is_regular_file(file)) throw InputError("", "not a dataset folder (no dataset.json)", folder);
  const Json ident = json::parse(readText(file), file.string());
  std::vector<std::string> hands;
  std::string fingerprint;
  try {
    const json::Field root(ident, "");
    if (root.at("schema").string() != kDatasetSchema) root.at("schema").fail(std::string("expected ") + kDatasetSchema);
    fingerprint = root.at("fingerprint").string();
    const json::Field hs = root.at("hands");
    hs.requireArray();
    for (size_t i = 0; i < hs.size(); ++i) hands.push_back(hs[i].string());
    root.at("objects").requireArray();
  } catch (const InputError& err) {
    throw err.within(file.string());
  }
  // Timings: the last record of each result (a rerun after a kill may have added a second).
  Summary s;
  s.folder = folder;
  std::map<std::pair<std::string, std::string>, double> times;
  if (std::ifstream in(dir / "timings.jsonl"); in) {
    std::string line;
    while (std::getline(in, line)) {
      const auto rec = json::tryParse(line);  // a torn last line (a killed writer) is skipped
      if (!rec || !rec->is_object() || !rec->contains("time_s") || !(*rec)["time_s"].is_number()) continue;
      times[{rec->value("id", ""), rec->value("hand", "")}] = (*rec)["time_s"].get<double>();
      s.peak_rss_mb = std::max(s.peak_rss_mb, rec->value("peak_rss_mb", 0.0));
    }
  }
  s.objects = static_cast<long>(ident["objects"].size());
  for (const Json& object : ident["objects"]) {
    const std::string id = object.is_object() ? object.value("id", "") : "";
    for (const std::string& hand : hands) {
      ResultInfo r;
      r.id = id;
      r.hand = hand;
      const fs::path path = resultPath(dir, id, hand);
      if (!fs::exists(path)) {
        r.status = "pending";
      } else {
        const Json doc = json::parse(readText(path), path.string());
        if (!doc.is_object() || doc.value("dataset", "") != fingerprint)
          throw InputError("", "is not a result of this dataset (fingerprint " + fingerprint + ")", path.string());
        r.status = doc.value("status", "");
        if (doc.contains("failure") && doc["failure"].is_object()) {
          r.failure_kind = doc["failure"].value("kind", "");
          r.reason = doc["failure"].value("message", "");
        }
        if (doc.contains("grasps_file") && doc["grasps_file"].contains("grasps"))
          r.grasps = static_cast<long>(doc["grasps_file"]["grasps"].size());
        if (doc.contains("negatives")) r.negatives = static_cast<long>(doc["negatives"].size());
        if (auto t = times.find({id, hand}); t != times.end()) r.time_s = t->second;
      }
      for (HandTotals* t : {&s.total, &s.per_hand[hand]}) {
        (r.status == "done" ? t->done : r.status == "failed" ? t->failed : t->pending) += 1;
        t->grasps += r.grasps;
        t->negatives += r.negatives;
        if (r.time_s) {
          t->time_s += *r.time_s;
          ++t->timed;
        }
      }
      if (r.status == "failed") ++s.failures[r.failure_kind];
      ++s.results;
      s.items.push_back(std::move(r));
    }
  }
  return s;
}

std::string summaryJson(const Summary& s) {
  auto totals = [](const HandTotals& t) {
    OrderedJson j = {{"done", t.done},     {"failed", t.failed},       {"pending", t.pending},
                     {"grasps", t.grasps}, {"negatives", t.negatives}, {"time_s", t.time_s}};
    j["time_per_object_s"] = t.timed > 0 ? OrderedJson(t.time_s / static_cast<double>(t.timed)) : OrderedJson(nullptr);
    return j;
  };
  OrderedJson j;
  j["folder"] = s.folder;
  j["objects"] = s.objects;
  j["results"] = s.results;
  j["total"] = totals(s.total);
  OrderedJson per = OrderedJson::object();
  for (const auto& [hand, t] : s.per_hand) per[hand] = totals(t);
  j["per_hand"] = per;
  j["failures"] = s.failures;
  OrderedJson failed = OrderedJson::array();
  for (const ResultInfo& r : s.items)
    if (r.status == "failed")
      failed.push_back({{"id", r.id}, {"hand", r.hand}, {"kind", r.failure_kind}, {"reason", r.reason}});
  j["failed"] = failed;
  j["peak_rss_mb"] = s.peak_rss_mb;
  return j.dump(2) + "\n";
}

std::string statusText(const Summary& s) {
  auto line = [](const HandTotals& t) {
    char text[256];
    std::snprintf(text, sizeof text, "%ld done, %ld failed, %ld pending; %ld grasps, %ld negatives", t.done, t.failed,
                  t.pending, t.grasps, t.negatives);
    std::string out = text;
    if (t.timed > 0) {
      std::snprintf(text, sizeof text, "; %.2f s per object", t.time_s / static_cast<double>(t.timed));
      out += text;
    }
    return out;
  };
  std::ostringstream os;
  const long finished = s.total.done + s.total.failed;
  os << s.folder << ": " << finished << "/" << s.results << " results finished (" << s.objects << " objects x "
     << s.per_hand.size() << " hands): " << line(s.total) << "\n";
  for (const auto& [hand, t] : s.per_hand) os << "  " << hand << ": " << line(t) << "\n";
  for (const auto& [kind, n] : s.failures) os << "  failed (" << kind << "): " << n << "\n";
  long shown = 0;
  for (const ResultInfo& r : s.items)
    if (r.status == "failed" && shown++ < 10) os << "    " << r.id << " / " << r.hand << ": " << r.reason << "\n";
  if (s.peak_rss_mb > 0) os << "  peak memory of a task: " << static_cast<long>(s.peak_rss_mb + 0.5) << " MiB\n";
  return os.str();
}

std::string mergeJsonLines(const std::string& folder) {
  const Summary s = summarize(folder);
  const fs::path dir(folder);
  OrderedJson header;
  header["schema"] = kMergedSchema;
  header["dataset"] = OrderedJson::parse(readText(dir / "dataset.json"));
  header["counts"] = {{"results", s.results},
                      {"done", s.total.done},
                      {"failed", s.total.failed},
                      {"pending", s.total.pending},
                      {"grasps", s.total.grasps},
                      {"negatives", s.total.negatives}};
  std::string out = header.dump() + "\n";
  for (const ResultInfo& r : s.items) {
    if (r.status == "pending") continue;
    std::string text = readText(resultPath(dir, r.id, r.hand));
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    out += text + "\n";
  }
  return out;
}

}  // namespace graspsynth::dataset
