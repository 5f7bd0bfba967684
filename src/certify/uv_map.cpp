// certify_uv_map.
//
// Glossary:
//   ExactPoints  exact predicates on the vt points (doubles through CGAL's
//                Epick, or the side file's dyadics through GMP)
//   triangles    the polygons split: ear clipping for simple uv polygons,
//                a fan for the others; each remembers its polygon
//   shared       corners of two triangles that are one surface point drawn
//                at one place: the same v index and equal uv
//   charts       triangles joined across uv edges (the same two vt indices)
// The verdict is the conjunction: every uv polygon simple, no zero-area
// triangle, no vt used by two v, no pair of polygons whose closed images
// meet outside the hull of their shared corners (proofs/uv_injectivity.md).
#include "cutfold/certify/uv_map.hpp"

#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>

#include "cutfold/core/union_find.hpp"
#include "cutfold/error.hpp"
#include "cutfold/exact/exact_points.hpp"

namespace cutfold {

namespace {

using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
// A boundary segment's box with its chart as a third, degenerate
// dimension: segments of different charts never pair up (across charts
// they are judged as face pairs), so k stacked one-triangle charts cost
// O(k log k), not k^2 box pairs.
using ChartBox = CGAL::Box_intersection_d::Box_with_info_d<double, 3, std::size_t>;
// Thrown from a box callback to end a search whose answer is known.
struct SearchDone {};
using Tri = std::array<std::uint32_t, 3>;
constexpr std::size_t kMaxPolygonCorners = 2000;

struct Geometry {
  const ExactPoints& n;
  bool equal(std::uint32_t a, std::uint32_t b) const { return n.equal(a, b); }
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
  bool in_closed_triangle(const Tri& t, std::uint32_t q) const {
    int a = n.orient(t[0], t[1], q), b = n.orient(t[1], t[2], q), c = n.orient(t[2], t[0], q);
    return (a >= 0 && b >= 0 && c >= 0) || (a <= 0 && b <= 0 && c <= 0);
  }
  // Closed triangles T (sign st) and U (sign su), both of non-zero area:
  // do their interiors meet? Two convex polygons have disjoint interiors
  // iff the line of some edge of one weakly separates them.
  bool interiors_overlap(const Tri& T, int st, const Tri& U, int su) const {
    auto separates = [&](const Tri& A, int sa, const Tri& B) {
      for (int i = 0; i < 3; ++i) {
        bool all_outside = true;
        for (int j = 0; j < 3 && all_outside; ++j) all_outside = n.orient(A[i], A[(i + 1) % 3], B[j]) * sa <= 0;
        if (all_outside) return true;
      }
      return false;
    };
    return !separates(T, st, U) && !separates(U, su, T);
  }
};

// The uv polygon on corners c (vt indices) is simple: corners at distinct
// points, adjacent edges not folding back, other edges disjoint. O(k^2).
bool simple_polygon(const Geometry& g, const std::vector<std::uint32_t>& c) {
  const std::size_t k = c.size();
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j)
      if (c[i] == c[j] || g.equal(c[i], c[j])) return false;
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j) {
      const std::uint32_t a = c[i], b = c[(i + 1) % k], p = c[j], q = c[(j + 1) % k];
      if (j == i + 1) {
        if (g.overlap_from(b, a, q)) return false;
      } else if (i == 0 && j == k - 1) {
        if (g.overlap_from(a, b, p)) return false;
      } else if (g.segments_meet(a, b, p, q)) {
        return false;
      }
    }
  return true;
}

// Orientation of a simple polygon: the turn at its lexicographically
// smallest corner, which is strictly convex.
int polygon_orientation(const Geometry& g, const std::vector<std::uint32_t>& c) {
  const std::size_t k = c.size();
  std::size_t m = 0;
  for (std::size_t i = 1; i < k; ++i) {
    int dx = g.n.cmp_x(c[i], c[m]);
    if (dx < 0 || (dx == 0 && g.n.cmp_y(c[i], c[m]) < 0)) m = i;
  }
  return g.n.orient(c[(m + k - 1) % k], c[m], c[(m + 1) % k]);
}

