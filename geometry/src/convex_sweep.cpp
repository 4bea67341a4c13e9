#include "convex_sweep.hpp"

#include "graspsynth/core/simd.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

namespace graspsynth::geometry::internal {
namespace {

// A support point of M = triangle - polytope: p = a - h for a vertex a of the triangle and h of
// the polytope.
struct SupportPoint {
  Eigen::Vector3d p;
  std::int64_t key;  // (triangle vertex, polytope vertex): equal keys, equal points
};

// Closest point to the origin of conv(q[0..n-1]) (Ericson, Real-Time Collision Detection, 5.1.2,
// 5.1.5, 5.1.6 with the origin as the query point). Writes the barycentric weights of the points
// (zero for those the closest point does not need) and returns the closest point. Degenerate
// simplices (coincident, collinear, coplanar points) fall to their lower-dimensional faces.
Eigen::Vector3d closestOnSegment(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double w[2]) {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  double t = len2 > 0 ? -a.dot(ab) / len2 : 0.0;
  t = t < 0 ? 0.0 : (t > 1 ? 1.0 : t);
  w[0] = 1.0 - t;
  w[1] = t;
  return a + t * ab;
}

Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                  const Eigen::Vector3d& c, double w[3]) {
  const Eigen::Vector3d ab = b - a, ac = c - a;
  const double d1 = -ab.dot(a), d2 = -ac.dot(a);
  if (d1 <= 0 && d2 <= 0) return w[0] = 1, w[1] = w[2] = 0, a;
  const double d3 = -ab.dot(b), d4 = -ac.dot(b);
  if (d3 >= 0 && d4 <= d3) return w[1] = 1, w[0] = w[2] = 0, b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) {
    const double t = d1 / (d1 - d3);
    w[0] = 1 - t, w[1] = t, w[2] = 0;
    return a + t * ab;
  }
  const double d5 = -ab.dot(c), d6 = -ac.dot(c);
  if (d6 >= 0 && d5 <= d6) return w[2] = 1, w[0] = w[1] = 0, c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) {
    const double t = d2 / (d2 - d6);
    w[0] = 1 - t, w[1] = 0, w[2] = t;
    return a + t * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    w[0] = 0, w[1] = 1 - t, w[2] = t;
    return b + t * (c - b);
  }
  const double sum = va + vb + vc;  // |ab x ac|^2: zero for a collinear triangle
  if (!(sum > 1e-30 * ab.squaredNorm() * ac.squaredNorm())) {
    // Collinear: the nearest of the three edges.
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d out = a;
    const Eigen::Vector3d* pts[3] = {&a, &b, &c};
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      double ws[2];
      const Eigen::Vector3d q = closestOnSegment(*pts[i], *pts[j], ws);
      if (q.squaredNorm() < best) {
        best = q.squaredNorm();
        out = q;
        w[0] = w[1] = w[2] = 0;
        w[i] = ws[0];
        w[j] = ws[1];
      }
    }
    return out;
  }
  const double v = vb / sum, t = vc / sum;
  w[0] = 1 - v - t, w[1] = v, w[2] = t;
  return a + v * ab + t * ac;
}

// Tetrahedron: the origin inside (or on it) gives the origin; otherwise the nearest of the faces
// whose plane has the origin on the side away from the fourth vertex (all four when it is flat).
Eigen::Vector3d closestOnTetrahedron(const Eigen::Vector3d q[4], double w[4]) {
  static constexpr int kFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};  // opposite i
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  bool outside_any = false;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& a = q[kFace[i][0]];
    const Eigen::Vector3d& b = q[kFace[i][1]];
    const Eigen::Vector3d& c = q[kFace[i][2]];
    const Eigen::Vector3d n = (b - a).cross(c - a);
    const double side_origin = -a.dot(n), side_opposite = (q[i] - a).dot(n);
    const bool flat = std::abs(side_opposite) <= 1e-12 * n.norm() * (q[i] - a).norm();
    if (!flat && side_origin * side_opposite >= 0) continue;  // the origin is on the inner side
    outside_any = true;
    double wf[3];
    const Eigen::Vector3d p = closestOnTriangle(a, b, c, wf);
    if (p.squaredNorm() < best) {
      best = p.squaredNorm();
      out = p;
      w[0] = w[1] = w[2] = w[3] = 0;
      for (int k = 0; k < 3; ++k) w[kFace[i][k]] = wf[k];
    }
  }
  if (!outside_any) {
    w[0] = w[1] = w[2] = w[3] = 0.25;  // inside
    return Eigen::Vector3d::Zero();
  }
  return out;
}

