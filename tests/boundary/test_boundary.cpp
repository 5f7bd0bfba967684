#include <gtest/gtest.h>

#include <gmpxx.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <random>
#include <map>
#include <numbers>
#include <set>

#include "cutfold/boundary/corners.hpp"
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

// Corners for chords, judged from the placement alone: every chord (counted
// from the definition above) joins two points that share no side of the
// square, so Tutte's drawing keeps it (Floater 2003); otherwise nullopt.
namespace {
bool on_one_side(const std::array<double, 2>& p, const std::array<double, 2>& q) {
  return (p[0] == 0 && q[0] == 0) || (p[0] == 1 && q[0] == 1) || (p[1] == 0 && q[1] == 0) || (p[1] == 1 && q[1] == 1);
}
}  // namespace

TEST(CornersForChords, EveryChordsEndsAreOnDifferentSidesOrNoCornersAreGiven) {
  std::size_t with_chords = 0, placed = 0;
  for (const auto& c : generated_cases()) {
    SCOPED_TRACE(c.label());
    const Disc d = opened_plate(c.options.genus, c.options.resolution, c.options.seed);
    const auto chords = boundary_chords(d);
    EXPECT_EQ(chords.size(), count_chords(d));
    if (chords.empty()) continue;
    ++with_chords;
    const auto corners = corners_avoiding_chords(d, chords);
    if (!corners) continue;
    ++placed;
    const BoundaryPlacement p = place_boundary(d, BoundaryShape::Square, &*corners);
    std::map<std::uint32_t, std::array<double, 2>> uv;
    for (std::size_t i = 0; i < d.boundary().size(); ++i) uv[d.boundary()[i]] = p.uv[i];
    // The corners are the square's, in counter-clockwise order.
    const std::array<std::array<double, 2>, 4> square{{{0, 0}, {1, 0}, {1, 1}, {0, 1}}};
    for (int k = 0; k < 4; ++k) EXPECT_EQ(p.uv[p.corners[k]], square[k]);
    for (const auto& [i, j] : chords)
      EXPECT_FALSE(on_one_side(uv[d.boundary()[i]], uv[d.boundary()[j]]))
          << "chord " << i << "-" << j << " lies along a side";
    // Every boundary point on the square's boundary.
    for (const auto& q : p.uv) EXPECT_TRUE(q[0] == 0 || q[0] == 1 || q[1] == 0 || q[1] == 1);
  }
  EXPECT_GT(with_chords, 0u) << "the generated discs have chords";
  EXPECT_GT(placed, 0u) << "and corners are found for some";
}

TEST(CornersForChords, FiveEarsNeedFiveCornersSoNoneAreGiven) {
  // A fan disc: hub 0 and a ring 1..10, with five ears (1, 2, 3), (3, 4, 5),
  // ... hung outside: each ear's apex must be a corner.
  DiscData d;
  const double pi = std::numbers::pi;
  d.points.push_back({0, 0, 0});
  for (int k = 0; k < 10; ++k) {
    const double r = k % 2 == 0 ? 1.0 : 1.3;  // apexes (even k) stick out
    d.points.push_back({r * std::cos(2 * pi * k / 10), r * std::sin(2 * pi * k / 10), 0});
  }
  // Simpler: ring vertices 1..10; hub triangles (0, 2e+1, 2e+3) and ears (2e+1, 2e+2, 2e+3).
  for (int e = 0; e < 5; ++e) {
    const std::uint32_t a = static_cast<std::uint32_t>(2 * e + 1), m = a + 1,
                        b = static_cast<std::uint32_t>((2 * e + 2) % 10 + 1);
    d.triangles.push_back({0, a, b});
    d.triangles.push_back({a, m, b});
  }
  for (std::uint32_t v = 1; v <= 10; ++v) d.boundary.push_back(v);
  for (std::uint32_t v = 0; v < d.points.size(); ++v) {
    d.surface_vertex.push_back(v);
    d.input_vertex.push_back(v);
  }
  d.mesh_vertices = static_cast<std::uint32_t>(d.points.size());
  const Disc disc = Disc::make(d, "five ears");
  const auto chords = boundary_chords(disc);
  ASSERT_EQ(chords.size(), 5u);
  EXPECT_FALSE(corners_avoiding_chords(disc, chords).has_value());
}

namespace {

// A convex polygon of n vertices (on the unit circle, counter-clockwise)
// triangulated at random: every diagonal is a chord.
Disc triangulated_polygon(std::size_t n, std::mt19937& rng) {
  DiscData d;
  const double pi = std::numbers::pi;
  for (std::size_t k = 0; k < n; ++k) {
    d.points.push_back({std::cos(2 * pi * double(k) / double(n)), std::sin(2 * pi * double(k) / double(n)), 0});
    d.boundary.push_back(static_cast<std::uint32_t>(k));
    d.surface_vertex.push_back(static_cast<std::uint32_t>(k));
    d.input_vertex.push_back(static_cast<std::uint32_t>(k));
  }
  std::vector<std::array<std::uint32_t, 2>> todo{{0, static_cast<std::uint32_t>(n - 1)}};
  while (!todo.empty()) {
    const auto [i, j] = todo.back();
    todo.pop_back();
    if (j - i < 2) continue;
    const std::uint32_t k = i + 1 + static_cast<std::uint32_t>(rng() % (j - i - 1));
    d.triangles.push_back({i, k, j});
    todo.push_back({i, k});
    todo.push_back({k, j});
  }
  d.mesh_vertices = static_cast<std::uint32_t>(n);
  return Disc::make(d, "polygon");
}

// Whether both open arcs of every chord hold one of `corners` (positions).
bool pierces(const std::vector<std::size_t>& corners, const std::vector<std::array<std::size_t, 2>>& chords) {
  for (const auto& [i, j] : chords) {
    bool inside = false, outside = false;
    for (std::size_t c : corners) (c > i && c < j ? inside : outside) |= c != i && c != j;
    if (!inside || !outside) return false;
  }
  return true;
}

}  // namespace

