#include "graspsynth/quality/quality.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>

namespace graspsynth::quality {
namespace {

constexpr Metric kAllMetricList[] = {kForceClosure, kEpsilonL1,  kEpsilonLinf,    kVolumeL1,
                                     kVolumeLinf,   kIsotropy,   kSigmaMin,       kDetGGt,
                                     kEpsilonSampled, kTaskResistance};

// splitmix64: a small, portable, seeded generator (same numbers on every platform).
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform() { return (next() >> 11) * (1.0 / 9007199254740992.0); }  // [0, 1)
  double normal() {  // Box-Muller
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
};

Eigen::MatrixXd symmetricSqrt(const Eigen::MatrixXd& A) {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  return es.eigenvectors() * es.eigenvalues().cwiseSqrt().asDiagonal() *
         es.eigenvectors().transpose();
}

}  // namespace

const char* toString(Method method) { return method == Method::Fast ? "fast" : "qhull"; }

const char* metricName(Metric metric) {
  switch (metric) {
    case kForceClosure: return "force_closure";
    case kEpsilonL1: return "epsilon_l1";
    case kEpsilonLinf: return "epsilon_linf";
    case kVolumeL1: return "volume_l1";
    case kVolumeLinf: return "volume_linf";
    case kIsotropy: return "isotropy";
    case kSigmaMin: return "sigma_min";
    case kDetGGt: return "det_ggt";
    case kEpsilonSampled: return "epsilon_sampled";
    case kTaskResistance: return "task_resistance";
    default: return "?";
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
    bool found = false;
    for (Metric m : kAllMetricList) {
      if (item == metricName(m)) {
        bits |= m;
        found = true;
      }
    }
    if (!found) {
      std::string names;
      for (Metric m : kAllMetricList) names += std::string(names.empty() ? "" : ", ") + metricName(m);
      throw std::invalid_argument("metrics: \"" + item + "\" is unknown, expected all or a comma list of " + names);
    }
  }
  if (bits == 0) throw std::invalid_argument("metrics: empty list");
  return bits;
}

void validate(const QualityOptions& o, int dim) {
  if (o.epsilon_samples < 1 || o.epsilon_samples > 10000000)
    throw std::invalid_argument("epsilon_samples: " + std::to_string(o.epsilon_samples) +
                                " is out of range, expected 1..10000000");
  if (o.task_wrench) {
    const Eigen::VectorXd& t = *o.task_wrench;
    if (t.size() != dim)
      throw std::invalid_argument("task_wrench: " + std::to_string(t.size()) +
                                  " entries, expected " + std::to_string(dim));
    if (!t.allFinite()) throw std::invalid_argument("task_wrench: must be finite (got NaN or Inf)");
    if (!(t.norm() > 0)) throw std::invalid_argument("task_wrench: zero wrench, expected a direction");
  }
  if (o.wrench_metric) {
    const Eigen::MatrixXd& A = *o.wrench_metric;
    const std::string d = std::to_string(dim);
    if (A.rows() != dim || A.cols() != dim)
      throw std::invalid_argument("wrench_metric: " + std::to_string(A.rows()) + "x" +
                                  std::to_string(A.cols()) + ", expected " + d + "x" + d);
    if (!A.allFinite()) throw std::invalid_argument("wrench_metric: must be finite (got NaN or Inf)");
    if (!(A - A.transpose()).isZero(1e-9 * std::max(1.0, A.cwiseAbs().maxCoeff())))
      throw std::invalid_argument("wrench_metric: not symmetric");
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A, Eigen::EigenvaluesOnly);
    if (!(es.eigenvalues().minCoeff() > 1e-12 * es.eigenvalues().cwiseAbs().maxCoeff()))
      throw std::invalid_argument("wrench_metric: not positive definite");
  }
}

