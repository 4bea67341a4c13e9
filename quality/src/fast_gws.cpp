// Fast exact GWS algorithms: an inner polytope grown by support queries (beneath-beyond updates
// of a simplicial hull) until its facet nearest the origin (or hit by a ray) is a facet of the
// GWS. Zheng & Qian, "Improving grasp quality evaluation", IEEE T-RO 2013; the EPA idea of
// van den Bergen. Only facets near the origin are ever built, so the cost grows slowly with N.
//
// Correctness argument used throughout: the inner polytope P is the convex hull of support points
// of the GWS K, so P is inside K. If a facet (n, b) of P satisfies h_K(n) <= b (+ tol), its plane
// supports K. For the facet of P nearest the origin that gives dist(0, boundary K) = b.
#include "graspsynth/quality/gws.hpp"

#include "graspsynth/core/simd.hpp"

#include <Eigen/Dense>
#if GRASPSYNTH_X86_SIMD
#include <immintrin.h>
#endif

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace graspsynth::quality {
namespace {

// Relative tolerances, multiplied by the largest wrench norm.
constexpr double kRankTol = 1e-10;     // affine rank detection
constexpr double kFacetTol = 1e-11;    // visibility and "support reached the facet"
constexpr double kClosureTol = 1e-10;  // origin must be this far inside to be force-closure

// Raised when the incremental hull becomes topologically inconsistent (numerical trouble); the
// public functions then fall back to the Qhull reference.
struct Inconsistent {};

template <int D>
using Vec = Eigen::Matrix<double, D, 1>;

// A support oracle returns h(u) = max over K of <u, x>, the maximiser and a key identifying it.
template <int D>
struct SupportPoint {
  double h;
  Vec<D> point;
  std::uint64_t key;
};

// Support of conv(columns of W).
template <int D>
struct ConvSupport {
  const Eigen::Matrix<double, D, Eigen::Dynamic>& W;
  SupportPoint<D> operator()(const Vec<D>& u) const {
    const Eigen::Index n = W.cols();
    Eigen::Index best = 0;
    double h = u.dot(W.col(0));
    for (Eigen::Index j = 1; j < n; ++j) {
      const double v = u.dot(W.col(j));
      if (v > h) {
        h = v;
        best = j;
      }
    }
    return {h, W.col(best), static_cast<std::uint64_t>(best)};
  }
};

// Support of sum_i conv({0} U W_i): sum of per-contact maximisers (or 0).
template <int D>
struct MinkowskiSupport {
  const Eigen::Matrix<double, D, Eigen::Dynamic>& W;
  const std::vector<int>& begin;
  SupportPoint<D> operator()(const Vec<D>& u) const {
    SupportPoint<D> s{0.0, Vec<D>::Zero(), 1469598103934665603ull};
    const int m = static_cast<int>(begin.size()) - 1;
    for (int i = 0; i < m; ++i) {
      int best = -1;
      double h = 0.0;
      for (int j = begin[i]; j < begin[i + 1]; ++j) {
        const double v = u.dot(W.col(j));
        if (v > h) {
          h = v;
          best = j;
        }
      }
      if (best >= 0) {
        s.h += h;
        s.point += W.col(best);
      }
      s.key = (s.key ^ static_cast<std::uint64_t>(best + 1)) * 1099511628211ull;
    }
    return s;
  }
};

// Gauss-Jordan inverse with partial pivoting, fixed size (Eigen's 6x6 inverse goes through a
// generic LU that costs several times more). M is well conditioned here: its columns were chosen
// to be far from each other's span.
template <int D>
Eigen::Matrix<double, D, D> invert(Eigen::Matrix<double, D, D> A) {
  Eigen::Matrix<double, D, D> X = Eigen::Matrix<double, D, D>::Identity();
  for (int c = 0; c < D; ++c) {
    int piv = c;
    for (int r = c + 1; r < D; ++r)
      if (std::abs(A(r, c)) > std::abs(A(piv, c))) piv = r;
    if (!(std::abs(A(piv, c)) > 0)) throw Inconsistent{};
    if (piv != c) {
      A.row(c).swap(A.row(piv));
      X.row(c).swap(X.row(piv));
    }
    const double inv = 1.0 / A(c, c);
    A.row(c) *= inv;
    X.row(c) *= inv;
    for (int r = 0; r < D; ++r) {
      if (r == c) continue;
      const double f = A(r, c);
      if (f == 0) continue;
      A.row(r) -= f * A.row(c);
      X.row(r) -= f * X.row(c);
    }
  }
  return X;
}

// D+1 points of K (with their support keys), the vertices of a simplex.
template <int D>
struct Simplex {
  std::array<Vec<D>, D + 1> pts;
  std::array<std::uint64_t, D + 1> keys;
};

template <int D>
class InnerPolytope {
 public:
  struct Facet {
    std::array<int, D> v;   // vertex indices
    std::array<int, D> nb;  // nb[i]: the facet across the ridge opposite v[i]
    Vec<D> n;               // unit outward normal
    double b;               // offset: n . x = b on the facet
    bool alive;
  };

  void reset(double scale) {
    pts_.clear();
    keys_.clear();
    facets_.clear();
    heap_.clear();
    scale_ = scale;
    eps_ = kFacetTol * scale;
    gauge_ = false;
  }

  // From now on facets are ordered by b / |mask .* n| (the distance of the facet's plane from
  // the origin measured in the subspace the mask selects) instead of b. Needs every live facet
  // at b > 0 (the origin inside).
  void setGauge(const Vec<D>& mask) {
    gauge_ = true;
    mask_ = mask;
    heap_.clear();
    for (int f = 0; f < static_cast<int>(facets_.size()); ++f)
      if (facets_[f].alive) push(f);
  }
  double keyOf(const Facet& F) const {
    if (!gauge_) return F.b;
    const double g = F.n.cwiseProduct(mask_).norm();
    return g > 0 ? F.b / g : std::numeric_limits<double>::infinity();
  }

  // Builds the initial simplex from D+1 affinely independent candidate columns, chosen greedily
  // to be large. Returns false when the candidates do not span D dimensions.
  template <class Candidates>
  bool initSimplex(const Candidates& C, const std::vector<std::uint64_t>& ckeys) {
    Simplex<D> S;
    if (!chooseGreedy(C, ckeys, S)) return false;
    initSimplex(S);
    return true;
  }

  // D+1 affinely independent candidate columns, chosen greedily to be large; false when the
  // candidates do not span D dimensions.
  template <class Candidates>
  bool chooseGreedy(const Candidates& C, const std::vector<std::uint64_t>& ckeys, Simplex<D>& S) {
    const Eigen::Index n = C.cols();
    if (n < D + 1) return false;
    std::array<Eigen::Index, D + 1> chosen{};
    // First: the candidate farthest from the candidates' mean. Fixed-size loops: this runs once
    // per call and must not allocate.
    Vec<D> mean = Vec<D>::Zero();
    for (Eigen::Index j = 0; j < n; ++j) mean += C.col(j);
    mean /= static_cast<double>(n);
    double far_d = -1;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double d = (C.col(j) - mean).squaredNorm();
      if (d > far_d) far_d = d, chosen[0] = j;
    }
    // Residuals of every candidate against the affine hull of the chosen ones, updated by one
    // projection per round (modified Gram-Schmidt).
    const double rank_tol = kRankTol * scale_;
    res_.resize(D, n);
    for (Eigen::Index j = 0; j < n; ++j) res_.col(j) = C.col(j) - C.col(chosen[0]);
    for (int r = 0; r < D; ++r) {
      double best_d = -1;
      Eigen::Index far = 0;
      for (Eigen::Index j = 0; j < n; ++j) {
        const double d = res_.col(j).squaredNorm();
        if (d > best_d) best_d = d, far = j;
      }
      if (!(std::sqrt(best_d) > rank_tol)) return false;
      chosen[r + 1] = far;
      const Vec<D> q = res_.col(far) / std::sqrt(best_d);
      for (Eigen::Index j = 0; j < n; ++j) res_.col(j) -= q.dot(res_.col(j)) * q;
    }
    for (int i = 0; i <= D; ++i) {
      S.pts[i] = C.col(chosen[i]);
      S.keys[i] = ckeys[chosen[i]];
    }
    return true;
  }

  // The simplex of S as the whole polytope (S affinely independent).
  void initSimplex(const Simplex<D>& S) {
    for (int i = 0; i <= D; ++i) {
      pts_.push_back(S.pts[i]);
      keys_.push_back(S.keys[i]);
    }
    interior_.setZero();
    for (int i = 0; i <= D; ++i) interior_ += pts_[i];
    interior_ /= (D + 1);
    // Facet i omits vertex i; its neighbour across the ridge omitting vertex j is facet j.
    // Normals from one inverse: with M = [v_1 - v_0 ... v_D - v_0], row i-1 of M^-1 is normal to
    // the facet omitting v_i, and minus the sum of the rows to the facet omitting v_0.
    Eigen::Matrix<double, D, D> M;
    for (int i = 1; i <= D; ++i) M.col(i - 1) = pts_[i] - pts_[0];
    const Eigen::Matrix<double, D, D> Minv = invert(M);
    for (int i = 0; i <= D; ++i) {
      Facet f;
      int s = 0;
      for (int j = 0; j <= D; ++j) {
        if (j == i) continue;
        f.v[s] = j;
        f.nb[s] = j;
        ++s;
      }
      Vec<D> nrm = i == 0 ? Vec<D>(-Minv.colwise().sum().transpose()) : Vec<D>(Minv.row(i - 1).transpose());
      const double len = nrm.norm();
      if (!(len > 0) || !std::isfinite(len)) throw Inconsistent{};
      setPlane(f, nrm / len, pts_[f.v[0]]);
      facets_.push_back(f);
      push(static_cast<int>(facets_.size()) - 1);
    }
  }

  // Pops the live facet with the smallest offset.
  int popMin() {
    while (!heap_.empty()) {
      std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
      const int f = heap_.back().second;
      heap_.pop_back();
      if (facets_[f].alive) return f;
    }
    throw Inconsistent{};
  }
  void pushBack(int f) { push(f); }

  const Facet& facet(int f) const { return facets_[f]; }
  int facetCount() const { return static_cast<int>(facets_.size()); }
  bool hasKey(std::uint64_t key) const {
    return std::find(keys_.begin(), keys_.end(), key) != keys_.end();
  }
  double eps() const { return eps_; }

  // Adds point p, which the live facet `seen` sees strictly. Beneath-beyond update.
  void addPoint(const Vec<D>& p, std::uint64_t key, int seen) {
    const int pi = static_cast<int>(pts_.size());
    if (pi >= 65535) throw Inconsistent{};  // ridge keys pack vertex indices in 16 bits
    pts_.push_back(p);
    keys_.push_back(key);
    // Visible facets: flood from `seen`.
    visible_.clear();
    stack_.clear();
    stack_.push_back(seen);
    mark_.resize(facets_.size(), 0);
    std::fill(mark_.begin(), mark_.end(), 0);
    mark_[seen] = 1;
    while (!stack_.empty()) {
      const int f = stack_.back();
      stack_.pop_back();
      visible_.push_back(f);
      for (int s = 0; s < D; ++s) {
        const int g = facets_[f].nb[s];
        if (mark_[g]) continue;
        const Facet& fg = facets_[g];
        if (fg.n.dot(p) - fg.b > eps_) {
          mark_[g] = 1;
          stack_.push_back(g);
        } else {
          mark_[g] = 2;  // seen, not visible
        }
      }
    }
    // New facets over the horizon ridges.
    ridges_.clear();
    const int first_new = static_cast<int>(facets_.size());
    for (int f : visible_) {
      for (int s = 0; s < D; ++s) {
        const int g = facets_[f].nb[s];
        if (mark_[g] == 1) continue;
        Facet nf;
        int t = 0;
        for (int u = 0; u < D; ++u)
          if (u != s) nf.v[t++] = facets_[f].v[u];
        nf.v[D - 1] = pi;
        nf.nb[D - 1] = g;
        makeFacetFromRidge(nf, facets_[f], facets_[g], p);
        const int id = static_cast<int>(facets_.size());
        // Point g's back-reference from f to the new facet.
        bool found = false;
        for (int u = 0; u < D; ++u) {
          if (facets_[g].nb[u] == f) {
            facets_[g].nb[u] = id;
            found = true;
            break;
          }
        }
        if (!found) throw Inconsistent{};
        facets_.push_back(nf);
        // Facet vertex lists stay sorted (the new point has the largest index), so the key of the
        // ridge opposite v[u] is the other D-2 indices in order, packed 16 bits each.
        for (int u = 0; u < D - 1; ++u) {
          std::uint64_t key = 0;
          for (int z = 0; z < D - 1; ++z)
            if (z != u) key = (key << 16) | static_cast<std::uint64_t>(nf.v[z]);
          ridges_.push_back({key, id, u});
        }
      }
    }
    for (int f : visible_) facets_[f].alive = false;
    linkNewFacets();
    for (int id = first_new; id < static_cast<int>(facets_.size()); ++id) push(id);
    if (facets_.size() > 2000000) throw Inconsistent{};
  }

 private:
  struct Ridge {
    std::uint64_t key;
    int facet;
    int slot;
  };
  struct Slot {
    std::uint64_t key = 0;
    int facet = 0;
    int facet_slot = 0;
    unsigned stamp = 0;
    bool matched = false;
  };

  void makeFacet(Facet& f) const {
    Eigen::Matrix<double, D, D - 1> A;
    const Vec<D>& v0 = pts_[f.v[0]];
    for (int i = 1; i < D; ++i) A.col(i - 1) = pts_[f.v[i]] - v0;
    Vec<D> n;
    if constexpr (D == 3) {
      n = A.col(0).cross(A.col(1));
    } else {
      Eigen::HouseholderQR<Eigen::Matrix<double, D, D - 1>> qr(A);
      n = qr.householderQ() * Vec<D>::Unit(D - 1);
    }
    const double len = n.norm();
    if (!(len > 0)) throw Inconsistent{};
    setPlane(f, n / len, v0);
  }

  // Sets the facet's plane from a unit normal and a point on it, oriented away from the interior.
  void setPlane(Facet& f, const Vec<D>& unit_normal, const Vec<D>& on_plane) const {
    f.n = unit_normal;
    f.b = unit_normal.dot(on_plane);
    if (unit_normal.dot(interior_) > f.b) {
      f.n = -f.n;
      f.b = -f.b;
    }
    f.alive = true;
  }

  // The new facet through a horizon ridge and p: its normal lies in the plane of the normals of
  // the visible facet and the hidden facet that share that ridge (both are orthogonal to the
  // ridge), and is orthogonal to p - ridge vertex. Falls back to the full computation when that
  // combination is ill-conditioned.
  void makeFacetFromRidge(Facet& f, const Facet& vis, const Facet& hid, const Vec<D>& p) const {
    const Vec<D>& r0 = pts_[f.v[0]];
    const Vec<D> d = p - r0;
    const double dv = vis.n.dot(d);
    const double dh = hid.n.dot(d);
    Vec<D> n = dv * hid.n - dh * vis.n;
    const double len = n.norm();
    if (!(len > 1e-6 * (std::abs(dv) + std::abs(dh)))) {
      makeFacet(f);
      return;
    }
    setPlane(f, n * (1.0 / len), r0);
  }

  // Links the new facets to each other: each ridge key must appear exactly twice. An
  // open-addressing table, stamped per call so it never needs clearing.
  void linkNewFacets() {
    std::size_t size = 16;
    int bits = 4;
    while (size < 2 * ridges_.size()) size *= 2, ++bits;
    if (table_.size() < size) table_.assign(size, Slot{});
    ++stamp_;
    const std::size_t mask = size - 1;
    std::size_t open = 0;
    for (const Ridge& r : ridges_) {
      std::size_t h = static_cast<std::size_t>((r.key * 0x9E3779B97F4A7C15ull) >> (64 - bits));
      for (;; h = (h + 1) & mask) {
        Slot& slot = table_[h];
        if (slot.stamp != stamp_) {  // empty: the first of the pair
          slot = {r.key, r.facet, r.slot, stamp_, false};
          ++open;
          break;
        }
        if (slot.key == r.key) {
          if (slot.matched) throw Inconsistent{};  // a third facet on one ridge
          facets_[slot.facet].nb[slot.facet_slot] = r.facet;
          facets_[r.facet].nb[r.slot] = slot.facet;
          slot.matched = true;
          --open;
          break;
        }
      }
    }
    if (open != 0) throw Inconsistent{};
  }

  void push(int f) {
    heap_.emplace_back(keyOf(facets_[f]), f);
    std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
  }

  std::vector<Vec<D>, Eigen::aligned_allocator<Vec<D>>> pts_;
  std::vector<std::uint64_t> keys_;  // few vertices: a linear scan beats hashing
  std::vector<Facet, Eigen::aligned_allocator<Facet>> facets_;
  std::vector<std::pair<double, int>> heap_;
  std::vector<int> visible_, stack_;
  std::vector<char> mark_;
  std::vector<Ridge> ridges_;
  std::vector<Slot> table_;
  unsigned stamp_ = 0;
  Eigen::Matrix<double, D, Eigen::Dynamic> res_;
  Vec<D> interior_ = Vec<D>::Zero();
  double scale_ = 1.0;
  double eps_ = 0.0;
  bool gauge_ = false;
  Vec<D> mask_ = Vec<D>::Ones();
};

template <int D>
InnerPolytope<D>& workspace(double scale) {
  thread_local InnerPolytope<D> poly;
  poly.reset(scale);
  return poly;
}

enum class Goal {
  ForceClosure,  // a positive number when the origin is interior, else 0; P may stay unbuilt
  Inside,        // the same, with P built and containing the origin (for a further search)
  Epsilon        // the distance from the origin to the boundary (0 when not interior)
};

enum class Walk { Inside, Outside, GaveUp };

// A ray walk to the origin through simplices of points of K (Gilbert-style ray casting; each
// step is the simplex method's basis exchange with the support oracle as its pricing step).
// It keeps D+1 affinely independent points of K and the inverse of A = [points; 1 ... 1], whose
// row i gives the barycentric coordinate lambda_i(x) = A^-1_i (x; 1), and follows the segment
// from the first simplex's centroid c to the origin. Where the segment leaves the simplex through
// the facet opposite vertex i, the support point along that facet's outward normal replaces
// vertex i: the segment goes on inside the new simplex, so the exit parameter t only grows.
// Once the origin is inside, but on or within closure_tol of a facet (common: a hard contact's
// wrenches span a 3-D subspace through the origin), the support point along that facet's normal
// enters by the simplex method's ratio test, which keeps the origin inside; degenerate ratio
// tests could cycle, hence the step limit. Every answer is certified:
//   Inside:  the origin is in the simplex, at least closure_tol from each facet (margin = the least);
//   Outside: a plane supporting K passes within closure_tol of the origin or separates it;
//   GaveUp:  ill-conditioned or too many steps (S undefined).
// A few steps and no facet bookkeeping, where the inner polytope would build dozens of facets.
template <int D, class Support>
Walk walkToOrigin(const Support& support, Simplex<D>& S, double scale, double& margin) {
  constexpr int N = D + 1;
  Eigen::Matrix<double, N, N> A;
  Vec<D> c = Vec<D>::Zero();
  for (int i = 0; i < N; ++i) {
    A.template block<D, 1>(0, i) = S.pts[i];
    A(D, i) = 1.0;
    c += S.pts[i];
  }
  c /= N;
  Eigen::Matrix<double, N, N> Ainv;
  try {
    Ainv = invert<N>(A);
  } catch (const Inconsistent&) {
    return Walk::GaveUp;
  }
  const double closure_tol = kClosureTol * scale;
  const double cond_tol = 1e-6 * scale;  // smallest vertex height over its facet
  double t = 0;                           // the segment's point (1 - t) c is in the simplex
  for (int step = 0; step < 4 * N; ++step) {
    // lambda at the origin and at c; the segment leaves through the facet whose coordinate
    // reaches zero first.
    const Eigen::Matrix<double, N, 1> l0 = Ainv.col(D);
    const Eigen::Matrix<double, N, 1> lc = Ainv.template leftCols<D>() * c + l0;
    int exit = -1;
    double t_exit = 1.0;
    for (int i = 0; i < N; ++i) {
      if (!(l0[i] < 0)) continue;
      const double ti = std::max(t, lc[i] / (lc[i] - l0[i]));
      if (exit < 0 || ti < t_exit) exit = i, t_exit = ti;
    }
    const bool inside = exit < 0;
    double b = 0;
    Vec<D> n;
    if (!inside) {
      t = t_exit;
      const double g = Ainv.template block<1, D>(exit, 0).norm();
      if (!(g * cond_tol < 1.0)) return Walk::GaveUp;  // vertex height 1 / g: too flat to trust
      n = -Ainv.template block<1, D>(exit, 0).transpose() / g;
      b = l0[exit] / g;  // the facet's plane: n.x = b (b < 0: the origin beyond it)
    } else {
      // The origin is in the simplex: done when it is clear of every facet.
      int near = -1;
      double near_g = 0;
      margin = std::numeric_limits<double>::infinity();
      for (int i = 0; i < N; ++i) {
        const double g = Ainv.template block<1, D>(i, 0).norm();
        if (!(g * cond_tol < 1.0)) return Walk::GaveUp;  // too flat to trust
        if (l0[i] / g < margin) margin = l0[i] / g, near = i, near_g = g;
      }
      if (margin > closure_tol) return Walk::Inside;
      n = -Ainv.template block<1, D>(near, 0).transpose() / near_g;
      b = margin;
      exit = near;
    }
    const SupportPoint<D> sp = support(n);
    if (sp.h <= closure_tol || sp.h - b <= kFacetTol * scale) return Walk::Outside;
    if (!(sp.h - b > cond_tol)) return Walk::GaveUp;
    Eigen::Matrix<double, N, 1> a;
    a.template head<D>() = sp.point;
    a(D) = 1.0;
    const Eigen::Matrix<double, N, 1> u = Ainv * a;  // lambda(p); u(exit) < 0
    int leave = exit;
    if (inside) {
      // The origin stays in the simplex (the simplex method's ratio test): p enters, the vertex
      // j with u(j) > 0 that minimises lambda_j(0) / u(j) leaves.
      leave = -1;
      double best = 0;
      for (int i = 0; i < N; ++i) {
        if (!(u[i] > 0)) continue;
        const double r = l0[i] / u[i];
        if (leave < 0 || r < best) leave = i, best = r;
      }
      if (leave < 0) return Walk::GaveUp;
    }
    // Exchange column `leave` for (p; 1).
    const double pivot = u(leave);
    if (!(std::abs(pivot) > 0)) return Walk::GaveUp;
    Ainv.row(leave) /= pivot;
    for (int r = 0; r < N; ++r)
      if (r != leave) Ainv.row(r) -= u(r) * Ainv.row(leave);
    S.pts[leave] = sp.point;
    S.keys[leave] = sp.key;
  }
  return Walk::GaveUp;
}

// The walk from D+1 candidate columns spread evenly over C (cheap; contacts' columns are
// contiguous, so this takes a few of each; the offset skips column 0, the origin among the
// L-infinity candidates), then from the greedy choice if that gave up.
template <int D, class Support, class Candidates>
Walk startWalk(InnerPolytope<D>& poly, const Support& support, const Candidates& C,
               const std::vector<std::uint64_t>& ckeys, double scale, Simplex<D>& S,
               double& margin) {
  const Eigen::Index n = C.cols();
  if (n < D + 1) return Walk::GaveUp;
  for (int i = 0; i <= D; ++i) {
    const Eigen::Index j = (i * n + n / 2) / (D + 1);
    S.pts[i] = C.col(j);
    S.keys[i] = ckeys[j];
  }
  Walk w = walkToOrigin<D>(support, S, scale, margin);
  if (w != Walk::GaveUp) return w;
  if (!poly.chooseGreedy(C, ckeys, S)) return Walk::Outside;  // rank < D: flat GWS
  return walkToOrigin<D>(support, S, scale, margin);
}

// Runs the inner-polytope growth (after the simplex walk). Returns what `goal` says.
template <int D, class Support, class Candidates>
double growToOrigin(InnerPolytope<D>& poly, const Support& support, const Candidates& C,
                    const std::vector<std::uint64_t>& ckeys, double scale, Goal goal) {
  Simplex<D> S;
  double margin = 0;
  const Walk w = startWalk<D>(poly, support, C, ckeys, scale, S, margin);
  if (w == Walk::Outside) return 0.0;
  if (w == Walk::Inside && goal == Goal::ForceClosure) return margin;
  if (w == Walk::Inside) poly.initSimplex(S);
  else if (!poly.initSimplex(C, ckeys)) return 0.0;  // rank < D: flat GWS
  const double closure_tol = kClosureTol * scale;
  for (;;) {
    const int f = poly.popMin();
    const auto& F = poly.facet(f);
    if (goal != Goal::Epsilon && F.b > closure_tol) {  // origin inside P
      poly.pushBack(f);
      return F.b;
    }
    const SupportPoint<D> s = support(F.n);
    if (s.h - F.b <= poly.eps() || poly.hasKey(s.key)) {
      // The facet's plane supports the GWS: F.b is the distance to the boundary (signed).
      return F.b > closure_tol ? F.b : 0.0;
    }
    poly.addPoint(s.point, s.key, f);
  }
}

template <int D>
Eigen::Matrix<double, D, Eigen::Dynamic> fixedRows(const Eigen::Ref<const Eigen::MatrixXd>& W) {
  return W;
}

double wrenchScale(const Eigen::Ref<const Eigen::MatrixXd>& W) {
  const double s = W.colwise().norm().maxCoeff();
  return s > 0 ? s : 1.0;
}

void checkDim(const Eigen::Ref<const Eigen::MatrixXd>& W) {
  if (W.rows() != 3 && W.rows() != 6)
    throw std::invalid_argument("wrench matrix: " + std::to_string(W.rows()) +
                                " rows, expected 3 (planar) or 6");
  if (W.cols() == 0) throw std::invalid_argument("wrench matrix: no wrenches");
}

// The wrenches with fixed rows and their keys (the column indices), in per-thread buffers that
// keep their capacity: a force-closure test is short enough for two allocations to show.
template <int D>
const Eigen::Matrix<double, D, Eigen::Dynamic>& fixedRowsOf(const Eigen::Ref<const Eigen::MatrixXd>& Wd,
                                                           const std::vector<std::uint64_t>*& keys) {
  thread_local Eigen::Matrix<double, D, Eigen::Dynamic> W;
  thread_local std::vector<std::uint64_t> column_keys;
  W = Wd;
  while (column_keys.size() < static_cast<std::size_t>(W.cols())) column_keys.push_back(column_keys.size());
  column_keys.resize(W.cols());
  keys = &column_keys;
  return W;
}

template <int D>
double convGoal(const Eigen::Ref<const Eigen::MatrixXd>& Wd, Goal goal) {
  const std::vector<std::uint64_t>* keys = nullptr;
  const Eigen::Matrix<double, D, Eigen::Dynamic>& W = fixedRowsOf<D>(Wd, keys);
  const double scale = wrenchScale(Wd);
  return growToOrigin<D>(workspace<D>(scale), ConvSupport<D>{W}, W, *keys, scale, goal);
}

// Candidates for the initial simplex of an L-infinity GWS: the origin and each single-contact
// wrench (all are points of it); keys as MinkowskiSupport would make them.
template <int D>
void minkowskiCandidates(const WrenchSet& set, const Eigen::Matrix<double, D, Eigen::Dynamic>& W,
                         Eigen::Matrix<double, D, Eigen::Dynamic>& C, std::vector<std::uint64_t>& keys) {
  const int m = set.contactCount();
  C.resize(D, W.cols() + 1);
  keys.resize(W.cols() + 1);
  auto keyOf = [&](int contact, int column) {
    std::uint64_t k = 1469598103934665603ull;
    for (int i = 0; i < m; ++i) k = (k ^ static_cast<std::uint64_t>(i == contact ? column + 1 : 0)) * 1099511628211ull;
    return k;
  };
  C.col(0).setZero();
  keys[0] = keyOf(-1, -1);
  for (int i = 0; i < m; ++i)
    for (int j = set.contact_begin[i]; j < set.contact_begin[i + 1]; ++j) {
      C.col(j + 1) = W.col(j);
      keys[j + 1] = keyOf(i, j);
    }
}

template <int D>
double linfEpsilon(const WrenchSet& set) {
  const Eigen::Matrix<double, D, Eigen::Dynamic> W = fixedRows<D>(set.wrenches);
  const double scale = wrenchScale(set.wrenches);
  Eigen::Matrix<double, D, Eigen::Dynamic> C;
  std::vector<std::uint64_t> keys;
  minkowskiCandidates<D>(set, W, C, keys);
  return growToOrigin<D>(workspace<D>(scale), MinkowskiSupport<D>{W, set.contact_begin}, C, keys,
                         scale, Goal::Epsilon);
}

// Distance from the origin to the boundary of the L-infinity GWS within the subspace selected by
// `mask` (force rows or torque rows): first grow P until the origin is strictly inside (else
// not force-closure: 0), then expand the facet nearest under b / |mask .* n| until its plane
// supports the GWS. The argument of the file header holds for any such facet distance: P is
// inside K, so P's smallest is <= K's, and a facet of P whose plane supports K bounds K's.
template <int D>
double linfGauge(const WrenchSet& set, const Vec<D>& mask) {
  const Eigen::Matrix<double, D, Eigen::Dynamic> W = fixedRows<D>(set.wrenches);
  const double scale = wrenchScale(set.wrenches);
  Eigen::Matrix<double, D, Eigen::Dynamic> C;
  std::vector<std::uint64_t> keys;
  minkowskiCandidates<D>(set, W, C, keys);
  InnerPolytope<D>& poly = workspace<D>(scale);
  const MinkowskiSupport<D> support{W, set.contact_begin};
  if (growToOrigin<D>(poly, support, C, keys, scale, Goal::Inside) <= 0) return 0.0;
  poly.setGauge(mask);
  for (;;) {
    const int f = poly.popMin();
    const auto& F = poly.facet(f);
    const double key = poly.keyOf(F);
    if (!std::isfinite(key)) throw Inconsistent{};  // a bounded P always has a finite one
    const SupportPoint<D> s = support(F.n);
    if (s.h - F.b <= poly.eps() || poly.hasKey(s.key)) return key;
    poly.addPoint(s.point, s.key, f);
  }
}

// ---------------------------------------------------------------------------------------------
// The slice method for the physical gauges of a 6-D set. The gauge is the inradius of the 3-D
// slice S = {x_R : x in K, x_Z = 0} (R the force rows and Z the torque rows for gravity, the
// other way round for torque). S's support h_S(d) = max d . x_R over x in K with x_Z = 0 is a
// small linear program in the contacts' coefficients: K = sum_i conv({0} U W_i) is
// {W lambda : lambda >= 0, sum_{j in contact i} lambda_j <= 1}. Its feasible region is the same
// for every direction, so one simplex tableau serves all the queries of a gauge, each starting
// from the previous optimum (a few pivots). The inradius is then the epsilon of S, found by the
// 3-D inner polytope (few facets) instead of the 6-D one (thousands). Exactness as in the file
// header: each support is an LP optimum, and the answer is a facet of P whose plane supports S.
// ---------------------------------------------------------------------------------------------

// The LP's support oracle over S. Rows: the 3 zero-row equalities (each scaled to unit largest
// entry), one capacity row per contact; then the reduced-cost row. Columns: the lambdas, the
// capacity slacks, 3 artificials (basic at 0 in the equality rows until a pivot takes them out;
// never re-entered), the right-hand side.
// Pivot of a row-major tableau of `n` rows of width w on (r, j). AVX2 where the CPU has it (the
// same operations, four at a time: results identical to the SSE2 version; no FMA).
GRASPSYNTH_AVX2_CLONES
void pivotRows(double* T, int n, int w, int r, int j) {
  double* pr = T + static_cast<std::ptrdiff_t>(r) * w;
  const double inv = 1.0 / pr[j];
  for (int c = 0; c < w; ++c) pr[c] *= inv;
  for (int k = 0; k < n; ++k) {
    double* pk = T + static_cast<std::ptrdiff_t>(k) * w;
    const double f = pk[j];
    if (k == r || f == 0) continue;
    for (int c = 0; c < w; ++c) pk[c] -= f * pr[c];
  }
}

// The largest of rc[0, n): four at a time in AVX2 where the CPU has it (max is exact, so the
// value is the same).
double largestPlain(const double* rc, int n) {
  double best = -std::numeric_limits<double>::infinity();
  for (int j = 0; j < n; ++j) best = std::max(best, rc[j]);
  return best;
}
#if GRASPSYNTH_X86_SIMD
__attribute__((target("avx2"))) double largestAvx2(const double* rc, int n) {
  __m256d m = _mm256_set1_pd(-std::numeric_limits<double>::infinity());
  int j = 0;
  for (; j + 4 <= n; j += 4) m = _mm256_max_pd(m, _mm256_loadu_pd(rc + j));
  alignas(32) double lanes[4];
  _mm256_store_pd(lanes, m);
  double best = std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3]));
  for (; j < n; ++j) best = std::max(best, rc[j]);
  return best;
}
double largest(const double* rc, int n) {
  static const bool avx2 = __builtin_cpu_supports("avx2");
  return avx2 ? largestAvx2(rc, n) : largestPlain(rc, n);
}
#else
double largest(const double* rc, int n) { return largestPlain(rc, n); }
#endif

