#include "cutfold/draw/detail/rest_shapes.hpp"
#include "cutfold/error.hpp"

#include <algorithm>
#include <cmath>

namespace cutfold::detail {
namespace {
// Above this many flops per factor entry under AMD's order, nested
// dissection is tried too (ordered_face_pattern).
constexpr double kNestedDissectionFlopsPerEntry = 100;
}  // namespace

RestShapes rest_shapes(const Disc& disc, const BoundaryPlacement& placement) {
  const auto& dd = disc.data();
  const std::size_t nF = dd.triangles.size(), nb = dd.boundary.size();
  RestShapes r;
  for (std::size_t i = 0; i < nb; ++i) {
    const auto& p = placement.uv[i];
    const auto& q = placement.uv[(i + 1) % nb];
    r.target += (p[0] * q[1] - q[0] * p[1]) / 2;
  }
  r.area.resize(nF);
  r.inverse.resize(nF);
  std::vector<std::array<double, 3>> flat(nF);  // x2, x3, y3 of the flattened triangle
  double total = 0;
  for (std::size_t t = 0; t < nF; ++t) {
    const auto& tri = dd.triangles[t];
    const auto &p = dd.points[dd.surface_vertex[tri[0]]], &q = dd.points[dd.surface_vertex[tri[1]]],
               &s = dd.points[dd.surface_vertex[tri[2]]];
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) {
      e1[k] = q[k] - p[k];
      e2[k] = s[k] - p[k];
    }
    const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    const double dot = e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2];
    const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
                 cz = e1[0] * e2[1] - e1[1] * e2[0];
    const double cr = std::sqrt(cx * cx + cy * cy + cz * cz);
    flat[t] = l1 > 0 ? std::array<double, 3>{l1, dot / l1, cr / l1} : std::array<double, 3>{0, 0, 0};
    r.area[t] = cr / 2;
    total += r.area[t];
  }
  if (!(total > 0) || !(r.target > 0) || nF == 0) return r;
  const double scale = std::sqrt(r.target / total), mean = r.target / static_cast<double>(nF);
  for (std::size_t t = 0; t < nF; ++t) {
    double x2 = flat[t][0] * scale, x3 = flat[t][1] * scale, y3 = flat[t][2] * scale;
    r.area[t] *= scale * scale;
    if (!(r.area[t] > 1e-6 * mean) || !(x2 > 0) || !(y3 > 0)) {
      ++r.floored;
      r.area[t] = 1e-6 * mean;
      const double side = std::sqrt(4 * r.area[t] / std::sqrt(3.0));
      x2 = side;
      x3 = side / 2;
      y3 = side * std::sqrt(3.0) / 2;
    }
    // Rest edge matrix [[x2, x3], [0, y3]] and its inverse.
    r.inverse[t] = {1 / x2, -x3 / (x2 * y3), 0, 1 / y3};
  }
  r.valid = true;
  return r;
}

Adjacency vertex_adjacency(const Disc& disc) {
  const auto& tris = disc.data().triangles;
  const std::size_t nV = disc.vertex_count();
  Adjacency g;
  std::vector<std::uint32_t> slots(nV + 1, 0);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) slots[t[k] + 1] += 2;
  for (std::size_t v = 0; v < nV; ++v) slots[v + 1] += slots[v];
  std::vector<std::uint32_t> all(slots[nV]), fill(slots.begin(), slots.end() - 1);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      all[fill[t[k]]++] = t[(k + 1) % 3];
      all[fill[t[k]]++] = t[(k + 2) % 3];
    }
  g.start.assign(nV + 1, 0);
  g.nbr.reserve(all.size() / 2 + nV);
  for (std::size_t v = 0; v < nV; ++v) {
    auto first = all.begin() + slots[v], last = all.begin() + slots[v + 1];
    std::sort(first, last);
    g.nbr.insert(g.nbr.end(), first, std::unique(first, last));
    g.start[v + 1] = static_cast<std::uint32_t>(g.nbr.size());
  }
  return g;
}

