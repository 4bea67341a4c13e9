// Planner throughput and latency on the shared YCB meshes (../shared/meshes/ycb-like beside the
// source dir; the binary prints a message and exits 0 when that folder is absent).
//
// 1. rate/<hand>/<object>/threads:<T>/rep:<R>: planGrasps on the ~15.7k-triangle scans
//    (textured_simple_reoriented.obj of 006_mustard_bottle, 005_tomato_soup_can,
//    035_power_drill) with time_limit 0, a fixed candidate budget (parallel-jaw 20000,
//    three-finger 256, the Franka hand the jaw's or --franka-candidates (its meshes throughout a
//    tenth of that), Allegro and the linkage gripper
//    (examples/hands/linkage_gripper.json, in the repository) 256), num_grasps 10, seed 1, every case
//    ranked by `plan`'s default metric (gravity_resistance; --metric). Rate = candidates_evaluated / search_time_s
//    (setup: mass properties, BVHs, surface pool and OMPL space, is left out and reported apart).
//    The three-finger hand closes three revolute fingers by conservative advancement, about
//    5,500-6,900 candidates/s (one thread) on these scans (README "Planner benchmarks"): its default budget
//    is 8 batches, all in the first round (rounds after the first refine near the best grasps,
//    whose candidates close more often and run slower); `--candidates 20000,4000` measures that.
//    Rep by rep over all the cases; within a rep object by object, threads 1 and 2 in turn, and
//    the hands one after the other for each (registration order, so a load spike on this shared
//    machine hits one rep of the cases it overlaps, and the runs compared when a hand's rate is
//    taken against the jaw's, rep by rep, are seconds apart); Google Benchmark reports wall time
//    (UseRealTime) and process CPU time (all threads) of each call. For one seed the output does
//    not depend on the thread count, and the table checks it ("same").
// 2. first_fc/<hand>/<set>/<object>: wall time from the call to the first force-closure
//    candidate (PlanResult::first_force_closure_s, setup included), one thread, seed 1, for both
//    hands over the 17 objects with the mesh `graspsynth bench --meshes <ycb-like>` picks
//    (bench::collectMeshes(dir, "m,025_mug=cm"): collision_vhacd.obj, ...; set "collector") and
//    over the textured_simple_reoriented.obj scans where an object has one (set "scan"). The
//    budget grows 64 -> 512 -> 5000 candidates (5000: the `plan` default) until a force-closure
//    candidate appears: the search is deterministic per candidate index, so the first one found
//    and its time do not depend on the budget. Objects without one within 5000 are counted and
//    left out of the median.
//
// 3. checks/<variant>/<object>/rep:<R>: the cost of the table and of a scene. End to end:
//    planGrasps (parallel jaw, 5000 candidates, 1 thread, seed 1) on the mustard bottle and soup
//    can scans with no plane ("free"), the default table ("table"), and the table plus a scene
//    of three boxes ("scene": a wall 3 cm beside the object, a shelf board 8 cm above it, a 10 cm
//    cube 4 cm away on the other side), interleaved per rep; the candidate mix changes with the
//    checks (the plane and the scene reject poses early), so cand/s is the net effect. And the
//    checks alone: GraspEvaluator::hit of the open hand at the same 2048 poses near the surface
//    (a pool point approached along its inward normal, random roll and standoff) against the
//    object only, + the table, + the table and the scene (per call, the fastest of 5 passes,
//    median over reps).
// 4. robust/<hand>/<object>: the robust trials of the output grasps (PlanResult::robust_time_s:
//    25 perturbed trials per grasp, each a re-placed, re-closed, re-scored candidate) after a
//    plan of the rate objects' scans (parallel-jaw 5000 candidates, three-finger 256), one
//    thread; cost per grasp and per trial against the candidate cost of the same search.
//
// After the run: per object and hand the median cand/s at 1 and 2 threads and their ratio, a mesh
// hand's share of the jaw's (the ratio of the medians, and the median of the per-rep ratios), and
// per hand and mesh set the median time to the first force-closure grasp over objects.
//
//   build/bin/bench_planner                         everything (~2.5 min on 2 idle cores)
//   build/bin/bench_planner --quick                 smoke run: 2 reps, budgets 5000/64, cap 512
//   build/bin/bench_planner --reps 9 --candidates 20000,4000
//   build/bin/bench_planner --franka-candidates 2000    the Franka hand at a tenth of the jaw's budget
//   build/bin/bench_planner --benchmark_filter=rate/parallel-jaw   (any Google Benchmark flag)
//   build/bin/bench_planner --metric epsilon_l1     rank (and so score every candidate) by another
//                                                   metric than `plan`'s default, gravity_resistance
#include "graspsynth/bench/mesh_set.hpp"
#include "graspsynth/bench/summary.hpp"
#include "graspsynth/core/frames.hpp"
#include "graspsynth/core/random.hpp"
#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/primitives.hpp"
#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/geometry/sampling.hpp"
#include "graspsynth/planner/grasp.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/hand_loader.hpp"
#include "graspsynth/planner/plan_settings.hpp"
#include "graspsynth/planner/planner.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <sys/resource.h>

