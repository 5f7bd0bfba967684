// certify_uv_map against a brute-force checker that shares no code with it,
// on thousands of generated small maps, half of them broken on purpose;
// then on cutfold's own outputs and through the command.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/error.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/texture/texture.hpp"
#include "overlap_checker.hpp"

using namespace cutfold;

namespace {

struct Builder {
  UvMap map;
  checker::SmallMap small;
  std::uint32_t next_v = 0;

  std::uint32_t add_point(double u, double v, std::uint32_t pos) {
    map.uv.push_back({u, v});
    small.uv.push_back({mpq_class(u), mpq_class(v)});
    if (pos >= map.positions.size()) map.positions.resize(pos + 1, {0, 0, 0});
    return static_cast<std::uint32_t>(map.uv.size() - 1);
  }
  void add_face(std::array<std::uint32_t, 3> t, std::array<std::uint32_t, 3> v) {
    map.add_polygon({t[0], t[1], t[2]}, {v[0], v[1], v[2]}, static_cast<std::int64_t>(map.polygon_line.size()) + 1);
    small.uv_faces.push_back({int(t[0]), int(t[1]), int(t[2])});
    small.v_faces.push_back({int(v[0]), int(v[1]), int(v[2])});
  }
  // A k x k grid chart at (x0, y0) with cell size h, jittered by multiples
  // of h/64 (exact in doubles and rationals); returns its vt indices.
  std::vector<std::uint32_t> chart(int k, double x0, double y0, double h, std::mt19937_64& rng, bool mirror) {
    std::vector<std::uint32_t> id((k + 1) * (k + 1));
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= k; ++j) {
        double jx = (static_cast<int>(rng() % 17) - 8) * h / 64, jy = (static_cast<int>(rng() % 17) - 8) * h / 64;
        double x = i * h + jx, y = j * h + jy;
        if (mirror) x = -x;
        id[i * (k + 1) + j] = add_point(x0 + x, y0 + y, next_v);
        ++next_v;
      }
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        auto a = id[i * (k + 1) + j], b = id[(i + 1) * (k + 1) + j], c = id[(i + 1) * (k + 1) + j + 1],
             d = id[i * (k + 1) + j + 1];
        // vt index = v index within the builder (each point its own surface vertex)
        if ((i + j) % 2) {
          add_face({a, b, c}, {a, b, c});
          add_face({a, c, d}, {a, c, d});
        } else {
          add_face({a, b, d}, {a, b, d});
          add_face({b, c, d}, {b, c, d});
        }
      }
    return id;
  }
};

}  // namespace

