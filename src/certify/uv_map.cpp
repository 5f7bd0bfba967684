// certify_uv_map.
//
// Glossary:
//   Nums        exact predicates on one number type (doubles through CGAL's
//               Epick, or dyadics through GMP): orient, cmp_x, cmp_y, equal
//   shared      corners of two faces that are one surface point drawn at
//               one place: the same v index and equal uv
//   charts      faces joined across uv edges (the same two vt indices)
// The verdict is the conjunction: no zero-area face, no vt used by two v, no
// pair of faces whose closed images meet outside the hull of their shared
// corners (proofs/uv_injectivity.md).
#include "cutfold/certify/uv_map.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>

#include "../exact/exact_points.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;

template <class Nums>
struct Geometry {
  const Nums& n;
  bool equal(std::uint32_t a, std::uint32_t b) const { return n.cmp_x(a, b) == 0 && n.cmp_y(a, b) == 0; }
  // r on the closed segment pq, given collinear
  bool within(std::uint32_t p, std::uint32_t q, std::uint32_t r) const {
    return n.cmp_x(r, p) * n.cmp_x(r, q) <= 0 && n.cmp_y(r, p) * n.cmp_y(r, q) <= 0;
  }
  bool segments_meet(std::uint32_t p, std::uint32_t q, std::uint32_t r, std::uint32_t s) const {
    int o1 = n.orient(p, q, r), o2 = n.orient(p, q, s), o3 = n.orient(r, s, p), o4 = n.orient(r, s, q);
    if (o1 * o2 < 0 && o3 * o4 < 0) return true;
    return (o1 == 0 && within(p, q, r)) || (o2 == 0 && within(p, q, s)) || (o3 == 0 && within(r, s, p)) ||
           (o4 == 0 && within(r, s, q));
  }
  // Segments p->a and p->b from a common point overlap beyond it.
  bool overlap_from(std::uint32_t p, std::uint32_t a, std::uint32_t b) const {
    if (n.orient(p, a, b) != 0) return false;
    return n.cmp_x(a, p) * n.cmp_x(b, p) > 0 || n.cmp_y(a, p) * n.cmp_y(b, p) > 0;
  }
  bool in_closed_triangle(const std::array<std::uint32_t, 3>& t, std::uint32_t q) const {
    int a = n.orient(t[0], t[1], q), b = n.orient(t[1], t[2], q), c = n.orient(t[2], t[0], q);
    return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
  }
};

