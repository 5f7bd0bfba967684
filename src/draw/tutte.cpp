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
#include <Eigen/OrderingMethods>
#include <Eigen/CholmodSupport>
#include <Eigen/UmfPackSupport>
#include <gmpxx.h>
#include <algorithm>
#include <cmath>

#include "cutfold/draw/tutte.hpp"
#include "cutfold/exact/dixon.hpp"
#include "cutfold/error.hpp"
#include "cutfold/quality/quality.hpp"
#include "cutfold/draw/detail/blas_threads.hpp"

namespace cutfold {

const NameTable<TutteWeights>& tutte_weights_names() {
  static const NameTable<TutteWeights> table{{TutteWeights::Uniform, "uniform"},
                                             {TutteWeights::Length, "length"},
                                             {TutteWeights::MeanValue, "mean-value"},
                                             {TutteWeights::Stretch, "stretch"},
                                             {TutteWeights::StretchOnce, "stretch-once"}};
  return table;
}

const char* weights_name(TutteWeights w) { return name_in(tutte_weights_names(), w); }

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
  bool symmetric = true;                 // w_ij == w_ji: Cholesky; otherwise LU
  std::vector<std::uint32_t> unknown;
  std::vector<std::uint32_t> interior;   // unknown index -> disc vertex
  std::vector<std::array<double, 2>> fixed_uv;  // per disc vertex (boundary only meaningful)
  std::vector<std::vector<std::pair<std::uint32_t, double>>> nbr;  // per unknown: (disc neighbour, w_ij > 0)
  std::vector<double> diag;
  Eigen::SparseMatrix<double> L;
  Eigen::MatrixXd rhs;
  // Non-symmetric systems by SuiteSparse's UMFPACK: the mean value
  // system's LU took 85 ms on armadillo.off's 26k unknowns and 176 ms on
  // refined_elephant.off's 44k, against 151 and 305 ms with Eigen's
  // SparseLU (COLAMD). For the symmetric ones Eigen's and CHOLMOD's
  // simplicial Cholesky took the same time (27-30 ms, 54-56 ms).
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::AMDOrdering<int>> llt;
  // With a carried order (TutteOrder) the unknowns are already numbered
  // in it, and Cholesky takes them as they are.
  bool carried = false;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> llt_carried;
  // From kSupernodalUnknowns unknowns on, symmetric systems go to
  // CHOLMOD's supernodal Cholesky (dense blocks through the BLAS): on
  // bunny00.off subdivided twice (603k unknowns) 3.7 s against 6.4 s for
  // the simplicial one with its ordering, on OpenBLAS; at 150k unknowns
  // the simplicial one is as fast (0.67 s against 0.73 s). Its order is
  // its own (none is carried to the next disc).
  static constexpr std::uint32_t kSupernodalUnknowns = 300000;
  // Its elimination order is CHOLMOD's own on the first disc (AMD, and
  // METIS where AMD's fill is high: most of the analysis's time), and the
  // carried one on the next (unknowns numbered in it, CHOLMOD told to keep
  // it): the augmentation's discs differ from the first by the paths cut
  // open, whose vertices leave the system, and an order restricted to a
  // subgraph makes no more fill on it.
  struct SupernodalLLT : Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> {
    // Unknown Perm[k] is eliminated k-th.
    const int* perm() const { return m_cholmodFactor ? static_cast<const int*>(m_cholmodFactor->Perm) : nullptr; }
  };
  std::unique_ptr<SupernodalLLT> supernodal;
  // UMFPACK's LU, whose numeric factorization can be freed on its own
  // (the symbolic analysis kept for the next round).
  struct LU : Eigen::UmfPackLU<Eigen::SparseMatrix<double>> {
    void free_numeric() {
      if (m_numeric) Eigen::umfpack_free_numeric(&m_numeric, double(), int());
      m_numeric = nullptr;
      m_factorizationIsOk = false;
    }
  };
  LU lu;
  bool lu_analysed = false;  // lu's symbolic analysis is of L's pattern (the same in every round)
  // The solution of the system last factorized, once solved: the stretch
  // reweighting's last solve is the drawing tutte_drawing returns (0.75 s
  // of UMFPACK solves at 603k unknowns).
  int factorization = 0, solved = -1;
  Eigen::MatrixXd x;
  int stretch_iterations = 0;

