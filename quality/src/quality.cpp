#include "graspsynth/quality/quality.hpp"

#include "graspsynth/core/error.hpp"
#include "graspsynth/core/random.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace graspsynth::quality {
namespace {

Eigen::MatrixXd symmetricSqrt(const Eigen::MatrixXd& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  return es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

}  // namespace

const char* toString(Method method) { return method == Method::Fast ? "fast" : "qhull"; }

const std::array<MetricInfo, kMetricCount>& metricTable() {
  using R = QualityResult;
  static const std::array<MetricInfo, kMetricCount> table = {{
      {kForceClosure, "force_closure", true, nullptr},
      {kEpsilonL1, "epsilon_l1", false, &R::epsilon_l1},
      {kEpsilonLinf, "epsilon_linf", false, &R::epsilon_linf},
      {kVolumeL1, "volume_l1", false, &R::volume_l1},
      {kVolumeLinf, "volume_linf", false, &R::volume_linf},
      {kIsotropy, "isotropy", false, &R::isotropy},
      {kSigmaMin, "sigma_min", false, &R::sigma_min},
      {kDetGGt, "det_ggt", false, &R::det_ggt},
      {kEpsilonSampled, "epsilon_sampled", false, &R::epsilon_sampled},
      {kTaskResistance, "task_resistance", false, &R::task_resistance},
      {kGravityResistance, "gravity_resistance", false, &R::gravity_resistance},
      {kTorqueResistance, "torque_resistance", false, &R::torque_resistance},
      {kMinFriction, "min_friction", false, &R::min_friction, true},
  }};
  return table;
}

const MetricInfo* findMetric(const std::string& name) {
  for (const MetricInfo& m : metricTable())
    if (name == m.name) return &m;
  return nullptr;
}

const char* metricName(Metric metric) {
  for (const MetricInfo& m : metricTable())
    if (m.metric == metric) return m.name;
  return "?";
}

double metricValue(const QualityResult& r, Metric metric) {
  for (const MetricInfo& m : metricTable())
    if (m.metric == metric) return m.boolean ? (r.force_closure ? 1.0 : 0.0) : r.*m.value;
  return 0.0;
}

double rankingValue(const QualityResult& r, Metric metric) {
  const MetricInfo* info = findMetric(metricName(metric));
  const double v = metricValue(r, metric);
  return info && info->lower_is_better ? -v : v;
}

void setMetricValue(QualityResult& r, Metric metric, double value) {
  for (const MetricInfo& m : metricTable())
    if (m.metric == metric) {
      if (m.boolean) r.force_closure = value != 0;
      else r.*m.value = value;
      r.computed |= metric;
    }
}

unsigned parseMetrics(const std::string& list) {
  unsigned bits = 0;
  std::stringstream ss(list);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const auto a = item.find_first_not_of(" \t");
    const auto b = item.find_last_not_of(" \t");
    item = a == std::string::npos ? "" : item.substr(a, b - a + 1);
    if (item == "all") {
      bits |= kAllMetrics;
      continue;
    }
    if (const MetricInfo* m = findMetric(item)) {
      bits |= m->metric;
      continue;
    }
    std::string names;
    for (const MetricInfo& m : metricTable()) names += std::string(names.empty() ? "" : ", ") + m.name;
    throw InputError("metrics", "\"" + item + "\" is unknown, expected all or a comma list of " + names);
  }
  if (bits == 0) throw InputError("metrics", "empty list");
  return bits;
}

void validate(const QualityOptions& o, int dim) {
  if (o.epsilon_samples < 1 || o.epsilon_samples > 10000000)
    throw InputError("epsilon_samples", std::to_string(o.epsilon_samples) + " is out of range, expected 1..10000000");
  for (const auto& [value, field] : {std::pair{o.max_hull_points, "max_hull_points"},
                                     std::pair{o.default_hull_points, "default_hull_points"},
                                     std::pair{o.max_qhull_wrenches, "max_qhull_wrenches"}})
    if (value < 1) throw InputError(field, std::to_string(value) + " is out of range, expected >= 1");
  if (o.task_wrench) {
    const Eigen::VectorXd& t = *o.task_wrench;
    if (t.size() != dim)
      throw InputError("task_wrench", std::to_string(t.size()) + " entries, expected " + std::to_string(dim));
    if (!t.allFinite()) throw InputError("task_wrench", "must be finite (got NaN or Inf)");
    if (!(t.norm() > 0)) throw InputError("task_wrench", "zero wrench, expected a direction");
  }
  if (o.wrench_metric) {
    const Eigen::MatrixXd& A = *o.wrench_metric;
    const std::string d = std::to_string(dim);
    if (A.rows() != dim || A.cols() != dim)
      throw InputError("wrench_metric", std::to_string(A.rows()) + "x" + std::to_string(A.cols()) +
                                            ", expected " + d + "x" + d);
    if (!A.allFinite()) throw InputError("wrench_metric", "must be finite (got NaN or Inf)");
    if (!(A - A.transpose()).isZero(1e-9 * std::max(1.0, A.cwiseAbs().maxCoeff())))
      throw InputError("wrench_metric", "not symmetric");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
    if (!(es.eigenvalues().minCoeff() > 1e-12 * es.eigenvalues().cwiseAbs().maxCoeff()))
      throw InputError("wrench_metric", "not positive definite");
  }
}