TEST(CertifyUvMap, AgreesWithBruteForceOnThousandsOfSmallMaps) {
  std::mt19937_64 rng(2026);
  std::size_t injective = 0, broken = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial) + " kind " + std::to_string(trial % 7));
    Builder b;
    const int kind = trial % 7;
    const int k = 1 + static_cast<int>(rng() % 2);
    const bool mirror = rng() % 4 == 0;
    switch (kind) {
      case 0:  // one valid chart
        b.chart(k, 0, 0, 1.0 / 8, rng, mirror);
        break;
      case 1:  // two charts apart
        b.chart(k, 0, 0, 1.0 / 8, rng, mirror);
        b.chart(k, 1, 0, 1.0 / 8, rng, !mirror);
        break;
      case 2: {  // a vertex pushed across an edge
        auto id = b.chart(2, 0, 0, 1.0 / 8, rng, mirror);
        auto& c = b.map.uv[id[4]];
        static const int neighbours[4] = {1, 3, 5, 7};  // of the centre (1,1) in a 3 x 3 grid
        const auto n = b.map.uv[id[neighbours[rng() % 4]]];
        c = {2 * n[0] - c[0], 2 * n[1] - c[1]};
        b.small.uv[id[4]] = {mpq_class(c[0]), mpq_class(c[1])};
        break;
      }
      case 3: {  // a fan whose boundary winds twice (every face positive)
        const int n = 6 + 2 * static_cast<int>(rng() % 3);
        std::uint32_t centre = b.add_point(0, 0, b.next_v++);
        std::vector<std::uint32_t> ring;
        for (int i = 0; i < n; ++i) {
          double a = 4 * 3.141592653589793 * i / n;
          double r = (i % 2 ? 0.5 : 0.75);
          double u = std::round(r * std::cos(a) * 1024) / 1024, v = std::round(r * std::sin(a) * 1024) / 1024;
          ring.push_back(b.add_point(u, v, b.next_v++));
        }
        for (int i = 0; i < n; ++i) {
          auto p = ring[i], q = ring[(i + 1) % n];
          b.add_face({centre, p, q}, {centre, p, q});
        }
        break;
      }
      case 4:  // two charts overlapping
        b.chart(k, 0, 0, 1.0 / 8, rng, false);
        b.chart(k, 1.0 / 16, 1.0 / 32, 1.0 / 8, rng, false);
        break;
      case 5: {  // a zero-area sliver: one corner exactly between the other two
        b.chart(1, 0, 0, 1.0 / 8, rng, mirror);
        const std::array<std::uint32_t, 3> t{b.map.corner_vt[0], b.map.corner_vt[1], b.map.corner_vt[2]};
        auto& p = b.map.uv[t[0]];
        const auto &q = b.map.uv[t[1]], &r = b.map.uv[t[2]];
        p = {0.5 * (q[0] + r[0]), 0.5 * (q[1] + r[1])};
        b.small.uv[t[0]] = {mpq_class(p[0]), mpq_class(p[1])};
        break;
      }
      case 6: {  // two charts touching at one point that is two surface points
        auto first = b.chart(1, 0, 0, 1.0 / 8, rng, false);
        const auto corner = b.map.uv[first[3]];  // grid (1,1)
        auto second = b.chart(1, corner[0], corner[1], 1.0 / 8, rng, false);
        // Move the second chart's (0,0) exactly onto the first's (1,1).
        b.map.uv[second[0]] = corner;
        b.small.uv[second[0]] = {mpq_class(corner[0]), mpq_class(corner[1])};
        break;
      }
    }
    b.map.source = "generated";
    bool expected = checker::brute_force_injective(b.small);
    UvMapVerdict v = certify_uv_map(b.map);
    ASSERT_EQ(v.injective, expected);
    (expected ? injective : broken) += 1;
  }
  EXPECT_GT(injective, 700u);
  EXPECT_GT(broken, 1200u);
}

TEST(CertifyUvMap, CutfoldsOwnOutputsCertifyAndTheLadderSideFileIsRead) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("cutfold-uv-" + std::to_string(::getpid()));
  ClosedMesh m = ClosedMesh::from(build_surface(double_torus()));
  TextureOptions o;
  o.picture_size = 64;
  TextureResult run = texture(m, "dt", dir.string(), o);
  UvMap map = read_uv_map(run.obj_path);
  UvMapVerdict v = certify_uv_map(map);
  EXPECT_TRUE(v.injective);
  ASSERT_EQ(v.charts.size(), 1u);
  EXPECT_TRUE(v.charts[0].is_disc);
  EXPECT_TRUE(v.charts[0].boundary_simple);
  // A hand-made side file that moves vertex 0 onto vertex 1 exactly.
  std::ofstream side(dir / "bad.txt");
  side << "cutfold exact-uv 1\nvertices " << map.uv.size() << "\n";
  for (std::size_t i = 0; i < map.uv.size(); ++i) {
    const auto& p = map.uv[i == 0 ? 1 : i];
    side << dyadic_text(dyadic_from_double(p[0])) << " " << dyadic_text(dyadic_from_double(p[1])) << "\n";
  }
  side.close();
  read_exact_uv((dir / "bad.txt").string(), map);
  EXPECT_FALSE(certify_uv_map(map).injective);
  fs::remove_all(dir);
}

TEST(CertifyUvMap, FacesWithoutTextureCoordinatesAreRejected) {
  namespace fs = std::filesystem;
  fs::path f = fs::temp_directory_path() / ("cutfold-notex-" + std::to_string(::getpid()) + ".obj");
  std::ofstream(f) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  try {
    read_uv_map(f.string());
    FAIL();
  } catch (const Unsupported& e) {
    EXPECT_EQ(e.where().line, 4);
  }
  fs::remove(f);
}

