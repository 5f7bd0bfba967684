// The exact overlay of two drawings of the square and its common
// refinement: hand-made triangulations with the degenerate cases (shared
// boundary, a shared diagonal, a vertex on an edge, crossings at corners),
// and maps of CGAL's meshes onto each other, judged by exact areas computed
// here (every overlay face convex and counter-clockwise, the faces' areas
// summing to the square's and to each triangle's of A and of B, every
// vertex reproduced by its barycentric coordinates in both) and by CGAL's
// own exact overlay (Arrangement_2): the same faces and vertices.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <random>

#include "cutfold/error.hpp"
#include "cutfold/morph/morph.hpp"
#include "cutfold/overlay/overlay.hpp"
#include "cutfold/pipeline.hpp"
#include "peer_overlay.hpp"
#include "point_distance.hpp"

using namespace cutfold;

namespace {

using Q = std::array<mpq_class, 2>;

mpq_class twice_area(const std::vector<Q>& p) {
  mpq_class s = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Q& a = p[i];
    const Q& b = p[(i + 1) % p.size()];
    s += a[0] * b[1] - a[1] * b[0];
  }
  return s;
}

// A disc in the plane (z = 0) from uv points and counter-clockwise triangles.
std::pair<Disc, Drawing> planar(const std::vector<std::array<double, 2>>& uv,
                                const std::vector<std::array<std::uint32_t, 3>>& tris) {
  DiscData d;
  d.triangles = tris;
  for (std::size_t i = 0; i < uv.size(); ++i) {
    d.points.push_back({uv[i][0], uv[i][1], 0});
    d.surface_vertex.push_back(static_cast<std::uint32_t>(i));
    d.input_vertex.push_back(static_cast<std::int64_t>(i));
  }
  d.mesh_vertices = uv.size();
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> e;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) ++e[{t[k], t[(k + 1) % 3]}];
  std::map<std::uint32_t, std::uint32_t> next;
  for (const auto& [k, n] : e)
    if (!e.count({k.second, k.first})) next[k.first] = k.second;
  std::uint32_t v = next.begin()->first;
  do {
    d.boundary.push_back(v);
    v = next[v];
  } while (v != d.boundary.front());
  Drawing dr;
  dr.uv = uv;
  return {Disc::make(std::move(d), "test"), dr};
}

// A drawing's vertex exactly: its double, or its big float when it has one.
Q exact_vertex(const Drawing& dr, std::size_t v) {
  if (dr.exact_uv.empty()) return {mpq_class(dr.uv[v][0]), mpq_class(dr.uv[v][1])};
  Q q;
  for (int c = 0; c < 2; ++c) {
    const Dyadic& x = dr.exact_uv[v][c];
    q[c] = mpq_class(x.mantissa);
    if (x.exponent >= 0) mpq_mul_2exp(q[c].get_mpq_t(), q[c].get_mpq_t(), static_cast<mp_bitcnt_t>(x.exponent));
    else mpq_div_2exp(q[c].get_mpq_t(), q[c].get_mpq_t(), static_cast<mp_bitcnt_t>(-x.exponent));
  }
  return q;
}

