// check_gutter (gutter.hpp).
//
// Glossary:
//   Q         exact rational coordinates of a vt (GMP), made on first use
//   gutter    G / P in uv units; its square is what squared distances are
//             compared with
//   search    the radius candidate pairs are gathered within (>= gutter)
#include "cutfold/certify/gutter.hpp"

#include <CGAL/box_intersection_d.h>

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <unordered_set>

namespace cutfold {
namespace {

using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
struct SearchDone {};
using Q2 = std::array<mpq_class, 2>;

mpq_class rational(const Dyadic& d) {
  mpq_class q(d.mantissa);
  if (d.exponent > 0) mpq_mul_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(d.exponent));
  if (d.exponent < 0) mpq_div_2exp(q.get_mpq_t(), q.get_mpq_t(), static_cast<mp_bitcnt_t>(-d.exponent));
  return q;
}

// The exact points of the map (the side file's dyadics when present, else
// the doubles), converted once each, on first use.
class ExactUv {
 public:
  explicit ExactUv(const UvMap& m) : m_(m), q_(m.uv.size()) {}
  const Q2& operator[](std::uint32_t i) {
    auto& q = q_[i];
    if (!q) {
      if (!m_.exact_uv.empty()) q = Q2{rational(m_.exact_uv[i][0]), rational(m_.exact_uv[i][1])};
      else q = Q2{mpq_class(m_.uv[i][0]), mpq_class(m_.uv[i][1])};
    }
    return *q;
  }

 private:
  const UvMap& m_;
  std::vector<std::optional<Q2>> q_;
};

int sign(const mpq_class& x) { return sgn(x); }

int orient(const Q2& a, const Q2& b, const Q2& c) {
  return sign((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
}
// r on the closed segment pq, given collinear.
bool within(const Q2& p, const Q2& q, const Q2& r) {
  return sign(r[0] - p[0]) * sign(r[0] - q[0]) <= 0 && sign(r[1] - p[1]) * sign(r[1] - q[1]) <= 0;
}
bool segments_meet(const Q2& p, const Q2& q, const Q2& r, const Q2& s) {
  const int o1 = orient(p, q, r), o2 = orient(p, q, s), o3 = orient(r, s, p), o4 = orient(r, s, q);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && within(p, q, r)) || (o2 == 0 && within(p, q, s)) || (o3 == 0 && within(r, s, p)) ||
         (o4 == 0 && within(r, s, q));
}
// p in the closed triangle abc (of either orientation, non-degenerate).
bool in_triangle(const Q2& p, const Q2& a, const Q2& b, const Q2& c) {
  const int s = orient(a, b, c);
  return orient(a, b, p) * s >= 0 && orient(b, c, p) * s >= 0 && orient(c, a, p) * s >= 0;
}
// Squared distance from p to the closed segment ab (a != b or a == b).
mpq_class point_segment(const Q2& p, const Q2& a, const Q2& b) {
  const mpq_class dx = b[0] - a[0], dy = b[1] - a[1], wx = p[0] - a[0], wy = p[1] - a[1];
  const mpq_class t = wx * dx + wy * dy, len2 = dx * dx + dy * dy;
  if (sign(t) <= 0 || sign(len2) == 0) return wx * wx + wy * wy;
  if (t >= len2) {
    const mpq_class ux = p[0] - b[0], uy = p[1] - b[1];
    return ux * ux + uy * uy;
  }
  return wx * wx + wy * wy - t * t / len2;
}

// Squared distance between two closed triangles: 0 when they meet, else
// the least vertex-to-edge squared distance (for disjoint convex sets the
// distance is reached with a vertex of one at one end).
mpq_class triangle_distance2(const std::array<const Q2*, 3>& s, const std::array<const Q2*, 3>& t) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (segments_meet(*s[i], *s[(i + 1) % 3], *t[j], *t[(j + 1) % 3])) return 0;
  // One inside the other (a triangle of zero area is its edges: met above).
  if (orient(*t[0], *t[1], *t[2]) != 0 && in_triangle(*s[0], *t[0], *t[1], *t[2])) return 0;
  if (orient(*s[0], *s[1], *s[2]) != 0 && in_triangle(*t[0], *s[0], *s[1], *s[2])) return 0;
  std::optional<mpq_class> best;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      for (const mpq_class& d : {point_segment(*s[i], *t[j], *t[(j + 1) % 3]),
                                 point_segment(*t[i], *s[j], *s[(j + 1) % 3])})
        if (!best || d < *best) best = d;
    }
  return *best;
}

