// Junctions moved off ears (repair_junction_ears) on real meshes of CGAL's
// data set where, without it, five corners would be needed and chords
// split: the map must then sit on the input mesh, every chord must have a
// corner on both of its arcs, and the disc must be one, each checked here
// from the triangles and the written numbers, not from the repair's report.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "cutfold/pipeline.hpp"
#include "disc_map.hpp"
#include "independent_checker.hpp"

using namespace cutfold;

namespace {

// Chords (interior edges with both ends on the boundary) whose two open
// arcs do not both hold a corner, counted from the disc's triangles.
std::size_t chords_on_a_side(const Disc& disc, const BoundaryPlacement& p) {
  const auto& b = disc.boundary();
  std::map<std::uint32_t, std::size_t> pos;
  for (std::size_t i = 0; i < b.size(); ++i) pos[b[i]] = i;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> faces;
  for (const auto& t : disc.triangles())
    for (int k = 0; k < 3; ++k) ++faces[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
  std::size_t bad = 0;
  for (const auto& [e, n] : faces) {
    if (n != 2 || !pos.count(e.first) || !pos.count(e.second)) continue;
    const std::size_t i = std::min(pos[e.first], pos[e.second]), j = std::max(pos[e.first], pos[e.second]);
    bool inside = false, outside = false;
    for (std::size_t c : p.corners) (c > i && c < j ? inside : outside) |= (c != i && c != j);
    bad += !(inside && outside);
  }
  return bad;
}

long euler(const Disc& disc) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& t : disc.triangles())
    for (int k = 0; k < 3; ++k) edges.insert({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
  return static_cast<long>(disc.vertex_count()) - static_cast<long>(edges.size()) +
         static_cast<long>(disc.triangles().size());
}

}  // namespace

TEST(JunctionEars, MovingThemPutsTheMapOnTheInputMesh) {
  for (const char* name : {"joint.off", "homer.off", "holes.off"}) {
    SCOPED_TRACE(name);
    const ConnectedMesh mesh = load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/" + name);
    UnfoldOptions without;
    without.repair_junction_ears = false;
    const UnfoldResult before = unfold(mesh, without);
    EXPECT_GT(before.chords_split, 0u) << "this mesh needs the repair: its augmented cut has more than four ears";

    const UnfoldResult r = unfold(mesh);
    EXPECT_TRUE(r.ear_repair.repaired);
    EXPECT_GT(r.ear_repair.corners_before, 4u);
    EXPECT_LE(r.ear_repair.corners_after, 4u);
    EXPECT_EQ(r.chords_split, 0u);
    // On the input mesh: no new surface point, one disc face per mesh face.
    EXPECT_EQ(r.disc.data().points.size(), r.disc.data().mesh_vertices);
    EXPECT_EQ(r.disc.triangles().size(), mesh.mesh().number_of_faces());
    EXPECT_EQ(euler(r.disc), 1);
    EXPECT_EQ(chords_on_a_side(r.disc, r.placement), 0u);
    EXPECT_TRUE(r.certificate.bijective);
    const auto verdict = checker::check_map(obj_map(r.disc, r.drawing));
    EXPECT_TRUE(verdict.bijective) << verdict.why;
  }
}