// Support of M = triangle - polytope in direction d: the triangle's vertex farthest along d
// minus the polytope's farthest along -d (each search starts from the previous one's vertex).
struct MinkowskiSupport {
  const ConvexPolytope& polytope;
  Eigen::Vector3d tri[3];
  mutable int last = -1;  // the previous search's vertex, where the next one starts (-1: none)
  SupportPoint operator()(const Eigen::Vector3d& d) const {
    int ia = 0;
    double best_a = d.dot(tri[0]);
    for (int i = 1; i < 3; ++i) {
      const double x = d.dot(tri[i]);
      if (x > best_a) best_a = x, ia = i;
    }
    last = polytope.lowest(d, last);
    return SupportPoint{tri[ia] - polytope.vertices.col(last),
                        static_cast<std::int64_t>(ia) * polytope.vertices.cols() + last};
  }
};

// v = the point of conv(x - p_i) nearest the origin; writes the weights, returns v.
Eigen::Vector3d closestOnSimplex(const Eigen::Vector3d& x, const SupportPoint* simplex, int n,
                                 double w[4]) {
  Eigen::Vector3d q[4];
  for (int i = 0; i < n; ++i) q[i] = x - simplex[i].p;
  w[0] = w[1] = w[2] = w[3] = 0;
  switch (n) {
    case 1: w[0] = 1; return q[0];
    case 2: return closestOnSegment(q[0], q[1], w);
    case 3: return closestOnTriangle(q[0], q[1], q[2], w);
    default: return closestOnTetrahedron(q, w);
  }
}

// Keeps the simplex points with positive weight (and their weights, in order).
int reduce(SupportPoint* simplex, int n, double w[4]) {
  int m = 0;
  for (int i = 0; i < n; ++i)
    if (w[i] > 0) simplex[m] = simplex[i], w[m] = w[i], ++m;
  return m;
}

}  // namespace

ConvexPolytope::ConvexPolytope(const TriangleMesh& hull) : vertices(hull.vertices) {
  const auto n = static_cast<std::size_t>(vertices.cols());
  std::vector<std::vector<int>> adjacent(n);
  for (Eigen::Index t = 0; t < hull.triangles.cols(); ++t)
    for (int k = 0; k < 3; ++k) {
      const int a = hull.triangles(k, t), b = hull.triangles((k + 1) % 3, t);
      adjacent[static_cast<std::size_t>(a)].push_back(b);
      adjacent[static_cast<std::size_t>(b)].push_back(a);
    }
  neighbour_start.push_back(0);
  for (std::vector<int>& list : adjacent) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    neighbours.insert(neighbours.end(), list.begin(), list.end());
    neighbour_start.push_back(static_cast<int>(neighbours.size()));
  }
  if (vertices.cols() <= kScanBelow) {
    const Eigen::Index padded = (vertices.cols() + 3) / 4 * 4;
    columns.resize(static_cast<std::size_t>(3 * padded));
    for (Eigen::Index j = 0; j < padded; ++j)
      for (int r = 0; r < 3; ++r)
        columns[static_cast<std::size_t>(r * padded + j)] = vertices(r, j < vertices.cols() ? j : 0);
    return;
  }
  cell_lowest.resize(6 * kCells * kCells);
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = 0; sign < 2; ++sign)
      for (int i = 0; i < kCells; ++i)
        for (int j = 0; j < kCells; ++j) {
          Eigen::Vector3d d;
          d[axis] = sign ? -1.0 : 1.0;
          d[(axis + 1) % 3] = -1.0 + (2.0 * i + 1.0) / kCells;
          d[(axis + 2) % 3] = -1.0 + (2.0 * j + 1.0) / kCells;
          Eigen::Index best;
          (d.transpose() * vertices).minCoeff(&best);
          cell_lowest[static_cast<std::size_t>(cellOf(d))] = static_cast<int>(best);
        }
}

int ConvexPolytope::cellOf(const Eigen::Vector3d& d) {
  Eigen::Index axis;
  const double m = d.cwiseAbs().maxCoeff(&axis);
  if (!(m > 0) || !std::isfinite(m)) return -1;
  const auto cell = [&](double x) {  // x / m in [-1, 1] -> 0 .. kCells - 1
    return std::min(kCells - 1, static_cast<int>((x / m + 1.0) * (0.5 * kCells)));
  };
  const int a = static_cast<int>(axis);
  return ((2 * a + (d[a] < 0 ? 1 : 0)) * kCells + cell(d[(a + 1) % 3])) * kCells + cell(d[(a + 2) % 3]);
}