template <class Nums>
UvMapVerdict run(const UvMap& m, const Nums& nums, const std::vector<std::array<double, 2>>& box_uv, bool widen) {
  Geometry<Nums> geo{nums};
  const std::size_t F = m.uv_faces.size();
  UvMapVerdict r;
  // Orientation of every face.
  std::vector<int> sign(F);
  for (std::size_t f = 0; f < F; ++f) {
    const auto& t = m.uv_faces[f];
    sign[f] = nums.orient(t[0], t[1], t[2]);
  }
  // vt used with two different v.
  {
    std::vector<std::uint32_t> v_of(m.uv.size(), UINT32_MAX);
    for (std::size_t f = 0; f < F; ++f)
      for (int k = 0; k < 3; ++k) {
        auto t = m.uv_faces[f][k], v = m.position_faces[f][k];
        if (v_of[t] == UINT32_MAX) v_of[t] = v;
        else if (v_of[t] != v) ++r.shared_uv_conflicts;
      }
  }
  // Charts over uv edges.
  std::vector<std::uint32_t> parent(F);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edge_faces;
  for (std::uint32_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      auto a = m.uv_faces[f][k], b = m.uv_faces[f][(k + 1) % 3];
      edge_faces[{std::min(a, b), std::max(a, b)}].push_back(f);
    }
  for (const auto& [e, fs] : edge_faces)
    for (std::size_t i = 1; i < fs.size(); ++i) parent[find(fs[i])] = find(fs[0]);
  std::map<std::uint32_t, std::uint32_t> chart_id;
  r.chart_of_face.resize(F);
  for (std::uint32_t f = 0; f < F; ++f) {
    auto [it, inserted] = chart_id.try_emplace(find(f), static_cast<std::uint32_t>(chart_id.size()));
    r.chart_of_face[f] = it->second;
  }
  r.charts.resize(chart_id.size());
  std::vector<long> positive(r.charts.size(), 0), negative(r.charts.size(), 0);
  std::vector<std::vector<std::uint32_t>> chart_vts(r.charts.size());
  for (std::uint32_t f = 0; f < F; ++f) {
    auto c = r.chart_of_face[f];
    ++r.charts[c].faces;
    if (sign[f] > 0) ++positive[c];
    else if (sign[f] < 0) ++negative[c];
    else ++r.charts[c].zero_area;
    for (auto t : m.uv_faces[f]) chart_vts[c].push_back(t);
  }
  std::vector<long> edges_of(r.charts.size(), 0);
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> boundary_of(r.charts.size());
  std::vector<char> nonmanifold(r.charts.size(), 0);
  for (const auto& [e, fs] : edge_faces) {
    auto c = r.chart_of_face[fs[0]];
    ++edges_of[c];
    if (fs.size() > 2) nonmanifold[c] = 1;
    if (fs.size() == 1) boundary_of[c].push_back(e);
  }
  for (std::size_t c = 0; c < r.charts.size(); ++c) {
    auto& ch = r.charts[c];
    auto& vts = chart_vts[c];
    std::sort(vts.begin(), vts.end());
    vts.erase(std::unique(vts.begin(), vts.end()), vts.end());
    ch.uv_vertices = vts.size();
    ch.counter_clockwise = positive[c] >= negative[c];
    ch.flipped = static_cast<std::size_t>(ch.counter_clockwise ? negative[c] : positive[c]);
    ch.euler_characteristic = static_cast<long>(vts.size()) - edges_of[c] + static_cast<long>(ch.faces);
    // Boundary loops: components of the boundary edges' graph.
    std::map<std::uint32_t, std::uint32_t> up;
    auto f2 = [&](std::uint32_t x) {
      up.try_emplace(x, x);
      while (up[x] != x) x = up[x] = up[up[x]];
      return x;
    };
    std::map<std::uint32_t, int> degree;
    for (auto [a, b] : boundary_of[c]) {
      up[f2(a)] = f2(b);
      ++degree[a];
      ++degree[b];
    }
    std::set<std::uint32_t> roots;
    bool simple_loops = true;
    for (auto [v, d] : degree) {
      roots.insert(f2(v));
      simple_loops &= d == 2;
    }
    ch.boundary_loops = roots.size();
    ch.is_disc = !nonmanifold[c] && simple_loops && ch.boundary_loops == 1 && ch.euler_characteristic == 1;
    ch.boundary_simple = true;  // refined below
    r.zero_area += ch.zero_area;
    r.flipped += ch.flipped;
  }
  for (std::uint32_t f = 0; f < F && r.bad_faces.size() < 64; ++f) {
    const auto& ch = r.charts[r.chart_of_face[f]];
    if (sign[f] == 0 || (sign[f] > 0) != ch.counter_clockwise) r.bad_faces.push_back(f);
  }

  // Pairs of faces.
  auto make_box = [&](const std::array<std::uint32_t, 3>& t, std::size_t info) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (auto v : t)
      for (int k = 0; k < 2; ++k) {
        double x = box_uv[v][k];
        double a = x, b = x;
        for (int w = 0; widen && w < 2; ++w) {
          a = std::nextafter(a, -INFINITY);
          b = std::nextafter(b, INFINITY);
        }
        lo[k] = std::min(lo[k], a);
        hi[k] = std::max(hi[k], b);
      }
    return Box(lo, hi, info);
  };
  std::vector<Box> boxes;
  boxes.reserve(F);
  for (std::size_t f = 0; f < F; ++f)
    if (sign[f] != 0) boxes.push_back(make_box(m.uv_faces[f], f));
  auto record = [&](std::uint32_t f, std::uint32_t g) {
    ++r.overlapping_pairs;
    if (r.chart_of_face[f] != r.chart_of_face[g]) ++r.overlapping_chart_pairs;
    if (r.overlap_witnesses.size() < 32) r.overlap_witnesses.push_back({std::min(f, g), std::max(f, g)});
  };
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const Box& bx, const Box& by) {
        auto f = static_cast<std::uint32_t>(bx.info()), g = static_cast<std::uint32_t>(by.info());
        const auto &T = m.uv_faces[f], &U = m.uv_faces[g];
        const auto &PT = m.position_faces[f], &PU = m.position_faces[g];
        // shared[i] = corner of U equal to corner i of T, or -1
        std::array<int, 3> shared{-1, -1, -1};
        std::array<char, 3> u_shared{0, 0, 0};
        int count = 0;
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j)
            if (PT[i] == PU[j] && (T[i] == U[j] || geo.equal(T[i], U[j]))) {
              shared[i] = j;
              u_shared[j] = 1;
              ++count;
            }
        if (count == 3) return record(f, g);  // one triangle drawn twice
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) {
            int i2 = (i + 1) % 3, j2 = (j + 1) % 3;
            bool s_ii = shared[i] == j || shared[i] == j2, s_i2 = shared[i2] == j || shared[i2] == j2;
            if (s_ii && s_i2) continue;  // the shared edge itself
            if (s_ii || s_i2) {
              // one common end: they may meet only there
              int ti = s_ii ? i : i2, to = s_ii ? i2 : i;
              int uj = shared[ti], uo = uj == j ? j2 : j;
              if (geo.overlap_from(T[ti], T[to], U[uo])) return record(f, g);
              continue;
            }
            if (geo.segments_meet(T[i], T[i2], U[j], U[j2])) return record(f, g);
          }
        for (int i = 0; i < 3; ++i)
          if (shared[i] < 0 && geo.in_closed_triangle(U, T[i])) return record(f, g);
        for (int j = 0; j < 3; ++j)
          if (!u_shared[j] && geo.in_closed_triangle(T, U[j])) return record(f, g);
      },
      std::ptrdiff_t(1), CGAL::Box_intersection_d::CLOSED);

  // Boundary simplicity per chart: boundary edges meeting other than at ends.
  {
    std::vector<std::array<std::uint32_t, 3>> segs;  // a, b, chart
    for (std::size_t c = 0; c < r.charts.size(); ++c)
      for (auto [a, b] : boundary_of[c]) segs.push_back({a, b, static_cast<std::uint32_t>(c)});
    std::vector<Box> sb;
    for (std::size_t i = 0; i < segs.size(); ++i) sb.push_back(make_box({segs[i][0], segs[i][1], segs[i][1]}, i));
    CGAL::box_self_intersection_d(
        sb.begin(), sb.end(),
        [&](const Box& x, const Box& y) {
          const auto &s = segs[x.info()], &t = segs[y.info()];
          if (s[2] != t[2]) return;  // across charts: counted as overlaps above
          auto a = s[0], b = s[1], c = t[0], d = t[1];
          bool bad;
          if (a == c || a == d || b == c || b == d) {
            std::uint32_t p = (a == c || a == d) ? a : b, o1 = p == a ? b : a, o2 = (c == p) ? d : c;
            bad = o1 == o2 || geo.overlap_from(p, o1, o2);
          } else {
            bad = geo.segments_meet(a, b, c, d);
          }
          if (bad) r.charts[s[2]].boundary_simple = false;
        },
        std::ptrdiff_t(1), CGAL::Box_intersection_d::CLOSED);
  }
  r.injective = r.zero_area == 0 && r.overlapping_pairs == 0 && r.shared_uv_conflicts == 0;
  return r;
}

}  // namespace

UvMapVerdict certify_uv_map(const UvMap& m) {
  for (const auto& p : m.uv)
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
      throw NonFinite(m.source + ": a texture coordinate is not finite", Location{m.source});
  if (!m.exact_uv.empty()) {
    if (m.exact_uv.size() != m.uv.size()) throw InternalError("certify_uv_map: exact and double uv differ in size");
    // Boxes from the dyadics themselves (within an ulp), widened by two.
    std::vector<std::array<double, 2>> approx(m.exact_uv.size());
    for (std::size_t i = 0; i < approx.size(); ++i)
      approx[i] = {dyadic_approx(m.exact_uv[i][0]), dyadic_approx(m.exact_uv[i][1])};
    FixedPointSet fixed(m.exact_uv);
    UvMapVerdict v = run(m, FixedPoints{fixed}, approx, true);
    v.arithmetic = "dyadic (exact side file)";
    return v;
  }
  UvMapVerdict v = run(m, DoublePoints{m.uv}, m.uv, false);
  v.arithmetic = "double";
  return v;
}

}  // namespace cutfold
