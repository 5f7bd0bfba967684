#include <gtest/gtest.h>

#include "cutfold/mesh/generate.hpp"
#include "cutfold/topology/topology.hpp"

using namespace cutfold;

TEST(Topology, GeneratedPlatesHaveTheirGenus) {
  for (int g = 0; g <= 6; ++g)
    for (int r : {1, 2}) {
      for (std::uint64_t seed : {0u, 7u}) {
        SCOPED_TRACE("genus " + std::to_string(g) + " resolution " + std::to_string(r) + " seed " + std::to_string(seed));
        PlateOptions o;
        o.genus = g;
        o.resolution = r;
        o.seed = seed;
        Surface s = build_surface(generate_plate_surface(o));
        Topology t = topology_of(s);
        EXPECT_EQ(t.genus, g);
        EXPECT_EQ(t.euler_characteristic, 2 - 2 * g);
        EXPECT_EQ(t.components, 1u);
        EXPECT_EQ(t.boundary_loops, 0u);
        // An independent count: E = 3F/2 on a closed triangle mesh.
        EXPECT_EQ(2 * t.edges, 3 * t.faces);
      }
    }
}

TEST(Topology, OpenSurfaceCountsBoundaryLoops) {
  // A square of two triangles with a hole-free boundary: one loop, genus 0.
  Surface s = build_surface(parse_polygon_soup("q.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n"));
  Topology t = topology_of(s);
  EXPECT_EQ(t.boundary_loops, 1u);
  EXPECT_EQ(t.euler_characteristic, 1);
  EXPECT_EQ(t.genus, 0);
}
