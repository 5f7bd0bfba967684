// Rest shapes shared by the drawing optimizers (optimize.cpp, untangle.cpp):
// each surface triangle flattened isometrically, scaled so the surface's
// area is the placement's, as the inverse of its 2x2 edge matrix.
//
// Not a public header (detail/ is not installed): the distortion energies
// of draw/ are its users, and the tests of the factorization.
#pragma once

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/draw/optimize.hpp"
#include "cutfold/draw/detail/cholesky.hpp"

namespace cutfold::detail {

struct Mat2 {
  double a = 0, b = 0, c = 0, d = 0;  // [[a, b], [c, d]]
  double det() const { return a * d - b * c; }
  double frob2() const { return a * a + b * b + c * c + d * d; }
};
inline Mat2 mul(const Mat2& x, const Mat2& y) {
  return {x.a * y.a + x.b * y.c, x.a * y.b + x.b * y.d, x.c * y.a + x.d * y.c, x.c * y.b + x.d * y.d};
}

// Singular value decomposition of a 2x2 matrix, J = U diag(s1, s2) V with
// U = rot(phi), V = rot(theta) rotations, s1 >= |s2| and s2 of det J's
// sign (s2 > 0 when det J > 0):
// the closed form from J's split into a conformal part (E, H) and an
// anticonformal part (F, G). With a1 the angle of (F, G) and a2 that of
// (E, H), phi = (a2 + a1) / 2 and theta = (a2 - a1) / 2; no angle is
// formed: e^(i phi) is a square root of e^(i a1) e^(i a2), and
// e^(i theta) = e^(i a2) e^(-i phi), so U V = rot(a2) and U V^-1 = rot(a1), as
// complex products (either root will do: U and V change sign together).
void svd2(const Mat2& J, Mat2& U, double& s1, double& s2, Mat2& V);

// The partial derivatives of a per-face energy f(a, d) of J's two
// invariants a = |J|^2 and d = det J (an isotropic energy).
struct IsotropicDerivatives {
  double a = 0, d = 0, aa = 0, ad = 0, dd = 0;  // f_a, f_d, f_aa, f_ad, f_dd
};

// The Hessian of such an f in J (row-major, as jacobian_map), its negative
// eigenvalues clamped at 0, from its analytic eigensystem (after Smith, de
// Goes and Kim 2019; proofs/optimized_drawing.md section 7): with
// J = U diag(s1, s2) V (svd2), the twist U (e1 e2^T - e2 e1^T) V / sqrt 2
// has eigenvalue 2 f_a + f_d, the flip U (e1 e2^T + e2 e1^T) V / sqrt 2
// has 2 f_a - f_d, and the scaling block on U e1 e1^T V, U e2 e2^T V is
// 2 f_a I + f_d [[0, 1], [1, 0]] + G M G^T with G = [[2 s1, s2], [2 s2, s1]]
// and M = [[f_aa, f_ad], [f_ad, f_dd]]. Every J, folded ones included.
// Cost: O(1).
Eigen::Matrix4d projected_isotropic_hessian(const Mat2& J, const IsotropicDerivatives& f);

// J = X M as a linear map of the face's six coordinates (u of corners 0,
// 1, 2, then v), J in row-major order (a, b, c, d): the chain rule's 4 x 6
// matrix through which both Newton-type optimizers take a per-face
// gradient and Hessian in J to the coordinates.
inline Eigen::Matrix<double, 4, 6> jacobian_map(const Mat2& M) {
  const double cu[3] = {-(M.a + M.c), M.a, M.c}, cb[3] = {-(M.b + M.d), M.b, M.d};
  Eigen::Matrix<double, 4, 6> D = Eigen::Matrix<double, 4, 6>::Zero();
  for (int k = 0; k < 3; ++k) {
    D(0, k) = cu[k];
    D(1, k) = cb[k];
    D(2, 3 + k) = cu[k];
    D(3, 3 + k) = cb[k];
  }
  return D;
}

struct RestShapes {
  // Per face: J_t = X_t inverse[t], X_t the uv edge vectors (x2 - x1, x3 - x1)
  // as columns; the flattened surface triangle maps to itself at J = I.
  std::vector<Mat2> inverse;
  std::vector<double> area;  // rest area, in the placement's units
  double target = 0;         // the area the placement's boundary encloses
  std::size_t floored = 0;   // faces of (almost) zero surface area given the floor's shape (below)
  bool valid = false;        // false when the surface or the placement has no area
};

// Faces of (almost) zero surface area (below 1e-6 of the mean) get an
// equilateral rest shape of 1e-6 of the mean face area, so every energy
// stays finite on positive uv triangles. Cost O(F).
RestShapes rest_shapes(const Disc& disc, const BoundaryPlacement& placement);

// Each disc vertex's neighbours, sorted, in one array: nbr[start[v]] ..
// nbr[start[v + 1] - 1]. From the triangles' corners (each corner names
// its two others), without a global sort. Cost O(F log degree).
struct Adjacency {
  std::vector<std::uint32_t> start, nbr;
};
Adjacency vertex_adjacency(const Disc& disc);

// The unknowns' index of every interleaved coordinate (u of vertex v at
// 2v, v at 2v + 1), or kFixed.
inline constexpr std::uint32_t kFixed = UINT32_MAX;


// The sparse pattern of a per-face energy's Hessian (or of SLIM's
// system): each face couples its six coordinates, laid out as u of its
// corners 0, 1, 2, then v of its corners 0, 1, 2. `matrix` holds the upper
// triangle (n x n, zero values, compressed; each column's diagonal entry
// last); slot(t, i, j) is where entry (i, j) of face t's 6x6 block goes
// in matrix.valuePtr(), -1 when a coordinate is fixed or the entry is
// below the diagonal. Each face keeps one int per pair of its coordinates
// (21), not per entry (36): 60 bytes a face less, and at 1.2M faces 72 MB
// less beside the Tutte start's LU (docs/decisions.md, "Memory and pages").
struct FacePattern {
  Eigen::SparseMatrix<double> matrix;
  // Per face, per pair i <= j (kPair): 2 x the position of the pair's
  // entry, plus 1 when that entry is (j, i)'s (coordinate j numbered
  // first); -1 when a coordinate is fixed.
  std::vector<int> pairs;
  static constexpr int kPair[6][6] = {{0, 1, 2, 3, 4, 5},     {1, 6, 7, 8, 9, 10},     {2, 7, 11, 12, 13, 14},
                                      {3, 8, 12, 15, 16, 17}, {4, 9, 13, 16, 18, 19}, {5, 10, 14, 17, 19, 20}};
  int slot(std::size_t t, int i, int j) const {
    const int e = pairs[21 * t + kPair[i][j]];
    if (e < 0 || (i != j && ((e & 1) != 0) != (i > j))) return -1;
    return e >> 1;
  }
};

// The face pattern and the factorization `c`, set up (simplicial below
// supernodal_unknowns, supernodal from there) and analysed for it.
// Simplicial: CHOLMOD's analysis picks a fill-reducing order of the disc's
// vertices once (AMD, or its nested dissection when AMD's factor costs
// more than 100 flops per coordinate entry and nested dissection's fewer;
// postordered); coord's unknowns are renumbered in that order, each
// vertex's free coordinates together (coord is changed in place), and the matrix is
// assembled already permuted, so that CHOLMOD, told the order is natural,
// factorizes the assembled matrix as it is, without the permuted
// transposes it makes of each matrix otherwise (5% of the time of a SLIM
// run on a 48k-face mesh). Supernodal: coord stays, CHOLMOD permutes.
// Cost: O(F) plus the analysis.
FacePattern ordered_face_pattern(const Disc& disc, std::vector<std::uint32_t>& coord, std::uint32_t n, Cholesky& c,
                                 std::uint32_t supernodal_unknowns);

// Where each unknown's diagonal entry is in a face pattern's values (the
// upper triangle: last in its column).
inline std::vector<std::uint32_t> diagonal_slots(const Eigen::SparseMatrix<double>& upper) {
  std::vector<std::uint32_t> d(static_cast<std::size_t>(upper.cols()));
  for (std::size_t k = 0; k < d.size(); ++k) d[k] = static_cast<std::uint32_t>(upper.outerIndexPtr()[k + 1] - 1);
  return d;
}

// Adds w times one face's gradient and Hessian in J (fe, as
// symmetric_dirichlet or untangling_energy give them), taken through
// J = X M (jacobian_map) to its six coordinates, into g over the unknowns
// and into the pattern's values; fixed coordinates are skipped. Both
// Newton-type optimizers assemble their systems with it.
inline void add_face_terms(FacePattern& p, const std::vector<std::uint32_t>& coord, std::size_t t,
                           const std::array<std::uint32_t, 3>& tri, const Mat2& M, double w, const FaceEnergy& fe,
                           Eigen::VectorXd& g) {
  const Eigen::Map<const Eigen::Vector4d> df(fe.gradient.data());
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> H(fe.hessian.data());
  const Eigen::Matrix<double, 4, 6> D = jacobian_map(M);
  const Eigen::Matrix<double, 6, 1> gx = w * D.transpose() * df;
  const Eigen::Matrix<double, 6, 6> Hx = w * D.transpose() * H * D;
  double* values = p.matrix.valuePtr();
  for (int i = 0; i < 6; ++i) {
    const std::uint32_t ci = coord[2 * tri[i % 3] + i / 3];
    if (ci == kFixed) continue;
    g[ci] += gx[i];
    for (int j = 0; j < 6; ++j) {
      const int sl = p.slot(t, i, j);
      if (sl >= 0) values[sl] += Hx(i, j);
    }
  }
}

// Adds w times one face's gradient in J alone, taken through J = X M
// (jacobian_map) to its free coordinates, into g: add_face_terms without
// the Hessian, for the Newton phase's predicted gain.
inline void add_face_gradient(const std::vector<std::uint32_t>& coord, const std::array<std::uint32_t, 3>& tri,
                              const Mat2& M, double w, const std::array<double, 4>& df, Eigen::VectorXd& g) {
  const Eigen::Matrix<double, 6, 1> gx = w * jacobian_map(M).transpose() * Eigen::Map<const Eigen::Vector4d>(df.data());
  for (int i = 0; i < 6; ++i)
    if (const std::uint32_t ci = coord[2 * tri[i % 3] + i / 3]; ci != kFixed) g[ci] += gx[i];
}

// A double drawing's coordinates interleaved (u of vertex v at 2v, v at
// 2v + 1), the optimizers' unknowns, and back.
inline std::vector<double> interleaved(const Drawing& d) {
  std::vector<double> y(2 * d.uv.size());
  for (std::size_t v = 0; v < d.uv.size(); ++v) {
    y[2 * v] = d.uv[v][0];
    y[2 * v + 1] = d.uv[v][1];
  }
  return y;
}
inline Drawing drawing_of(const std::vector<double>& y, const std::string& method) {
  Drawing d;
  d.method = method;
  d.uv.resize(y.size() / 2);
  for (std::size_t v = 0; v < d.uv.size(); ++v) d.uv[v] = {y[2 * v], y[2 * v + 1]};
  return d;
}

// X_t of face t from the interleaved coordinates y (u of vertex v at 2v, v at 2v + 1).
inline Mat2 uv_edges(const std::array<std::uint32_t, 3>& tri, const std::vector<double>& y) {
  const double u1 = y[2 * tri[0]], v1 = y[2 * tri[0] + 1];
  return Mat2{y[2 * tri[1]] - u1, y[2 * tri[2]] - u1, y[2 * tri[1] + 1] - v1, y[2 * tri[2] + 1] - v1};
}

}  // namespace cutfold::detail
