// viewer/: the force-space slice against quality's task_resistance (the ray to the GWS boundary),
// the page's data (meshes decoded back, fingers on their contacts, pre-grasp pose), resolving the
// inputs a grasps file names, `graspsynth view` / `view-hand` / `plan --view` through the CLI
// (bad input: one line, exit 2, no page), the page size for the Franka hand on a 16k-triangle
// scan, and the pages in a real browser: Debian's chromium, headless, with SwiftShader WebGL.
#include "graspsynth/core/error.hpp"
#include "graspsynth/core/random.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/io/grasps_file.hpp"
#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/planner.hpp"
#include "graspsynth/quality/quality.hpp"
#include "graspsynth/viewer/page.hpp"
#include "graspsynth/viewer/wrench_view.hpp"

#include "cli_runner.hpp"
#include "geometry_test_util.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <zlib.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace fs = std::filesystem;
using namespace graspsynth;
using graspsynth::testing::CliResult;
using graspsynth::testing::runGraspsynth;
using graspsynth::testing::sanitized;
using graspsynth::testing::slurp;
using Json = nlohmann::json;

namespace {

const std::string kSource = GRASPSYNTH_SOURCE_DIR;
const std::string kMug = kSource + "/meshes/mug.obj";
const std::string kFranka = kSource + "/tests/hands/franka_hand.json";
const std::string kFrankaUrdf =
    kSource + "/../shared/hands/franka_panda_hand/franka_description/robots/franka_panda_gripper.urdf";
const std::string kMustardScan =
    kSource + "/../shared/meshes/ycb-like/006_mustard_bottle/textured_simple_reoriented.obj";

// A fresh folder, removed at scope exit, with `dir / "name"` for the paths in it.
class Scratch : public graspsynth::test::TempDir {
 public:
  std::string operator/(const std::string& name) const { return path() + "/" + name; }
};

void writeText(const std::string& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

// The hands every page test runs with: the two built-ins and the Franka config.
std::vector<std::string> pageHands() {
  std::vector<std::string> hands = {"parallel-jaw", "three-finger"};
  if (fs::exists(kFrankaUrdf)) hands.push_back(kFranka);
  return hands;
}

std::string handLabel(const std::string& hand) { return fs::path(hand).stem().string(); }

// Candidate budgets that give 5 grasps of the mug standing on z = 0 quickly (the three-finger
// hand closes by conservative advancement and is ~50x slower per candidate; the jaw finds few
// grasps that clear the table).
long budgetFor(const std::string& hand) { return hand == "three-finger" ? 120 : hand == "parallel-jaw" ? 800 : 400; }

struct Planned {
  io::GraspsFile file;
  std::string json_path;  // the file as `plan` wrote it
};

// The mug standing on the support plane z = 0, planned with `hand` (in process; cached for the
// whole test binary). The grasps file is
// written as `plan` writes it, in a folder that outlives the tests.
const Planned& plannedMug(const std::string& hand) {
  static std::map<std::string, Planned> cache;
  static const Scratch folder;  // removed when the test binary exits
  const std::string& dir = folder.path();
  auto it = cache.find(hand);
  if (it != cache.end()) return it->second;
  const planner::Hand h = planner::loadHand(hand);
  const geometry::TriangleMesh mesh = geometry::loadMesh(kMug);
  planner::PlanOptions options;
  options.max_candidates = budgetFor(hand);
  options.time_limit = 0;
  options.num_grasps = 5;
  options.min_pose_distance = 0.01;  // the spacing these tests were written with
  options.evaluator.support_plane = planner::parseSupportPlane("z=0");
  const planner::PlanResult result = planner::planGrasps(h, mesh, options);
  io::PlanInputs inputs;
  inputs.object_file = kMug;
  inputs.support_plane_from = "given: z=0";
  Planned p;
  p.file = io::fromPlan(h, options, result, inputs);
  p.json_path = dir + "/" + handLabel(hand) + ".json";
  writeText(p.json_path, io::toJson(p.file));
  return cache.emplace(hand, std::move(p)).first->second;
}

// The scene JSON of a page.
Json pageData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"graspsynth-data\">";
  const auto a = html.find(open);
  if (a == std::string::npos) throw std::runtime_error("no page data");
  const auto b = html.find("</script>", a);
  return Json::parse(html.substr(a + open.size(), b - a - open.size()));
}

std::vector<unsigned char> fromBase64(const std::string& text) {
  std::vector<unsigned char> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    int v;
    if (c >= 'A' && c <= 'Z') v = c - 'A';
    else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
    else if (c >= '0' && c <= '9') v = c - '0' + 52;
    else if (c == '+') v = 62;
    else if (c == '/') v = 63;
    else continue;  // '=' padding
    bits = (bits << 6) | static_cast<std::uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<unsigned char>((bits >> count) & 0xff));
    }
  }
  return out;
}

