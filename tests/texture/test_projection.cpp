// The paper's Figure 1 baselines (texture --projection): each projection on
// a convex and a non-convex surface, its verdict checked on the written OBJ
// against a brute-force exact checker that shares no code with certify.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/texture/texture.hpp"
#include "independent_checker.hpp"
#include "overlap_checker.hpp"

namespace {

using namespace cutfold;
constexpr double kPi = std::numbers::pi;

// A latitude-longitude ellipsoid with semi-axes a > b > c along x, y, z:
// poles on x, `rings` bands, `segments` columns, the columns half a step
// off the y axis (so that no vertex lies on the sphere mapping's seam).
PolygonSoup ellipsoid(int rings, int segments, double a, double b, double c) {
  PolygonSoup s;
  s.source = "ellipsoid";
  s.points.push_back({a, 0, 0});
  for (int i = 1; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = kPi * i / rings, ph = 2 * kPi * (j + 0.5) / segments;
      s.points.push_back({a * std::cos(th), b * std::sin(th) * std::cos(ph), c * std::sin(th) * std::sin(ph)});
    }
  s.points.push_back({-a, 0, 0});
  const auto south = static_cast<std::uint32_t>(s.points.size() - 1);
  auto ring = [&](int i, int j) { return static_cast<std::uint32_t>(1 + (i - 1) * segments + (j % segments)); };
  auto tri = [&](std::uint32_t p, std::uint32_t q, std::uint32_t r) {
    s.indices.insert(s.indices.end(), {p, q, r});
    s.offsets.push_back(static_cast<std::uint32_t>(s.indices.size()));
    s.polygon_line.push_back(-1);
  };
  for (int j = 0; j < segments; ++j) tri(0, ring(1, j), ring(1, j + 1));
  for (int i = 1; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      tri(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      tri(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  for (int j = 0; j < segments; ++j) tri(south, ring(rings - 1, j + 1), ring(rings - 1, j));
  s.point_line.assign(s.points.size(), -1);
  return s;
}

// A torus (not star-shaped about its centre, not convex).
PolygonSoup torus(int around, int tube, double R, double r) {
  PolygonSoup s;
  s.source = "torus";
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = 2 * kPi * i / around, v = 2 * kPi * j / tube;
      s.points.push_back({(R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u), r * std::sin(v)});
    }
  auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % around) * tube + (j % tube)); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j)
      for (auto t : {std::array<std::uint32_t, 3>{at(i, j), at(i + 1, j), at(i + 1, j + 1)},
                     std::array<std::uint32_t, 3>{at(i, j), at(i + 1, j + 1), at(i, j + 1)}}) {
        s.indices.insert(s.indices.end(), t.begin(), t.end());
        s.offsets.push_back(static_cast<std::uint32_t>(s.indices.size()));
        s.polygon_line.push_back(-1);
      }
  s.point_line.assign(s.points.size(), -1);
  return s;
}

// The vt of an OBJ as every reader takes them: the nearest double to each
// decimal (std::strtod), held exactly. (The decimals themselves are not the
// map: the written text is the shortest decimal that reads back as the
// double, and near a degenerate pair the two can disagree.)
std::vector<std::array<mpq_class, 2>> vt_as_doubles(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::array<mpq_class, 2>> vt;
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("vt ", 0) != 0) continue;
    char* end = nullptr;
    const double u = std::strtod(line.c_str() + 3, &end);
    const double v = std::strtod(end, nullptr);
    vt.push_back({mpq_class(u), mpq_class(v)});
  }
  return vt;
}

struct Checked {
  ProjectionResult run;
  bool brute_injective = false;
  std::size_t brute_overlaps = 0;
  UvMapVerdict from_file;
};