namespace {

// out[j] = (d_x x_j + d_y y_j) + d_z z_j (Eigen's order for a 3-vector dot: the same values) for
// the padded coordinate runs of ConvexPolytope::columns; returns the least (NaNs aside). Four at
// a time: AVX2 where the CPU has it, else SSE2 two by two (as pivotRows in the quality library;
// no FMA, the same roundings).
GRASPSYNTH_AVX2_CLONES
double vertexDots(const double* c, int padded, double dx, double dy, double dz, double* out) {
  using V4 = double __attribute__((vector_size(32)));
  V4 least = V4{} + std::numeric_limits<double>::infinity();
  for (int j = 0; j < padded; j += 4) {
    V4 x, y, z;
    std::memcpy(&x, c + j, sizeof x);
    std::memcpy(&y, c + padded + j, sizeof y);
    std::memcpy(&z, c + 2 * padded + j, sizeof z);
    const V4 v = (dx * x + dy * y) + dz * z;
    std::memcpy(out + j, &v, sizeof v);
    least = least < v ? least : v;
  }
  return std::min(std::min(least[0], least[1]), std::min(least[2], least[3]));
}

}  // namespace

int ConvexPolytope::lowest(const Eigen::Vector3d& d, int start) const {
  const Eigen::Index n = vertices.cols();
  if (n <= kScanBelow) {
    // The first vertex of the least d . x; a NaN value (a NaN d) is never the least: vertex 0
    // then, as the scalar scan gave.
    double x[kScanBelow + 4];
    const double least = vertexDots(columns.data(), static_cast<int>(columns.size() / 3), d.x(), d.y(), d.z(), x);
    for (int j = 0; j < n; ++j)
      if (x[j] == least) return j;
    return 0;
  }
  if (start < 0 || start >= n) {
    const int cell = cellOf(d);
    start = cell < 0 ? 0 : cell_lowest[static_cast<std::size_t>(cell)];
  }
  int at = start;
  double at_x = d.dot(vertices.col(at));
  for (Eigen::Index steps = 0; steps < n; ++steps) {  // each step strictly lower: at most n
    int next = at;
    double next_x = at_x;
    for (int k = neighbour_start[static_cast<std::size_t>(at)]; k < neighbour_start[static_cast<std::size_t>(at) + 1]; ++k) {
      const int j = neighbours[static_cast<std::size_t>(k)];
      const double x = d.dot(vertices.col(j));
      if (x < next_x || (x == next_x && next != at && j < next)) next_x = x, next = j;
    }
    if (next == at) break;
    at = next;
    at_x = next_x;
  }
  return at;
}

double ConvexPolytope::least(const Eigen::Vector3d& d) const {
  if (vertices.cols() <= kScanBelow) {
    double x[kScanBelow + 4];
    return vertexDots(columns.data(), static_cast<int>(columns.size() / 3), d.x(), d.y(), d.z(), x);
  }
  return d.dot(vertices.col(lowest(d)));
}

bool sweepConvexTriangle(const ConvexPolytope& polytope, const Eigen::Vector3d& u,
                         const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                         const Eigen::Vector3d& e2, double s_start, double s_max,
                         double tolerance, double& s, Eigen::Vector3d* separating) {
  const MinkowskiSupport support{polytope, {v0, v0 + e1, v0 + e2}};
  const Eigen::Vector3d* tri = support.tri;
  const double tol2 = tolerance * tolerance;
  double lambda = s_start;
  Eigen::Vector3d x = lambda * u;
  SupportPoint simplex[4];
  int n = 0;
  Eigen::Vector3d v = x - (tri[0] - polytope.vertices.col(0));  // x minus some point of M
  auto finish = [&] {
    s = lambda;
    return true;
  };
  double last_v2 = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 64; ++it) {
    const double v2 = v.squaredNorm();
    if (v2 <= tol2) return finish();
    const SupportPoint p = support(v);
    const double vw = v.dot(x - p.p);
    bool advanced = false;
    if (vw > 0) {
      // The plane v . y = h_M(v) has all of M behind it and x in front: the ray reaches M no
      // sooner than where it crosses that plane.
      const double vr = v.dot(u);
      // No contact: the ray runs away from the plane, or crosses it after s_max (|v| > 0 here).
      if (vr >= 0 || lambda - vw / vr > s_max) {
        if (separating) *separating = v.normalized();
        return false;
      }
      lambda -= vw / vr;
      x = lambda * u;
      advanced = true;
    }
    bool known = false;
    for (int i = 0; i < n; ++i) known = known || simplex[i].key == p.key;
    // A support point already in the simplex, with x not moved, or no decrease of |v|: the
    // simplex is as near as M gets (to rounding), so x is within |v| of M.
    if (!advanced && (known || v2 >= last_v2)) return finish();
    // (The first v is no simplex's, so the first simplex may be farther.)
    last_v2 = advanced || n == 0 ? std::numeric_limits<double>::infinity() : v2;
    if (!known) simplex[n++] = p;
    // v: the point of conv(x - p_i) nearest the origin; keep the points it needs.
    double w[4];
    v = closestOnSimplex(x, simplex, n, w);
    if (n == 4 && v.isZero(0.0)) return finish();  // x inside the tetrahedron, so in M
    n = reduce(simplex, n, w);
  }
  return finish();  // no convergence: a contact at lambda, never later than the true one
}

