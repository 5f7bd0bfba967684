// The graph layer, each check judged by brute force or by an independent
// construction, and fed deliberately broken inputs.
#include <gtest/gtest.h>

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/is_straight_line_drawing.hpp>
#include <random>
#include <set>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/graph/drawing_order.hpp"
#include "cutfold/graph/embedding.hpp"
#include "cutfold/graph/planarity.hpp"
#include "cutfold/graph/skeleton.hpp"
#include "cutfold/graph/triconnectivity.hpp"
#include "cutfold/certify/straight_line.hpp"
#include "cutfold/error.hpp"
#include "cutfold/pipeline.hpp"
#include "generated.hpp"

using namespace cutfold;
using EdgeList = std::vector<std::array<std::uint32_t, 2>>;

namespace {

// Brute force: 3-connected iff n >= 4 and removing any two vertices leaves
// the rest connected.
bool brute_triconnected(std::size_t n, const EdgeList& edges) {
  if (n < 4) return false;
  for (std::uint32_t a = 0; a < n; ++a)
    for (std::uint32_t b = a; b < n; ++b) {
      std::vector<std::vector<std::uint32_t>> adj(n);
      for (const auto& e : edges)
        if (e[0] != a && e[0] != b && e[1] != a && e[1] != b) {
          adj[e[0]].push_back(e[1]);
          adj[e[1]].push_back(e[0]);
        }
      std::uint32_t start = 0;
      while (start == a || start == b) ++start;
      std::vector<char> seen(n, 0);
      std::vector<std::uint32_t> stack{start};
      seen[start] = 1;
      std::size_t count = 1;
      while (!stack.empty()) {
        auto v = stack.back();
        stack.pop_back();
        for (auto w : adj[v])
          if (!seen[w]) {
            seen[w] = 1;
            ++count;
            stack.push_back(w);
          }
      }
      if (count != n - (a == b ? 1 : 2)) return false;
    }
  return true;
}


}  // namespace

TEST(Graph, DiscSkeletonsPassEveryCheck) {
  for (const auto& c : generated_cases()) {
    SCOPED_TRACE(c.label());
    Disc d = split_chords(opened_plate(c.options.genus, c.options.resolution, c.options.seed)).disc;
    Skeleton s = skeleton_of(d);
    EXPECT_EQ(s.edges.size(), (3 * d.triangles().size() + d.boundary().size()) / 2);
    EXPECT_TRUE(verify_rotation_system(s).ok) << verify_rotation_system(s).problem;
    EXPECT_TRUE(verify_rotation_system_boost(s).ok);
    EXPECT_TRUE(boyer_myrvold(s.vertices, s.edges, true).planar);
    EXPECT_TRUE(triconnected_disc(d).triconnected);
    if (c.options.resolution == 1) {
      EXPECT_TRUE(triconnected_by_vertex_removal(s.vertices, s.edges).triconnected);
    }
    BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
    EXPECT_TRUE(drawing_realizes_rotation(s, tutte_drawing(d, p, TutteWeights::Uniform)).ok);
  }
}

TEST(Graph, ChordsAreSeparationPairsBothWays) {
  std::size_t with_chords = 0;
  for (const auto& c : generated_cases()) {
    if (c.options.resolution != 1) continue;
    SCOPED_TRACE(c.label());
    Disc d = opened_plate(c.options.genus, 1, c.options.seed);
    Skeleton s = skeleton_of(d);
    TriconnectivityResult chord = triconnected_disc(d);
    TriconnectivityResult removal = triconnected_by_vertex_removal(s.vertices, s.edges);
    EXPECT_EQ(chord.triconnected, removal.triconnected);
    if (!chord.triconnected) {
      ++with_chords;
      ASSERT_EQ(chord.separation.size(), 2u);
      // Brute force confirms: some pair separates.
      EXPECT_FALSE(brute_triconnected(s.vertices, s.edges));
    }
  }
  EXPECT_GT(with_chords, 0u) << "the family should contain discs with chords";
}

TEST(Graph, VertexRemovalAgreesWithBruteForceOnSmallGraphs) {
  std::mt19937_64 rng(42);
  std::size_t yes = 0, no_but_2connected = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    std::size_t n = 4 + rng() % 6;
    EdgeList edges;
    std::set<std::pair<std::uint32_t, std::uint32_t>> have;
    auto add = [&](std::uint32_t a, std::uint32_t b) {
      if (a == b || !have.insert({std::min(a, b), std::max(a, b)}).second) return;
      edges.push_back({a, b});
    };
    int kind = trial % 3;
    if (kind == 0) {  // a cycle plus random chords: 2-connected, sometimes 3-connected
      for (std::uint32_t i = 0; i < n; ++i) add(i, static_cast<std::uint32_t>((i + 1) % n));
      for (std::size_t k = rng() % (2 * n); k > 0; --k) add(rng() % n, rng() % n);
    } else if (kind == 1) {  // a wheel (3-connected), maybe with a spoke removed (not)
      for (std::uint32_t i = 1; i < n; ++i) {
        add(i, i + 1 < n ? i + 1 : 1);
        if (!(rng() % 4 == 0 && i == 1)) add(0, i);
      }
    } else {  // random density
      double p = 0.3 + 0.6 * (rng() % 100) / 100.0;
      for (std::uint32_t a = 0; a < n; ++a)
        for (std::uint32_t b = a + 1; b < n; ++b)
          if ((rng() % 1000) / 1000.0 < p) add(a, b);
    }
    bool brute = brute_triconnected(n, edges);
    TriconnectivityResult r = triconnected_by_vertex_removal(n, edges);
    ASSERT_TRUE(r.decided);
    EXPECT_EQ(r.triconnected, brute);
    yes += brute;
    if (!brute && kind == 0) ++no_but_2connected;
  }
  EXPECT_GT(yes, 100u);
  EXPECT_GT(no_but_2connected, 100u);
}

