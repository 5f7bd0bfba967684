// check_gutter (certify --gutter) against a brute-force checker that
// shares no code with it: every pair of triangles of different charts,
// their exact squared distance from CGAL's rational kernel, on hand-made
// atlases at the edge of the gutter (exactly at it, one ulp inside it,
// touching, overlapping by one ulp) and on hundreds of random ones.
#include <gtest/gtest.h>

#include <CGAL/Cartesian.h>
#include <CGAL/Gmpq.h>
#include <CGAL/squared_distance_2.h>

#include <cmath>
#include <random>
#include <set>

#include "cutfold/certify/gutter.hpp"
#include "cutfold/certify/uv_map.hpp"

using namespace cutfold;

namespace {

using RK = CGAL::Cartesian<CGAL::Gmpq>;

// An atlas built chart by chart: each chart a k x k grid of squares split
// into triangles, with its own v and vt; the builder remembers each
// triangle's chart and uv for the brute force.
struct Atlas {
  UvMap map;
  std::vector<int> chart_of_polygon;
  std::vector<std::array<std::array<double, 2>, 3>> tri;

  void chart(int k, double x0, double y0, double h, std::mt19937_64* rng) {
    const int id = chart_of_polygon.empty() ? 0 : chart_of_polygon.back() + 1;
    const auto base = static_cast<std::uint32_t>(map.uv.size());
    std::uniform_int_distribution<int> jitter(-3, 3);
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= k; ++j) {
        // Jitter interior points by multiples of h/64: exact in doubles.
        const bool inner = i > 0 && j > 0 && i < k && j < k;
        const double du = inner && rng ? jitter(*rng) * h / 64 : 0, dv = inner && rng ? jitter(*rng) * h / 64 : 0;
        map.uv.push_back({x0 + i * h + du, y0 + j * h + dv});
        map.uv_line.push_back(-1);
        map.positions.push_back({double(map.positions.size()), 0, 0});
      }
    auto at = [&](int i, int j) { return base + static_cast<std::uint32_t>(i * (k + 1) + j); };
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j)
        for (const auto& t : {std::array<std::uint32_t, 3>{at(i, j), at(i + 1, j), at(i + 1, j + 1)},
                              std::array<std::uint32_t, 3>{at(i, j), at(i + 1, j + 1), at(i, j + 1)}}) {
          map.add_polygon({t[0], t[1], t[2]}, {t[0], t[1], t[2]}, -1);
          chart_of_polygon.push_back(id);
          tri.push_back({map.uv[t[0]], map.uv[t[1]], map.uv[t[2]]});
        }
  }
};

struct Brute {
  std::size_t close_pairs = 0;
  bool any_overlap_or_touch = false;
};
Brute brute_force(const Atlas& a, double texels, int size) {
  const CGAL::Gmpq g = CGAL::Gmpq(texels) / CGAL::Gmpq(size);
  Brute b;
  auto t2 = [&](std::size_t i) {
    const auto& t = a.tri[i];
    return RK::Triangle_2(RK::Point_2(t[0][0], t[0][1]), RK::Point_2(t[1][0], t[1][1]), RK::Point_2(t[2][0], t[2][1]));
  };
  for (std::size_t i = 0; i < a.tri.size(); ++i)
    for (std::size_t j = i + 1; j < a.tri.size(); ++j) {
      if (a.chart_of_polygon[i] == a.chart_of_polygon[j]) continue;
      const CGAL::Gmpq d2 = CGAL::squared_distance(t2(i), t2(j));
      if (d2 == 0) b.any_overlap_or_touch = true;
      if (d2 < g * g) ++b.close_pairs;
    }
  return b;
}

GutterVerdict judge(const Atlas& a, double texels, int size) {
  const UvMapVerdict v = certify_uv_map(a.map);
  return check_gutter(a.map, v, texels, size);
}

// Two 1x1 charts side by side, the second starting at x.
Atlas pair_at(double x) {
  Atlas a;
  a.chart(1, 0.125, 0.125, 0.25, nullptr);
  a.chart(1, x, 0.125, 0.25, nullptr);
  return a;
}

}  // namespace