FaceSweep::FaceSweep(const ConvexPolytope& polytope, const Eigen::Matrix3Xd& normals,
                     const Eigen::VectorXd& offsets, const Eigen::Vector3d& u, double tolerance)
    : polytope_(polytope), u_(u), tolerance_(tolerance) {
  const Eigen::Index nf = normals.cols();
  if (polytope.vertices.cols() > ConvexPolytope::kScanBelow || nf > kMaxFaces) return;
  double a_of[kMaxFaces];
  int group_of[kMaxFaces];
  for (Eigen::Index f = 0; f < nf; ++f) {
    const double a = a_of[f] = normals.col(f).dot(u);
    group_of[f] = a > 1e-12 ? 0 : a < -1e-12 ? 1 : 2;
  }
  int k = 0;
  for (int group = 0; group < 3; ++group) {
    for (Eigen::Index f = 0; f < nf; ++f) {
      if (group_of[f] != group) continue;
      nx_[k] = normals(0, f), ny_[k] = normals(1, f), nz_[k] = normals(2, f);
      b_[k] = offsets[f];
      inv_a_[k] = group < 2 ? 1.0 / a_of[f] : 0.0;
      tol_inv_a_[k] = tolerance * inv_a_[k];
      ++k;
    }
    if (group == 0) entering_ = k;
    if (group == 1) leaving_ = k;
  }
  count_ = k;
  padded_ = (k + 3) / 4 * 4;
  for (; k < padded_; ++k) nx_[k] = ny_[k] = nz_[k] = b_[k] = inv_a_[k] = tol_inv_a_[k] = 0.0;
}

namespace {

// For face planes in runs of `padded` (a multiple of 4) and three points w: g = the least
// n . w - b (Eigen's order of the products: the values of the expression it replaces), exact =
// g / a (by the reciprocals) and t = exact - tolerance / a. Four at a time: AVX2 where the CPU
// has it, else SSE2 two by two (as vertexDots; no FMA).
GRASPSYNTH_AVX2_CLONES
void faceTimes(const double* nx, const double* ny, const double* nz, const double* b, const double* inv_a,
               const double* tol_inv_a, int padded, const Eigen::Vector3d* w, double* g, double* exact,
               double* t) {
  using V4 = double __attribute__((vector_size(32)));
  for (int j = 0; j < padded; j += 4) {
    V4 x, y, z, bj, ij, tij;
    std::memcpy(&x, nx + j, sizeof x);
    std::memcpy(&y, ny + j, sizeof y);
    std::memcpy(&z, nz + j, sizeof z);
    std::memcpy(&bj, b + j, sizeof bj);
    std::memcpy(&ij, inv_a + j, sizeof ij);
    std::memcpy(&tij, tol_inv_a + j, sizeof tij);
    V4 least = (x * w[0].x() + y * w[0].y()) + z * w[0].z();
    for (int k = 1; k < 3; ++k) {
      const V4 d = (x * w[k].x() + y * w[k].y()) + z * w[k].z();
      least = least < d ? least : d;
    }
    const V4 gj = least - bj;
    const V4 ej = gj * ij;
    const V4 tj = ej - tij;
    std::memcpy(g + j, &gj, sizeof gj);
    std::memcpy(exact + j, &ej, sizeof ej);
    std::memcpy(t + j, &tj, sizeof tj);
  }
}

// For face planes in runs of `padded` and three points w: out[j][k] = (n_k . w_j - b_k) / a_k (by the
// reciprocals; 0 where inv_a is 0), the time point j reaches plane k (classify's exact, per
// point). Four at a time as faceTimes.
GRASPSYNTH_AVX2_CLONES
void pointFaceTimes(const double* nx, const double* ny, const double* nz, const double* b, const double* inv_a,
                    int padded, const Eigen::Vector3d* w, double (*out)[FaceSweep::kMaxFaces]) {
  using V4 = double __attribute__((vector_size(32)));
  for (int j = 0; j < padded; j += 4) {
    V4 x, y, z, bj, ij;
    std::memcpy(&x, nx + j, sizeof x);
    std::memcpy(&y, ny + j, sizeof y);
    std::memcpy(&z, nz + j, sizeof z);
    std::memcpy(&bj, b + j, sizeof bj);
    std::memcpy(&ij, inv_a + j, sizeof ij);
    for (int k = 0; k < 3; ++k) {
      const V4 g = ((x * w[k].x() + y * w[k].y()) + z * w[k].z()) - bj;
      const V4 t = g * ij;
      std::memcpy(out[k] + j, &t, sizeof t);
    }
  }
}

double maxOf(const double* x, int from, int to) {
  double m = -std::numeric_limits<double>::infinity();
  for (int i = from; i < to; ++i) m = std::max(m, x[i]);
  return m;
}

double minOf(const double* x, int from, int to) {
  double m = std::numeric_limits<double>::infinity();
  for (int i = from; i < to; ++i) m = std::min(m, x[i]);
  return m;
}

}  // namespace