double epsilonSampled(const Eigen::Ref<const Eigen::MatrixXd>& W, int samples, unsigned long seed) {
  const int dim = static_cast<int>(W.rows());
  SplitMix64 rng{static_cast<std::uint64_t>(seed) * 0x2545F4914F6CDD1Dull + 1};
  Eigen::VectorXd u(dim);
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < samples; ++s) {
    double len = 0;
    do {
      for (int i = 0; i < dim; ++i) u[i] = rng.normal();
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
  const int limit = qhull ? kMaxWrenchesQhull : kMaxWrenchesFast;
  if (n > limit)
    throw std::invalid_argument("wrench_count: " + std::to_string(n) + " primitive wrenches exceed the " +
                                toString(options.method) + " method's limit of " + std::to_string(limit) +
                                (qhull ? " (use --method fast, or fewer contacts or cone_edges)" : ""));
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

  // Metrics needing a hull beyond the Qhull limits are skipped (default set) or rejected.
  const long hull_points = options.explicit_metrics ? options.max_hull_points
                                                    : std::min(options.max_hull_points, options.default_hull_points);
  auto skip = [&](Metric m, const std::string& why) {
    if (options.explicit_metrics) throw std::invalid_argument(std::string(metricName(m)) + ": " + why);
    r.notes.push_back(std::string(metricName(m)) + " skipped: " + why +
                      " (name it in --metrics to compute it up to the larger limit)");
  };

  if (want & (kForceClosure | kEpsilonL1)) {
    const double eps = (want & kEpsilonL1) ? (qhull ? epsilonL1Qhull(We) : epsilonL1Fast(We)) : -1;
    if (want & kEpsilonL1) {
      r.epsilon_l1 = eps;
      r.computed |= kEpsilonL1;
    }
    if (want & kForceClosure) {
      r.force_closure = eps >= 0 ? eps > 0 : (qhull ? forceClosureQhull(W) : forceClosureFast(W));
      r.computed |= kForceClosure;
    }
  }
  if (want & kEpsilonLinf) {
    try {
      r.epsilon_linf = qhull ? epsilonLinfQhull(sete, hull_points) : epsilonLinfFast(sete);
      r.computed |= kEpsilonLinf;
    } catch (const std::invalid_argument& e) {
      skip(kEpsilonLinf, e.what());
    }
  }
  if (want & kVolumeL1) {
    if (n > kMaxWrenchesQhull) {
      skip(kVolumeL1, "the volume needs the whole hull (Qhull), limited to " +
                          std::to_string(kMaxWrenchesQhull) + " wrenches");
    } else {
      r.volume_l1 = volumeL1(W);
      r.computed |= kVolumeL1;
    }
  }
  if (want & kVolumeLinf) {
    try {
      r.volume_linf = volumeLinf(set, hull_points);
      r.computed |= kVolumeLinf;
    } catch (const std::invalid_argument& e) {
      skip(kVolumeLinf, e.what());
    }
  }
  if (want & (kIsotropy | kSigmaMin | kDetGGt)) {
    const Eigen::MatrixXd WWt = W * W.transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(WWt, Eigen::EigenvaluesOnly);
    const Eigen::VectorXd ev = es.eigenvalues().cwiseMax(0.0);  // ascending
    const double smin = std::sqrt(ev[0]);
    const double smax = std::sqrt(ev[ev.size() - 1]);
    r.sigma_min = smin;
    r.isotropy = smax > 0 ? smin / smax : 0.0;
    r.det_ggt = std::sqrt(ev.prod());
    r.computed |= want & (kIsotropy | kSigmaMin | kDetGGt);
  }
  if (want & kEpsilonSampled) {
    // The sampled minimum is an upper bound that stays positive for flat GWSs (no sample hits
    // the exact separating direction); like every epsilon it is 0 when not force-closure.
    const bool fc = (r.computed & kForceClosure) ? r.force_closure
                                                 : (qhull ? forceClosureQhull(W) : forceClosureFast(W));
    r.epsilon_sampled = fc ? epsilonSampled(We, options.epsilon_samples, options.seed) : 0.0;
    r.epsilon_samples = options.epsilon_samples;
    r.computed |= kEpsilonSampled;
  }
  if ((want & kTaskResistance) && options.task_wrench) {
    Eigen::VectorXd u = *options.task_wrench;
    u.tail(set.dim == 6 ? 3 : 1) *= set.torque_scale;  // into GWS coordinates
    r.task_resistance = qhull ? taskResistanceQhull(W, u) : taskResistanceFast(W, u);
    r.computed |= kTaskResistance;
  }
  return r;
}

QualityResult evaluate(const std::vector<Contact>& contacts, const WrenchOptions& wrench_options,
                       const QualityOptions& options) {
  return evaluate(primitiveWrenches(contacts, wrench_options), options);
}

}  // namespace graspsynth::quality