// The same distance in doubles, by the closest point on each segment (no
// cancelling subtraction of squares), and a bound on its error: every
// step is a difference, product or quotient of numbers at most M in
// magnitude, so the result is within 64 * 2^-53 * M of the distance
// between the closed triangles (proofs/atlas_gutter.md); the bound returned
// is a thousand times that.
using P2 = std::array<double, 2>;
double orient_d(const P2& a, const P2& b, const P2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}
double point_segment_d(const P2& p, const P2& a, const P2& b) {
  const double dx = b[0] - a[0], dy = b[1] - a[1], len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p[0] - (a[0] + t * dx), p[1] - (a[1] + t * dy));
}
struct Approx {
  double distance, error;
};
Approx triangle_distance_d(const std::array<P2, 3>& s, const std::array<P2, 3>& t) {
  double m = 0;
  for (const auto& q : {s, t})
    for (const auto& p : q) m = std::max({m, std::abs(p[0]), std::abs(p[1])});
  const double error = 1000 * 64 * std::ldexp(m, -53) + 1e-300;
  double best = HUGE_VAL;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      best = std::min({best, point_segment_d(s[i], t[j], t[(j + 1) % 3]), point_segment_d(t[i], s[j], s[(j + 1) % 3])});
  // Crossing edges or one inside the other: the distance is 0, and the
  // vertex-to-edge distances are then no measure of it.
  auto inside = [](const P2& p, const std::array<P2, 3>& q) {
    const double o = orient_d(q[0], q[1], q[2]);
    return o != 0 && orient_d(q[0], q[1], p) * o >= 0 && orient_d(q[1], q[2], p) * o >= 0 &&
           orient_d(q[2], q[0], p) * o >= 0;
  };
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const P2 &a = s[i], &b = s[(i + 1) % 3], &c = t[j], &d = t[(j + 1) % 3];
      if (orient_d(a, b, c) * orient_d(a, b, d) < 0 && orient_d(c, d, a) * orient_d(c, d, b) < 0) best = 0;
    }
  if (inside(s[0], t) || inside(t[0], s)) best = 0;
  return {best, error};
}

}  // namespace