// Every invariant the issue names, checked with areas computed here; and,
// for double drawings, the same overlay as CGAL's.
void expect_overlay_invariants(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db) {
  const Overlay o = overlay_drawings(a, da, b, db);
  const CommonRefinement r = common_refinement(o, a, da, b, db);
  ASSERT_FALSE(o.faces.empty());
  mpq_class total = 0;
  std::vector<mpq_class> by_a(a.triangles().size(), 0), by_b(b.triangles().size(), 0);
  for (const auto& f : o.faces) {
    std::vector<Q> poly;
    for (auto c : f.corners) poly.push_back(o.points[c]);
    ASSERT_GE(poly.size(), 3u);
    for (std::size_t i = 0; i < poly.size(); ++i) {  // convex, counter-clockwise, no straight corners
      const Q &p = poly[i], &q = poly[(i + 1) % poly.size()], &s = poly[(i + 2) % poly.size()];
      EXPECT_GT((q[0] - p[0]) * (s[1] - p[1]) - (q[1] - p[1]) * (s[0] - p[0]), 0);
    }
    const mpq_class A = twice_area(poly);
    total += A;
    by_a[f.face_a] += A;
    by_b[f.face_b] += A;
  }
  EXPECT_EQ(total, 2) << "the faces' areas sum to the square's";
  auto tri_area = [](const Disc& d, const Drawing& dr, std::size_t t) {
    std::vector<Q> p;
    for (auto v : d.triangles()[t]) p.push_back(exact_vertex(dr, v));
    return twice_area(p);
  };
  for (std::size_t t = 0; t < by_a.size(); ++t) EXPECT_EQ(by_a[t], tri_area(a, da, t)) << "A triangle " << t;
  for (std::size_t t = 0; t < by_b.size(); ++t) EXPECT_EQ(by_b[t], tri_area(b, db, t)) << "B triangle " << t;
  // Every vertex on both drawings, exactly.
  for (std::size_t v = 0; v < o.points.size(); ++v) {
    const RefinementVertex& rv = r.vertices[v];
    for (int side = 0; side < 2; ++side) {
      const Disc& d = side == 0 ? a : b;
      const Drawing& dr = side == 0 ? da : db;
      const auto& w = side == 0 ? rv.bary_a : rv.bary_b;
      const auto& t = d.triangles()[side == 0 ? rv.face_a : rv.face_b];
      mpq_class x = 0, y = 0, s = 0;
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(w[k], 0);
        const Q corner = exact_vertex(dr, t[k]);
        x += w[k] * corner[0];
        y += w[k] * corner[1];
        s += w[k];
      }
      EXPECT_EQ(s, 1);
      EXPECT_EQ(x, o.points[v][0]);
      EXPECT_EQ(y, o.points[v][1]);
    }
  }
  // Made on two threads, the same refinement.
  const CommonRefinement r2 = common_refinement(o, a, da, b, db, 2);
  EXPECT_EQ(r2.triangles, r.triangles);
  EXPECT_EQ(r2.triangle_face, r.triangle_face);
  EXPECT_EQ(r2.on_a, r.on_a);
  EXPECT_EQ(r2.on_b, r.on_b);
  ASSERT_EQ(r2.vertices.size(), r.vertices.size());
  for (std::size_t v = 0; v < r.vertices.size(); ++v) {
    EXPECT_EQ(r2.vertices[v].face_a, r.vertices[v].face_a);
    EXPECT_EQ(r2.vertices[v].face_b, r.vertices[v].face_b);
    EXPECT_TRUE(r2.vertices[v].bary_a == r.vertices[v].bary_a && r2.vertices[v].bary_b == r.vertices[v].bary_b) << v;
  }
  // The refinement's triangles cover the faces: as many as corners - 2 per face.
  std::size_t expect = 0;
  for (const auto& f : o.faces) expect += f.corners.size() - 2;
  EXPECT_EQ(r.triangles.size(), expect);
  if (!da.exact_uv.empty() || !db.exact_uv.empty()) return;  // CGAL's peer takes doubles only
  // The same overlay as CGAL's Arrangement_2 overlay: the same faces (by
  // their pair of triangles) and the same vertices, exactly.
  const peer::CgalOverlay c = peer::cgal_overlay(a, da, b, db);
  std::vector<std::array<std::uint32_t, 2>> pairs;
  for (const auto& f : o.faces) pairs.push_back({f.face_a, f.face_b});
  std::sort(pairs.begin(), pairs.end());
  EXPECT_EQ(pairs, c.face_pairs);
  std::vector<Q> points = o.points;
  std::sort(points.begin(), points.end());
  EXPECT_EQ(points.size(), c.points.size());
  EXPECT_TRUE(points == c.points) << "the vertices differ from CGAL's";
  EXPECT_EQ(o.points.size() + o.faces.size(), c.edges + 1) << "V - E + F = 1 with CGAL's edge count";
}

const std::vector<std::array<double, 2>> kSquare{{0, 0}, {1, 0}, {1, 1}, {0, 1}};

}  // namespace

TEST(Overlay, HandMadeTriangulationsWithEveryDegenerateCase) {
  auto [diag1, d1] = planar(kSquare, {{0, 1, 2}, {0, 2, 3}});
  auto [diag2, d2] = planar(kSquare, {{0, 1, 3}, {1, 2, 3}});
  std::vector<std::array<double, 2>> centred = kSquare;
  centred.push_back({0.5, 0.5});  // on both diagonals
  auto [fan, d3] = planar(centred, {{0, 1, 4}, {1, 2, 4}, {2, 3, 4}, {3, 0, 4}});
  std::vector<std::array<double, 2>> sides = kSquare;
  sides.push_back({0.5, 0});  // a boundary vertex of one on the other's boundary edge
  sides.push_back({1, 0.25});
  auto [split, d4] = planar(sides, {{0, 4, 3}, {4, 5, 3}, {4, 1, 5}, {5, 2, 3}});
  // Crossing diagonals: four faces meeting at the centre.
  EXPECT_EQ(overlay_drawings(diag1, d1, diag2, d2).faces.size(), 4u);
  expect_overlay_invariants(diag1, d1, diag2, d2);
  // The same diagonal (collinear overlapping edges): the two triangles.
  EXPECT_EQ(overlay_drawings(diag1, d1, diag1, d1).faces.size(), 2u);
  expect_overlay_invariants(diag1, d1, diag1, d1);
  // A vertex of B on A's diagonal, B's edges along it: four faces.
  EXPECT_EQ(overlay_drawings(diag1, d1, fan, d3).faces.size(), 4u);
  expect_overlay_invariants(diag1, d1, fan, d3);
  expect_overlay_invariants(fan, d3, split, d4);
  expect_overlay_invariants(split, d4, diag2, d2);
}