  // The constructor's steps (below): the unknowns, one of the three ways
  // to weigh the rows, the order chosen for the next disc, and the
  // stretch reweighting.
  void number_unknowns(const DiscData& d, const BoundaryPlacement& placement, const TutteOrder* order,
                       bool symmetric_weights);
  void uniform_rows(const DiscData& d);
  void length_rows(const DiscData& d);
  void mean_value_rows(const DiscData& d);
  std::size_t target_rows(const DiscData& d, const std::vector<std::array<double, 2>>& x);
  void record_order(const DiscData& d, TutteOrder& order) const;
  void reweight_by_stretch(const Disc& disc, int max_rounds, const std::function<Drawing()>& solve_double);
  // The drawing of the unknowns x (MPFR, 2 per unknown) at `bits`: their
  // exact dyadics and nearest doubles, the boundary's doubles exactly.
  Drawing bigfloat_drawing(MpfrArray& x, int bits) const;

  Eigen::MatrixXd solve(const Eigen::MatrixXd& b) {
    if (!symmetric) {
      const detail::OneBlasThread one_thread;  // as for the LU (assemble_and_factor)
      return lu.solve(b);
    }
    if (supernodal) return supernodal->solve(b);
    return carried ? Eigen::MatrixXd(llt_carried.solve(b)) : Eigen::MatrixXd(llt.solve(b));
  }

  // L x = rhs from nbr: row i is sum_j w_ij (x_i - x_j) = 0, boundary x_j moved right.
  // L is written column by column where it lies, without triplets and
  // the copies setFromTriplets makes of them (at 603k unknowns the
  // triplets alone took 134 MB), and the last LU is freed first: an LU
  // of every interior vertex beside the next system's assembly was the
  // stage's peak of memory (docs/decisions.md, "Memory and pages").
  void assemble_and_factor() {
    ++factorization;
    if (!symmetric) lu.free_numeric();
    diag.assign(n, 0.0);
    rhs = Eigen::MatrixXd::Zero(n, 2);
    std::vector<int> count(n + 1, 0);  // entries per column, then each column's start
    for (std::uint32_t i = 0; i < n; ++i) {
      ++count[i + 1];
      for (const auto& [v, w] : nbr[i])
        if (unknown[v] != kNone) ++count[unknown[v] + 1];
    }
    for (std::uint32_t j = 0; j < n; ++j) count[j + 1] += count[j];
    L = Eigen::SparseMatrix<double>();  // its storage freed before the next is made
    L.resize(n, n);
    L.resizeNonZeros(count[n]);
    int* outer = L.outerIndexPtr();
    int* inner = L.innerIndexPtr();
    double* value = L.valuePtr();
    std::copy(count.begin(), count.end(), outer);
    // Rows go into each column in increasing order, so every column is
    // sorted; a row's neighbours are distinct (each way of weighing the
    // rows makes them so), so no entry is written twice.
    for (std::uint32_t i = 0; i < n; ++i) {
      for (const auto& [v, w] : nbr[i]) {
        diag[i] += w;
        if (const std::uint32_t j = unknown[v]; j != kNone) {
          inner[count[j]] = static_cast<int>(i);
          value[count[j]++] = -w;
        } else {
          rhs(i, 0) += w * fixed_uv[v][0];
          rhs(i, 1) += w * fixed_uv[v][1];
        }
      }
      inner[count[i]] = static_cast<int>(i);
      value[count[i]++] = diag[i];
    }
    bool ok;
    if (symmetric && n >= kSupernodalUnknowns) {
      supernodal = std::make_unique<SupernodalLLT>();
      if (carried) {
        supernodal->cholmod().nmethods = 1;
        supernodal->cholmod().method[0].ordering = CHOLMOD_NATURAL;
      }
      supernodal->compute(L);
      ok = supernodal->info() == Eigen::Success;
    } else if (symmetric && carried) {
      llt_carried.compute(L);
      ok = llt_carried.info() == Eigen::Success;
    } else if (symmetric) {
      llt.compute(L);
      ok = llt.info() == Eigen::Success;
    } else {
      // The reweighting rounds keep the pattern: UMFPACK's symbolic
      // analysis (its column order, a third of the first LU's time on
      // armadillo.off) is done once.
      const detail::OneBlasThread one_thread;  // cutfold/draw/detail/blas_threads.hpp
      if (!lu_analysed) lu.analyzePattern(L);
      lu_analysed = true;
      lu.factorize(L);
      ok = lu.info() == Eigen::Success;
    }
    if (ok) return;
    const std::string what = std::string("tutte_drawing: the ") + (symmetric ? "Cholesky" : "LU") +
                             " factorization of the " + std::to_string(n) + "x" + std::to_string(n) + " " + method +
                             " system failed";
    // Uniform weights do not depend on the geometry: their matrix is an
    // irreducibly diagonally dominant M-matrix, so a failure is a bug.
    // Geometric weights on a degenerate surface (coincident vertices,
    // faces of zero area) may be singular in doubles: a property of the
    // input, reported as such (draw_disc then falls back to uniform).
    if (method == "tutte/uniform") throw InternalError(what);
    throw Unsupported(what + ": the weights are degenerate on this surface (coincident vertices or faces of zero "
                             "area?); uniform weights do not depend on the geometry");
  }
};