TEST(Graph, SwappedRotationIsCaught) {
  Disc d = split_chords(opened_plate(2, 1, 0)).disc;
  Skeleton s = skeleton_of(d);
  std::uint32_t v = 0;
  while (s.rotation[v].size() < 5) ++v;
  std::swap(s.rotation[v][1], s.rotation[v][3]);
  EXPECT_FALSE(verify_rotation_system(s).ok);
  EXPECT_FALSE(verify_rotation_system_boost(s).ok);
}

TEST(Graph, VertexMovedAcrossAnEdgeIsCaught) {
  UnfoldResult r = unfold(ClosedMesh::from(build_surface(generate_plate_surface({1, 1, 30, 0}))));
  Skeleton s = skeleton_of(r.disc);
  ASSERT_TRUE(drawing_realizes_rotation(s, r.drawing).ok);
  // Reflect one interior vertex through one of its edges' far neighbour.
  std::vector<char> on(s.vertices, 0);
  for (auto b : s.outer) on[b] = 1;
  std::uint32_t v = 0;
  while (on[v]) ++v;
  Drawing bad = r.drawing;
  std::uint32_t w = s.other(s.rotation[v][0], v);
  bad.uv[v] = {2 * bad.uv[w][0] - bad.uv[v][0], 2 * bad.uv[w][1] - bad.uv[v][1]};
  EXPECT_FALSE(drawing_realizes_rotation(s, bad).ok);
  EXPECT_FALSE(certify_drawing(r.disc, bad).bijective);
}

TEST(Graph, UncutTorusIsNotPlanarWithAKuratowskiWitness) {
  ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface({1, 1, 30, 0})));
  EdgeList edges;
  for (auto e : m.mesh().edges()) {
    auto h = m.mesh().halfedge(e);
    edges.push_back({static_cast<std::uint32_t>(m.mesh().source(h).idx()), static_cast<std::uint32_t>(m.mesh().target(h).idx())});
  }
  PlanarityResult r = boyer_myrvold(m.mesh().number_of_vertices(), edges, true);
  EXPECT_FALSE(r.planar);
  EXPECT_TRUE(r.witness_checked);
  EXPECT_GE(r.kuratowski.size(), 9u);  // K3,3 has 9 edges, K5 10
}

TEST(Graph, CutLeavingACylinderIsNotADisc) {
  // An annulus: two squares of vertices, inner 4..7, outer 0..3.
  DiscData d;
  for (int i = 0; i < 8; ++i) {
    d.points.push_back({double(i), 0, 0});
    d.input_vertex.push_back(i);
    d.surface_vertex.push_back(i);
  }
  d.mesh_vertices = 8;
  for (std::uint32_t i = 0; i < 4; ++i) {
    std::uint32_t j = (i + 1) % 4;
    d.triangles.push_back({i, j, 4 + j});
    d.triangles.push_back({i, 4 + j, 4 + i});
  }
  d.boundary = {0, 1, 2, 3};
  try {
    Disc::make(std::move(d), "test");
    FAIL() << "an annulus passed as a disc";
  } catch (const InternalError& e) {
    EXPECT_NE(std::string(e.what()).find("Euler characteristic 0"), std::string::npos) << e.what();
  }
}

// boostorg/graph#388: Boost 1.74's is_straight_line_drawing decides with
// doubles and a 1e-6 tolerance. A valid triangle with large integer
// coordinates is rejected; a real crossing near an end is accepted. (It
// also casts coordinates to size_t and bucket-sorts by them: grid drawings
// with non-negative coordinates only.)
TEST(Graph, BoostStraightLineCheckIsAPeerNotACertificate) {
  using G = boost::adjacency_list<boost::vecS, boost::vecS, boost::undirectedS>;
  struct Coord {
    double x, y;
  };
  auto boost_says = [](const std::vector<Coord>& pos, const EdgeList& edges) {
    G g(pos.size());
    for (const auto& e : edges) boost::add_edge(e[0], e[1], g);
    return boost::is_straight_line_drawing(g, boost::make_iterator_property_map(pos.begin(), boost::get(boost::vertex_index, g)));
  };
  auto ours = [](const std::vector<Coord>& pos, const EdgeList& edges) {
    std::vector<std::array<double, 2>> p;
    for (const auto& c : pos) p.push_back({c.x, c.y});
    return check_straight_line_drawing(p, edges).plane;
  };
  // Valid: edges 0-1 and 0-2 share only vertex 0 (155598 * 155600 != 155599^2).
  std::vector<Coord> tri{{0, 0}, {155598, 155599}, {155599, 155600}};
  EdgeList tri_edges{{0, 1}, {0, 2}, {1, 2}};
  EXPECT_FALSE(boost_says(tri, tri_edges));
  EXPECT_TRUE(ours(tri, tri_edges));
  // Invalid: edge 2-3 crosses edge 0-1 at a parameter of 5e-7 along it.
  std::vector<Coord> cross{{0, 1}, {2000000, 1}, {1, 0}, {1, 2}};
  EdgeList cross_edges{{0, 1}, {2, 3}};
  EXPECT_TRUE(boost_says(cross, cross_edges));
  EXPECT_FALSE(ours(cross, cross_edges));
}