namespace {
namespace fs = std::filesystem;

fs::path write_temp(const std::string& name, const std::string& text) {
  fs::path p = fs::temp_directory_path() / ("cutfold-uvt-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

UvMap map_of(const std::string& obj) {
  fs::path p = write_temp("m.obj", obj);
  UvMap m = read_uv_map(p.string());
  fs::remove(p);
  return m;
}

// Exact twice-area of a polygon given by vt indices, with rationals.
mpq_class twice_area(const UvMap& m, const std::vector<std::uint32_t>& c) {
  mpq_class a = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const auto &p = m.uv[c[i]], &q = m.uv[c[(i + 1) % c.size()]];
    a += mpq_class(p[0]) * mpq_class(q[1]) - mpq_class(q[0]) * mpq_class(p[1]);
  }
  return a;
}
}  // namespace

TEST(CertifyUvMap, TouchingIsToldFromOverlappingAndFromUnweldedDuplicates) {
  // Two triangles meeting at one uv point. Same 3D position, distinct v:
  // an unwelded duplicate; a different position: two surface points.
  const std::string base = "vt 0 0\nvt 1 0\nvt 1 1\nvt 2 1\nvt 1 2\n";
  UvMap dup = map_of("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 1 0\nv 2 1 0\nv 1 2 0\n" + base +
                     "f 1/1 2/2 3/3\nf 4/3 5/4 6/5\n");
  UvMapVerdict v = certify_uv_map(dup);
  EXPECT_FALSE(v.injective);
  EXPECT_EQ(v.overlapping_pairs, 0u);
  EXPECT_EQ(v.touching_pairs, 1u);
  EXPECT_EQ(v.touching_same_point_pairs, 1u);
  EXPECT_EQ(v.touching_chart_pairs, 1u);
  UvMap two = map_of("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 1 1 7\nv 2 1 0\nv 1 2 0\n" + base +
                     "f 1/1 2/2 3/3\nf 4/3 5/4 6/5\n");
  v = certify_uv_map(two);
  EXPECT_EQ(v.touching_pairs, 1u);
  EXPECT_EQ(v.touching_same_point_pairs, 0u);
  // Interiors overlapping.
  UvMap over = map_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 0 0\nv 6 0 0\nv 5 1 0\n"
                      "vt 0 0\nvt 1 0\nvt 0 1\nvt 0.25 0.25\nvt 1.25 0.25\nvt 0.25 1.25\n"
                      "f 1/1 2/2 3/3\nf 4/4 5/5 6/6\n");
  v = certify_uv_map(over);
  EXPECT_EQ(v.overlapping_pairs, 1u);
  EXPECT_EQ(v.touching_pairs, 0u);
  EXPECT_EQ(v.overlapping_chart_pairs, 1u);
}

TEST(CertifyUvMap, StackedChartsAreSummarizedAsChartPairs) {
  // Two mirrored-and-stacked islands: one 3x3 grid chart drawn twice on the
  // same uv points for two different parts of the surface.
  std::string obj;
  const int k = 3;
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= k; ++j) obj += "v " + std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(part) + "\n";
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= k; ++j) obj += "vt " + std::to_string(i / 4.0) + " " + std::to_string(j / 4.0) + "\n";
  const int n = (k + 1) * (k + 1);
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        auto id = [&](int a, int b) { return std::to_string(part * n + a * (k + 1) + b + 1); };
        auto c = [&](int a, int b) { return id(a, b) + "/" + id(a, b); };
        obj += "f " + c(i, j) + " " + c(i + 1, j) + " " + c(i + 1, j + 1) + " " + c(i, j + 1) + "\n";
      }
  UvMapVerdict v = certify_uv_map(map_of(obj));
  EXPECT_FALSE(v.injective);
  ASSERT_EQ(v.charts.size(), 2u);
  EXPECT_EQ(v.overlapping_chart_pairs, 1u) << "counts chart pairs, not face pairs";
  ASSERT_EQ(v.chart_overlaps.size(), 1u);
  const ChartOverlap& o = v.chart_overlaps[0];
  EXPECT_EQ(o.a, 0u);
  EXPECT_EQ(o.b, 1u);
  EXPECT_GE(o.face_pairs, 9u);
  EXPECT_NEAR(o.area, v.charts[0].area, 1e-12) << "chart 0 lies on chart 1";
  EXPECT_NEAR(v.charts[0].area, 0.5625, 1e-12);
}