namespace {

double dist3(const std::array<double, 3>& p, const std::array<double, 3>& q) {
  return std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
}

// tan(theta / 2) of the angle at p between p->a and p->b: |u x v| / (|u||v| + u.v).
double tan_half_angle(const std::array<double, 3>& p, const std::array<double, 3>& a, const std::array<double, 3>& b) {
  double u[3] = {a[0] - p[0], a[1] - p[1], a[2] - p[2]}, v[3] = {b[0] - p[0], b[1] - p[1], b[2] - p[2]};
  double cx = u[1] * v[2] - u[2] * v[1], cy = u[2] * v[0] - u[0] * v[2], cz = u[0] * v[1] - u[1] * v[0];
  double cross = std::sqrt(cx * cx + cy * cy + cz * cz);
  double dot = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  double nu = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]), nv = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  double den = nu * nv + dot;
  return den > 0 ? cross / den : 1e12;  // an angle of pi: tan(pi/2)
}

}  // namespace

// A disc vertex's point on the surface.
const std::array<double, 3>& point_of(const DiscData& d, std::uint32_t v) { return d.points[d.surface_vertex[v]]; }

// The unknowns: the interior vertices, in the carried order when there is
// one, the boundary fixed on the placement.
void TutteSolver::Impl::number_unknowns(const DiscData& d, const BoundaryPlacement& placement, const TutteOrder* order,
                                        bool symmetric_weights) {
  unknown.assign(V, kNone);
  fixed_uv.assign(V, {0.0, 0.0});
  std::vector<char> fixed(V, 0);
  for (std::size_t i = 0; i < d.boundary.size(); ++i) {
    fixed_uv[d.boundary[i]] = placement.uv[i];
    fixed[d.boundary[i]] = 1;
  }
  for (std::uint32_t v = 0; v < V; ++v)
    if (!fixed[v]) interior.push_back(v);
  carried = order && symmetric_weights && !order->rank.empty();
  if (carried) {
    // Vertices without a rank (chord midpoints: two interior neighbours
    // at most, so eliminating them first adds one fill entry each) go
    // first, the others in the carried order.
    auto key = [&](std::uint32_t v) -> std::uint64_t {
      const std::uint32_t p = d.surface_vertex[v];
      return p < d.mesh_vertices && p < order->rank.size() && order->rank[p] != kNone ? order->rank[p] + 1ull : 0;
    };
    std::stable_sort(interior.begin(), interior.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return key(a) < key(b); });
  }
  for (std::uint32_t v : interior) unknown[v] = n++;
  nbr.resize(n);
}

