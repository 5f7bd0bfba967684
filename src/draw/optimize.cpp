// optimize_drawing (SLIM on the symmetric Dirichlet energy).
//
// Glossary:
//   coord[2v + r]  index of coordinate r (0 = u, 1 = v) of disc vertex v
//                  among the unknowns, or kNone when it is fixed (corners,
//                  a side's fixed coordinate, the whole boundary of a circle).
//   D[t]           2x2 rest matrix inverse of face t: J_t = X_t D[t], X_t
//                  the uv edge vectors (x2 - x1, x3 - x1) as columns.
//   area[t]        rest area of face t (surface scaled to the placement's area).
//   slot[36 t + 6 i + j]  where the (i, j) entry of face t's 6x6 block goes in
//                  the compressed matrix's value array (-1: a fixed coordinate).
//   x              current doubles of every coordinate (fixed ones included).
// Loop invariant: x is a drawing that options.accept said yes to.
#include "cutfold/draw/optimize.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

struct Mat2 {
  double a = 0, b = 0, c = 0, d = 0;  // [[a, b], [c, d]]
  double det() const { return a * d - b * c; }
  double frob2() const { return a * a + b * b + c * c + d * d; }
};
Mat2 mul(const Mat2& x, const Mat2& y) {
  return {x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d};
}

// Singular value decomposition of a 2x2 matrix, J = U diag(s1, s2) V with
// U = rot(phi), V = rot(theta) rotations (det J > 0 assumed, so s2 > 0):
// the closed form from J's split into a conformal part (E, H) and an
// anticonformal part (F, G).
void svd2(const Mat2& J, Mat2& U, double& s1, double& s2, Mat2& V) {
  const double E = (J.a + J.d) / 2, F = (J.a - J.d) / 2, G = (J.c + J.b) / 2, H = (J.c - J.b) / 2;
  const double Q = std::sqrt(E * E + H * H), R = std::sqrt(F * F + G * G);
  s1 = Q + R;
  s2 = Q - R;
  const double a1 = std::atan2(G, F), a2 = std::atan2(H, E);
  const double theta = (a2 - a1) / 2, phi = (a2 + a1) / 2;
  U = {std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi)};
  V = {std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta)};
}

}  // namespace