// A page mesh decoded as the page's script decodes it.
geometry::TriangleMesh decodeMesh(const Json& m) {
  const std::vector<unsigned char> p = fromBase64(m["positions"].get<std::string>());
  const std::vector<unsigned char> t = fromBase64(m["indices"].get<std::string>());
  const long n = m["vertex_count"].get<long>(), f = m["triangle_count"].get<long>();
  const int ib = m["index_bytes"].get<int>();
  geometry::TriangleMesh mesh;
  mesh.vertices.resize(3, n);
  mesh.triangles.resize(3, f);
  if (p.size() != static_cast<std::size_t>(6 * n) || t.size() != static_cast<std::size_t>(3 * ib * f))
    throw std::runtime_error("mesh byte counts do not match");
  for (long i = 0; i < 3 * n; ++i) {
    const int k = static_cast<int>(i % 3);
    const double q = p[2 * i] | (p[2 * i + 1] << 8);
    const double lo = m["min"][k].get<double>(), hi = m["max"][k].get<double>();
    mesh.vertices(k, i / 3) = lo + (hi - lo) * q / 65535.0;
  }
  for (long i = 0; i < 3 * f; ++i) {
    std::uint32_t v = 0;
    for (int b = 0; b < ib; ++b) v |= static_cast<std::uint32_t>(t[ib * i + b]) << (8 * b);
    mesh.triangles(static_cast<int>(i % 3), i / 3) = static_cast<int>(v);
  }
  return mesh;
}

Eigen::Isometry3d poseOf(const Json& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) X.matrix()(r, c) = p[4 * r + c].get<double>();
  return X;
}

Eigen::Vector3d vec3(const Json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

// Distance from p (shape frame) to a primitive shape's surface, 0 inside.
double primitiveDistance(const Json& s, const Eigen::Vector3d& p) {
  const std::string type = s["type"];
  if (type == "box") {
    const Eigen::Vector3d half = 0.5 * vec3(s["size"]);
    return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
  }
  const double r = s["radius"].get<double>();
  if (type == "sphere") return std::max(0.0, p.norm() - r);
  const double half = 0.5 * s["length"].get<double>();
  if (type == "capsule") {
    const Eigen::Vector3d axis(0, 0, std::clamp(p.z(), -half, half));
    return std::max(0.0, (p - axis).norm() - r);
  }
  // cylinder
  const double radial = std::max(0.0, std::hypot(p.x(), p.y()) - r), axial = std::max(0.0, std::abs(p.z()) - half);
  return std::hypot(radial, axial);
}

// Distance from a point (object frame) to link `l` of the hand as the page poses it.
double distanceToLink(const Json& page, const Json& link_poses, int l, const Eigen::Vector3d& p_object,
                      std::map<int, std::unique_ptr<geometry::ObjectProximity>>& proximities) {
  const Json& link = page["hand"]["links"][l];
  double best = std::numeric_limits<double>::infinity();
  const Eigen::Isometry3d X_object_link = poseOf(link_poses[l]);
  for (const Json& s : link["shapes"]) {
    const Eigen::Isometry3d X_object_shape = X_object_link * poseOf(s["pose"]);
    const Eigen::Vector3d p_shape = X_object_shape.inverse() * p_object;
    if (s.contains("mesh")) {
      const int k = s["mesh"].get<int>();
      auto& prox = proximities[k];
      if (!prox) prox = std::make_unique<geometry::ObjectProximity>(decodeMesh(page["meshes"][k]));
      Eigen::Isometry3d X_point = Eigen::Isometry3d::Identity();
      X_point.translation() = p_shape;
      best = std::min(best, std::max(0.0, prox->distance(geometry::Shape::sphere(1e-7), X_point).distance));
    } else {
      best = std::min(best, primitiveDistance(s, p_shape));
    }
  }
  return best;
}

// A wrench set of seeded random contacts on the unit sphere (outward normal = the point).
quality::WrenchSet randomWrenches(Rng& rng, int m, quality::ContactModel model, std::vector<quality::Contact>& contacts) {
  contacts.assign(m, {});
  for (auto& c : contacts) {
    Eigen::Vector3d v;
    do v = Eigen::Vector3d(rng.gaussian(), rng.gaussian(), rng.gaussian());
    while (v.norm() < 1e-6);
    c.point = v.normalized();
    c.normal = c.point;
    c.mu = rng.uniform(0.2, 1.0);
    c.model = model;
    c.torsional_friction = 0.02;
  }
  quality::WrenchOptions options;
  options.cone_edges = 8;
  options.torque_scale = 1.0;
  return quality::primitiveWrenches(contacts, options);
}

// Distance along unit u from the origin to the slice's boundary (the ray meets one triangle).
double rayToSlice(const viewer::ForceSlice& s, const Eigen::Vector3d& u) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& t : s.triangles) {
    const Eigen::Vector3d a = s.vertices.col(t[0]), b = s.vertices.col(t[1]), c = s.vertices.col(t[2]);
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double denom = n.dot(u);
    if (denom <= 1e-300) continue;
    const double d = n.dot(a) / denom;
    const Eigen::Vector3d x = d * u;
    // Inside the triangle (barycentric signs, with a little slack for rays through edges).
    const double tol = -1e-9 * n.norm();
    if ((b - a).cross(x - a).dot(n) >= tol && (c - b).cross(x - b).dot(n) >= tol &&
        (a - c).cross(x - c).dot(n) >= tol)
      best = std::min(best, d);
  }
  return best;
}

// PNG (8-bit RGB or RGBA, not interlaced: what chromium writes) to RGB pixels.
struct Image {
  int width = 0, height = 0;
  std::vector<std::array<unsigned char, 3>> rgb;
};

