#include "graspsynth/io/quality_input.hpp"

#include "graspsynth/core/error.hpp"

#include <sstream>

namespace graspsynth::io {
namespace {

using json::Field;
namespace q = graspsynth::quality;

const std::vector<std::string> kInputFields = {
    "contacts", "mu", "cone_edges", "contact_model", "torsional_friction", "torque_reference",
    "torque_scale", "task_wrench", "planar", "wrench_metric", "edge_normalization", "id",
    "max_normal_force"};
const std::vector<std::string> kContactFields = {"point", "normal", "mu", "model", "torsional_friction",
                                                 "max_normal_force", "force_group"};

// A point or normal: 3 numbers, or 2 (the xy plane) for planar grasps.
Eigen::Vector3d point(const Field& f, bool planar) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  if (planar) p.head<2>() = f.vector(2);
  else p = f.vec3();
  return p;
}

q::ContactModel contactModel(const Field& f) {
  const std::string name = f.string();
  try {
    return q::contactModelFromString(name);
  } catch (const InputError& e) {
    f.fail(e.problem());
  }
}

bool blank(const std::string& s) { return s.find_first_not_of(" \t\r\n") == std::string::npos; }

}  // namespace

std::vector<RawQualityInput> splitQualityInputs(const std::string& text, const std::string& source) {
  if (blank(text))
    throw InputError("", "empty input, expected a JSON object, an array of objects or JSON Lines", source);
  std::vector<RawQualityInput> inputs;
  if (auto whole = json::tryParse(text)) {
    if (whole->is_array()) {
      for (auto& v : *whole) inputs.push_back({std::move(v), 0});
    } else {
      inputs.push_back({std::move(*whole), 0});
    }
    return inputs;
  }
  // JSON Lines when the first non-blank line is a complete JSON value by itself.
  std::vector<std::string> lines;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) lines.push_back(line);
  std::size_t first = 0;
  while (blank(lines[first])) ++first;
  if (!json::tryParse(lines[first])) throw InputError("", json::parseError(text), source);
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (blank(lines[i])) continue;
    auto value = json::tryParse(lines[i]);
    if (!value)
      throw InputError("", json::parseError(lines[i], true), source + ": line " + std::to_string(i + 1));
    inputs.push_back({std::move(*value), static_cast<int>(i + 1)});
  }
  return inputs;
}

QualityInput parseQualityInput(const json::Json& object, const q::QualityOptions& base) {
  const Field root(object, "");
  if (!object.is_object()) throw InputError("", "expected a JSON object, got " + json::typeName(object));
  root.onlyKeys(kInputFields);

  QualityInput input;
  input.options = base;
  q::WrenchOptions& wrench = input.wrench;
  if (auto v = root.find("planar")) wrench.planar = v->boolean();
  const bool planar = wrench.planar;
  const int dim = planar ? 3 : 6;
  if (auto v = root.find("cone_edges")) wrench.cone_edges = static_cast<int>(v->integer(q::kMinConeEdges, q::kMaxConeEdges));
  if (auto v = root.find("torque_scale")) wrench.torque_scale = v->number();
  if (auto v = root.find("torque_reference")) wrench.torque_reference = point(*v, planar);
  if (auto v = root.find("edge_normalization")) {
    const std::string name = v->string();
    if (name == "unit_normal") wrench.edge_normalization = q::EdgeNormalization::UnitNormal;
    else if (name == "unit_length") wrench.edge_normalization = q::EdgeNormalization::UnitLength;
    else v->fail("\"" + name + "\" is unknown, expected unit_normal or unit_length");
  }

  q::Contact defaults;
  if (auto v = root.find("mu")) defaults.mu = v->number();
  if (auto v = root.find("contact_model")) defaults.model = contactModel(*v);
  if (auto v = root.find("torsional_friction")) defaults.torsional_friction = v->number();
  if (auto v = root.find("max_normal_force")) defaults.max_normal_force = v->number();

  const Field contacts = root.at("contacts", "an array of contacts");
  contacts.requireArray(-1, "contacts");
  input.contacts.reserve(contacts.size());
  for (std::size_t i = 0; i < contacts.size(); ++i) {
    const Field c = contacts[i];
    c.requireObject();
    c.onlyKeys(kContactFields);
    q::Contact contact = defaults;
    contact.point = point(c.at("point"), planar);
    contact.normal = point(c.at("normal"), planar);
    if (auto v = c.find("mu")) contact.mu = v->number();
    if (auto v = c.find("model")) contact.model = contactModel(*v);
    if (auto v = c.find("torsional_friction")) contact.torsional_friction = v->number();
    if (auto v = c.find("max_normal_force")) contact.max_normal_force = v->number();
    if (auto v = c.find("force_group")) contact.force_group = static_cast<int>(v->integer(-1, 1 << 30));
    input.contacts.push_back(contact);
  }

  if (auto v = root.find("task_wrench")) input.options.task_wrench = v->vector(dim);
  if (auto v = root.find("wrench_metric")) input.options.wrench_metric = v->matrix(dim, dim);
  if (auto v = root.find("id")) input.id = v->value();

  input.set = q::primitiveWrenches(input.contacts, wrench);  // validates contacts and wrench options
  q::validate(input.options, input.set.dim);
  return input;
}

std::string inputLocation(std::size_t index, int line) {
  return "input " + std::to_string(index) + (line > 0 ? " (line " + std::to_string(line) + ")" : "");
}

json::OrderedJson qualityOutputJson(const QualityInput& input, const q::QualityResult& r) {
  json::OrderedJson out;
  if (input.id) out["id"] = *input.id;
  out["method"] = q::toString(input.options.method);
  const unsigned want = input.options.metrics;
  for (const q::MetricInfo& m : q::metricTable()) {
    if (!(want & m.metric)) continue;
    if (!(r.computed & m.metric)) out[m.name] = nullptr;
    else if (m.boolean) out[m.name] = r.force_closure;
    else out[m.name] = r.*m.value;
    if (m.metric == q::kEpsilonSampled && (r.computed & m.metric)) out["epsilon_samples"] = r.epsilon_samples;
  }
  out["wrench_count"] = r.wrench_count;
  std::vector<std::string> notes = r.notes;
  if ((want & q::kTaskResistance) && !input.options.task_wrench)
    notes.push_back("task_resistance skipped: no task_wrench given");
  if (!notes.empty()) out["notes"] = notes;
  return out;
}

}  // namespace graspsynth::io