// Dantzig's entering column: the first index of the largest of rc[0, n) when that exceeds
// `floor`, else -1.
int firstLargest(const double* rc, int n, double floor) {
  const double best = largest(rc, n);
  if (!(best > floor)) return -1;
  for (int j = 0;; ++j)
    if (rc[j] == best) return j;
}

class SliceLP {
 public:
  void init(const Eigen::Matrix<double, 6, Eigen::Dynamic>& W, const std::vector<int>& begin, bool force) {
    N_ = static_cast<int>(W.cols());
    m_ = static_cast<int>(begin.size()) - 1;
    rows_ = 3 + m_;
    cols_ = N_ + m_ + 3;
    WR_ = W.middleRows(force ? 0 : 3, 3);
    T_.setZero(rows_ + 1, cols_ + 1);
    for (int k = 0; k < 3; ++k) {
      const auto z = W.row((force ? 3 : 0) + k);
      const double s = z.cwiseAbs().maxCoeff();
      if (s > 0) T_.row(k).head(N_) = z / s;
      T_(k, N_ + m_ + k) = 1.0;
    }
    for (int i = 0; i < m_; ++i) {
      for (int j = begin[i]; j < begin[i + 1]; ++j) T_(3 + i, j) = 1.0;
      T_(3 + i, N_ + i) = 1.0;
      T_(3 + i, cols_) = 1.0;
    }
    basis_.resize(rows_);
    for (int k = 0; k < 3; ++k) basis_[k] = N_ + m_ + k;
    for (int i = 0; i < m_; ++i) basis_[3 + i] = N_ + i;
    c_.setZero(cols_ + 1);
    // A generous cap on pivots per query (Bland's rule after a run of degenerate pivots makes
    // cycling impossible; the cap guards against numerical trouble).
    max_pivots_ = 50 + 4 * (rows_ + cols_);
    saved_.resize(kSaved);
    saved_count_ = writes_ = 0;
    current_ = -1;
  }

