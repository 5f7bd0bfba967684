// The cut moved off its ears (repair_junction_ears) on real meshes of
// CGAL's data set where, without it, five or more corners would be needed
// and chords split: the map must then sit on the input mesh, every chord must have a
// corner on both of its arcs, and the disc must be one, each checked here
// from the triangles and the written numbers, not from the repair's report.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "cutfold/pipeline.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/mesh/generate.hpp"
#include "disc_map.hpp"
#include "generated.hpp"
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
  for (const char* name : {"joint.off", "homer.off", "holes.off", "elk.off", "eight.off", "helmet.off"}) {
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

namespace {

// Faces with two boundary edges (ears), counted from the disc's triangles:
// an edge on the boundary is one with a single face.
std::size_t ears_of(const Disc& disc) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> faces;
  auto key = [](std::uint32_t a, std::uint32_t b) { return std::make_pair(std::min(a, b), std::max(a, b)); };
  for (const auto& t : disc.triangles())
    for (int k = 0; k < 3; ++k) ++faces[key(t[k], t[(k + 1) % 3])];
  std::size_t ears = 0;
  for (const auto& t : disc.triangles()) {
    int boundary = 0;
    for (int k = 0; k < 3; ++k) boundary += faces[key(t[k], t[(k + 1) % 3])] == 1;
    ears += boundary == 2;
  }
  return ears;
}

}  // namespace

// Over the generated surfaces (genus 1 to 6, shuffled and not): whatever
// the repair returns opens into one disc holding every face once; its ears,
// counted from the disc's triangles, are the ones the repair reports (its
// count comes from walking the cut, not from a disc); and the corners the
// chords need never rise.
TEST(JunctionEars, PropertiesOverGeneratedSurfaces) {
  std::size_t needing_more = 0, repaired = 0;
  for (const auto& c : generated_cases()) {
    if (c.options.genus == 0) continue;
    SCOPED_TRACE(c.label());
    const ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(c.options)));
    const CutGraph cut = find_cut(m);
    const Disc before = open_along_cut(m, cut);
    EarRepair r;
    const CutGraph after = repair_junction_ears(m, cut, &r);
    const Disc opened = open_along_cut(m, after);
    EXPECT_EQ(euler(opened), 1);
    EXPECT_EQ(opened.triangles().size(), m.mesh().number_of_faces());
    EXPECT_LE(r.corners_after, r.corners_before);
    if (r.corners_before <= 4) continue;
    ++needing_more;
    EXPECT_EQ(r.ears_before + r.surface_ears, ears_of(before));
    if (r.repaired) {
      ++repaired;
      EXPECT_LE(ears_of(opened), 4u);
      EXPECT_LE(after.final_cut.length, 1.1 * cut.final_cut.length * (1 + 1e-12));
    } else {
      EXPECT_EQ(after.in_cut, cut.in_cut);  // a repair that fails leaves the cut alone
    }
  }
  RecordProperty("generated surfaces needing more than four corners", static_cast<int>(needing_more));
  RecordProperty("of them repaired", static_cast<int>(repaired));
  EXPECT_GT(needing_more, 0u) << "no generated surface exercises the repair";
  EXPECT_GT(repaired, 0u);
}

// On a coarse mesh the moved cut can cost more stretch than splitting:
// double-torus-3-holes (a few hundred faces) needs 10 corners; moving its
// cut off the ears brings that to four, but that map's L2 is more than 5%
// above the split map's, so the split map is kept, and the report says so.
TEST(JunctionEars, TheSplitMapIsKeptWhenTheMovedCutStretchesMore) {
  const ConnectedMesh mesh = load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/double-torus-3-holes.off");
  const UnfoldResult r = unfold(mesh);
  EXPECT_TRUE(r.ear_repair.compared);
  EXPECT_FALSE(r.ear_repair.repaired);
  EXPECT_GT(r.ear_repair.l2_on_mesh, 1.05 * r.ear_repair.l2_split);
  EXPECT_GT(r.chords_split, 0u);
  EXPECT_DOUBLE_EQ(r.quality.l2_stretch, r.ear_repair.l2_split);
  EXPECT_NE(r.chords_note.find("but the map on that cut has L2 stretch"), std::string::npos) << r.chords_note;
  EXPECT_TRUE(r.certificate.bijective);
}