namespace {
// A jittered m x m grid triangulation of the square with random diagonals:
// interior vertices moved by multiples of 1/(8m), side vertices along their
// side, so two grids of related sizes share vertices, edges on common lines
// and crossings through vertices. Returns false when a triangle came out
// non-positive (the caller draws again).
bool random_grid(std::mt19937_64& rng, int m, std::vector<std::array<double, 2>>& uv,
                 std::vector<std::array<std::uint32_t, 3>>& tris) {
  uv.clear();
  tris.clear();
  std::uniform_int_distribution<int> step(-1, 1), coin(0, 1);
  for (int j = 0; j <= m; ++j)
    for (int i = 0; i <= m; ++i) {
      double x = static_cast<double>(i) / m, y = static_cast<double>(j) / m;
      const double h = 1.0 / (8 * m);
      if (i > 0 && i < m) x += h * step(rng);
      if (j > 0 && j < m) y += h * step(rng);
      uv.push_back({x, y});
    }
  auto id = [m](int i, int j) { return static_cast<std::uint32_t>(j * (m + 1) + i); };
  for (int j = 0; j < m; ++j)
    for (int i = 0; i < m; ++i) {
      const auto a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (coin(rng)) {
        tris.push_back({a, b, c});
        tris.push_back({a, c, d});
      } else {
        tris.push_back({a, b, d});
        tris.push_back({b, c, d});
      }
    }
  for (const auto& t : tris) {
    const auto &p = uv[t[0]], &q = uv[t[1]], &r = uv[t[2]];
    if (!((q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]) > 0)) return false;
  }
  return true;
}
}  // namespace

TEST(Overlay, RandomGridPairsAgreeWithCgal) {
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    std::vector<std::array<double, 2>> ua, ub;
    std::vector<std::array<std::uint32_t, 3>> fa, fb;
    const int ma = 1 + static_cast<int>(seed % 5), mb = 1 + static_cast<int>((seed * 7) % 6);
    while (!random_grid(rng, ma, ua, fa)) {}
    while (!random_grid(rng, mb, ub, fb)) {}
    auto [a, da] = planar(ua, fa);
    auto [b, db] = planar(ub, fb);
    expect_overlay_invariants(a, da, b, db);
    expect_overlay_invariants(b, db, a, da);
  }
}

TEST(Overlay, MapsOfCgalMeshesOntoEachOther) {
  const std::string dir = CUTFOLD_DATA_DIR;
  UnfoldResult sphere = unfold(load_connected_mesh(dir + "/sphere.off"));
  UnfoldResult torus = unfold(load_connected_mesh(dir + "/torus_quad.off"));
  UnfoldOptions paper;
  paper.cut.method = CutMethod::Paper;
  paper.draw.method = DrawingMethod::Tutte;
  UnfoldResult genus2 = unfold(load_connected_mesh(dir + "/elk.off"), paper);
  for (const UnfoldResult* u : {&sphere, &torus, &genus2}) ASSERT_TRUE(u->certificate.bijective);
  expect_overlay_invariants(sphere.disc, sphere.drawing, torus.disc, torus.drawing);
  expect_overlay_invariants(torus.disc, torus.drawing, genus2.disc, genus2.drawing);
  // A drawing on itself: exactly its triangles.
  EXPECT_EQ(overlay_drawings(sphere.disc, sphere.drawing, sphere.disc, sphere.drawing).faces.size(),
            sphere.disc.triangles().size());
}

// Chiba's big-float drawings hold slivers a nanometre wide near the square's
// sides; clipping a triangle of B to one of them crosses the sliver's side
// lines far beyond the sides themselves (parameters in the tens of
// thousands), where an error bound for crossings within the side would be
// too small.
TEST(Overlay, ChibaDrawingsWithSliversAndCrossingsFarAlongTheirLines) {
  const std::string dir = CUTFOLD_DATA_DIR;
  UnfoldOptions chiba;
  chiba.draw.method = DrawingMethod::Chiba;
  UnfoldResult elk = unfold(load_connected_mesh(dir + "/elk.off"), chiba);
  UnfoldResult sphere = unfold(load_connected_mesh(dir + "/sphere.off"), chiba);
  for (const UnfoldResult* u : {&elk, &sphere}) {
    ASSERT_TRUE(u->certificate.bijective);
    ASSERT_FALSE(u->drawing.exact_uv.empty()) << "a big-float drawing";
  }
  expect_overlay_invariants(elk.disc, elk.drawing, sphere.disc, sphere.drawing);
  expect_overlay_invariants(sphere.disc, sphere.drawing, elk.disc, elk.drawing);
}

