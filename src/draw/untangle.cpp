// untangle_drawing (regularized barrier energy, projected Newton, a
// shrinking eps).
//
// Glossary:
//   coord[2v + r]  index among the unknowns of coordinate r (0 = u, 1 = v) of
//                  disc vertex v, or kFixed on the boundary
//   y         interleaved coordinates of every disc vertex (u at 2v, v at 2v + 1);
//             boundary entries never change
//   g         the energy's gradient over the unknowns
//   H         its Hessian with each face's 4x4 block (in J) projected to
//             positive semidefinite, lower triangle (pattern.matrix)
// Loop invariant: y holds the best iterate of the current round.
#include "cutfold/draw/untangle.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cutfold/error.hpp"
#include "cutfold/draw/detail/rest_shapes.hpp"

namespace cutfold {
namespace {
using detail::Mat2;
using detail::mul;

// chi(d, eps) = (d + sqrt(eps^2 + d^2)) / 2 without cancellation for d < 0.
double chi(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  return d >= 0 ? (d + r) / 2 : eps * eps / (2 * (r - d));
}
double chi_prime(double d, double eps) { return (1 + d / std::sqrt(eps * eps + d * d)) / 2; }

// chi''(d, eps).
double chi_second(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  return eps * eps / (2 * r * r * r);
}
}  // namespace

UntangleResult untangle_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const UntangleOptions& o, const AcceptDrawing& accept, const Progress& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  const auto& dd = disc.data();
  const std::size_t nV = disc.vertex_count(), nF = dd.triangles.size();
  if (!accept) throw InternalError("untangle_drawing: no certificate to accept the result");
  if (start.uv.size() != nV || !start.exact_uv.empty())
    throw InternalError("untangle_drawing: the start must be a double drawing of the disc");
  UntangleResult res;
  res.drawing = start;
  const detail::RestShapes rs = detail::rest_shapes(disc, placement);
  if (!rs.valid) return res;

  std::vector<std::uint32_t> coord(2 * nV, 0);
  for (auto b : dd.boundary) coord[2 * b] = coord[2 * b + 1] = detail::kFixed;
  std::uint32_t n = 0;
  for (auto& c : coord)
    if (c != detail::kFixed) c = n++;
  std::vector<double> y = detail::interleaved(start);
  auto min_det = [&](const std::vector<double>& z) {
    double m = std::numeric_limits<double>::infinity();
    std::size_t bad = 0;
    for (std::size_t t = 0; t < nF; ++t) {
      const double d = mul(detail::uv_edges(dd.triangles[t], z), rs.inverse[t]).det();
      m = std::min(m, d);
      bad += !(d > 0);
    }
    return std::pair{m, bad};
  };
  auto [dmin, bad] = min_det(y);
  res.start_nonpositive = bad;
  if (n == 0) return res;

  // Energy only (for the line search).
  auto energy = [&](const std::vector<double>& z, double eps) {
    ++res.evaluations;
    double e = 0;
    for (std::size_t t = 0; t < nF; ++t) {
      const Mat2 J = mul(detail::uv_edges(dd.triangles[t], z), rs.inverse[t]);
      const double d = J.det();
      e += rs.area[t] * (J.frob2() + d * d + 1) / (2 * chi(d, eps));
    }
    return e;
  };
  // Energy, gradient over the unknowns, and the projected Hessian into
  // pattern.matrix (untangling_energy per face).
  detail::Cholesky llt;
  llt.set_threads(o.threads);
  detail::FacePattern pattern = detail::ordered_face_pattern(disc, coord, n, llt, o.supernodal_unknowns);
  Eigen::VectorXd g(n);
  auto evaluate = [&](const std::vector<double>& z, double eps) {
    ++res.evaluations;
    g.setZero();
    std::fill(pattern.matrix.valuePtr(), pattern.matrix.valuePtr() + pattern.matrix.nonZeros(), 0.0);
    double e = 0;
    for (std::size_t t = 0; t < nF; ++t) {
      const Mat2 J = mul(detail::uv_edges(dd.triangles[t], z), rs.inverse[t]);
      const FaceEnergy fe = untangling_energy({J.a, J.b, J.c, J.d}, eps);
      e += rs.area[t] * fe.energy;
      detail::add_face_terms(pattern, coord, t, dd.triangles[t], rs.inverse[t], rs.area[t], fe, g);
    }
    return e;
  };
  const std::vector<std::uint32_t> diagonal = detail::diagonal_slots(pattern.matrix);