std::optional<Image> decodePng(const std::string& bytes, std::string& why) {
  const std::string signature = "\x89PNG\r\n\x1a\n";
  if (bytes.compare(0, 8, signature) != 0) {
    why = "not a PNG";
    return std::nullopt;
  }
  auto be32 = [&](std::size_t at) {
    return (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[at + 3]));
  };
  Image img;
  int channels = 0;
  std::string idat;
  for (std::size_t at = 8; at + 8 <= bytes.size();) {
    const std::uint32_t length = be32(at);
    const std::string type = bytes.substr(at + 4, 4);
    if (at + 12 + length > bytes.size()) break;
    const std::size_t data = at + 8;
    if (type == "IHDR") {
      img.width = static_cast<int>(be32(data));
      img.height = static_cast<int>(be32(data + 4));
      const int depth = static_cast<unsigned char>(bytes[data + 8]), color = static_cast<unsigned char>(bytes[data + 9]);
      const int interlace = static_cast<unsigned char>(bytes[data + 12]);
      channels = color == 2 ? 3 : color == 6 ? 4 : 0;
      if (depth != 8 || channels == 0 || interlace != 0) {
        why = "unsupported PNG (depth " + std::to_string(depth) + ", colour type " + std::to_string(color) + ")";
        return std::nullopt;
      }
    } else if (type == "IDAT") {
      idat.append(bytes, data, length);
    } else if (type == "IEND") {
      break;
    }
    at += 12 + length;
  }
  if (channels == 0 || img.width <= 0 || img.height <= 0) {
    why = "no IHDR";
    return std::nullopt;
  }
  const std::size_t stride = static_cast<std::size_t>(img.width) * channels;
  std::vector<unsigned char> raw((stride + 1) * img.height);
  uLongf size = raw.size();
  if (uncompress(raw.data(), &size, reinterpret_cast<const Bytef*>(idat.data()), idat.size()) != Z_OK ||
      size != raw.size()) {
    why = "bad zlib stream";
    return std::nullopt;
  }
  std::vector<unsigned char> cur(stride), prev(stride, 0);
  img.rgb.resize(static_cast<std::size_t>(img.width) * img.height);
  for (int y = 0; y < img.height; ++y) {
    const unsigned char* row = &raw[y * (stride + 1)];
    const int filter = row[0];
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= static_cast<std::size_t>(channels) ? cur[i - channels] : 0, b = prev[i],
                c = i >= static_cast<std::size_t>(channels) ? prev[i - channels] : 0;
      int pred = 0;
      switch (filter) {
        case 0: pred = 0; break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          pred = pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
          break;
        }
        default: why = "bad PNG filter"; return std::nullopt;
      }
      cur[i] = static_cast<unsigned char>(row[1 + i] + pred);
    }
    for (int x = 0; x < img.width; ++x)
      for (int k = 0; k < 3; ++k) img.rgb[static_cast<std::size_t>(y) * img.width + x][k] = cur[x * channels + k];
    std::swap(cur, prev);
  }
  return img;
}

// Pixels in [x0, x1) x [y0, y1) whose hue is within `tolerance` degrees of `hue`, saturated and
// bright enough to be a lit surface of that colour (shading keeps the hue of a colour lit by
// white light).
long countHue(const Image& img, double hue, double tolerance, int x0, int y0, int x1, int y1) {
  long n = 0;
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x) {
      const auto& p = img.rgb[static_cast<std::size_t>(y) * img.width + x];
      const double r = p[0] / 255.0, g = p[1] / 255.0, b = p[2] / 255.0;
      const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
      if (mx < 0.2 || d / mx < 0.25) continue;
      double h = mx == r ? 60 * std::fmod((g - b) / d + 6, 6) : mx == g ? 60 * ((b - r) / d + 2) : 60 * ((r - g) / d + 4);
      const double diff = std::abs(std::fmod(h - hue + 540, 360) - 180);
      if (diff <= tolerance) ++n;
    }
  return n;
}

double hueOf(std::uint32_t rgb) {
  const double r = ((rgb >> 16) & 255) / 255.0, g = ((rgb >> 8) & 255) / 255.0, b = (rgb & 255) / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b}), d = mx - mn;
  return mx == r ? 60 * std::fmod((g - b) / d + 6, 6) : mx == g ? 60 * ((b - r) / d + 2) : 60 * ((r - g) / d + 4);
}

// The page's fixed colours (viewer/web/viewer.js COLOR).
constexpr std::uint32_t kObjectColor = 0xd98c3a, kHandColor = 0x3a6fd8, kHighlightColor = 0xe0b020;

bool haveChromium() { return std::system("command -v chromium >/dev/null 2>&1") == 0; }

struct BrowserRun {
  int code = -1;
  std::string dom;
  std::optional<Image> screenshot;
  std::string why;  // PNG decoding problem
};

// Loads `page` in headless chromium (software WebGL), dumps the DOM after the page's scripts ran
// and takes a 1280 x 800 screenshot.
BrowserRun runBrowser(const std::string& page, const std::string& scratch, const std::string& fragment = "") {
  const std::string png = scratch + "/shot.png", dom = scratch + "/dom.html";
  std::error_code ec;
  fs::remove(png, ec);
  const std::string cmd =
      "timeout 120 chromium --headless=new --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
      "--use-angle=swiftshader --disable-background-networking --disable-component-update --disable-sync "
      "--no-first-run --user-data-dir=" + scratch + "/profile --virtual-time-budget=5000 "
      "--window-size=1280,800 --screenshot=" + png + " --dump-dom 'file://" + fs::absolute(page).string() +
      fragment + "' >" + dom + " 2>" + scratch + "/chromium.log";
  BrowserRun r;
  const int status = std::system(cmd.c_str());
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.dom = slurp(dom);
  r.screenshot = decodePng(slurp(png), r.why);
  return r;
}