  // h_S(d), the maximiser and a key of the optimal basis (order-independent). The simplex
  // starts from the optimal tableau of the earlier query whose direction is nearest d (kept for
  // the last kSaved queries): fewer pivots than from the last one, which a gauge's next
  // direction (another facet's normal) is often far from.
  SupportPoint<3> operator()(const Vec<3>& d) {
    if (saved_count_ > 0) {
      int nearest = current_;
      double nearest_dot = saved_[static_cast<std::size_t>(current_)].d.dot(d);
      for (int i = 0; i < saved_count_; ++i)
        if (const double x = saved_[static_cast<std::size_t>(i)].d.dot(d); x > nearest_dot) nearest = i, nearest_dot = x;
      if (nearest != current_) {
        T_ = saved_[static_cast<std::size_t>(nearest)].T;
        basis_ = saved_[static_cast<std::size_t>(nearest)].basis;
      }
    }
    SupportPoint<3> s = solve(d);
    current_ = writes_++ % kSaved;  // the oldest slot
    saved_count_ = std::min(writes_, kSaved);
    Saved& slot = saved_[static_cast<std::size_t>(current_)];
    slot.d = d;
    slot.T = T_;
    slot.basis = basis_;
    return s;
  }

 private:
  SupportPoint<3> solve(const Vec<3>& d) {
    c_.head(N_).noalias() = (d.transpose() * WR_).transpose();
    const double ctol = 1e-13 * c_.head(N_).cwiseAbs().maxCoeff();
    const int w = cols_ + 1;
    double* rc = T_.data() + static_cast<std::ptrdiff_t>(rows_) * w;
    for (int c = 0; c < w; ++c) rc[c] = c_[c];
    for (int r = 0; r < rows_; ++r)
      if (const double cb = c_[basis_[r]]; cb != 0) {
        const double* pr = T_.data() + static_cast<std::ptrdiff_t>(r) * w;
        for (int c = 0; c < w; ++c) rc[c] -= cb * pr[c];
      }
    const int enterable = N_ + m_;
    int degenerate = 0;
    for (int iter = 0;; ++iter) {
      if (iter > max_pivots_) throw Inconsistent{};
      // Entering: the largest reduced cost (Dantzig), or the first positive one (Bland).
      const bool bland = degenerate > 8;
      int enter = -1;
      if (bland) {
        for (int j = 0; j < enterable && enter < 0; ++j)
          if (rc[j] > ctol) enter = j;
      } else {
        enter = firstLargest(rc, enterable, ctol);
      }
      if (enter < 0) break;
      // Leaving: an artificial the column touches (at 0, a step of 0), else the ratio test,
      // ties to the smallest basic index.
      int leave = -1;
      double ratio = 0;
      for (int r = 0; r < rows_; ++r) {
        const double a = T_(r, enter);
        if (basis_[r] >= enterable) {
          if (std::abs(a) > kPivotTol && (leave < 0 || ratio > 0)) leave = r, ratio = 0;
          continue;
        }
        if (!(a > kPivotTol)) continue;
        const double t = std::max(0.0, T_(r, cols_)) / a;
        if (leave < 0 || t < ratio - kTieTol || (t <= ratio + kTieTol && basis_[r] < basis_[leave] &&
                                                 basis_[leave] < enterable))
          leave = r, ratio = t;
      }
      if (leave < 0) throw Inconsistent{};  // unbounded, impossible for a bounded S
      degenerate = ratio <= kTieTol ? degenerate + 1 : 0;
      pivot(leave, enter);
    }
    SupportPoint<3> s{0.0, Vec<3>::Zero(), 0};
    for (int r = 0; r < rows_; ++r) {
      const int j = basis_[r];
      if (j < N_) s.point += std::max(0.0, T_(r, cols_)) * WR_.col(j);
      std::uint64_t z = static_cast<std::uint64_t>(j + 1) * 0x9E3779B97F4A7C15ull;  // splitmix64
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s.key += z ^ (z >> 31);
    }
    s.h = d.dot(s.point);
    return s;
  }

