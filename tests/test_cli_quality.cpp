// `graspsynth quality` end to end: runs build/bin/graspsynth on temporary files and stdin.
// Bad input: exit 2, nothing on stdout, one stderr line naming the input index and the field.
// Good input: one JSON line per input in order, with the numbers quality::evaluate gives.
#include "graspsynth/quality/quality.hpp"
#include "graspsynth/quality/wrench.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace q = graspsynth::quality;
using Json = nlohmann::json;

namespace {

const std::string kBinary = GRASPSYNTH_BINARY_DIR "/bin/graspsynth";

struct RunResult {
  int exit_code = -1;
  std::string out, err;
};

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "graspsynth_cli_" + std::to_string(::getpid()) + "_" + name;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Runs `graspsynth quality ARGS` with `stdin_text` on stdin.
RunResult runQuality(const std::string& args, const std::string& stdin_text = "") {
  const std::string in = tempPath("stdin"), out = tempPath("stdout"), err = tempPath("stderr");
  writeFile(in, stdin_text);
  const std::string command =
      "'" + kBinary + "' quality " + args + " <'" + in + "' >'" + out + "' 2>'" + err + "'";
  const int status = std::system(command.c_str());
  RunResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  std::remove(in.c_str());
  std::remove(out.c_str());
  std::remove(err.c_str());
  return r;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> result;
  std::stringstream ss(text);
  for (std::string line; std::getline(ss, line);) result.push_back(line);
  return result;
}

// A grasp in both forms: the library's structs and the JSON the command reads.
struct Grasp {
  std::vector<q::Contact> contacts;
  q::WrenchOptions wrench;
  std::optional<Eigen::VectorXd> task_wrench;
  Json json;
};

Json vec(const Eigen::Vector3d& v, bool planar) {
  return planar ? Json{v.x(), v.y()} : Json{v.x(), v.y(), v.z()};
}

Grasp makeGrasp(std::vector<q::Contact> contacts, q::WrenchOptions wrench,
                std::optional<Eigen::VectorXd> task = std::nullopt) {
  Grasp g{std::move(contacts), wrench, std::move(task), Json::object()};
  Json cs = Json::array();
  for (const q::Contact& c : g.contacts)
    cs.push_back({{"point", vec(c.point, wrench.planar)},
                  {"normal", vec(c.normal, wrench.planar)},
                  {"mu", c.mu},
                  {"model", q::toString(c.model)},
                  {"torsional_friction", c.torsional_friction}});
  g.json["contacts"] = cs;
  g.json["cone_edges"] = wrench.cone_edges;
  g.json["planar"] = wrench.planar;
  g.json["torque_scale"] = wrench.torque_scale;
  g.json["torque_reference"] = vec(wrench.torque_reference, wrench.planar);
  if (g.task_wrench) g.json["task_wrench"] = std::vector<double>(
                         g.task_wrench->data(), g.task_wrench->data() + g.task_wrench->size());
  return g;
}

q::Contact contact(Eigen::Vector3d point, Eigen::Vector3d normal, double mu = 0.5,
                   q::ContactModel model = q::ContactModel::Point, double torsion = 0) {
  q::Contact c;
  c.point = point;
  c.normal = normal;
  c.mu = mu;
  c.model = model;
  c.torsional_friction = torsion;
  return c;
}

// Three grasps: 3-D point contacts (force-closure), planar, soft antipodal, frictionless pair.
std::vector<Grasp> sampleGrasps() {
  std::vector<Grasp> grasps;
  q::WrenchOptions w;
  w.torque_scale = 1 / 0.03;
  w.cone_edges = 6;  // keeps the Qhull L-infinity hull (volume_linf) small: tests stay fast
  std::vector<q::Contact> three;
  for (int i = 0; i < 3; ++i) {
    const double t = 2 * M_PI * i / 3;
    const Eigen::Vector3d n(std::cos(t), std::sin(t), 0.2);
    three.push_back(contact(0.03 * n.normalized(), n));
  }
  Eigen::VectorXd task(6);
  task << 0, 0, -9.81, 0, 0, 0;
  grasps.push_back(makeGrasp(three, w, task));

  q::WrenchOptions planar;
  planar.planar = true;
  grasps.push_back(makeGrasp({contact({1, 0, 0}, {1, 0, 0}, 0.3), contact({-0.5, 0.8, 0}, {-0.5, 0.8, 0}),
                              contact({-0.5, -0.8, 0}, {-0.5, -0.8, 0.0}, 0.4)},
                             planar));

  const auto soft = q::ContactModel::Soft;
  grasps.push_back(makeGrasp({contact({0.03, 0, 0}, {1, 0, 0}, 0.5, soft, 0.005),
                              contact({-0.03, 0, 0}, {-1, 0, 0}, 0.5, soft, 0.005)},
                             w));

  const auto frictionless = q::ContactModel::Frictionless;
  grasps.push_back(makeGrasp({contact({1, 0, 0}, {1, 0, 0}, 0, frictionless),
                              contact({-1, 0, 0}, {-1, 0, 0}, 0, frictionless)},
                             q::WrenchOptions{}));
  for (std::size_t i = 0; i < grasps.size(); ++i) grasps[i].json["id"] = i;
  return grasps;
}

std::string jsonLines(const std::vector<Grasp>& grasps) {
  std::string text;
  for (const Grasp& g : grasps) text += g.json.dump() + "\n";
  return text;
}

// Every metric of `line` equals quality::evaluate on the same grasp.
void expectMatchesLibrary(const std::string& line, const Grasp& g, q::Method method) {
  const Json out = Json::parse(line);
  q::QualityOptions options;
  options.method = method;
  options.task_wrench = g.task_wrench;
  const q::QualityResult r = q::evaluate(g.contacts, g.wrench, options);
  EXPECT_EQ(out.at("method"), q::toString(method));
  EXPECT_EQ(out.at("force_closure").get<bool>(), r.force_closure);
  const std::pair<const char*, double> numbers[] = {
      {"epsilon_l1", r.epsilon_l1},   {"epsilon_linf", r.epsilon_linf},
      {"volume_l1", r.volume_l1},     {"volume_linf", r.volume_linf},
      {"isotropy", r.isotropy},       {"sigma_min", r.sigma_min},
      {"det_ggt", r.det_ggt},         {"epsilon_sampled", r.epsilon_sampled}};
  for (const auto& [name, value] : numbers) EXPECT_EQ(out.at(name).get<double>(), value) << name;
  EXPECT_EQ(out.at("epsilon_samples").get<int>(), 1000);
  EXPECT_EQ(out.at("wrench_count").get<int>(), r.wrench_count);
  if (g.task_wrench)
    EXPECT_EQ(out.at("task_resistance").get<double>(), r.task_resistance);
  else
    EXPECT_TRUE(out.at("task_resistance").is_null());
}

}  // namespace