namespace {

// An n x n compressed column matrix of the given pattern, every value v.
Eigen::SparseMatrix<double> pattern_matrix(Eigen::Index n, const std::vector<int>& outer, const std::vector<int>& inner,
                                           double v) {
  Eigen::SparseMatrix<double> A(n, n);
  A.resizeNonZeros(static_cast<Eigen::Index>(inner.size()));
  std::copy(outer.begin(), outer.end(), A.outerIndexPtr());
  std::copy(inner.begin(), inner.end(), A.innerIndexPtr());
  std::fill(A.valuePtr(), A.valuePtr() + inner.size(), v);
  return A;
}

// The pattern of every pair of coordinates that share a face: the
// coordinates of a vertex and of its neighbours. Built column by column
// (each column's rows sorted, the diagonal last) and then the slots.
FacePattern face_pattern(const Disc& disc, const Adjacency& g, const std::vector<std::uint32_t>& coord,
                         std::uint32_t n) {
  const auto& tris = disc.data().triangles;
  const std::size_t nF = tris.size(), nV = disc.vertex_count();
  std::vector<std::uint32_t> owner(n);  // unknown -> its coordinate slot 2 v + c
  for (std::size_t k = 0; k < 2 * nV; ++k)
    if (coord[k] != kFixed) owner[coord[k]] = static_cast<std::uint32_t>(k);
  std::vector<int> outer(n + 1, 0), inner;
  inner.reserve(static_cast<std::size_t>(n) * 8);
  std::vector<int> rows;
  for (std::uint32_t j = 0; j < n; ++j) {
    const std::uint32_t v = owner[j] / 2;
    rows.clear();
    auto add = [&](std::uint32_t w) {
      for (int c = 0; c < 2; ++c)
        if (const std::uint32_t r = coord[2 * w + c]; r != kFixed && r <= j) rows.push_back(static_cast<int>(r));
    };
    add(v);
    for (std::uint32_t k = g.start[v]; k < g.start[v + 1]; ++k) add(g.nbr[k]);
    std::sort(rows.begin(), rows.end());
    inner.insert(inner.end(), rows.begin(), rows.end());
    outer[j + 1] = static_cast<int>(inner.size());
  }
  FacePattern p;
  p.matrix = pattern_matrix(n, outer, inner, 0.0);
  if (inner.size() >= (std::size_t{1} << 30))
    throw InternalError("face_pattern: more than 2^30 entries in the upper triangle");
  p.pairs.assign(21 * nF, -1);
  auto index = [&](std::size_t t, int i) { return coord[2 * tris[t][i % 3] + i / 3]; };
  for (std::size_t t = 0; t < nF; ++t)
    for (int i = 0; i < 6; ++i)
      for (int j = i; j < 6; ++j) {
        const std::uint32_t ci = index(t, i), cj = index(t, j);
        if (ci == kFixed || cj == kFixed) continue;
        // Column max, row min, in the upper triangle.
        const std::uint32_t r = std::min(ci, cj), c = std::max(ci, cj);
        const int* at = std::lower_bound(inner.data() + outer[c], inner.data() + outer[c + 1], static_cast<int>(r));
        p.pairs[21 * t + FacePattern::kPair[i][j]] = 2 * static_cast<int>(at - inner.data()) + (ci > cj ? 1 : 0);
      }
  return p;
}
}  // namespace

