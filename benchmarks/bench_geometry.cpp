// Geometry benchmarks on the shared YCB meshes (textured_simple_reoriented.obj, ~15.7k
// triangles; falls back to meshes/bottle.obj when ../shared is absent): load time (the own
// readers against assimp; `bench_geometry --load-table [REPS]` times every shared YCB mesh with
// both, interleaved, and prints the medians and ratios), BVH build,
// collide/distance/penetration per query on the own AABB tree and on FCL's BVH of each
// bounding-volume type (the reference), ray casts with
// the library's AABB tree against a brute-force loop over all triangles (the reference), and
// finger sweeps (exact box sweep against conservative advancement on FCL distance).
#include "graspsynth/geometry/mass_properties.hpp"
#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/geometry/primitives.hpp"
#include "graspsynth/geometry/proximity.hpp"
#include "graspsynth/geometry/sampling.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace g = graspsynth::geometry;

namespace {

std::string meshPath(const std::string& object) {
  for (const std::string& root : {std::string(GRASPSYNTH_SOURCE_DIR) + "/../shared/meshes/ycb-like/",
                                 std::string("/work/shared/meshes/ycb-like/")}) {
    const std::string p = root + object + "/textured_simple_reoriented.obj";
    if (std::filesystem::exists(p)) return p;
  }
  return std::string(GRASPSYNTH_SOURCE_DIR) + "/meshes/bottle.obj";
}

const std::vector<std::string> kObjects = {"006_mustard_bottle", "035_power_drill",
                                           "002_master_chef_can"};

// Poses of a finger-sized shape near the surface: at a surface sample, offset along the normal
// by -0.5..+5 cm, random orientation. About half collide (hit_fraction).
std::vector<Eigen::Isometry3d> nearSurfacePoses(const g::TriangleMesh& mesh, int count) {
  g::SamplingOptions options;
  options.count = count;
  options.seed = 42;
  const g::SurfaceSamples s = g::sampleSurface(mesh, options);
  std::mt19937_64 rng(43);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> offset(-0.005, 0.05);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < count; ++i) {
    Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
    q.normalize();
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = q.toRotationMatrix();
    X.translation() = s.points.col(i) + offset(rng) * s.normals.col(i);
    poses.push_back(X);
  }
  return poses;
}

struct Fixture {
  g::TriangleMesh mesh;
  std::vector<Eigen::Isometry3d> poses;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> rays;  // origin, unit direction
};

const Fixture& fixture(int object) {
  static std::vector<Fixture> cache(kObjects.size());
  Fixture& f = cache[static_cast<std::size_t>(object)];
  if (f.mesh.triangles.cols() == 0) {
    f.mesh = g::loadMesh(meshPath(kObjects[static_cast<std::size_t>(object)]));
    f.poses = nearSurfacePoses(f.mesh, 512);
    // Finger-closing rays: from 5 cm outside a surface sample, inward along -normal, jittered.
    g::SamplingOptions options;
    options.count = 512;
    options.seed = 44;
    const g::SurfaceSamples s = g::sampleSurface(f.mesh, options);
    std::mt19937_64 rng(45);
    std::normal_distribution<double> n(0.0, 0.2);
    for (int i = 0; i < options.count; ++i) {
      const Eigen::Vector3d d =
          (-s.normals.col(i) + Eigen::Vector3d(n(rng), n(rng), n(rng))).normalized();
      f.rays.emplace_back(s.points.col(i) - 0.05 * d, d);
    }
  }
  return f;
}

// bv 0..2: FCL's BVH of that type (the reference); 3: the library's own AABB tree (default).
g::ProximityOptions bvOptions(int bv) {
  g::ProximityOptions o;
  if (bv == 3) return o;
  o.object_tree = g::ObjectTree::Fcl;
  o.collision_bv = static_cast<g::BvType>(bv);
  o.distance_bv = o.collision_bv == g::BvType::OBB ? g::BvType::OBBRSS : o.collision_bv;
  return o;
}

void setLabel(benchmark::State& state, int object, int bv = -1) {
  static const char* kBv[] = {"FCL OBBRSS", "FCL RSS", "FCL OBB", "own AABB"};
  std::string label = kObjects[static_cast<std::size_t>(object)];
  if (bv >= 0) label += std::string("/") + kBv[bv];
  state.SetLabel(label + " tris=" + std::to_string(fixture(object).mesh.triangles.cols()));
}