// Uniform weights. An interior vertex's link is one closed cycle, so each
// neighbour follows it in exactly one of its triangles: the rows come from
// the corners without sorting the edges (the augmentation draws a disc per
// round). Each row is put in increasing neighbour order, the order the edge
// list gave, so the sums and the drawing are the same.
void TutteSolver::Impl::uniform_rows(const DiscData& d) {
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k)
      if (unknown[t[k]] != kNone) nbr[unknown[t[k]]].emplace_back(t[(k + 1) % 3], 1.0);
  // Each row's neighbours once, a repeated one's weights summed: every
  // way of weighing the rows leaves them distinct (assemble_and_factor).
  for (auto& row : nbr) {
    std::sort(row.begin(), row.end());
    std::size_t to = 0;
    for (std::size_t k = 0; k < row.size(); ++k)
      if (to > 0 && row[to - 1].first == row[k].first) row[to - 1].second += row[k].second;
      else row[to++] = row[k];
    row.resize(to);
  }
  symmetric = true;
}

// Spring strength proportional to 3D length, scaled to mean 1 (the drawing
// does not change under scaling; the refinement's stopping rule is
// relative to weights of about 1).
void TutteSolver::Impl::length_rows(const DiscData& d) {
  auto point = [&](std::uint32_t v) -> const std::array<double, 3>& { return point_of(d, v); };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  edges.reserve(3 * d.triangles.size());
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) edges.emplace_back(std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]));
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  std::vector<double> w(edges.size(), 1.0);
  double mean = 0;
  for (std::size_t e = 0; e < edges.size(); ++e) mean += w[e] = dist3(point(edges[e].first), point(edges[e].second));
  mean /= static_cast<double>(std::max<std::size_t>(1, edges.size()));
  for (double& x : w) x = mean > 0 ? std::max(x / mean, 1e-12) : 1.0;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    auto [a, b] = edges[e];
    if (unknown[a] != kNone) nbr[unknown[a]].emplace_back(b, w[e]);
    if (unknown[b] != kNone) nbr[unknown[b]].emplace_back(a, w[e]);
  }
  symmetric = true;
}

// Floater's mean value weights: w_ij = (tan(a/2) + tan(b/2)) / |p_i - p_j|,
// a, b the angles at i of the two faces on edge ij; positive, not
// symmetric. Each row is scaled to sum 1 (same solution, weights about 1).
void TutteSolver::Impl::mean_value_rows(const DiscData& d) {
  auto point = [&](std::uint32_t v) -> const std::array<double, 3>& { return point_of(d, v); };
  std::vector<std::vector<std::pair<std::uint32_t, double>>> acc(n);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t i = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      if (unknown[i] == kNone) continue;
      double th = tan_half_angle(point(i), point(a), point(b));
      acc[unknown[i]].emplace_back(a, th);
      acc[unknown[i]].emplace_back(b, th);
    }
  for (std::uint32_t i = 0; i < n; ++i) {
    auto& l = acc[i];
    std::sort(l.begin(), l.end());
    std::vector<std::pair<std::uint32_t, double>> row;
    for (std::size_t k = 0; k < l.size();) {
      std::size_t m = k;
      double sum = 0;
      while (m < l.size() && l[m].first == l[k].first) sum += l[m++].second;
      double len = dist3(point(interior[i]), point(l[k].first));
      row.emplace_back(l[k].first, len > 0 ? sum / len : 1e12);
      k = m;
    }
    double total = 0, mean = 0;
    for (const auto& [v, w] : row) mean += w;
    mean /= static_cast<double>(row.size());
    for (auto& [v, w] : row) {
      w = std::max(w, 1e-12 * mean);  // zero only for degenerate 3D faces
      total += w;
    }
    for (auto& [v, w] : row) w /= total;
    nbr[i] = std::move(row);
  }
  symmetric = false;
}

