// Physical units of a wrench set (N, N m, each contact at its max_normal_force) and the
// friction margin min_friction (see gws.hpp).
#include "graspsynth/quality/gws.hpp"

#include <algorithm>
#include <cmath>

namespace graspsynth::quality {
namespace {

// Columns of contact i scaled to unit normal force times `factor[i]` (1 when not given).
Eigen::MatrixXd unitNormalColumns(const WrenchSet& set, const std::vector<double>& factor) {
  Eigen::MatrixXd W = set.wrenches;
  for (int i = 0; i < set.contactCount(); ++i) {
    const double f = factor.empty() ? 1.0 : factor[static_cast<std::size_t>(i)];
    for (int j = set.contact_begin[i]; j < set.contact_begin[i + 1]; ++j)
      W.col(j) *= f / (set.normal_force.size() == 0 ? 1.0 : set.normal_force[j]);
  }
  return W;
}

}  // namespace

WrenchSet physicalWrenches(const WrenchSet& set) {
  WrenchSet p = set;
  Eigen::MatrixXd W = unitNormalColumns(set, set.max_normal_force);
  W.bottomRows(set.dim == 6 ? 3 : 1) /= set.torque_scale;
  p.torque_scale = 1.0;
  p.normal_force = Eigen::RowVectorXd::Ones(set.size());
  // A force group's contacts become one budget: their columns side by side, one "contact" of the
  // result (conv of 0 and all of them: normal forces summing to at most the group's limit).
  // Groups in the order of their first contact; ungrouped contacts keep their own.
  const int m = set.contactCount();
  const bool grouped = static_cast<int>(set.force_group.size()) == m;  // else no groups
  std::vector<int> order;  // contacts, each group's together
  std::vector<int> begin_of{0};
  std::vector<double> limit;
  std::vector<bool> placed(static_cast<std::size_t>(m), false);
  for (int i = 0; i < m; ++i) {
    if (placed[static_cast<std::size_t>(i)]) continue;
    const int g = grouped ? set.force_group[static_cast<std::size_t>(i)] : -1;
    int columns = 0;
    for (int j = i; j < m; ++j) {
      const bool member = j == i || (g >= 0 && set.force_group[static_cast<std::size_t>(j)] == g);
      if (!member) continue;
      placed[static_cast<std::size_t>(j)] = true;
      order.push_back(j);
      columns += set.contact_begin[j + 1] - set.contact_begin[j];
    }
    begin_of.push_back(begin_of.back() + columns);
    limit.push_back(set.max_normal_force.empty() ? 1.0 : set.max_normal_force[static_cast<std::size_t>(i)]);
  }
  if (static_cast<int>(begin_of.size()) - 1 == m) {  // no group holds two contacts
    p.wrenches = std::move(W);
    return p;
  }
  p.wrenches.resize(W.rows(), W.cols());
  int col = 0;
  for (const int j : order) {
    const int b = set.contact_begin[j], n = set.contact_begin[j + 1] - b;
    p.wrenches.middleCols(col, n) = W.middleCols(b, n);
    col += n;
  }
  p.contact_begin = std::move(begin_of);
  p.max_normal_force = std::move(limit);
  p.mu.clear();  // a group's contacts may differ in friction; no metric reads it from this set
  p.force_group.clear();
  return p;
}

MinFriction minFriction(const WrenchSet& set, bool qhull) {
  // Unit-normal columns: each contact's columns average to its normal-force wrench w_n (the k
  // edges n + mu t_j average to n; the torsion pair to n with no extra moment), and a column
  // with friction scaled by t is w_n + t (w - w_n).
  const Eigen::MatrixXd W = unitNormalColumns(set, {});
  Eigen::MatrixXd Wn(W.rows(), W.cols());
  for (int i = 0; i < set.contactCount(); ++i) {
    const int b = set.contact_begin[i], e = set.contact_begin[i + 1];
    const Eigen::VectorXd mean = W.middleCols(b, e - b).rowwise().mean();
    Wn.middleCols(b, e - b) = mean.replicate(1, e - b);
  }
  const Eigen::MatrixXd D = W - Wn;
  auto closure = [&](double t) {
    const Eigen::MatrixXd Wt = Wn + t * D;
    return qhull ? forceClosureQhull(Wt) : forceClosureFast(Wt);
  };
  double mu_max = 0.0;
  for (double mu : set.mu) mu_max = std::max(mu_max, mu);
  MinFriction r;
  if (closure(0.0)) {
    r.found = true;
    return r;
  }
  if (!(mu_max > 0)) return r;  // no friction to scale
  double lo = 0.0, hi = kMaxFriction / mu_max;
  if (closure(1.0)) hi = 1.0;
  else if (!closure(hi)) return r;
  else lo = 1.0;
  const double tol = kMinFrictionTol;  // in units of t: kMinFrictionTol x mu_max in mu
  while (hi - lo > tol) {
    const double mid = 0.5 * (lo + hi);
    (closure(mid) ? hi : lo) = mid;
  }
  r.found = true;
  r.mu = hi * mu_max;
  return r;
}

}  // namespace graspsynth::quality