void BM_LoadMesh(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const std::string path = meshPath(kObjects[static_cast<std::size_t>(object)]);
  for (auto _ : state) benchmark::DoNotOptimize(g::loadMesh(path));
  setLabel(state, object);
}
BENCHMARK(BM_LoadMesh)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The reference: the same files through assimp (loadMeshWithAssimp).
void BM_LoadMeshAssimp(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const std::string path = meshPath(kObjects[static_cast<std::size_t>(object)]);
  for (auto _ : state) benchmark::DoNotOptimize(g::loadMeshWithAssimp(path));
  setLabel(state, object);
}
BENCHMARK(BM_LoadMeshAssimp)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_MassProperties(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(g::computeMassProperties(f.mesh));
  setLabel(state, static_cast<int>(state.range(0)));
}
BENCHMARK(BM_MassProperties)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_BuildProximity(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<int>(state.range(0)));
  const g::ProximityOptions options = bvOptions(static_cast<int>(state.range(1)));
  const g::Shape sphere = g::Shape::sphere(0.01);
  for (auto _ : state) {
    g::ObjectProximity object(f.mesh, options);
    // FCL's trees are built on their first query.
    benchmark::DoNotOptimize(object.distance(sphere, Eigen::Isometry3d::Identity()));
  }
  setLabel(state, static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
}
BENCHMARK(BM_BuildProximity)->ArgsProduct({{0}, {0, 1, 2, 3}})->Unit(benchmark::kMillisecond);

// One query per iteration, cycling over 512 near-surface poses.
template <class Query>
void runQueries(benchmark::State& state, bool distance_query, Query&& query) {
  const int object = static_cast<int>(state.range(0));
  const int bv = static_cast<int>(state.range(1));
  const Fixture& f = fixture(object);
  const g::ObjectProximity proximity(f.mesh, bvOptions(bv));
  const g::Shape capsule = g::Shape::capsule(0.01, 0.04);
  std::size_t i = 0;
  long hits = 0;
  for (auto _ : state) {
    hits += query(proximity, capsule, f.poses[i]) ? 1 : 0;
    i = (i + 1) % f.poses.size();
  }
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  setLabel(state, object, distance_query && bv == 2 ? 0 : bv);
}

void BM_Collide(benchmark::State& state) {
  runQueries(state, false, [](const g::ObjectProximity& o, const g::Shape& s, const Eigen::Isometry3d& X) {
    return o.collides(s, X);
  });
}
BENCHMARK(BM_Collide)->ArgsProduct({{0, 1, 2}, {0, 1, 2, 3}})->Unit(benchmark::kMicrosecond);

void BM_Distance(benchmark::State& state) {
  runQueries(state, true, [](const g::ObjectProximity& o, const g::Shape& s, const Eigen::Isometry3d& X) {
    return o.distance(s, X).colliding;
  });
}
BENCHMARK(BM_Distance)->ArgsProduct({{0, 1, 2}, {0, 1, 3}})->Unit(benchmark::kMicrosecond);

// The closed-form lower bound (exact for this capsule) against FCL's distance above.
void BM_DistanceLowerBound(benchmark::State& state) {
  runQueries(state, true, [](const g::ObjectProximity& o, const g::Shape& s, const Eigen::Isometry3d& X) {
    return o.distanceLowerBound(s, X) <= 0.0;
  });
}
BENCHMARK(BM_DistanceLowerBound)->ArgsProduct({{0, 1, 2}, {3}})->Unit(benchmark::kMicrosecond);

void BM_Penetration(benchmark::State& state) {
  runQueries(state, false, [](const g::ObjectProximity& o, const g::Shape& s, const Eigen::Isometry3d& X) {
    return o.penetration(s, X).colliding;
  });
}
BENCHMARK(BM_Penetration)->ArgsProduct({{0}, {0, 1, 2, 3}})->Unit(benchmark::kMicrosecond);

void BM_Raycast(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const Fixture& f = fixture(object);
  const g::ObjectProximity proximity(f.mesh);
  std::size_t i = 0;
  long hits = 0;
  for (auto _ : state) {
    hits += proximity.raycast(f.rays[i].first, f.rays[i].second, 0.2) ? 1 : 0;
    i = (i + 1) % f.rays.size();
  }
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  setLabel(state, object);
}
BENCHMARK(BM_Raycast)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

// Reference: raycastAllTriangles (Moeller-Trumbore over every triangle, no BVH).
void BM_RaycastBruteForce(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const Fixture& f = fixture(object);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(g::raycastAllTriangles(f.mesh, f.rays[i].first, f.rays[i].second, 0.2));
    i = (i + 1) % f.rays.size();
  }
  setLabel(state, object);
}
BENCHMARK(BM_RaycastBruteForce)->DenseRange(0, 0)->Unit(benchmark::kMicrosecond);