// The mean value coordinates of the drawing x (Floater 2003) as each
// interior vertex's weights, where the triangles round it are positive in
// x: w_ij = (tan(a/2) + tan(b/2)) / |x_i - x_j|, a, b the angles at i in x
// of the two faces on edge ij, each in (0, pi), so every weight is
// positive and sum_j w_ij (x_j - x_i) = 0: x solves the row. Elsewhere the
// surface's mean value weights (mean_value_rows). Each row scaled to sum
// 1. Returns the number of rows of the second kind.
std::size_t TutteSolver::Impl::target_rows(const DiscData& d, const std::vector<std::array<double, 2>>& x) {
  mean_value_rows(d);
  std::vector<char> folded(n, 0);
  for (const auto& t : d.triangles) {
    const auto &a = x[t[0]], &b = x[t[1]], &c = x[t[2]];
    if ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0) continue;
    for (std::uint32_t v : t)
      if (unknown[v] != kNone) folded[unknown[v]] = 1;
  }
  auto tan_half = [&](std::uint32_t i, std::uint32_t a, std::uint32_t b) {
    const double u[2] = {x[a][0] - x[i][0], x[a][1] - x[i][1]}, v[2] = {x[b][0] - x[i][0], x[b][1] - x[i][1]};
    const double cross = u[0] * v[1] - u[1] * v[0], dot = u[0] * v[0] + u[1] * v[1];
    return cross / (std::hypot(u[0], u[1]) * std::hypot(v[0], v[1]) + dot);
  };
  std::vector<std::vector<std::pair<std::uint32_t, double>>> acc(n);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t i = t[k], a = t[(k + 1) % 3], b = t[(k + 2) % 3];
      if (unknown[i] == kNone || folded[unknown[i]]) continue;
      const double th = tan_half(i, a, b);
      acc[unknown[i]].emplace_back(a, th);
      acc[unknown[i]].emplace_back(b, th);
    }
  std::size_t surface = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    if (folded[i]) {
      ++surface;
      continue;
    }
    auto& l = acc[i];
    std::sort(l.begin(), l.end());
    std::vector<std::pair<std::uint32_t, double>> row;
    double total = 0;
    for (std::size_t k = 0; k < l.size();) {
      std::size_t m = k;
      double sum = 0;
      while (m < l.size() && l[m].first == l[k].first) sum += l[m++].second;
      const std::uint32_t j = l[k].first;
      const double w = sum / std::hypot(x[j][0] - x[interior[i]][0], x[j][1] - x[interior[i]][1]);
      row.emplace_back(j, w);
      total += w;
      k = m;
    }
    if (!(total > 0) || !std::isfinite(total)) {
      ++surface;
      continue;
    }
    for (auto& [v, w] : row) w /= total;
    nbr[i] = std::move(row);
  }
  return surface;
}

// The order AMD chose, for the next disc cut from the same surface.
void TutteSolver::Impl::record_order(const DiscData& d, TutteOrder& order) const {
  std::vector<std::uint32_t> position(n);  // unknown i is eliminated position[i]-th
  if (supernodal) {
    const int* perm = supernodal->perm();
    if (!perm) return;
    for (std::uint32_t k = 0; k < n; ++k) position[static_cast<std::uint32_t>(perm[k])] = k;
  } else {
    const auto& p = llt.permutationP().indices();
    for (std::uint32_t i = 0; i < n; ++i) position[i] = static_cast<std::uint32_t>(p[i]);
  }
  order.rank.assign(d.mesh_vertices, kNone);
  for (std::uint32_t i = 0; i < n; ++i)
    if (const std::uint32_t p = d.surface_vertex[interior[i]]; p < d.mesh_vertices)
      order.rank[p] = static_cast<std::uint32_t>(position[i]);
}

