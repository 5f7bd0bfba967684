// texture --charts (make_atlas, pack_charts) against a checker that shares
// no code with them: the written OBJ read by the independent checker's own
// reader (its vt as exact rationals from the decimal text), every face's
// orientation in GMP rationals, each chart's complex a disc counted from
// its triangles, its boundary simple and every pair of triangles of
// different charts at least the gutter apart, by CGAL's rational kernel.
#include <gtest/gtest.h>

#include <CGAL/Cartesian.h>
#include <CGAL/Gmpq.h>
#include <CGAL/intersections.h>
#include <CGAL/squared_distance_2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>
#include <map>
#include <numeric>
#include <random>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "chart_disc.hpp"  // boundary_clear (src/atlas)
#include "cutfold/atlas/atlas.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/texture/texture.hpp"
#include "independent_checker.hpp"
#include "shapes.hpp"
#include "validate_glb.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {

using RK = CGAL::Cartesian<CGAL::Gmpq>;

RK::Point_2 point(const std::array<mpq_class, 2>& p) {
  return RK::Point_2(CGAL::Gmpq(p[0].get_mpq_t()), CGAL::Gmpq(p[1].get_mpq_t()));
}

struct AtlasCheck {
  bool ok = false;
  std::string why;
  std::size_t charts = 0;
};

// The whole atlas verdict from the OBJ's exact numbers alone.
AtlasCheck check_atlas(const checker::ObjMap& m, double texels, int size) {
  AtlasCheck r;
  const std::size_t nF = m.ft.size();
  // Every face strictly counter-clockwise, every vt in [0, 1]^2.
  for (const auto& p : m.vt)
    for (int k = 0; k < 2; ++k)
      if (p[k] < 0 || p[k] > 1) return r.why = "a vt outside the unit square", r;
  for (std::size_t f = 0; f < nF; ++f) {
    const auto& a = m.vt[m.ft[f][0]];
    const auto& b = m.vt[m.ft[f][1]];
    const auto& c = m.vt[m.ft[f][2]];
    const mpq_class det = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
    if (det <= 0) return r.why = "face " + std::to_string(f) + " not positive", r;
  }
  // Charts: faces joined by shared vt edges; each a disc (edges at most
  // twice and oppositely, V - E + F = 1, boundary one cycle).
  std::vector<std::size_t> parent(m.vt.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : m.ft) parent[find(t[1])] = find(t[0]), parent[find(t[2])] = find(t[0]);
  std::map<std::size_t, int> chart_id;
  std::vector<int> chart_of(nF);
  for (std::size_t f = 0; f < nF; ++f) {
    const std::size_t root = find(m.ft[f][0]);
    auto it = chart_id.emplace(root, static_cast<int>(chart_id.size())).first;
    chart_of[f] = it->second;
  }
  r.charts = chart_id.size();
  std::vector<std::map<std::pair<int, int>, int>> directed(r.charts);
  std::vector<std::set<int>> verts(r.charts);
  std::vector<std::size_t> faces(r.charts, 0);
  for (std::size_t f = 0; f < nF; ++f) {
    const int c = chart_of[f];
    ++faces[c];
    for (int k = 0; k < 3; ++k) {
      verts[c].insert(m.ft[f][k]);
      if (++directed[c][{m.ft[f][k], m.ft[f][(k + 1) % 3]}] > 1) return r.why = "an edge used twice one way", r;
    }
  }
  std::vector<std::array<int, 2>> boundary;  // all charts' boundary edges
  std::vector<int> boundary_chart;
  for (std::size_t c = 0; c < r.charts; ++c) {
    std::set<std::pair<int, int>> undirected;
    std::map<int, int> next;
    for (const auto& [e, n] : directed[c]) {
      undirected.insert({std::min(e.first, e.second), std::max(e.first, e.second)});
      if (!directed[c].count({e.second, e.first})) {
        if (next.count(e.first)) return r.why = "a boundary vertex twice", r;
        next[e.first] = e.second;
        boundary.push_back({e.first, e.second});
        boundary_chart.push_back(static_cast<int>(c));
      }
    }
    const long euler = static_cast<long>(verts[c].size()) - static_cast<long>(undirected.size()) + static_cast<long>(faces[c]);
    if (euler != 1) return r.why = "chart " + std::to_string(c) + " has Euler characteristic " + std::to_string(euler), r;
    if (next.empty()) return r.why = "a chart without boundary", r;
    std::size_t steps = 0;
    for (int v = next.begin()->first;; ++steps) {
      v = next.at(v);
      if (v == next.begin()->first) break;
      if (steps > next.size()) return r.why = "boundary not one cycle", r;
    }
    if (steps + 1 != next.size()) return r.why = "boundary of chart " + std::to_string(c) + " is several cycles", r;
  }
  // Pairs by boxes widened by the gutter (doubles of the exact values,
  // widened a little more so none is missed).
  const double g = texels / size;
  struct Box {
    double lo[2], hi[2];
    std::size_t id;
  };
  auto box_of = [&](const std::vector<RK::Point_2>& pts, std::size_t id) {
    Box b{{INFINITY, INFINITY}, {-INFINITY, -INFINITY}, id};
    for (const auto& p : pts) {
      const double x = CGAL::to_double(p.x()), y = CGAL::to_double(p.y());
      b.lo[0] = std::min(b.lo[0], x - g - 1e-9), b.hi[0] = std::max(b.hi[0], x + g + 1e-9);
      b.lo[1] = std::min(b.lo[1], y - g - 1e-9), b.hi[1] = std::max(b.hi[1], y + g + 1e-9);
    }
    return b;
  };
  std::vector<RK::Triangle_2> tri(nF);
  std::vector<Box> boxes;
  for (std::size_t f = 0; f < nF; ++f) {
    tri[f] = RK::Triangle_2(point(m.vt[m.ft[f][0]]), point(m.vt[m.ft[f][1]]), point(m.vt[m.ft[f][2]]));
    boxes.push_back(box_of({tri[f][0], tri[f][1], tri[f][2]}, f));
  }
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.lo[0] < b.lo[0]; });
  const CGAL::Gmpq gq = CGAL::Gmpq(texels) / CGAL::Gmpq(size);
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size() && boxes[j].lo[0] <= boxes[i].hi[0]; ++j) {
      const std::size_t a = boxes[i].id, b = boxes[j].id;
      if (chart_of[a] == chart_of[b] || boxes[j].lo[1] > boxes[i].hi[1] || boxes[i].lo[1] > boxes[j].hi[1]) continue;
      if (CGAL::squared_distance(tri[a], tri[b]) < gq * gq)
        return r.why = "faces " + std::to_string(a) + " and " + std::to_string(b) + " closer than the gutter", r;
    }
  // Each chart's boundary simple: boundary segments of one chart meet only
  // at their shared ends.
  std::vector<RK::Segment_2> seg;
  std::vector<Box> sboxes;
  for (std::size_t k = 0; k < boundary.size(); ++k) {
    seg.emplace_back(point(m.vt[boundary[k][0]]), point(m.vt[boundary[k][1]]));
    Box b = box_of({seg.back().source(), seg.back().target()}, k);
    for (int d = 0; d < 2; ++d) b.lo[d] += g, b.hi[d] -= g;
    sboxes.push_back(b);
  }
  std::sort(sboxes.begin(), sboxes.end(), [](const Box& a, const Box& b) { return a.lo[0] < b.lo[0]; });
  for (std::size_t i = 0; i < sboxes.size(); ++i)
    for (std::size_t j = i + 1; j < sboxes.size() && sboxes[j].lo[0] <= sboxes[i].hi[0]; ++j) {
      const std::size_t a = sboxes[i].id, b = sboxes[j].id;
      if (boundary_chart[a] != boundary_chart[b]) continue;
      const bool adjacent = boundary[a][1] == boundary[b][0] || boundary[b][1] == boundary[a][0];
      if (adjacent) {
        // Neighbours: they may share only their common end.
        const auto x = CGAL::intersection(seg[a], seg[b]);
        if (x && boost::get<RK::Segment_2>(&*x)) return r.why = "boundary segments overlap", r;
        continue;
      }
      if (CGAL::do_intersect(seg[a], seg[b])) return r.why = "a chart's boundary is not simple", r;
    }
  r.ok = true;
  return r;
}