namespace {
// Distance from p to the nearest triangle of the disc's surface (brute force).
double distance_to_surface(const std::array<double, 3>& p, const Disc& disc) {
  const auto& d = disc.data();
  double best = 1e300;
  for (const auto& t : d.triangles)
    best = std::min(best, checker::point_triangle_distance(p, d.points[d.surface_vertex[t[0]]],
                                                           d.points[d.surface_vertex[t[1]]],
                                                           d.points[d.surface_vertex[t[2]]]));
  return best;
}
}  // namespace

TEST(Morph, FramesRunFromAOntoBWithOneConnectivity) {
  const std::string dir = CUTFOLD_DATA_DIR;
  ConnectedMesh a = load_connected_mesh(dir + "/sphere.off");
  ConnectedMesh b = load_connected_mesh(dir + "/torus_quad.off");
  const auto out = std::filesystem::temp_directory_path() / ("cutfold-morph-" + std::to_string(::getpid()));
  MorphOptions o;
  o.frames = 4;
  o.picture_size = 64;
  const MorphResult written = morph(a, b, "s-t", out.string(), o);
  EXPECT_TRUE(written.frames.empty()) << "morph() writes each frame and drops it";
  // The frames in memory (make_morph keeps them; the same run otherwise).
  MorphResult run = make_morph(a, b, o, "s-t");
  run.frame_paths = written.frame_paths;
  run.strip_path = written.strip_path;
  ASSERT_EQ(run.frames.size(), 4u);
  ASSERT_EQ(run.frame_paths.size(), 4u);
  for (const auto& p : run.frame_paths) EXPECT_TRUE(std::filesystem::exists(p)) << p;
  EXPECT_TRUE(std::filesystem::exists(run.strip_path));
  // Frame 0 lies on A, the last frame on B (up to the rounding of the points).
  for (std::size_t v = 0; v < run.frames[0].points.size(); v += 5) {
    EXPECT_LT(distance_to_surface(run.frames.front().points[v], run.a.disc), 1e-12) << v;
    EXPECT_LT(distance_to_surface(run.frames.back().points[v], run.b.disc), 1e-12) << v;
  }
  for (const auto& f : run.frames)
    for (const auto& n : f.normals) EXPECT_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-9);
  // The frames share the refinement's triangles: every OBJ has the same f lines.
  auto faces_of = [](const std::string& path) {
    std::ifstream in(path);
    std::string line, all;
    while (std::getline(in, line))
      if (line.rfind("f ", 0) == 0) all += line + "\n";
    return all;
  };
  const std::string f0 = faces_of(run.frame_paths.front());
  EXPECT_FALSE(f0.empty());
  for (const auto& p : run.frame_paths) EXPECT_EQ(faces_of(p), f0) << p;
  // The written frames are the ones in memory: the first OBJ's v lines.
  {
    std::ifstream in(run.frame_paths.front());
    std::string line;
    std::size_t v = 0;
    while (std::getline(in, line))
      if (line.rfind("v ", 0) == 0) {
        std::istringstream w(line.substr(2));
        std::array<double, 3> x{};
        w >> x[0] >> x[1] >> x[2];
        ASSERT_LT(v, run.frames.front().points.size());
        EXPECT_EQ(x, run.frames.front().points[v]) << v;
        ++v;
      }
    EXPECT_EQ(v, run.frames.front().points.size());
  }
  // Linear normals differ from the frames' only in between.
  o.normals = NormalInterpolation::Linear;
  MorphResult lin = make_morph(a, b, o, "s-t");
  EXPECT_EQ(lin.frames.front().normals, run.frames.front().normals);
  EXPECT_EQ(lin.frames.back().normals, run.frames.back().normals);
  EXPECT_NE(lin.frames[1].normals, run.frames[1].normals);
  o.frames = 1;
  EXPECT_THROW(morph(a, b, "s-t", out.string(), o), Unsupported);
  // Drawings inside polygons of their own cover no common square: refused
  // before any map is made or anything written.
  o.frames = 4;
  for (DrawingMethod m : {DrawingMethod::Fpp, DrawingMethod::Schnyder, DrawingMethod::WeightedSchnyder, DrawingMethod::Btt}) {
    o.unfold.draw.method = m;
    EXPECT_THROW(morph(a, b, "lattice", out.string(), o), Unsupported) << drawing_method_name(m);
    EXPECT_FALSE(std::filesystem::exists(out / "lattice.morph.json"));
  }
  std::filesystem::remove_all(out);
}