// Finger sweeps: a parallel-jaw finger box (2 x 1.2 x 5 cm) at the finger-closing rays' start,
// turned at random, swept along the ray up to 10 cm. Arg 1: 0 = the exact box sweep (separating
// axes on the AABB tree), 1 = the same box as a convex hull (a GJK ray cast per triangle after
// the hull's enclosing box's sweep), its corners given turned by a fixed rotation Q in the hull's
// frame and the pose turned back, so that the enclosing box is not the box itself.
void BM_SweepFinger(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const Fixture& f = fixture(object);
  const g::ObjectProximity proximity(f.mesh);
  const Eigen::Vector3d size(0.02, 0.012, 0.05);
  const bool box = state.range(1) == 0;
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  Eigen::Matrix3Xd corners(3, 8);
  for (int c = 0; c < 8; ++c)
    corners.col(c) = Q * (0.5 * Eigen::Vector3d((c & 1 ? 1 : -1) * size.x(), (c & 2 ? 1 : -1) * size.y(),
                                                (c & 4 ? 1 : -1) * size.z()));
  const g::Shape shape = box ? g::Shape::box(size) : g::Shape::convex(corners);
  std::mt19937_64 rng(46);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& ray : f.rays) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
    X.translation() = ray.first;
    if (!box) X.linear() = X.linear() * Q.transpose();
    poses.push_back(X);
  }
  std::size_t i = 0;
  long hits = 0;
  for (auto _ : state) {
    hits += proximity.sweep(shape, poses[i], f.rays[i].second, 0.1) ? 1 : 0;
    i = (i + 1) % f.rays.size();
  }
  state.counters["hit_fraction"] = static_cast<double>(hits) / static_cast<double>(state.iterations());
  setLabel(state, object);
  state.SetLabel(box ? "box, separating axes" : "convex, GJK ray cast");
}
BENCHMARK(BM_SweepFinger)->ArgsProduct({{0, 1, 2}, {0, 1}})->Unit(benchmark::kMicrosecond);

void BM_SampleSurface(benchmark::State& state) {
  const Fixture& f = fixture(0);
  g::SamplingOptions options;
  options.count = 1000;
  options.method = static_cast<g::SamplingMethod>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(g::sampleSurface(f.mesh, options));
  state.SetLabel(state.range(0) == 0 ? "uniform 1000" : "farthest-point 1000 of 8000");
}
BENCHMARK(BM_SampleSurface)->DenseRange(0, 1)->Unit(benchmark::kMillisecond);

}  // namespace

namespace {

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Load time of every shared YCB mesh (scans and collision meshes) with the own readers and with
// assimp, `reps` times each, interleaved file by file and in alternating order so that both see
// the same machine load; CPU time per load.
int loadTable(int reps) {
  std::string root;
  for (const std::string& r : {std::string(GRASPSYNTH_SOURCE_DIR) + "/../shared/meshes/ycb-like",
                              std::string("/work/shared/meshes/ycb-like")})
    if (std::filesystem::is_directory(r)) root = r;
  if (root.empty()) {
    std::printf("shared meshes not found\n");
    return 0;
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::recursive_directory_iterator(root))
    if (e.path().extension() == ".obj") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  std::vector<std::vector<double>> own(files.size()), assimp(files.size());
  for (int rep = 0; rep < reps; ++rep)
    for (std::size_t i = 0; i < files.size(); ++i)
      for (int k = 0; k < 2; ++k) {
        const bool assimp_first = (rep + static_cast<int>(i)) % 2 == 0;
        const bool use_assimp = (k == 0) == assimp_first;
        const double t0 = cpuSeconds();
        const g::TriangleMesh m = use_assimp ? g::loadMeshWithAssimp(files[i]) : g::loadMesh(files[i]);
        benchmark::DoNotOptimize(m.vertices.data());
        (use_assimp ? assimp : own)[i].push_back(1e3 * (cpuSeconds() - t0));
      }
  std::printf("%-52s %9s %12s %12s %10s\n", "mesh (median CPU time of a load)", "triangles",
              "assimp [ms]", "own [ms]", "own/assimp");
  std::vector<double> ratios_scan, ratios_collision;
  double sum_own = 0, sum_assimp = 0;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const double a = median(assimp[i]), o = median(own[i]);
    sum_own += o;
    sum_assimp += a;
    const std::string name = files[i].substr(root.size() + 1);
    (name.find("textured") != std::string::npos ? ratios_scan : ratios_collision).push_back(o / a);
    std::printf("%-52s %9ld %12.3f %12.3f %10.3f\n", name.c_str(),
                static_cast<long>(g::loadMesh(files[i]).triangles.cols()), a, o, o / a);
  }
  std::printf("\nmedian own/assimp: scans %.3f (%zu files), collision meshes %.3f (%zu files); "
              "all files together %.3f (sum of medians)\n",
              median(ratios_scan), ratios_scan.size(), median(ratios_collision),
              ratios_collision.size(), sum_own / sum_assimp);
  return 0;
}

