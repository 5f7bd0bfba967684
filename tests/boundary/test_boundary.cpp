#include <gtest/gtest.h>

#include <gmpxx.h>

#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "generated.hpp"

using namespace cutfold;

namespace {

// Chords counted from the definition: an edge with two faces whose ends
// are both boundary vertices.
std::size_t count_chords(const Disc& d) {
  std::set<std::uint32_t> on(d.boundary().begin(), d.boundary().end());
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> faces;
  for (const auto& t : d.triangles())
    for (int k = 0; k < 3; ++k) ++faces[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  std::size_t n = 0;
  for (const auto& [e, c] : faces) n += c == 2 && on.count(e.first) && on.count(e.second);
  return n;
}
}  // namespace

TEST(SplitChords, RemovesEveryChord) {
  for (const auto& c : generated_cases()) {
    SCOPED_TRACE(c.label());
    Disc d = opened_plate(c.options.genus, c.options.resolution, c.options.seed);
    std::size_t before = count_chords(d);
    ChordSplitResult r = split_chords(d);
    EXPECT_EQ(r.chords_split, before);
    EXPECT_EQ(count_chords(r.disc), 0u);
    EXPECT_EQ(r.disc.triangles().size(), d.triangles().size() + 2 * before);
    EXPECT_EQ(r.disc.data().midpoint_of.size(), before);
    // Each midpoint is the midpoint of its edge's two surface points.
    const auto& dd = r.disc.data();
    for (std::size_t i = 0; i < dd.midpoint_of.size(); ++i) {
      const auto& p = dd.points[dd.mesh_vertices + i];
      const auto& a = dd.points[dd.midpoint_of[i][0]];
      const auto& b = dd.points[dd.midpoint_of[i][1]];
      for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(p[k], 0.5 * (a[k] + b[k]));
    }
  }
}

TEST(SplitChords, GenusZeroSlitHasAtLeastFourBoundaryVertices) {
  for (int seed : {3, 4, 5}) {
    Disc d = opened_plate(0, 1, static_cast<std::uint64_t>(seed));
    EXPECT_GE(d.boundary().size(), 4u);
    EXPECT_EQ(d.boundary().size() % 2, 0u);  // a slit is walked twice
  }
}

TEST(PlaceBoundary, SquareCornersAndSides) {
  Disc d = split_chords(opened_plate(2, 1, 0)).disc;
  BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
  const std::array<std::array<double, 2>, 4> corner{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
  for (int k = 0; k < 4; ++k) EXPECT_EQ(p.uv[p.corners[k]], corner[k]);
  // Every point exactly on a side, in counter-clockwise order along it.
  for (std::size_t i = 0; i < p.uv.size(); ++i) {
    auto [u, v] = p.uv[i];
    EXPECT_TRUE(u == 0 || u == 1 || v == 0 || v == 1);
  }
  for (int k = 0; k < 4; ++k) {
    std::size_t a = p.corners[k], b = k == 3 ? p.uv.size() : p.corners[k + 1];
    for (std::size_t i = a + 1; i < b; ++i) {
      const auto &x = p.uv[i - 1], &y = p.uv[i];
      double along = k == 0 ? y[0] - x[0] : k == 1 ? y[1] - x[1] : k == 2 ? x[0] - y[0] : x[1] - y[1];
      EXPECT_GT(along, 0);
    }
  }
}

TEST(PlaceBoundary, CircleIsOnTheCircle) {
  Disc d = split_chords(opened_plate(1, 1, 0)).disc;
  BoundaryPlacement p = place_boundary(d, BoundaryShape::Circle);
  for (const auto& q : p.uv) EXPECT_NEAR((q[0] - 0.5) * (q[0] - 0.5) + (q[1] - 0.5) * (q[1] - 0.5), 0.25, 1e-15);
}

// A fan disc whose boundary has 5000 vertices, 4000 of them packed into a
// 1e-9 long arc. Placing by arc length alone (what place_boundary did)
// rounds many of those to reflex or collinear doubles; the placement must
// be strictly convex, judged exactly.
TEST(PlaceBoundary, CircleStaysStrictlyConvexWithShortEdges) {
  const std::uint32_t n = 5000;
  DiscData d;
  d.points.push_back({0, 0, 0});
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = i < 4000 ? 1e-9 * i / 4000 : 1e-9 + 6.28 * (i - 4000) / 1000.0;
    d.points.push_back({std::cos(a), std::sin(a), 0});
  }
  for (std::uint32_t i = 0; i <= n; ++i) {
    d.surface_vertex.push_back(i);
    d.input_vertex.push_back(i);
  }
  for (std::uint32_t i = 1; i <= n; ++i) {
    d.triangles.push_back({0, i, i % n + 1});
    d.boundary.push_back(i);
  }
  d.mesh_vertices = d.points.size();
  Disc disc = Disc::make(std::move(d), "test");
  BoundaryPlacement p = place_boundary(disc, BoundaryShape::Circle);
  EXPECT_TRUE(strictly_convex_circle_placement(p.uv));
  // Independently of that check: every turn strictly left, with rationals.
  std::size_t not_left = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto &a = p.uv[(i + n - 1) % n], &b = p.uv[i], &c = p.uv[(i + 1) % n];
    mpq_class det = (mpq_class(b[0]) - a[0]) * (mpq_class(c[1]) - a[1]) - (mpq_class(c[0]) - a[0]) * (mpq_class(b[1]) - a[1]);
    not_left += sgn(det) <= 0;
  }
  EXPECT_EQ(not_left, 0u);
  // Arc length alone, as before: not convex in doubles.
  std::vector<std::array<double, 2>> old(n);
  const auto& B = disc.boundary();
  std::vector<double> s(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto &P = disc.data().points[disc.data().surface_vertex[B[i]]], &Q = disc.data().points[disc.data().surface_vertex[B[(i + 1) % n]]];
    s[i + 1] = s[i] + std::max(std::hypot(P[0] - Q[0], P[1] - Q[1]), 1e-9 * 6.28 / n);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * s[i] / s[n];
    old[i] = {0.5 + 0.5 * std::cos(a), 0.5 + 0.5 * std::sin(a)};
  }
  EXPECT_FALSE(strictly_convex_circle_placement(old)) << "the test input no longer shows the old fault";
}
