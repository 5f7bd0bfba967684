// overlay_drawings (triangle pairs clipped exactly) and common_refinement.
//
// Glossary:
//   qa, qb     the drawings' coordinates as exact rationals
//   grid       B's triangles bucketed by bounding box (FaceGrid)
//   stamp[f]   the A triangle that last listed B triangle f as a candidate
//   polygon    a convex polygon as exact points, counter-clockwise
#include "cutfold/overlay/overlay.hpp"

#include <algorithm>
#include <chrono>
#include <map>

#include "cutfold/error.hpp"
#include "cutfold/locate/locate.hpp"

namespace cutfold {
namespace {

using Point = std::array<mpq_class, 2>;

mpq_class orient(const Point& a, const Point& b, const Point& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// The polygon clipped to the closed half-plane left of the line a -> b
// (Sutherland-Hodgman, exact).
std::vector<Point> clip(const std::vector<Point>& poly, const Point& a, const Point& b) {
  std::vector<Point> out;
  const std::size_t n = poly.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& p = poly[i];
    const Point& q = poly[(i + 1) % n];
    const mpq_class op = orient(a, b, p), oq = orient(a, b, q);
    if (sgn(op) >= 0) out.push_back(p);
    if ((sgn(op) > 0 && sgn(oq) < 0) || (sgn(op) < 0 && sgn(oq) > 0)) {
      const mpq_class t = op / (op - oq);
      out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
    }
  }
  return out;
}

// Drops repeated points and corners where the boundary goes straight on;
// what remains of a positive convex polygon has every turn positive.
std::vector<Point> simplify(std::vector<Point> poly) {
  bool changed = true;
  while (changed && poly.size() >= 3) {
    changed = false;
    for (std::size_t i = 0; i < poly.size() && poly.size() >= 3; ++i) {
      const std::size_t n = poly.size();
      const Point& prev = poly[(i + n - 1) % n];
      const Point& next = poly[(i + 1) % n];
      if (poly[i] == next || sgn(orient(prev, poly[i], next)) == 0) {
        poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
        break;
      }
    }
  }
  if (poly.size() < 3) poly.clear();
  return poly;
}

std::size_t bits(const mpq_class& x) {
  return std::max(mpz_sizeinbase(x.get_num_mpz_t(), 2), mpz_sizeinbase(x.get_den_mpz_t(), 2));
}

}  // namespace

Overlay overlay_drawings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db) {
  const auto t0 = std::chrono::steady_clock::now();
  if (da.uv.size() != a.vertex_count() || db.uv.size() != b.vertex_count())
    throw InternalError("overlay_drawings: a drawing does not match its disc");
  const std::vector<Point> qa = exact_drawing_points(da), qb = exact_drawing_points(db);
  const FaceGrid grid(b, db.uv, 1e-9);
  const auto& ta = a.triangles();
  const auto& tb = b.triangles();
  std::vector<std::uint32_t> stamp(tb.size(), UINT32_MAX);
  Overlay out;
  std::map<Point, std::uint32_t> index;  // exact point -> Overlay::points
  auto point_id = [&](const Point& p) {
    auto [it, fresh] = index.emplace(p, static_cast<std::uint32_t>(out.points.size()));
    if (fresh) {
      out.points.push_back(p);
      out.max_bits = std::max({out.max_bits, bits(p[0]), bits(p[1])});
    }
    return it->second;
  };
  for (std::uint32_t fa = 0; fa < ta.size(); ++fa) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (auto v : ta[fa])
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], da.uv[v][k]), hi[k] = std::max(hi[k], da.uv[v][k]);
    for (int cy = grid.cell_of(lo[1] - 1e-9); cy <= grid.cell_of(hi[1] + 1e-9); ++cy)
      for (int cx = grid.cell_of(lo[0] - 1e-9); cx <= grid.cell_of(hi[0] + 1e-9); ++cx)
        for (const std::uint32_t* f = grid.begin(cx, cy); f != grid.end(cx, cy); ++f) {
          const std::uint32_t fb = *f;
          if (stamp[fb] == fa) continue;
          stamp[fb] = fa;
          // Bounding boxes (doubles, widened): a pair whose boxes miss by
          // more than the rounding has no common area.
          double blo[2] = {1e300, 1e300}, bhi[2] = {-1e300, -1e300};
          for (auto v : tb[fb])
            for (int k = 0; k < 2; ++k) blo[k] = std::min(blo[k], db.uv[v][k]), bhi[k] = std::max(bhi[k], db.uv[v][k]);
          if (blo[0] > hi[0] + 1e-9 || bhi[0] < lo[0] - 1e-9 || blo[1] > hi[1] + 1e-9 || bhi[1] < lo[1] - 1e-9) continue;
          ++out.candidate_pairs;
          std::vector<Point> poly{qb[tb[fb][0]], qb[tb[fb][1]], qb[tb[fb][2]]};
          for (int k = 0; k < 3 && poly.size() >= 3; ++k) poly = clip(poly, qa[ta[fa][k]], qa[ta[fa][(k + 1) % 3]]);
          poly = simplify(std::move(poly));
          if (poly.empty()) continue;  // they meet in a point or a segment, or not at all
          OverlayFace face;
          face.face_a = fa;
          face.face_b = fb;
          for (const auto& p : poly) face.corners.push_back(point_id(p));
          out.faces.push_back(std::move(face));
        }
  }
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

CommonRefinement common_refinement(const Overlay& o, const Disc& a, const Drawing& da, const Disc& b,
                                   const Drawing& db) {
  const std::vector<Point> qa = exact_drawing_points(da), qb = exact_drawing_points(db);
  CommonRefinement r;
  r.vertices.resize(o.points.size());
  r.on_a.resize(o.points.size());
  r.on_b.resize(o.points.size());
  std::vector<char> done(o.points.size(), 0);
  // Barycentric coordinates of p in triangle t of (disc, q): o_k over the
  // total, o_k the orientation of (corner k+1, corner k+2, p).
  auto bary = [](const std::array<std::uint32_t, 3>& t, const std::vector<Point>& q, const Point& p) {
    std::array<mpq_class, 3> w;
    const mpq_class total = orient(q[t[0]], q[t[1]], q[t[2]]);
    for (int k = 0; k < 3; ++k) w[k] = orient(q[t[(k + 1) % 3]], q[t[(k + 2) % 3]], p) / total;
    return w;
  };
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
    const OverlayFace& face = o.faces[f];
    for (std::size_t k = 1; k + 1 < face.corners.size(); ++k) {
      r.triangles.push_back({face.corners[0], face.corners[k], face.corners[k + 1]});
      r.triangle_face.push_back(f);
    }
    for (auto c : face.corners) {
      if (done[c]) continue;
      done[c] = 1;
      RefinementVertex& v = r.vertices[c];
      v.face_a = face.face_a;
      v.face_b = face.face_b;
      v.bary_a = bary(a.triangles()[face.face_a], qa, o.points[c]);
      v.bary_b = bary(b.triangles()[face.face_b], qb, o.points[c]);
      r.on_a[c] = surface_point(a, face.face_a, v.bary_a);
      r.on_b[c] = surface_point(b, face.face_b, v.bary_b);
    }
  }
  return r;
}

}  // namespace cutfold