TEST(CornersForChords, TheFewestCornersAreTheFewestAndFourAreFoundExactlyWhenTheyExist) {
  // Independent: every subset of positions, smallest first.
  std::mt19937 rng(7);
  std::size_t feasible = 0, infeasible = 0;
  for (std::size_t n = 5; n <= 14; ++n)
    for (int trial = 0; trial < 60; ++trial) {
      SCOPED_TRACE("n " + std::to_string(n) + " trial " + std::to_string(trial));
      const Disc disc = triangulated_polygon(n, rng);
      auto chords = boundary_chords(disc);
      ASSERT_EQ(chords.size(), n - 3);  // every diagonal of the triangulation
      // Keep a random subset, so that not every case is a full triangulation.
      if (trial % 2 == 1)
        chords.erase(std::remove_if(chords.begin(), chords.end(), [&](const auto&) { return rng() % 3 == 0; }),
                     chords.end());
      std::size_t fewest = n;
      for (std::uint32_t mask = 0; mask < (1u << n); ++mask) {
        const auto bits = static_cast<std::size_t>(std::popcount(mask));
        if (bits >= fewest) continue;
        std::vector<std::size_t> set;
        for (std::size_t k = 0; k < n; ++k)
          if (mask >> k & 1u) set.push_back(k);
        if (pierces(set, chords)) fewest = bits;
      }
      const CornersNeeded need = corners_needed(n, chords);
      EXPECT_TRUE(need.exact);
      EXPECT_EQ(need.count, chords.empty() ? 0 : fewest);
      EXPECT_EQ(need.corners.size(), need.count);
      EXPECT_TRUE(pierces(need.corners, chords));
      const auto corners = corners_avoiding_chords(disc, chords);
      if (chords.empty()) continue;
      EXPECT_EQ(corners.has_value(), fewest <= 4) << "fewest " << fewest;
      if (corners) {
        EXPECT_TRUE(pierces({corners->begin(), corners->end()}, chords));
        ++feasible;
      } else {
        ++infeasible;
      }
    }
  EXPECT_GT(feasible, 100u);
  EXPECT_GT(infeasible, 20u);
}

TEST(CornersForChords, ThreeEarsBunchedOnALongBoundaryGetTheirCorners) {
  // A convex 40-gon round a hub 40: ears (0, 1, 2), (2, 3, 4), (4, 5, 6)
  // on the triangles (0, 2, 4), (0, 4, 6), and the rest a fan round the hub
  // over 6 .. 39, 0. Corners must sit at 1, 3 and 5 (a quarter of the
  // loop's length apart is far from that), the fourth in 7 .. 39.
  const std::size_t n = 40;
  DiscData d;
  const double pi = std::numbers::pi;
  for (std::size_t k = 0; k < n; ++k) {
    d.points.push_back({std::cos(2 * pi * double(k) / double(n)), std::sin(2 * pi * double(k) / double(n)), 0});
    d.boundary.push_back(static_cast<std::uint32_t>(k));
  }
  d.points.push_back({0.3, -0.3, 0});  // the hub
  for (std::uint32_t v = 0; v <= n; ++v) {
    d.surface_vertex.push_back(v);
    d.input_vertex.push_back(v);
  }
  for (std::uint32_t e = 0; e < 3; ++e) d.triangles.push_back({2 * e, 2 * e + 1, 2 * e + 2});
  d.triangles.push_back({0, 2, 4});
  d.triangles.push_back({0, 4, 6});
  const std::uint32_t hub = static_cast<std::uint32_t>(n);
  for (std::uint32_t k = 6; k + 1 < n; ++k) d.triangles.push_back({hub, k, k + 1});
  d.triangles.push_back({hub, static_cast<std::uint32_t>(n - 1), 0});
  d.triangles.push_back({hub, 0, 6});
  d.mesh_vertices = static_cast<std::uint32_t>(n + 1);
  const Disc disc = Disc::make(d, "bunched ears");
  const auto chords = boundary_chords(disc);
  ASSERT_EQ(chords.size(), 5u);
  EXPECT_EQ(corners_needed(n, chords).count, 4u);
  const auto corners = corners_avoiding_chords(disc, chords);
  ASSERT_TRUE(corners.has_value());
  EXPECT_EQ((*corners)[0], 1u);
  EXPECT_EQ((*corners)[1], 3u);
  EXPECT_EQ((*corners)[2], 5u);
  EXPECT_GE((*corners)[3], 7u);
}
