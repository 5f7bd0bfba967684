// Exact point location against brute force (random points, points on edges
// and on vertices), and patchifying: every control point on the surface
// (judged from the written net by a test-side point-to-triangle distance),
// the boundary control points on the cut, patches over a sphere-like, a
// genus-1 and a genus-3 mesh of CGAL's data set, and the Hausdorff distance
// falling as the grid grows.
#include <gtest/gtest.h>

#include <CGAL/Random.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>

#include "cutfold/error.hpp"
#include "cutfold/locate/locate.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/patch/patch.hpp"
#include "cutfold/pipeline.hpp"
#include "point_distance.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {

using Vec3 = std::array<double, 3>;

// The v lines of a written OBJ.
std::vector<Vec3> obj_vertices(const std::string& path) {
  std::ifstream in(path);
  std::vector<Vec3> out;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("v ", 0) == 0) {
      std::istringstream ls(line.substr(2));
      Vec3 p;
      ls >> p[0] >> p[1] >> p[2];
      out.push_back(p);
    }
  return out;
}

UnfoldResult unfolded_plate(int genus) {
  PlateOptions o;
  o.genus = genus;
  o.resolution = 1;
  o.seed = 12345;
  return unfold(ClosedMesh::from(build_surface(generate_plate_surface(o))));
}

std::string data(const std::string& file) { return std::string(CUTFOLD_DATA_DIR) + "/" + file; }

}  // namespace

TEST(Locate, AgreesWithBruteForceOnRandomPointsEdgesAndVertices) {
  for (int genus : {0, 2}) {
    SCOPED_TRACE("genus " + std::to_string(genus));
    UnfoldResult u = unfolded_plate(genus);
    ASSERT_TRUE(u.certificate.bijective);
    PointLocator loc(u.disc, u.drawing);
    std::vector<std::array<mpq_class, 2>> points;
    std::mt19937_64 rng(7);
    auto q = [](long a, long b) {
      mpq_class r(a, b);
      r.canonicalize();
      return r;
    };
    for (int k = 0; k < 300; ++k)
      points.push_back({q(static_cast<long>(rng() % 100001), 100000), q(static_cast<long>(rng() % 100001), 100000)});
    const auto& uv = u.drawing.uv;
    std::size_t vertex_points = 0, edge_points = 0;
    for (std::size_t v = 0; v < uv.size(); v += 3, ++vertex_points)
      points.push_back({mpq_class(uv[v][0]), mpq_class(uv[v][1])});
    for (std::size_t f = 0; f < u.disc.triangles().size(); f += 2) {  // edge midpoints and thirds
      const auto& t = u.disc.triangles()[f];
      const mpq_class ax(uv[t[0]][0]), ay(uv[t[0]][1]), bx(uv[t[1]][0]), by(uv[t[1]][1]);
      points.push_back({(ax + bx) / 2, (ay + by) / 2});
      points.push_back({(2 * ax + bx) / 3, (2 * ay + by) / 3});
      edge_points += 2;
    }
    for (int i = 0; i <= 8; ++i) points.push_back({q(i, 8), mpq_class(0)});  // the square's sides and corners
    for (int i = 0; i <= 8; ++i) points.push_back({mpq_class(1), q(i, 8)});
    std::size_t on_edge = 0, on_vertex = 0;
    for (const auto& p : points) {
      const FaceLocation a = loc.locate(p[0], p[1]);
      const FaceLocation b = loc.locate_brute_force(p[0], p[1]);
      ASSERT_EQ(a.face, b.face) << p[0] << " " << p[1];
      // The coordinates reproduce the point exactly, from the drawing's own doubles.
      const auto& t = u.disc.triangles()[a.face];
      mpq_class x = 0, y = 0, sum = 0;
      for (int k = 0; k < 3; ++k) {
        EXPECT_GE(a.bary[k], 0);
        x += a.bary[k] * mpq_class(uv[t[k]][0]);
        y += a.bary[k] * mpq_class(uv[t[k]][1]);
        sum += a.bary[k];
      }
      EXPECT_EQ(x, p[0]);
      EXPECT_EQ(y, p[1]);
      EXPECT_EQ(sum, 1);
      on_edge += a.zeros() == 1;
      on_vertex += a.zeros() == 2;
    }
    // Every vertex point is on a vertex, every edge point on an edge.
    EXPECT_GE(on_vertex, vertex_points);
    EXPECT_GE(on_edge, edge_points);
    EXPECT_THROW(loc.locate(mpq_class(-1, 1000), mpq_class(1, 2)), Unsupported);
  }
}