TEST(Gutter, HandMadeAtlasesAtTheEdgeOfTheGutter) {
  const double g = 2.0 / 1024, edge = 0.375;  // chart one ends at x = 0.375; a 2-texel gutter at 1024
  {
    SCOPED_TRACE("exactly the gutter apart: held");
    const auto v = judge(pair_at(edge + g), 2, 1024);
    EXPECT_TRUE(v.ok);
    EXPECT_EQ(v.close_pairs, 0u);
    EXPECT_DOUBLE_EQ(v.closest_texels, 2.0);
    EXPECT_EQ(v.charts, 2u);
  }
  {
    SCOPED_TRACE("one ulp inside the gutter: not held");
    const Atlas a = pair_at(std::nextafter(edge + g, 0.0));
    const auto v = judge(a, 2, 1024);
    EXPECT_FALSE(v.ok);
    EXPECT_EQ(v.close_pairs, brute_force(a, 2, 1024).close_pairs);
    EXPECT_GT(v.close_pairs, 0u);
    ASSERT_FALSE(v.witnesses.empty());
    EXPECT_NE(a.chart_of_polygon[v.witnesses[0][0]], a.chart_of_polygon[v.witnesses[0][1]]);
  }
  {
    SCOPED_TRACE("touching: not held with a gutter, held with none (the map itself is then not injective)");
    const Atlas a = pair_at(edge);
    EXPECT_FALSE(judge(a, 2, 1024).ok);
    const auto v0 = judge(a, 0, 1024);
    EXPECT_TRUE(v0.ok);
    EXPECT_EQ(v0.closest_texels, 0.0);
    EXPECT_FALSE(certify_uv_map(a.map).injective);
  }
  {
    SCOPED_TRACE("overlapping by one ulp: held by neither");
    const Atlas a = pair_at(std::nextafter(edge, 0.0));
    EXPECT_FALSE(judge(a, 2, 1024).ok);
    const auto v0 = judge(a, 0, 1024);
    EXPECT_FALSE(v0.ok);
    EXPECT_EQ(v0.close_pairs, 1u);  // one pair of charts overlaps
  }
  {
    SCOPED_TRACE("far apart: held, and the closest distance is beyond the search");
    const auto v = judge(pair_at(0.75), 2, 1024);
    EXPECT_TRUE(v.ok);
    EXPECT_TRUE(std::isinf(v.closest_texels));
  }
  EXPECT_THROW(judge(pair_at(0.75), -1, 1024), std::invalid_argument);
  EXPECT_THROW(judge(pair_at(0.75), 2, 0), std::invalid_argument);
}

// Random atlases: 2 to 5 jittered grid charts of 1 to 3 squares a side,
// each placed the gutter apart from the last, give or take a few ulps, a
// texel, or an overlap; the verdict and the count of close polygon pairs
// must be the brute force's.
TEST(Gutter, RandomAtlasesAgainstTheBruteForce) {
  std::mt19937_64 rng(20261224);
  std::size_t held = 0, not_held = 0;
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const int size = std::uniform_int_distribution<int>(0, 1)(rng) ? 1024 : 512;
    const double texels = std::uniform_int_distribution<int>(0, 3)(rng);
    const double g = texels / size, h = 1.0 / 32;
    Atlas a;
    double x = 0.0625, y = 0.0625 + std::uniform_int_distribution<int>(0, 4)(rng) * h / 64;
    const int charts = std::uniform_int_distribution<int>(2, 5)(rng);
    for (int c = 0; c < charts; ++c) {
      const int k = std::uniform_int_distribution<int>(1, 3)(rng);
      a.chart(k, x, y, h, &rng);
      double next = x + k * h + g;
      switch (std::uniform_int_distribution<int>(0, 4)(rng)) {
        case 0: break;                                          // exactly the gutter
        case 1: next = std::nextafter(next, 0.0); break;        // one ulp inside
        case 2: next = next + 1.0 / size; break;                // a texel more
        case 3: next = x + k * h - h / 64; break;               // overlapping
        default: next = std::nextafter(x + k * h, 1.0); break;  // one ulp off touching
      }
      x = next;
      y += std::uniform_int_distribution<int>(-2, 2)(rng) * h / 64;
    }
    const Brute b = brute_force(a, texels, size);
    const UvMapVerdict v = certify_uv_map(a.map);
    const GutterVerdict gv = check_gutter(a.map, v, texels, size);
    EXPECT_EQ(gv.charts, static_cast<std::size_t>(charts));
    if (texels > 0) {
      EXPECT_EQ(gv.close_pairs, b.close_pairs);
      EXPECT_EQ(gv.ok, b.close_pairs == 0);
    } else {
      EXPECT_EQ(gv.ok, v.overlapping_chart_pairs == 0);
    }
    (gv.ok ? held : not_held) += 1;
  }
  RecordProperty("held", static_cast<int>(held));
  RecordProperty("not held", static_cast<int>(not_held));
  EXPECT_GT(held, 30u);
  EXPECT_GT(not_held, 30u);
}
