#include <gtest/gtest.h>

#include <limits>

#include "cutfold/error.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/topology/topology.hpp"

using namespace cutfold;

namespace {
const char* kTetra = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";

Surface build(const std::string& name, const std::string& text) {
  return build_surface(parse_polygon_soup(name, text));
}
}  // namespace

TEST(BuildSurface, Tetrahedron) {
  Surface s = build("t.off", kTetra);
  EXPECT_EQ(s.mesh().number_of_faces(), 4u);
  EXPECT_EQ(s.boundary_edges(), 0u);
  EXPECT_NO_THROW(ClosedMesh::from(s));
}

TEST(BuildSurface, ReorientsAShuffledTetrahedron) {
  // Faces 1 and 3 reversed relative to kTetra.
  Surface s = build("t.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 3 1\n3 1 2 3\n3 0 2 3\n");
  EXPECT_EQ(s.report().reoriented_faces, 2u);
  EXPECT_EQ(s.report().notices.size(), 1u);
  ClosedMesh m = ClosedMesh::from(s);
  EXPECT_EQ(topology_of(m.surface()).genus, 0);
}

TEST(BuildSurface, NonFiniteNamesTheVertex) {
  try {
    build("n.off", "OFF\n3 1 0\n0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n");
    FAIL();
  } catch (const NonFinite& e) {
    EXPECT_EQ(e.where().vertex, 1);
    EXPECT_EQ(e.where().line, 4);
  }
}

TEST(BuildSurface, DegenerateFace) {
  try {
    build("d.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n");
    FAIL();
  } catch (const DegenerateFace& e) {
    EXPECT_EQ(e.where().face, 0);
    EXPECT_EQ(e.where().line, 6);
  }
}

// "8 corners of which 4 are distinct; a face needs at least 3 distinct
// vertices" contradicted itself: the fault is the repeated corner.
TEST(BuildSurface, RepeatedCornerIsNamed) {
  try {
    build("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 4 3 1 2 4 3\n");
    FAIL();
  } catch (const DegenerateFace& e) {
    EXPECT_EQ(e.where().line, 5);
    EXPECT_NE(std::string(e.what()).find("repeats vertex 0 (corners 1 and 5 of 8)"), std::string::npos) << e.what();
  }
}

TEST(BuildSurface, EdgeWithThreeFaces) {
  try {
    build("e.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 -1 0\n3 0 1 2\n3 1 0 3\n3 0 1 4\n");
    FAIL();
  } catch (const NotManifold& e) {
    EXPECT_EQ(e.where().face, 2);
    EXPECT_NE(std::string(e.what()).find("edge (0, 1)"), std::string::npos);
  }
}

TEST(BuildSurface, DuplicateFace) {
  EXPECT_THROW(build("u.off", "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"), NotManifold);
}

TEST(BuildSurface, PinchedVertex) {
  // Two tetrahedra sharing vertex 0 only.
  std::string text = "OFF\n7 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n-1 0 0\n0 -1 0\n0 0 -1\n"
                     "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 0 4 5\n3 0 6 4\n3 4 6 5\n3 0 5 6\n";
  try {
    build("p.off", text);
    FAIL();
  } catch (const NotManifold& e) {
    EXPECT_EQ(e.where().vertex, 0);
  }
}

TEST(BuildSurface, MoebiusStripIsNonOrientable) {
  // A triangulated Moebius strip: 6 vertices, 6 triangles.
  std::string text = "OFF\n6 6 0\n0 0 0\n1 0 0\n2 0 0\n0 1 0\n1 1 0\n2 1 0\n"
                     "3 0 1 4\n3 0 4 3\n3 1 2 5\n3 1 5 4\n3 2 3 0\n3 2 0 5\n";
  EXPECT_THROW(build("m.off", text), NonOrientable);
}

TEST(ClosedMesh, BoundaryIsRejectedWithAnEdge) {
  Surface s = build("b.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  try {
    ClosedMesh::from(s);
    FAIL();
  } catch (const HasBoundary& e) {
    EXPECT_EQ(e.where().face, 0);
    EXPECT_EQ(e.where().line, 6);
    EXPECT_NE(std::string(e.what()).find("b.off:6: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("1 boundary loop"), std::string::npos);
  }
}

TEST(ClosedMesh, TwoComponentsAreRejected) {
  std::string text = "OFF\n8 8 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n5 0 0\n6 0 0\n5 1 0\n5 0 1\n"
                     "3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n3 4 6 5\n3 4 5 7\n3 5 6 7\n3 4 7 6\n";
  try {
    ClosedMesh::from(build("two.off", text));
    FAIL();
  } catch (const NotConnected& e) {
    EXPECT_EQ(e.where().face, 4);
    EXPECT_EQ(e.where().line, 15);
    EXPECT_NE(std::string(e.what()).find("two.off:15: "), std::string::npos) << e.what();
  }
}

TEST(BuildSurface, NoFaces) { EXPECT_THROW(build("e.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), EmptyMesh); }

TEST(BuildSurface, UnreferencedPointsAreDropped) {
  Surface s = build("t.off", "OFF\n5 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n9 9 9\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  EXPECT_EQ(s.mesh().number_of_vertices(), 4u);
  EXPECT_EQ(s.report().unreferenced_points, 1u);
}
