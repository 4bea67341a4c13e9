// Planner benchmarks (graspsynth bench): mesh sets, named planner variants, per-run records,
// summaries (median and interquartile range) and SVG plots. No file I/O except reading mesh
// lists and folders; the command writes the files.
#pragma once

#include "graspsynth/geometry/mesh.hpp"
#include "graspsynth/planner/hand.hpp"
#include "graspsynth/planner/planner.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace graspsynth::planner::bench {

struct BenchMesh {
  std::string name;  ///< record key: object folder name or file stem (relative path in a folder)
  std::string path;
  geometry::Units units = geometry::Units::M;
};

/// Meshes from `spec`: a folder (searched recursively), a comma-separated list of mesh files, or
/// a text file with one `path [units]` per line (# comments; paths relative to the list file).
/// In a folder, a sub-folder holding a .urdf is one object and contributes one mesh, the first
/// of collision_vhacd.obj, textured_simple_reoriented.obj, the alphabetically first mesh whose
/// name contains "collision", the alphabetically first mesh; named after the folder. In other
/// folders every mesh file (.obj .stl .ply .off .gltf .glb .dae) is an object of its own.
/// `units`: "m" | "cm" | "mm" for all, optionally followed by NAME=UNIT overrides, e.g.
/// "m,025_mug=cm" (NAME as in BenchMesh::name). Throws std::invalid_argument naming the value.
std::vector<BenchMesh> collectMeshes(const std::string& spec, const std::string& units = "m");

/// The named variants, in canonical order: default (what `plan` does), uniform, normal,
/// antipodal, norefine, qhull.
const std::vector<std::string>& variantNames();

/// Applies variant `name` to options. Returns an empty string when it applies to `hand`, else why
/// it is skipped (antipodal needs a hand with `antipodal` and max_width). Throws
/// std::invalid_argument for an unknown name.
std::string applyVariant(const std::string& name, const Hand& hand, PlanOptions& options);

/// Seed of one run: a hash of (base seed, mesh, hand, variant, run index).
std::uint64_t runSeed(std::uint64_t base, const std::string& mesh, const std::string& hand,
                      const std::string& variant, int run);

struct RunRecord {
  std::string mesh, hand, variant;
  int run = 0;
  std::uint64_t seed = 0;
  std::string mesh_file;
  double time_limit = 0.0;
  long max_candidates = 0;
  int threads = 1;
  std::optional<double> time_to_first_s;  ///< wall time to the first force-closure candidate
  long force_closure_found = 0;  ///< force-closure candidates found within the budget
  long grasps_returned = 0;
  double best_epsilon = 0.0;     ///< epsilon_l1 of returned grasps; 0 when none
  double median_epsilon = 0.0;
  long candidates = 0;
  double candidates_per_s = 0.0;
  double force_closure_rate = 0.0;
  double sampling_s = 0.0, collision_s = 0.0, closing_s = 0.0, quality_s = 0.0;
  double search_s = 0.0;         ///< wall time of the search phase
  double total_s = 0.0;          ///< wall time of planGrasps
  double peak_rss_mb = 0.0;      ///< process peak resident set so far (getrusage), MiB
  std::string stop_reason;
};

/// Fills a record from a planner result.
RunRecord makeRecord(const BenchMesh& mesh, const std::string& hand, const std::string& variant,
                     int run, std::uint64_t seed, const PlanOptions& options,
                     const PlanResult& result, double peak_rss_mb);

/// Peak resident set size of this process so far (getrusage ru_maxrss), MiB.
double peakRssMb();

/// Key used by --resume: mesh/hand/variant/run/seed.
std::string recordKey(const RunRecord& r);

/// CSV header and one row (RFC 4180 quoting; a missing time_to_first_s is an empty field).
std::string csvHeader();
std::string toCsvRow(const RunRecord& r);
/// One JSON object, no newline (time_to_first_s null when missing).
std::string toJsonLine(const RunRecord& r);
/// Parses toJsonLine output; throws std::invalid_argument on malformed lines.
RunRecord fromJsonLine(const std::string& line);

/// Quantile q in [0, 1] with linear interpolation between order statistics (R type 7); NaN for
/// an empty set.
double quantile(std::vector<double> values, double q);

struct Stat {
  double median = 0, q1 = 0, q3 = 0;
  int n = 0;  ///< values the statistic is over
};
Stat statOf(const std::vector<double>& values);

/// Metrics summarised, in column order (names of RunRecord fields).
const std::vector<std::string>& summaryMetrics();
/// Value of a summarised metric; nullopt for a missing time_to_first_s.
std::optional<double> metricOf(const RunRecord& r, const std::string& metric);

struct SummaryRow {
  std::string mesh;  ///< "ALL" for the aggregate over meshes
  std::string hand, variant;
  int runs = 0;
  int runs_with_grasp = 0;  ///< runs that found a force-closure candidate
  std::vector<Stat> stats;  ///< one per summaryMetrics()
};

/// Per mesh x hand x variant: statistics over runs. Aggregate rows (mesh "ALL") per hand x
/// variant: statistics over the per-mesh medians. Rows in order of first appearance.
std::vector<SummaryRow> summarize(const std::vector<RunRecord>& records);
std::string summaryCsv(const std::vector<SummaryRow>& rows);
/// Markdown: the aggregate table, then the per-mesh table; `header` goes first.
std::string summaryMarkdown(const std::vector<SummaryRow>& rows, const std::string& header);

/// One group of values drawn in a plot (a variant, possibly per hand).
struct PlotGroup {
  std::string label;
  std::string sublabel;  ///< second line under the label (e.g. the hand); n is appended
  std::vector<double> values;
};
/// Box plot (median, quartiles, whiskers to the extremes) with every value drawn as a point;
/// log10 y axis when log_scale (values <= 0 are dropped and counted in the label).
std::string boxPlotSvg(const std::string& title, const std::string& y_label,
                       const std::vector<PlotGroup>& groups, bool log_scale);
/// Bar chart of the median of each group with interquartile whiskers.
std::string barChartSvg(const std::string& title, const std::string& y_label,
                        const std::vector<PlotGroup>& groups);

}  // namespace graspsynth::planner::bench