// What the page's error hook recorded ("" when nothing).
// GRASPSYNTH_VIEWER_SCREENSHOTS=DIR keeps each browser test's screenshot as DIR/NAME (README's
// picture is made so).
void keepScreenshot(const std::string& png, const std::string& name) {
  const char* dir = std::getenv("GRASPSYNTH_VIEWER_SCREENSHOTS");
  if (!dir || !*dir) return;
  std::error_code ec;
  fs::copy_file(png, fs::path(dir) / name, fs::copy_options::overwrite_existing, ec);
}

std::string recordedErrors(const std::string& dom) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("<pre id=\"js-errors\"[^>]*>([^<]*)</pre>"))) return "(no js-errors element)";
  return m[1];
}

std::vector<int> graspRanks(const std::string& dom) {
  std::vector<int> ranks;
  const std::regex attr("data-grasp-rank=\"([0-9]+)\"");
  for (auto it = std::sregex_iterator(dom.begin(), dom.end(), attr); it != std::sregex_iterator(); ++it)
    ranks.push_back(std::stoi((*it)[1]));
  return ranks;
}

// The scene canvas's rectangle in CSS pixels (x, y, width, height), written by the page.
std::array<int, 4> canvasRect(const std::string& dom) {
  std::smatch m;
  if (!std::regex_search(dom, m, std::regex("data-rect=\"([0-9]+),([0-9]+),([0-9]+),([0-9]+)\""))) return {0, 0, 0, 0};
  return {std::stoi(m[1]), std::stoi(m[2]), std::stoi(m[3]), std::stoi(m[4])};
}


}  // namespace

// The slice's boundary along u is where the ray s (u, 0) leaves the 6-D GWS: quality's
// task_resistance with the task wrench (u, 0) (its own fast exact ray shooting, and the Qhull
// reference) must give the same distance, for point and soft contacts.
TEST(ForceSlice, BoundaryIsWhereTaskResistanceEnds) {
  Rng rng(12);
  int slices = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const auto model = trial % 2 ? quality::ContactModel::Soft : quality::ContactModel::Point;
    std::vector<quality::Contact> contacts;
    const quality::WrenchSet set = randomWrenches(rng, 3 + trial % 4, model, contacts);
    quality::QualityOptions fc;
    fc.metrics = quality::kForceClosure | quality::kEpsilonL1;
    const quality::QualityResult q = quality::evaluate(set, fc);
    const viewer::ForceSlice slice = viewer::forceSlice(set);
    ASSERT_EQ(slice.available, q.force_closure) << slice.note;
    if (!slice.available) continue;
    ++slices;
    // The epsilon ball lies inside the slice: every face plane is at least epsilon away.
    for (const auto& t : slice.triangles) {
      const Eigen::Vector3d a = slice.vertices.col(t[0]), b = slice.vertices.col(t[1]), c = slice.vertices.col(t[2]);
      const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
      EXPECT_GE(n.dot(a), q.epsilon_l1 * (1 - 1e-9)) << "face closer to the origin than epsilon_l1";
    }
    for (int k = 0; k < 6; ++k) {
      Eigen::Vector3d u(rng.gaussian(), rng.gaussian(), rng.gaussian());
      u.normalize();
      for (const auto method : {quality::Method::Fast, quality::Method::Qhull}) {
        quality::QualityOptions task;
        task.method = method;
        task.metrics = quality::kTaskResistance;
        Eigen::VectorXd w = Eigen::VectorXd::Zero(6);
        w.head<3>() = u;
        task.task_wrench = w;
        const double expected = quality::evaluate(set, task).task_resistance;
        EXPECT_NEAR(rayToSlice(slice, u), expected, 1e-6 * std::max(1.0, expected))
            << "trial " << trial << " direction " << u.transpose() << " method " << quality::toString(method);
      }
    }
  }
  EXPECT_GE(slices, 20);  // most random 3-5 contact grasps with mu >= 0.2 are force-closure
}

TEST(ForceSlice, NoSliceWithoutForceClosure) {
  // Two antipodal frictionless contacts: a flat wrench set.
  std::vector<quality::Contact> contacts(2);
  contacts[0].point = {1, 0, 0};
  contacts[0].normal = {1, 0, 0};
  contacts[1].point = {-1, 0, 0};
  contacts[1].normal = {-1, 0, 0};
  for (auto& c : contacts) c.model = quality::ContactModel::Frictionless;
  const viewer::ForceSlice flat = viewer::forceSlice(quality::primitiveWrenches(contacts, {}));
  EXPECT_FALSE(flat.available);
  EXPECT_NE(flat.note.find("not force-closure"), std::string::npos) << flat.note;
  // Three point contacts on one hemisphere: full rank, origin outside.
  std::vector<quality::Contact> one_side(3);
  one_side[0].point = {0, 0, 1};
  one_side[1].point = {0.3, 0, 0.95};
  one_side[2].point = {0, 0.3, 0.95};
  for (auto& c : one_side) c.normal = c.point;
  const viewer::ForceSlice outside = viewer::forceSlice(quality::primitiveWrenches(one_side, {}));
  EXPECT_FALSE(outside.available);
  EXPECT_NE(outside.note.find("not force-closure"), std::string::npos) << outside.note;
}