  double eps = std::max(1e-3, std::abs(std::min(dmin, 0.0)));
  std::vector<double> trial(y.size());
  int stuck = 0;  // rounds in a row whose non-positive triangles did not decrease
  for (int round = 0; round < o.max_rounds; ++round) {
    ++res.rounds;
    double E = 0;
    const double E_before = energy(y, eps);
    for (int step = 0; step < o.max_steps; ++step) {
      E = evaluate(y, eps);
      // A small multiple of the mean diagonal keeps the projected Hessian
      // (semidefinite) invertible; raised when the factorization fails.
      double mean = 0;
      for (std::uint32_t k = 0; k < n; ++k) mean += pattern.matrix.valuePtr()[diagonal[k]];
      mean = std::max(mean / n, 1e-300);
      double shift = 1e-8 * mean;
      Eigen::VectorXd dir;
      for (int tries = 0; tries < 8; ++tries, shift *= 100) {
        for (std::uint32_t k = 0; k < n; ++k) pattern.matrix.valuePtr()[diagonal[k]] += shift;
        llt.factorize(pattern.matrix);
        for (std::uint32_t k = 0; k < n; ++k) pattern.matrix.valuePtr()[diagonal[k]] -= shift;
        if (llt.info() != Eigen::Success) continue;
        dir = llt.solve(-g);
        if (llt.info() == Eigen::Success && dir.allFinite()) break;
        dir.resize(0);
      }
      if (dir.size() == 0) break;
      const double slope = g.dot(dir);
      if (!(slope < 0)) break;
      double s = 1, En = E;
      bool moved = false;
      for (int tries = 0; tries < 40; ++tries, s /= 2) {
        trial = y;
        for (std::size_t v = 0; v < 2 * nV; ++v)
          if (coord[v] != detail::kFixed) trial[v] += s * dir[coord[v]];
        En = energy(trial, eps);
        if (En <= E + 1e-4 * s * slope) {
          moved = true;
          break;
        }
      }
      if (!moved) break;
      ++res.steps;
      y.swap(trial);
      const double gain = E - En;
      E = En;
      if (gain <= o.tolerance * std::abs(E)) break;
    }
    const std::size_t before = bad;
    std::tie(dmin, bad) = min_det(y);
    if (progress)
      progress("round " + std::to_string(res.rounds) + ", " + std::to_string(res.steps) + " Newton steps, " +
               std::to_string(bad) + " triangles not yet positive");
    // Give up when the folded and collapsed triangles stop decreasing.
    stuck = bad < before ? 0 : stuck + 1;
    if (bad > 0 && stuck >= o.patience) break;
    if (bad == 0) {
      Drawing cand = detail::drawing_of(y, start.method);
      if (accept(cand)) {
        const bool polishing = res.untangled;
        res.drawing = std::move(cand);
        res.untangled = true;
        if (polishing) ++res.polished;
        if (res.polished >= o.polish_rounds || (polishing && !(E < 0.99 * E_before))) break;
      } else if (res.untangled) {
        break;  // keep the last accepted drawing
      }
    } else if (res.untangled) {
      break;
    }
    // Garanzha et al.'s schedule: sigma measures how much this round's
    // minimization achieved; mu = (1 - sigma) chi(d_min, eps) is the
    // target for the smallest determinant, and eps shrinks so that a
    // triangle at d_min reaches chi = mu (eps = 2 sqrt(mu (mu - d_min)));
    // with every determinant above mu, eps all but vanishes.
    const double sigma = std::max(1 - E / E_before, 0.1);
    const double mu = (1 - sigma) * chi(dmin, eps);
    eps = dmin < mu ? 2 * std::sqrt(mu * (mu - dmin)) : 1e-10;
  }
  if (!res.untangled) res.drawing = detail::drawing_of(y, start.method);
  res.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

FaceEnergy untangling_energy(const std::array<double, 4>& j, double eps) {
  // With N = |J|^2 + d^2 + 1, h = 1 / (2 chi(d, eps)) and C = cof J (= dd/dJ):
  //   f = N h,  df = h dN + N h' C,  dN = 2 J + 2 d C;
  // as a function of a = |J|^2 and d: f_a = h, f_d = 2 d h + N h',
  // f_aa = 0, f_ad = h', f_dd = 2 h + 4 d h' + N h''.
  const Mat2 J{j[0], j[1], j[2], j[3]};
  const double d = J.det(), c = chi(d, eps), N = J.frob2() + d * d + 1;
  const double cp = chi_prime(d, eps), cpp = chi_second(d, eps);
  const double h = 1 / (2 * c), h1 = -cp / (2 * c * c), h2 = -cpp / (2 * c * c) + cp * cp / (c * c * c);
  const double C[4] = {J.d, -J.c, -J.b, J.a};
  FaceEnergy out;
  out.energy = N * h;
  for (int k = 0; k < 4; ++k) out.gradient[k] = h * (2 * j[k] + 2 * d * C[k]) + N * h1 * C[k];
  const Eigen::Matrix4d H =
      detail::projected_isotropic_hessian(J, {h, 2 * d * h + N * h1, 0, h1, 2 * h + 4 * d * h1 + N * h2});
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) out.hessian[4 * r + k] = H(r, k);
  return out;
}

}  // namespace cutfold