// Yoshizawa, Belyaev and Seidel (2004): w_ij <- w_ij / sigma(j), sigma the
// vertex's L2 stretch in the current drawing. Every iterate keeps positive
// weights, so each is a Tutte drawing under Floater's theorem; the best by
// total stretch is kept (at most max_rounds rounds).
void TutteSolver::Impl::reweight_by_stretch(const Disc& disc, int max_rounds,
                                            const std::function<Drawing()>& solve_double) {
  auto total_stretch = [&](const std::vector<std::array<double, 2>>& uv, std::vector<double>& sigma) {
    sigma = vertex_stretch(disc, uv);
    for (double& x : sigma) x = std::clamp(x, 1e-6, 1e6);
    double t = 0;
    for (double x : sigma) t += x * x;
    return t;
  };
  auto current = solve_double();
  std::vector<double> sigma;
  double best = total_stretch(current.uv, sigma);
  // The best rows' weights alone, in row order (the rows' neighbours do
  // not change): a third of a copy of the rows.
  auto weights_of = [&] {
    std::vector<double> w;
    for (const auto& row : nbr)
      for (const auto& e : row) w.push_back(e.second);
    return w;
  };
  std::vector<double> best_w = weights_of();
  bool factored_best = true;  // the current factorization is of best_w
  for (int round = 0; round < max_rounds; ++round) {
    for (auto& row : nbr) {
      double total = 0;
      for (auto& [v, w] : row) total += w /= sigma[v];
      for (auto& [v, w] : row) w /= total;
    }
    assemble_and_factor();
    current = solve_double();
    double t = total_stretch(current.uv, sigma);
    if (!(t < best)) {
      factored_best = false;
      break;
    }
    best = t;
    best_w = weights_of();
    stretch_iterations = round + 1;
  }
  if (!factored_best) {
    std::size_t k = 0;
    for (auto& row : nbr)
      for (auto& e : row) e.second = best_w[k++];
    std::vector<double>().swap(best_w);
    assemble_and_factor();
  }
}

TutteSolver::TutteSolver(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights,
                         TutteOrder* order)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const auto& d = disc.data();
  s.method = std::string("tutte/") + weights_name(weights);
  s.V = disc.vertex_count();
  const bool symmetric_weights = weights == TutteWeights::Uniform || weights == TutteWeights::Length;
  s.number_unknowns(d, placement, order, symmetric_weights);
  if (weights == TutteWeights::Uniform) s.uniform_rows(d);
  else if (weights == TutteWeights::Length) s.length_rows(d);
  else s.mean_value_rows(d);
  if (s.n == 0) return;
  s.assemble_and_factor();
  if (order && symmetric_weights && !s.carried) s.record_order(d, *order);
  if (weights == TutteWeights::Stretch || weights == TutteWeights::StretchOnce)
    s.reweight_by_stretch(disc, weights == TutteWeights::Stretch ? 6 : 1, [this] { return solve_double(); });
}

TutteSolver::TutteSolver(const Disc& disc, const Drawing& target, std::size_t* surface_rows)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  const auto& d = disc.data();
  s.method = "tutte/target-mean-value";
  s.V = disc.vertex_count();
  if (target.uv.size() != s.V) throw InternalError("TutteSolver: the target is not a drawing of the disc");
  BoundaryPlacement at_target;
  for (std::uint32_t b : d.boundary) at_target.uv.push_back(target.uv[b]);
  s.number_unknowns(d, at_target, nullptr, false);
  const std::size_t surface = s.target_rows(d, target.uv);
  if (surface_rows) *surface_rows = surface;
  if (s.n == 0) return;
  s.assemble_and_factor();
}

TutteSolver::~TutteSolver() = default;

