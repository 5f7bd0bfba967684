// consistent_cuts: grow, place and augment two surfaces' trees alike.
//
// Glossary:
//   Scored     one surface's tree drawn with uniform Tutte weights: its
//              disc, drawing, per mesh vertex the largest stretch of its
//              copies, the distance to the cut, the quality
//   best       the landmarks, cuts and score kept so far
// Invariant: `best` holds trees grown alike on both surfaces through the
// same landmarks, with the walk they share.
#include "cutfold/augment/augment_cut.hpp"
#include "cutfold/morph/consistent_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/error.hpp"
#include "cutfold/morph/landmarks.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {
namespace {

struct Scored {
  Disc disc;
  std::vector<std::array<double, 2>> uv;
  std::vector<double> worst;     // per mesh vertex: the largest stretch of its copies; -1 where it is no candidate
  std::vector<double> distance;  // per mesh vertex: to the cut
  QualityReport quality;
};

Scored score(const ConnectedMesh& mesh, const LandmarkTree& tree, const TreeWalk& walk) {
  Disc opened = open_along_cut(mesh, tree.cut);
  ChordSplitResult split = split_chords(opened);
  const BoundaryPlacement p = place_along_tree(split.disc, tree, walk);
  Drawing d = tutte_drawing(split.disc, p, TutteWeights::Uniform);
  Scored s{std::move(split.disc), std::move(d.uv), {}, {}, {}};
  s.quality = measure_quality(s.disc, s.uv);
  s.distance = paths_to_cut(mesh, tree.cut).distance;
  s.worst = extremity_stretch(mesh, s.disc, s.uv, s.distance);
  return s;
}

// From mesh vertex v, uphill in `distance` to a local maximum.
std::uint32_t climb(const SurfaceMesh& m, const std::vector<double>& distance, std::uint32_t v) {
  for (;;) {
    std::uint32_t next = v;
    for (auto h : CGAL::halfedges_around_target(SurfaceMesh::Vertex_index(v), m)) {
      const auto w = static_cast<std::uint32_t>(m.source(h).idx());
      if (distance[w] > distance[next]) next = w;
    }
    if (next == v) return v;
    v = next;
  }
}

// The vertex of `to`'s disc nearest `uv` in its drawing, as a mesh vertex
// (disc vertices of chord midpoints are skipped).
std::uint32_t nearest_mesh_vertex(const Scored& to, const std::array<double, 2>& uv) {
  const auto& dd = to.disc.data();
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t arg = UINT32_MAX;
  for (std::size_t v = 0; v < to.uv.size(); ++v) {
    if (dd.surface_vertex[v] >= dd.mesh_vertices) continue;
    const double d = std::hypot(to.uv[v][0] - uv[0], to.uv[v][1] - uv[1]);
    if (d < best) best = d, arg = dd.surface_vertex[v];
  }
  return arg;
}

struct Cuts {
  LandmarkTrees trees;
  TreeWalk walk;
};
Cuts trees_through(const ConnectedMesh& a, const ConnectedMesh& b,
                      const std::vector<std::array<std::uint32_t, 2>>& landmarks) {
  Cuts c{consistent_landmark_trees(a, b, landmarks), {}};
  c.walk = tree_walk(a, c.trees.a, b, c.trees.b);
  // Both discs opened and placed once here, so that a tree the drawing
  // stage could not place is known before any map is drawn.
  for (int s = 0; s < 2; ++s) {
    const LandmarkTree& t = s == 0 ? c.trees.a : c.trees.b;
    place_along_tree(split_chords(open_along_cut(s == 0 ? a : b, t.cut)).disc, t, c.walk);
  }
  return c;
}

bool better(std::size_t starved, double l2, std::size_t best_starved, double best_l2, double margin) {
  if (static_cast<double>(starved) < static_cast<double>(best_starved) * (1 - margin)) return true;
  if (starved > best_starved) return false;
  return l2 < best_l2 * (1 - margin);
}

// Trees through the landmarks; landmarks too close to give the square's
// corners a vertex each (two adjacent ones, say) get pairs of the automatic
// set added, one at a time, until the trees can be placed (`added` marks
// them). Rethrows Unsupported when none helps.
Cuts trees_with_room(const ConnectedMesh& a, const ConnectedMesh& b, std::vector<std::array<std::uint32_t, 2>>& landmarks,
                     std::vector<char>& added) {
  std::vector<std::array<std::uint32_t, 2>> spare = automatic_landmarks(a, b);
  for (std::size_t next = 0;; ++next) {
    try {
      return trees_through(a, b, landmarks);
    } catch (const Unsupported&) {
      while (next < spare.size()) {
        bool repeats = false;
        for (const auto& l : landmarks) repeats = repeats || l[0] == spare[next][0] || l[1] == spare[next][1];
        if (!repeats) break;
        ++next;
      }
      if (next >= spare.size() || landmarks.size() < 2) throw;
      landmarks.push_back(spare[next]);
      added.push_back(1);
    }
  }
}


// The next pair to try: the worst extremity of the surface with the larger
// share of starved faces (then the worse extremity), and its partner on
// the other surface (where the extremity's point of the square is, climbed
// to the other's extremity). False when no extremity is left.
bool next_pair(const ConnectedMesh& a, const ConnectedMesh& b, const Scored& sa, const Scored& sb, bool& from_a,
               std::uint32_t& tip, std::uint32_t& partner) {
  const std::uint32_t wa = worst_extremity(sa.worst, sa.distance), wb = worst_extremity(sb.worst, sb.distance);
  const double share_a = sa.quality.starved_share, share_b = sb.quality.starved_share;
  from_a = share_a != share_b ? share_a > share_b
                              : std::min(sa.worst[wa], kHopelessStretch) >= std::min(sb.worst[wb], kHopelessStretch);
  const Scored& from = from_a ? sa : sb;
  const Scored& to = from_a ? sb : sa;
  tip = from_a ? wa : wb;
  if (!(from.worst[tip] > 0)) return false;
  std::array<double, 2> at{0, 0};
  const auto& fd = from.disc.data();
  for (std::size_t v = 0; v < fd.surface_vertex.size(); ++v)
    if (fd.surface_vertex[v] == tip) at = from.uv[v];
  const ConnectedMesh& other = from_a ? b : a;
  partner = climb(other.mesh(), to.distance, nearest_mesh_vertex(to, at));
  return true;
}

}  // namespace