FacePattern ordered_face_pattern(const Disc& disc, std::vector<std::uint32_t>& coord, std::uint32_t n, Cholesky& c,
                                 std::uint32_t supernodal_unknowns) {
  const bool supernodal = n >= supernodal_unknowns;
  c.setMode(supernodal ? Eigen::CholmodSupernodalLLt : Eigen::CholmodSimplicialLLt);
  cholmod_common& common = c.cholmod();
  common.print = 0;  // the library never prints: a failed factorization is reported by info()
  const Adjacency g = vertex_adjacency(disc);
  // Supernodal: CHOLMOD permutes the upper triangle with one transpose (its
  // fastest path for a permuted matrix). Renumbering as below would cost a
  // second analysis for no measured gain: on a 300k-face mesh the
  // factorizations took 64-71 s either way, within the runs' spread.
  if (!supernodal) {
    // The order is chosen on the graph of the vertices with a free
    // coordinate (a vertex's two coordinates are indistinguishable to a
    // fill-reducing order, which AMD would find at four times the cost),
    // then each vertex's coordinates are numbered together in it.
    const std::size_t nV = disc.vertex_count();
    std::vector<std::uint32_t> node(nV, kFixed), vertex_of;
    for (std::uint32_t v = 0; v < nV; ++v)
      if (coord[2 * v] != kFixed || coord[2 * v + 1] != kFixed) {
        node[v] = static_cast<std::uint32_t>(vertex_of.size());
        vertex_of.push_back(v);
      }
    const auto m = static_cast<Eigen::Index>(vertex_of.size());
    std::vector<int> outer(static_cast<std::size_t>(m) + 1, 0), inner;
    for (Eigen::Index a = 0; a < m; ++a) {
      const std::uint32_t v = vertex_of[static_cast<std::size_t>(a)];
      for (std::uint32_t k = g.start[v]; k < g.start[v + 1]; ++k)
        if (const std::uint32_t b = node[g.nbr[k]]; b != kFixed && b < a) inner.push_back(static_cast<int>(b));
      inner.push_back(static_cast<int>(a));  // rows sorted: nbr is sorted and node is increasing in v
      outer[static_cast<std::size_t>(a) + 1] = static_cast<int>(inner.size());
    }
    const Eigen::SparseMatrix<double> upper = pattern_matrix(m, outer, inner, 1.0);
    cholmod_sparse A = Eigen::viewAsCholmod(upper.selfadjointView<Eigen::Upper>());
    // AMD first. When its factor costs many flops per entry, nested
    // dissection (CHOLMOD's NESDIS, 4-6x AMD's analysis time) is tried as
    // well and the order of fewer flops is kept: over the data set's large
    // meshes NESDIS saved 12-30% of the factorizations' flops where AMD's
    // factor of the coordinates cost more than 100 flops per entry
    // (bunny00.off 6.1e8 -> 4.1e8, refined_elephant.off 6.3e8 -> 4.8e8)
    // and lost up to 19% below it (diplodocus.off, 68), where it is not
    // tried. The vertex graph's factor has a quarter of the coordinates'
    // entries and an eighth of their flops, hence half the threshold here.
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_AMD;
    cholmod_factor* L = cholmod_analyze(&A, &common);
    if (L && common.fl > kNestedDissectionFlopsPerEntry / 2 * common.lnz) {
      const double amd_flops = common.fl;
      common.method[0].ordering = CHOLMOD_NESDIS;
      cholmod_factor* nd = cholmod_analyze(&A, &common);
      if (nd && common.fl < amd_flops) std::swap(L, nd);
      if (nd) cholmod_free_factor(&nd, &common);
    }
    if (L && L->Perm) {
      const int* perm = static_cast<const int*>(L->Perm);  // position k holds the old node perm[k]
      std::uint32_t next = 0;
      for (Eigen::Index k = 0; k < m; ++k) {
        const std::uint32_t v = vertex_of[static_cast<std::size_t>(perm[k])];
        for (int cc = 0; cc < 2; ++cc)
          if (coord[2 * v + cc] != kFixed) coord[2 * v + cc] = next++;
      }
    }
    if (L) cholmod_free_factor(&L, &common);
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_NATURAL;
    common.postorder = 0;
  }
  FacePattern p = face_pattern(disc, g, coord, n);
  c.analyzePattern(p.matrix);
  return p;
}

