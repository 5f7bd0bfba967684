// Tutte drawings: the double solve and its refinement in MPFR.
//
// Glossary:
//   unknown[v]  index of interior vertex v among the unknowns, or kNone
//   edges, w    undirected disc edges and their positive weights (doubles)
//   nbr         per unknown i: (neighbour disc vertex, weight) pairs; the
//               equation of i is  sum_j w_ij (x_j - x_i) = 0
//   solver      the Cholesky factorization of L, made once
#include <mpfr.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

#include "cutfold/draw/tutte.hpp"
#include "cutfold/error.hpp"

namespace cutfold {

const char* weights_name(TutteWeights w) {
  switch (w) {
    case TutteWeights::Uniform: return "uniform";
    case TutteWeights::Length: return "length";
  }
  return "uniform";
}

namespace {
constexpr std::uint32_t kNone = UINT32_MAX;

// RAII array of MPFR numbers.
class MpfrArray {
 public:
  MpfrArray(std::size_t n, mpfr_prec_t prec) : v_(n) {
    for (auto& x : v_) mpfr_init2(x, prec);
  }
  ~MpfrArray() {
    for (auto& x : v_) mpfr_clear(x);
  }
  MpfrArray(const MpfrArray&) = delete;
  MpfrArray& operator=(const MpfrArray&) = delete;
  mpfr_t& operator[](std::size_t i) { return v_[i]; }

 private:
  std::vector<mpfr_t> v_;
};
}  // namespace

struct TutteSolver::Impl {
  std::string method;
  std::size_t V = 0;
  std::uint32_t n = 0;
  std::vector<std::uint32_t> unknown;
  std::vector<std::uint32_t> interior;  // unknown index -> disc vertex
  std::vector<std::array<double, 2>> fixed_uv;  // per disc vertex (boundary only meaningful)
  std::vector<std::vector<std::pair<std::uint32_t, double>>> nbr;
  std::vector<double> diag;
  Eigen::SparseMatrix<double> L;
  Eigen::MatrixXd rhs;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> solver;
};

TutteSolver::TutteSolver(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const auto& d = disc.data();
  s.method = std::string("tutte/") + weights_name(weights);
  s.V = disc.vertex_count();
  s.unknown.assign(s.V, kNone);
  s.fixed_uv.assign(s.V, {0.0, 0.0});
  std::vector<char> fixed(s.V, 0);
  for (std::size_t i = 0; i < d.boundary.size(); ++i) {
    s.fixed_uv[d.boundary[i]] = placement.uv[i];
    fixed[d.boundary[i]] = 1;
  }
  for (std::uint32_t v = 0; v < s.V; ++v)
    if (!fixed[v]) {
      s.unknown[v] = s.n++;
      s.interior.push_back(v);
    }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * d.triangles.size());
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());

  std::vector<double> w(edges.size(), 1.0);
  if (weights == TutteWeights::Length) {
    // Spring strength proportional to 3D length, scaled to mean 1 (the
    // drawing does not change under scaling; the refinement's stopping
    // rule is relative to weights of about 1).
    double mean = 0;
    for (std::size_t e = 0; e < edges.size(); ++e) {
      const auto& p = d.points[d.surface_vertex[edges[e].first]];
      const auto& q = d.points[d.surface_vertex[edges[e].second]];
      w[e] = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
      mean += w[e];
    }
    mean /= static_cast<double>(std::max<std::size_t>(1, edges.size()));
    for (double& x : w) x = mean > 0 ? std::max(x / mean, 1e-12) : 1.0;
  }

  s.nbr.resize(s.n);
  s.diag.assign(s.n, 0.0);
  s.rhs = Eigen::MatrixXd::Zero(s.n, 2);
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(2 * edges.size() + s.n);
  for (std::size_t e = 0; e < edges.size(); ++e) {
    auto [a, b] = edges[e];
    std::uint32_t ia = s.unknown[a], ib = s.unknown[b];
    if (ia != kNone) {
      s.diag[ia] += w[e];
      s.nbr[ia].emplace_back(b, w[e]);
    }
    if (ib != kNone) {
      s.diag[ib] += w[e];
      s.nbr[ib].emplace_back(a, w[e]);
    }
    if (ia != kNone && ib != kNone) {
      trip.emplace_back(ia, ib, -w[e]);
      trip.emplace_back(ib, ia, -w[e]);
    } else if (ia != kNone) {
      s.rhs(ia, 0) += w[e] * s.fixed_uv[b][0];
      s.rhs(ia, 1) += w[e] * s.fixed_uv[b][1];
    } else if (ib != kNone) {
      s.rhs(ib, 0) += w[e] * s.fixed_uv[a][0];
      s.rhs(ib, 1) += w[e] * s.fixed_uv[a][1];
    }
  }
  if (s.n == 0) return;
  for (std::uint32_t i = 0; i < s.n; ++i) trip.emplace_back(i, i, s.diag[i]);
  s.L.resize(s.n, s.n);
  s.L.setFromTriplets(trip.begin(), trip.end());
  s.solver.compute(s.L);
  if (s.solver.info() != Eigen::Success)
    throw InternalError("tutte_drawing: the Cholesky factorization of the " + std::to_string(s.n) + "x" +
                        std::to_string(s.n) + " Laplacian failed");
}

TutteSolver::~TutteSolver() = default;