namespace fs = std::filesystem;
namespace g = graspsynth::geometry;
namespace gp = graspsynth::planner;
namespace gb = graspsynth::bench;

namespace {

struct Settings {
  int reps = 5;
  long jaw_candidates = 20000;    // parallel-jaw rate budget
  long other_candidates = 256;    // three-finger rate budget (the first round alone; see the comment at the top)
  long franka_candidates = 0;     // Franka rate budget; 0: the jaw's (the goal compares the two at one budget)
  std::vector<long> first_budgets = {64, 512, 5000};
  long check_candidates = 5000;   // checks/ budget
  std::string metric = gp::PlanSettings{}.metric;  // the ranking metric: `plan`'s default
};
Settings settings;

// PlanOptions' defaults with the ranking metric of the run (the library's default is epsilon_l1;
// `plan` and the Python module rank by gravity_resistance).
gp::PlanOptions planOptions() {
  gp::PlanOptions o;
  gp::setScoreMetric(o, settings.metric);
  return o;
}

const std::vector<std::string> kHands = {"parallel-jaw", "three-finger"};
// URDF hands, by benchmark name: the config (source-relative) and the ../shared/hands folder it
// needs. Mesh hands run as configured (hull proxies of the mesh links in the search) and, on the
// first rate object, with "collision_proxy": "none" (NAME-mesh: the meshes throughout, the
// reference of the same run); a hand in the repository (no shared folder: the linkage gripper,
// boxes) has no mesh links, so no reference.
struct ConfigHand {
  std::string name, config, shared_folder;
};
const std::vector<ConfigHand> kConfigHands = {
    {"franka", "tests/hands/franka_hand.json", "franka_panda_hand"},
    {"allegro", "tests/hands/allegro_hand.json", "allegro_hand"},
    {"linkage", "examples/hands/linkage_gripper.json", ""}};
const std::vector<std::string> kMeshHands = [] {
  std::vector<std::string> names;
  for (const ConfigHand& h : kConfigHands) names.push_back(h.name);
  return names;
}();
constexpr const char* kMeshReference = "-mesh";
const std::vector<std::string> kRateObjects = {"006_mustard_bottle", "005_tomato_soup_can",
                                               "035_power_drill"};
constexpr const char* kScan = "textured_simple_reoriented.obj";
constexpr std::uint64_t kSeed = 1;

std::string ycbRoot() { return std::string(GRASPSYNTH_SOURCE_DIR) + "/../shared/meshes/ycb-like"; }

bool isMeshHand(const std::string& name) { return name != "parallel-jaw" && name != "three-finger"; }
// The table entry of NAME or NAME-mesh.
const ConfigHand& configHand(const std::string& name) {
  const std::string base = name.substr(0, name.find('-'));
  for (const ConfigHand& h : kConfigHands)
    if (h.name == base) return h;
  throw std::invalid_argument("bench_planner: no hand " + name);
}
std::string meshHandConfig(const std::string& name) {
  return std::string(GRASPSYNTH_SOURCE_DIR) + "/" + configHand(name).config;
}
bool hasMeshReference(const std::string& name) { return !configHand(name).shared_folder.empty(); }
bool meshHandPresent(const std::string& name) {
  if (!isMeshHand(name) || !hasMeshReference(name)) return true;
  return fs::exists(std::string(GRASPSYNTH_SOURCE_DIR) + "/../shared/hands/" + configHand(name).shared_folder);
}

// A built-in hand by name; a kConfigHands name: its config; NAME-mesh: the same
// with collision_proxy "none".
const gp::Hand& hand(const std::string& name) {
  static std::map<std::string, gp::Hand> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  if (!isMeshHand(name)) return cache.emplace(name, gp::loadHand(name)).first->second;
  const std::string path = meshHandConfig(name);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string dir = fs::path(path).parent_path().string();
  std::string urdf;
  std::map<std::string, std::string> packages;
  gp::HandConfig config = gp::parseHandConfig(text.str(), dir, path, urdf, packages);
  if (name.find(kMeshReference) != std::string::npos) config.collision_proxy = gp::CollisionProxy::None;
  return cache.emplace(name, gp::loadHandFromUrdf(urdf, config, packages, dir, path)).first->second;
}

// Rate budgets: the jaw's, the same (or --franka-candidates) for the Franka hand and a tenth of
// that for its meshes throughout, the three-finger budget otherwise.
long rateBudget(const std::string& hand_name) {
  if (hand_name == "parallel-jaw") return settings.jaw_candidates;
  if (hand_name.rfind("franka", 0) != 0) return settings.other_candidates;
  const long budget = settings.franka_candidates > 0 ? settings.franka_candidates : settings.jaw_candidates;
  // The meshes throughout (the proxies' reference) run ~30x slower: a tenth of the budget.
  return hand_name.find(kMeshReference) != std::string::npos ? std::max(1L, budget / 10) : budget;
}

const g::TriangleMesh& mesh(const std::string& path, g::Units units) {
  static std::map<std::string, g::TriangleMesh> cache;
  auto it = cache.find(path);
  if (it == cache.end()) {
    g::LoadOptions lo;
    lo.units = units;
    it = cache.emplace(path, g::loadMesh(path, lo)).first;
  }
  return it->second;
}

double cpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// 1-minute load average (getloadavg), -1 when unavailable: context for the 2-thread numbers.
double loadAverage() {
  double l[1] = {-1.0};
  return getloadavg(l, 1) == 1 ? l[0] : -1.0;
}
double load_at_start = -1.0;

double median(std::vector<double> v) { return gb::quantile(std::move(v), 0.5); }

// ---- 1. candidates per second, 1 vs 2 threads ------------------------------------------------

struct RateSample {
  double rate = 0, setup_s = 0, cpu_s = 0, wall_s = 0;
  long candidates = 0, force_closure = 0;
  double best_score = 0;
  int rep = 0;
};
// (object, hand) -> threads -> samples, in order of first appearance.
std::vector<std::pair<std::string, std::string>> rate_order;
std::map<std::pair<std::string, std::string>, std::map<int, std::vector<RateSample>>> rate_samples;

void registerRate(const std::string& object, const std::string& hand_name, int threads, int rep) {
  const std::string path = ycbRoot() + "/" + object + "/" + kScan;
  const std::string name =
      "rate/" + hand_name + "/" + object + "/threads:" + std::to_string(threads) + "/rep:" + std::to_string(rep);
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
    const gp::Hand& h = hand(hand_name);
    const g::TriangleMesh& m = mesh(path, g::Units::M);
    gp::PlanOptions o = planOptions();
    o.time_limit = 0;
    o.max_candidates = rateBudget(hand_name);
    o.num_grasps = 10;
    o.threads = threads;
    o.seed = kSeed;
    for (auto _ : state) {
      const auto w0 = std::chrono::steady_clock::now();
      const double c0 = cpuSeconds();
      const gp::PlanResult r = gp::planGrasps(h, m, o);
      RateSample s;
      s.cpu_s = cpuSeconds() - c0;
      s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
      s.rate = static_cast<double>(r.candidates_evaluated) / r.search_time_s;
      s.setup_s = r.setup_time_s;
      s.candidates = r.candidates_evaluated;
      s.force_closure = r.force_closure_count;
      s.best_score = r.grasps.empty() ? 0.0 : r.grasps.front().score;
      s.rep = rep;
      state.counters["cand"] = static_cast<double>(s.candidates);
      state.counters["cand_per_s"] = s.rate;
      state.counters["per_core"] = s.rate / threads;
      state.counters["setup_s"] = s.setup_s;
      state.counters["search_s"] = r.search_time_s;
      state.counters["fc"] = static_cast<double>(s.force_closure);
      const auto key = std::make_pair(object, hand_name);
      if (!rate_samples.count(key)) rate_order.push_back(key);
      rate_samples[key][threads].push_back(s);
    }
  })
      ->Iterations(1)
      ->UseRealTime()
      ->MeasureProcessCPUTime()
      ->Unit(benchmark::kMillisecond);
}