ConsistentCuts consistent_cuts(const ConnectedMesh& a, const ConnectedMesh& b,
                               std::vector<std::array<std::uint32_t, 2>> landmarks,
                               const ConsistentCutOptions& options) {
  ConsistentCuts out;
  out.added.assign(landmarks.size(), 0);
  Cuts chains = trees_with_room(a, b, landmarks, out.added);
  out.landmarks = landmarks;
  if (options.max_added <= 0) {
    out.trees = std::move(chains.trees), out.walk = std::move(chains.walk);
    return out;
  }
  Scored sa = score(a, chains.trees.a, chains.walk), sb = score(b, chains.trees.b, chains.walk);
  auto starved_of = [](const Scored& x, const Scored& y) { return x.quality.starved_faces + y.quality.starved_faces; };
  auto l2_of = [](const Scored& x, const Scored& y) { return std::max(x.quality.l2_stretch, y.quality.l2_stretch); };
  out.starved = starved_of(sa, sb);
  out.l2 = l2_of(sa, sb);
  Cuts current = std::move(chains);
  Cuts best = current;
  std::vector<char> added = out.added;
  int since_best = 0;
  for (int round = 0; round < options.max_added && since_best < std::max(1, options.patience); ++round) {
    bool from_a = true;
    std::uint32_t tip = 0, partner = 0;
    if (!next_pair(a, b, sa, sb, from_a, tip, partner)) break;
    const Scored& to = from_a ? sb : sa;
    std::array<std::uint32_t, 2> pair = from_a ? std::array<std::uint32_t, 2>{tip, partner}
                                               : std::array<std::uint32_t, 2>{partner, tip};
    if (to.distance[partner] == 0) {  // on the other cut already: not a candidate again
      (from_a ? sa : sb).worst[tip] = -1;
      ++since_best;
      continue;
    }
    std::vector<std::array<std::uint32_t, 2>> tried = landmarks;
    std::vector<char> tried_added = added;
    tried.push_back(pair);
    tried_added.push_back(1);
    ConsistentRound r;
    r.pair = pair;
    r.from_a = from_a;
    Cuts next;
    try {
      next = trees_through(a, b, tried);
    } catch (const Unsupported&) {
      // The trees cannot reach it: not a candidate again, a round without a gain.
      r.traced = false;
      (from_a ? sa : sb).worst[tip] = -1;
      out.rounds.push_back(r);
      ++since_best;
      continue;
    }
    Scored na = score(a, next.trees.a, next.walk), nb = score(b, next.trees.b, next.walk);
    r.starved = starved_of(na, nb);
    r.l2 = l2_of(na, nb);
    // Later rounds search from the new trees either way (its candidates
    // differ), as the texture augmentation does.
    landmarks = tried;
    added = tried_added;
    sa = std::move(na);
    sb = std::move(nb);
    current = std::move(next);
    if (better(r.starved, r.l2, out.starved, out.l2, options.margin)) {
      r.kept = true;
      for (std::size_t k = out.rounds.size() - static_cast<std::size_t>(since_best); k < out.rounds.size(); ++k)
        out.rounds[k].kept = true;
      out.starved = r.starved;
      out.l2 = r.l2;
      out.landmarks = landmarks;
      out.added = added;
      best = current;
      since_best = 0;
    } else {
      ++since_best;
    }
    out.rounds.push_back(r);
  }
  out.trees = std::move(best.trees);
  out.walk = std::move(best.walk);
  return out;
}

}  // namespace cutfold
