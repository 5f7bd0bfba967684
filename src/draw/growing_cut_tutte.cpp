// GrowingCutTutte: one factorization for the discs of a growing cut.
//
// Glossary (the held system, that of the disc factorized last):
//   index[p]    per surface vertex p: its unknown in the held system, or kNone
//   nbr         per unknown: its neighbours among the unknowns (CSR, sorted)
//   degree[u]   its neighbours in the disc other than chord midpoints
//               (its surface degree): the held diagonal
//   active[u]   still an unknown (not lost to the boundary since)
//   position[u] its row in L (CHOLMOD's permutation: L is the factor of
//               P A P^T, row position[u] is unknown u's)
//   parent[k]   the elimination tree of the held factor, by row of L
// Invariant: L is the LDL^T factor of the held matrix with the rows and
// columns of every inactive unknown replaced by the identity's.
#include "cutfold/draw/growing_cut_tutte.hpp"

#include <cholmod.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/draw/tutte.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {
constexpr std::uint32_t kNone = UINT32_MAX;
// Chord midpoints the Schur complement takes in (a dense block of their
// size); past them, or past the update's rank (most_update_rank: a solve
// with as many more columns), tutte_drawing.
constexpr std::size_t kMostMidpoints = 64;
}  // namespace

struct GrowingCutTutte::Impl {
  cholmod_common c{};
  cholmod_factor* L = nullptr;
  bool held = false;  // a system is held (L is null when it has no unknowns)
  std::size_t most_update_rank = 16;
  std::vector<std::uint32_t> index, nbr_begin, nbr, degree;
  std::vector<char> active;
  std::vector<int> position, parent;
  std::uint32_t n = 0;
  GrowingCutStats stats;
  std::vector<std::uint32_t> slot;  // per held unknown: its disc vertex now, kNone if lost
  std::vector<int> mark;            // per row of L: the last deletion whose row pattern reached it

  Impl() { cholmod_start(&c); }
  ~Impl() {
    if (L) cholmod_free_factor(&L, &c);
    cholmod_finish(&c);
  }

  void factorize(const DiscData& d, const std::vector<char>& fixed);
  struct Scan;
  bool held_serves(const DiscData& d, const std::vector<char>& fixed, Scan& scan, std::vector<std::uint32_t>& lost);
  void delete_row(std::uint32_t u);
  void fail(const char* what) const {
    throw InternalError(std::string("GrowingCutTutte: ") + what + " (CHOLMOD status " + std::to_string(c.status) +
                        ") on the uniform Tutte system of " + std::to_string(n) + " unknowns");
  }
};

// Reads the disc against the held system. Per disc vertex, `unknown_of`
// names its held unknown (kNone on the boundary and at midpoints) and
// `midpoint_of` its place among the interior chord midpoints (kNone
// elsewhere); `extra[u]`, per held unknown, counts its midpoint neighbours,
// and `links` lists each (unknown, midpoint) edge once.
struct GrowingCutTutte::Impl::Scan {
  std::vector<std::uint32_t> unknown_of, midpoint_of, midpoints, extra, disc_degree, seen;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> links;
};