// Ear clipping of a simple polygon of orientation `sign`: an ear is a
// corner turning with the polygon (strictly) whose closed triangle holds no
// other remaining corner; its diagonal is then interior, and every simple
// polygon has one (Meisters' two-ears theorem, which holds with collinear
// corners). Emits positions into c, in the polygon's orientation.
bool ear_clip(const Geometry& g, const std::vector<std::uint32_t>& c, int sign,
              std::vector<std::array<std::size_t, 3>>& out) {
  std::vector<std::size_t> r(c.size());
  std::iota(r.begin(), r.end(), std::size_t{0});
  while (r.size() > 3) {
    bool found = false;
    for (std::size_t i = 0; i < r.size() && !found; ++i) {
      const std::size_t p = r[(i + r.size() - 1) % r.size()], v = r[i], q = r[(i + 1) % r.size()];
      if (g.n.orient(c[p], c[v], c[q]) != sign) continue;
      bool empty = true;
      for (std::size_t w : r)
        if (w != p && w != v && w != q && g.in_closed_triangle({c[p], c[v], c[q]}, c[w])) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({p, v, q});
      r.erase(r.begin() + static_cast<std::ptrdiff_t>(i));
      found = true;
    }
    if (!found) return false;
  }
  out.push_back({r[0], r[1], r[2]});
  return true;
}

// Area of the intersection of two triangles given counter-clockwise, in
// doubles (Sutherland-Hodgman): for reports only, never for a decision.
double overlap_area(std::array<std::array<double, 2>, 3> a, std::array<std::array<double, 2>, 3> b) {
  std::vector<std::array<double, 2>> poly(b.begin(), b.end()), next;
  for (int i = 0; i < 3 && !poly.empty(); ++i) {
    const auto &p = a[i], &q = a[(i + 1) % 3];
    auto side = [&](const std::array<double, 2>& x) {
      return (q[0] - p[0]) * (x[1] - p[1]) - (q[1] - p[1]) * (x[0] - p[0]);
    };
    next.clear();
    for (std::size_t j = 0; j < poly.size(); ++j) {
      const auto &s = poly[j], &e = poly[(j + 1) % poly.size()];
      const double ss = side(s), se = side(e);
      if (ss >= 0) next.push_back(s);
      if ((ss >= 0) != (se >= 0)) {
        const double t = ss / (ss - se);
        next.push_back({s[0] + t * (e[0] - s[0]), s[1] + t * (e[1] - s[1])});
      }
    }
    poly.swap(next);
  }
  double area = 0;
  for (std::size_t j = 0; j < poly.size(); ++j) {
    const auto &s = poly[j], &e = poly[(j + 1) % poly.size()];
    area += s[0] * e[1] - e[0] * s[1];
  }
  return std::max(0.0, area / 2);
}

// One certify_uv_map call, as its phases: the polygons split into
// triangles, the shared-uv conflicts, the charts over uv edges and their
// topology, the faces at fault, the pairs of polygons whose closed images
// meet, each chart's boundary simplicity. Each phase reads what the ones
// before it left in the members.
class UvMapCertifier {
 public:
  UvMapCertifier(const UvMap& m, const ExactPoints& nums, const std::vector<std::array<double, 2>>& box_uv, bool widen,
                 std::size_t pair_cap)
      : m_(m), nums_(nums), geo_{nums}, box_uv_(box_uv), widen_(widen), pair_cap_(pair_cap) {}

  UvMapVerdict run() {
    triangulate();
    count_shared_uv_conflicts();
    index_edges();
    find_charts();
    measure_charts();
    mark_faulty_faces();
    find_pairs_at_fault();
    check_chart_boundaries();
    r_.injective = r_.zero_area == 0 && r_.not_simple_polygons == 0 && r_.overlapping_pairs == 0 &&
                   r_.touching_pairs == 0 && r_.shared_uv_conflicts == 0;
    return std::move(r_);
  }

 private:
  // A use of a uv edge by a triangle; the table of all uses, sorted by
  // edge, holds every edge's uses as one run.
  struct EdgeUse {
    std::uint32_t a, b, f;
  };
  struct PairState {
    bool overlap = false, only_same_point = true;
  };

