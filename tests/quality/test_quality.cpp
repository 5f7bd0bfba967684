// measure_quality against hand-computed maps.
#include <gtest/gtest.h>

#include <cmath>

#include "cutfold/error.hpp"
#include "cutfold/certify/uv_map.hpp"
#include "cutfold/quality/quality.hpp"
#include "shapes.hpp"

using namespace cutfold;

namespace {
// Two triangles making the square [0,1]^2 in 3D (z = 0), with disc
// vertices 0..3 at the corners.
Disc square_disc() {
  DiscData d;
  d.triangles = {{0, 1, 2}, {0, 2, 3}};
  d.boundary = {0, 1, 2, 3};
  d.surface_vertex = {0, 1, 2, 3};
  d.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  d.input_vertex = {0, 1, 2, 3};
  d.mesh_vertices = 4;
  return Disc::make(d, "test");
}
}  // namespace

TEST(Quality, IsometryAndScaleHaveStretchOne) {
  Disc d = square_disc();
  for (double s : {1.0, 0.25}) {
    QualityReport q = measure_quality(d, {{0, 0}, {s, 0}, {s, s}, {0, s}});
    EXPECT_NEAR(q.l2_stretch, 1.0, 1e-12);
    EXPECT_NEAR(q.linf_stretch, 1.0, 1e-12);
    EXPECT_NEAR(q.area_distortion, 1.0, 1e-12);
    EXPECT_NEAR(q.angle_distortion_max, 1.0, 1e-12);
    EXPECT_EQ(q.starved_faces, 0u);
  }
}

TEST(Quality, AnisotropicScaleMatchesTheFormula) {
  // uv = (2x, y/2) ... scaled to equal area: singular values of uv -> 3D
  // are 1/2 and 2, so L2 = sqrt((4 + 1/4) / 2), Linf = 2, angle ratio 4.
  Disc d = square_disc();
  QualityReport q = measure_quality(d, {{0, 0}, {2, 0}, {2, 0.5}, {0, 0.5}});
  EXPECT_NEAR(q.l2_stretch, std::sqrt((4 + 0.25) / 2), 1e-12);
  EXPECT_NEAR(q.linf_stretch, 2.0, 1e-12);
  EXPECT_NEAR(q.angle_distortion_mean, 4.0, 1e-12);
}

TEST(Quality, ASurfaceSliverHasItsFiniteAngleDistortion) {
  // The surface triangle (0,0,0), (1,0,0), (1/2, h, 0) drawn as the
  // equilateral triangle of side 1: uv -> surface has singular values 1 and
  // h / (sqrt(3) / 2), so the angle distortion is sqrt(3) / (2 h) however
  // small h is (CSG output is full of such slivers).
  const double r3 = std::sqrt(3.0) / 2;
  for (double h : {1e-3, 1e-9, 1e-14}) {
    const MappedTriangle t{{{{0, 0, 0}, {1, 0, 0}, {0.5, h, 0}}}, {{{0, 0}, {1, 0}, {0.5, r3}}}};
    const QualityReport q = measure_quality(std::vector<MappedTriangle>{t});
    EXPECT_NEAR(q.angle_distortion_mean / (r3 / h), 1.0, 1e-9) << "h = " << h;
    EXPECT_NEAR(q.angle_distortion_max / (r3 / h), 1.0, 1e-9) << "h = " << h;
  }
}

TEST(Quality, StarvedAndDegenerateFaces) {
  Disc d = square_disc();
  // Vertex 2 pulled almost onto the diagonal 0-3... triangle 0,1,2 keeps
  // area, triangle 0,2,3 shrinks to 1e-4 of its share.
  QualityReport q = measure_quality(d, {{0, 0}, {1, 0}, {1e-4, 1}, {0, 1}});
  EXPECT_EQ(q.starved_faces, 1u);
  EXPECT_EQ(q.degenerate_faces, 0u);
  QualityReport z = measure_quality(d, {{0, 0}, {1, 0}, {0, 1}, {0, 1}});
  EXPECT_EQ(z.degenerate_faces, 1u);
  EXPECT_TRUE(std::isinf(z.l2_stretch));
}

namespace {
// A file-style map: positions, uv and polygons given as corner lists.
UvMap uv_map(std::vector<std::array<double, 3>> positions, std::vector<std::array<double, 2>> uv,
             const std::vector<std::vector<std::uint32_t>>& polygons) {
  UvMap m;
  m.source = "test.obj";
  m.positions = std::move(positions);
  m.uv = std::move(uv);
  for (const auto& p : polygons) m.add_polygon(p, p, -1);
  return m;
}
}  // namespace