// Whether an exact rational is a float32 value (24 significant bits, a
// power-of-two denominator), decided in GMP integers: no float conversion
// the compiler could fold.
bool is_float32_value(const mpq_class& q) {
  if (q == 0) return true;
  const mpz_class den = q.get_den();
  if (mpz_popcount(den.get_mpz_t()) != 1) return false;
  mpz_class odd = abs(q.get_num());
  while (mpz_even_p(odd.get_mpz_t())) odd /= 2;
  return mpz_sizeinbase(odd.get_mpz_t(), 2) <= 24 && mpz_sizeinbase(den.get_mpz_t(), 2) <= 150;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("cutfold_atlas_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

ConnectedMesh data_mesh(const std::string& name) {
  return load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/" + name);
}

// An open tube: `rings` rings of `seg` vertices, radius 1, spaced `step`.
PolygonSoup tube_soup(int seg, int rings, double step) {
  PolygonSoup s;
  s.source = "tube";
  const double pi = std::acos(-1.0);
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < seg; ++k) s.points.push_back({std::cos(2 * pi * k / seg), std::sin(2 * pi * k / seg), r * step});
  auto at = [&](int r, int k) { return static_cast<std::uint32_t>(r * seg + (k % seg)); };
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < seg; ++k)
      for (const auto& t : {std::array<std::uint32_t, 3>{at(r, k), at(r, k + 1), at(r + 1, k + 1)},
                            std::array<std::uint32_t, 3>{at(r, k), at(r + 1, k + 1), at(r + 1, k)}}) {
        s.indices.insert(s.indices.end(), t.begin(), t.end());
        s.offsets.push_back(static_cast<std::uint32_t>(s.indices.size()));
        s.polygon_line.push_back(-1);
      }
  return s;
}

