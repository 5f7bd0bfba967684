// consistent_cuts: chain, cut, place and augment two surfaces alike.
//
// Glossary:
//   Scored     one surface's chain drawn with uniform Tutte weights: its
//              disc, drawing, per mesh vertex the largest stretch of its
//              copies, the distance to the cut, the quality
//   best       the landmarks, cuts and score kept so far
// Invariant: `best` holds chains traced on both surfaces through the same
// landmarks in the same order, with ticks shared by both.
#include "cutfold/morph/consistent_cuts.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/error.hpp"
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

Scored score(const ConnectedMesh& mesh, const LandmarkChainCut& chain, const ChainTicks& ticks) {
  Disc opened = open_along_cut(mesh, chain.cut);
  ChordSplitResult split = split_chords(opened);
  const BoundaryPlacement p = place_along_chain(split.disc, chain.path, chain.node_at, ticks);
  Drawing d = tutte_drawing(split.disc, p, TutteWeights::Uniform);
  Scored s{std::move(split.disc), std::move(d.uv), {}, {}, {}};
  s.quality = measure_quality(s.disc, s.uv);
  const auto& dd = s.disc.data();
  const std::vector<double> vs = vertex_stretch(s.disc, s.uv);
  const SurfaceMesh& m = mesh.mesh();
  s.worst.assign(m.number_of_vertices(), 0.0);
  for (std::size_t v = 0; v < vs.size(); ++v) {
    const auto p0 = dd.surface_vertex[v];
    if (p0 < dd.mesh_vertices) s.worst[p0] = std::max(s.worst[p0], vs[v]);
  }
  s.distance = paths_to_cut(mesh, chain.cut).distance;
  for (auto v : m.vertices()) {
    bool peak = s.distance[v.idx()] > 0;
    for (auto h : CGAL::halfedges_around_target(v, m)) peak = peak && s.distance[m.source(h).idx()] <= s.distance[v.idx()];
    if (!peak) s.worst[v.idx()] = -1;
  }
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

// The mean of two landmark pairs' distances on A and on B.
double gap(const ConnectedMesh& a, const ConnectedMesh& b, const std::array<std::uint32_t, 2>& x,
           const std::array<std::uint32_t, 2>& y) {
  auto d = [](const SurfaceMesh& m, std::uint32_t p, std::uint32_t q) {
    return std::sqrt(CGAL::squared_distance(m.point(SurfaceMesh::Vertex_index(p)), m.point(SurfaceMesh::Vertex_index(q))));
  };
  return (d(a.mesh(), x[0], y[0]) + d(b.mesh(), x[1], y[1])) / 2;
}

struct Chains {
  LandmarkChainCut a, b;
  ChainTicks ticks;
};
Chains chains_through(const ConnectedMesh& a, const ConnectedMesh& b,
                      const std::vector<std::array<std::uint32_t, 2>>& landmarks) {
  std::vector<std::uint32_t> na, nb;
  for (const auto& p : landmarks) na.push_back(p[0]), nb.push_back(p[1]);
  Chains c{landmark_chain_cut(a, na), landmark_chain_cut(b, nb), {}};
  c.ticks = chain_ticks(c.a.segment_length, c.a.segment_edges, c.b.segment_length, c.b.segment_edges);
  return c;
}

bool better(std::size_t starved, double l2, std::size_t best_starved, double best_l2, double margin) {
  if (static_cast<double>(starved) < static_cast<double>(best_starved) * (1 - margin)) return true;
  if (starved > best_starved) return false;
  return l2 < best_l2 * (1 - margin);
}

}  // namespace

