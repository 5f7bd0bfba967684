// Chiba, Yamanouchi and Nishizeki's convex drawing (§2.2 item 2): exact
// dyadic drawings of opened surfaces on the square and the circle, judged
// by the independent checker; the placements Thomassen's condition rules
// out are refused; the bit length stays within its stated linear bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/draw/chiba.hpp"
#include "cutfold/error.hpp"
#include "cutfold/pipeline.hpp"
#include "disc_map.hpp"
#include "generated.hpp"

using namespace cutfold;

namespace {

// A hand-made disc: a fan of triangles on the boundary 0 .. n-1 from vertex 0.
Disc fan_disc(std::uint32_t n) {
  DiscData d;
  for (std::uint32_t v = 0; v < n; ++v) {
    d.points.push_back({static_cast<double>(v), static_cast<double>(v * v % 7), 0.5 * v});
    d.input_vertex.push_back(v);
    d.surface_vertex.push_back(v);
    d.boundary.push_back(v);
  }
  d.mesh_vertices = n;
  for (std::uint32_t v = 1; v + 1 < n; ++v) d.triangles.push_back({0, v, v + 1});
  return Disc::make(std::move(d), "test");
}

BoundaryPlacement placement_of(std::vector<std::array<double, 2>> uv) {
  BoundaryPlacement p;
  p.uv = std::move(uv);
  return p;
}

std::size_t max_degree(const Disc& disc) {
  std::vector<std::size_t> deg(disc.vertex_count(), 0);
  for (const auto& t : disc.triangles())
    for (std::uint32_t v : t) ++deg[v];
  return *std::max_element(deg.begin(), deg.end()) + 1;
}

void expect_exact_and_bounded(const Disc& disc, const Drawing& d, const ChibaStats& st) {
  const checker::Verdict v = checker::check_map(obj_map(disc, d));
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_EQ(d.arithmetic, st.exact_doubles ? "double" : "bigfloat");
  EXPECT_EQ(d.exact_uv.empty(), st.exact_doubles);
  // Each placement level adds 2m bits below the smallest exponent of its
  // three points (2^m at most twice the degree), and a coordinate in
  // [0, 1] has at most -exponent + 1 bits.
  unsigned m = 1;
  while ((std::size_t{1} << m) < 2 * max_degree(disc)) ++m;
  EXPECT_LE(-st.min_exponent, 1074 + static_cast<long>(2 * m * st.depth));
  EXPECT_LE(static_cast<long>(st.max_bits), std::max(-st.min_exponent + 1, 53L));
}

}  // namespace

TEST(Chiba, OpenedSurfacesAreDrawnExactlyOnTheSquareAndTheCircle) {
  for (int genus : {0, 1, 3})
    for (BoundaryShape shape : {BoundaryShape::Square, BoundaryShape::Circle}) {
      SCOPED_TRACE("genus " + std::to_string(genus) + " " + shape_name(shape));
      const Disc disc = split_chords(opened_plate(genus, 2, 7)).disc;
      const BoundaryPlacement p = place_boundary(disc, shape);
      ChibaStats st;
      const Drawing d = chiba_drawing(disc, p, &st);
      EXPECT_GT(st.depth, 0u);
      EXPECT_GT(st.removed, 0u);
      expect_exact_and_bounded(disc, d, st);
      // The boundary stays where it was placed.
      for (std::size_t i = 0; i < p.uv.size(); ++i) {
        EXPECT_EQ(d.uv[disc.boundary()[i]], p.uv[i]);
      }
    }
}

TEST(Chiba, MeshesOfCgalsDataSetAreCertifiedThroughThePipeline) {
  const std::string dir = CUTFOLD_DATA_DIR;
  for (const char* mesh : {"elk.off", "fandisk.off", "mushroom.off"}) {
    SCOPED_TRACE(mesh);
    UnfoldOptions o;
    o.draw.method = DrawingMethod::Chiba;
    const UnfoldResult r = unfold(load_connected_mesh(dir + "/" + mesh), o);
    EXPECT_TRUE(r.certificate.bijective);
    EXPECT_EQ(r.certificate.arithmetic, r.drawing.arithmetic);
    EXPECT_EQ(r.drawing.method, "chiba");
    expect_exact_and_bounded(r.disc, r.drawing, r.drawn.chiba);
  }
}

