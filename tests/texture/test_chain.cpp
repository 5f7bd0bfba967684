// The whole pipeline, every arrow checked: generated surfaces through
// texture(), the written files judged by the independent checker.
#include <gtest/gtest.h>

#include <filesystem>

#include "disc_map.hpp"
#include "cutfold/texture/texture.hpp"
#include "cutfold/topology/topology.hpp"
#include "generated.hpp"
#include "independent_checker.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

TEST(Chain, GeneratedSurfacesGiveCertifiedFilesTheCheckerAccepts) {
  fs::path dir = fs::temp_directory_path() / ("cutfold-chain-" + std::to_string(::getpid()));
  for (const auto& c : generated_cases()) {
    if (c.options.resolution != 2) continue;
    SCOPED_TRACE(c.label());
    ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(c.options)));
    TextureOptions o;
    o.picture_size = 64;
    TextureResult run = texture(m, "plate", dir.string(), o);
    ASSERT_TRUE(run.result.certificate.bijective);
    auto map = checker::read_obj_map(run.obj_path, run.exact_uv_path);
    auto v = checker::check_map(map);
    EXPECT_TRUE(v.bijective) << v.why;
    EXPECT_TRUE(v.surface_closed);
    EXPECT_EQ(v.surface_euler, 2 - 2 * c.options.genus);
    EXPECT_EQ(v.uv_euler, 1);
    EXPECT_EQ(v.uv_boundary_edges, 2 * run.result.cut.final_cut.edges);
    EXPECT_EQ(map.vt.size(), run.result.disc.vertex_count());
    EXPECT_EQ(map.v.size(), m.mesh().number_of_vertices() + run.result.chords_split);
    // The surface written is the input, refined only at chord midpoints.
    for (std::size_t i = 0; i < m.mesh().number_of_vertices(); ++i) {
      const auto& p = m.mesh().point(SurfaceMesh::Vertex_index(static_cast<SurfaceMesh::size_type>(i)));
      EXPECT_EQ(map.v[i][0], p.x());
      EXPECT_EQ(map.v[i][2], p.z());
    }
    for (const char* f : {"plate.obj", "plate.mtl", "plate_texture.png", "plate.png", "plate.certificate.json"})
      EXPECT_TRUE(fs::exists(dir / f)) << f;
  }
  fs::remove_all(dir);
}

TEST(Chain, DoubleTorusDefault) {
  ClosedMesh m = ClosedMesh::from(build_surface(double_torus()));
  EXPECT_EQ(topology_of(m.surface()).genus, 2);
  UnfoldResult r = unfold(m);
  EXPECT_TRUE(r.certificate.bijective);
  EXPECT_EQ(r.certificate.arithmetic, "double");
  const checker::Verdict v = checker::check_map(obj_map(r.disc, r.drawing));  // independent of the library
  EXPECT_TRUE(v.bijective) << v.why;
}

// The augmentation's second thread only searches paths early: one thread
// or two, the same rounds, cut and map.
TEST(Chain, OneThreadOrTwoGiveTheSameMap) {
  for (int genus : {0, 2}) {
    SCOPED_TRACE("genus " + std::to_string(genus));
    PlateOptions p;
    p.genus = genus;
    p.resolution = 2;
    const ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(p)));
    UnfoldOptions one;
    one.draw.threads = 1;
    UnfoldOptions two;
    two.draw.threads = 2;
    const UnfoldResult a = unfold(m, one), b = unfold(m, two);
    EXPECT_GT(a.augmentation.size(), 0u);
    ASSERT_EQ(a.augmentation.size(), b.augmentation.size());
    for (std::size_t k = 0; k < a.augmentation.size(); ++k) {
      EXPECT_EQ(a.augmentation[k].from_vertex, b.augmentation[k].from_vertex);
      EXPECT_EQ(a.augmentation[k].kept, b.augmentation[k].kept);
    }
    EXPECT_EQ(a.cut.in_cut, b.cut.in_cut);
    EXPECT_EQ(a.drawing.uv, b.drawing.uv);
    EXPECT_TRUE(a.certificate.bijective);
  }
}
