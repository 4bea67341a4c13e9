// graspsynth quality FILE: grasp-wrench-space metrics of contact sets given as JSON.
//
// FILE ("-" = stdin) holds one JSON object, a JSON array of objects, or JSON Lines (one object per
// line; blank lines skipped). The whole input is parsed and validated first, then every input is
// evaluated, and only then is the output written (stdout, or --out atomically): a batch with any
// bad input writes nothing and exits 2 with one line naming the input and the field.
#include "commands.hpp"
#include "common.hpp"

#include "graspsynth/quality/quality.hpp"
#include "graspsynth/quality/wrench.hpp"

#include <nlohmann/json.hpp>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspsynth::apps {
namespace {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;
namespace q = graspsynth::quality;

constexpr const char* kInputFields[] = {
    "contacts",   "mu",           "cone_edges",    "contact_model",      "torsional_friction",
    "torque_reference", "torque_scale", "task_wrench", "planar",         "wrench_metric",
    "edge_normalization", "id"};
constexpr const char* kContactFields[] = {"point", "normal", "mu", "model", "torsional_friction"};

struct QualityCommandOptions {
  std::string file;
  std::string out;
  std::string method = "fast";
  std::string metrics = "all";
  int samples = 1000;
  unsigned long seed = 0;
};

// One parsed and validated input.
struct ParsedInput {
  q::WrenchSet set;
  q::QualityOptions options;
  std::optional<Json> id;  // echoed in the output when given
};

[[noreturn]] void bad(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

std::string typeName(const Json& v) {
  if (v.is_number()) return "a number";
  if (v.is_boolean()) return "a boolean";
  if (v.is_string()) return "a string";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

std::string list(const char* const* begin, const char* const* end) {
  std::string names;
  for (auto it = begin; it != end; ++it) names += std::string(names.empty() ? "" : ", ") + *it;
  return names;
}

template <std::size_t N>
void rejectUnknownFields(const Json& object, const char* const (&allowed)[N],
                         const std::string& where) {
  for (auto it = object.begin(); it != object.end(); ++it) {
    bool known = false;
    for (const char* name : allowed) known = known || it.key() == name;
    if (!known)
      throw std::invalid_argument(where + "unknown field \"" + it.key() + "\" (expected one of " +
                                  list(allowed, allowed + N) + ")");
  }
}

double number(const Json& v, const std::string& field) {
  if (!v.is_number()) bad(field, "expected a number, got " + typeName(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) bad(field, "must be finite");
  return x;
}

int integer(const Json& v, const std::string& field) {
  if (!v.is_number()) bad(field, "expected an integer, got " + typeName(v));
  const double x = v.get<double>();
  if (v.is_number_float() && (!std::isfinite(x) || x != std::floor(x)))
    bad(field, "expected an integer, got " + v.dump());
  if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max())
    bad(field, v.dump() + " is out of range");
  return v.is_number_float() ? static_cast<int>(x) : static_cast<int>(v.get<std::int64_t>());
}

bool boolean(const Json& v, const std::string& field) {
  if (!v.is_boolean()) bad(field, "expected true or false, got " + typeName(v));
  return v.get<bool>();
}

std::string string(const Json& v, const std::string& field) {
  if (!v.is_string()) bad(field, "expected a string, got " + typeName(v));
  return v.get<std::string>();
}

Eigen::VectorXd vector(const Json& v, const std::string& field, int size) {
  const std::string expected = "expected an array of " + std::to_string(size) + " numbers";
  if (!v.is_array()) bad(field, expected + ", got " + typeName(v));
  if (static_cast<int>(v.size()) != size)
    bad(field, expected + ", got " + std::to_string(v.size()) + " entries");
  Eigen::VectorXd x(size);
  for (int i = 0; i < size; ++i) x(i) = number(v[i], field + "[" + std::to_string(i) + "]");
  return x;
}

Eigen::MatrixXd matrix(const Json& v, const std::string& field, int size) {
  const std::string n = std::to_string(size);
  if (!v.is_array() || static_cast<int>(v.size()) != size)
    bad(field, "expected " + n + " rows of " + n + " numbers (" + n + "x" + n + ")");
  Eigen::MatrixXd m(size, size);
  for (int r = 0; r < size; ++r)
    m.row(r) = vector(v[r], field + "[" + std::to_string(r) + "]", size).transpose();
  return m;
}

// A point or normal: 3 numbers, or 2 (the xy plane) for planar grasps.
Eigen::Vector3d point(const Json& v, const std::string& field, bool planar) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  if (planar)
    p.head<2>() = vector(v, field, 2);
  else
    p = vector(v, field, 3);
  return p;
}

q::ContactModel contactModel(const Json& v, const std::string& field) {
  const std::string name = string(v, field);
  try {
    return q::contactModelFromString(name);
  } catch (const std::invalid_argument& e) {
    bad(field, e.what());
  }
}

// Parses one input object into contacts and options, then builds and validates the wrenches.
ParsedInput parseInput(const Json& object, const q::QualityOptions& base) {
  if (!object.is_object())
    throw std::invalid_argument("expected a JSON object, got " + typeName(object));
  rejectUnknownFields(object, kInputFields, "");
  const auto get = [&](const char* key) -> const Json* {
    const auto it = object.find(key);
    return it == object.end() ? nullptr : &*it;
  };

  q::WrenchOptions wrench;
  ParsedInput input;
  input.options = base;
  if (const Json* v = get("planar")) wrench.planar = boolean(*v, "planar");
  const bool planar = wrench.planar;
  const int dim = planar ? 3 : 6;
  if (const Json* v = get("cone_edges")) wrench.cone_edges = integer(*v, "cone_edges");
  if (const Json* v = get("torque_scale")) wrench.torque_scale = number(*v, "torque_scale");
  if (const Json* v = get("torque_reference"))
    wrench.torque_reference = point(*v, "torque_reference", planar);
  if (const Json* v = get("edge_normalization")) {
    const std::string name = string(*v, "edge_normalization");
    if (name == "unit_normal")
      wrench.edge_normalization = q::EdgeNormalization::UnitNormal;
    else if (name == "unit_length")
      wrench.edge_normalization = q::EdgeNormalization::UnitLength;
    else
      bad("edge_normalization", "\"" + name + "\" is unknown, expected unit_normal or unit_length");
  }

  q::Contact defaults;
  if (const Json* v = get("mu")) defaults.mu = number(*v, "mu");
  if (const Json* v = get("contact_model")) defaults.model = contactModel(*v, "contact_model");
  if (const Json* v = get("torsional_friction"))
    defaults.torsional_friction = number(*v, "torsional_friction");

  const Json* contacts = get("contacts");
  if (!contacts) bad("contacts", "missing, expected an array of contacts");
  if (!contacts->is_array()) bad("contacts", "expected an array of contacts, got " + typeName(*contacts));
  std::vector<q::Contact> parsed;
  parsed.reserve(contacts->size());
  for (std::size_t i = 0; i < contacts->size(); ++i) {
    const Json& c = (*contacts)[i];
    const std::string at = "contacts[" + std::to_string(i) + "]";
    if (!c.is_object()) bad(at, "expected an object, got " + typeName(c));
    rejectUnknownFields(c, kContactFields, at + ": ");
    q::Contact contact = defaults;
    for (const char* required : {"point", "normal"})
      if (!c.contains(required)) bad(at + "." + required, "missing");
    contact.point = point(c["point"], at + ".point", planar);
    contact.normal = point(c["normal"], at + ".normal", planar);
    if (c.contains("mu")) contact.mu = number(c["mu"], at + ".mu");
    if (c.contains("model")) contact.model = contactModel(c["model"], at + ".model");
    if (c.contains("torsional_friction"))
      contact.torsional_friction = number(c["torsional_friction"], at + ".torsional_friction");
    parsed.push_back(contact);
  }

  if (const Json* v = get("task_wrench")) input.options.task_wrench = vector(*v, "task_wrench", dim);
  if (const Json* v = get("wrench_metric"))
    input.options.wrench_metric = matrix(*v, "wrench_metric", dim);
  if (const Json* v = get("id")) input.id = *v;

  input.set = q::primitiveWrenches(parsed, wrench);  // validates contacts and wrench options
  q::validate(input.options, input.set.dim);
  return input;
}

// Whether the token the parser stopped in (it starts a few bytes before `byte`) is NaN or
// Infinity in some spelling.
bool looksNonFinite(const std::string& text, std::size_t byte) {
  const std::size_t from = byte > 12 ? byte - 12 : 0;
  std::string window = text.substr(from, byte - from + 8);
  for (char& c : window) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (const char* word : {"nan", "inf"}) {
    for (auto at = window.find(word); at != std::string::npos; at = window.find(word, at + 1)) {
      const bool starts_token = at == 0 || !std::isalnum(static_cast<unsigned char>(window[at - 1]));
      if (starts_token) return true;
    }
  }
  return false;
}

// "[json.exception.parse_error.101] parse error at line 1, column 5: ..." -> "at line 1, ...",
// with a hint when the offending token is NaN or Infinity (which JSON cannot express).
std::string parseErrorText(const std::string& text, bool single_line) {
  std::string message;
  std::size_t byte = 0;
  try {
    const Json value = Json::parse(text);
    return value.is_discarded() ? "malformed JSON" : "malformed JSON";
  } catch (const Json::parse_error& e) {
    message = e.what();
    byte = e.byte;
  } catch (const Json::exception& e) {
    message = e.what();
    if (e.id == 406) message += " (every number must be finite)";  // out_of_range: overflow
  }
  const auto close = message.find("] ");
  if (message.rfind("[json.exception.", 0) == 0 && close != std::string::npos)
    message = message.substr(close + 2);
  const std::string line1 = "at line 1, column";
  if (const auto at = message.find(line1); single_line && at != std::string::npos)
    message.replace(at, line1.size(), "at column");
  if (byte > 0 && looksNonFinite(text, byte))
    message += " (JSON has no NaN or Infinity: every number must be finite)";
  return "malformed JSON: " + message;
}

// One input object with its position: index in the batch, and line for JSON Lines (else 0).
struct RawInput {
  Json value;
  int line = 0;
};

std::vector<RawInput> splitInputs(const std::string& text, const std::string& file) {
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw std::invalid_argument(file + ": empty input, expected a JSON object, an array of objects "
                                "or JSON Lines");
  std::vector<RawInput> inputs;
  Json whole = Json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (!whole.is_discarded()) {
    if (whole.is_array()) {
      for (auto& v : whole) inputs.push_back({std::move(v), 0});
    } else {
      inputs.push_back({std::move(whole), 0});
    }
    return inputs;
  }
  // JSON Lines when the first non-blank line is a complete JSON value by itself.
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  std::size_t first = 0;
  while (lines[first].find_first_not_of(" \t\r") == std::string::npos) ++first;
  if (Json::parse(lines[first], nullptr, false).is_discarded())
    throw std::invalid_argument(file + ": " + parseErrorText(text, false));
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;
    Json value = Json::parse(lines[i], nullptr, false);
    if (value.is_discarded())
      throw std::invalid_argument(file + ": line " + std::to_string(i + 1) + ": " +
                                  parseErrorText(lines[i], true));
    inputs.push_back({std::move(value), static_cast<int>(i + 1)});
  }
  return inputs;
}

std::string where(std::size_t index, int line) {
  return "input " + std::to_string(index) + (line > 0 ? " (line " + std::to_string(line) + ")" : "") +
         ": ";
}

// The output object: method, then every requested metric by name (null when requested but not
// computed, e.g. task_resistance without a task_wrench; see notes), wrench_count, notes.
OrderedJson toJson(const ParsedInput& input, const q::QualityResult& r) {
  OrderedJson out;
  if (input.id) out["id"] = *input.id;
  out["method"] = q::toString(input.options.method);
  const unsigned want = input.options.metrics;
  const auto put = [&](q::Metric metric, auto value) {
    if (!(want & metric)) return;
    if (r.computed & metric)
      out[q::metricName(metric)] = value;
    else
      out[q::metricName(metric)] = nullptr;
  };
  put(q::kForceClosure, r.force_closure);
  put(q::kEpsilonL1, r.epsilon_l1);
  put(q::kEpsilonLinf, r.epsilon_linf);
  put(q::kVolumeL1, r.volume_l1);
  put(q::kVolumeLinf, r.volume_linf);
  put(q::kIsotropy, r.isotropy);
  put(q::kSigmaMin, r.sigma_min);
  put(q::kDetGGt, r.det_ggt);
  put(q::kEpsilonSampled, r.epsilon_sampled);
  if ((want & q::kEpsilonSampled) && (r.computed & q::kEpsilonSampled))
    out["epsilon_samples"] = r.epsilon_samples;
  put(q::kTaskResistance, r.task_resistance);
  out["wrench_count"] = r.wrench_count;
  std::vector<std::string> notes = r.notes;
  if ((want & q::kTaskResistance) && !input.options.task_wrench)
    notes.push_back("task_resistance skipped: no task_wrench given");
  if (!notes.empty()) out["notes"] = notes;
  return out;
}

int runQuality(const QualityCommandOptions& cli, bool metrics_given) {
  q::QualityOptions base;
  base.method = cli.method == "qhull" ? q::Method::Qhull : q::Method::Fast;
  base.metrics = q::parseMetrics(cli.metrics);
  base.explicit_metrics = metrics_given;
  base.epsilon_samples = cli.samples;
  base.seed = cli.seed;

  const std::vector<RawInput> raw = splitInputs(readInput(cli.file), cli.file);
  std::vector<ParsedInput> inputs;
  inputs.reserve(raw.size());
  for (std::size_t i = 0; i < raw.size(); ++i) {
    try {
      inputs.push_back(parseInput(raw[i].value, base));
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where(i, raw[i].line) + e.what());
    }
  }