 private:
  static constexpr double kPivotTol = 1e-9;  // rows have entries of order 1
  static constexpr int kSaved = 16;
  struct Saved {
    Vec<3> d;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> T;
    std::vector<int> basis;
  };
  std::vector<Saved> saved_;
  int saved_count_ = 0, writes_ = 0, current_ = -1;  // current_: the saved tableau T_ equals
  static constexpr double kTieTol = 1e-15;

  // pivotRows: plain loops over the row-major storage (the rows are short, a few dozen
  // entries, where Eigen's per-expression set-up cost as much as the arithmetic).
  void pivot(int r, int j) {
    pivotRows(T_.data(), rows_ + 1, cols_ + 1, r, j);
    basis_[r] = j;
  }

  int N_ = 0, m_ = 0, rows_ = 0, cols_ = 0, max_pivots_ = 0;
  Eigen::Matrix<double, 3, Eigen::Dynamic> WR_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> T_;  // row operations
  Eigen::VectorXd c_;
  std::vector<int> basis_;
};

// The inradius of the slice (0 when the slice has no interior around the origin). The
// candidates for the first simplex are the supports along the 6 axis directions, then along the
// normals of their affine hull while it is flat (a thin slice can put them all on one plane).
double sliceGauge(const Eigen::Matrix<double, 6, Eigen::Dynamic>& W, const std::vector<int>& begin,
                  bool force) {
  thread_local SliceLP lp;
  lp.init(W, begin, force);
  const double scale = wrenchScale(W.middleRows(force ? 0 : 3, 3));
  Eigen::Matrix<double, 3, 10> C;
  std::vector<std::uint64_t> keys(10);
  int n = 0;
  auto add = [&](const Vec<3>& d) {
    const SupportPoint<3> s = lp(d);
    C.col(n) = s.point;
    keys[n++] = s.key;
  };
  for (int i = 0; i < 6; ++i) add((i % 2 ? -1.0 : 1.0) * Vec<3>::Unit(i / 2));
  for (int round = 0; round < 2; ++round) {
    const Eigen::Matrix<double, 3, Eigen::Dynamic> P = C.leftCols(n).colwise() - C.leftCols(n).rowwise().mean();
    const Eigen::JacobiSVD<Eigen::Matrix<double, 3, Eigen::Dynamic>> svd(P, Eigen::ComputeFullU);
    if (svd.singularValues()[2] > 1e-9 * scale) break;
    add(svd.matrixU().col(2));
    add(-svd.matrixU().col(2));
  }
  keys.resize(n);
  return growToOrigin<3>(workspace<3>(scale), [&](const Vec<3>& d) { return lp(d); }, C.leftCols(n), keys,
                         scale, Goal::Epsilon);
}