  void triangulate();
  void count_shared_uv_conflicts();
  void index_edges();
  void find_charts();
  void measure_charts();
  void mark_faulty_faces();
  void find_pairs_at_fault();
  void record_pairs(const std::unordered_map<std::uint64_t, PairState>& pairs,
                    std::map<std::pair<std::uint32_t, std::uint32_t>, ChartOverlap>& chart_pairs);
  void check_chart_boundaries();

  // fn(edge, first use, uses) for every edge, in (a, b) order.
  template <class Fn>
  void for_each_edge(Fn fn) const {
    for (std::size_t i = 0, j; i < uses_.size(); i = j) {
      for (j = i + 1; j < uses_.size() && uses_[j].a == uses_[i].a && uses_[j].b == uses_[i].b; ++j) {
      }
      fn(std::pair<std::uint32_t, std::uint32_t>{uses_[i].a, uses_[i].b}, &uses_[i], j - i);
    }
  }
  Box make_box(const Tri& t, std::size_t info) const;
  // Closed images of triangles f and g meet beyond the hull of their shared
  // corners; `same` decides which corners count as shared.
  template <class Same>
  bool meet(std::uint32_t f, std::uint32_t g, Same same) const;
  std::array<std::array<double, 2>, 3> ccw(std::uint32_t f) const {
    const auto& TU = r_.triangle_uv;
    std::array<std::array<double, 2>, 3> t{box_uv_[TU[f][0]], box_uv_[TU[f][1]], box_uv_[TU[f][2]]};
    if (sign_[f] < 0) std::swap(t[1], t[2]);
    return t;
  }

  const UvMap& m_;
  const ExactPoints& nums_;
  Geometry geo_;
  const std::vector<std::array<double, 2>>& box_uv_;
  const bool widen_;
  const std::size_t pair_cap_;
  UvMapVerdict r_;
  std::vector<char> polygon_bad_;          // per polygon
  std::vector<int> sign_;                  // per triangle: its orientation
  std::vector<EdgeUse> uses_;              // sorted by edge
  std::vector<std::uint32_t> chart_of_tri_;
  std::vector<long> positive_, negative_;  // per chart: its triangles of each orientation
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> boundary_of_;  // per chart: its boundary edges
};

// The polygons as triangles: simple uv polygons by ear clipping on the
// exact uv, others by a fan (and marked bad); each triangle's orientation.
void UvMapCertifier::triangulate() {
  UvMapVerdict& r = r_;
  const UvMap& m = m_;
  const Geometry& geo = geo_;
  const std::size_t P = m.polygon_count();
  std::vector<char>& polygon_bad = polygon_bad_;
  polygon_bad.assign(P, 0);
  std::vector<std::uint32_t> cvt, cv;
  std::vector<std::array<std::size_t, 3>> ears;
  for (std::size_t p = 0; p < P; ++p) {
    const std::size_t b = m.polygon_offsets[p], k = m.polygon_size(p);
    if (k > kMaxPolygonCorners)
      throw Unsupported(m.source + ":" + std::to_string(m.polygon_line[p]) + ": face " + std::to_string(p) + " has " +
                            std::to_string(k) + " corners; certify splits polygons of up to " +
                            std::to_string(kMaxPolygonCorners),
                        Location{m.source, m.polygon_line[p], static_cast<std::int64_t>(p), -1});
    cvt.assign(m.corner_vt.begin() + b, m.corner_vt.begin() + b + k);
    cv.assign(m.corner_v.begin() + b, m.corner_v.begin() + b + k);
    ears.clear();
    if (k == 3) {
      ears.push_back({0, 1, 2});
    } else if (simple_polygon(geo, cvt)) {
      if (!ear_clip(geo, cvt, polygon_orientation(geo, cvt), ears))
        throw InternalError("certify_uv_map: no ear in the simple polygon of face " + std::to_string(p));
    } else {
      ++r.not_simple_polygons;
      polygon_bad[p] = 1;
      for (std::size_t i = 1; i + 1 < k; ++i) ears.push_back({0, i, i + 1});
    }
    for (const auto& e : ears) {
      r.triangle_uv.push_back({cvt[e[0]], cvt[e[1]], cvt[e[2]]});
      r.triangle_v.push_back({cv[e[0]], cv[e[1]], cv[e[2]]});
      r.triangle_polygon.push_back(static_cast<std::uint32_t>(p));
    }
  }
  const auto& TU = r.triangle_uv;
  sign_.resize(TU.size());
  for (std::size_t f = 0; f < TU.size(); ++f) sign_[f] = nums_.orient(TU[f][0], TU[f][1], TU[f][2]);
}

