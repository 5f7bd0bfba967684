// The optimizer's multilevel start (docs/multilevel.md): the proxy is a
// disc with the disc's boundary, the proxy's drawing carried back is the
// drawing it came from, the Tutte drawing with a target's mean value
// coordinates is that target and unfolds a folded one, and on real meshes
// the map started from a proxy is certified (by the independent checker on
// the written files), as good as the single-level map within a stated
// tolerance, and the same on every run.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/draw/multilevel.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/texture/texture.hpp"
#include "disc_map.hpp"
#include "generated.hpp"
#include "independent_checker.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {
// A generated plate of the given genus, opened, its chords split, on the
// square, with its uniform Tutte drawing (certified).
struct PlateDisc {
  Disc disc;
  BoundaryPlacement placement;
  Drawing drawing;
};
PlateDisc plate(int genus, int resolution, std::uint64_t seed) {
  PlateDisc p{split_chords(opened_plate(genus, resolution, seed)).disc, {}, {}};
  p.placement = place_boundary(p.disc, BoundaryShape::Square);
  p.drawing = tutte_drawing(p.disc, p.placement, TutteWeights::MeanValue);
  return p;
}

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The default texture map of a CGAL mesh, with the multilevel start from
// `from_faces` faces on (0: off) and a proxy of about `proxy` interior
// vertices, from any Tutte start above energy 8 (twice an isometry's; the
// default asks for 15, and the polish of the single-level run for 1000, a
// degenerate start).
TextureResult map_of(const std::string& name, std::size_t from_faces, std::size_t proxy, const fs::path& dir) {
  TextureOptions o;
  o.picture_size = 64;
  o.unfold.draw.multilevel.from_faces = from_faces;
  o.unfold.draw.multilevel.proxy_vertices = proxy;
  o.unfold.draw.multilevel.proxy_share = 0;  // the stated size, not a share of the disc
  o.unfold.draw.multilevel.from_energy = 8;
  o.unfold.draw.polish_first_energy = 8;
  o.unfold.draw.polish_first_faces = std::numeric_limits<std::size_t>::max();  // the single-level run as by default
  return texture(load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/" + name), "map", dir.string(), o);
}
}  // namespace

TEST(Multilevel, TheProxyIsADiscWithTheDiscsBoundaryAndCorners) {
  for (bool spaced : {false, true}) {
    SCOPED_TRACE(spaced ? "spaced boundary" : "every boundary vertex");
    const PlateDisc p = plate(2, 3, 7);
    ASSERT_TRUE(certify_drawing(p.disc, p.drawing, &p.placement).bijective);
    MultilevelOptions mo;
    mo.proxy_vertices = p.disc.vertex_count() / 10;
    ProxyAttempt a = disc_proxy(p.disc, p.placement, p.drawing, mo, spaced);
    ASSERT_EQ(a.proxy.size(), 1u) << a.why;
    const DiscProxy& x = a.proxy.front();
    EXPECT_LT(x.disc.vertex_count(), p.disc.vertex_count() / 3);
    EXPECT_GE(x.ring, 1);
    // Its boundary is the kept boundary positions, in order, the corners
    // among them, each placed where the disc's placement has it.
    ASSERT_EQ(x.disc.boundary().size(), x.kept.size());
    if (!spaced) {
      EXPECT_EQ(x.kept.size(), p.disc.boundary().size());
    }
    for (std::size_t i = 0; i < x.kept.size(); ++i) {
      EXPECT_EQ(x.disc_vertex[x.disc.boundary()[i]], p.disc.boundary()[x.kept[i]]);
      EXPECT_EQ(x.placement.uv[i], p.placement.uv[x.kept[i]]);
      if (i > 0) {
        EXPECT_LT(x.kept[i - 1], x.kept[i]);
      }
    }
    for (int c = 0; c < 4; ++c) EXPECT_EQ(x.kept[x.placement.corners[c]], p.placement.corners[c]);
    // The proxy in the drawing's positions is itself a certified drawing
    // (the independent checker: a disc, every face positive, a simple boundary).
    Drawing at;
    for (std::uint32_t v : x.disc_vertex) at.uv.push_back(p.drawing.uv[v]);
    const auto verdict = checker::check_map(obj_map(x.disc, at));
    EXPECT_TRUE(verdict.bijective) << verdict.why;
  }
}