// The page data, read back as the page's script reads it: the object mesh within the 16-bit
// quantization step, the hand's contact links within the contact tolerance of every contact,
// the pre-grasp TCP backed off along the approach, shared link meshes stored once.
TEST(Page, DataReadBackMatchesThePlan) {
  for (const std::string& hand_name : pageHands()) {
    SCOPED_TRACE(hand_name);
    const Planned& planned = plannedMug(hand_name);
    ASSERT_FALSE(planned.file.grasps.empty());
    const planner::Hand hand = planner::loadHand(hand_name);
    const geometry::TriangleMesh mug = geometry::loadMesh(kMug);
    const Json page = pageData(viewer::graspsPage(planned.file, hand, mug));

    const geometry::TriangleMesh decoded = decodeMesh(page["meshes"][page["object"]["mesh"].get<int>()]);
    ASSERT_EQ(decoded.vertices.cols(), mug.vertices.cols());
    EXPECT_EQ(decoded.triangles, mug.triangles);
    const Eigen::Vector3d extent = mug.vertices.rowwise().maxCoeff() - mug.vertices.rowwise().minCoeff();
    for (int k = 0; k < 3; ++k)
      EXPECT_LE((decoded.vertices.row(k) - mug.vertices.row(k)).cwiseAbs().maxCoeff(), extent(k) / 65535 * 0.5 + 1e-12);

    ASSERT_EQ(page["grasps"].size(), planned.file.grasps.size());
    // Every contact lies within the contact tolerance of its link (+ the page's 1 um rounding).
    std::map<int, std::unique_ptr<geometry::ObjectProximity>> proximities;
    const double tolerance = planned.file.run.contact_tolerance + 2e-5;
    int contacts = 0, within = 0;
    for (std::size_t i = 0; i < planned.file.grasps.size(); ++i) {
      const io::GraspRecord& g = planned.file.grasps[i];
      const Json& pg = page["grasps"][i];
      EXPECT_EQ(pg["rank"].get<int>(), g.rank);
      for (const auto& c : g.contacts) {
        const int l = hand.linkIndex(c.link);
        ASSERT_GE(l, 0);
        const double d = distanceToLink(page, pg["links"], l, c.point, proximities);
        ++contacts;
        within += d <= tolerance;
        EXPECT_LE(d, tolerance)
            << "grasp " << g.rank << ": contact of " << c.link << " is not on that link as the page poses it";
      }
      const Eigen::Vector3d back = poseOf(pg["tcp"]).translation() - poseOf(pg["pregrasp_tcp"]).translation();
      EXPECT_NEAR((back - g.approach_distance * g.approach_direction).norm(), 0, 3e-6);
      EXPECT_TRUE(pg["wrench_space"]["available"].get<bool>()) << pg["wrench_space"].dump();
    }
    EXPECT_EQ(within, contacts);
    std::set<int> mesh_refs;
    int mesh_shapes = 0;
    for (const Json& link : page["hand"]["links"])
      for (const Json& s : link["shapes"])
        if (s.contains("mesh")) {
          mesh_refs.insert(s["mesh"].get<int>());
          ++mesh_shapes;
        }
    EXPECT_EQ(page["meshes"].size(), 1 + mesh_refs.size());
    if (hand_name == kFranka) {
      EXPECT_EQ(mesh_shapes, 3);      // hand, left finger, right finger
      EXPECT_EQ(mesh_refs.size(), 2u);  // the two fingers share finger.obj
    }
  }
}

// Scene obstacles: each stored as a page mesh with its pose.
viewer::PageOptions withObstacle() {
  viewer::PageOptions options;
  viewer::Obstacle box;
  box.name = "shelf wall";
  box.mesh = geometry::loadMesh(kSource + "/meshes/box.obj");
  box.X_object_obstacle.translation() = Eigen::Vector3d(0.0, 0.15, 0.05);
  box.X_object_obstacle.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  options.obstacles.push_back(box);
  return options;
}

TEST(Page, ObstaclesAreStoredAsMeshesWithTheirPose) {
  const Planned& planned = plannedMug("parallel-jaw");
  const viewer::PageOptions options = withObstacle();
  const Json page = pageData(viewer::graspsPage(planned.file, planner::loadHand("parallel-jaw"),
                                                geometry::loadMesh(kMug), options));
  ASSERT_EQ(page["obstacles"].size(), 1u);
  const Json& o = page["obstacles"][0];
  EXPECT_EQ(o["name"], "shelf wall");
  EXPECT_TRUE(poseOf(o["pose"]).isApprox(options.obstacles[0].X_object_obstacle, 1e-6));
  const geometry::TriangleMesh decoded = decodeMesh(page["meshes"][o["mesh"].get<int>()]);
  EXPECT_EQ(decoded.triangles, options.obstacles[0].mesh.triangles);
  EXPECT_TRUE(decoded.vertices.isApprox(options.obstacles[0].mesh.vertices, 1e-4));
}

TEST(Page, HandThatDoesNotMatchTheFileIsRejected) {
  const Planned& planned = plannedMug("parallel-jaw");
  const planner::Hand other = planner::loadHand("three-finger");
  try {
    viewer::graspsPage(planned.file, other, geometry::loadMesh(kMug));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "hand");
    EXPECT_NE(std::string(e.what()).find("left_finger_joint"), std::string::npos) << e.what();
  }
}