TEST(Locate, WorksOnTheBigFloatsOfALadderDrawing) {
  // The paper's method on dino.off needs the precision ladder: the
  // locator reads the big floats, not their nearest doubles.
  UnfoldOptions paper;
  paper.cut.method = CutMethod::Paper;
  paper.draw.method = DrawingMethod::Tutte;
  paper.draw.weights = TutteWeights::Uniform;
  UnfoldResult u = unfold(load_connected_mesh(data("dino.off")), paper);
  ASSERT_TRUE(u.certificate.bijective);
  ASSERT_EQ(u.drawing.arithmetic, "bigfloat");
  ASSERT_FALSE(u.drawing.exact_uv.empty());
  PointLocator loc(u.disc, u.drawing);
  for (int j = 0; j <= 12; ++j)
    for (int i = 0; i <= 12; ++i) {
      mpq_class x(i, 12), y(j, 12);
      x.canonicalize();
      y.canonicalize();
      const FaceLocation a = loc.locate(x, y);
      ASSERT_EQ(a.face, loc.locate_brute_force(x, y).face);
      mpq_class px = 0, py = 0;
      const auto& t = u.disc.triangles()[a.face];
      for (int k = 0; k < 3; ++k) {
        px += a.bary[k] * loc.point(t[k])[0];
        py += a.bary[k] * loc.point(t[k])[1];
      }
      EXPECT_EQ(px, x);
      EXPECT_EQ(py, y);
    }
  // Every disc vertex: its exact big-float position is found on that vertex.
  for (std::uint32_t v = 0; v < u.disc.vertex_count(); v += 97) {
    const FaceLocation a = loc.locate(loc.point(v)[0], loc.point(v)[1]);
    EXPECT_EQ(a.zeros(), 2);
  }
  EXPECT_EQ(control_net(u, 10).points.size(), 100u);
}

TEST(Patch, DrawingsOffTheSquareAreRefused) {
  const fs::path dir = fs::temp_directory_path() / ("cutfold-patch-lattice-" + std::to_string(::getpid()));
  ConnectedMesh m = load_connected_mesh(data("cube.off"));
  PatchOptions o;
  o.grid = 8;
  for (DrawingMethod d : {DrawingMethod::Fpp, DrawingMethod::Schnyder, DrawingMethod::WeightedSchnyder, DrawingMethod::Btt}) {
    o.unfold.draw.method = d;
    EXPECT_THROW(patch(m, "cube", dir.string(), o), Unsupported) << drawing_method_name(d);
  }
  EXPECT_FALSE(fs::exists(dir / "cube.patch.json"));
  fs::remove_all(dir);
}

TEST(Patch, ControlPointsLieOnTheSurfaceAndTheBoundaryOnesOnTheCut) {
  const fs::path dir = fs::temp_directory_path() / ("cutfold-patch-" + std::to_string(::getpid()));
  ConnectedMesh m = load_connected_mesh(data("elk.off"));
  PatchOptions o;
  o.grid = 40;
  o.picture_size = 64;
  o.move = PatchMove{10, 12, {1, 2, 3}};
  PatchResult run = patch(m, "elk", dir.string(), o);
  const auto net = obj_vertices(run.net_path);
  ASSERT_EQ(net.size(), 40u * 40u);
  const auto& d = run.result.disc.data();
  double diag = run.report.diagonal;
  ASSERT_GT(diag, 0);
  for (std::size_t i = 0; i < net.size(); i += 7) {
    double best = 1e300;
    for (const auto& t : d.triangles)
      best = std::min(best, checker::point_triangle_distance(net[i], d.points[d.surface_vertex[t[0]]],
                                                    d.points[d.surface_vertex[t[1]]], d.points[d.surface_vertex[t[2]]]));
    EXPECT_LT(best, 1e-12 * diag) << "control point " << i;
  }
  // Boundary grid points: on a boundary edge (or vertex) of the disc, that is, on the cut.
  std::set<std::pair<std::uint32_t, std::uint32_t>> boundary_edges;
  for (std::size_t k = 0; k < d.boundary.size(); ++k)
    boundary_edges.insert({d.boundary[k], d.boundary[(k + 1) % d.boundary.size()]});
  std::set<std::uint32_t> boundary_vertices(d.boundary.begin(), d.boundary.end());
  const int n = run.net.n;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (i != 0 && j != 0 && i != n - 1 && j != n - 1) continue;
      const std::size_t at = static_cast<std::size_t>(j) * n + i;
      const auto& t = d.triangles[run.net.face[at]];
      std::vector<std::uint32_t> support;
      for (int k = 0; k < 3; ++k)
        if (run.net.bary[at][k] != 0) support.push_back(t[k]);
      ASSERT_GE(run.net.zeros[at], 1) << "grid point (" << i << ", " << j << ") is inside a face";
      if (support.size() == 1) {
        EXPECT_TRUE(boundary_vertices.count(support[0]));
      } else {
        ASSERT_EQ(support.size(), 2u);
        EXPECT_TRUE(boundary_edges.count({support[0], support[1]}) || boundary_edges.count({support[1], support[0]}))
            << "grid point (" << i << ", " << j << ") is not on the cut";
      }
    }
  // The files, and the report that the move changed the surface only near the point.
  for (const auto& p : {run.patch_path, run.moved_path, run.picture_path, run.json_path}) EXPECT_TRUE(fs::exists(p)) << p;
  const auto before = obj_vertices(run.patch_path), after = obj_vertices(run.moved_path);
  ASSERT_EQ(before.size(), after.size());
  std::size_t changed = 0;
  for (std::size_t i = 0; i < before.size(); ++i) changed += before[i] != after[i];
  EXPECT_GT(changed, 0u);
  EXPECT_LT(changed, before.size() / 20) << "a B-spline control point moves only its 4 x 4 spans";
  auto j = nlohmann::json::parse(std::ifstream(run.json_path));
  EXPECT_EQ(j["grid"], 40);
  EXPECT_LT(j["hausdorff_over_diagonal"]["two_sided"].get<double>(), 0.1);
  fs::remove_all(dir);
}