OptimizeResult optimize_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const OptimizeOptions& o) {
  const auto& dd = disc.data();
  const std::size_t nV = disc.vertex_count(), nF = dd.triangles.size();
  if (!o.accept) throw InternalError("optimize_drawing: no certificate to accept iterates");
  if (start.uv.size() != nV || !start.exact_uv.empty())
    throw InternalError("optimize_drawing: the start must be a double drawing of the disc");
  OptimizeResult res;
  res.drawing = start;
  if (!o.accept(start)) throw InternalError("optimize_drawing: the start drawing is not certified");

  // ---- Free coordinates.
  std::vector<std::uint32_t> coord(2 * nV, 0);
  const auto& B = dd.boundary;
  const std::size_t nb = B.size();
  for (std::size_t i = 0; i < nb; ++i) coord[2 * B[i]] = coord[2 * B[i] + 1] = kNone;
  if (o.slide_boundary && placement.shape == BoundaryShape::Square) {
    // Bottom and top (sides 0, 2) free u; right and left (1, 3) free v.
    const std::vector<int> side = square_sides(placement);
    for (std::size_t i = 0; i < nb; ++i)
      if (side[i] >= 0) coord[2 * B[i] + (side[i] % 2 == 0 ? 0 : 1)] = 0;
  }
  std::uint32_t n = 0;
  for (auto& c : coord)
    if (c != kNone) c = n++;
  std::vector<double> x(2 * nV);
  for (std::size_t v = 0; v < nV; ++v) {
    x[2 * v] = start.uv[v][0];
    x[2 * v + 1] = start.uv[v][1];
  }
  if (n == 0) return res;

  // ---- Rest shapes, scaled so the surface's area is the placement's.
  double target = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& p = placement.uv[i];
    const auto& q = placement.uv[(i + 1) % nb];
    target += (p[0] * q[1] - q[0] * p[1]) / 2;
  }
  std::vector<double> area(nF);
  std::vector<Mat2> D(nF);
  std::vector<std::array<double, 3>> rest(nF);  // x2, x3, y3 of the flattened triangle
  double total = 0;
  for (std::size_t t = 0; t < nF; ++t) {
    const auto& tri = dd.triangles[t];
    const auto &p = dd.points[dd.surface_vertex[tri[0]]], &q = dd.points[dd.surface_vertex[tri[1]]],
               &r = dd.points[dd.surface_vertex[tri[2]]];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = q[k] - p[k];
      e2[k] = r[k] - p[k];
    }
    const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    const double dot = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double cr = std::sqrt(cx * cx + cy * cy + cz * cz);
    rest[t] = l1 > 0 ? std::array<double, 3>{l1, dot / l1, cr / l1} : std::array<double, 3>{0, 0, 0};
    area[t] = cr / 2;
    total += area[t];
  }
  if (!(total > 0) || !(target > 0)) return res;
  const double scale = std::sqrt(target / total), mean = target / static_cast<double>(nF);
  for (std::size_t t = 0; t < nF; ++t) {
    double x2 = rest[t][0] * scale, x3 = rest[t][1] * scale, y3 = rest[t][2] * scale;
    area[t] *= scale * scale;
    if (!(area[t] > 1e-6 * mean) || !(x2 > 0) || !(y3 > 0)) {
      area[t] = 1e-6 * mean;
      const double side = std::sqrt(4 * area[t] / std::sqrt(3.0));
      x2 = side;
      x3 = side / 2;
      y3 = side * std::sqrt(3.0) / 2;
    }
    // Rest edge matrix [[x2, x3], [0, y3]] and its inverse.
    D[t] = {1 / x2, -x3 / (x2 * y3), 0, 1 / y3};
  }

  auto X_of = [&](std::size_t t, const std::vector<double>& y) {
    const auto& tri = dd.triangles[t];
    const double u1 = y[2 * tri[0]], v1 = y[2 * tri[0] + 1];
    return Mat2{y[2 * tri[1]] - u1, y[2 * tri[2]] - u1, y[2 * tri[1] + 1] - v1, y[2 * tri[2] + 1] - v1};
  };
  auto energy = [&](const std::vector<double>& y) {
    double e = 0;
    for (std::size_t t = 0; t < nF; ++t) {
      Mat2 J = mul(X_of(t, y), D[t]);
      const double det = J.det();
      if (!(det > 0)) return std::numeric_limits<double>::infinity();
      const double f = J.frob2();
      e += area[t] * (f + f / (det * det));
    }
    return e / target;
  };

  // ---- The matrix pattern, once: each face couples its six coordinates.
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * nF);
  for (std::size_t t = 0; t < nF; ++t) {
    const auto& tri = dd.triangles[t];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const std::uint32_t ci = coord[2 * tri[i % 3] + i / 3], cj = coord[2 * tri[j % 3] + j / 3];
        if (ci != kNone && cj != kNone && ci >= cj) trip.emplace_back(ci, cj, 1.0);
      }
  }
  Eigen::SparseMatrix<double> K(n, n);
  K.setFromTriplets(trip.begin(), trip.end());
  K.makeCompressed();
  std::vector<int> slot(36 * nF, -1);
  for (std::size_t t = 0; t < nF; ++t) {
    const auto& tri = dd.triangles[t];
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const std::uint32_t ci = coord[2 * tri[i % 3] + i / 3], cj = coord[2 * tri[j % 3] + j / 3];
        if (ci == kNone || cj == kNone || ci < cj) continue;
        // Column cj, row ci, in the lower triangle.
        const int* rows = K.innerIndexPtr() + K.outerIndexPtr()[cj];
        const int len = K.outerIndexPtr()[cj + 1] - K.outerIndexPtr()[cj];
        const int* at = std::lower_bound(rows, rows + len, static_cast<int>(ci));
        slot[36 * t + 6 * i + j] = static_cast<int>(K.outerIndexPtr()[cj] + (at - rows));
      }
  }
  trip.clear();
  trip.shrink_to_fit();
  Eigen::CholmodSimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> ldlt;
  ldlt.cholmod().print = 0;  // the library never prints: a failed factorization is reported by info()
  ldlt.analyzePattern(K);

  double E = energy(x);
  res.start_energy = res.energy = E;
  Eigen::VectorXd rhs(n);
  std::vector<double> y(2 * nV);
  int small = 0;
  for (int it = 0; it < o.max_iterations; ++it) {
    // ---- Local step: per face, SLIM's weights and target rotation.
    auto t0 = std::chrono::steady_clock::now();
    std::fill(K.valuePtr(), K.valuePtr() + K.nonZeros(), 0.0);
    rhs.setZero();
    for (std::size_t t = 0; t < nF; ++t) {
      const Mat2 J = mul(X_of(t, x), D[t]);
      Mat2 U, Vt;
      double s1, s2;
      svd2(J, U, s1, s2, Vt);
      // Symmetric Dirichlet per singular value: f(s) = s^2 + s^-2; SLIM's
      // weight w^2 = f'(s) / (2 (s - 1)) = (s + 1)(s^2 + 1) / s^3 (> 0).
      const double w1 = std::sqrt((s1 + 1) * (s1 * s1 + 1) / (s1 * s1 * s1));
      const double w2 = std::sqrt((s2 + 1) * (s2 * s2 + 1) / (s2 * s2 * s2));
      const Mat2 W = mul(mul(U, Mat2{w1, 0, 0, w2}), Mat2{U.a, U.c, U.b, U.d});
      const Mat2 R = mul(U, Vt);
      const Mat2 WR = mul(W, R);
      // Gradient coefficients: column j of J is sum_k g[k][j] x_k.
      const Mat2& M = D[t];
      const double g[3][2] = {{-(M.a + M.c), -(M.b + M.d)}, {M.a, M.b}, {M.c, M.d}};
      const auto& tri = dd.triangles[t];
      // Residual (i, j): sum_r W_ir sum_k g[k][j] x^(r)_k - (W R)_ij over the
      // six coordinates (k + 3 r).
      const double Wm[2][2] = {{W.a, W.b}, {W.c, W.d}};
      const double WRm[2][2] = {{WR.a, WR.b}, {WR.c, WR.d}};
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          double a[6];
          for (int r = 0; r < 2; ++r)
            for (int k = 0; k < 3; ++k) a[k + 3 * r] = Wm[i][r] * g[k][j];
          double b = WRm[i][j];
          // Fixed coordinates move to the right-hand side.
          for (int p = 0; p < 6; ++p) {
            const std::uint32_t cp = coord[2 * tri[p % 3] + p / 3];
            if (cp == kNone) b -= a[p] * x[2 * tri[p % 3] + p / 3];
          }
          for (int p = 0; p < 6; ++p) {
            const std::uint32_t cp = coord[2 * tri[p % 3] + p / 3];
            if (cp == kNone) continue;
            rhs[cp] += area[t] * a[p] * b;
            for (int q = 0; q < 6; ++q) {
              const int s = slot[36 * t + 6 * p + q];
              if (s >= 0) K.valuePtr()[s] += area[t] * a[p] * a[q];
            }
          }
        }
    }
    res.assemble_ms += ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    ldlt.factorize(K);
    res.factor_ms += ms_since(t0);
    if (ldlt.info() != Eigen::Success) break;
    t0 = std::chrono::steady_clock::now();
    Eigen::VectorXd sol = ldlt.solve(rhs);
    res.solve_ms += ms_since(t0);

    // ---- Direction, the largest flip-free step, backtracking on energy.
    std::vector<double> dir(2 * nV, 0.0);
    for (std::size_t c = 0; c < 2 * nV; ++c)
      if (coord[c] != kNone) dir[c] = sol[coord[c]] - x[c];
    double tmax = 1.0 / 0.8;
    for (std::size_t t = 0; t < nF; ++t) {
      const Mat2 X = X_of(t, x), dX = X_of(t, dir);
      // det(X + s dX) = qa s^2 + qb s + qc, qc > 0.
      const double qa = dX.det(), qb = X.a * dX.d + dX.a * X.d - X.b * dX.c - dX.b * X.c, qc = X.det();
      double root = std::numeric_limits<double>::infinity();
      if (std::abs(qa) < 1e-300 * std::abs(qb) || qa == 0) {
        if (qb < 0) root = -qc / qb;
      } else {
        const double disc2 = qb * qb - 4 * qa * qc;
        if (disc2 >= 0) {
          const double sq = std::sqrt(disc2);
          // Stable roots: q = -(qb + sign(qb) sq) / 2; roots q / qa and qc / q.
          const double qq = -0.5 * (qb + (qb >= 0 ? sq : -sq));
          for (double r : {qq / qa, qq != 0 ? qc / qq : std::numeric_limits<double>::infinity()})
            if (r > 0) root = std::min(root, r);
        }
      }
      tmax = std::min(tmax, root);
    }
    double step = 0.8 * tmax;
    bool kept = false;
    double Enew = E;
    for (int tries = 0; tries < 40 && step > 1e-14; ++tries) {
      for (std::size_t c = 0; c < 2 * nV; ++c) y[c] = coord[c] == kNone ? x[c] : x[c] + step * dir[c];
      Enew = energy(y);
      if (!(Enew < E)) {
        step /= 2;
        continue;
      }
      Drawing cand;
      cand.method = start.method;
      cand.uv.resize(nV);
      for (std::size_t v = 0; v < nV; ++v) cand.uv[v] = {y[2 * v], y[2 * v + 1]};
      t0 = std::chrono::steady_clock::now();
      const bool ok = o.accept(cand);
      res.certify_ms += ms_since(t0);
      if (!ok) {
        ++res.rejected;
        step /= 2;
        continue;
      }
      res.drawing.uv = std::move(cand.uv);
      kept = true;
      break;
    }
    if (!kept) break;
    x.swap(y);
    const double gain = E - Enew, excess = E - 4.0;
    E = Enew;
    res.energy = E;
    ++res.iterations;
    if (o.progress) o.progress(res.iterations, E);
    // A step cut short by the flip barrier gains little and the next may
    // gain much: stop after `patience` small gains in a row.
    small = gain < o.tolerance * std::max(excess, 1e-12) ? small + 1 : 0;
    if (small >= o.patience) break;
  }
  return res;
}

}  // namespace cutfold