// hand.source and object.file: as given, then beside the grasps file, else an error naming the
// field and the paths tried; explicit replacements win.
TEST(Page, InputsAreFoundAsGivenOrBesideTheGraspsFile) {
  Scratch dir;
  io::GraspsFile file;
  file.hand.source = "hand 'three-finger'";
  file.object.file = "no_such_dir/obj.obj";
  fs::create_directories(dir / "no_such_dir");
  writeText(dir / "no_such_dir/obj.obj", "");
  io::GraspsInputs in;
  in.grasps_path = dir / "grasps.json";
  io::ResolvedInputs r = io::resolveInputs(file, in);
  EXPECT_EQ(r.hand, "three-finger");
  EXPECT_EQ(r.mesh, dir / "no_such_dir/obj.obj");

  file.hand.source = "configs/my_hand.json";
  try {
    io::resolveInputs(file, in);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "hand");
    EXPECT_NE(std::string(e.what()).find("'configs/my_hand.json'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dir / "configs/my_hand.json"), std::string::npos) << e.what();
  }
  in.hand = "parallel-jaw";
  EXPECT_EQ(io::resolveInputs(file, in).hand, "parallel-jaw");

  file.object.file = "gone.obj";
  try {
    io::resolveInputs(file, in);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "mesh");
    EXPECT_NE(std::string(e.what()).find("gone.obj"), std::string::npos) << e.what();
  }
  in.mesh = kMug;
  EXPECT_EQ(io::resolveInputs(file, in).mesh, kMug);
}

// `plan --view` and `view` on the file it wrote give the same page; relative paths in the file
// are found beside it.
TEST(ViewCli, PlanViewAndViewWriteTheSamePage) {
  Scratch dir;
  fs::copy_file(kMug, dir / "mug.obj");
  const CliResult plan = runGraspsynth("plan " + (dir / "mug.obj") +
                                           " --max-candidates 600 --time-limit 0 --num-grasps 4 --min-distance 0.01 --no-progress"
                                           " --support-plane z=-0.001 --out " + (dir / "g.json") + " --view " + (dir / "plan.html"),
                                       dir.path());
  ASSERT_EQ(plan.code, 0) << plan.err;
  const CliResult view = runGraspsynth("view " + (dir / "g.json") + " --out " + (dir / "view.html"), dir.path());
  ASSERT_EQ(view.code, 0) << view.err;
  EXPECT_EQ(view.err, "");
  const std::string a = slurp(dir / "plan.html"), b = slurp(dir / "view.html");
  EXPECT_GT(a.size(), 800000u);  // three.js is inlined
  EXPECT_TRUE(a == b) << "plan --view and view pages differ";
  // Self-contained: nothing is loaded from elsewhere.
  for (const char* external : {"<script src", "<link ", "<img ", "<iframe", "import("})
    EXPECT_EQ(a.find(external), std::string::npos) << external;
  const Json page = pageData(a);
  EXPECT_EQ(page["support_plane"]["text"], "given: z=-0.001");
  EXPECT_NEAR(page["support_plane"]["offset"].get<double>(), -0.001, 1e-12);
  EXPECT_EQ(page["grasps"].size(), 4u);
  EXPECT_EQ(page["obstacles"].size(), 0u);

  // The grasps file moved away from the mesh: relative object.file found beside the file.
  fs::create_directories(dir / "moved");
  std::string text = slurp(dir / "g.json");
  const std::string abs = "\"" + (dir / "mug.obj") + "\"";
  text.replace(text.find(abs), abs.size(), "\"mug_copy.obj\"");
  writeText(dir / "moved/g.json", text);
  fs::copy_file(kMug, dir / "moved/mug_copy.obj");
  const CliResult moved = runGraspsynth("view " + (dir / "moved/g.json") + " --out " + (dir / "moved.html"), dir.path());
  EXPECT_EQ(moved.code, 0) << moved.err;
}

// A plan with --scene (in cm, the mug in a stable pose: the scene is in its table frame): the
// grasps file records it, plan --view and view draw it at the same pose, the pose being the
// inverse of the stable pose's X_table_object; a lost scene file is bad input naming its field.
TEST(ViewCli, PlanSceneIsDrawnByPlanViewAndView) {
  Scratch dir;
  fs::copy_file(kMug, dir / "mug.obj");
  // A 1 cm cube 30 cm from the object (cm): it costs nothing, it is only drawn.
  writeText(dir / "cube.obj", "v 30 0 0\nv 31 0 0\nv 30 1 0\nv 31 1 0\nv 30 0 1\nv 31 0 1\nv 30 1 1\nv 31 1 1\n"
                               "f 1 3 4 2\nf 5 6 8 7\nf 1 2 6 5\nf 3 7 8 4\nf 1 5 7 3\nf 2 4 8 6\n");
  const CliResult plan = runGraspsynth("plan " + (dir / "mug.obj") +
                                           " --max-candidates 600 --time-limit 0 --num-grasps 2 --no-progress --stable-pose 2"
                                           " --scene " + (dir / "cube.obj") + " --scene-units cm --out " + (dir / "g.json") + " --view " +
                                           (dir / "plan.html"),
                                       dir.path());
  ASSERT_EQ(plan.code, 0) << plan.err;
  const CliResult view = runGraspsynth("view " + (dir / "g.json") + " --out " + (dir / "view.html"), dir.path());
  ASSERT_EQ(view.code, 0) << view.err;
  const std::string a = slurp(dir / "plan.html"), b = slurp(dir / "view.html");
  EXPECT_TRUE(a == b) << "plan --view and view pages differ";
  const io::GraspsFile file = io::loadGraspsFile(dir / "g.json");
  ASSERT_EQ(file.run.scene.size(), 1u);
  ASSERT_TRUE(file.run.stable_pose.has_value());
  const Json page = pageData(a);
  ASSERT_EQ(page["obstacles"].size(), 1u);
  const Json& o = page["obstacles"][0];
  EXPECT_EQ(o["name"], dir / "cube.obj");
  EXPECT_TRUE(poseOf(o["pose"]).isApprox(file.run.stable_pose->X_table_object.inverse(), 1e-6));
  const geometry::TriangleMesh cube = decodeMesh(page["meshes"][o["mesh"].get<int>()]);
  EXPECT_NEAR(cube.vertices.row(0).minCoeff(), 0.30, 1e-4);  // cm read as cm
  EXPECT_NEAR(cube.vertices.row(0).maxCoeff(), 0.31, 1e-4);
  fs::remove(dir / "cube.obj");
  const CliResult lost = runGraspsynth("view " + (dir / "g.json") + " --out " + (dir / "lost.html"), dir.path());
  EXPECT_EQ(lost.code, 2) << lost.err;
  EXPECT_NE(lost.err.find("run.scene[0].file"), std::string::npos) << lost.err;
  EXPECT_FALSE(fs::exists(dir / "lost.html"));
}