TEST(Chiba, AChordAcrossThePolygonIsDrawnAsPlaced) {
  const Disc disc = fan_disc(5);  // chords 0-2 and 0-3
  const BoundaryPlacement p = placement_of({{0, 0}, {1, 0}, {1, 1}, {0.5, 1.5}, {0, 1}});
  ChibaStats st;
  const Drawing d = chiba_drawing(disc, p, &st);
  EXPECT_TRUE(st.exact_doubles);
  EXPECT_EQ(st.removed, 0u);
  EXPECT_EQ(d.uv, p.uv);
}

TEST(Chiba, RefusesAChordJoiningTwoVerticesOfOneSide) {
  const Disc disc = fan_disc(5);  // the chord 0-2 lies along the bottom side
  try {
    chiba_drawing(disc, placement_of({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}));
    FAIL() << "a chord along one side was accepted";
  } catch (const Unsupported& e) {
    EXPECT_NE(std::string(e.what()).find("disc vertex 0 - disc vertex 2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Thomassen"), std::string::npos) << e.what();
  }
  // The same placement is fine when no chord lies along a side: the chords
  // from vertex 1 (a fan about 1) join vertices of different sides.
  DiscData d;
  for (std::uint32_t v = 0; v < 5; ++v) {
    d.points.push_back({static_cast<double>(v), 0, 0});
    d.input_vertex.push_back(v);
    d.surface_vertex.push_back(v);
    d.boundary.push_back(v);
  }
  d.mesh_vertices = 5;
  d.triangles = {{1, 2, 3}, {1, 3, 4}, {1, 4, 0}};
  const Drawing ok = chiba_drawing(Disc::make(std::move(d), "test"),
                                   placement_of({{0, 0}, {0.5, 0}, {1, 0}, {1, 1}, {0, 1}}));
  EXPECT_EQ(ok.uv[1][0], 0.5);
}

TEST(Chiba, RefusesAPlacementThatIsNotConvex) {
  const Disc disc = fan_disc(5);
  // A right turn at vertex 3.
  EXPECT_THROW(chiba_drawing(disc, placement_of({{0, 0}, {1, 0}, {1, 1}, {0.5, 0.4}, {0, 1}})), Unsupported);
  // Clockwise.
  EXPECT_THROW(chiba_drawing(disc, placement_of({{0, 1}, {1, 1}, {1, 0}, {0.5, -0.5}, {0, 0}})), Unsupported);
  // Convex turns that wind twice (a pentagram).
  EXPECT_THROW(chiba_drawing(disc, placement_of({{0, 1}, {-0.59, -0.81}, {0.95, 0.31}, {-0.95, 0.31}, {0.59, -0.81}})),
               Unsupported);
}

TEST(Chiba, RelaxationStartsFromChibasDrawing) {
  PlateOptions po;
  po.genus = 2;
  UnfoldOptions o;
  o.draw.method = DrawingMethod::Relax;
  UnfoldResult r = unfold(ClosedMesh::from(build_surface(generate_plate_surface(po))), o);
  EXPECT_TRUE(r.certificate.bijective);
  const checker::Verdict v = checker::check_map(obj_map(r.disc, r.drawing));  // not the pipeline's own word
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_TRUE(r.drawn.relaxed);
  EXPECT_GT(r.drawn.chiba.removed, 0u) << "Chiba's drawing was the first guess";
  EXPECT_TRUE(r.drawing.method == "relax/length from chiba" || r.drawing.method == "relax/length refused, kept chiba")
      << r.drawing.method;
}