// A right triangle twice as long in 3D along u as in uv: the map's singular
// values are 2 and 1, times sqrt(A2 / A3) = sqrt(1/2) after scaling, so
// L2 = sqrt((2 + 1/2) / 2), Linf = sqrt(2), angle distortion 2.
TEST(Quality, AnyToolsMapByHand) {
  const UvMap m = uv_map({{0, 0, 0}, {2, 0, 0}, {0, 1, 0}}, {{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 2}});
  const QualityReport q = measure_quality(m);
  EXPECT_EQ(q.faces, 1u);
  EXPECT_NEAR(q.l2_stretch, std::sqrt(1.25), 1e-12);
  EXPECT_NEAR(q.linf_stretch, std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(q.angle_distortion_max, 2.0, 1e-12);
  EXPECT_NEAR(q.surface_area, 1.0, 1e-12);
  EXPECT_EQ(q.degenerate_faces, 0u);
}

// A quad is split by a fan into two triangles; mirroring the uv (v -> -v)
// measures the same, it is not counted as flipped.
TEST(Quality, AnyToolsMapQuadAndMirror) {
  const std::vector<std::array<double, 3>> P{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const UvMap m = uv_map(P, {{0, 0}, {0.5, 0}, {0.5, 0.5}, {0, 0.5}}, {{0, 1, 2, 3}});
  const QualityReport q = measure_quality(m);
  EXPECT_EQ(q.faces, 2u);
  EXPECT_NEAR(q.l2_stretch, 1.0, 1e-12);
  EXPECT_NEAR(q.area_distortion, 1.0, 1e-12);
  const UvMap mirrored = uv_map(P, {{0, 0}, {0.5, 0}, {0.5, -0.5}, {0, -0.5}}, {{0, 1, 2, 3}});
  const QualityReport r = measure_quality(mirrored);
  EXPECT_EQ(r.degenerate_faces, 0u);
  EXPECT_NEAR(r.l2_stretch, 1.0, 1e-12);
  // One face folded against the other: degenerate, infinite stretch.
  const UvMap folded = uv_map(P, {{0, 0}, {1, 0}, {1, 1}, {2, 0}}, {{0, 1, 2}, {0, 2, 3}});
  const QualityReport f = measure_quality(folded);
  EXPECT_EQ(f.degenerate_faces, 1u);
  EXPECT_TRUE(std::isinf(f.l2_stretch));
}

TEST(Quality, AnyToolsMapIndexOutsideIsBadIndex) {
  UvMap m = uv_map({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 0}, {1, 0}, {0, 1}}, {{0, 1, 2}});
  m.corner_vt[2] = 7;
  try {
    measure_quality(m);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::BadIndex);
    EXPECT_NE(std::string(e.what()).find("test.obj"), std::string::npos);
  }
}

namespace {
// The strip drawn by scaling each axis onto the unit square.
std::vector<std::array<double, 2>> stretched_onto_square(const Disc& disc, double width, double height) {
  std::vector<std::array<double, 2>> uv;
  for (std::uint32_t v = 0; v < disc.vertex_count(); ++v) {
    const auto& p = disc.data().points[disc.data().surface_vertex[v]];
    uv.push_back({p[0] / width, p[1] / height});
  }
  return uv;
}
}  // namespace

TEST(Quality, TheSeamFloorOfAStripIsItsBoundarySharedOutOverTheSquare) {
  // n x 2 cells: every boundary edge has length h and its face area h^2/2
  // (two faces at the far corners have two boundary edges), the square's
  // perimeter^2 / area is 16, so the floor is close to
  // sqrt((2 (n + m))^3 / (64 n^2 m^2)); drawn by scaling the axes, the
  // strip's L2 stretch is sqrt((n/m + m/n) / 2).
  const int n = 200, m = 2;
  const Disc d = strip_disc(n, m, 0.01);
  const auto uv = stretched_onto_square(d, n * 0.01, m * 0.01);
  const QualityReport q = measure_quality(d, uv);
  const double expected = std::sqrt(std::pow(2.0 * (n + m), 3) / (64.0 * n * n * m * m));
  EXPECT_NEAR(q.l2_floor / expected, 1.0, 0.01);
  EXPECT_GT(q.l2_floor, 2.5);
  EXPECT_NEAR(q.l2_stretch, std::sqrt((double(n) / m + double(m) / n) / 2), 1e-9);
  EXPECT_LE(q.l2_floor, q.l2_stretch);
  // The same disc, its surface scaled by 7 and its drawing by 1/2: the same floor.
  DiscData big = d.data();
  for (auto& p : big.points)
    for (double& c : p) c *= 7;
  auto half = uv;
  for (auto& p : half)
    for (double& c : p) c /= 2;
  EXPECT_NEAR(measure_quality(Disc::make(big, "strip x7"), half).l2_floor / q.l2_floor, 1.0, 1e-12);
  // A square of cells: a short boundary, no floor above the trivial 1.
  const Disc square = strip_disc(20, 20, 0.05);
  EXPECT_EQ(measure_quality(square, stretched_onto_square(square, 1, 1)).l2_floor, 1.0);
}