double epsilonSampled(const Eigen::Ref<const Eigen::MatrixXd>& W, int samples, unsigned long seed) {
  const int dim = static_cast<int>(W.rows());
  Rng rng(static_cast<std::uint64_t>(seed) * 0x2545F4914F6CDD1Dull + 1);
  Eigen::VectorXd u(dim);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    double len = 0;
    do {
      for (int i = 0; i < dim; ++i) u[i] = rng.gaussian();
      len = u.norm();
    } while (!(len > 1e-12));
    u /= len;
    const double h = (u.transpose() * W).maxCoeff();
    best = std::min(best, h);
  }
  return best > 0 ? best : 0.0;
}

QualityResult evaluate(const WrenchSet& set, const QualityOptions& options) {
  validate(options, set.dim);
  const int n = set.size();
  const unsigned want = options.metrics;
  QualityResult r;
  r.wrench_count = n;
  const bool qhull = options.method == Method::Qhull;
  if (n > kMaxWrenchesFast)
    throw InputError("wrench_count", std::to_string(n) + " primitive wrenches exceed the limit of " +
                                         std::to_string(kMaxWrenchesFast) + " (use fewer contacts or cone_edges)");
  // Metrics needing a hull beyond the Qhull limits are skipped (default set) or rejected.
  ReferenceLimits limits;
  limits.max_qhull_wrenches = options.max_qhull_wrenches;
  limits.max_hull_points = options.explicit_metrics
                               ? options.max_hull_points
                               : std::min(options.max_hull_points, options.default_hull_points);
  if (qhull) requireQhullSize(n, limits, "the qhull method (the fast method has no such limit)");
  const Eigen::MatrixXd& W = set.wrenches;
  // Epsilons are distances under ||w||_A: Euclidean distances of A^(1/2) W.
  Eigen::MatrixXd Wm;
  WrenchSet setm;
  if (options.wrench_metric) {
    Wm = symmetricSqrt(*options.wrench_metric) * W;
    setm = set;
    setm.wrenches = Wm;
  }
  const Eigen::MatrixXd& We = options.wrench_metric ? Wm : W;
  const WrenchSet& sete = options.wrench_metric ? setm : set;

  // Runs one metric's computation; a limit it would exceed, or a Qhull failure, skips it with a
  // note (default set) or is an error (metrics named explicitly).
  auto attempt = [&](Metric m, const auto& compute) {
    try {
      compute();
    } catch (const InputError& e) {
      if (options.explicit_metrics) throw;
      std::string note = std::string(metricName(m)) + " skipped: " + e.what();
      if (e.field() == "max_hull_points" && options.default_hull_points < options.max_hull_points)
        note += " (request it explicitly to compute it up to the larger limit)";
      r.notes.push_back(note);
    } catch (const NumericalError& e) {
      if (options.explicit_metrics)
        throw InputError(metricName(m), std::string("cannot be computed for this grasp: ") + e.what());
      r.notes.push_back(std::string(metricName(m)) + " skipped: " + e.what());
    }
  };
  auto forceClosure = [&] { return qhull ? forceClosureQhull(W) : forceClosureFast(W, limits); };

  if (want & (kForceClosure | kEpsilonL1)) {
    attempt((want & kEpsilonL1) ? kEpsilonL1 : kForceClosure, [&] {
      const double eps = (want & kEpsilonL1) ? (qhull ? epsilonL1Qhull(We) : epsilonL1Fast(We, limits)) : -1;
      if (want & kEpsilonL1) {
        r.epsilon_l1 = eps;
        r.computed |= kEpsilonL1;
      }
      if (want & kForceClosure) {
        r.force_closure = eps >= 0 ? eps > 0 : forceClosure();
        r.computed |= kForceClosure;
      }
    });
  }
  if (want & kEpsilonLinf) {
    attempt(kEpsilonLinf, [&] {
      r.epsilon_linf = qhull ? epsilonLinfQhull(sete, limits.max_hull_points) : epsilonLinfFast(sete, limits);
      r.computed |= kEpsilonLinf;
    });
  }
  if (want & kVolumeL1) {
    attempt(kVolumeL1, [&] {
      requireQhullSize(n, limits, "volume_l1 (the whole hull)");
      r.volume_l1 = volumeL1(W);
      r.computed |= kVolumeL1;
    });
  }
  if (want & kVolumeLinf) {
    attempt(kVolumeLinf, [&] {
      r.volume_linf = volumeLinf(set, limits.max_hull_points);
      r.computed |= kVolumeLinf;
    });
  }
  if (want & (kIsotropy | kSigmaMin | kDetGGt)) {
    // Singular values of W itself (not square roots of the eigenvalues of W W^T, which turn the
    // round-off of a rank-deficient W into ~1e-8 instead of ~1e-16 relative).
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
    const Eigen::VectorXd& sv = svd.singularValues();  // descending, min(dim, n) of them
    const bool full = sv.size() == set.dim;
    const double smax = sv.size() > 0 ? sv[0] : 0.0;
    const double smin = full ? sv[sv.size() - 1] : 0.0;
    r.sigma_min = smin;
    r.isotropy = smax > 0 ? smin / smax : 0.0;
    r.det_ggt = full ? sv.prod() : 0.0;
    r.computed |= want & (kIsotropy | kSigmaMin | kDetGGt);
  }
  if (want & kEpsilonSampled) {
    // The sampled minimum is an upper bound that stays positive for flat GWSs (no sample hits
    // the exact separating direction); like every epsilon it is 0 when not force-closure.
    attempt(kEpsilonSampled, [&] {
      const bool fc = (r.computed & kForceClosure) ? r.force_closure : forceClosure();
      r.epsilon_sampled = fc ? epsilonSampled(We, options.epsilon_samples, options.seed) : 0.0;
      r.epsilon_samples = options.epsilon_samples;
      r.computed |= kEpsilonSampled;
    });
  }
  if (want & (kGravityResistance | kTorqueResistance)) {
    const WrenchSet phys = physicalWrenches(set);
    // Force closure, when computed above, is the physical set's too (positive scalings).
    const std::optional<bool> fc =
        (r.computed & kForceClosure) ? std::optional<bool>(r.force_closure) : std::nullopt;
    for (const Metric m : {kGravityResistance, kTorqueResistance}) {
      if (!(want & m)) continue;
      const bool force = m == kGravityResistance;
      attempt(m, [&] {
        const double v = qhull ? (force ? gravityResistanceQhull(phys, limits.max_hull_points)
                                        : torqueResistanceQhull(phys, limits.max_hull_points))
                               : (force ? gravityResistanceFast(phys, limits, fc) : torqueResistanceFast(phys, limits, fc));
        setMetricValue(r, m, v);
      });
    }
  }
  if (want & kMinFriction) {
    attempt(kMinFriction, [&] {
      const MinFriction mf = minFriction(set, qhull);
      if (mf.found) {
        setMetricValue(r, kMinFriction, mf.mu);
      } else {
        r.notes.push_back("min_friction: not force-closure for any friction coefficient up to " +
                          roundTrip(kMaxFriction) + " (scaling every contact's mu and torsional_friction)");
      }
    });
  }
  if ((want & kTaskResistance) && options.task_wrench) {
    attempt(kTaskResistance, [&] {
      Eigen::VectorXd u = *options.task_wrench;
      u.tail(set.dim == 6 ? 3 : 1) *= set.torque_scale;  // into GWS coordinates
      r.task_resistance = qhull ? taskResistanceQhull(W, u) : taskResistanceFast(W, u, limits);
      r.computed |= kTaskResistance;
    });
  }
  return r;
}

QualityResult evaluate(const std::vector<Contact>& contacts, const WrenchOptions& wrench_options,
                       const QualityOptions& options) {
  return evaluate(primitiveWrenches(contacts, wrench_options), options);
}

}  // namespace graspsynth::quality
