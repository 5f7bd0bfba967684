// Battista, Tamassia and Tollis's visibility drawing (§2.2 item 4): the
// refined disc is certified on the lattice, judged by the independent
// checker, its bends at most two per edge and on the surface edges they
// split (shared by the two sides of the cut), its grid within the stated
// bound; the original vertices keep their surface points.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/draw/btt.hpp"
#include "cutfold/pipeline.hpp"
#include "disc_map.hpp"
#include "generated.hpp"

using namespace cutfold;

TEST(Btt, DiscsOfEveryGenusAreCertifiedOnTheLattice) {
  for (int genus : {0, 1, 2, 4})
    for (int resolution : {1, 2}) {
      SCOPED_TRACE("genus " + std::to_string(genus) + " resolution " + std::to_string(resolution));
      const Disc disc = split_chords(opened_plate(genus, resolution, 3)).disc;
      const BttDrawing b = btt_drawing(disc);
      const std::size_t V = disc.vertex_count(), F = disc.triangles().size(), E = V + F - 1;
      EXPECT_EQ(b.drawing.arithmetic, "integer lattice");
      EXPECT_TRUE(certify_drawing(b.disc, b.drawing).bijective);
      const checker::Verdict v = checker::check_map(obj_map(b.disc, b.drawing));
      EXPECT_TRUE(v.bijective) << v.why;
      EXPECT_TRUE(v.surface_closed);
      EXPECT_EQ(v.surface_euler, 2 - 2 * genus) << "the refined disc covers the same closed surface";
      EXPECT_LE(b.stats.bends, 2 * E) << "at most two bends per edge";
      EXPECT_LE(b.stats.grid_width, F + 1) << "columns: the dual's longest path";
      EXPECT_LE(b.stats.grid_height, V - 1) << "rows: the st-numbers";
      EXPECT_EQ(b.disc.vertex_count(), V + b.stats.vertices_added);
      for (std::size_t u = 0; u < V; ++u) {
        EXPECT_EQ(b.disc.data().surface_vertex[u], disc.data().surface_vertex[u]);
      }
      // Every added surface point is the midpoint of two earlier points.
      const auto& d = b.disc.data();
      for (std::size_t p = d.mesh_vertices; p < d.points.size(); ++p) {
        const auto& m = d.midpoint_of[p - d.mesh_vertices];
        ASSERT_LT(m[0], p);
        ASSERT_LT(m[1], p);
        for (int k = 0; k < 3; ++k) {
          EXPECT_EQ(d.points[p][k], (d.points[m[0]][k] + d.points[m[1]][k]) / 2);
        }
      }
      EXPECT_LE(b.stats.steiner_points, 3 * F);
    }
}

TEST(Btt, MeshesOfCgalsDataSetAreCertifiedThroughThePipeline) {
  const std::string dir = CUTFOLD_DATA_DIR;
  for (const char* mesh : {"elk.off", "fandisk.off", "cube.off"}) {
    SCOPED_TRACE(mesh);
    UnfoldOptions o;
    o.draw.method = DrawingMethod::Btt;
    const UnfoldResult r = unfold(load_connected_mesh(dir + "/" + mesh), o);
    EXPECT_TRUE(r.certificate.bijective);
    EXPECT_EQ(r.certificate.arithmetic, "integer lattice");
    EXPECT_EQ(r.drawing.method, "btt");
    EXPECT_GT(r.drawn.btt.vertices_added, 0u);
    EXPECT_EQ(r.disc.vertex_count(), r.drawing.uv.size()) << "the result's disc is the refined one";
    EXPECT_TRUE(checker::check_map(obj_map(r.disc, r.drawing)).bijective);
  }
}

TEST(Btt, SmallDiscsHaveNoOverlappingPairByBruteForce) {
  for (int genus = 0; genus <= 2; ++genus) {
    SCOPED_TRACE(genus);
    const BttDrawing b = btt_drawing(split_chords(opened_plate(genus, 1, 5)).disc);
    EXPECT_TRUE(checker::brute_force_injective(small_map(b.disc, b.drawing)));
  }
}