// ---- 2. time to the first force-closure grasp ------------------------------------------------

struct FirstSample {
  std::string object;
  double first_s = -1;  // < 0: none within the largest budget
  long budget = 0;      // budget of the run that found it (or the largest)
};
std::vector<std::pair<std::string, std::string>> first_order;  // (hand, set)
std::map<std::pair<std::string, std::string>, std::vector<FirstSample>> first_samples;

void registerFirst(const gb::BenchMesh& bm, const std::string& set, const std::string& hand_name) {
  const std::string name = "first_fc/" + hand_name + "/" + set + "/" + bm.name;
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
    const gp::Hand& h = hand(hand_name);
    const g::TriangleMesh& m = mesh(bm.path, bm.units);
    gp::PlanOptions o = planOptions();
    o.time_limit = 0;
    o.num_grasps = 10;
    o.threads = 1;
    o.seed = kSeed;
    for (auto _ : state) {
      FirstSample s;
      s.object = bm.name;
      for (long budget : settings.first_budgets) {
        o.max_candidates = budget;
        s.budget = budget;
        const gp::PlanResult r = gp::planGrasps(h, m, o);
        if (r.first_force_closure_s >= 0) {
          s.first_s = r.first_force_closure_s;
          break;
        }
      }
      state.counters["found"] = s.first_s >= 0 ? 1 : 0;
      state.counters["first_fc_s"] = std::max(0.0, s.first_s);
      state.counters["budget"] = static_cast<double>(s.budget);
      if (s.first_s < 0) state.SetLabel("no force-closure candidate within " + std::to_string(s.budget));
      const auto key = std::make_pair(hand_name, set);
      if (!first_samples.count(key)) first_order.push_back(key);
      first_samples[key].push_back(s);
    }
  })
      ->Iterations(1)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

