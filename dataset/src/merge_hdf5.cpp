// The merged dataset as HDF5 in ACRONYM's layout (NVlabs/acronym: object/file, object/scale,
// object/mass, grasps/transforms Nx4x4, grasps/qualities/<source>/<quality> per grasp), one group
// per result, built with io::Hdf5Image (in memory) and written with writeFileAtomic.
#include "graspsynth/dataset/dataset.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/json.hpp"
#include "graspsynth/io/hdf5.hpp"
#include "graspsynth/planner/grasp.hpp"

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <vector>

namespace graspsynth::dataset {
namespace fs = std::filesystem;
using json::Json;

namespace {

std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Qualities of the grasp records that are per-grasp numbers (not the wrench parameters).
bool perGraspQuality(const std::string& key, const Json& value) {
  static const std::set<std::string> kParameters = {"wrench_count", "mu", "cone_edges", "torque_scale", "epsilon_samples"};
  return (value.is_number() || value.is_boolean()) && !kParameters.count(key);
}

// One result group: positives (rank order) then negatives (candidate order).
void writeResult(io::Hdf5Image& h5, const Json& doc) {
  const std::string path = "results/" + doc.value("id", std::string()) + "/" + doc.value("hand", std::string());
  const Json& object = doc["object"];
  h5.writeString(path + "/object/file", object.value("file", std::string()));
  h5.writeString(path + "/object/units", object.value("units", std::string("m")));
  h5.writeScalar(path + "/object/scale", object.value("scale", 1.0));
  if (object.contains("mass")) h5.writeScalar(path + "/object/mass", object["mass"].get<double>());
  if (object.contains("density")) h5.writeScalar(path + "/object/density", object["density"].get<double>());
  h5.writeAttribute(path, "status", doc.value("status", std::string()));
  if (doc.contains("failure") && doc["failure"].is_object())
    h5.writeAttribute(path, "failure", doc["failure"].value("kind", std::string()) + ": " + doc["failure"].value("message", std::string()));
  std::vector<const Json*> records;
  std::vector<std::string> statuses;
  if (doc.contains("grasps_file"))
    for (const Json& r : doc["grasps_file"]["grasps"]) {
      records.push_back(&r);
      statuses.push_back("force_closure");
    }
  if (doc.contains("negatives"))
    for (const Json& r : doc["negatives"]) {
      records.push_back(&r);
      statuses.push_back(r.value("status", std::string()));
    }
  const std::size_t n = records.size();
  std::vector<double> transforms;
  std::vector<double> score;
  std::vector<std::int8_t> fc, status_code;
  std::set<std::string> quality_names;
  for (size_t i = 0; i < records.size(); ++i) {
    const Json& r = *records[i];
    for (const Json& row : r["X_object_tcp"])
      for (const Json& v : row) transforms.push_back(v.get<double>());
    score.push_back(r.value("score", std::numeric_limits<double>::quiet_NaN()));
    fc.push_back(statuses[i] == "force_closure" ? 1 : 0);
    std::int8_t code = -1;
    for (planner::CandidateStatus s : planner::allCandidateStatuses())
      if (statuses[i] == planner::toString(s)) code = static_cast<std::int8_t>(s);
    status_code.push_back(code);
    if (r.contains("quality"))
      for (const auto& [key, value] : r["quality"].items())
        if (perGraspQuality(key, value)) quality_names.insert(key);
  }
  h5.writeDoubles(path + "/grasps/transforms", {n, 4, 4}, transforms);
  std::string names;
  for (planner::CandidateStatus s : planner::allCandidateStatuses()) names += std::string(names.empty() ? "" : ",") + planner::toString(s);
  h5.writeInt8(path + "/grasps/status", {n}, status_code);
  h5.writeAttribute(path + "/grasps/status", "names", names);
  const std::string q = path + "/grasps/qualities/graspsynth";
  h5.writeInt8(q + "/force_closure", {n}, fc);
  std::map<std::string, std::vector<double>> columns{{"score", score}};
  for (const std::string& name : quality_names) {
    if (name == "force_closure") continue;
    std::vector<double>& values = columns[name];
    for (const Json* r : records) {
      const Json* v = r->contains("quality") && (*r)["quality"].contains(name) ? &(*r)["quality"][name] : nullptr;
      values.push_back(v ? (v->is_boolean() ? (v->get<bool>() ? 1.0 : 0.0) : v->get<double>())
                         : std::numeric_limits<double>::quiet_NaN());
    }
  }
  h5.writeColumns(q, columns);
}

}  // namespace

std::string mergeHdf5(const std::string& folder) {
  const Summary s = summarize(folder);
  std::unique_ptr<io::Hdf5Image> h5;
  try {
    h5 = std::make_unique<io::Hdf5Image>();
  } catch (const InputError& e) {
    throw InputError("", e.problem() + "; or merge into a .jsonl file", folder);
  }
  h5->writeString("dataset_json", readText(fs::path(folder) / "dataset.json"));
  h5->writeAttribute("/", "schema", kMergedSchema);
  for (const ResultInfo& r : s.items) {
    if (r.status == "pending") continue;
    const fs::path path = fs::path(folder) / "results" / r.id / (r.hand + ".json");
    writeResult(*h5, json::parse(readText(path), path.string()));
  }
  return h5->image();
}

}  // namespace graspsynth::dataset