// A smooth solid of revolution with about `triangles` triangles of even size (the size a
// dense scan gives): 0.15 m tall, radius 3-4 cm.
g::TriangleMesh revolved(long triangles) {
  const int segments = static_cast<int>(std::lround(std::sqrt(triangles)));
  const int rings = static_cast<int>(triangles / (2 * segments)) + 1;
  std::vector<std::pair<double, double>> profile{{0.0, 0.0}};
  for (int i = 1; i < rings; ++i) {
    const double t = static_cast<double>(i) / rings;
    profile.push_back({0.03 + 0.01 * std::sin(M_PI * t), 0.15 * t});
  }
  profile.push_back({0.0, 0.15});
  return g::makeRevolved(profile, segments);
}

// Peak RSS [MiB] of a child process running argv (ru_maxrss of wait4); -1 when it failed.
double childPeakRss(const std::vector<std::string>& args) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    if (!std::freopen("/dev/null", "w", stdout) || !std::freopen("/dev/null", "w", stderr)) _exit(127);
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
    return -1;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Peak RSS of `graspsynth inspect` and `graspsynth plan` (each built-in hand; a short budget:
// the memory is the object's trees, not the search) on revolved meshes of 125k..1M triangles,
// and the least-squares line through them (bytes per triangle + a constant).
int memoryTable(const std::string& self) {
  const std::string exe = std::filesystem::path(self).parent_path() / "graspsynth";
  const std::string dir = std::filesystem::temp_directory_path() / ("bench_memory." + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::vector<long> sizes{125000, 250000, 500000, 1000000};
  const std::vector<std::string> commands{"inspect", "plan parallel-jaw", "plan three-finger"};
  std::vector<std::vector<double>> rss(commands.size());
  std::vector<double> tris;
  std::printf("%-10s %18s %18s %18s   peak RSS [MiB]\n", "triangles", commands[0].c_str(),
              commands[1].c_str(), commands[2].c_str());
  for (long n : sizes) {
    const g::TriangleMesh mesh = revolved(n);
    const std::string obj = dir + "/revolved.obj", out = dir + "/grasps.json";
    g::saveObj(mesh, obj);
    tris.push_back(static_cast<double>(mesh.triangles.cols()));
    std::printf("%-10ld", static_cast<long>(mesh.triangles.cols()));
    for (std::size_t c = 0; c < commands.size(); ++c) {
      std::vector<std::string> args{exe, c == 0 ? "inspect" : "plan", obj};
      if (c > 0)
        args.insert(args.end(), {"--hand", c == 1 ? "parallel-jaw" : "three-finger", "--max-candidates", "50",
                                 "--robust-samples", "0", "--seed", "1", "--out", out});
      rss[c].push_back(childPeakRss(args));
      std::printf(" %18.1f", rss[c].back());
      std::fflush(stdout);
    }
    std::printf("\n");
  }
  std::filesystem::remove_all(dir);
  std::printf("least squares, peak RSS = a + b x triangles:\n");
  for (std::size_t c = 0; c < commands.size(); ++c) {
    double mx = 0, my = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < tris.size(); ++i) mx += tris[i] / tris.size(), my += rss[c][i] / tris.size();
    for (std::size_t i = 0; i < tris.size(); ++i)
      sxx += (tris[i] - mx) * (tris[i] - mx), sxy += (tris[i] - mx) * (rss[c][i] - my);
    const double b = sxy / sxx;
    std::printf("  %-18s a = %6.1f MiB, b = %5.0f bytes/triangle\n", commands[c].c_str(), my - b * mx,
                b * 1024.0 * 1024.0);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && std::strcmp(argv[1], "--memory-table") == 0) return memoryTable(argv[0]);
  if (argc >= 2 && std::strcmp(argv[1], "--load-table") == 0)
    return loadTable(argc >= 3 ? std::max(1, std::atoi(argv[2])) : 11);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