// ---- 3. the cost of the table and of a scene --------------------------------------------------

const std::vector<std::string> kCheckObjects = {"006_mustard_bottle", "005_tomato_soup_can"};
const std::vector<std::string> kCheckVariants = {"free", "table", "scene"};

// A wall 3 cm beside the object (+x), a shelf board 8 cm above it, a 10 cm cube 4 cm away (-x).
std::vector<g::TriangleMesh> sceneAround(const g::TriangleMesh& object) {
  const auto [lo, hi] = g::boundingBox(object);
  auto box = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return g::transformed(g::makeBox(b - a), Eigen::Isometry3d(Eigen::Translation3d(0.5 * (a + b))));
  };
  const Eigen::Vector3d c = 0.5 * (lo + hi);
  return {box({hi.x() + 0.03, c.y() - 0.3, lo.z()}, {hi.x() + 0.05, c.y() + 0.3, hi.z() + 0.2}),
          box({c.x() - 0.3, c.y() - 0.3, hi.z() + 0.08}, {c.x() + 0.3, c.y() + 0.3, hi.z() + 0.1}),
          box({lo.x() - 0.14, c.y() - 0.05, lo.z()}, {lo.x() - 0.04, c.y() + 0.05, lo.z() + 0.1})};
}

struct CheckSample {
  double rate = 0, collision_us = 0, closing_us = 0, hit_us = 0;
  long force_closure = 0, grasps = 0;
};
std::map<std::pair<std::string, std::string>, std::vector<CheckSample>> check_samples;  // (object, variant)

void registerChecks(const std::string& object, const std::string& variant, int rep) {
  const std::string path = ycbRoot() + "/" + object + "/" + kScan;
  const std::string name = "checks/" + variant + "/" + object + "/rep:" + std::to_string(rep);
  benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& state) {
    const gp::Hand& h = hand("parallel-jaw");
    const g::TriangleMesh& m = mesh(path, g::Units::M);
    gp::PlanOptions o = planOptions();
    o.time_limit = 0;
    o.max_candidates = settings.check_candidates;
    o.seed = kSeed;
    if (variant == "free") o.table_up.reset();
    if (variant == "scene") o.obstacles = sceneAround(m);
    // The checks alone, on fixed open-hand poses near the surface.
    const g::ObjectProximity object_bvh(m);
    const g::MassProperties mp = g::computeMassProperties(m);
    std::optional<g::ObjectProximity> scene;
    if (variant == "scene") scene.emplace(g::concatenate(o.obstacles));
    gp::EvaluatorOptions eo;
    if (variant != "free") eo.support_plane = gp::planeBelow(m, Eigen::Vector3d::UnitZ());
    const gp::GraspEvaluator evaluator(h, object_bvh, mp.center_of_mass, mp.max_radius, eo, scene ? &*scene : nullptr);
    g::SamplingOptions so;
    so.count = 2048;
    so.seed = 7;
    const g::SurfaceSamples pool = g::sampleSurface(m, so);
    std::vector<Eigen::Isometry3d> poses;
    graspsynth::Rng rng(9);
    for (Eigen::Index i = 0; i < pool.points.cols(); ++i) {
      const Eigen::Vector3d a = -pool.normals.col(i);
      const Eigen::Matrix3d F = graspsynth::tangentFrame(a);
      const double roll = rng.uniform(0, 2 * M_PI);
      Eigen::Matrix3d R;
      R.col(2) = a;
      R.col(1) = std::cos(roll) * F.col(0) + std::sin(roll) * F.col(1);
      R.col(0) = R.col(1).cross(R.col(2));
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = R;
      X.translation() = pool.points.col(i) - rng.uniform(-0.03, 0.01) * a;
      poses.push_back(X);
    }
    const Eigen::VectorXd open = h.openJoints();
    for (auto _ : state) {
      const gp::PlanResult r = gp::planGrasps(h, m, o);
      CheckSample s;
      s.rate = static_cast<double>(r.candidates_evaluated) / r.search_time_s;
      s.collision_us = 1e6 * r.phase_times.collision_s / static_cast<double>(r.candidates_evaluated);
      s.closing_us = 1e6 * r.phase_times.closing_s / static_cast<double>(r.candidates_evaluated);
      s.force_closure = r.force_closure_count;
      s.grasps = static_cast<long>(r.grasps.size());
      // The fastest of 5 passes over the poses: other load on the machine only slows passes down.
      int hits = 0;
      s.hit_us = 1e300;
      for (int pass = 0; pass < 5; ++pass) {
        const auto t0 = std::chrono::steady_clock::now();
        for (const Eigen::Isometry3d& X : poses) hits += evaluator.hit(X, open) != gp::GraspEvaluator::Hit::None;
        s.hit_us = std::min(s.hit_us, 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() /
                                          static_cast<double>(poses.size()));
      }
      benchmark::DoNotOptimize(hits);
      state.counters["cand_per_s"] = s.rate;
      state.counters["hit_us"] = s.hit_us;
      state.counters["fc"] = static_cast<double>(s.force_closure);
      check_samples[{object, variant}].push_back(s);
    }
  })
      ->Iterations(1)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