// vt used with two different v, counted once per vt.
void UvMapCertifier::count_shared_uv_conflicts() {
  const auto& TU = r_.triangle_uv;
  const auto& TV = r_.triangle_v;
  std::vector<std::uint32_t> v_of(m_.uv.size(), UINT32_MAX);
  std::vector<char> conflict(m_.uv.size(), 0);
  for (std::size_t f = 0; f < TU.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      auto t = TU[f][k], v = TV[f][k];
      if (v_of[t] == UINT32_MAX) v_of[t] = v;
      else if (v_of[t] != v && !conflict[t]) conflict[t] = 1, ++r_.shared_uv_conflicts;
    }
}

// Every uv edge's uses (its triangles, in triangle order), as runs of one
// sorted table: 12 bytes a use where a map of vectors took about 30 times
// that (3M edges of one-triangle charts: 0.3 GB).
void UvMapCertifier::index_edges() {
  const auto& TU = r_.triangle_uv;
  const std::size_t F = TU.size();
  uses_.reserve(3 * F);
  for (std::uint32_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const auto a = TU[f][k], b = TU[f][(k + 1) % 3];
      uses_.push_back({std::min(a, b), std::max(a, b), f});
    }
  std::stable_sort(uses_.begin(), uses_.end(),
                   [](const EdgeUse& x, const EdgeUse& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
}

// Charts: triangles joined across uv edges, numbered in the order of their
// first triangle; per chart its faces, orientations, area and uv vertices.
void UvMapCertifier::find_charts() {
  UvMapVerdict& r = r_;
  const auto& TU = r.triangle_uv;
  const std::size_t F = TU.size(), P = m_.polygon_count();
  UnionFind joined(F);
  for_each_edge([&](auto, const EdgeUse* u, std::size_t n) {
    for (std::size_t i = 1; i < n; ++i) joined.unite(u[i].f, u[0].f);
  });
  std::vector<std::uint32_t> chart_of_root(F, UINT32_MAX);
  chart_of_tri_.resize(F);
  std::uint32_t charts = 0;
  for (std::uint32_t f = 0; f < F; ++f) {
    std::uint32_t& id = chart_of_root[joined.find(f)];
    if (id == UINT32_MAX) id = charts++;
    chart_of_tri_[f] = id;
  }
  r.chart_of_face.assign(P, 0);
  for (std::uint32_t f = 0; f < F; ++f) r.chart_of_face[r.triangle_polygon[f]] = chart_of_tri_[f];
  r.charts.resize(charts);
}

// Per chart: orientation, flipped and zero-area triangles, uv area, Euler
// characteristic, boundary loops, whether it is a disc.
void UvMapCertifier::measure_charts() {
  UvMapVerdict& r = r_;
  const auto& TU = r.triangle_uv;
  const std::size_t F = TU.size(), P = m_.polygon_count();
  positive_.assign(r.charts.size(), 0);
  negative_.assign(r.charts.size(), 0);
  std::vector<std::vector<std::uint32_t>> chart_vts(r.charts.size());
  for (std::size_t p = 0; p < P; ++p) ++r.charts[r.chart_of_face[p]].faces;
  for (std::uint32_t f = 0; f < F; ++f) {
    auto c = chart_of_tri_[f];
    if (sign_[f] > 0) ++positive_[c];
    else if (sign_[f] < 0) ++negative_[c];
    else ++r.charts[c].zero_area;
    const auto &a = box_uv_[TU[f][0]], &b = box_uv_[TU[f][1]], &d = box_uv_[TU[f][2]];
    r.charts[c].area += std::fabs((b[0] - a[0]) * (d[1] - a[1]) - (d[0] - a[0]) * (b[1] - a[1])) / 2;
    for (auto t : TU[f]) chart_vts[c].push_back(t);
  }
  std::vector<long> edges_of(r.charts.size(), 0);
  boundary_of_.assign(r.charts.size(), {});
  std::vector<char> nonmanifold(r.charts.size(), 0);
  for_each_edge([&](const std::pair<std::uint32_t, std::uint32_t>& e, const EdgeUse* u, std::size_t n) {
    auto c = chart_of_tri_[u[0].f];
    ++edges_of[c];
    if (n > 2) nonmanifold[c] = 1;
    if (n == 1) boundary_of_[c].push_back(e);
  });
  for (std::size_t c = 0; c < r.charts.size(); ++c) {
    auto& ch = r.charts[c];
    auto& vts = chart_vts[c];
    std::sort(vts.begin(), vts.end());
    vts.erase(std::unique(vts.begin(), vts.end()), vts.end());
    ch.uv_vertices = vts.size();
    ch.counter_clockwise = positive_[c] >= negative_[c];
    ch.flipped = static_cast<std::size_t>(ch.counter_clockwise ? negative_[c] : positive_[c]);
    // Diagonals add as many edges as triangles: the polygons' V - E + F.
    long triangles = positive_[c] + negative_[c] + static_cast<long>(ch.zero_area);
    ch.euler_characteristic = static_cast<long>(vts.size()) - edges_of[c] + triangles;
    // Boundary loops: components of the boundary edges' graph (its vertices
    // are sparse among the vt: a map, not a dense forest).
    std::map<std::uint32_t, std::uint32_t> up;
    auto f2 = [&](std::uint32_t x) {
      up.try_emplace(x, x);
      while (up[x] != x) x = up[x] = up[up[x]];
      return x;
    };
    std::map<std::uint32_t, int> degree;
    for (auto [a, b] : boundary_of_[c]) {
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
    ch.boundary_simple = true;  // refined by check_chart_boundaries
    r.zero_area += ch.zero_area;
    r.flipped += ch.flipped;
  }
}

// Faces at fault on their own: not simple, or with a triangle of zero area
// or against its chart's orientation.
void UvMapCertifier::mark_faulty_faces() {
  UvMapVerdict& r = r_;
  const std::size_t F = r.triangle_uv.size(), P = m_.polygon_count();
  for (std::uint32_t f = 0; f < F; ++f) {
    const auto& ch = r.charts[chart_of_tri_[f]];
    if (sign_[f] == 0 || (sign_[f] > 0) != ch.counter_clockwise) polygon_bad_[r.triangle_polygon[f]] = 1;
  }
  r.face_faults.assign(P, 0);
  for (std::uint32_t p = 0; p < P; ++p)
    if (polygon_bad_[p]) {
      r.face_faults[p] |= UvMapVerdict::kFaceBad;
      if (r.bad_faces.size() < 64) r.bad_faces.push_back(p);
    }
}

// A triangle's uv box, widened by two ulps when the box coordinates only
// approximate the exact ones.
Box UvMapCertifier::make_box(const Tri& t, std::size_t info) const {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (auto v : t)
    for (int k = 0; k < 2; ++k) {
      double x = box_uv_[v][k];
      double a = x, b = x;
      for (int w = 0; widen_ && w < 2; ++w) {
        a = std::nextafter(a, -INFINITY);
        b = std::nextafter(b, INFINITY);
      }
      lo[k] = std::min(lo[k], a);
      hi[k] = std::max(hi[k], b);
    }
  return Box(lo, hi, info);
}

template <class Same>
bool UvMapCertifier::meet(std::uint32_t f, std::uint32_t g, Same same) const {
  const auto& TU = r_.triangle_uv;
  const auto& TV = r_.triangle_v;
  const Geometry& geo = geo_;
  const auto &T = TU[f], &U = TU[g];
  std::array<int, 3> shared{-1, -1, -1};  // shared[i] = corner of U equal to corner i of T, or -1
  std::array<char, 3> u_shared{0, 0, 0};
  int count = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (shared[i] < 0 && !u_shared[j] && same(TV[f][i], TV[g][j]) && (T[i] == U[j] || geo.equal(T[i], U[j]))) {
        shared[i] = j;
        u_shared[j] = 1;
        ++count;
      }
  if (count == 3) return true;  // one triangle drawn twice
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      int i2 = (i + 1) % 3, j2 = (j + 1) % 3;
      bool s_ii = shared[i] == j || shared[i] == j2, s_i2 = shared[i2] == j || shared[i2] == j2;
      if (s_ii && s_i2) continue;  // the shared edge itself
      if (s_ii || s_i2) {
        // one common end: they may meet only there
        int ti = s_ii ? i : i2, to = s_ii ? i2 : i;
        int uj = shared[ti], uo = uj == j ? j2 : j;
        if (geo.overlap_from(T[ti], T[to], U[uo])) return true;
        continue;
      }
      if (geo.segments_meet(T[i], T[i2], U[j], U[j2])) return true;
    }
  for (int i = 0; i < 3; ++i)
    if (shared[i] < 0 && geo.in_closed_triangle(U, T[i])) return true;
  for (int j = 0; j < 3; ++j)
    if (!u_shared[j] && geo.in_closed_triangle(T, U[j])) return true;
  return false;
}

// Pairs of triangles of different polygons whose closed images meet beyond
// their shared corners: overlapping (interiors meet) or touching.
// Output-sensitive: the search ends once pair_cap polygon pairs are at
// fault (the verdict needs one; the counts are then lower bounds).
void UvMapCertifier::find_pairs_at_fault() {
  UvMapVerdict& r = r_;
  const auto& TU = r.triangle_uv;
  const std::size_t F = TU.size();
  std::vector<Box> boxes;
  boxes.reserve(F);
  for (std::size_t f = 0; f < F; ++f)
    if (sign_[f] != 0) boxes.push_back(make_box(TU[f], f));
  auto same_v = [](std::uint32_t a, std::uint32_t b) { return a == b; };
  auto same_point = [&](std::uint32_t a, std::uint32_t b) { return a == b || m_.positions[a] == m_.positions[b]; };
  std::unordered_map<std::uint64_t, PairState> pairs;
  std::map<std::pair<std::uint32_t, std::uint32_t>, ChartOverlap> chart_pairs;
  try {
    CGAL::box_self_intersection_d(
        boxes.begin(), boxes.end(),
        [&](const Box& bx, const Box& by) {
          auto f = static_cast<std::uint32_t>(bx.info()), g = static_cast<std::uint32_t>(by.info());
          const std::uint32_t pf = r.triangle_polygon[f], pg = r.triangle_polygon[g];
          if (pf == pg) return;  // triangles of one polygon: split along interior diagonals, or the polygon is bad
          if (!meet(f, g, same_v)) return;
          const bool overlap = geo_.interiors_overlap(TU[f], sign_[f], TU[g], sign_[g]);
          const std::uint64_t key = (std::uint64_t{std::min(pf, pg)} << 32) | std::max(pf, pg);
          if (pairs.size() >= pair_cap_ && !pairs.count(key)) {
            r.pairs_capped = true;
            throw SearchDone{};
          }
          PairState& st = pairs[key];
          if (overlap) {
            st.overlap = true;
            std::uint32_t ca = r.chart_of_face[pf], cb = r.chart_of_face[pg];
            if (ca > cb) std::swap(ca, cb);
            ChartOverlap& co = chart_pairs[{ca, cb}];
            co.a = ca, co.b = cb;
            co.area += overlap_area(ccw(f), ccw(g));
          } else if (st.only_same_point && meet(f, g, same_point)) {
            st.only_same_point = false;
          }
        },
        std::ptrdiff_t(1), CGAL::Box_intersection_d::CLOSED);
  } catch (const SearchDone&) {
  }
  record_pairs(pairs, chart_pairs);
}

// The pairs found, in key order: the faces' fault bits, the counts, the
// witnesses, and the charts that overlap or touch.
void UvMapCertifier::record_pairs(const std::unordered_map<std::uint64_t, PairState>& pairs,
                                  std::map<std::pair<std::uint32_t, std::uint32_t>, ChartOverlap>& chart_pairs) {
  UvMapVerdict& r = r_;
  std::vector<std::pair<std::uint64_t, PairState>> sorted(pairs.begin(), pairs.end());
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::set<std::pair<std::uint32_t, std::uint32_t>> touching_charts;
  for (const auto& [key, st] : sorted) {
    const auto a = static_cast<std::uint32_t>(key >> 32), b = static_cast<std::uint32_t>(key & 0xffffffffu);
    std::uint32_t ca = r.chart_of_face[a], cb = r.chart_of_face[b];
    if (ca > cb) std::swap(ca, cb);
    const std::uint8_t bit = st.overlap ? UvMapVerdict::kFaceOverlaps : UvMapVerdict::kFaceTouches;
    r.face_faults[a] |= bit;
    r.face_faults[b] |= bit;
    if (st.overlap) {
      ++r.overlapping_pairs;
      ++chart_pairs[{ca, cb}].face_pairs;
      if (r.overlap_witnesses.size() < 32) r.overlap_witnesses.push_back({a, b});
    } else {
      ++r.touching_pairs;
      r.touching_same_point_pairs += st.only_same_point;
      if (ca != cb) touching_charts.insert({ca, cb});
      if (r.touch_witnesses.size() < 32) r.touch_witnesses.push_back({a, b});
    }
  }
  for (const auto& [key, co] : chart_pairs) {
    r.chart_overlaps.push_back(co);
    if (key.first != key.second) ++r.overlapping_chart_pairs;
  }
  for (const auto& key : touching_charts) r.touching_chart_pairs += !chart_pairs.count(key);
  std::stable_sort(r.chart_overlaps.begin(), r.chart_overlaps.end(),
                   [](const ChartOverlap& x, const ChartOverlap& y) { return x.area > y.area; });
}

// Boundary simplicity per chart: boundary edges meeting other than at ends.
void UvMapCertifier::check_chart_boundaries() {
  UvMapVerdict& r = r_;
  const Geometry& geo = geo_;
  std::vector<std::array<std::uint32_t, 3>> segs;  // a, b, chart
  for (std::size_t c = 0; c < r.charts.size(); ++c)
    for (auto [a, b] : boundary_of_[c]) segs.push_back({a, b, static_cast<std::uint32_t>(c)});
  std::vector<ChartBox> sb;
  sb.reserve(segs.size());
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Box b = make_box({segs[i][0], segs[i][1], segs[i][1]}, i);
    const double c = static_cast<double>(segs[i][2]);
    double lo[3] = {b.min_coord(0), b.min_coord(1), c}, hi[3] = {b.max_coord(0), b.max_coord(1), c};
    sb.push_back(ChartBox(lo, hi, i));
  }
  CGAL::box_self_intersection_d(
      sb.begin(), sb.end(),
      [&](const ChartBox& x, const ChartBox& y) {
        const auto &s = segs[x.info()], &t = segs[y.info()];
        if (s[2] != t[2] || !r.charts[s[2]].boundary_simple) return;  // another chart's, or already decided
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

}  // namespace

UvMapVerdict certify_uv_map(const UvMap& m, std::size_t pair_cap) {
  if (pair_cap == 0) throw InternalError("certify_uv_map: the pair cap must be at least 1");
  for (std::size_t i = 0; i < m.uv.size(); ++i)
    if (!std::isfinite(m.uv[i][0]) || !std::isfinite(m.uv[i][1])) {
      const std::int64_t line = i < m.uv_line.size() ? m.uv_line[i] : -1;
      throw NonFinite(m.source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": texture coordinate " +
                          std::to_string(i + 1) + " (vt) is not finite",
                      Location{m.source, line, -1, static_cast<std::int64_t>(i)});
    }
  if (!m.exact_uv.empty()) {
    if (m.exact_uv.size() != m.uv.size()) throw InternalError("certify_uv_map: exact and double uv differ in size");
    // Boxes from the dyadics themselves (within an ulp), widened by two.
    std::vector<std::array<double, 2>> approx(m.exact_uv.size());
    for (std::size_t i = 0; i < approx.size(); ++i)
      approx[i] = {dyadic_approx(m.exact_uv[i][0]), dyadic_approx(m.exact_uv[i][1])};
    UvMapVerdict v = UvMapCertifier(m, ExactPoints(m.exact_uv), approx, true, pair_cap).run();
    v.arithmetic = "dyadic (exact side file)";
    return v;
  }
  UvMapVerdict v = UvMapCertifier(m, ExactPoints(m.uv), m.uv, false, pair_cap).run();
  v.arithmetic = "double";
  return v;
}

}  // namespace cutfold