// A flat grid of w x h squares (each split in two), rows dy apart.
PolygonSoup grid_soup(int w, int h, double dy) {
  PolygonSoup s;
  s.source = "grid";
  for (int i = 0; i <= w; ++i)
    for (int j = 0; j <= h; ++j) s.points.push_back({double(i), double(j) * dy, 0});
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>(i * (h + 1) + j); };
  for (int i = 0; i < w; ++i)
    for (int j = 0; j < h; ++j)
      for (const auto& t : {std::array<std::uint32_t, 3>{at(i, j), at(i + 1, j), at(i + 1, j + 1)},
                            std::array<std::uint32_t, 3>{at(i, j), at(i + 1, j + 1), at(i, j + 1)}}) {
        s.indices.insert(s.indices.end(), t.begin(), t.end());
        s.offsets.push_back(static_cast<std::uint32_t>(s.indices.size()));
        s.polygon_line.push_back(-1);
      }
  return s;
}

// Whether two closed triangles' interiors meet (their intersection has area).
bool interiors_meet(const RK::Triangle_2& a, const RK::Triangle_2& b) {
  const auto x = CGAL::intersection(a, b);
  if (!x) return false;
  if (boost::get<RK::Triangle_2>(&*x)) return true;
  if (const auto* poly = boost::get<std::vector<RK::Point_2>>(&*x)) return poly->size() >= 3;
  return false;
}

}  // namespace

// Real meshes, closed and with boundary, genus 0 to 2: the written atlas
// passes the independent check, every chart meets the stretch target and
// no face is starved.
TEST(Atlas, RealMeshesPassTheIndependentCheck) {
  for (const char* name : {"elephant.off", "eight.off", "holes.off", "joint.off", "3torus.off"}) {
    SCOPED_TRACE(name);
    const ConnectedMesh mesh = data_mesh(name);
    const fs::path out = temp_dir("real");
    TextureOptions o;
    o.picture_size = 64;
    AtlasOptions ao;
    const AtlasTextureResult run = texture_atlas(mesh, "m", out.string(), ao, o);
    ASSERT_TRUE(run.atlas.certified);
    const checker::ObjMap written = checker::read_obj_map(run.obj_path);
    const AtlasCheck c = check_atlas(written, ao.gutter, ao.texture_size);
    EXPECT_TRUE(c.ok) << c.why;
    // Where the float32 rounding certified, the written decimals read back
    // (strtod: the nearest double) as float32 values, judged exactly.
    EXPECT_TRUE(run.atlas.float32_written);
    std::ifstream obj(run.obj_path);
    std::size_t vt = 0, not_float = 0;
    for (std::string line; std::getline(obj, line);) {
      if (line.rfind("vt ", 0) != 0) continue;
      std::istringstream in(line.substr(3));
      for (std::string word; in >> word;) {
        mpq_class q;
        mpq_set_d(q.get_mpq_t(), std::strtod(word.c_str(), nullptr));
        not_float += !is_float32_value(q);
      }
      ++vt;
    }
    EXPECT_EQ(vt, written.vt.size());
    EXPECT_EQ(not_float, 0u);
    EXPECT_EQ(c.charts, run.atlas.charts.size());
    for (const auto& chart : run.atlas.charts) EXPECT_LE(chart.l2_stretch, ao.max_stretch);
    EXPECT_EQ(run.atlas.quality.starved_faces, 0u);
    EXPECT_TRUE(run.atlas.verdict_float32.injective);
    EXPECT_GT(run.atlas.coverage, 0.2);
    fs::remove_all(out);
  }
}

// CSG solids with sliver faces (needles of next to no area): each sliver
// that would stretch any drawing without bound is a chart of its own,
// drawn round and packed at a few texels rather than at its share (which
// rounds to nothing), and the atlas certifies and passes the independent
// check; every chart above the target is such a sliver.
TEST(Atlas, CsgSliversGetChartsOfAFewTexels) {
  for (const char* name : {"swordlike.off", "gear.off"}) {
    SCOPED_TRACE(name);
    const ConnectedMesh mesh = load_connected_mesh(std::string(CUTFOLD_SOURCE_DIR) + "/tests/data/csg/" + name);
    const fs::path out = temp_dir("csg");
    TextureOptions o;
    o.picture_size = 64;
    AtlasOptions ao;
    const AtlasTextureResult run = texture_atlas(mesh, "m", out.string(), ao, o);
    ASSERT_TRUE(run.atlas.certified);
    const AtlasCheck c = check_atlas(checker::read_obj_map(run.obj_path), ao.gutter, ao.texture_size);
    EXPECT_TRUE(c.ok) << c.why;
    std::size_t slivers = 0;
    for (const auto& chart : run.atlas.charts)
      if (chart.l2_stretch > ao.max_stretch) {
        EXPECT_LT(chart.area_share, 1e-6);
        EXPECT_GT(chart.uv_share, 1.0 / (ao.texture_size * ao.texture_size));
        ++slivers;
      }
    EXPECT_GE(slivers, 1u);
    EXPECT_LT(run.atlas.quality.l2_stretch, 1.2);
    fs::remove_all(out);
  }
}

