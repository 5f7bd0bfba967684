#include "cutfold/certify/certify.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = K::Point_2;
using S2 = K::Segment_2;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
}  // namespace

Certificate certify_drawing(const Disc& disc, const Drawing& drawing) {
  const auto& d = disc.data();
  if (drawing.uv.size() != disc.vertex_count())
    throw InternalError("certify_drawing: the drawing has " + std::to_string(drawing.uv.size()) +
                        " positions for a disc of " + std::to_string(disc.vertex_count()) + " vertices");
  Certificate c;
  c.arithmetic = drawing.arithmetic;
  c.predicate = "CGAL Epick orientation (interval filter, exact fallback)";
  auto pt = [&](std::uint32_t v) { return P2(drawing.uv[v][0], drawing.uv[v][1]); };
  for (const auto& uv : drawing.uv)  // a double drawing only; big floats are finite by construction
    if (!std::isfinite(uv[0]) || !std::isfinite(uv[1])) {
      c.boundary_problem = "a coordinate is not finite";
      c.faces_checked = d.triangles.size();
      c.flipped = d.triangles.size();
      return c;
    }

  const bool exact = !drawing.exact_uv.empty();
  if (exact && drawing.exact_uv.size() != disc.vertex_count())
    throw InternalError("certify_drawing: the exact coordinates do not match the disc");
  if (exact) {
    c.predicate = "orient2d on dyadic coordinates in GMP integers (exact)";
    // The boundary of a big-float drawing holds the placement's doubles:
    // they must be the very numbers the double path below checks.
    for (auto v : d.boundary)
      for (int k = 0; k < 2; ++k)
        if (dyadic_compare(drawing.exact_uv[v][k], dyadic_from_double(drawing.uv[v][k])) != 0)
          throw InternalError("certify_drawing: a boundary vertex is not held exactly as a double");
  }
  std::optional<FixedPointSet> fixed;
  if (exact) fixed.emplace(drawing.exact_uv);
  for (std::uint32_t t = 0; t < d.triangles.size(); ++t) {
    const auto& f = d.triangles[t];
    int sign = exact ? fixed->orientation(f[0], f[1], f[2])
                     : static_cast<int>(CGAL::orientation(pt(f[0]), pt(f[1]), pt(f[2])));
    if (sign > 0) {
      ++c.positive;
    } else {
      ++(sign == 0 ? c.zero_area : c.flipped);
      if (c.bad_faces.size() < 16) c.bad_faces.push_back(t);
    }
  }
  c.faces_checked = d.triangles.size();

  // Boundary polygon: simple?
  const auto& B = d.boundary;
  const std::size_t n = B.size();
  c.boundary_vertices = n;
  std::vector<P2> P;
  P.reserve(n);
  for (auto v : B) P.push_back(pt(v));
  bool simple = n >= 3;
  std::string problem = n >= 3 ? "" : "fewer than 3 boundary vertices";
  for (std::size_t i = 0; i < n && simple; ++i) {
    const P2 &p = P[(i + n - 1) % n], &q = P[i], &r = P[(i + 1) % n];
    if (q == r) {
      simple = false;
      problem = "boundary vertices " + std::to_string(i) + " and " + std::to_string((i + 1) % n) + " coincide";
    } else if (CGAL::collinear(p, q, r) && !CGAL::collinear_are_ordered_along_line(p, q, r)) {
      simple = false;
      problem = "boundary edges " + std::to_string((i + n - 1) % n) + " and " + std::to_string(i) +
                " fold back on each other";
    }
  }
  if (simple && n > 3) {
    std::vector<Box> boxes;
    boxes.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const P2 &a = P[i], &b = P[(i + 1) % n];
      double lo[2] = {std::min(a.x(), b.x()), std::min(a.y(), b.y())};
      double hi[2] = {std::max(a.x(), b.x()), std::max(a.y(), b.y())};
      boxes.emplace_back(lo, hi, i);
    }
    // Closed boxes: touching boxes are reported too, so touching edges are tested.
    CGAL::box_self_intersection_d(
        boxes.begin(), boxes.end(),
        [&](const Box& x, const Box& y) {
          if (!simple) return;
          std::size_t i = x.info(), j = y.info();
          if (i > j) std::swap(i, j);
          if (j == i + 1 || (i == 0 && j == n - 1)) return;  // neighbours: checked above
          if (CGAL::do_intersect(S2(P[i], P[(i + 1) % n]), S2(P[j], P[(j + 1) % n]))) {
            simple = false;
            problem = "boundary edges " + std::to_string(i) + " and " + std::to_string(j) + " intersect";
          }
        },
        std::ptrdiff_t(1), CGAL::Box_intersection_d::CLOSED);
  }
  c.boundary_simple = simple;
  c.boundary_problem = problem;
  if (simple) {
    // At the lexicographically smallest vertex a simple polygon is strictly
    // convex, so its turn there gives the orientation.
    std::size_t m = static_cast<std::size_t>(std::min_element(P.begin(), P.end()) - P.begin());
    c.boundary_ccw = CGAL::orientation(P[(m + n - 1) % n], P[m], P[(m + 1) % n]) == CGAL::LEFT_TURN;
    if (!c.boundary_ccw) c.boundary_problem = "the boundary polygon runs clockwise";
  }
  c.bijective = c.zero_area == 0 && c.flipped == 0 && c.boundary_simple && c.boundary_ccw;
  return c;
}

}  // namespace cutfold