TEST(CliQuality, JsonLinesBatchMatchesLibraryInOrder) {
  const std::vector<Grasp> grasps = sampleGrasps();
  const std::string path = tempPath("batch.jsonl");
  writeFile(path, jsonLines(grasps));
  for (const q::Method method : {q::Method::Fast, q::Method::Qhull}) {
    const RunResult r =
        runQuality(std::string("--method ") + q::toString(method) + " '" + path + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const std::vector<std::string> out = lines(r.out);
    ASSERT_EQ(out.size(), grasps.size());
    for (std::size_t i = 0; i < grasps.size(); ++i) {
      EXPECT_EQ(Json::parse(out[i]).at("id"), i);
      expectMatchesLibrary(out[i], grasps[i], method);
    }
    EXPECT_TRUE(Json::parse(out[0]).at("force_closure").get<bool>());
    EXPECT_TRUE(Json::parse(out[1]).at("force_closure").get<bool>());   // planar
    EXPECT_TRUE(Json::parse(out[2]).at("force_closure").get<bool>());   // soft antipodal
    EXPECT_FALSE(Json::parse(out[3]).at("force_closure").get<bool>());  // frictionless pair
    EXPECT_EQ(Json::parse(out[3]).at("epsilon_l1").get<double>(), 0.0);
  }
  std::remove(path.c_str());
}

TEST(CliQuality, ArrayObjectAndStdinFormsAgree) {
  const std::vector<Grasp> grasps = sampleGrasps();
  const RunResult jsonl = runQuality("-", jsonLines(grasps));
  ASSERT_EQ(jsonl.exit_code, 0) << jsonl.err;
  Json array = Json::array();
  for (const Grasp& g : grasps) array.push_back(g.json);
  const RunResult from_array = runQuality("-", array.dump(2));
  ASSERT_EQ(from_array.exit_code, 0) << from_array.err;
  EXPECT_EQ(from_array.out, jsonl.out);

  const std::string path = tempPath("one.json");
  writeFile(path, grasps[0].json.dump(2));
  const RunResult single = runQuality("'" + path + "'");
  ASSERT_EQ(single.exit_code, 0) << single.err;
  EXPECT_EQ(single.out, lines(jsonl.out)[0] + "\n");
  std::remove(path.c_str());
}

TEST(CliQuality, OutFileAndMetricSelection) {
  const std::vector<Grasp> grasps = sampleGrasps();
  const std::string path = tempPath("out.jsonl");
  const RunResult r = runQuality("--metrics force_closure,epsilon_l1 --out '" + path + "' -",
                                 jsonLines(grasps));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "");
  const std::vector<std::string> out = lines(readFile(path));
  ASSERT_EQ(out.size(), grasps.size());
  const Json first = Json::parse(out[0]);
  EXPECT_TRUE(first.contains("epsilon_l1"));
  EXPECT_TRUE(first.contains("force_closure"));
  EXPECT_FALSE(first.contains("volume_l1"));
  EXPECT_FALSE(first.contains("task_resistance"));
  std::remove(path.c_str());
}