Drawing TutteSolver::solve_double(TutteStats* stats) {
  Impl& s = *impl_;
  Drawing out;
  out.method = s.method;
  out.uv = s.fixed_uv;
  if (s.n == 0) return out;
  if (s.solved != s.factorization) {
    s.x = s.solve(s.rhs);
    s.solved = s.factorization;
  }
  const Eigen::MatrixXd& x = s.x;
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

Drawing TutteSolver::Impl::bigfloat_drawing(MpfrArray& x, int bits) const {
  Drawing out;
  out.method = method;
  out.arithmetic = "bigfloat";
  out.bits = bits;
  out.uv = fixed_uv;
  out.exact_uv.resize(V);
  for (std::uint32_t v = 0; v < V; ++v)
    for (int k = 0; k < 2; ++k) {
      std::uint32_t j = unknown[v];
      if (j == kNone) {
        out.exact_uv[v][k] = dyadic_from_double(fixed_uv[v][k]);
      } else {
        mpz_class m;
        mpfr_exp_t e = mpfr_get_z_2exp(m.get_mpz_t(), x[2 * j + k]);
        out.exact_uv[v][k] = Dyadic{m, static_cast<long>(e)};
        out.uv[v][k] = mpfr_get_d(x[2 * j + k], MPFR_RNDN);
      }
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
    Eigen::MatrixXd dx = s.solve(rd);
    for (std::uint32_t i = 0; i < s.n; ++i)
      for (int k = 0; k < 2; ++k) {
        mpfr_set_d(corr, dx(i, k), MPFR_RNDN);
        mpfr_mul_2si(corr, corr, emax, MPFR_RNDN);
        mpfr_add(x[2 * i + k], x[2 * i + k], corr, MPFR_RNDN);
      }
  }
  Drawing out = s.bigfloat_drawing(x, bits);
  mpfr_clears(diff, term, corr, xj, static_cast<mpfr_ptr>(nullptr));
  if (stats) {
    stats->bits = bits;
    stats->iterations = it;
    stats->final_residual_exponent = emax;
  }
  return out;
}

Drawing TutteSolver::exact_drawing(std::size_t* lifting_steps) {
  Impl& s = *impl_;
  IntegerSystem sys;
  sys.n = s.n;
  sys.rows.resize(s.n);
  sys.rhs.resize(s.n);
  for (std::uint32_t i = 0; i < s.n; ++i) {
    // Row i over the rationals, then scaled by the largest denominator (a
    // power of two: every number is a double).
    std::vector<std::pair<std::uint32_t, mpq_class>> row;
    mpq_class diag = 0, b0 = 0, b1 = 0;
    for (const auto& [v, w] : s.nbr[i]) {
      mpq_class wq(w);
      diag += wq;
      if (s.unknown[v] != kNone) row.emplace_back(s.unknown[v], -wq);
      else {
        b0 += wq * mpq_class(s.fixed_uv[v][0]);
        b1 += wq * mpq_class(s.fixed_uv[v][1]);
      }
    }
    row.emplace_back(i, diag);
    mpz_class scale = 1;
    auto take = [&](const mpq_class& q) { mpz_lcm(scale.get_mpz_t(), scale.get_mpz_t(), q.get_den_mpz_t()); };
    for (const auto& [c, q] : row) take(q);
    take(b0);
    take(b1);
    std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [c, q] : row) {
      mpq_class t = q * scale;
      sys.rows[i].emplace_back(c, t.get_num());
    }
    sys.rhs[i] = {mpq_class(b0 * scale).get_num(), mpq_class(b1 * scale).get_num()};
  }
  // Elimination order: AMD on the (symmetric) pattern.
  std::vector<std::uint32_t> order(s.n);
  {
    Eigen::SparseMatrix<double> pattern(s.n, s.n);
    std::vector<Eigen::Triplet<double>> trip;
    for (std::uint32_t i = 0; i < s.n; ++i)
      for (const auto& [c, a] : sys.rows[i]) trip.emplace_back(i, c, 1.0);
    pattern.setFromTriplets(trip.begin(), trip.end());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> perm;
    Eigen::AMDOrdering<int> amd;
    amd(pattern, perm);
    for (std::uint32_t v = 0; v < s.n; ++v) order[perm.indices()[v]] = v;
  }
  ExactSolution x = solve_exact(sys, order);
  if (lifting_steps) *lifting_steps = x.lifting_steps;
  const long bits = 2 * static_cast<long>(mpz_sizeinbase(x.denominator.get_mpz_t(), 2)) + 16;
  Drawing out;
  out.method = s.method;
  out.arithmetic = "bigfloat";
  out.bits = static_cast<int>(bits);
  out.uv = s.fixed_uv;
  out.exact_uv.resize(s.V);
  mpz_class t, half = x.denominator / 2;
  mpfr_t nearest;
  mpfr_init2(nearest, 53);
  for (std::uint32_t v = 0; v < s.V; ++v)
    for (int k = 0; k < 2; ++k) {
      std::uint32_t j = s.unknown[v];
      if (j == kNone) {
        out.exact_uv[v][k] = dyadic_from_double(s.fixed_uv[v][k]);
        continue;
      }
      const mpz_class& num = x.numerator[j][k];
      mpz_mul_2exp(t.get_mpz_t(), num.get_mpz_t(), static_cast<mp_bitcnt_t>(bits));
      t += half;
      mpz_fdiv_q(t.get_mpz_t(), t.get_mpz_t(), x.denominator.get_mpz_t());  // round(num * 2^bits / D)
      out.exact_uv[v][k] = Dyadic{t, -bits};
      mpq_class q(num, x.denominator);
      q.canonicalize();
      mpfr_set_q(nearest, q.get_mpq_t(), MPFR_RNDN);
      out.uv[v][k] = mpfr_get_d(nearest, MPFR_RNDN);
    }
  mpfr_clear(nearest);
  return out;
}