// Shapes whose best atlas is known: a flat square plate is one isometric
// chart, and a plate too long to cover 70% of the square alone is cut into
// isometric pieces that cover more; an
// open tube is no disc on the surface, but opened along one straight slit
// it develops onto a rectangle; a closed capsule takes at least two.
TEST(Atlas, GeneratedShapesGetTheirKnownChartCount) {
  {
    // A flat square: one isometric chart that alone covers more than the
    // packing splits aim at (70% of the square).
    const ConnectedMesh plate = ConnectedMesh::from(build_surface(grid_soup(12, 12, 1.0)));
    const Atlas a = make_atlas(plate);
    ASSERT_TRUE(a.certified);
    EXPECT_EQ(a.charts.size(), 1u);
    EXPECT_EQ(a.packing_splits, 0);
    EXPECT_GT(a.coverage, 0.9);
  }
  {
    // A flat 12 x 8.4 plate alone covers 1 / 1.43 of the square less its
    // gutter, short of the aim: it is split towards it, each piece still
    // isometric, and the pieces cover more.
    const ConnectedMesh plate = ConnectedMesh::from(build_surface(grid_soup(12, 12, 0.7)));
    const Atlas a = make_atlas(plate);
    ASSERT_TRUE(a.certified);
    EXPECT_GE(a.packing_splits, 1);
    for (const auto& c : a.charts) EXPECT_LT(c.l2_stretch, 1.0001);
    EXPECT_GT(a.coverage, 1 / 1.43);
  }
  {
    // Opened along one straight slit it is a rectangle: one chart, the
    // slit as long as the tube (19 x 0.25), nearly isometric.
    const ConnectedMesh tube = ConnectedMesh::from(build_surface(tube_soup(24, 20, 0.25)));
    const Atlas a = make_atlas(tube);
    ASSERT_TRUE(a.certified);
    EXPECT_EQ(a.charts.size(), 1u);
    EXPECT_EQ(a.opened_charts, 1);
    EXPECT_NEAR(a.seam_length, 19 * 0.25, 1e-9);
    for (const auto& c : a.charts) EXPECT_LT(c.l2_stretch, 1.02);
  }
  {
    const ConnectedMesh capsule = ConnectedMesh::from(build_surface(capsule_soup(8)));
    const Atlas a = make_atlas(capsule);
    ASSERT_TRUE(a.certified);
    EXPECT_GE(a.charts.size(), 2u);
    for (const auto& c : a.charts) EXPECT_LE(c.l2_stretch, 1.1);
  }
}

// A chart that packs badly is cut along straight lines of its own drawing:
// a flat strip four times as long as wide, one isometric chart that fills a
// quarter of the square at most, is cut across into pieces that are
// isometric too (its drawing restricted) and pack into far more of it, and
// the atlas passes the independent check.
TEST(Atlas, AStripIsCutAcrossIntoPiecesThatPackBetter) {
  const PolygonSoup soup = grid_soup(32, 8, 1);
  const ConnectedMesh strip = ConnectedMesh::from(build_surface(soup));
  const fs::path out = temp_dir("strip");
  TextureOptions o;
  o.picture_size = 64;
  AtlasOptions ao;
  const AtlasTextureResult run = texture_atlas(strip, "strip", out.string(), ao, o);
  const Atlas& a = run.atlas;
  ASSERT_TRUE(a.certified);
  EXPECT_GE(a.charts.size(), 2u);
  EXPECT_GE(a.line_splits, 1);
  EXPECT_GE(a.packing_splits, a.line_splits);
  for (const auto& c : a.charts) EXPECT_LT(c.l2_stretch, 1.0001);
  // The strip as one chart, its own flat drawing, packed alone.
  PackInput whole;
  for (const auto& p : soup.points) whole.uv.push_back({p[0], p[1]});
  for (std::size_t f = 0; 3 * f < soup.indices.size(); ++f)
    whole.triangles.push_back({soup.indices[3 * f], soup.indices[3 * f + 1], soup.indices[3 * f + 2]});
  whole.surface_area = 32 * 8;
  const double alone = pack_charts({whole}, 2, ao.texture_size).coverage;
  EXPECT_LT(alone, 0.25);
  EXPECT_GT(a.coverage, 2 * alone);
  const AtlasCheck c = check_atlas(checker::read_obj_map(run.obj_path), ao.gutter, ao.texture_size);
  EXPECT_TRUE(c.ok) << c.why;
  EXPECT_EQ(c.charts, a.charts.size());
  fs::remove_all(out);
}