// The pair search ends at its cap: k triangles stacked on one uv triangle
// overlap in k (k - 1) / 2 pairs; with a cap below that the verdict is the
// same, the counts stop at the cap and say so. Many one-triangle charts
// stacked keep each chart's boundary simple (segments pair within a chart).
TEST(CertifyUvMap, ThePairSearchStopsAtItsCapWithTheSameVerdict) {
  const int k = 60;
  std::string obj = "vt 0 0\nvt 1 0\nvt 0 1\n";
  for (int f = 0; f < k; ++f) {
    obj += "v 0 0 " + std::to_string(f) + "\nv 1 0 " + std::to_string(f) + "\nv 0 1 " + std::to_string(f) + "\n";
    obj += "f " + std::to_string(3 * f + 1) + "/1 " + std::to_string(3 * f + 2) + "/2 " + std::to_string(3 * f + 3) + "/3\n";
  }
  const UvMap stacked = map_of(obj);
  const UvMapVerdict all = certify_uv_map(stacked);
  EXPECT_FALSE(all.injective);
  EXPECT_FALSE(all.pairs_capped);
  EXPECT_EQ(all.overlapping_pairs, static_cast<std::size_t>(k * (k - 1) / 2));
  const UvMapVerdict capped = certify_uv_map(stacked, 100);
  EXPECT_FALSE(capped.injective);
  EXPECT_TRUE(capped.pairs_capped);
  EXPECT_EQ(capped.overlapping_pairs + capped.touching_pairs, 100u);
  EXPECT_GE(capped.overlap_witnesses.size(), 1u);
  EXPECT_THROW(certify_uv_map(stacked, 0), InternalError);
  // One-triangle charts, each its own vt, all on one uv triangle.
  std::string sep;
  for (int f = 0; f < k; ++f) {
    sep += "v 0 0 " + std::to_string(f) + "\nv 1 0 " + std::to_string(f) + "\nv 0 1 " + std::to_string(f) + "\n";
    sep += "vt 0 0\nvt 1 0\nvt 0 1\n";
    const std::string a = std::to_string(3 * f + 1), b = std::to_string(3 * f + 2), c = std::to_string(3 * f + 3);
    sep += "f " + a + "/" + a + " " + b + "/" + b + " " + c + "/" + c + "\n";
  }
  const UvMapVerdict charts = certify_uv_map(map_of(sep), 10);
  EXPECT_FALSE(charts.injective);
  EXPECT_TRUE(charts.pairs_capped);
  ASSERT_EQ(charts.charts.size(), static_cast<std::size_t>(k));
  for (const auto& c : charts.charts) EXPECT_TRUE(c.boundary_simple && c.is_disc);
  // A valid map never reaches the cap: a map of many faces, cap 1.
  Builder g;
  std::mt19937_64 rng(5);
  g.chart(12, 0, 0, 1.0 / 16, rng, false);
  const UvMapVerdict fine = certify_uv_map(g.map, 1);
  EXPECT_TRUE(fine.injective);
  EXPECT_FALSE(fine.pairs_capped);
  EXPECT_TRUE(checker::brute_force_injective(g.small));
}