// Origin strictly inside the 6-D L-infinity GWS (the simplex walk, rarely the inner polytope).
bool linfForceClosure(const WrenchSet& set, const Eigen::Matrix<double, 6, Eigen::Dynamic>& W) {
  const double scale = wrenchScale(set.wrenches);
  Eigen::Matrix<double, 6, Eigen::Dynamic> C;
  std::vector<std::uint64_t> keys;
  minkowskiCandidates<6>(set, W, C, keys);
  return growToOrigin<6>(workspace<6>(scale), MinkowskiSupport<6>{W, set.contact_begin}, C, keys, scale,
                         Goal::ForceClosure) > 0;
}

// Rows of the force (first) or torque (last) components: 3 + 3, or 2 + 1 when planar.
template <int D>
Vec<D> rowMask(bool force) {
  const int nf = D == 6 ? 3 : 2;
  Vec<D> mask = Vec<D>::Zero();
  for (int r = 0; r < D; ++r)
    if ((r < nf) == force) mask[r] = 1.0;
  return mask;
}

// The inner polytope of the whole GWS grown under the facet distance in the selected rows.
double innerPolytopeGauge(const WrenchSet& physical, bool force) {
  return physical.dim == 6 ? linfGauge<6>(physical, rowMask<6>(force)) : linfGauge<3>(physical, rowMask<3>(force));
}