FaceSweep::Leading FaceSweep::leading(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                                      const Eigen::Vector3d& e2) const {
  Leading lv;
  lv.m = e1.cross(e2);
  const double mu = lv.m.dot(u_);
  lv.mn = lv.m.norm();
  if (!(std::abs(mu) > 1e-12 * lv.mn)) return lv;
  lv.valid = true;
  lv.abs_mu = std::abs(mu);
  lv.n = mu < 0 ? Eigen::Vector3d(-lv.m) : lv.m;
  lv.lead = polytope_.vertices.col(polytope_.lowest(-lv.n, 0));
  lv.gap = lv.n.dot(v0) - lv.n.dot(lv.lead);
  return lv;
}

bool FaceSweep::Leading::landsInside(const Eigen::Vector3d* w, const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                                     const Eigen::Vector3d& u, double at) const {
  const Eigen::Vector3d q = lead + at * u;
  return e1.cross(q - w[0]).dot(m) >= 0 && (e2 - e1).cross(q - w[1]).dot(m) >= 0 &&
         (-e2).cross(q - w[2]).dot(m) >= 0;
}

FaceSweep::Result FaceSweep::classify(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                                      const Eigen::Vector3d& e2, double s_max, double& s,
                                      Eigen::Vector3d* separating) const {
  const Eigen::Vector3d w[3] = {v0, v0 + e1, v0 + e2};
  const double tol = tolerance_;
  // The triangle moves by -s u relative to the polytope. A point x of it is on the inner side of
  // face i's plane when g_i - s a_i <= 0 (g_i = n_i . x - b_i, a_i = n_i . u), within the
  // tolerance of it when g_i - tol - s a_i <= 0; the triangle's least g is its vertices'.
  // lower: the latest time a face the triangle moves into is reached (exactly; _tol: within the
  // tolerance), a lower bound of the first contact; upper_tol: the earliest time one it moves
  // out of is left, an upper bound.
  if (count_ < 0) return Result::kUnknown;
  const double s_given = s;
  double lower = s, lower_tol = s, upper_tol = s_max;
  alignas(32) double g[kMaxFaces], exact[kMaxFaces], t[kMaxFaces];
  // The first face in [from, to) where `values` holds `value` (one of them does).
  auto face = [](const double* values, int from, int to, double value) {
    int i = from;
    while (i + 1 < to && values[i] != value) ++i;
    return i;
  };
  if (count_ > 0) {  // (else a polytope of no faces: a point cloud's hull of one point, say)
    // exact: the times the planes are reached (entering) or left (leaving); t: the same within
    // the tolerance.
    faceTimes(nx_, ny_, nz_, b_, inv_a_, tol_inv_a_, padded_, w, g, exact, t);
    const int n_in = entering_, n_out = leaving_ - entering_, n_par = count_ - leaving_;
    if (n_par > 0 && maxOf(g, leaving_, count_) > tol) {
      if (separating) {
        const int i = face(g, leaving_, count_, maxOf(g, leaving_, count_));
        *separating = -Eigen::Vector3d(nx_[i], ny_[i], nz_[i]);
      }
      return Result::kNone;
    }
    if (n_out > 0) upper_tol = std::min(upper_tol, minOf(t, entering_, leaving_));
    if (n_in > 0) {
      lower = std::max(lower, maxOf(exact, 0, n_in));
      lower_tol = std::max(lower_tol, maxOf(t, 0, n_in));
    }
    if (lower_tol > upper_tol) {
      if (separating && lower_tol > s_max && lower_tol > s_given) {  // one face's plane: that one
        const int i = face(t, 0, entering_, lower_tol);
        *separating = -Eigen::Vector3d(nx_[i], ny_[i], nz_[i]);
      }
      return Result::kNone;
    }
  }
  // The polytope's leading vertex along the triangle's normal reaches its plane at lower_tri
  // (within the tolerance at lower_tri_tol).
  if (const Leading lv = leading(v0, e1, e2); lv.valid) {
    const double lower_tri = lv.time(), lower_tri_tol = (lv.gap - tol * lv.mn) / lv.abs_mu;
    if (lower_tri_tol > upper_tol) {
      if (separating && lower_tri_tol > s_max) *separating = -lv.n / lv.mn;
      return Result::kNone;
    }
    if (lower_tri > lower) {
      // The leading vertex then, inside the closed triangle?
      s = std::max(lower_tol, lower_tri_tol);
      if (lv.landsInside(w, e1, e2, u_, lower_tri)) {
        s = lower_tri;
        return Result::kContact;
      }
      return Result::kUnknown;
    }
    lower_tol = std::max(lower_tol, lower_tri_tol);
  }
  s = lower_tol;
  if (!(lower > s_given)) return Result::kUnknown;  // no face's plane is the bound
  // The vertex that reaches the latest entered face's plane first: at `lower`, within the
  // tolerance of every other face plane?
  const int f = face(exact, 0, entering_, lower);
  int j = 0;
  for (int k = 1; k < 3; ++k)
    if (nx_[f] * w[k].x() + ny_[f] * w[k].y() + nz_[f] * w[k].z() <
        nx_[f] * w[j].x() + ny_[f] * w[j].y() + nz_[f] * w[j].z())
      j = k;
  const Eigen::Vector3d p = w[j] - lower * u_;
  for (int i = 0; i < count_; ++i)
    if (i != f && nx_[i] * p.x() + ny_[i] * p.y() + nz_[i] * p.z() - b_[i] > tol) return Result::kUnknown;
  s = lower;
  return Result::kContact;
}