  std::string output;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    q::QualityResult result;
    try {
      result = q::evaluate(inputs[i].set, inputs[i].options);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(where(i, raw[i].line) + e.what());
    } catch (const std::exception& e) {
      throw std::runtime_error(where(i, raw[i].line) + e.what());
    }
    output += toJson(inputs[i], result).dump();
    output += '\n';
  }
  writeOutput(cli.out, output);
  return 0;
}

}  // namespace

void addQualityCommand(CLI::App& app, Runner& runner) {
  auto cli = std::make_shared<QualityCommandOptions>();
  CLI::App* sub = app.add_subcommand(
      "quality",
      "Grasp-wrench-space metrics of contact sets. FILE ('-' = stdin) holds one JSON object, a "
      "JSON array of them, or JSON Lines; prints one JSON object per input, one per line.");
  sub->add_option("FILE", cli->file, "input JSON file, '-' for stdin")->required();
  sub->add_option("--method", cli->method, "fast (default, exact support-function methods) or "
                                           "qhull (reference: full convex hulls)")
      ->check(CLI::IsMember({"fast", "qhull"}));
  CLI::Option* metrics = sub->add_option(
      "--metrics", cli->metrics,
      "comma list of force_closure, epsilon_l1, epsilon_linf, volume_l1, volume_linf, isotropy, "
      "sigma_min, det_ggt, epsilon_sampled, task_resistance; or all (default)");
  sub->add_option("--samples", cli->samples, "directions for epsilon_sampled (default 1000)")
      ->check(CLI::Range(1, 10000000));
  sub->add_option("--seed", cli->seed, "seed of epsilon_sampled's directions (default 0)");
  sub->add_option("--out", cli->out, "write the output to this file (atomically) instead of stdout");
  sub->callback([cli, metrics, &runner] {
    // Named metrics turn "skipped, see notes" into errors; an explicit "all" stays lenient.
    const bool metrics_given = metrics->count() > 0 && cli->metrics != "all";
    runner = [cli, metrics_given] { return runQuality(*cli, metrics_given); };
  });
}

}  // namespace graspsynth::apps