// 6-D sets: the slice method, then (numerical trouble) the inner polytope of the whole GWS;
// planar sets, whose inner polytope is cheap: that one. Then the Qhull reference, whose
// Minkowski enumeration stops at limits.max_hull_points (InputError naming it): a 7-contact
// three-finger grasp on 061_foam_brick pruned to 979, 9185, 39446 points, whose hulls took
// minutes and a gigabyte per score without a limit.
double physicalGauge(const WrenchSet& physical, bool force, const ReferenceLimits& limits,
                     std::optional<bool> force_closure) {
  checkDim(physical.wrenches);
  if (force_closure && !*force_closure) return 0.0;
  try {
    if (physical.dim == 6) {
      const Eigen::Matrix<double, 6, Eigen::Dynamic> W = physical.wrenches;
      try {
        return force_closure || linfForceClosure(physical, W) ? sliceGauge(W, physical.contact_begin, force) : 0.0;
      } catch (const Inconsistent&) {
      }
    }
    return innerPolytopeGauge(physical, force);
  } catch (const Inconsistent&) {
    return force ? gravityResistanceQhull(physical, limits.max_hull_points)
                 : torqueResistanceQhull(physical, limits.max_hull_points);
  }
}

// Largest s with s u in conv(W) for a force-closure W; negative when not force-closure.
template <int D>
double rayShoot(const Eigen::Ref<const Eigen::MatrixXd>& Wd, const Eigen::Ref<const Eigen::VectorXd>& ud) {
  const std::vector<std::uint64_t>* keys = nullptr;
  const Eigen::Matrix<double, D, Eigen::Dynamic>& W = fixedRowsOf<D>(Wd, keys);
  const Vec<D> u = ud;
  const double scale = wrenchScale(Wd);
  InnerPolytope<D>& poly = workspace<D>(scale);
  const ConvSupport<D> support{W};
  if (growToOrigin<D>(poly, support, W, *keys, scale, Goal::Inside) <= 0) return -1.0;
  for (;;) {
    // The live facet the ray leaves P through.
    int hit = -1;
    double t_hit = 0;
    for (int f = 0; f < poly.facetCount(); ++f) {
      const auto& F = poly.facet(f);
      if (!F.alive) continue;
      const double c = F.n.dot(u);
      if (c <= 0) continue;
      const double t = F.b / c;
      if (hit < 0 || t < t_hit) {
        hit = f;
        t_hit = t;
      }
    }
    if (hit < 0) throw Inconsistent{};
    const auto& F = poly.facet(hit);
    const SupportPoint<D> s = support(F.n);
    if (s.h - F.b <= poly.eps() || poly.hasKey(s.key)) return t_hit;
    poly.addPoint(s.point, s.key, hit);
  }
}

}  // namespace