TEST(CliQuality, BundledExamplesRun) {
  const RunResult example = runQuality("'" GRASPSYNTH_SOURCE_DIR "/examples/three_finger_grasp.json'");
  ASSERT_EQ(example.exit_code, 0) << example.err;
  ASSERT_EQ(lines(example.out).size(), 1u);
  const Json out = Json::parse(example.out);
  EXPECT_TRUE(out.at("force_closure").get<bool>());
  EXPECT_GT(out.at("epsilon_l1").get<double>(), 0.0);
  EXPECT_GT(out.at("task_resistance").get<double>(), 0.0);

  const RunResult batch = runQuality("'" GRASPSYNTH_SOURCE_DIR "/examples/batch.jsonl'");
  ASSERT_EQ(batch.exit_code, 0) << batch.err;
  EXPECT_EQ(lines(batch.out).size(), 4u);
}

TEST(CliQuality, BadInputIsOneLineNamingInputAndField) {
  const std::string ok = R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}]})";
  struct Case {
    std::string input;
    std::vector<std::string> expected;  // substrings of the one stderr line
  };
  const std::vector<Case> cases = {
      {R"({"contacts":[{"point":[1,0,0],"normal":[0,0,0]}]})", {"input 0", "contacts[0].normal", "zero"}},
      {ok + "\n" + R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"mu":-1}]})",
       {"input 1 (line 2)", "contacts[0].mu"}},
      {"[" + ok + "," + ok + R"(,{"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"cone_edge":8}])",
       {"input 2", "unknown field \"cone_edge\"", "cone_edges"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"cone_edges":2})", {"input 0", "cone_edges"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"cone_edges":100000})", {"input 0", "cone_edges"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"cone_edges":8.5})", {"input 0", "cone_edges", "integer"}},
      {R"({"mu":0.5})", {"input 0", "contacts", "missing"}},
      {R"({"contacts":[]})", {"input 0", "contacts"}},
      {R"({"contacts":{}})", {"input 0", "contacts", "array"}},
      {R"({"contacts":[{"normal":[1,0,0]}]})", {"input 0", "contacts[0].point", "missing"}},
      {R"({"contacts":[{"point":[1,0],"normal":[1,0,0]}]})", {"input 0", "contacts[0].point", "3 numbers"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,"0",0]}]})", {"input 0", "contacts[0].normal[1]", "number"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"model":"hard"}]})", {"input 0", "contacts[0].model"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"norml":1}]})", {"input 0", "contacts[0]", "norml"}},
      {R"({"contacts":[{"point":[1,0],"normal":[1,0]}],"planar":true,"contact_model":"soft"})", {"input 0", "model"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"planar":"yes"})", {"input 0", "planar"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"task_wrench":[1,2,3]})", {"input 0", "task_wrench"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"task_wrench":[0,0,0,0,0,0]})", {"input 0", "task_wrench"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"wrench_metric":[[1,0],[0,1]]})", {"input 0", "wrench_metric"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"torque_scale":0})", {"input 0", "torque_scale"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"max_normal_force":-1}]})",
       {"input 0", "contacts[0].max_normal_force: -1 is invalid"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"max_normal_force":0}]})",
       {"input 0", "contacts[0].max_normal_force: 0 is invalid"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"max_normal_force":"10 N"}]})",
       {"input 0", "contacts[0].max_normal_force", "number"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"force_group":-3}]})",
       {"input 0", "contacts[0].force_group"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0],"force_group":0},{"point":[-1,0,0],"normal":[-1,0,0],"force_group":0,"max_normal_force":5}]})",
       {"input 0", "contacts[1].max_normal_force: 5 [N] differs from contacts[0]'s 1 in force_group 0"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}],"edge_normalization":"none"})", {"input 0", "edge_normalization"}},
      {R"({"contacts":[{"point":[1,0,NaN],"normal":[1,0,0]}]})", {"malformed JSON", "NaN"}},
      {R"({"contacts":[{"point":[1,0,0],"normal":[1,0,1e999]}]})", {"malformed JSON", "finite"}},
      {ok + "\n" + ok + "\n\n" + R"({"contacts":[)", {"line 4", "malformed JSON"}},
      {"[" + ok + ", 3]", {"input 1", "expected a JSON object"}},
      {"", {"empty input"}},
  };
  for (const Case& c : cases) {
    const RunResult r = runQuality("-", c.input);
    EXPECT_EQ(r.exit_code, 2) << c.input;
    EXPECT_EQ(r.out, "") << c.input;  // a bad batch writes nothing
    const std::vector<std::string> err = lines(r.err);
    ASSERT_EQ(err.size(), 1u) << c.input << "\n" << r.err;
    EXPECT_EQ(err[0].rfind("graspsynth: error: ", 0), 0u) << err[0];
    for (const std::string& part : c.expected)
      EXPECT_NE(err[0].find(part), std::string::npos) << "missing '" << part << "' in: " << err[0];
  }
}

TEST(CliQuality, BadOptions) {
  for (const char* args : {"--method slow -", "--metrics bogus -", "--samples 0 -",
                           "'/nonexistent/grasp.json'"}) {
    const RunResult r = runQuality(args, R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]}]})");
    EXPECT_EQ(r.exit_code, 2) << args;
    EXPECT_EQ(r.out, "") << args;
    EXPECT_EQ(lines(r.err).size(), 1u) << args << "\n" << r.err;
  }
  // Too many wrenches for the Qhull reference, named with the way out.
  const RunResult big = runQuality(
      "--method qhull -",
      R"({"contacts":[{"point":[1,0,0],"normal":[1,0,0]},{"point":[-1,0,0],"normal":[-1,0,0]},)"
      R"({"point":[0,1,0],"normal":[0,1,0]}],"cone_edges":200})");
  EXPECT_EQ(big.exit_code, 2);
  EXPECT_NE(big.err.find("input 0"), std::string::npos) << big.err;
  EXPECT_NE(big.err.find("fast method"), std::string::npos) << big.err;
}