namespace {

// A line over an edge's parameter sigma: p + q sigma.
struct Line {
  double p, q;
  double at(double sigma) const { return p + q * sigma; }
};

// Lines over one edge (sigma in [0, 1] from its first vertex to its second): the time must be
// at least every line of `in` (and `floor`) and at most every line of `out` (and `ceiling`).
struct EdgeLines {
  const double* in_p;
  const double* in_q;
  int n_in;
  const double* out_p;
  const double* out_q;
  int n_out;
  double floor, ceiling;

  // The active line of the lower envelope L (the largest) at sigma: of ties the steepest when
  // `right` (L's right derivative), else the least steep.
  Line lower(double sigma, bool right) const {
    Line best{floor, 0.0};
    double v = floor;
    for (int k = 0; k < n_in; ++k) {
      const double x = in_p[k] + in_q[k] * sigma;
      if (x > v || (x == v && (right ? in_q[k] > best.q : in_q[k] < best.q))) v = x, best = Line{in_p[k], in_q[k]};
    }
    return best;
  }
  // The active line of the upper envelope U (the least) at sigma: of ties the least steep when
  // `right`, else the steepest.
  Line upper(double sigma, bool right) const {
    Line best{ceiling, 0.0};
    double v = ceiling;
    for (int k = 0; k < n_out; ++k) {
      const double x = out_p[k] + out_q[k] * sigma;
      if (x < v || (x == v && (right ? out_q[k] < best.q : out_q[k] > best.q))) v = x, best = Line{out_p[k], out_q[k]};
    }
    return best;
  }
  // The active line of D = L - U (convex: the largest of the differences of pairs).
  Line gap(double sigma, bool right) const {
    const Line l = lower(sigma, right), u = upper(sigma, right);
    return Line{l.p - u.p, l.q - u.q};
  }
};

// Far below the sweep tolerance [m]: how far above a supporting line a convex function may be
// taken as on it.
constexpr double kLineSlack = 1e-15;

// The least of a convex piecewise-linear function f on [lo, hi], f given by piece(sigma, right):
// the line of f active at sigma (of ties, f's right or left derivative's). Kelley's cutting
// planes in one dimension: the supporting lines at the ends of a bracket of the minimiser meet
// at the next point; each point either is the minimum (f there on those lines) or brings a new
// line. False when it has not settled in 100 steps.
// `ends`, when given: lines of f active at lo and at hi (any of ties: the steps below stay sound).
template <class Piece>
bool minimizeConvex(Piece&& piece, double lo, double hi, double& at, double& value, const Line* ends = nullptr) {
  Line a = ends ? ends[0] : piece(lo, true);
  if (a.q >= 0) return at = lo, value = a.at(lo), true;
  Line b = ends ? ends[1] : piece(hi, false);
  if (b.q <= 0) return at = hi, value = b.at(hi), true;
  double sa = lo, sb = hi;
  for (int it = 0; it < 100; ++it) {
    const double x = std::clamp((b.p - a.p) / (a.q - b.q), sa, sb);  // a.q < 0 < b.q
    const double tangent = std::max(a.at(x), b.at(x));
    const Line r = piece(x, true);
    const double fx = r.at(x);
    if (fx <= tangent + kLineSlack) return at = x, value = fx, true;
    if (r.q < 0) {
      if (!(x > sa)) return at = x, value = fx, true;  // no progress: the bracket is a point to rounding
      a = r, sa = x;
      continue;
    }
    const Line l = piece(x, false);
    if (l.q <= 0) return at = x, value = fx, true;  // 0 in the subdifferential
    if (!(x < sb)) return at = x, value = fx, true;
    b = l, sb = x;
  }
  return false;
}

}  // namespace