TEST(CertifyUvMap, SharedUvConflictsCountVtNotCorners) {
  // 3 vt shared by many v: 3 conflicts, whatever the number of corners.
  std::string obj = "vt 0 0\nvt 1 0\nvt 0 1\n";
  for (int f = 0; f < 20; ++f) {
    obj += "v 0 0 " + std::to_string(f) + "\nv 1 0 " + std::to_string(f) + "\nv 0 1 " + std::to_string(f) + "\n";
    obj += "f " + std::to_string(3 * f + 1) + "/1 " + std::to_string(3 * f + 2) + "/2 " + std::to_string(3 * f + 3) + "/3\n";
  }
  EXPECT_EQ(certify_uv_map(map_of(obj)).shared_uv_conflicts, 3u);
}

// A polygon that is simple in uv is injective whatever its shape; a fan
// from the wrong corner would report a flip (the dart) or a zero-area
// triangle (the collinear corner). Each polygon's triangles must also
// cover it exactly: their areas, computed with rationals, add up to its.
TEST(CertifyUvMap, PolygonsAreCheckedAsPolygons) {
  const std::string v4 = "v 0 0 0\nv 1 0 0\nv 0.3 0.3 0\nv 0 1 0\n";
  UvMap dart = map_of(v4 + "vt 0 0\nvt 1 0\nvt 0.3 0.3\nvt 0 1\nf 2/2 3/3 4/4 1/1\n");
  UvMapVerdict v = certify_uv_map(dart);
  EXPECT_TRUE(v.injective) << v.flipped << " flipped";
  EXPECT_EQ(v.triangle_uv.size(), 2u);
  UvMap flat = map_of("v 0 0 0\nv 0.5 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                      "vt 0 0\nvt 0.5 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4 5/5\n");
  v = certify_uv_map(flat);
  EXPECT_TRUE(v.injective) << v.zero_area << " zero-area";
  UvMap bowtie = map_of(v4 + "vt 0 0\nvt 1 1\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3 4/4\n");
  v = certify_uv_map(bowtie);
  EXPECT_FALSE(v.injective);
  EXPECT_EQ(v.not_simple_polygons, 1u);
  EXPECT_EQ(v.bad_faces, std::vector<std::uint32_t>{0});

  // Random star-shaped polygons with collinear corners inserted, listed
  // from a random corner, mirrored half the time.
  std::mt19937_64 rng(11);
  int simple = 0;
  for (int t = 0; t < 300; ++t) {
    SCOPED_TRACE(t);
    const int k = 4 + static_cast<int>(rng() % 12);
    std::vector<std::array<double, 2>> pts;
    std::vector<double> angles;
    for (int i = 0; i < k; ++i) angles.push_back(static_cast<double>(rng() % 1000000) / 1000000 * 6.283185307179586);
    std::sort(angles.begin(), angles.end());
    angles.erase(std::unique(angles.begin(), angles.end()), angles.end());
    if (angles.size() < 3) continue;
    for (double a : angles) {
      const double r = 0.2 + static_cast<double>(rng() % 64) / 64;
      pts.push_back({std::ldexp(std::round(std::ldexp(r * std::cos(a), 20)), -20),
                     std::ldexp(std::round(std::ldexp(r * std::sin(a), 20)), -20)});
    }
    // Exact midpoints of some edges: collinear corners.
    std::vector<std::array<double, 2>> with_mid;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      with_mid.push_back(pts[i]);
      if (rng() % 3 == 0) {
        const auto& q = pts[(i + 1) % pts.size()];
        with_mid.push_back({(pts[i][0] + q[0]) / 2, (pts[i][1] + q[1]) / 2});
      }
    }
    if (rng() % 2) std::reverse(with_mid.begin(), with_mid.end());
    std::rotate(with_mid.begin(), with_mid.begin() + static_cast<long>(rng() % with_mid.size()), with_mid.end());
    UvMap m;
    m.source = "star";
    std::vector<std::uint32_t> ids;
    for (const auto& p : with_mid) {
      m.positions.push_back({p[0], p[1], 0});
      m.uv.push_back(p);
      ids.push_back(static_cast<std::uint32_t>(ids.size()));
    }
    // Corners in angular order about the origin with gaps below pi make a
    // simple polygon; with a larger gap it may still be simple. Either way
    // a simple verdict must come with an exact cover.
    m.add_polygon(ids, ids, 1);
    v = certify_uv_map(m);
    if (v.not_simple_polygons) continue;
    ++simple;
    const mpq_class area = twice_area(m, ids);
    mpq_class covered = 0;
    for (const auto& tri : v.triangle_uv) {
      const mpq_class a = twice_area(m, {tri[0], tri[1], tri[2]});
      EXPECT_EQ(sgn(a), sgn(area)) << "a triangle against the polygon's orientation";
      covered += a;
    }
    EXPECT_TRUE(v.injective);
    EXPECT_EQ(covered, area) << "the triangles do not cover the polygon exactly";
    EXPECT_EQ(v.triangle_uv.size(), with_mid.size() - 2);
  }
  EXPECT_GE(simple, 200) << "too few simple polygons generated for the test to mean much";
}