Drawing TutteSolver::relax(const Drawing& start, const RelaxOptions& o, const AcceptDrawing& accept, RelaxStats* stats) {
  Impl& s = *impl_;
  if (!accept) throw InternalError("TutteSolver::relax: no certificate to accept iterates");
  if (start.uv.size() != s.V) throw InternalError("TutteSolver::relax: the start has the wrong size");
  RelaxStats st;
  std::vector<std::array<double, 2>> x = start.uv;
  for (std::uint32_t v = 0; v < s.V; ++v)
    if (s.unknown[v] == kNone) x[v] = s.fixed_uv[v];
  Drawing best = start;
  Drawing current;
  current.method = "relax/" + s.method.substr(s.method.find('/') + 1);
  for (int sweep = 1; sweep <= o.max_sweeps; ++sweep) {
    double move = 0;
    for (std::uint32_t i = 0; i < s.n; ++i) {
      double wx = 0, wy = 0, w = 0;
      for (const auto& [v, wij] : s.nbr[i]) {
        wx += wij * x[v][0];
        wy += wij * x[v][1];
        w += wij;
      }
      auto& p = x[s.interior[i]];
      const double nx = wx / w, ny = wy / w;
      move = std::max({move, std::fabs(nx - p[0]), std::fabs(ny - p[1])});
      p = {nx, ny};
    }
    st.sweeps = sweep;
    st.last_move = move;
    st.converged = move <= o.tolerance;
    if (sweep % o.check_every == 0 || st.converged || sweep == o.max_sweeps) {
      current.uv = x;
      ++st.checkpoints;
      if (accept(current)) best = current;
      else ++st.rejected;
    }
    if (st.converged) break;
  }
  if (stats) *stats = st;
  return best;
}

Drawing tutte_drawing(const Disc& disc, const BoundaryPlacement& placement, TutteWeights weights,
                      TutteStats* stats, TutteOrder* order) {
  TutteSolver s(disc, placement, weights, order);
  return s.solve_double(stats);
}

}  // namespace cutfold