// --charts N: no more than N charts where discs allow it, each split
// lowering the stretch; the same input gives the same atlas, bit for bit.
TEST(Atlas, ACountIsHeldAndRunsRepeat) {
  const ConnectedMesh mesh = data_mesh("elk.off");
  AtlasOptions ao;
  ao.charts = 6;
  const Atlas a = make_atlas(mesh, ao);
  ASSERT_TRUE(a.certified);
  EXPECT_LE(a.charts.size(), 6u);
  const Atlas b = make_atlas(mesh, ao);
  EXPECT_EQ(a.map.uv, b.map.uv);
  EXPECT_EQ(a.chart_of_face, b.chart_of_face);
  ao.charts = 2;
  const Atlas two = make_atlas(mesh, ao);
  ASSERT_TRUE(two.certified);
  EXPECT_LE(two.charts.size(), 2u);
  EXPECT_GE(two.quality.l2_stretch, a.quality.l2_stretch * 0.999);
}

namespace {

// A convex chart of 3 to 11 sides round its centre, of random size, aspect
// and turn.
PackInput random_convex_chart(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0, 1);
  const double pi = std::acos(-1.0);
  PackInput c;
  const int k = 3 + static_cast<int>(u(rng) * 9);
  const double sx = 0.2 + 3 * u(rng), sy = 0.2 + u(rng), turn = u(rng) * pi;
  c.uv.push_back({0, 0});
  for (int i = 0; i < k; ++i) {
    const double a = 2 * pi * i / k;
    const double x = sx * std::cos(a), y = sy * std::sin(a);
    c.uv.push_back({x * std::cos(turn) - y * std::sin(turn), x * std::sin(turn) + y * std::cos(turn)});
  }
  for (int i = 0; i < k; ++i) c.triangles.push_back({0, static_cast<std::uint32_t>(1 + i), static_cast<std::uint32_t>(1 + (i + 1) % k)});
  c.surface_area = 0.5 + u(rng);
  return c;
}

}  // namespace

// A CAD part (anchor_dense.off, flat faces and fillets): bisection by
// normals alone peeled a fillet or a small face off the chart above the
// target, again and again (261 splits, 249 of them leaving a half under
// 5% of the area, and charts still at L2 1.32); two compact halves
// instead take few splits, and every chart reaches the target.
TEST(Atlas, ACadPartIsBisectedNotPeeled) {
  const ConnectedMesh mesh = data_mesh("anchor_dense.off");
  const Atlas a = make_atlas(mesh);
  ASSERT_TRUE(a.certified);
  EXPECT_LE(a.splits, 60);
  for (const auto& c : a.charts) EXPECT_LE(c.l2_stretch, 1.1);
  EXPECT_TRUE(a.float32_written);
}

// blade.off, a thin plate open at its two ends, is one chart drawn as a
// strip six times as long as wide, which alone covers about 15% of the
// square: the packing splits cut it although its seams then go beyond the
// cap of 10 sqrt(area), for the coverage they buy.
TEST(Atlas, SeamsBeyondTheCapAreTakenWhereTheyPay) {
  const ConnectedMesh mesh = data_mesh("blade.off");
  const Atlas a = make_atlas(mesh);
  ASSERT_TRUE(a.certified);
  EXPECT_GE(a.charts.size(), 2u);
  EXPECT_GE(a.packing_splits, 1);
  EXPECT_GT(a.seam_length / std::sqrt(a.surface_area), 10);
  EXPECT_GT(a.coverage, 0.4);
  for (const auto& c : a.charts) EXPECT_LE(c.l2_stretch, 1.1);
}