GutterVerdict check_gutter(const UvMap& map, const UvMapVerdict& verdict, double texels, int texture_size,
                           std::size_t pair_cap) {
  if (!std::isfinite(texels) || texels < 0) throw std::invalid_argument("check_gutter: the gutter must be >= 0 texels");
  if (texture_size < 1) throw std::invalid_argument("check_gutter: the texture size must be at least 1 pixel");
  if (pair_cap == 0) throw std::invalid_argument("check_gutter: pair_cap must be positive");
  GutterVerdict out;
  out.texels = texels;
  out.texture_size = texture_size;
  out.charts = verdict.charts.size();
  out.search_texels = std::max(2 * texels, 4.0);
  out.closest_texels = HUGE_VAL;
  const mpq_class gutter = mpq_class(texels) / texture_size;
  const mpq_class gutter2 = gutter * gutter;
  const mpq_class search = mpq_class(out.search_texels) / texture_size;
  // Boxes widened outward by half the search radius (and a relative margin
  // far above the doubles' rounding of the bounds): two closed triangles
  // within the radius have overlapping widened boxes.
  const double half = out.search_texels / texture_size / 2;
  const auto& TU = verdict.triangle_uv;
  std::vector<Box> boxes;
  boxes.reserve(TU.size());
  for (std::size_t t = 0; t < TU.size(); ++t) {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (auto v : TU[t])
      for (int k = 0; k < 2; ++k) {
        const double x = map.exact_uv.empty() ? map.uv[v][k] : dyadic_approx(map.exact_uv[v][k]);
        lo[k] = std::min(lo[k], x);
        hi[k] = std::max(hi[k], x);
      }
    for (int k = 0; k < 2; ++k) {
      const double pad = half * (1 + 1e-9) + 4 * std::max(std::abs(lo[k]), std::abs(hi[k])) * 1e-15 + 1e-300;
      lo[k] -= pad;
      hi[k] += pad;
    }
    boxes.emplace_back(lo, hi, t);
  }
  ExactUv q(map);
  std::unordered_set<std::uint64_t> close;
  double closest = HUGE_VAL;
  // The gutter and the search radius in doubles, and the gutter's own
  // rounding (G / P as a double is within an ulp of the rational).
  const double gutter_d = gutter.get_d(), gutter_err = 4 * std::ldexp(std::abs(gutter_d), -52);
  const double search_d = search.get_d();
  try {
    CGAL::box_self_intersection_d(boxes.begin(), boxes.end(), [&](const Box& bx, const Box& by) {
      const auto f = static_cast<std::uint32_t>(bx.info()), g = static_cast<std::uint32_t>(by.info());
      const std::uint32_t pf = verdict.triangle_polygon[f], pg = verdict.triangle_polygon[g];
      if (verdict.chart_of_face[pf] == verdict.chart_of_face[pg]) return;  // one chart: the injectivity verdict's
      // Doubles first; the exact distance only where the doubles' error
      // bound leaves the comparison with the gutter open.
      auto uv = [&](std::uint32_t i) -> P2 {
        return map.exact_uv.empty() ? map.uv[i]
                                    : P2{dyadic_approx(map.exact_uv[i][0]), dyadic_approx(map.exact_uv[i][1])};
      };
      const Approx d = triangle_distance_d({uv(TU[f][0]), uv(TU[f][1]), uv(TU[f][2])},
                                           {uv(TU[g][0]), uv(TU[g][1]), uv(TU[g][2])});
      // Dyadics rounded to doubles above move each point by an ulp at most,
      // the distance by under 2^-51 M: doubling the bound covers it.
      const double err = map.exact_uv.empty() ? d.error : 2 * d.error;
      bool is_close = false;
      double distance = d.distance;
      if (gutter_d > 0 && std::abs(d.distance - gutter_d) <= err + gutter_err) {
        const std::array<const Q2*, 3> s{&q[TU[f][0]], &q[TU[f][1]], &q[TU[f][2]]};
        const std::array<const Q2*, 3> t{&q[TU[g][0]], &q[TU[g][1]], &q[TU[g][2]]};
        const mpq_class d2 = triangle_distance2(s, t);
        is_close = d2 < gutter2;
        distance = std::sqrt(d2.get_d());
        ++out.exact_pairs;
      } else {
        is_close = gutter_d > 0 && d.distance < gutter_d;
      }
      if (distance >= search_d) return;
      if (distance < closest) {
        closest = distance;
        out.closest = {std::min(pf, pg), std::max(pf, pg)};
      }
      // Closer than the gutter; with no gutter, touching is allowed and
      // only overlapping interiors (the verdict's chart overlaps) count.
      if (is_close) {
        const std::uint64_t key = (std::uint64_t{std::min(pf, pg)} << 32) | std::max(pf, pg);
        if (close.insert(key).second && out.witnesses.size() < 32)
          out.witnesses.push_back({std::min(pf, pg), std::max(pf, pg)});
        if (close.size() >= pair_cap) {
          out.pairs_capped = true;
          throw SearchDone{};
        }
      }
    });
  } catch (const SearchDone&) {
  }
  if (closest < HUGE_VAL) out.closest_texels = closest * texture_size;
  if (sign(gutter) > 0) {
    out.close_pairs = close.size();
  } else {
    out.close_pairs = verdict.overlapping_chart_pairs;
  }
  out.ok = out.close_pairs == 0 && !out.pairs_capped;
  return out;
}

}  // namespace cutfold