// Bad input: one line on stderr, exit 2, no page (and no temporary file) left behind.
TEST(ViewCli, BadInputIsOneLineAndNoPage) {
  Scratch dir;
  const Planned& planned = plannedMug("parallel-jaw");
  writeText(dir / "not_json.json", "solid mug\nfacet normal 0 0 1\n");
  writeText(dir / "object.json", "{\"contacts\": []}");
  std::string other = slurp(planned.json_path);
  other.replace(other.find("graspsynth.grasps/1"), 19, "graspsynth.grasps/9");
  writeText(dir / "other_schema.json", other);
  std::string lost = slurp(planned.json_path);
  lost.replace(lost.find("\"hand 'parallel-jaw'\""), 21, "\"hands/lost_hand.json\"");
  writeText(dir / "lost_hand.json", lost);
  writeText(dir / "broken_hand.json", "{\"name\": \"x\"}");
  const std::string out = dir / "page.html";
  struct Case {
    std::string args, expected;
  };
  const std::vector<Case> cases = {
      {"view " + (dir / "not_json.json") + " --out " + out, "malformed JSON"},
      {"view " + (dir / "object.json") + " --out " + out, "not a grasps file"},
      {"view " + (dir / "other_schema.json") + " --out " + out, "graspsynth.grasps/9"},
      {"view " + (dir / "no_such.json") + " --out " + out, "no_such.json"},
      {"view " + (dir / "lost_hand.json") + " --out " + out, "--hand: "},
      {"view " + (dir / "lost_hand.json") + " --hand " + (dir / "nope.json") + " --out " + out, "nope.json"},
      {"view " + (dir / "lost_hand.json") + " --hand " + (dir / "broken_hand.json") + " --out " + out, "broken_hand.json"},
      {"view " + planned.json_path + " --hand three-finger --out " + out, "--hand: "},
      {"view " + planned.json_path + " --mesh " + (dir / "none.obj") + " --out " + out, "none.obj"},
      {"view " + planned.json_path + " --out /dev/null/page.html", "/dev/null/page.html"},
      {"view-hand no-such-hand --out " + out, "no-such-hand"},
      {"view-hand " + (dir / "broken_hand.json") + " --out " + out, "broken_hand.json"},
      {"view-hand parallel-jaw --out /dev/null/hand.html", "/dev/null/hand.html"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.args);
    const CliResult r = runGraspsynth(c.args, dir.path());
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("graspsynth: error: ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(c.expected), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
    for (const auto& entry : fs::directory_iterator(dir.path()))
      EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

// The issue's size bound: the Franka hand (mesh links) with 10 grasps on a 16k-triangle YCB scan.
TEST(ViewCli, FrankaOnA16kScanStaysUnder10MB) {
  if (!fs::exists(kFrankaUrdf) || !fs::exists(kMustardScan)) GTEST_SKIP() << "shared Franka hand or mustard scan not present";
  if (sanitized()) GTEST_SKIP() << "planning the Franka hand on a 16k scan is slow under the sanitizers";
  Scratch dir;
  const CliResult r = runGraspsynth("plan " + kMustardScan + " --hand " + kFranka +
                                        " --max-candidates 400 --time-limit 0 --num-grasps 10 --no-progress --out " +
                                        (dir / "g.json") + " --view " + (dir / "page.html"),
                                    dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  const Json page = pageData(slurp(dir / "page.html"));
  ASSERT_EQ(page["grasps"].size(), 10u);
  EXPECT_GE(page["meshes"][page["object"]["mesh"].get<int>()]["triangle_count"].get<int>(), 15000);
  const auto size = fs::file_size(dir / "page.html");
  EXPECT_LE(size, 10u * 1000 * 1000);
  std::cout << "[ page size ] Franka, 10 grasps, mustard scan: " << size << " bytes\n";
}

// In a real browser, for the bundled mug with each hand: no JavaScript error, one element per
// grasp carrying its rank, and a screenshot in which the object's and the hand's colours both
// appear in the 3-D view.
TEST(Browser, GraspsPageOfEachHand) {
  if (!haveChromium()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium; scripts/setup.sh does): browser test skipped";
  if (sanitized()) GTEST_SKIP() << "browser tests run in the Release build only";
  for (const std::string& hand : pageHands()) {
    SCOPED_TRACE(hand);
    Scratch dir;
    const Planned& planned = plannedMug(hand);
    const CliResult view = runGraspsynth("view " + planned.json_path + " --out " + (dir / "page.html"), dir.path());
    ASSERT_EQ(view.code, 0) << view.err;
    const BrowserRun run = runBrowser(dir / "page.html", dir.path());
    ASSERT_EQ(run.code, 0) << slurp(dir / "chromium.log");
    EXPECT_EQ(recordedErrors(run.dom), "");
    EXPECT_NE(run.dom.find("data-viewer-ready=\"1\""), std::string::npos) << "the page's script did not finish";
    std::vector<int> expected;
    for (const auto& g : planned.file.grasps) expected.push_back(g.rank);
    EXPECT_EQ(graspRanks(run.dom), expected);
    ASSERT_TRUE(run.screenshot) << run.why;
    keepScreenshot(dir / "shot.png", "view_" + handLabel(hand) + ".png");
    const auto rect = canvasRect(run.dom);
    ASSERT_GT(rect[2], 100);
    const Image& img = *run.screenshot;
    const int x0 = rect[0], y0 = rect[1], x1 = rect[0] + rect[2], y1 = img.height;
    const long object = countHue(img, hueOf(kObjectColor), 8, x0, y0, x1, y1);
    const long hand_pixels = countHue(img, hueOf(kHandColor), 8, x0, y0, x1, y1);
    EXPECT_GT(object, 2000) << "object colour missing from the 3-D view";
    EXPECT_GT(hand_pixels, 2000) << "hand colour missing from the 3-D view";
  }
}

// The hand page of each hand: no error, one row per link, hand and contact-link colours drawn;
// opened at the closed end of the slider (#step=) too.
TEST(Browser, HandPageOfEachHand) {
  if (!haveChromium()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium; scripts/setup.sh does): browser test skipped";
  if (sanitized()) GTEST_SKIP() << "browser tests run in the Release build only";
  for (const std::string& hand : pageHands()) {
    SCOPED_TRACE(hand);
    Scratch dir;
    const CliResult view = runGraspsynth("view-hand " + hand + " --out " + (dir / "hand.html"), dir.path());
    ASSERT_EQ(view.code, 0) << view.err;
    const Json page = pageData(slurp(dir / "hand.html"));
    const int steps = static_cast<int>(page["steps"].size());
    const BrowserRun run = runBrowser(dir / "hand.html", dir.path(), "#step=" + std::to_string(steps - 1));
    ASSERT_EQ(run.code, 0) << slurp(dir / "chromium.log");
    EXPECT_EQ(recordedErrors(run.dom), "");
    EXPECT_NE(run.dom.find("data-viewer-ready=\"1\""), std::string::npos);
    const std::regex row("data-link-name=\"");
    EXPECT_EQ(static_cast<std::size_t>(std::distance(std::sregex_iterator(run.dom.begin(), run.dom.end(), row), std::sregex_iterator())),
              page["hand"]["links"].size());
    EXPECT_NE(run.dom.find("id=\"close-slider\""), std::string::npos);
    ASSERT_TRUE(run.screenshot) << run.why;
    keepScreenshot(dir / "shot.png", "view_hand_" + handLabel(hand) + ".png");
    const auto rect = canvasRect(run.dom);
    const Image& img = *run.screenshot;
    EXPECT_GT(countHue(img, hueOf(kHandColor), 8, rect[0], rect[1], rect[0] + rect[2], img.height), 2000);
    EXPECT_GT(countHue(img, hueOf(kHighlightColor), 8, rect[0], rect[1], rect[0] + rect[2], img.height), 1000)
        << "contact links are not highlighted";
  }
}

// A page with a scene obstacle loads without error, starts at the address's grasp, and the
// arrow keys, End and a click on a row select grasps (a script appended to the page presses them
// and writes what was selected into the DOM).
TEST(Browser, ObstacleStartStateKeysAndClicks) {
  if (!haveChromium()) GTEST_SKIP() << "chromium is not installed (apt-get install chromium; scripts/setup.sh does): browser test skipped";
  if (sanitized()) GTEST_SKIP() << "browser tests run in the Release build only";
  Scratch dir;
  const Planned& planned = plannedMug("parallel-jaw");
  ASSERT_EQ(planned.file.grasps.size(), 5u);
  std::string page = viewer::graspsPage(planned.file, planner::loadHand("parallel-jaw"), geometry::loadMesh(kMug),
                                        withObstacle());
  const std::string presses = R"(<script>
(function () {
  const selected = () => document.querySelector('tr.selected').getAttribute('data-grasp-rank');
  const key = (k) => window.dispatchEvent(new KeyboardEvent('keydown', { key: k }));
  const seen = [selected()];
  key('ArrowDown'); seen.push(selected());
  key('End'); seen.push(selected());
  key('ArrowRight'); seen.push(selected());
  document.querySelector('tr[data-grasp-rank="1"]').click(); seen.push(selected());
  key('ArrowUp'); seen.push(selected());
  document.getElementById('reset-view').click();
  document.body.setAttribute('data-selected-sequence', seen.join(','));
})();
</script>
</body>)";
  page.replace(page.rfind("</body>"), 7, presses);
  writeText(dir / "page.html", page);
  const BrowserRun run = runBrowser(dir / "page.html", dir.path(), "#grasp=2&pregrasp=1");
  ASSERT_EQ(run.code, 0) << slurp(dir / "chromium.log");
  keepScreenshot(dir / "shot.png", "view_obstacle.png");
  EXPECT_EQ(recordedErrors(run.dom), "");
  EXPECT_NE(run.dom.find("data-viewer-ready=\"1\""), std::string::npos);
  EXPECT_NE(run.dom.find("data-selected-sequence=\"2,3,5,5,1,1\""), std::string::npos)
      << "start #grasp=2, ArrowDown, End, ArrowRight (past the last), click row 1, ArrowUp (before the first)";
}