// The held system becomes this disc's: unknowns in the order of the disc's
// interior surface vertices, rows from the corners (an interior vertex's
// link is one cycle, so each neighbour follows it in exactly one
// triangle). A chord midpoint is not held: the held row of a vertex next
// to one is its row without it (its degree less its midpoint neighbours),
// and the midpoint enters at the solve (draw).
void GrowingCutTutte::Impl::factorize(const DiscData& d, const std::vector<char>& fixed) {
  if (L) cholmod_free_factor(&L, &c);
  held = false;
  const std::size_t V = d.surface_vertex.size();
  index.assign(d.mesh_vertices, kNone);
  n = 0;
  for (std::uint32_t v = 0; v < V; ++v)
    if (!fixed[v] && d.surface_vertex[v] < d.mesh_vertices) index[d.surface_vertex[v]] = n++;
  auto unknown = [&](std::uint32_t v) {
    return fixed[v] || d.surface_vertex[v] >= d.mesh_vertices ? kNone : index[d.surface_vertex[v]];
  };
  std::vector<std::vector<std::uint32_t>> rows(n);
  degree.assign(n, 0);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = unknown(t[k]), w = t[(k + 1) % 3];
      if (u == kNone) continue;
      if (d.surface_vertex[w] >= d.mesh_vertices && !fixed[w]) continue;  // a midpoint: not held
      ++degree[u];
      if (!fixed[w]) rows[u].push_back(unknown(w));
    }
  nbr_begin.assign(n + 1, 0);
  nbr.clear();
  for (std::uint32_t u = 0; u < n; ++u) {
    std::sort(rows[u].begin(), rows[u].end());
    nbr.insert(nbr.end(), rows[u].begin(), rows[u].end());
    nbr_begin[u + 1] = static_cast<std::uint32_t>(nbr.size());
  }
  active.assign(n, 1);
  held = true;
  mark.assign(n, -1);
  if (n == 0) return;
  ++stats.factorizations;
  // The upper triangle, by columns: column j holds its neighbours i < j
  // (-1) and the diagonal.
  std::size_t upper = n;
  for (std::uint32_t j = 0; j < n; ++j)
    for (std::uint32_t k = nbr_begin[j]; k < nbr_begin[j + 1]; ++k) upper += nbr[k] < j;
  cholmod_sparse* A = cholmod_allocate_sparse(n, n, upper, 1, 1, 1, CHOLMOD_REAL, &c);
  if (!A) fail("the matrix could not be allocated");
  int* Ap = static_cast<int*>(A->p);
  int* Ai = static_cast<int*>(A->i);
  double* Ax = static_cast<double*>(A->x);
  int e = 0;
  for (std::uint32_t j = 0; j < n; ++j) {
    Ap[j] = e;
    for (std::uint32_t k = nbr_begin[j]; k < nbr_begin[j + 1] && nbr[k] < j; ++k) {
      Ai[e] = static_cast<int>(nbr[k]);
      Ax[e++] = -1.0;
    }
    Ai[e] = static_cast<int>(j);
    Ax[e++] = static_cast<double>(degree[j]);
  }
  Ap[n] = e;
  L = cholmod_analyze(A, &c);
  const bool factored = L && cholmod_factorize(A, L, &c) && c.status == CHOLMOD_OK && L->minor == n;
  cholmod_free_sparse(&A, &c);
  if (!factored) fail("the factorization failed");
  // Deleting rows needs the simplicial LDL^T form; columns left unpacked.
  if (!cholmod_change_factor(CHOLMOD_REAL, 0, 0, 0, 1, L, &c)) fail("the factor could not be made simplicial");
  const int* perm = static_cast<const int*>(L->Perm);
  position.assign(n, 0);
  for (std::uint32_t k = 0; k < n; ++k) position[static_cast<std::uint32_t>(perm[k])] = static_cast<int>(k);
  // The elimination tree: a column's parent is its first row below the
  // diagonal (its least row index above it, whatever the storage order).
  const int* Lp = static_cast<const int*>(L->p);
  const int* Li = static_cast<const int*>(L->i);
  const int* Lnz = static_cast<const int*>(L->nz);
  parent.assign(n, -1);
  for (std::uint32_t j = 0; j < n; ++j)
    for (int q = Lp[j]; q < Lp[j] + Lnz[j]; ++q)
      if (Li[q] > static_cast<int>(j) && (parent[j] < 0 || Li[q] < parent[j])) parent[j] = Li[q];
}