FaceSweep::Result FaceSweep::edges(const Eigen::Vector3d& v0, const Eigen::Vector3d& e1,
                                   const Eigen::Vector3d& e2, double s_max, double& s) const {
  if (count_ < 0) return Result::kUnknown;
  const Eigen::Vector3d w[3] = {v0, v0 + e1, v0 + e2};
  const double tol = tolerance_;
  // tau[j][k]: the time vertex j reaches face k's plane (moving into it, k < entering_; out of
  // it, k < leaving_), as classify's exact; parallel faces: n . w - b - tol (<= 0: within the
  // tolerance of the inner side at all times).
  alignas(32) double tau[3][kMaxFaces];
  pointFaceTimes(nx_, ny_, nz_, b_, inv_a_, padded_, w, tau);
  for (int j = 0; j < 3; ++j)
    for (int k = leaving_; k < count_; ++k)
      tau[j][k] = ((nx_[k] * w[j].x() + ny_[k] * w[j].y()) + nz_[k] * w[j].z()) - b_[k] - tol;
  static constexpr int kEdge[3][2] = {{0, 1}, {1, 2}, {2, 0}};
  // A lower bound of each edge's contact, the latest of the faces' earliest times over it (the
  // edges in its order: an early contact found first prunes the others).
  double bound[3] = {s, s, s};
  for (int k = 0; k < entering_; ++k)
    for (int e = 0; e < 3; ++e) bound[e] = std::max(bound[e], std::min(tau[kEdge[e][0]][k], tau[kEdge[e][1]][k]));
  // Each vertex's entry time, the latest face it moves into (-1: the floor): L's active lines at
  // the ends of the edges the parallel faces do not shorten.
  int entry[3] = {-1, -1, -1};
  for (int j = 0; j < 3; ++j) {
    double v = s;
    for (int k = 0; k < entering_; ++k)
      if (tau[j][k] > v) v = tau[j][k], entry[j] = k;
  }
  int order[3] = {0, 1, 2};
  std::sort(order, order + 3, [&](int x, int y) { return bound[x] < bound[y]; });
  alignas(32) double slope[kMaxFaces];
  double best = std::numeric_limits<double>::infinity();
  const double floor = s;
  for (const int e : order) {
    if (bound[e] > std::min(s_max, best)) break;
    const int i = kEdge[e][0], j = kEdge[e][1];
    // The edge's parameter range inside the parallel faces' planes.
    double lo = 0.0, hi = 1.0;
    for (int k = leaving_; k < count_ && lo <= hi; ++k) {
      const double ci = tau[i][k], cj = tau[j][k];
      if (ci <= 0 && cj <= 0) continue;
      if (ci > 0 && cj > 0) lo = 2.0;  // wholly outside
      else if (ci > 0) lo = std::max(lo, ci / (ci - cj));
      else hi = std::min(hi, ci / (ci - cj));
    }
    if (!(lo <= hi)) continue;
    for (int k = 0; k < leaving_; ++k) slope[k] = tau[j][k] - tau[i][k];
    const EdgeLines lines{tau[i], slope, entering_, tau[i] + entering_, slope + entering_,
                          leaving_ - entering_, floor, std::numeric_limits<double>::infinity()};
    // The contact's time does not depend on s_max or the other edges (the sweep takes the lowest
    // index of equal times whatever the order it meets triangles in); they only prune.
    const double ceiling = std::min(s_max, best);
    double at = 0, value = 0;
    const auto endLine = [&](int vertex) {
      return entry[vertex] < 0 ? Line{floor, 0.0} : Line{tau[i][entry[vertex]], slope[entry[vertex]]};
    };
    const Line ends[2] = {endLine(i), endLine(j)};
    if (!minimizeConvex([&](double x, bool right) { return lines.lower(x, right); }, lo, hi, at, value,
                        lo == 0.0 && hi == 1.0 ? ends : nullptr))
      return Result::kUnknown;
    if (value > ceiling) continue;  // no earlier contact on this edge
    Line d = lines.gap(at, true);
    if (d.at(at) > 0) {
      // Where the earliest entry is, the edge passes outside the polytope: the earliest time it
      // is inside is where L = U on the side of D's least (L grows away from its own least).
      double at_d = 0, least_d = 0;
      if (!minimizeConvex([&](double x, bool right) { return lines.gap(x, right); }, lo, hi, at_d, least_d))
        return Result::kUnknown;
      if (least_d > 0) continue;  // the edge never comes inside
      // Newton from the side where D > 0: the supporting line's root never passes D's root.
      const bool right = at_d > at;
      double x = at;
      int it = 0;
      for (; it < 100; ++it) {
        d = lines.gap(x, right);
        const double dx = d.at(x);
        if (dx <= kLineSlack) break;
        if (right ? !(d.q < 0) : !(d.q > 0)) return Result::kUnknown;
        const double next = right ? std::min(at_d, x - dx / d.q) : std::max(at_d, x - dx / d.q);
        if (next == x) break;  // at the root to rounding
        x = next;
      }
      if (it == 100) return Result::kUnknown;
      at = x;
      value = lines.lower(x, right).at(x);
      if (value > ceiling) continue;
    }
    best = std::min(best, value);
  }
  // Inside the triangle: the polytope's vertex leading along the triangle's normal, where it
  // reaches the plane (classify's test, which it skips where a face bound is as late).
  if (const Leading lv = leading(v0, e1, e2); lv.valid) {
    const double lower_tri = lv.time();
    // (Not before the lower bound, less rounding: the vertex then crossed the plane outside.)
    if (lower_tri >= floor - tol && lower_tri < best && lv.landsInside(w, e1, e2, u_, lower_tri)) best = lower_tri;
  }
  if (!(best <= s_max)) return Result::kNone;
  s = std::max(floor, best);
  return Result::kContact;
}