TEST(CertifyUvMap, ObjContinuationLinesAndOneComponentVt) {
  UvMap m = map_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0\nvt 1 0\nvt 0 1\nf 1/1 \\\n 2/2 \\\r\n 3/3\n");
  ASSERT_EQ(m.polygon_count(), 1u);
  EXPECT_EQ(m.polygon_size(0), 3u);
  EXPECT_EQ(m.uv[0], (std::array<double, 2>{0, 0}));
  EXPECT_TRUE(certify_uv_map(m).injective);
}

// Side files: exponents near 2^63 aborted the process in GMP; an exponent
// of 4e9 in 60 bytes cost 2 GB. Both, and spans the file cannot justify,
// are parse errors naming the line; an honest file is read.
TEST(CertifyUvMap, SideFileBoundsAreParseErrorsWithTheLine) {
  UvMap m = map_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  auto side = [&](const std::string& lines) {
    fs::path p = write_temp("side.txt", "cutfold exact-uv 1\nvertices 3\n" + lines);
    UvMap copy = m;
    try {
      read_exact_uv(p.string(), copy);
    } catch (const ParseError& e) {
      fs::remove(p);
      return std::make_pair(e.where().line, std::string(e.what()));
    }
    fs::remove(p);
    return std::make_pair(std::int64_t{0}, std::string(certify_uv_map(copy).injective ? "injective" : "not"));
  };
  EXPECT_EQ(side("0 0 0 0\n1 0 0 0\n0 0 1 0\n").second, "injective");
  EXPECT_EQ(side("0 0 0 0\n1 0 0 0\n1 9223372036854775800 1 0\n").first, 5);
  EXPECT_EQ(side("0 0 0 0\n1 0 0 0\n1 -9223372036854775807 1 0\n").first, 5);
  auto wide = side("0 0 0 0\n1 0 0 0\n1 -4000000000 1 0\n");
  EXPECT_EQ(wide.first, 5) << wide.second;
  auto span = side("0 0 0 0\n1 0 0 0\n1 -40000000 1 0\n");
  EXPECT_EQ(span.first, 5) << span.second;
  EXPECT_NE(span.second.find("bits per coordinate"), std::string::npos) << span.second;
  EXPECT_EQ(side("0 0 0 0\n1 0 0 0\n1 -2000000 1 0\n").second, "injective") << "a small span in a small file is fine";
  EXPECT_EQ(side("0 0 0 0\n1 0 0 0\n0x1 0 1 0\n").first, 5);
  EXPECT_EQ(side("0 0 0 0\n1 0 0 0\n").first, 4);
  // Honest big floats: 3000-bit mantissas at exponent -3000 are read.
  std::string big(903, '1');
  EXPECT_EQ(side("0 0 0 0\n" + big + " -3000 0 0\n0 0 " + big + " -3000\n").second, "injective");
}

TEST(CertifyUvMap, NonFiniteTextureCoordinateNamesItsLine) {
  UvMap m = map_of("v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1e999 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  try {
    certify_uv_map(m);
    FAIL() << "no error";
  } catch (const NonFinite& e) {
    EXPECT_EQ(e.where().line, 5);
    EXPECT_EQ(e.where().vertex, 1);
    EXPECT_NE(std::string(e.what()).find(":5: texture coordinate 2"), std::string::npos) << e.what();
  }
}