// Projects, writes, and judges the written OBJ three ways: the run's own
// verdict, certify on the file read back, the brute-force checker.
Checked project_and_check(const PolygonSoup& soup, Projection p, const std::string& tag) {
  const auto dir = std::filesystem::temp_directory_path() / ("cutfold-projection-" + tag);
  std::filesystem::remove_all(dir);
  const ConnectedMesh mesh = ConnectedMesh::from(build_surface(soup));
  TextureOptions o;
  o.picture_size = 64;
  Checked c;
  c.run = texture_by_projection(mesh, tag, dir.string(), p, o);
  const std::string obj = (dir / (tag + ".obj")).string();
  const checker::ObjMap m = checker::read_obj_map(obj);
  checker::SmallMap small;
  small.uv = vt_as_doubles(obj);
  EXPECT_EQ(small.uv.size(), m.vt.size());
  small.uv_faces = m.ft;
  small.v_faces = m.fv;
  c.brute_injective = checker::brute_force_injective(small);
  c.brute_overlaps = checker::brute_force_overlapping_pairs(small);
  c.from_file = certify_uv_map(read_uv_map(obj));
  std::filesystem::remove_all(dir);
  return c;
}

TEST(Projection, SphereAndCubeOfAConvexSurfaceAreInjective) {
  const PolygonSoup e = ellipsoid(10, 20, 2.0, 1.3, 1.0);
  for (Projection p : {Projection::Sphere, Projection::Cube}) {
    const Checked c = project_and_check(e, p, std::string("convex-") + name_in(projection_names(), p));
    SCOPED_TRACE(name_in(projection_names(), p));
    EXPECT_TRUE(c.run.verdict.injective);
    EXPECT_TRUE(c.from_file.injective);
    EXPECT_TRUE(c.brute_injective);
    EXPECT_EQ(c.brute_overlaps, 0u);
    EXPECT_LT(c.run.reused_share, 1e-3);
    EXPECT_TRUE(std::isfinite(c.run.quality.l2_stretch));
  }
}

TEST(Projection, PlanarOfAClosedConvexSurfaceOverlapsFrontOnBack) {
  const Checked c = project_and_check(ellipsoid(10, 20, 2.0, 1.3, 1.0), Projection::Planar, "convex-planar");
  EXPECT_FALSE(c.run.verdict.injective);
  EXPECT_FALSE(c.from_file.injective);
  EXPECT_FALSE(c.brute_injective);
  EXPECT_GT(c.brute_overlaps, 0u);
  EXPECT_EQ(c.run.verdict.overlapping_pairs, c.brute_overlaps);
  EXPECT_EQ(c.from_file.overlapping_pairs, c.brute_overlaps);
  // Front and back lie on each other: about half of the drawn area is over other faces.
  EXPECT_GT(c.run.reused_share, 0.4);
  EXPECT_LT(c.run.reused_share, 0.6);
}

TEST(Projection, EveryProjectionOfATorusIsRefusedWithTheCheckersOverlapCount) {
  const PolygonSoup t = torus(20, 10, 2.0, 0.7);
  for (Projection p : {Projection::Planar, Projection::Sphere, Projection::Cube}) {
    const Checked c = project_and_check(t, p, std::string("torus-") + name_in(projection_names(), p));
    SCOPED_TRACE(name_in(projection_names(), p));
    EXPECT_FALSE(c.run.verdict.injective);
    EXPECT_FALSE(c.from_file.injective);
    EXPECT_FALSE(c.brute_injective);
    EXPECT_GT(c.brute_overlaps, 0u);
    EXPECT_EQ(c.run.verdict.overlapping_pairs, c.brute_overlaps);
    EXPECT_EQ(c.from_file.overlapping_pairs, c.brute_overlaps);
    EXPECT_GT(c.run.reused_share, 0.0);
  }
}

TEST(Projection, FrameIsThePrincipalAxesWidestFirst) {
  const Surface s = build_surface(ellipsoid(12, 24, 3.0, 1.5, 1.0));
  const ProjectionFrame f = projection_frame(s);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(f.centre[k], 0.0, 1e-9);
  EXPECT_NEAR(std::abs(f.axis[0][0]), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(f.axis[1][1]), 1.0, 1e-9);
  EXPECT_NEAR(std::abs(f.axis[2][2]), 1.0, 1e-9);
}

}  // namespace
