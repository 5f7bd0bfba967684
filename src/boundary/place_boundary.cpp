#include "cutfold/boundary/place_boundary.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cutfold/error.hpp"
#include "cutfold/exact/exact_points.hpp"

namespace cutfold {

const NameTable<BoundaryShape>& boundary_shape_names() {
  static const NameTable<BoundaryShape> table{{BoundaryShape::Square, "square"}, {BoundaryShape::Circle, "circle"}};
  return table;
}

const char* shape_name(BoundaryShape s) {
  switch (s) {
    case BoundaryShape::Square: return "square";
    case BoundaryShape::Circle: return "circle";
  }
  return "square";
}

BoundaryArcLength boundary_arc_length(const Disc& disc) {
  const auto& d = disc.data();
  const auto& B = d.boundary;
  const std::size_t n = B.size();
  BoundaryArcLength a;
  a.edge.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = d.points[d.surface_vertex[B[i]]];
    const auto& q = d.points[d.surface_vertex[B[(i + 1) % n]]];
    a.edge[i] = std::sqrt((p[0] - q[0]) * (p[0] - q[0]) + (p[1] - q[1]) * (p[1] - q[1]) + (p[2] - q[2]) * (p[2] - q[2]));
    a.total += a.edge[i];
  }
  a.floor = a.total > 0 ? 1e-9 * a.total / static_cast<double>(n) : 1.0;
  a.s.assign(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) a.s[i + 1] = a.s[i] + std::max(a.edge[i], a.floor);
  return a;
}

BoundaryPlacement place_boundary(const Disc& disc, BoundaryShape shape, const std::array<std::size_t, 4>* corners) {
  const auto& d = disc.data();
  const auto& B = d.boundary;
  const std::size_t n = B.size();
  BoundaryPlacement out;
  out.shape = shape;
  if (shape == BoundaryShape::Square && n < 4)
    throw Unsupported("place_boundary: a square needs a boundary of at least 4 vertices, found " + std::to_string(n));

  // Arc length: s[i] is the length from B[0] to B[i]; s[n] the whole loop.
  const BoundaryArcLength arc_length = boundary_arc_length(disc);
  const std::vector<double>& len = arc_length.edge;
  const std::vector<double>& s = arc_length.s;
  const double total = arc_length.total, floor_len = arc_length.floor;
  const double L = s[n];
  out.uv.resize(n);

  if (shape == BoundaryShape::Circle) {
    // Angle steps proportional to arc length, but none below kMinStep: the
    // rounded points are then strictly convex (proofs/tutte_floater.md,
    // "The circle in doubles"), which is checked exactly below.
    constexpr double kMinStep = 1e-6;
    if (static_cast<double>(n) * kMinStep >= std::numbers::pi)
      throw Unsupported("place_boundary: a circle in doubles holds at most " +
                        std::to_string(static_cast<long>(std::numbers::pi / kMinStep)) +
                        " boundary vertices strictly convex, found " + std::to_string(n) + "; use the square");
    const double f = kMinStep * total / (2 * std::numbers::pi - static_cast<double>(n) * kMinStep);
    std::vector<double> a(n + 1, 0.0);
    for (std::size_t i = 0; i < n; ++i) a[i + 1] = a[i] + std::max({len[i], f, floor_len});
    for (std::size_t i = 0; i < n; ++i) {
      double t = 2 * std::numbers::pi * a[i] / a[n];
      out.uv[i] = {0.5 + 0.5 * std::cos(t), 0.5 + 0.5 * std::sin(t)};
    }
    if (!strictly_convex_circle_placement(out.uv))
      throw InternalError("place_boundary: the rounded circle points are not strictly convex (" +
                          std::to_string(n) + " vertices)");
    return out;
  }

  // Corners: the given ones, or nearest the quarter points, strictly
  // increasing, room left for the corners still to come.
  std::array<std::size_t, 5> c{0, 0, 0, 0, n};
  if (corners) {
    for (std::size_t k = 0; k < 4; ++k) {
      c[k] = (*corners)[k];
      if (c[k] >= n || (k > 0 && c[k] <= c[k - 1]))
        throw InternalError("place_boundary: the given corners are not increasing positions of the boundary");
    }
    c[4] = c[0] + n;
  } else {
    for (std::size_t k = 1; k < 4; ++k) {
      double target = L * k / 4.0;
      auto it = std::lower_bound(s.begin(), s.begin() + n, target);
      std::size_t j = static_cast<std::size_t>(it - s.begin());
      if (j > 0 && (j == n || target - s[j - 1] <= s[j] - target)) --j;
      j = std::clamp(j, c[k - 1] + 1, n - (4 - k));
      c[k] = j;
    }
  }
  for (std::size_t k = 0; k < 4; ++k) out.corners[k] = c[k];
  // Arc length of position q, counted on past n for the side that wraps.
  auto arc = [&](std::size_t q) { return q < n ? s[q] : s[q - n] + L; };
  static const double corner_uv[5][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0, 0}};
  for (std::size_t k = 0; k < 4; ++k) {
    const double s0 = arc(c[k]), s1 = arc(c[k + 1]);
    for (std::size_t q = c[k]; q < c[k + 1]; ++q) {
      const double t = (arc(q) - s0) / (s1 - s0);
      out.uv[q % n] = {corner_uv[k][0] + t * (corner_uv[k + 1][0] - corner_uv[k][0]),
                       corner_uv[k][1] + t * (corner_uv[k + 1][1] - corner_uv[k][1])};
    }
    out.uv[c[k]] = {corner_uv[k][0], corner_uv[k][1]};
  }
  return out;
}

bool strictly_convex_circle_placement(const std::vector<std::array<double, 2>>& uv) {
  const std::size_t n = uv.size();
  if (n < 3) return false;
  std::vector<std::array<double, 2>> p = uv;
  p.push_back({0.5, 0.5});
  const ExactPoints e(p);
  const auto c = static_cast<std::uint32_t>(n);
  std::size_t crossings = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = static_cast<std::uint32_t>((i + n - 1) % n), b = static_cast<std::uint32_t>(i),
               d = static_cast<std::uint32_t>((i + 1) % n);
    if (e.orient(a, b, d) <= 0 || e.orient(c, b, d) <= 0) return false;
    // Each step turns counter-clockwise about the centre by less than pi;
    // count the steps that cross the ray to the right of it upwards.
    crossings += p[b][1] < 0.5 && p[d][1] >= 0.5;
  }
  return crossings == 1;
}

std::vector<int> square_sides(const BoundaryPlacement& p) {
  const std::size_t n = p.uv.size();
  std::vector<int> side(n, -1);
  if (p.shape != BoundaryShape::Square || n == 0) return side;
  for (int k = 0; k < 4; ++k)
    for (std::size_t i = (p.corners[k] + 1) % n; i != p.corners[(k + 1) % 4]; i = (i + 1) % n) side[i] = k;
  return side;
}

}  // namespace cutfold