// ---- 4. cost of the robust trials ---------------------------------------------------------------

struct RobustSample {
  std::string object, hand;
  double robust_s = 0, search_s = 0;
  long grasps = 0, trials = 0, candidates = 0;
};
std::vector<RobustSample> robust_samples;

void registerRobust(const std::string& object, const std::string& hand_name) {
  const std::string path = ycbRoot() + "/" + object + "/" + kScan;
  benchmark::RegisterBenchmark(("robust/" + hand_name + "/" + object).c_str(), [=](benchmark::State& state) {
    const gp::Hand& h = hand(hand_name);
    const g::TriangleMesh& m = mesh(path, g::Units::M);
    gp::PlanOptions o = planOptions();
    o.time_limit = 0;
    o.max_candidates = hand_name == "parallel-jaw" ? 5000 : settings.other_candidates;
    o.seed = kSeed;
    for (auto _ : state) {
      const gp::PlanResult r = gp::planGrasps(h, m, o);
      RobustSample s{object, hand_name, r.robust_time_s, r.search_time_s, static_cast<long>(r.grasps.size()),
                     static_cast<long>(r.grasps.size()) * o.robust_samples, r.candidates_evaluated};
      state.counters["robust_s"] = s.robust_s;
      state.counters["ms_per_grasp"] = s.grasps ? 1e3 * s.robust_s / s.grasps : 0;
      robust_samples.push_back(s);
    }
  })
      ->Iterations(1)
      ->UseRealTime()
      ->Unit(benchmark::kMillisecond);
}

void registerAll() {
  for (int rep = 0; rep < settings.reps; ++rep)
    for (const std::string& object : kCheckObjects) {
      if (!fs::exists(ycbRoot() + "/" + object + "/" + kScan)) continue;
      for (const std::string& variant : kCheckVariants) registerChecks(object, variant, rep);
    }
  for (const std::string& hn : kHands)
    for (const std::string& object : kRateObjects)
      if (fs::exists(ycbRoot() + "/" + object + "/" + kScan)) registerRobust(object, hn);
  std::vector<std::pair<std::string, std::string>> rates;  // (hand, object)
  for (const std::string& hn : kHands)
    for (const std::string& object : kRateObjects) rates.push_back({hn, object});
  for (const std::string& hn : kMeshHands) {
    if (!meshHandPresent(hn)) {
      std::fprintf(stderr, "bench_planner: %s (../shared/hands) missing, skipped\n", meshHandConfig(hn).c_str());
      continue;
    }
    for (const std::string& object : kRateObjects) rates.push_back({hn, object});
    if (hasMeshReference(hn)) rates.push_back({hn + kMeshReference, kRateObjects.front()});
  }
  // Rep by rep over all the cases; within a rep object by object, 1 and 2 threads in turn, and
  // for each the hands one after the other: a load spike on this shared machine falls on one rep
  // of the cases it overlaps, not on all the reps of one hand, and the runs a ratio between hands
  // pairs (the Franka hand's share of the jaw's rate, per rep) are seconds apart, not minutes.
  std::vector<std::pair<std::string, std::string>> present;
  for (const auto& [hn, object] : rates) {
    if (fs::exists(ycbRoot() + "/" + object + "/" + kScan))
      present.push_back({hn, object});
    else
      std::fprintf(stderr, "bench_planner: %s/%s/%s missing, skipped\n", ycbRoot().c_str(), object.c_str(), kScan);
  }
  std::vector<std::string> objects;  // in the order they first appear
  for (const auto& entry : present)
    if (std::find(objects.begin(), objects.end(), entry.second) == objects.end()) objects.push_back(entry.second);
  for (int rep = 0; rep < settings.reps; ++rep)
    for (const std::string& object : objects)
      for (int threads : {1, 2})
        for (const auto& [hn, o] : present)
          if (o == object) registerRate(object, hn, threads, rep);
  const std::vector<gb::BenchMesh> collected = gb::collectMeshes(ycbRoot(), "m,025_mug=cm");
  std::vector<gb::BenchMesh> scans;
  for (const auto& bm : collected) {
    const std::string p = ycbRoot() + "/" + bm.name + "/" + kScan;
    if (fs::exists(p)) scans.push_back({bm.name, p, g::Units::M});
  }
  for (const std::string& hn : kHands) {
    for (const auto& bm : collected) registerFirst(bm, "collector", hn);
    for (const auto& bm : scans) registerFirst(bm, "scan", hn);
  }
  for (const std::string& hn : kMeshHands)
    if (meshHandPresent(hn))
      for (const auto& bm : scans) registerFirst(bm, "scan", hn);
}