double gravityResistanceFast(const WrenchSet& physical, const ReferenceLimits& limits,
                             std::optional<bool> force_closure) {
  return physicalGauge(physical, true, limits, force_closure);
}
double torqueResistanceFast(const WrenchSet& physical, const ReferenceLimits& limits,
                            std::optional<bool> force_closure) {
  return physicalGauge(physical, false, limits, force_closure);
}

double detail::physicalGaugeInnerPolytope(const WrenchSet& physical, bool force) {
  checkDim(physical.wrenches);
  try {
    return innerPolytopeGauge(physical, force);
  } catch (const Inconsistent&) {
    throw NumericalError("the inner polytope became inconsistent");
  }
}

void requireQhullSize(long wrenches, const ReferenceLimits& limits, const std::string& what) {
  if (wrenches > limits.max_qhull_wrenches)
    throw InputError("max_qhull_wrenches",
                     what + " needs a Qhull hull of " + std::to_string(wrenches) +
                         " wrenches, above the limit of " + std::to_string(limits.max_qhull_wrenches) +
                         "; raise it, or use fewer contacts or cone_edges");
}

namespace {
const char* const kFallback = "the fallback after numerical trouble in the fast method";
}  // namespace

bool forceClosureFast(const Eigen::Ref<const Eigen::MatrixXd>& W, const ReferenceLimits& limits) {
  checkDim(W);
  try {
    return (W.rows() == 6 ? convGoal<6>(W, Goal::ForceClosure) : convGoal<3>(W, Goal::ForceClosure)) > 0;
  } catch (const Inconsistent&) {
    requireQhullSize(W.cols(), limits, kFallback);
    return forceClosureQhull(W);
  }
}