double convexTriangleDistance(const ConvexPolytope& polytope, const Eigen::Vector3d& v0,
                              const Eigen::Vector3d& e1, const Eigen::Vector3d& e2,
                              Eigen::Vector3d& on_polytope, Eigen::Vector3d& on_triangle,
                              double cutoff) {
  const MinkowskiSupport support{polytope, {v0, v0 + e1, v0 + e2}};
  const Eigen::Vector3d x = Eigen::Vector3d::Zero();
  SupportPoint simplex[4];
  double w[4] = {1, 0, 0, 0};
  simplex[0] = support(-(support.tri[0] - polytope.vertices.col(0)));
  int n = 1;
  Eigen::Vector3d v = x - simplex[0].p;
  double last_v2 = std::numeric_limits<double>::infinity();
  for (int it = 0; it < 64; ++it) {
    const double v2 = v.squaredNorm();
    if (v2 == 0.0) break;  // the origin in M: they intersect
    const SupportPoint p = support(v);
    // |v| is an upper bound of the distance, v . (x - p) / |v| a lower one.
    const double vw = v.dot(x - p.p);
    if (vw > 0 && vw * vw >= cutoff * cutoff * v2) {
      on_polytope.setZero();
      on_triangle.setZero();
      return vw / std::sqrt(v2);
    }
    bool known = false;
    for (int i = 0; i < n; ++i) known = known || simplex[i].key == p.key;
    if (known || v2 - vw <= 1e-10 * v2 || v2 >= last_v2) break;
    last_v2 = v2;
    simplex[n++] = p;
    v = closestOnSimplex(x, simplex, n, w);
    if (n == 4 && v.isZero(0.0)) break;  // they intersect
    n = reduce(simplex, n, w);
  }
  // The nearest points (for intersecting ones, some point of each).
  on_polytope.setZero();
  on_triangle.setZero();
  const Eigen::Index nv = polytope.vertices.cols();
  for (int i = 0; i < n; ++i) {
    on_triangle += w[i] * support.tri[simplex[i].key / nv];
    on_polytope += w[i] * polytope.vertices.col(simplex[i].key % nv);
  }
  return v.norm();
}

bool convexTouchesTriangle(const ConvexPolytope& polytope, const Eigen::Vector3d& v0,
                           const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double tolerance,
                           Eigen::Vector3d* separating) {
  double s;
  return sweepConvexTriangle(polytope, Eigen::Vector3d::UnitX(), v0, e1, e2, 0.0, 0.0, tolerance, s,
                             separating);
}

bool SeparatingAxis::refresh() {
  if (axis_ != measured_) {  // a new axis (GJK wrote it): the polytope's lowest point along it
    measured_ = axis_;
    if (axis_.isZero(0.0)) return false;
    vertex_ = polytope_.lowest(axis_, vertex_);
    a_ = R_ * axis_;
    low_ = axis_.dot(polytope_.vertices.col(vertex_)) + a_.dot(c_);
  }
  return !axis_.isZero(0.0);
}

bool SeparatingAxis::separates(const Eigen::Vector3d& u, const Eigen::Vector3d& v0,
                               const Eigen::Vector3d& e1, const Eigen::Vector3d& e2, double s_max,
                               double tolerance) {
  if (!refresh()) return false;
  // h: the support of M = triangle - polytope along the axis; the ray's point s u stays more
  // than tolerance in front of the plane axis . y = h over [0, s_max] when it does at both
  // ends (linear in s).
  const double h = a_.dot(v0) + std::max({0.0, a_.dot(e1), a_.dot(e2)}) - low_;
  return h + tolerance < std::min(0.0, s_max * a_.dot(u));
}

bool SeparatingAxis::separatesBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double tolerance) {
  if (!refresh()) return false;
  return a_.dot(0.5 * (lo + hi)) + a_.cwiseAbs().dot(0.5 * (hi - lo)) + tolerance < low_;
}

}  // namespace graspsynth::geometry::internal