void printSummary() {
  std::printf("\nbench_planner: %d cores, 1-min load average %.2f at start, %.2f at the end\n",
              static_cast<int>(std::thread::hardware_concurrency()), load_at_start, loadAverage());
  // One process runs every case: its peak is that of the largest (no case precomputes a field;
  // an object's own tree is ~250 B per triangle).
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0)
    std::printf("Peak RSS of this run (all cases, one process): %.1f MiB\n", usage.ru_maxrss / 1024.0);
  if (!rate_order.empty()) {
    std::printf("Candidates per second (median over reps; search phase, wall; seed %llu; ranked by %s; rep by rep over the cases, 1 and 2 threads in turn)\n",
                static_cast<unsigned long long>(kSeed), settings.metric.c_str());
    std::printf("%-20s %-13s %6s %5s %8s %10s %10s %6s %6s %8s %8s %8s %8s %8s %8s %9s %5s\n", "object (scan)", "hand", "cands",
                "reps", "setup s", "cand/s 1T", "cand/s 2T", "2T/1T", "fc", "fc/s 1T", "fc/s 2T", "wall 1T", "wall 2T",
                "CPU 1T", "CPU 2T", "CPU/wall2", "same");
    for (const auto& key : rate_order) {
      auto& by_threads = rate_samples[key];
      const auto& s1 = by_threads[1];
      const auto& s2 = by_threads[2];
      auto med = [](const std::vector<RateSample>& v, double RateSample::*f) {
        std::vector<double> x;
        for (const auto& s : v) x.push_back(s.*f);
        return median(x);
      };
      // Same seed and budget: every run must give the same candidates, force-closure count and
      // best score whatever the thread count.
      bool same = true;
      const RateSample& ref = !s1.empty() ? s1.front() : s2.front();
      for (const auto* v : {&s1, &s2})
        for (const auto& s : *v)
          same = same && s.candidates == ref.candidates && s.force_closure == ref.force_closure &&
                 s.best_score == ref.best_score;
      const double r1 = med(s1, &RateSample::rate), r2 = med(s2, &RateSample::rate);
      const double w2 = med(s2, &RateSample::wall_s), c2 = med(s2, &RateSample::cpu_s);
      // Force-closure candidates per second of search: the same count at either thread count.
      const double fc_share = ref.candidates > 0 ? static_cast<double>(ref.force_closure) / ref.candidates : 0.0;
      std::printf("%-20s %-13s %6ld %2zu+%-2zu %8.3f %10.0f %10.0f %5.2fx %6ld %8.1f %8.1f %8.3f %8.3f %8.3f %8.3f %9.2f %5s\n",
                  key.first.c_str(), key.second.c_str(), ref.candidates, s1.size(), s2.size(),
                  med(s1.empty() ? s2 : s1, &RateSample::setup_s), r1, r2, r2 / r1, ref.force_closure, r1 * fc_share,
                  r2 * fc_share, med(s1, &RateSample::wall_s), w2, med(s1, &RateSample::cpu_s), c2, c2 / w2,
                  same ? "yes" : "NO");
    }
    // Mesh hands against the parallel jaw on the same scans, and their proxies against the meshes.
    // A case's samples at a thread count (none when it did not run).
    const std::vector<RateSample> none;
    auto samplesOf = [&](const std::string& object, const std::string& hn, int threads) -> const std::vector<RateSample>& {
      const auto it = rate_samples.find({object, hn});
      if (it == rate_samples.end()) return none;
      const auto at = it->second.find(threads);
      return at == it->second.end() ? none : at->second;
    };
    auto rate1 = [&](const std::string& object, const std::string& hn, int threads = 1) {
      const std::vector<RateSample>& v = samplesOf(object, hn, threads);
      if (v.empty()) return -1.0;
      std::vector<double> x;
      for (const auto& s : v) x.push_back(s.rate);
      return median(x);
    };
    // The same share rep by rep: each run against the jaw's run seconds before it (same object,
    // same thread count, same rep); the median and the range of those ratios.
    auto paired = [&](const std::string& object, const std::string& hn, int threads) {
      std::vector<double> ratios;
      for (const RateSample& x : samplesOf(object, hn, threads))
        for (const RateSample& y : samplesOf(object, "parallel-jaw", threads))
          if (x.rep == y.rep && y.rate > 0) ratios.push_back(100 * x.rate / y.rate);
      return ratios;
    };
    for (const std::string& hn : kMeshHands) {
      for (const std::string& object : kRateObjects) {
        const double r = rate1(object, hn), jaw = rate1(object, "parallel-jaw");
        const double r2 = rate1(object, hn, 2), jaw2 = rate1(object, "parallel-jaw", 2);
        if (r > 0 && jaw > 0 && r2 > 0 && jaw2 > 0 && rateBudget(hn) == rateBudget("parallel-jaw")) {
          std::printf("%s on %s: %.1f %% (1 thread), %.1f %% (2 threads) of the parallel jaw's cand/s; budgets %ld / %ld\n",
                      hn.c_str(), object.c_str(), 100 * r / jaw, 100 * r2 / jaw2, rateBudget(hn), rateBudget("parallel-jaw"));
          const std::vector<double> p1 = paired(object, hn, 1), p2 = paired(object, hn, 2);
          if (!p1.empty() && !p2.empty())
            std::printf("  rep by rep (each run against the jaw's just before it): median %.1f %% (%.1f-%.1f) with 1 thread, "
                        "%.1f %% (%.1f-%.1f) with 2; %zu reps\n",
                        median(p1), *std::min_element(p1.begin(), p1.end()), *std::max_element(p1.begin(), p1.end()),
                        median(p2), *std::min_element(p2.begin(), p2.end()), *std::max_element(p2.begin(), p2.end()),
                        p1.size());
        }
      }
      const double r = rate1(kRateObjects.front(), hn), ref = rate1(kRateObjects.front(), hn + kMeshReference);
      if (r > 0 && ref > 0)
        std::printf("%s on %s: hull proxies %.2fx the cand/s of the meshes throughout (collision_proxy none); budgets %ld / %ld\n",
                    hn.c_str(), kRateObjects.front().c_str(), r / ref, rateBudget(hn), rateBudget(hn + kMeshReference));
    }
    std::printf("(cand/s = candidates_evaluated / search_time_s; wall, CPU = whole planGrasps call [s], CPU of all\n"
                " threads; CPU/wall2 = cores the 2-thread runs got: well below 2 means other load took a core)\n");
  }
  if (!check_samples.empty()) {
    std::printf("\nThe cost of the table and of a scene (parallel jaw, %ld candidates, 1 thread; medians over reps)\n",
                settings.check_candidates);
    std::printf("%-20s %-7s %9s %7s %11s %10s %6s %7s %9s %7s\n", "object (scan)", "checks", "cand/s", "ratio",
                "collide us", "closing us", "fc", "grasps", "hit() us", "ratio");
    for (const std::string& object : kCheckObjects) {
      double rate_free = 0, hit_free = 0;
      for (const std::string& variant : kCheckVariants) {
        const auto it = check_samples.find({object, variant});
        if (it == check_samples.end()) continue;
        auto med = [&](double CheckSample::*f) {
          std::vector<double> x;
          for (const auto& s : it->second) x.push_back(s.*f);
          return median(x);
        };
        const double rate = med(&CheckSample::rate), hit = med(&CheckSample::hit_us);
        if (variant == "free") {
          rate_free = rate;
          hit_free = hit;
        }
        std::printf("%-20s %-7s %9.0f %6.2fx %11.1f %10.1f %6ld %7ld %9.2f %6.2fx\n", object.c_str(), variant.c_str(), rate,
                    rate / rate_free, med(&CheckSample::collision_us), med(&CheckSample::closing_us),
                    it->second.front().force_closure, it->second.front().grasps, hit, hit / hit_free);
      }
    }
    std::printf("(free: no plane; table: the default plane under the object; scene: the table and three boxes.\n"
                " collide/closing us: search phase time per candidate; hit() us: one open-hand check at 2048 fixed poses, fastest of 5 passes)\n");
  }
  if (!robust_samples.empty()) {
    std::printf("\nRobust trials (25 per output grasp, 1 thread, wall)\n%-20s %-13s %7s %7s %10s %12s %12s %14s\n",
                "object (scan)", "hand", "grasps", "trials", "robust s", "ms / grasp", "ms / trial", "ms / candidate");
    for (const RobustSample& s : robust_samples)
      std::printf("%-20s %-13s %7ld %7ld %10.3f %12.2f %12.3f %14.3f\n", s.object.c_str(), s.hand.c_str(), s.grasps,
                  s.trials, s.robust_s, s.grasps ? 1e3 * s.robust_s / s.grasps : 0.0,
                  s.trials ? 1e3 * s.robust_s / s.trials : 0.0, 1e3 * s.search_s / std::max(1L, s.candidates));
  }
  if (!first_order.empty()) {
    std::printf("\nTime to the first force-closure grasp (wall, setup included, 1 thread, seed %llu; budget up to %ld)\n",
                static_cast<unsigned long long>(kSeed), settings.first_budgets.back());
    std::printf("%-13s %-10s %8s %9s %9s %9s %9s  %s\n", "hand", "mesh set", "objects", "with fc", "median s",
                "q1 s", "q3 s", "without a force-closure grasp");
    for (const auto& key : first_order) {
      std::vector<double> t;
      std::string none;
      const auto& v = first_samples[key];
      for (const auto& s : v) {
        if (s.first_s >= 0)
          t.push_back(s.first_s);
        else
          none += (none.empty() ? "" : " ") + s.object;
      }
      const gb::Stat st = gb::statOf(t);
      std::printf("%-13s %-10s %8zu %9d %9.3f %9.3f %9.3f  %s\n", key.first.c_str(), key.second.c_str(), v.size(), st.n,
                  st.median, st.q1, st.q3, none.empty() ? "-" : none.c_str());
    }
    std::printf("(collector: the mesh `graspsynth bench` picks per object, collision_vhacd.obj; scan: "
                "textured_simple_reoriented.obj where present)\n");
  }
}