// boundary_clear on a strip of 60 quads drawn as a C: its two ends are
// non-adjacent boundary edges with the whole strip's boundary between them.
// At a gap of 1e-3 they are clear of each other, at 1e-7 (under 1e-5 of
// the box diagonal, 5.7) not; the strip drawn straight with a first
// segment of 1e-9 is clear, its end edges that near each other only by
// that segment (the surface's own small detail).
TEST(Atlas, AChartBoundaryPressedAgainstItselfIsNotClear) {
  const std::uint32_t m = 60;
  DiscData d;
  for (std::uint32_t side = 0; side < 2; ++side)
    for (std::uint32_t i = 0; i <= m; ++i) {
      d.points.push_back({static_cast<double>(i), static_cast<double>(side), 0});
      d.input_vertex.push_back(side * (m + 1) + i);
      d.surface_vertex.push_back(side * (m + 1) + i);
    }
  const auto p = [](std::uint32_t i) { return i; };
  const auto q = [m](std::uint32_t i) { return m + 1 + i; };
  for (std::uint32_t i = 0; i < m; ++i) {
    d.triangles.push_back({p(i), p(i + 1), q(i + 1)});
    d.triangles.push_back({p(i), q(i + 1), q(i)});
  }
  for (std::uint32_t i = 0; i <= m; ++i) d.boundary.push_back(p(i));
  for (std::uint32_t i = m + 1; i-- > 0;) d.boundary.push_back(q(i));
  d.mesh_vertices = 2 * (m + 1);
  const Disc disc = Disc::make(d, "strip");
  const double pi = std::acos(-1.0);
  // p on the circle of radius 2, q on that of radius 1, from angle 0 to 2 pi - gap.
  auto c_drawing = [&](double gap) {
    std::vector<std::array<double, 2>> uv(2 * (m + 1));
    for (std::uint32_t i = 0; i <= m; ++i) {
      const double t = (2 * pi - gap) * i / m;
      uv[p(i)] = {2 * std::cos(t), 2 * std::sin(t)};
      uv[q(i)] = {std::cos(t), std::sin(t)};
    }
    return uv;
  };
  EXPECT_TRUE(detail::boundary_clear(disc, c_drawing(0.5)));
  EXPECT_TRUE(detail::boundary_clear(disc, c_drawing(1e-3)));
  EXPECT_FALSE(detail::boundary_clear(disc, c_drawing(1e-7)));
  std::vector<std::array<double, 2>> straight(2 * (m + 1));
  for (std::uint32_t i = 0; i <= m; ++i) {
    const double x = i == 0 ? 0 : i == 1 ? 1e-9 : static_cast<double>(i);
    straight[p(i)] = {x, 0};
    straight[q(i)] = {x, 1};
  }
  straight[q(1)] = {1, 1};  // the first quad a thin trapezoid: p1 is 1e-9 from p0
  EXPECT_TRUE(detail::boundary_clear(disc, straight));
}

// pack_charts alone, on random convex charts of many sizes and aspects: at
// gutters of 0 to 4 texels, every chart in the square and every two
// charts' triangles the gutter apart (CGAL's rational kernel).
TEST(Atlas, PackingKeepsTheGutterOnRandomCharts) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<PackInput> charts(3 + trial % 9);
    for (auto& c : charts) c = random_convex_chart(rng);
    const int gutter = trial % 5, size = 256;
    const PackResult p = pack_charts(charts, gutter, size);
    ASSERT_EQ(p.charts.size(), charts.size());
    EXPECT_GT(p.coverage, 0.15);
    std::vector<std::vector<RK::Triangle_2>> placed(charts.size());
    for (std::size_t c = 0; c < charts.size(); ++c) {
      const auto& e = p.charts[c].affine;
      std::vector<RK::Point_2> pts;
      for (const auto& q : charts[c].uv) {
        const double x = e[0] * q[0] + e[1] * q[1] + e[2], y = e[3] * q[0] + e[4] * q[1] + e[5];
        ASSERT_TRUE(x >= 0 && x <= 1 && y >= 0 && y <= 1);
        pts.emplace_back(x, y);
      }
      for (const auto& t : charts[c].triangles) placed[c].emplace_back(pts[t[0]], pts[t[1]], pts[t[2]]);
    }
    const CGAL::Gmpq g = CGAL::Gmpq(gutter) / CGAL::Gmpq(size);
    for (std::size_t a = 0; a < charts.size(); ++a)
      for (std::size_t b = a + 1; b < charts.size(); ++b)
        for (const auto& ta : placed[a])
          for (const auto& tb : placed[b]) {
            const CGAL::Gmpq d2 = CGAL::squared_distance(ta, tb);
            EXPECT_TRUE(gutter == 0 ? !interiors_meet(ta, tb) : d2 >= g * g)
                << "trial " << trial << " charts " << a << " " << b;
          }
  }
}