double epsilonL1Fast(const Eigen::Ref<const Eigen::MatrixXd>& W, const ReferenceLimits& limits) {
  checkDim(W);
  try {
    return W.rows() == 6 ? convGoal<6>(W, Goal::Epsilon) : convGoal<3>(W, Goal::Epsilon);
  } catch (const Inconsistent&) {
    requireQhullSize(W.cols(), limits, kFallback);
    return epsilonL1Qhull(W);
  }
}

double epsilonLinfFast(const WrenchSet& set, const ReferenceLimits& limits) {
  checkDim(set.wrenches);
  try {
    return set.dim == 6 ? linfEpsilon<6>(set) : linfEpsilon<3>(set);
  } catch (const Inconsistent&) {
    return epsilonLinfQhull(set, limits.max_hull_points);
  }
}

double taskResistanceFast(const Eigen::Ref<const Eigen::MatrixXd>& W,
                          const Eigen::Ref<const Eigen::VectorXd>& u,
                          const ReferenceLimits& limits) {
  checkDim(W);
  if (u.size() != W.rows())
    throw std::invalid_argument("task wrench: " + std::to_string(u.size()) + " entries, expected " +
                                std::to_string(W.rows()));
  if (!u.allFinite() || !(u.norm() > 0))
    throw std::invalid_argument("task wrench: expected a finite, non-zero wrench");
  try {
    const double s = W.rows() == 6 ? rayShoot<6>(W, u) : rayShoot<3>(W, u);
    if (s >= 0) return s;
  } catch (const Inconsistent&) {
  }
  // Not force-closure (the ray may still meet the GWS away from the origin) or numerical
  // trouble: the reference handles every case.
  requireQhullSize(W.cols(), limits, "task_resistance of a grasp that is not force-closure");
  return taskResistanceQhull(W, u);
}

}  // namespace graspsynth::quality