Drawing TutteSolver::solve_double(TutteStats* stats) {
  Impl& s = *impl_;
  Drawing out;
  out.method = s.method;
  out.uv = s.fixed_uv;
  if (s.n == 0) return out;
  Eigen::MatrixXd x = s.solver.solve(s.rhs);
  for (std::uint32_t i = 0; i < s.n; ++i) out.uv[s.interior[i]] = {x(i, 0), x(i, 1)};
  if (stats) {
    stats->interior_vertices = s.n;
    stats->nonzeros = static_cast<std::size_t>(s.L.nonZeros());
    Eigen::MatrixXd r = s.L * x - s.rhs;
    double worst = 0;
    for (std::uint32_t i = 0; i < s.n; ++i)
      worst = std::max(worst, std::max(std::abs(r(i, 0)), std::abs(r(i, 1))) / s.diag[i]);
    stats->max_residual = worst;
  }
  return out;
}

Drawing TutteSolver::refine(const Drawing& start, int bits, RefineStats* stats) {
  Impl& s = *impl_;
  if (start.uv.size() != s.V) throw InternalError("TutteSolver::refine: the start drawing has the wrong size");
  const mpfr_prec_t P = bits;
  const mpfr_prec_t Pr = bits + 64;  // residual precision
  MpfrArray x(2 * s.n, P), r(2 * s.n, Pr);
  mpfr_t diff, term, corr;
  mpfr_inits2(Pr, diff, term, corr, static_cast<mpfr_ptr>(nullptr));
  // Start from the exact start coordinates when present, else its doubles.
  for (std::uint32_t i = 0; i < s.n; ++i)
    for (int k = 0; k < 2; ++k) {
      std::uint32_t v = s.interior[i];
      if (!start.exact_uv.empty()) {
        const Dyadic& q = start.exact_uv[v][k];
        mpfr_set_z_2exp(x[2 * i + k], q.mantissa.get_mpz_t(), q.exponent, MPFR_RNDN);
      } else {
        mpfr_set_d(x[2 * i + k], start.uv[v][k], MPFR_RNDN);
      }
    }
  auto value = [&](std::uint32_t v, int k, mpfr_t out) {
    std::uint32_t j = s.unknown[v];
    if (j == kNone) mpfr_set_d(out, s.fixed_uv[v][k], MPFR_RNDN);  // exact: a double
    else mpfr_set(out, x[2 * j + k], MPFR_RNDN);
  };
  mpfr_t xj;
  mpfr_init2(xj, P);
  Eigen::MatrixXd rd(s.n, 2);
  int it = 0;
  long best = LONG_MAX, stalls = 0, emax = LONG_MIN;
  const int max_iterations = 8 + bits / 4;
  for (; it < max_iterations; ++it) {
    // r_i = sum_j w_ij (x_j - x_i), in MPFR at P + 64 bits.
    emax = LONG_MIN;
    for (std::uint32_t i = 0; i < s.n; ++i)
      for (int k = 0; k < 2; ++k) {
        mpfr_set_zero(r[2 * i + k], 1);
        for (const auto& [v, w] : s.nbr[i]) {
          value(v, k, xj);
          mpfr_sub(diff, xj, x[2 * i + k], MPFR_RNDN);
          mpfr_mul_d(term, diff, w, MPFR_RNDN);
          mpfr_add(r[2 * i + k], r[2 * i + k], term, MPFR_RNDN);
        }
        if (!mpfr_zero_p(r[2 * i + k])) emax = std::max<long>(emax, mpfr_get_exp(r[2 * i + k]));
      }
    if (emax == LONG_MIN || emax < 8 - static_cast<long>(bits)) break;  // converged
    if (emax < best) {
      best = emax;
      stalls = 0;
    } else if (++stalls >= 3) {
      break;  // no longer shrinking: the double factorization cannot do better
    }
    // Scale into double range, correct through the double factorization.
    for (std::uint32_t i = 0; i < s.n; ++i)
      for (int k = 0; k < 2; ++k) {
        mpfr_mul_2si(diff, r[2 * i + k], -emax, MPFR_RNDN);
        rd(i, k) = mpfr_get_d(diff, MPFR_RNDN);
      }
    Eigen::MatrixXd dx = s.solver.solve(rd);
    for (std::uint32_t i = 0; i < s.n; ++i)
      for (int k = 0; k < 2; ++k) {
        mpfr_set_d(corr, dx(i, k), MPFR_RNDN);
        mpfr_mul_2si(corr, corr, emax, MPFR_RNDN);
        mpfr_add(x[2 * i + k], x[2 * i + k], corr, MPFR_RNDN);
      }
  }
  Drawing out;
  out.method = s.method;
  out.arithmetic = "bigfloat";
  out.bits = bits;
  out.uv = s.fixed_uv;
  out.exact_uv.resize(s.V);
  for (std::uint32_t v = 0; v < s.V; ++v)
    for (int k = 0; k < 2; ++k) {
      std::uint32_t j = s.unknown[v];
      if (j == kNone) {
        out.exact_uv[v][k] = dyadic_from_double(s.fixed_uv[v][k]);
      } else {
        mpz_class m;
        mpfr_exp_t e = mpfr_get_z_2exp(m.get_mpz_t(), x[2 * j + k]);
        out.exact_uv[v][k] = Dyadic{m, static_cast<long>(e)};
        out.uv[v][k] = mpfr_get_d(x[2 * j + k], MPFR_RNDN);
      }
    }
  mpfr_clears(diff, term, corr, xj, static_cast<mpfr_ptr>(nullptr));
  if (stats) {
    stats->bits = bits;
    stats->iterations = it;
    stats->final_residual_exponent = emax;
  }
  return out;
}

Drawing tutte_drawing(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights,
                      TutteStats* stats) {
  TutteSolver s(disc, placement, weights);
  return s.solve_double(stats);
}

}  // namespace cutfold
