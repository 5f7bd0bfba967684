// find_cut and open_along_cut, judged by checks written here from the
// definitions (cycle rank of the cut, the disc's Euler characteristic and
// boundary from its triangles alone).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <set>

#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/error.hpp"
#include "cutfold/topology/topology.hpp"
#include "generated.hpp"

using namespace cutfold;

namespace {

// Euler characteristic and number of boundary loops of a triangle list.
std::pair<long, long> disc_invariants(const std::vector<std::array<std::uint32_t, 3>>& tris) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> und;
  std::map<std::uint32_t, std::uint32_t> next;
  std::set<std::uint32_t> verts;
  std::set<std::pair<std::uint32_t, std::uint32_t>> dir;
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      auto a = t[k], b = t[(k + 1) % 3];
      verts.insert(a);
      dir.insert({a, b});
      ++und[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [a, b] : dir)
    if (!dir.count({b, a})) next[a] = b;
  long loops = 0;
  std::set<std::uint32_t> seen;
  for (const auto& [a, b] : next) {
    if (seen.count(a)) continue;
    ++loops;
    auto v = a;
    while (!seen.count(v)) {
      seen.insert(v);
      v = next.at(v);
    }
  }
  long chi = static_cast<long>(verts.size()) - static_cast<long>(und.size()) + static_cast<long>(tris.size());
  return {chi, loops};
}

}  // namespace

TEST(FindCut, PropertiesOverGeneratedSurfaces) {
  for (const auto& c : generated_cases())
   for (CutMethod method : {CutMethod::Paper, CutMethod::ShortLoops}) {
    SCOPED_TRACE(c.label() + " cut " + cut_method_name(method));
    ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(c.options)));
    const int g = c.options.genus;
    CutOptions co;
    co.method = method;
    CutGraph cut = find_cut(m, co);
    EXPECT_EQ(cut.method, method);
    const auto& sm = m.mesh();
    // Every cut edge appears twice on the walk, once each way.
    std::map<std::size_t, int> count;
    for (auto h : cut.walk) ++count[sm.edge(SurfaceMesh::Halfedge_index(h)).idx()];
    for (const auto& [e, k] : count) EXPECT_EQ(k, 2);
    EXPECT_EQ(cut.walk.size(), 2 * cut.final_cut.edges);
    // Consecutive walk halfedges share a vertex.
    for (std::size_t i = 0; i < cut.walk.size(); ++i)
      EXPECT_EQ(sm.target(SurfaceMesh::Halfedge_index(cut.walk[i])),
                sm.source(SurfaceMesh::Halfedge_index(cut.walk[(i + 1) % cut.walk.size()])));
    // The cut graph is connected with cycle rank 2g (a tree for genus 0).
    std::set<std::size_t> cut_vertices;
    std::map<std::size_t, int> degree;
    for (const auto& [e, k] : count) {
      auto h = sm.halfedge(SurfaceMesh::Edge_index(static_cast<SurfaceMesh::size_type>(e)));
      for (auto v : {sm.source(h), sm.target(h)}) {
        cut_vertices.insert(v.idx());
        ++degree[v.idx()];
      }
    }
    long rank = static_cast<long>(count.size()) - static_cast<long>(cut_vertices.size()) + 1;
    // Connected: every cut vertex reached from the first through cut edges.
    {
      std::map<std::size_t, std::vector<std::size_t>> adj;
      for (const auto& [e, k] : count) {
        auto h = sm.halfedge(SurfaceMesh::Edge_index(static_cast<SurfaceMesh::size_type>(e)));
        adj[sm.source(h).idx()].push_back(sm.target(h).idx());
        adj[sm.target(h).idx()].push_back(sm.source(h).idx());
      }
      std::set<std::size_t> seen{*cut_vertices.begin()};
      std::vector<std::size_t> stack{*cut_vertices.begin()};
      while (!stack.empty()) {
        auto v = stack.back();
        stack.pop_back();
        for (auto w : adj[v])
          if (seen.insert(w).second) stack.push_back(w);
      }
      EXPECT_EQ(seen.size(), cut_vertices.size()) << "the cut is not connected";
    }
    if (g == 0) {
      EXPECT_TRUE(cut.genus_zero_slit);
      if (method == CutMethod::Paper) EXPECT_EQ(cut.final_cut.edges, 2u);
      else EXPECT_GE(cut.final_cut.edges, 2u);
      EXPECT_EQ(rank, 0);
      // A slit is a simple path: two ends of degree 1, the rest degree 2.
      int ends = 0;
      for (const auto& [v, d] : degree) {
        EXPECT_LE(d, 2);
        ends += d == 1;
      }
      EXPECT_EQ(ends, 2);
    } else {
      EXPECT_EQ(rank, 2 * g);
      for (const auto& [v, d] : degree) EXPECT_GE(d, 2) << "dangling edge left at vertex " << v;
    }
    // Shortening never lengthens.
    EXPECT_LE(cut.after_pruning.edges, cut.after_growing.edges);
    EXPECT_LE(cut.after_switching.edges, cut.after_pruning.edges);
    EXPECT_LE(cut.after_switching.length, cut.after_pruning.length * (1 + 1e-12));
    // Opening: a disc, with one extra disc vertex per extra wedge.
    Disc d = open_along_cut(m, cut);
    auto [chi, loops] = disc_invariants(d.triangles());
    EXPECT_EQ(chi, 1);
    EXPECT_EQ(loops, 1);
    std::size_t extra = 0;
    for (const auto& [v, k] : degree) extra += k - 1;
    EXPECT_EQ(d.vertex_count(), sm.number_of_vertices() + extra);
    EXPECT_EQ(d.boundary().size(), cut.walk.size());
  }
}