TEST(Multilevel, TheProxyIsAShareOfTheDiscAndRefusesAFaceFlatOnTheSurface) {
  const PlateDisc p = plate(1, 3, 5);
  const std::size_t interior = p.disc.vertex_count() - p.disc.boundary().size();
  MultilevelOptions mo;
  mo.proxy_vertices = interior;  // no cap but the share
  mo.proxy_share = 0.1;
  EXPECT_EQ(proxy_target(p.disc, mo), interior / 10);
  ProxyAttempt a = disc_proxy(p.disc, p.placement, p.drawing, mo, true);
  ASSERT_EQ(a.proxy.size(), 1u) << a.why;
  EXPECT_FALSE(a.degenerate_face);
  const DiscProxy& x = a.proxy.front();
  EXPECT_LE(x.disc.vertex_count() - x.disc.boundary().size(), interior / 10 + interior / 20);
  // Every proxy face spans area on the surface (its points' own triangle).
  const auto& pd = x.disc.data();
  double total = 0, least = std::numeric_limits<double>::infinity();
  for (const auto& t : pd.triangles) {
    const auto &a0 = pd.points[pd.surface_vertex[t[0]]], &a1 = pd.points[pd.surface_vertex[t[1]]],
               &a2 = pd.points[pd.surface_vertex[t[2]]];
    const double u[3] = {a1[0] - a0[0], a1[1] - a0[1], a1[2] - a0[2]}, v[3] = {a2[0] - a0[0], a2[1] - a0[1], a2[2] - a0[2]};
    const double c[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double area = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    total += area;
    least = std::min(least, area);
  }
  EXPECT_GT(least, 1e-6 * total / static_cast<double>(pd.triangles.size()));
  // The same disc with every surface point pressed onto one line: each
  // proxy face is flat on the surface, on every ring tried, so no proxy,
  // and why says so (the optimizer would press such a face to a point).
  DiscData flat = p.disc.data();
  for (auto& q : flat.points) q = {q[0] + 2 * q[1] + 3 * q[2], 0.0, 0.0};
  const Disc line = Disc::make(std::move(flat), "test");
  const ProxyAttempt b = disc_proxy(line, p.placement, p.drawing, mo, true);
  EXPECT_TRUE(b.proxy.empty());
  EXPECT_TRUE(b.degenerate_face);
  EXPECT_NE(b.why.find("degenerate on the surface"), std::string::npos) << b.why;
}

TEST(Multilevel, CarryingTheDrawingsOwnPositionsGivesTheDrawingBack) {
  // The proxy's vertices where the drawing has them: the piecewise linear
  // map is the identity, so every vertex comes back to its own position
  // (up to rounding in the barycentric coordinates).
  const PlateDisc p = plate(1, 3, 3);
  MultilevelOptions mo;
  mo.proxy_vertices = p.disc.vertex_count() / 8;
  ProxyAttempt a = disc_proxy(p.disc, p.placement, p.drawing, mo, true);
  ASSERT_EQ(a.proxy.size(), 1u) << a.why;
  std::vector<std::array<double, 2>> at;
  for (std::uint32_t v : a.proxy.front().disc_vertex) at.push_back(p.drawing.uv[v]);
  const auto carried = carry_drawing(p.disc, p.placement, p.drawing, a.proxy.front(), at);
  double worst = 0;
  for (std::size_t v = 0; v < carried.size(); ++v)
    worst = std::max({worst, std::abs(carried[v][0] - p.drawing.uv[v][0]), std::abs(carried[v][1] - p.drawing.uv[v][1])});
  EXPECT_LT(worst, 1e-12);
  // The boundary stays on its sides exactly.
  const std::vector<int> side = square_sides(p.placement);
  for (std::size_t i = 0; i < p.disc.boundary().size(); ++i) {
    if (side[i] < 0) continue;
    const auto& q = carried[p.disc.boundary()[i]];
    const double fixed = side[i] == 0 ? q[1] : side[i] == 1 ? q[0] : side[i] == 2 ? q[1] : q[0];
    EXPECT_EQ(fixed, side[i] == 0 || side[i] == 3 ? 0.0 : 1.0) << "boundary position " << i;
  }
}

TEST(Multilevel, TutteWithATargetsMeanValueCoordinatesIsTheTargetAndUnfoldsAFold) {
  const PlateDisc p = plate(2, 3, 11);
  // An embedding as target: the solution is the target.
  std::size_t surface_rows = 99;
  TutteSolver same(p.disc, p.drawing, &surface_rows);
  const Drawing back = same.solve_double();
  EXPECT_EQ(surface_rows, 0u);
  double worst = 0;
  for (std::size_t v = 0; v < back.uv.size(); ++v)
    worst = std::max({worst, std::abs(back.uv[v][0] - p.drawing.uv[v][0]), std::abs(back.uv[v][1] - p.drawing.uv[v][1])});
  EXPECT_LT(worst, 1e-10);
  // A folded target (some interior vertices mirrored through the centre):
  // the solution is an embedding all the same (positive weights, convex
  // boundary), judged by the independent checker.
  Drawing folded = p.drawing;
  std::vector<char> on_boundary(p.disc.vertex_count(), 0);
  for (auto b : p.disc.boundary()) on_boundary[b] = 1;
  for (std::size_t v = 0, k = 0; v < folded.uv.size(); ++v)
    if (!on_boundary[v] && k++ % 7 == 0) folded.uv[v] = {1 - folded.uv[v][0], 1 - folded.uv[v][1]};
  ASSERT_FALSE(certify_drawing(p.disc, folded, &p.placement).bijective);
  TutteSolver toward(p.disc, folded, &surface_rows);
  EXPECT_GT(surface_rows, 0u);
  const Drawing unfolded = toward.solve_double();
  const auto verdict = checker::check_map(obj_map(p.disc, unfolded));
  EXPECT_TRUE(verdict.bijective) << verdict.why;
}

TEST(Multilevel, RealMeshesStartedFromAProxyAreCertifiedAsGoodAndRepeatable) {
  // camel (19.5k faces) and man (35k), each with a proxy of about 1500
  // interior vertices, against the single-level map of the same mesh.
  for (const char* name : {"camel.off", "man.off"}) {
    SCOPED_TRACE(name);
    const fs::path dir = fs::temp_directory_path() / ("cutfold-multilevel-" + std::to_string(::getpid()));
    const TextureResult single = map_of(name, 0, 0, dir / "single");
    const TextureResult multi = map_of(name, 2000, 1500, dir / "multi");
    ASSERT_TRUE(single.result.certificate.bijective);
    ASSERT_TRUE(multi.result.certificate.bijective);
    const MultilevelStats& m = multi.result.drawn.multilevel;
    EXPECT_FALSE(single.result.drawn.multilevel.ran);
    ASSERT_TRUE(m.ran);
    ASSERT_TRUE(m.carried) << m.why;
    EXPECT_GT(m.proxy_faces, 1000u);  // about 3000, or fewer from a wider ring (a face flat on the surface refused)
    EXPECT_LT(m.proxy_faces, multi.result.disc.triangles().size() / 3);
    EXPECT_NE(multi.result.drawing.method.find("a proxy of"), std::string::npos) << multi.result.drawing.method;
    EXPECT_TRUE(multi.result.float32_bijective);
    // The written files, judged by the independent checker.
    const auto verdict = checker::check_map(checker::read_obj_map(multi.obj_path, multi.exact_uv_path));
    EXPECT_TRUE(verdict.bijective) << verdict.why;
    // As good as the single-level map: L2 within 5%, and no starved face
    // more than it has.
    EXPECT_LE(multi.result.quality.l2_stretch, 1.05 * single.result.quality.l2_stretch);
    EXPECT_LE(multi.result.quality.starved_faces, single.result.quality.starved_faces);
    // The same map on a second run, byte for byte.
    const TextureResult again = map_of(name, 2000, 1500, dir / "again");
    EXPECT_EQ(file_text(multi.obj_path), file_text(again.obj_path));
    fs::remove_all(dir);
  }
}

TEST(Multilevel, FoldsUntangledWhereTheyAreGiveACertifiedRepeatableMap) {
  // The default proxy of man.off (35k faces), whose carried drawing folds,
  // with the folds untangled where they are first (by default only on
  // discs of 200k faces or more, MultilevelOptions::local_folds_from_faces),
  // and the repeated with the whole-disc Tutte repair alone: each written
  // map passes the independent checker, and each is repeatable.
  for (const bool local_first : {true, false}) {
    SCOPED_TRACE(local_first ? "untangled where they are first" : "the Tutte repair");
    const fs::path dir = fs::temp_directory_path() / ("cutfold-folds-" + std::to_string(::getpid()));
    TextureOptions o;
    o.picture_size = 64;
    o.unfold.draw.multilevel.local_folds_from_faces = local_first ? 0 : std::numeric_limits<std::size_t>::max();
    o.unfold.draw.multilevel.local_folds = std::numeric_limits<std::size_t>::max();
    const auto mesh = load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/man.off");
    const TextureResult first = texture(mesh, "map", (dir / "first").string(), o);
    const MultilevelStats& m = first.result.drawn.multilevel;
    ASSERT_TRUE(m.ran);
    ASSERT_TRUE(m.carried) << m.why;
    ASSERT_GT(m.folded, 0u);
    if (local_first) {
      EXPECT_TRUE(m.fold_repair == "local" || m.fold_repair == "tutte") << m.fold_repair;
    } else {
      EXPECT_EQ(m.fold_repair, "tutte");
    }
    EXPECT_LT(m.carried_energy, m.start_energy);
    const auto verdict = checker::check_map(checker::read_obj_map(first.obj_path, first.exact_uv_path));
    EXPECT_TRUE(verdict.bijective) << verdict.why;
    EXPECT_TRUE(first.result.float32_bijective);
    const TextureResult again = texture(mesh, "map", (dir / "again").string(), o);
    EXPECT_EQ(file_text(first.obj_path), file_text(again.obj_path));
    fs::remove_all(dir);
  }
}
