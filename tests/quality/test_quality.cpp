// measure_quality against hand-computed maps.
#include <gtest/gtest.h>

#include <cmath>

#include "cutfold/quality/quality.hpp"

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