// A PackCache shared by packings of sets that share charts (as the atlas's
// search packs them) changes no packing: each set packed through it, on
// two threads at once and through a cache too small to keep anything,
// gets the affine maps, turns and coverage it gets alone, bit for bit.
// Among the sets, a chart with another's uv and triangles but another
// surface area, and one with a single uv coordinate moved by an ulp. A set
// packed through the cache before is taken from it, no attempt made; with
// its orders tried two at a time it packs the same.
TEST(Atlas, APackCacheChangesNoPacking) {
  std::mt19937_64 rng(5);
  std::vector<PackInput> base(7);
  for (auto& c : base) c = random_convex_chart(rng);
  std::vector<std::vector<PackInput>> sets{base};
  for (int k = 0; k < 5; ++k) {
    std::vector<PackInput> s = sets.back();
    s[static_cast<std::size_t>(k) % s.size()] = random_convex_chart(rng);
    if (k % 2 == 0) s.push_back(random_convex_chart(rng));
    sets.push_back(s);
  }
  std::vector<PackInput> other_area = base;
  other_area[2].surface_area *= 2;
  sets.push_back(other_area);
  std::vector<PackInput> moved = base;
  moved[3].uv[1][0] = std::nextafter(moved[3].uv[1][0], INFINITY);
  sets.push_back(moved);
  auto same = [](const PackResult& a, const PackResult& b) {
    if (a.coverage != b.coverage || a.charts.size() != b.charts.size()) return false;
    for (std::size_t c = 0; c < a.charts.size(); ++c)
      if (a.charts[c].affine != b.charts[c].affine || a.charts[c].rotation != b.charts[c].rotation) return false;
    return true;
  };
  for (const int size : {64, 256}) {
    PackCache cache, tiny(1);
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const PackResult alone = pack_charts(sets[i], 1, size);
      // The same set through the cache, twice, and beside another set on a second thread.
      auto beside = std::async(std::launch::async, [&] { return pack_charts(sets[(i + 1) % sets.size()], 1, size, &cache); });
      EXPECT_TRUE(same(alone, pack_charts(sets[i], 1, size, &cache))) << "set " << i << " at " << size;
      const PackResult again = pack_charts(sets[i], 1, size, &cache);
      EXPECT_TRUE(same(alone, again)) << "set " << i << " at " << size << ", again";
      EXPECT_EQ(again.attempts, 0) << "set " << i << " at " << size << " packed again, not taken from the cache";
      EXPECT_TRUE(same(pack_charts(sets[(i + 1) % sets.size()], 1, size), beside.get())) << "set " << i + 1 << " beside";
      EXPECT_TRUE(same(alone, pack_charts(sets[i], 1, size, &tiny))) << "set " << i << " through a tiny cache";
      EXPECT_TRUE(same(alone, pack_charts(sets[i], 1, size, nullptr, 2))) << "set " << i << ", its orders two at a time";
    }
  }
  // The chart of twice the area is packed at another size: the cache kept them apart.
  EXPECT_FALSE(same(pack_charts(base, 1, 256), pack_charts(other_area, 1, 256)));
}

// The atlas does not depend on the threads: its charts drawn in turn on
// one, or on two each taking the next (largest first), and the float32
// rounding judged after the doubles or beside them, give the same charts,
// uv and verdicts (elk.off, whose search splits along lines and bisects).
TEST(Atlas, OneThreadOrTwoGiveTheSameAtlas) {
  const ConnectedMesh mesh = data_mesh("elk.off");
  AtlasOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const Atlas a = make_atlas(mesh, one), b = make_atlas(mesh, two);
  ASSERT_TRUE(a.certified);
  EXPECT_EQ(a.map.uv, b.map.uv);
  EXPECT_EQ(a.chart_of_face, b.chart_of_face);
  EXPECT_EQ(a.float32_written, b.float32_written);
  EXPECT_EQ(a.verdict_float32.injective, b.verdict_float32.injective);
  EXPECT_EQ(a.gutter_float32.ok, b.gutter_float32.ok);
  EXPECT_GT(a.charts.size(), 4u);
}

// least_rectangle_area against a brute force: every direction through two
// of the points (the least rectangle has a side on a hull edge, a pair's
// direction), each point projected on it and its normal. And the line
// split's use of it: a drawn disc's least rectangle is its boundary's, the
// interior vertices left out (the charts of elephant.off's atlas).
TEST(Atlas, TheLeastRectangleIsTheBruteForcesAndItsBoundarysAlone) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 60; ++trial) {
    std::vector<std::array<double, 2>> p(3 + trial % 40);
    for (auto& q : p) q = {u(rng), 0.3 * u(rng) + 0.2 * q[0]};
    double brute = INFINITY;
    for (const auto& a : p)
      for (const auto& b : p) {
        const double dx = b[0] - a[0], dy = b[1] - a[1], l = std::hypot(dx, dy);
        if (!(l > 0)) continue;
        double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
        for (const auto& q : p) {
          const double s = (q[0] * dx + q[1] * dy) / l, t = (q[1] * dx - q[0] * dy) / l;
          lo[0] = std::min(lo[0], s), hi[0] = std::max(hi[0], s), lo[1] = std::min(lo[1], t), hi[1] = std::max(hi[1], t);
        }
        brute = std::min(brute, (hi[0] - lo[0]) * (hi[1] - lo[1]));
      }
    EXPECT_NEAR(least_rectangle_area(p), brute, 1e-12 * (1 + brute)) << "trial " << trial;
  }
  const Atlas a = make_atlas(data_mesh("elephant.off"), AtlasOptions{});
  ASSERT_TRUE(a.certified);
  std::size_t judged = 0;
  for (std::size_t c = 0; c < a.charts.size(); ++c) {
    // The chart's uv and the vertices on its boundary (an edge of one of its triangles).
    std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
    std::set<std::uint32_t> used;
    for (std::size_t p = 0; p < a.map.polygon_count(); ++p) {
      if (a.chart_of_face[p] != c) continue;
      const std::uint32_t* vt = &a.map.corner_vt[a.map.polygon_offsets[p]];
      for (int k = 0; k < 3; ++k) {
        used.insert(vt[k]);
        ++edges[{std::min(vt[k], vt[(k + 1) % 3]), std::max(vt[k], vt[(k + 1) % 3])}];
      }
    }
    std::vector<std::array<double, 2>> all, boundary;
    for (std::uint32_t v : used) all.push_back(a.map.uv[v]);
    std::set<std::uint32_t> on_boundary;
    for (const auto& [e, count] : edges)
      if (count == 1) on_boundary.insert(e.first), on_boundary.insert(e.second);
    for (std::uint32_t v : on_boundary) boundary.push_back(a.map.uv[v]);
    if (boundary.size() == all.size()) continue;
    EXPECT_EQ(least_rectangle_area(all), least_rectangle_area(boundary)) << "chart " << c;
    ++judged;
  }
  EXPECT_GT(judged, 3u);
}