// Whether the disc's system is the held one restricted to its interior
// surface vertices, plus its chord midpoints: each interior surface vertex
// is an active unknown (once), its degree is the held one plus its
// midpoint neighbours, and its other interior neighbours are exactly its
// held neighbours still interior. Fills `scan` and, in `lost`, the active
// unknowns the disc no longer has.
bool GrowingCutTutte::Impl::held_serves(const DiscData& d, const std::vector<char>& fixed, Scan& scan,
                                        std::vector<std::uint32_t>& lost) {
  if (!held || d.mesh_vertices != index.size()) return false;
  const std::size_t V = d.surface_vertex.size();
  scan.unknown_of.assign(V, kNone);
  scan.midpoint_of.assign(V, kNone);
  scan.midpoints.clear();
  scan.links.clear();
  slot.assign(n, kNone);
  for (std::uint32_t v = 0; v < V; ++v) {
    if (fixed[v]) continue;
    if (d.surface_vertex[v] >= d.mesh_vertices) {
      scan.midpoint_of[v] = static_cast<std::uint32_t>(scan.midpoints.size());
      scan.midpoints.push_back(v);
      continue;
    }
    const std::uint32_t u = index[d.surface_vertex[v]];
    if (u == kNone || !active[u] || slot[u] != kNone) return false;
    slot[u] = v;
    scan.unknown_of[v] = u;
  }
  scan.seen.assign(n, 0);
  scan.extra.assign(n, 0);
  scan.disc_degree.assign(n, 0);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = scan.unknown_of[t[k]], v = t[(k + 1) % 3];
      if (u == kNone) continue;
      ++scan.disc_degree[u];
      if (const std::uint32_t m = scan.midpoint_of[v]; m != kNone) {
        ++scan.extra[u];
        scan.links.emplace_back(u, m);
        continue;
      }
      const std::uint32_t w = scan.unknown_of[v];
      if (w == kNone) continue;
      if (!std::binary_search(nbr.begin() + nbr_begin[u], nbr.begin() + nbr_begin[u + 1], w)) return false;
      ++scan.seen[u];
    }
  for (std::uint32_t u = 0; u < n; ++u) {
    if (slot[u] == kNone) continue;
    if (scan.disc_degree[u] != degree[u] + scan.extra[u]) return false;
    std::uint32_t still = 0;
    for (std::uint32_t k = nbr_begin[u]; k < nbr_begin[u + 1]; ++k) still += slot[nbr[k]] != kNone;
    if (still != scan.seen[u]) return false;
  }
  lost.clear();
  for (std::uint32_t u = 0; u < n; ++u)
    if (active[u] && slot[u] == kNone) lost.push_back(u);
  return true;
}

// Unknown u leaves the system: its row and column of L become the
// identity's. CHOLMOD is given the pattern of row k of L, from the held
// matrix's row and the elimination tree (the row subtree: from each
// neighbour eliminated before u, up the tree until u); the held pattern
// bounds the current one, as a deletion makes no fill.
void GrowingCutTutte::Impl::delete_row(std::uint32_t u) {
  const int k = position[u];
  std::vector<int> pattern;
  for (std::uint32_t q = nbr_begin[u]; q < nbr_begin[u + 1]; ++q)
    for (int j = position[nbr[q]]; j >= 0 && j < k && mark[static_cast<std::size_t>(j)] != k;
         j = parent[static_cast<std::size_t>(j)]) {
      mark[static_cast<std::size_t>(j)] = k;
      pattern.push_back(j);
    }
  std::sort(pattern.begin(), pattern.end());
  cholmod_sparse* R = cholmod_allocate_sparse(n, 1, pattern.size(), 1, 1, 0, CHOLMOD_PATTERN, &c);
  if (!R) fail("the row pattern could not be allocated");
  static_cast<int*>(R->p)[0] = 0;
  static_cast<int*>(R->p)[1] = static_cast<int>(pattern.size());
  std::copy(pattern.begin(), pattern.end(), static_cast<int*>(R->i));
  const bool ok = cholmod_rowdel(static_cast<std::size_t>(k), R, L, &c);
  cholmod_free_sparse(&R, &c);
  if (!ok) fail("a row could not be deleted");
  active[u] = 0;
  ++stats.deleted_rows;
}

GrowingCutTutte::GrowingCutTutte(std::size_t most_update_rank) : impl_(std::make_unique<Impl>()) {
  impl_->most_update_rank = most_update_rank;
}
GrowingCutTutte::~GrowingCutTutte() = default;
const GrowingCutStats& GrowingCutTutte::stats() const { return impl_->stats; }

