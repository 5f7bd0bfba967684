#include "cutfold/certify/certify.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <optional>

#include "cutfold/certify/straight_line.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using P2 = K::Point_2;
}  // namespace

namespace {
// The first boundary position (index into Disc::boundary()) off the
// placement, or npos.
std::size_t off_placement(const Disc& disc, const Drawing& drawing, const BoundaryPlacement& p) {
  const auto& B = disc.boundary();
  const std::size_t n = B.size();
  if (p.uv.size() != n) return 0;
  if (p.shape != BoundaryShape::Square) {
    for (std::size_t i = 0; i < n; ++i)
      if (drawing.uv[B[i]] != p.uv[i]) return i;
    return std::string::npos;
  }
  const std::vector<int> side = square_sides(p);  // -1: a corner
  for (std::size_t i = 0; i < n; ++i) {
    const auto& uv = drawing.uv[B[i]];
    switch (side[i]) {
      case -1: if (uv != p.uv[i]) return i; break;
      case 0: if (uv[1] != 0.0 || !(uv[0] > 0 && uv[0] < 1)) return i; break;
      case 1: if (uv[0] != 1.0 || !(uv[1] > 0 && uv[1] < 1)) return i; break;
      case 2: if (uv[1] != 1.0 || !(uv[0] > 0 && uv[0] < 1)) return i; break;
      case 3: if (uv[0] != 0.0 || !(uv[1] > 0 && uv[1] < 1)) return i; break;
    }
  }
  return std::string::npos;
}
}  // namespace

namespace {
// Every face's orientation, exactly on the drawing's own numbers (CGAL's
// filtered orient2d for doubles, dyadics in GMP integers for big floats):
// the positive, flipped and zero-area counts and the first bad faces.
void check_faces(const Disc& disc, const Drawing& drawing, Certificate& c) {
  const auto& d = disc.data();
  auto pt = [&](std::uint32_t v) { return P2(drawing.uv[v][0], drawing.uv[v][1]); };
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
}

// The boundary polygon: simple (a plane straight-line drawing of a cycle
// exactly when it is simple), and counter-clockwise.
void check_boundary(const Disc& disc, const Drawing& drawing, Certificate& c) {
  const auto& d = disc.data();
  auto pt = [&](std::uint32_t v) { return P2(drawing.uv[v][0], drawing.uv[v][1]); };
  const auto& B = d.boundary;
  const std::size_t n = B.size();
  c.boundary_vertices = n;
  std::vector<std::array<double, 2>> polygon;
  std::vector<std::array<std::uint32_t, 2>> sides;
  polygon.reserve(n);
  for (std::uint32_t i = 0; i < n; ++i) {
    polygon.push_back(drawing.uv[B[i]]);
    sides.push_back({i, static_cast<std::uint32_t>((i + 1) % n)});
  }
  bool simple = n >= 3;
  std::string problem = n >= 3 ? "" : "fewer than 3 boundary vertices";
  if (simple) {
    // The boundary polygon is a plane straight-line drawing of a cycle
    // exactly when it is simple.
    StraightLineVerdict sl = check_straight_line_drawing(polygon, sides);
    simple = sl.plane;
    if (!simple) problem = "boundary polygon: " + sl.problem;
  }
  c.boundary_simple = simple;
  c.boundary_problem = problem;
  if (simple) {
    std::vector<P2> P;
    P.reserve(n);
    for (auto v : B) P.push_back(pt(v));
    // At the lexicographically smallest vertex a simple polygon is strictly
    // convex, so its turn there gives the orientation.
    std::size_t m = static_cast<std::size_t>(std::min_element(P.begin(), P.end()) - P.begin());
    c.boundary_ccw = CGAL::orientation(P[(m + n - 1) % n], P[m], P[(m + 1) % n]) == CGAL::LEFT_TURN;
    if (!c.boundary_ccw) c.boundary_problem = "the boundary polygon runs clockwise";
  }
}
}  // namespace

Certificate certify_drawing(const Disc& disc, const Drawing& drawing, const BoundaryPlacement* placement) {
  const auto& d = disc.data();
  if (drawing.uv.size() != disc.vertex_count())
    throw InternalError("certify_drawing: the drawing has " + std::to_string(drawing.uv.size()) +
                        " positions for a disc of " + std::to_string(disc.vertex_count()) + " vertices");
  Certificate c;
  c.arithmetic = drawing.arithmetic;
  c.predicate = "CGAL Epick orientation (interval filter, exact fallback)";
  for (const auto& uv : drawing.uv)  // a double drawing only; big floats are finite by construction
    if (!std::isfinite(uv[0]) || !std::isfinite(uv[1])) {
      c.boundary_problem = "a coordinate is not finite";
      c.faces_checked = d.triangles.size();
      c.flipped = d.triangles.size();
      return c;
    }

  check_faces(disc, drawing, c);
  check_boundary(disc, drawing, c);
  c.bijective = c.zero_area == 0 && c.flipped == 0 && c.boundary_simple && c.boundary_ccw;
  if (placement) {
    c.placement_checked = true;
    const std::size_t i = off_placement(disc, drawing, *placement);
    c.boundary_on_placement = i == std::string::npos;
    if (!c.boundary_on_placement) {
      c.bijective = false;
      if (c.boundary_problem.empty())
        c.boundary_problem = "boundary vertex at position " + std::to_string(i) + " is off its place on the " +
                             shape_name(placement->shape);
    }
  }
  return c;
}

}  // namespace cutfold