TEST(Patch, MeshesOfGenusZeroOneAndThreeGetPatchesCloseToThem) {
  for (const char* file : {"sphere.off", "torus_quad.off", "3torus.off"}) {
    SCOPED_TRACE(file);
    UnfoldResult u = unfold(load_connected_mesh(data(file)));
    ControlNet net = control_net(u, 30);
    Tessellation t = tessellate(net.points, 30, PatchSurface::BSpline, 88);
    PatchReport r = measure_patch(u, net, PatchSurface::BSpline, t);
    EXPECT_TRUE(std::isfinite(r.two_sided));
    EXPECT_LT(r.two_sided, 0.15);
    EXPECT_GT(r.spacing_max, 0);
    EXPECT_GT(r.gap_samples, 0u);
    // The default, Catmull-Rom, passes through every net point.
    for (int j = 0; j < 30; j += 7)
      for (int i = 0; i < 30; i += 5) {
        const auto p = patch_point(net.points, 30, PatchSurface::Interpolating, i / 29.0, j / 29.0);
        const auto& q = net.points[static_cast<std::size_t>(j) * 30 + i];
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], q[k], 1e-9 * r.diagonal);
      }
    Tessellation ti = tessellate(net.points, 30, PatchSurface::Interpolating, 88);
    EXPECT_LT(measure_patch(u, net, PatchSurface::Interpolating, ti).two_sided, 0.15);
    // The Bézier patch over the same net is smoother and farther.
    Tessellation b = tessellate(net.points, 30, PatchSurface::Bezier, 40);
    PatchReport rb = measure_patch(u, net, PatchSurface::Bezier, b);
    EXPECT_GE(rb.two_sided, r.two_sided * 0.5);
  }
}

TEST(Patch, HausdorffFallsAsTheGridGrowsOnASmoothObject) {
  UnfoldResult u = unfold(load_connected_mesh(data("sphere966.off")));
  double last = 1e300;
  for (int n : {10, 20, 40, 70}) {
    ControlNet net = control_net(u, n);
    PatchReport r = measure_patch(u, net, PatchSurface::BSpline, tessellate(net.points, n, PatchSurface::BSpline, 3 * (n - 1) + 1));
    EXPECT_LT(r.two_sided, last) << "N = " << n;
    last = r.two_sided;
  }
}

// The Hausdorff sampling is seeded: a report is the same on every run,
// whatever was drawn from CGAL's default random generator before.
TEST(Patch, TheReportIsTheSameOnEveryRun) {
  UnfoldResult u = unfold(load_connected_mesh(data("elk.off")));
  ControlNet net = control_net(u, 20);
  const Tessellation t = tessellate(net.points, 20, PatchSurface::Interpolating, 58);
  const PatchReport first = measure_patch(u, net, PatchSurface::Interpolating, t);
  for (int i = 0; i < 100; ++i) CGAL::get_default_random().get_double();
  const PatchReport second = measure_patch(u, net, PatchSurface::Interpolating, t);
  EXPECT_EQ(first.patch_to_surface, second.patch_to_surface);
  EXPECT_EQ(first.surface_to_patch, second.surface_to_patch);
}