Drawing GrowingCutTutte::draw(const Disc& disc, const BoundaryPlacement& placement) {
  Impl& s = *impl_;
  const DiscData& d = disc.data();
  const std::size_t V = d.surface_vertex.size();
  if (placement.uv.size() != d.boundary.size())
    throw InternalError("GrowingCutTutte::draw: the placement does not fit the disc's boundary");
  Drawing out;
  out.method = std::string("tutte/") + weights_name(TutteWeights::Uniform);
  out.uv.assign(V, {0.0, 0.0});
  std::vector<char> fixed(V, 0);
  for (std::size_t i = 0; i < d.boundary.size(); ++i) {
    fixed[d.boundary[i]] = 1;
    out.uv[d.boundary[i]] = placement.uv[i];
  }
  Impl::Scan scan;
  std::vector<std::uint32_t> lost;
  if (s.held_serves(d, fixed, scan, lost)) {
    for (std::uint32_t u : lost) s.delete_row(u);
  } else {
    s.factorize(d, fixed);
    if (!s.held_serves(d, fixed, scan, lost) || !lost.empty())
      throw InternalError("GrowingCutTutte::draw: a disc's own system does not serve it");
  }
  const std::size_t M = scan.midpoints.size();
  if (M > kMostMidpoints) {
    ++s.stats.fresh_drawings;
    return tutte_drawing(disc, placement, TutteWeights::Uniform);
  }
  // The right-hand sides: each unknown's and each midpoint's boundary
  // neighbours (weight 1); the midpoints' block A_MM.
  std::vector<double> b(2 * static_cast<std::size_t>(s.n), 0.0);
  Eigen::MatrixXd A_MM = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(M), static_cast<Eigen::Index>(M));
  Eigen::MatrixXd b_M = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(M), 2);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t[k], w = t[(k + 1) % 3];
      if (const std::uint32_t u = scan.unknown_of[v]; u != kNone) {
        if (!fixed[w]) continue;
        b[u] += out.uv[w][0];
        b[s.n + u] += out.uv[w][1];
      } else if (const auto m = static_cast<Eigen::Index>(scan.midpoint_of[v]); scan.midpoint_of[v] != kNone) {
        A_MM(m, m) += 1;
        if (fixed[w]) {
          b_M(m, 0) += out.uv[w][0];
          b_M(m, 1) += out.uv[w][1];
        } else if (scan.midpoint_of[w] != kNone) {
          A_MM(m, static_cast<Eigen::Index>(scan.midpoint_of[w])) -= 1;
        }
      }
    }
  // With midpoints, the surface unknowns' system is the Schur complement
  //   S = A + K,  K = Delta - E A_MM^-1 E^T  (A: the held system, Delta:
  // the midpoint neighbours' counts, E: the unknown-midpoint edges), and
  // S x = b + E A_MM^-1 b_M, then A_MM x_M = b_M + E^T x. K is positive
  // semidefinite, of rank at most the unknowns touched
  // (proofs/growing_cut_tutte.md): K = C C^T, C's columns sqrt(lambda) q
  // over K's positive eigenpairs, and by Woodbury's identity
  //   S^-1 b = Y_b - Y_C (I + C^T Y_C)^-1 C^T Y_b,  [Y_b Y_C] = A^-1 [b C],
  // one solve with the held factor (copying the factor to update it took
  // longer than the solve at 600k unknowns).
  Eigen::LLT<Eigen::MatrixXd> mm;
  std::vector<std::uint32_t> touched;
  Eigen::MatrixXd Cq;  // touched x rank: C's rows at the touched unknowns
  if (M > 0) {
    mm.compute(A_MM);
    if (mm.info() != Eigen::Success) throw InternalError("GrowingCutTutte::draw: the midpoints' block is singular");
    for (const auto& [u, m] : scan.links) touched.push_back(u);
    std::sort(touched.begin(), touched.end());
    touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
    const auto T = static_cast<Eigen::Index>(touched.size());
    Eigen::MatrixXd E_t = Eigen::MatrixXd::Zero(T, static_cast<Eigen::Index>(M));
    for (const auto& [u, m] : scan.links) {
      const auto r = std::lower_bound(touched.begin(), touched.end(), u) - touched.begin();
      E_t(r, static_cast<Eigen::Index>(m)) += 1;
    }
    Eigen::MatrixXd K = -E_t * mm.solve(E_t.transpose());
    for (Eigen::Index r = 0; r < T; ++r) K(r, r) += scan.extra[touched[static_cast<std::size_t>(r)]];
    const Eigen::MatrixXd shift = E_t * mm.solve(b_M);  // T x 2
    for (Eigen::Index r = 0; r < T; ++r) {
      b[touched[static_cast<std::size_t>(r)]] += shift(r, 0);
      b[s.n + touched[static_cast<std::size_t>(r)]] += shift(r, 1);
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
    std::vector<Eigen::Index> kept;
    if (T > 0) {
      eig.compute(0.5 * (K + K.transpose()));
      const double top = eig.eigenvalues().cwiseAbs().maxCoeff();
      for (Eigen::Index i = 0; i < T; ++i)
        if (eig.eigenvalues()(i) > 1e-13 * top) kept.push_back(i);
    }
    if (kept.size() > s.most_update_rank) {
      ++s.stats.fresh_drawings;
      return tutte_drawing(disc, placement, TutteWeights::Uniform);
    }
    Cq.resize(T, static_cast<Eigen::Index>(kept.size()));
    for (std::size_t j = 0; j < kept.size(); ++j)
      Cq.col(static_cast<Eigen::Index>(j)) = std::sqrt(eig.eigenvalues()(kept[j])) * eig.eigenvectors().col(kept[j]);
  }
  const std::size_t r = static_cast<std::size_t>(Cq.cols()), cols = 2 + r;
  std::vector<double> x(2 * static_cast<std::size_t>(s.n), 0.0);
  if (s.n > 0) {
    b.resize(cols * s.n, 0.0);
    for (std::size_t j = 0; j < r; ++j)
      for (std::size_t t = 0; t < touched.size(); ++t)
        b[(2 + j) * s.n + touched[t]] = Cq(static_cast<Eigen::Index>(t), static_cast<Eigen::Index>(j));
    cholmod_dense B{};
    B.nrow = B.d = s.n;
    B.ncol = cols;
    B.nzmax = cols * s.n;
    B.x = b.data();
    B.xtype = CHOLMOD_REAL;
    B.dtype = CHOLMOD_DOUBLE;
    cholmod_dense* X = cholmod_solve(CHOLMOD_A, s.L, &B, &s.c);
    if (!X) s.fail("the solve failed");
    const double* y = static_cast<const double*>(X->x);
    std::copy_n(y, x.size(), x.begin());
    if (r > 0) {
      // G = I + C^T Y_C and C^T Y_b, from the touched rows alone.
      const auto R = static_cast<Eigen::Index>(r);
      Eigen::MatrixXd G = Eigen::MatrixXd::Identity(R, R), CtYb = Eigen::MatrixXd::Zero(R, 2);
      for (std::size_t t = 0; t < touched.size(); ++t) {
        const std::size_t u = touched[t];
        for (Eigen::Index i = 0; i < R; ++i) {
          const double c = Cq(static_cast<Eigen::Index>(t), i);
          for (Eigen::Index j = 0; j < R; ++j) G(i, j) += c * y[(2 + static_cast<std::size_t>(j)) * s.n + u];
          CtYb(i, 0) += c * y[u];
          CtYb(i, 1) += c * y[s.n + u];
        }
      }
      const Eigen::MatrixXd z = Eigen::LDLT<Eigen::MatrixXd>(0.5 * (G + G.transpose())).solve(CtYb);  // R x 2
      for (std::size_t u = 0; u < s.n; ++u)
        for (Eigen::Index j = 0; j < R; ++j) {
          const double yc = y[(2 + static_cast<std::size_t>(j)) * s.n + u];
          x[u] -= yc * z(j, 0);
          x[s.n + u] -= yc * z(j, 1);
        }
    }
    cholmod_free_dense(&X, &s.c);
  }
  for (std::uint32_t v = 0; v < V; ++v)
    if (const std::uint32_t u = scan.unknown_of[v]; u != kNone) out.uv[v] = {x[u], x[s.n + u]};
  if (M > 0) {
    Eigen::MatrixXd rhs = b_M;
    for (const auto& [u, m] : scan.links) {
      rhs(static_cast<Eigen::Index>(m), 0) += x[u];
      rhs(static_cast<Eigen::Index>(m), 1) += x[s.n + u];
    }
    const Eigen::MatrixXd xm = mm.solve(rhs);
    for (std::size_t m = 0; m < M; ++m)
      out.uv[scan.midpoints[m]] = {xm(static_cast<Eigen::Index>(m), 0), xm(static_cast<Eigen::Index>(m), 1)};
    ++s.stats.midpoint_updates;
  }
  return out;
}

}  // namespace cutfold