// charts_fit, the search's one-attempt question, against pack_charts: the
// charts fit at the coverage pack_charts found for them (the same orders
// at the same scale), never beyond the whole square (their footprints'
// cells are disjoint and hold their area), and through the cache as
// without it.
TEST(Atlas, ChartsFitWherePackChartsPackedThemAndNeverBeyondTheSquare) {
  std::mt19937_64 rng(17);
  PackCache cache;
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<PackInput> charts(2 + trial % 9);
    for (auto& c : charts) c = random_convex_chart(rng);
    for (const int size : {64, 256}) {
      const PackResult packed = pack_charts(charts, 1, size);
      ASSERT_GT(packed.coverage, 0);
      EXPECT_TRUE(charts_fit(charts, packed.coverage * (1 - 1e-9), 1, size)) << "trial " << trial << " at " << size;
      EXPECT_TRUE(charts_fit(charts, packed.coverage * (1 - 1e-9), 1, size, &cache, 2)) << "trial " << trial << ", cached";
      EXPECT_FALSE(charts_fit(charts, 1.01, 1, size)) << "trial " << trial << " at " << size;
      EXPECT_FALSE(charts_fit(charts, 1.01, 1, size, &cache)) << "trial " << trial << ", cached";
    }
  }
  EXPECT_TRUE(charts_fit({}, 0.5, 1, 64));
}

// The command: texture --charts auto writes an atlas that certify --gutter
// accepts, and the single-disc default is what it was without --charts.
TEST(Atlas, TheCommandWritesWhatCertifyAccepts) {
  const fs::path out = temp_dir("cli");
  const std::string mesh = std::string(CUTFOLD_DATA_DIR) + "/elephant.off";
  const std::string cli = CUTFOLD_CLI;
  ASSERT_EQ(std::system((cli + " texture " + mesh + " --out " + out.string() + " --charts auto --picture-size 64 > " +
                         (out.string() + ".log")).c_str()), 0);
  for (const char* f : {"elephant.obj", "elephant.mtl", "elephant_texture.png", "elephant.png", "elephant.drawing.png",
                        "elephant.glb", "elephant.certificate.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // The glb (written since the float32 uv certify): the Khronos validator finds nothing.
  if (const auto report = gltf_validator_report((out / "elephant.glb").string(), CUTFOLD_NODE_MODULES, CUTFOLD_SOURCE_DIR)) {
    EXPECT_EQ(report->status, 0) << report->out;
    EXPECT_NE(report->out.find("\"errors\":0,\"warnings\":0"), std::string::npos) << report->out;
  } else {
    std::cout << "[ SKIPPED  ] the glTF validator is not installed (scripts/setup.sh installs it where npm is)\n";
  }
  EXPECT_EQ(std::system((cli + " certify " + (out / "elephant.obj").string() + " --gutter 2 --texture-size 1024 > /dev/null").c_str()), 0);
  // A gutter far wider than packed is refused by certify: exit 11.
  EXPECT_EQ(WEXITSTATUS(std::system((cli + " certify " + (out / "elephant.obj").string() +
                                     " --gutter 40 --texture-size 1024 > /dev/null").c_str())), 11);
  // A bad count is a usage error, and nothing is written.
  const fs::path bad = temp_dir("bad");
  EXPECT_NE(std::system((cli + " texture " + mesh + " --out " + bad.string() + " --charts many 2> /dev/null").c_str()), 0);
  EXPECT_FALSE(fs::exists(bad));
  fs::remove_all(out);
  fs::remove(out.string() + ".log");
}