TEST(Patch, RefusesASmallGridAndAMoveOutsideTheNet) {
  ConnectedMesh m = load_connected_mesh(data("sphere.off"));
  PatchOptions o;
  o.grid = 3;
  EXPECT_THROW(patch(m, "s", (fs::temp_directory_path() / "cutfold-patch-refuse").string(), o), Unsupported);
  o.grid = 10;
  o.move = PatchMove{10, 0, {0, 0, 0}};
  EXPECT_THROW(patch(m, "s", (fs::temp_directory_path() / "cutfold-patch-refuse").string(), o), Unsupported);
  EXPECT_FALSE(fs::exists(fs::temp_directory_path() / "cutfold-patch-refuse" / "s.patch.json"));
}

// The target's diagnosis, checked by brute force: each direction's worst
// vertex and its distance to every triangle of the other mesh, the map's
// density around it from the drawing, and the stated cause rule. A grid of
// 10 on a real genus-2 mesh misses the 2% target.
TEST(Patch, TheTargetSaysWhereThePatchMissesAndWhy) {
  UnfoldResult u = unfold(load_connected_mesh(data("elk.off")));
  const int n = 10, R = 28;
  ControlNet net = control_net(u, n);
  Tessellation t = tessellate(net.points, n, PatchSurface::Interpolating, R);
  PatchReport r = measure_patch(u, net, PatchSurface::Interpolating, t);
  EXPECT_EQ(r.target_met, r.two_sided <= 0.02);
  ASSERT_FALSE(r.target_met) << r.two_sided;
  EXPECT_NE(target_text(r).find("not met"), std::string::npos) << target_text(r);
  const auto& d = u.disc.data();
  const auto& uv = u.drawing.uv;
  auto surface = [&](std::uint32_t v) { return d.points[d.surface_vertex[v]]; };
  // Surface -> patch, over the disc's vertices.
  double worst = 0;
  std::uint32_t at = 0;
  for (std::uint32_t v = 0; v < uv.size(); ++v) {
    double best = 1e300;
    for (const auto& f : t.faces)
      best = std::min(best, checker::point_triangle_distance(surface(v), t.points[f[0]], t.points[f[1]], t.points[f[2]]));
    if (best > worst) worst = best, at = v;
  }
  EXPECT_NEAR(r.worst_surface.distance, worst / r.diagonal, 1e-9);
  EXPECT_LE(r.worst_surface.distance, r.surface_to_patch * (1 + 1e-9) + 1e-12);
  // Its point, its place in the square and the density of its faces.
  double uv_total = 0, area_total = 0, uv_around = 0, area_around = 0;
  for (const auto& f : d.triangles) {
    const Vec3 a = surface(f[0]), b = surface(f[1]), c = surface(f[2]);
    const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
    const Vec3 x{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double area = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / 2;
    const auto &p = uv[f[0]], &q = uv[f[1]], &s = uv[f[2]];
    const double uv_area = std::abs((q[0] - p[0]) * (s[1] - p[1]) - (q[1] - p[1]) * (s[0] - p[0])) / 2;
    uv_total += uv_area, area_total += area;
    if (f[0] == at || f[1] == at || f[2] == at) uv_around += uv_area, area_around += area;
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(r.worst_surface.point[k], surface(at)[k]);
  EXPECT_EQ(r.worst_surface.square[0], uv[at][0]);
  EXPECT_EQ(r.worst_surface.square[1], uv[at][1]);
  EXPECT_NEAR(r.worst_surface.density, (uv_around / uv_total) / (area_around / area_total),
              1e-9 * r.worst_surface.density);
  // Patch -> surface, over the tessellation's points.
  worst = 0;
  std::size_t q_at = 0;
  for (std::size_t q = 0; q < t.points.size(); ++q) {
    double best = 1e300;
    for (const auto& f : d.triangles)
      best = std::min(best, checker::point_triangle_distance(t.points[q], surface(f[0]), surface(f[1]), surface(f[2])));
    if (best > worst) worst = best, q_at = q;
  }
  EXPECT_NEAR(r.worst_patch.distance, worst / r.diagonal, 1e-9);
  EXPECT_DOUBLE_EQ(r.worst_patch.square[0], static_cast<double>(q_at % R) / (R - 1));
  EXPECT_DOUBLE_EQ(r.worst_patch.square[1], static_cast<double>(q_at / R) / (R - 1));
  // The cause rule, in its documented order.
  for (const PatchReport::Worst* w : {&r.worst_surface, &r.worst_patch}) {
    const double edge = std::min({w->square[0], 1 - w->square[0], w->square[1], 1 - w->square[1]});
    EXPECT_NEAR(w->boundary_cells, edge * (n - 1), 1e-12);
    EXPECT_EQ(w->cause, edge * (n - 1) <= 1 ? "cut" : w->density < 0.25 ? "compressed" : "detail");
  }
}