TEST(FindCut, WithoutShorteningStillADisc) {
  PlateOptions o;
  o.genus = 3;
  o.resolution = 2;
  ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(o)));
  CutOptions none;
  none.method = CutMethod::Paper;
  none.prune = false;
  none.switch_faces = false;
  CutGraph raw = find_cut(m, none);
  CutOptions paper;
  paper.method = CutMethod::Paper;
  CutGraph full = find_cut(m, paper);
  EXPECT_EQ(raw.final_cut.edges, raw.after_growing.edges);
  // Growing leaves (F + 2) / 2 cut edges: the complement of a dual spanning tree.
  EXPECT_EQ(raw.after_growing.edges, (m.mesh().number_of_faces() + 2) / 2);
  EXPECT_LT(full.final_cut.edges, raw.final_cut.edges / 4);
  auto [chi, loops] = disc_invariants(open_along_cut(m, raw).triangles());
  EXPECT_EQ(chi, 1);
  EXPECT_EQ(loops, 1);
}

// The default cut of a closed surface of genus >= 1 is the shorter of its
// two systems of loops: tree-cotree (short_loops_cut) and the paper's face
// growing (find_cut with CutMethod::Paper), each computed here on its own.
TEST(FindCut, ShortLoopsKeepsTheShorterSystemOfLoops) {
  auto check = [](const ConnectedMesh& m) {
    const CutGraph loops = short_loops_cut(m);
    CutOptions paper;
    paper.method = CutMethod::Paper;
    const CutGraph grown = find_cut(m, paper);
    const CutGraph cut = find_cut(m);
    EXPECT_EQ(cut.method, CutMethod::ShortLoops);
    EXPECT_EQ(cut.tree_cotree.edges, loops.final_cut.edges);
    EXPECT_EQ(cut.face_growing.edges, grown.final_cut.edges);
    const bool grown_shorter = grown.final_cut.length < loops.final_cut.length;
    EXPECT_EQ(cut.loops_from_face_growing, grown_shorter);
    EXPECT_EQ(cut.in_cut, grown_shorter ? grown.in_cut : loops.in_cut);
    EXPECT_DOUBLE_EQ(cut.final_cut.length, std::min(grown.final_cut.length, loops.final_cut.length));
    Disc d = open_along_cut(m, cut);
    auto [chi, boundary_loops] = disc_invariants(d.triangles());
    EXPECT_EQ(chi, 1);
    EXPECT_EQ(boundary_loops, 1);
    return grown_shorter;
  };
  int kept_growing = 0;
  for (const auto& c : generated_cases()) {
    if (c.options.genus == 0) continue;
    SCOPED_TRACE(c.label());
    kept_growing += check(ClosedMesh::from(build_surface(generate_plate_surface(c.options))));
  }
  // elephant.off (genus 1): face growing 3.22 against tree-cotree 3.39
  // sqrt(area), the measured case where the paper's loops are the shorter.
  SCOPED_TRACE("elephant.off");
  EXPECT_TRUE(check(load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/elephant.off")));
  RecordProperty("generated surfaces keeping the face growing", kept_growing);
}

// paths_to_cut against the definition of shortest paths (Bellman's
// equations, edge by edge), and extend_cut along them against extend_cut's
// own search: the same path, a disc again, and a refusal of paths that do
// not lead to the cut.
TEST(FindCut, PathsToTheCutAreShortestAndExtendTheCut) {
  for (const auto& c : generated_cases()) {
    if (c.options.resolution != 1) continue;
    SCOPED_TRACE(c.label());
    ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(c.options)));
    const auto& sm = m.mesh();
    const CutGraph cut = find_cut(m);
    const PathsToCut paths = paths_to_cut(m, cut);
    std::vector<char> on(sm.number_of_vertices(), 0);
    for (auto e : sm.edges())
      if (cut.in_cut[e.idx()]) on[sm.vertex(e, 0).idx()] = on[sm.vertex(e, 1).idx()] = 1;
    auto len = [&](SurfaceMesh::Halfedge_index h) {
      return std::sqrt(CGAL::squared_distance(sm.point(sm.source(h)), sm.point(sm.target(h))));
    };
    std::uint32_t far = 0;
    for (auto v : sm.vertices()) {
      const double d = paths.distance[v.idx()];
      double best = on[v.idx()] ? 0.0 : std::numeric_limits<double>::infinity();
      for (auto h : CGAL::halfedges_around_target(v, sm)) best = std::min(best, paths.distance[sm.source(h).idx()] + len(h));
      EXPECT_NEAR(d, best, 1e-12 * (1 + best)) << "vertex " << v.idx();
      if (on[v.idx()]) {
        EXPECT_EQ(d, 0.0);
        EXPECT_EQ(paths.toward[v.idx()], UINT32_MAX);
      } else {
        const SurfaceMesh::Halfedge_index h(paths.toward[v.idx()]);
        ASSERT_EQ(sm.target(h), v);
        EXPECT_NEAR(d, paths.distance[sm.source(h).idx()] + len(h), 1e-12 * (1 + d));
        if (d > paths.distance[far]) far = static_cast<std::uint32_t>(v.idx());
      }
    }
    ASSERT_FALSE(on[far]);
    const CutGraph searched = extend_cut(m, cut, far), followed = extend_cut(m, cut, far, &paths);
    EXPECT_EQ(followed.in_cut, searched.in_cut);
    EXPECT_EQ(followed.augmented_paths, cut.augmented_paths + 1);
    double added = 0;
    for (auto e : sm.edges())
      if (followed.in_cut[e.idx()] && !cut.in_cut[e.idx()]) added += len(sm.halfedge(e));
    EXPECT_NEAR(added, paths.distance[far], 1e-9 * paths.distance[far]);
    auto [chi, loops] = disc_invariants(open_along_cut(m, followed).triangles());
    EXPECT_EQ(chi, 1);
    EXPECT_EQ(loops, 1);
    // The longer cut's paths from some vertices end on its new path, which
    // the first cut does not have: following them must fail.
    const PathsToCut longer = paths_to_cut(m, followed);
    int refused = 0;
    for (auto w : sm.vertices()) {
      auto x = static_cast<std::uint32_t>(w.idx());
      if (on[x] || longer.toward[x] == UINT32_MAX) continue;
      bool crosses_first_cut = false;
      while (longer.toward[x] != UINT32_MAX) {
        x = static_cast<std::uint32_t>(sm.source(SurfaceMesh::Halfedge_index(longer.toward[x])).idx());
        crosses_first_cut = crosses_first_cut || on[x];
      }
      if (crosses_first_cut) continue;
      EXPECT_THROW(extend_cut(m, cut, static_cast<std::uint32_t>(w.idx()), &longer), InternalError);
      if (++refused == 3) break;
    }
    EXPECT_GT(refused, 0);
  }
}
