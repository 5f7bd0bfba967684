#include "rest_shapes.hpp"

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

namespace {
FacePattern face_pattern(const Disc& disc, const std::vector<std::uint32_t>& coord, std::uint32_t n) {
  const auto& tris = disc.data().triangles;
  const std::size_t nF = tris.size();
  auto index = [&](std::size_t t, int i) { return coord[2 * tris[t][i % 3] + i / 3]; };
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(21 * nF);
  for (std::size_t t = 0; t < nF; ++t)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const std::uint32_t ci = index(t, i), cj = index(t, j);
        if (ci != kFixed && cj != kFixed && ci <= cj) trip.emplace_back(ci, cj, 0.0);
      }
  FacePattern p;
  p.matrix.resize(n, n);
  p.matrix.setFromTriplets(trip.begin(), trip.end());
  p.matrix.makeCompressed();
  p.slot.assign(36 * nF, -1);
  const auto* outer = p.matrix.outerIndexPtr();
  const auto* inner = p.matrix.innerIndexPtr();
  for (std::size_t t = 0; t < nF; ++t)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const std::uint32_t ci = index(t, i), cj = index(t, j);
        if (ci == kFixed || cj == kFixed || ci > cj) continue;
        // Column cj, row ci, in the upper triangle.
        const int* at = std::lower_bound(inner + outer[cj], inner + outer[cj + 1], static_cast<int>(ci));
        p.slot[36 * t + 6 * i + j] = static_cast<int>(at - inner);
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
  // Supernodal: CHOLMOD permutes the upper triangle with one transpose (its
  // fastest path for a permuted matrix). Renumbering as below would cost a
  // second analysis for no measured gain: on a 300k-face mesh the
  // factorizations took 64-71 s either way, within the runs' spread.
  if (!supernodal) {
    const FacePattern first = face_pattern(disc, coord, n);
    cholmod_sparse A = Eigen::viewAsCholmod(first.matrix.selfadjointView<Eigen::Upper>());
    // AMD first (20 ms on 50k unknowns). When its factor costs many flops
    // per entry, nested dissection (CHOLMOD's NESDIS, 4-6x AMD's analysis
    // time) is tried as well and the order of fewer flops is kept: over
    // the data set's large meshes NESDIS saved 12-30% of the
    // factorizations' flops above 100 flops per entry (bunny00.off
    // 6.1e8 -> 4.1e8, refined_elephant.off 6.3e8 -> 4.8e8) and lost up to
    // 19% below it (diplodocus.off, 68), where it is not tried.
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_AMD;
    cholmod_factor* L = cholmod_analyze(&A, &common);
    if (L && common.fl > kNestedDissectionFlopsPerEntry * common.lnz) {
      const double amd_flops = common.fl;
      common.method[0].ordering = CHOLMOD_NESDIS;
      cholmod_factor* nd = cholmod_analyze(&A, &common);
      if (nd && common.fl < amd_flops) std::swap(L, nd);
      if (nd) cholmod_free_factor(&nd, &common);
    }
    if (L && L->Perm) {
      const int* perm = static_cast<const int*>(L->Perm);  // position k holds the old unknown perm[k]
      std::vector<std::uint32_t> position(n);
      for (std::uint32_t k = 0; k < n; ++k) position[static_cast<std::uint32_t>(perm[k])] = k;
      for (auto& x : coord)
        if (x != kFixed) x = position[x];
    }
    if (L) cholmod_free_factor(&L, &common);
    common.nmethods = 1;
    common.method[0].ordering = CHOLMOD_NATURAL;
    common.postorder = 0;
  }
  FacePattern p = face_pattern(disc, coord, n);
  c.analyzePattern(p.matrix);
  return p;
}

}  // namespace cutfold::detail