long parsePositive(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || v <= 0) throw std::invalid_argument(flag + ": expected a positive integer, got '" + text + "'");
  return v;
}

// Takes this binary's own flags out of argv (the rest goes to Google Benchmark).
void parseOwnFlags(int& argc, char** argv) {
  int out = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const std::string& flag) -> std::string {
      if (a.rfind(flag + "=", 0) == 0) return a.substr(flag.size() + 1);
      if (i + 1 >= argc) throw std::invalid_argument(flag + ": missing value");
      return argv[++i];
    };
    if (a == "--quick") {
      settings.reps = 2;
      settings.jaw_candidates = 5000;
      settings.other_candidates = 64;
      settings.first_budgets = {64, 512};
      settings.check_candidates = 2000;
    } else if (a == "--reps" || a.rfind("--reps=", 0) == 0) {
      settings.reps = static_cast<int>(parsePositive("--reps", value("--reps")));
    } else if (a == "--metric" || a.rfind("--metric=", 0) == 0) {
      settings.metric = value("--metric");
      gp::PlanOptions o;
      try {
        gp::setScoreMetric(o, settings.metric);
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string("--metric: ") + e.what());
      }
    } else if (a == "--franka-candidates" || a.rfind("--franka-candidates=", 0) == 0) {
      settings.franka_candidates = parsePositive("--franka-candidates", value("--franka-candidates"));
    } else if (a == "--candidates" || a.rfind("--candidates=", 0) == 0) {
      const std::string v = value("--candidates");
      const auto comma = v.find(',');
      if (comma == std::string::npos) throw std::invalid_argument("--candidates: expected JAW,OTHER, got '" + v + "'");
      settings.jaw_candidates = parsePositive("--candidates", v.substr(0, comma));
      settings.other_candidates = parsePositive("--candidates", v.substr(comma + 1));
    } else {
      argv[out++] = argv[i];
    }
  }
  argc = out;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    parseOwnFlags(argc, argv);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "bench_planner: %s\n", e.what());
    return 2;
  }
  if (!fs::is_directory(ycbRoot())) {
    std::fprintf(stderr, "bench_planner: %s not found (the shared YCB meshes go beside the source dir); nothing to measure\n",
                 ycbRoot().c_str());
    return 0;
  }
  load_at_start = loadAverage();
  registerAll();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  printSummary();
  benchmark::Shutdown();
  return 0;
}