ConsistentCuts consistent_cuts(const ConnectedMesh& a, const ConnectedMesh& b,
                               std::vector<std::array<std::uint32_t, 2>> landmarks,
                               const ConsistentCutOptions& options) {
  {
    const std::vector<std::size_t> order = chain_order(a, b, landmarks);
    std::vector<std::array<std::uint32_t, 2>> chained;
    for (auto i : order) chained.push_back(landmarks[i]);
    landmarks = std::move(chained);
  }
  ConsistentCuts out;
  Chains chains = chains_through(a, b, landmarks);
  out.landmarks = landmarks;
  out.added.assign(landmarks.size(), 0);
  if (options.max_added <= 0) {
    out.a = std::move(chains.a), out.b = std::move(chains.b), out.ticks = std::move(chains.ticks);
    return out;
  }
  Scored sa = score(a, chains.a, chains.ticks), sb = score(b, chains.b, chains.ticks);
  auto starved_of = [](const Scored& x, const Scored& y) { return x.quality.starved_faces + y.quality.starved_faces; };
  auto l2_of = [](const Scored& x, const Scored& y) { return std::max(x.quality.l2_stretch, y.quality.l2_stretch); };
  out.starved = starved_of(sa, sb);
  out.l2 = l2_of(sa, sb);
  Chains current = std::move(chains);
  Chains best = current;
  std::vector<char> added = out.added;
  int since_best = 0;
  for (int round = 0; round < options.max_added && since_best < std::max(1, options.patience); ++round) {
    // The worst extremity of either surface (stretches beyond 1e3 tie, the
    // farthest from its cut first), and its partner on the other.
    constexpr double kHopeless = 1e3;
    auto worst_of = [&](const Scored& sc) {
      std::uint32_t arg = 0;
      auto key = [&](std::uint32_t v) { return std::pair{std::min(sc.worst[v], kHopeless), sc.distance[v]}; };
      for (std::uint32_t v = 1; v < sc.worst.size(); ++v)
        if (key(v) > key(arg)) arg = v;
      return arg;
    };
    const std::uint32_t wa = worst_of(sa), wb = worst_of(sb);
    // The surface with the larger share of starved faces (then the worse
    // extremity) is the one to cut further.
    const double share_a = sa.quality.starved_share, share_b = sb.quality.starved_share;
    const bool from_a = share_a != share_b ? share_a > share_b
                                           : std::min(sa.worst[wa], kHopeless) >= std::min(sb.worst[wb], kHopeless);
    const Scored& from = from_a ? sa : sb;
    const Scored& to = from_a ? sb : sa;
    const std::uint32_t tip = from_a ? wa : wb;
    if (!(from.worst[tip] > 0)) break;
    std::array<double, 2> at{0, 0};
    const auto& fd = from.disc.data();
    for (std::size_t v = 0; v < fd.surface_vertex.size(); ++v)
      if (fd.surface_vertex[v] == tip) at = from.uv[v];
    const ConnectedMesh& other = from_a ? b : a;
    const std::uint32_t partner = climb(other.mesh(), to.distance, nearest_mesh_vertex(to, at));
    std::array<std::uint32_t, 2> pair = from_a ? std::array<std::uint32_t, 2>{tip, partner}
                                               : std::array<std::uint32_t, 2>{partner, tip};
    if (to.distance[partner] == 0) {  // on the other cut already: not a candidate again
      (from_a ? sa : sb).worst[tip] = -1;
      ++since_best;
      continue;
    }
    // Inserted where it lengthens the chain least (a detour into the
    // extremity and back between two consecutive landmarks, or an end).
    const std::size_t n = landmarks.size();
    std::size_t where = 0;
    double least = gap(a, b, pair, landmarks.front());
    if (gap(a, b, pair, landmarks.back()) < least) least = gap(a, b, pair, landmarks.back()), where = n;
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double extra =
          gap(a, b, landmarks[k], pair) + gap(a, b, pair, landmarks[k + 1]) - gap(a, b, landmarks[k], landmarks[k + 1]);
      if (extra < least) least = extra, where = k + 1;
    }
    std::vector<std::array<std::uint32_t, 2>> tried = landmarks;
    std::vector<char> tried_added = added;
    tried.insert(tried.begin() + static_cast<std::ptrdiff_t>(where), pair);
    tried_added.insert(tried_added.begin() + static_cast<std::ptrdiff_t>(where), 1);
    ConsistentRound r;
    r.pair = pair;
    r.from_a = from_a;
    Chains next;
    try {
      next = chains_through(a, b, tried);
    } catch (const Unsupported&) {
      // The chain cannot reach it: not a candidate again, a round without a gain.
      r.traced = false;
      (from_a ? sa : sb).worst[tip] = -1;
      out.rounds.push_back(r);
      ++since_best;
      continue;
    }
    Scored na = score(a, next.a, next.ticks), nb = score(b, next.b, next.ticks);
    r.starved = starved_of(na, nb);
    r.l2 = l2_of(na, nb);
    // Later rounds search from the new chain either way (its candidates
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
  out.a = std::move(best.a);
  out.b = std::move(best.b);
  out.ticks = std::move(best.ticks);
  return out;
}

}  // namespace cutfold