void svd2(const Mat2& J, Mat2& U, double& s1, double& s2, Mat2& V) {
  const double E = (J.a + J.d) / 2, F = (J.a - J.d) / 2, G = (J.c + J.b) / 2, H = (J.c - J.b) / 2;
  const double Q = std::sqrt(E * E + H * H), R = std::sqrt(F * F + G * G);
  s1 = Q + R;
  s2 = Q - R;
  // Unit complex numbers e^(i a1), e^(i a2) (angle 0 for a zero part, as atan2(0, 0)).
  const double c1 = R > 0 ? F / R : 1, n1 = R > 0 ? G / R : 0;
  const double c2 = Q > 0 ? E / Q : 1, n2 = Q > 0 ? H / Q : 0;
  const double c = c1 * c2 - n1 * n2, n = n1 * c2 + c1 * n2;  // e^(i (a1 + a2))
  // Its square root, by the half-angle formula on the better-conditioned side.
  double cp, sp;
  if (c >= 0) {
    cp = std::sqrt((1 + c) / 2);
    sp = n / (2 * cp);
  } else {
    sp = std::sqrt((1 - c) / 2);
    cp = n / (2 * sp);
  }
  const double ct = c2 * cp + n2 * sp, st = n2 * cp - c2 * sp;  // e^(i a2) e^(-i phi)
  U = {cp, -sp, sp, cp};
  V = {ct, -st, st, ct};
}

Eigen::Matrix4d projected_isotropic_hessian(const Mat2& J, const IsotropicDerivatives& f) {
  Mat2 U, V;
  double s1, s2;
  svd2(J, U, s1, s2, V);
  // Columns of U and rows of V; the basis matrices U e_i e_j^T V, row-major.
  const double u1[2] = {U.a, U.c}, u2[2] = {U.b, U.d}, v1[2] = {V.a, V.b}, v2[2] = {V.c, V.d};
  auto outer = [](const double* u, const double* v) {
    return Eigen::Vector4d(u[0] * v[0], u[0] * v[1], u[1] * v[0], u[1] * v[1]);
  };
  const Eigen::Vector4d D1 = outer(u1, v1), D2 = outer(u2, v2), A12 = outer(u1, v2), A21 = outer(u2, v1);
  const Eigen::Vector4d twist = (A12 - A21) / std::sqrt(2.0), flip = (A12 + A21) / std::sqrt(2.0);
  Eigen::Matrix4d H = std::max(2 * f.a + f.d, 0.0) * twist * twist.transpose() +
                      std::max(2 * f.a - f.d, 0.0) * flip * flip.transpose();
  // The scaling block on (D1, D2): 2 f_a I + f_d [[0, 1], [1, 0]] + G M G^T,
  // G's columns the coordinates of 2 J = (2 s1, 2 s2) and of cof J = (s2, s1).
  const double g[2][2] = {{2 * s1, s2}, {2 * s2, s1}};
  const double m[2][2] = {{f.aa, f.ad}, {f.ad, f.dd}};
  double b[2][2];
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) {
      double x = 0;
      for (int k = 0; k < 2; ++k)
        for (int l = 0; l < 2; ++l) x += g[i][k] * m[k][l] * g[j][l];
      b[i][j] = x + (i == j ? 2 * f.a : f.d);
    }
  // Its eigenvectors (cos t, sin t), (-sin t, cos t), t = atan2(2 b01, b00 - b11) / 2.
  const double t = std::atan2(2 * b[0][1], b[0][0] - b[1][1]) / 2, c = std::cos(t), s = std::sin(t);
  const double l1 = b[0][0] * c * c + 2 * b[0][1] * c * s + b[1][1] * s * s;
  const double l2 = b[0][0] * s * s - 2 * b[0][1] * c * s + b[1][1] * c * c;
  const Eigen::Vector4d q1 = c * D1 + s * D2, q2 = -s * D1 + c * D2;
  H += std::max(l1, 0.0) * q1 * q1.transpose() + std::max(l2, 0.0) * q2 * q2.transpose();
  return H;
}

}  // namespace cutfold::detail
