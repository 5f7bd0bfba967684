// Junction ears moved along the cut (ear_repair.hpp).
#include "cutfold/augment/ear_repair.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>
#include <unordered_map>

#include "cutfold/boundary/corners.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {

using V = SurfaceMesh::Vertex_index;
using E = SurfaceMesh::Edge_index;
using H = SurfaceMesh::Halfedge_index;

// What a cut's disc needs: the fewest corners, and its ears as (apex, one
// chord end, the other) mesh vertices.
struct Needs {
  std::size_t corners = 0;
  std::vector<std::array<std::uint32_t, 3>> ears;
  // The corners the placement would take (corners_avoiding_chords), by how
  // unequal they make the square's sides: the longest side's boundary
  // length over a quarter of the perimeter (1: the quarter points; the
  // sides are then stretched alike). Infinite when four corners do not do.
  double imbalance = HUGE_VAL;
};

Needs needs_of(const ConnectedMesh& mesh, const CutGraph& cut) {
  const Disc disc = open_along_cut(mesh, cut);
  const auto& d = disc.data();
  const std::size_t n = d.boundary.size();
  const auto chords = boundary_chords(disc);
  Needs out;
  out.corners = corners_needed(n, chords).count;
  auto vertex_at = [&](std::size_t p) { return d.surface_vertex[d.boundary[p % n]]; };
  for (const auto& [i, j] : chords) {
    if (j - i == 2) out.ears.push_back({vertex_at(i + 1), vertex_at(i), vertex_at(j)});
    else if (n - (j - i) == 2) out.ears.push_back({vertex_at(j + 1), vertex_at(j), vertex_at(i)});
  }
  if (const auto corners = corners_avoiding_chords(disc, chords)) {
    std::vector<double> along(n + 1, 0);  // boundary length from position 0
    for (std::size_t p = 0; p < n; ++p) {
      const auto& a = d.points[d.surface_vertex[d.boundary[p]]];
      const auto& b = d.points[d.surface_vertex[d.boundary[(p + 1) % n]]];
      along[p + 1] = along[p] + std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                                          (a[2] - b[2]) * (a[2] - b[2]));
    }
    double longest = 0;
    for (int k = 0; k < 4; ++k) {
      const std::size_t from = (*corners)[k], to = (*corners)[(k + 1) % 4];
      longest = std::max(longest, to > from ? along[to] - along[from] : along[n] - along[from] + along[to]);
    }
    out.imbalance = along[n] > 0 ? longest / (along[n] / 4) : 1;
  }
  return out;
}

double length(const SurfaceMesh& m, V a, V b) {
  const auto& p = m.point(a);
  const auto& q = m.point(b);
  return std::sqrt(CGAL::to_double(CGAL::squared_distance(p, q)));
}

class Repairer {
 public:
  Repairer(const ConnectedMesh& mesh, int tail) : m_(mesh.mesh()), tail_(tail) {}

  // The cut edges at v (surface boundary edges included).
  int cut_degree(const std::vector<char>& in_cut, V v) const {
    int k = 0;
    for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) k += in_cut[m_.edge(h).idx()];
    return k;
  }
  bool on_surface_boundary(V v) const { return m_.is_border(v); }

  // Candidate cuts for the ear at apex b with chord ends a, c: the edge
  // b-x (x = a or c) and the branch beyond it through vertices of cut
  // degree 2 (at most tail_ edges) taken out, the branch's new end joined
  // to a cut vertex near b (not b) by the shortest path off the cut.
  std::vector<std::vector<char>> candidates(const std::vector<char>& in_cut, std::uint32_t apex, std::uint32_t a,
                                            std::uint32_t c) const {
    std::vector<std::vector<char>> out;
    const V b(apex);
    for (std::uint32_t x0 : {a, c}) {
      const H h0 = m_.halfedge(b, V(x0));
      if (h0 == SurfaceMesh::null_halfedge()) continue;
      const E e0 = m_.edge(h0);
      if (!in_cut[e0.idx()] || m_.is_border(e0)) continue;
      for (int k = 1; k <= tail_; ++k) {
        std::vector<char> cut = in_cut;
        // Walk the branch from b through x0: remove k edges.
        V prev = b, cur(x0);
        cut[e0.idx()] = 0;
        bool ok = true;
        for (int s = 1; s < k && ok; ++s) {
          if (cut_degree(in_cut, cur) != 2 || on_surface_boundary(cur)) ok = false;
          V next;
          for (H h : CGAL::halfedges_around_target(m_.halfedge(cur), m_)) {
            const V w = m_.source(h);
            if (w != prev && in_cut[m_.edge(h).idx()]) next = w;
          }
          if (!ok || next == SurfaceMesh::null_vertex()) break;
          cut[m_.edge(m_.halfedge(cur, next)).idx()] = 0;  // an edge: next is cur's neighbour
          prev = cur;
          cur = next;
        }
        if (!ok) break;
        for (auto& j : rejoin(cut, cur, b)) out.push_back(std::move(j));
      }
    }
    return out;
  }

 private:
  // From `end` (on the branch, now its loose end), the shortest paths
  // through vertices off `cut` to each cut vertex within three rings of b
  // but b: one candidate per target reached.
  std::vector<std::vector<char>> rejoin(const std::vector<char>& cut, V end, V b) const {
    std::vector<char> on_cut(m_.number_of_vertices(), 0);
    for (E e : m_.edges())
      if (cut[e.idx()]) on_cut[m_.vertex(e, 0).idx()] = on_cut[m_.vertex(e, 1).idx()] = 1;
    // Targets: cut vertices within three rings of b.
    std::vector<int> ring(m_.number_of_vertices(), -1);
    std::vector<V> near{b};
    ring[b.idx()] = 0;
    for (std::size_t i = 0; i < near.size(); ++i)
      if (ring[near[i].idx()] < 3)
        for (V w : CGAL::vertices_around_target(m_.halfedge(near[i]), m_))
          if (ring[w.idx()] < 0) ring[w.idx()] = ring[near[i].idx()] + 1, near.push_back(w);
    // Dijkstra from `end` through off-cut vertices within three rings of b.
    std::vector<double> dist(m_.number_of_vertices(), HUGE_VAL);
    std::vector<V> from(m_.number_of_vertices());
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    dist[end.idx()] = 0;
    q.push({0, end.idx()});
    std::vector<V> reached;
    while (!q.empty()) {
      auto [dv, vi] = q.top();
      q.pop();
      const V v(vi);
      if (dv > dist[vi]) continue;
      if (v != end && on_cut[vi]) {
        if (v != b && ring[vi] >= 0) reached.push_back(v);
        continue;  // paths end at the first cut vertex
      }
      for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) {
        const V w = m_.source(h);
        if (cut[m_.edge(h).idx()]) continue;
        if (ring[w.idx()] < 0 && !on_cut[w.idx()]) continue;  // stay near the junction
        const double nd = dv + length(m_, v, w);
        if (nd < dist[w.idx()]) dist[w.idx()] = nd, from[w.idx()] = v, q.push({nd, w.idx()});
      }
    }
    std::vector<std::vector<char>> out;
    for (V t : reached) {
      std::vector<char> c = cut;
      for (V v = t; v != end; v = from[v.idx()]) c[m_.edge(m_.halfedge(from[v.idx()], v)).idx()] = 1;
      out.push_back(std::move(c));
    }
    return out;
  }

  const SurfaceMesh& m_;
  int tail_;
};


// Phase one: the ears counted where the cut turns round a single face, and
// taken away by local moves judged by the ears at the vertices each touches
// (no disc is opened per candidate). An ear of the disc is a boundary
// corner with one face: a halfedge h into a cut vertex, with its face on
// its left, whose next edge in that face is a cut edge too.
class EarMover {
 public:
  EarMover(const SurfaceMesh& m, std::vector<char> in_cut, int tail)
      : m_(m), in_cut_(std::move(in_cut)), deg_(m.number_of_vertices(), 0), tail_(tail) {
    for (E e : m_.edges()) {
      if (m_.is_border(e)) in_cut_[e.idx()] = 1;
      if (!in_cut_[e.idx()]) continue;
      ++deg_[m_.vertex(e, 0).idx()];
      ++deg_[m_.vertex(e, 1).idx()];
      sides_ += m_.is_border(e) ? 1 : 2;
    }
  }

  struct Ear {
    H h;             // into the apex, its face the ear
    bool fixed = false;  // both edges on the surface's own boundary: no cut moves it
  };

  // The disc's boundary walked from the cut halfedge `start` (face on its
  // left): the ears met, and whether the walk covered every cut side (the
  // complement is then one region bounded by one walk).
  bool walk(H start, std::vector<Ear>* ears) const {
    std::size_t steps = 0;
    H h = start;
    do {
      if (++steps > sides_) return false;
      H g = h;
      bool first = true;
      for (std::size_t guard = 0;; ++guard, first = false) {
        const H o = m_.next(g);
        if (in_cut_[m_.edge(o).idx()]) {
          if (first && ears && !in_cut_[m_.edge(m_.next(o)).idx()])
            ears->push_back({h, m_.is_border(m_.edge(h)) && m_.is_border(m_.edge(o))});
          h = o;
          break;
        }
        g = m_.opposite(o);
        if (guard > 64 * 1024) return false;
      }
    } while (h != start);
    return steps == sides_;
  }

  H any_cut_halfedge() const {
    for (E e : m_.edges())
      if (in_cut_[e.idx()]) {
        const H h = m_.halfedge(e, 0);
        return m_.is_border(h) ? m_.opposite(h) : h;
      }
    return SurfaceMesh::null_halfedge();
  }

  bool is_ear(H h) const {
    if (!in_cut_[m_.edge(h).idx()] || m_.is_border(h)) return false;
    const H o = m_.next(h);
    return in_cut_[m_.edge(o).idx()] && !in_cut_[m_.edge(m_.next(o)).idx()];
  }

  // Ears with their apex at v.
  int ears_at(V v) const {
    if (!deg_[v.idx()]) return 0;
    int k = 0;
    for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_)) k += is_ear(h);
    return k;
  }

  // A move: edges set into (1) or out of (0) the cut, spurs pruned after.
  struct Move {
    std::vector<std::pair<std::uint32_t, char>> set;
    double added = 0;  // cut length added (negative: shortened)
  };
  struct Applied {
    std::vector<std::uint32_t> flipped;  // edges whose flag changed, in order
    int euler = 0;                       // the change in the cut graph's V - E
  };

  Applied apply(const Move& mv) {
    Applied a;
    for (const auto& [e, value] : mv.set) flip_to(e, value, a);
    // Prune spurs: a vertex with one cut edge, off the surface's boundary.
    std::vector<std::uint32_t> stack;
    for (std::uint32_t e : a.flipped)
      for (int k = 0; k < 2; ++k) stack.push_back(m_.vertex(E(e), k).idx());
    while (!stack.empty()) {
      const V v(stack.back());
      stack.pop_back();
      if (deg_[v.idx()] != 1 || m_.is_border(v)) continue;
      for (H h : CGAL::halfedges_around_target(m_.halfedge(v), m_))
        if (in_cut_[m_.edge(h).idx()]) {
          flip_to(m_.edge(h).idx(), 0, a);
          stack.push_back(m_.source(h).idx());
          break;
        }
    }
    return a;
  }
  void revert(const Applied& a) {
    for (auto it = a.flipped.rbegin(); it != a.flipped.rend(); ++it) {
      Applied ignored;
      flip_to(*it, !in_cut_[*it], ignored);
    }
  }

  // The vertices whose ears a flip of these edges can change: the edges'
  // ends and, per face beside them, the vertex across.
  std::vector<V> touched(const Applied& a) const {
    std::vector<V> out;
    for (std::uint32_t e : a.flipped)
      for (int k = 0; k < 2; ++k) {
        const H h = m_.halfedge(E(e), k);
        out.push_back(m_.target(h));
        if (!m_.is_border(h)) out.push_back(m_.target(m_.next(h)));
      }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
  }
  int ears_on(const std::vector<V>& vs) const {
    int k = 0;
    for (V v : vs) k += ears_at(v);
    return k;
  }

  // Candidate moves for the ear whose face is that of h (into apex b, the
  // ear's other cut edge next(h)).
  std::vector<Move> candidates(H h) {
    std::vector<Move> out;
    const V b = m_.target(h);
    const H o = m_.next(h);
    // The path through b turns round the ear alone: take the ear's third
    // edge instead of its two (Figure 4b's step).
    if (deg_[b.idx()] == 2 && !m_.is_border(b) && !m_.is_border(m_.edge(h)) && !m_.is_border(m_.edge(o))) {
      const H third = m_.next(o);
      out.push_back({{{m_.edge(h).idx(), 0}, {m_.edge(o).idx(), 0}, {m_.edge(third).idx(), 1}},
                     edge_length(third) - edge_length(h) - edge_length(o)});
    }
    // The branch leaving b along either edge taken back up to tail_ edges
    // and rejoined near b.
    for (const H first : {m_.opposite(h), o}) {  // both leave b
      if (m_.is_border(m_.edge(first))) continue;
      Move removal;
      double removed = 0;
      H along = first;
      for (int k = 1; k <= tail_; ++k) {
        removal.set.push_back({m_.edge(along).idx(), 0});
        removed += edge_length(along);
        const V end = m_.target(along);
        Applied a;
        for (const auto& [e, value] : removal.set) flip_to(e, value, a);
        for (auto& [path, length] : rejoin(end, b)) {
          Move mv = removal;
          for (std::uint32_t e : path) mv.set.push_back({e, 1});
          mv.added = length - removed;
          out.push_back(std::move(mv));
        }
        revert(a);
        // Go on along the branch through a vertex of cut degree 2 only.
        if (deg_[end.idx()] != 2 || m_.is_border(end)) break;
        H next = SurfaceMesh::null_halfedge();
        for (H g : CGAL::halfedges_around_source(end, m_))
          if (m_.edge(g) != m_.edge(along) && in_cut_[m_.edge(g).idx()]) next = g;
        if (next == SurfaceMesh::null_halfedge()) break;
        along = next;
      }
    }
    return out;
  }

  const std::vector<char>& in_cut() const { return in_cut_; }

 private:
  void flip_to(std::uint32_t e, char value, Applied& a) {
    if (in_cut_[e] == value) return;
    in_cut_[e] = value;
    const int d = value ? 1 : -1;
    a.euler -= d;  // an edge in: V - E falls by one
    for (int k = 0; k < 2; ++k) {
      int& dv = deg_[m_.vertex(E(e), k).idx()];
      if (dv == 0 && d > 0) ++a.euler;  // a vertex joins the cut
      dv += d;
      if (dv == 0) --a.euler;           // a vertex leaves it
    }
    sides_ += static_cast<std::size_t>(static_cast<long>(d) * (m_.is_border(E(e)) ? 1 : 2));
    a.flipped.push_back(e);
  }
  double edge_length(H h) const { return length(m_, m_.source(h), m_.target(h)); }

  // From `end` (the branch's loose end), paths through vertices off the
  // cut within kRings rings of b to each cut vertex t there but `end`, one
  // per edge w-t they may arrive by (the edge decides which gap round t
  // the branch splits, hence whether it makes an ear there): the shortest
  // path to w, then w-t. (edges, length) per arrival.
  static constexpr int kRings = 4;
  std::vector<std::pair<std::vector<std::uint32_t>, double>> rejoin(V end, V b) const {
    std::unordered_map<std::uint32_t, int> ring{{b.idx(), 0}};
    std::vector<V> near{b};
    for (std::size_t i = 0; i < near.size(); ++i) {
      const int r = ring[near[i].idx()];
      if (r < kRings)
        for (V w : CGAL::vertices_around_target(m_.halfedge(near[i]), m_))
          if (ring.emplace(w.idx(), r + 1).second) near.push_back(w);
    }
    std::unordered_map<std::uint32_t, std::pair<double, H>> best;  // distance, halfedge arrived by
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
    best[end.idx()] = {0, SurfaceMesh::null_halfedge()};
    q.push({0, end.idx()});
    std::vector<V> settled;  // `end` and the vertices off the cut reached
    while (!q.empty()) {
      const auto [dv, vi] = q.top();
      q.pop();
      if (dv > best[vi].first) continue;
      const V v(vi);
      settled.push_back(v);
      for (H g : CGAL::halfedges_around_source(v, m_)) {
        const V w = m_.target(g);
        if (in_cut_[m_.edge(g).idx()] || deg_[w.idx()] || !ring.count(w.idx())) continue;
        const double nd = dv + edge_length(g);
        auto it = best.find(w.idx());
        if (it == best.end() || nd < it->second.first) best[w.idx()] = {nd, g}, q.push({nd, w.idx()});
      }
    }
    std::vector<std::pair<std::vector<std::uint32_t>, double>> out;
    for (V w : settled)
      for (H g : CGAL::halfedges_around_source(w, m_)) {
        const V t = m_.target(g);
        if (t == end || !deg_[t.idx()] || in_cut_[m_.edge(g).idx()] || !ring.count(t.idx())) continue;
        std::vector<std::uint32_t> path{m_.edge(g).idx()};
        for (V v = w; v != end;) {
          const H a = best[v.idx()].second;
          path.push_back(m_.edge(a).idx());
          v = m_.source(a);
        }
        out.push_back({std::move(path), best[w.idx()].first + edge_length(g)});
      }
    return out;
  }

  const SurfaceMesh& m_;
  std::vector<char> in_cut_;
  std::vector<int> deg_;
  std::size_t sides_ = 0;
  int tail_;
};

// Phase one's greedy: per ear, of the candidates that remove ears at the
// vertices they touch, the one adding the least seam (then removing the
// most) whose change of V - E is 0 and whose walk still covers the cut;
// passes over the ears until one removes none. Returns the
// cut's edges, and the junction ears before and after (the surface's own
// ears not counted). At most `budget` candidates are judged.
struct PhaseOne {
  std::vector<char> in_cut;
  std::size_t ears_before = 0, ears_after = 0, fixed_ears = 0, moved = 0, judged = 0;
  double added = 0;  // seam length added by the moves kept
};
PhaseOne move_ears(const SurfaceMesh& m, const std::vector<char>& in_cut, int tail, std::size_t budget,
                   double max_added) {
  EarMover mover(m, in_cut, tail);
  PhaseOne out;
  std::vector<EarMover::Ear> ears;
  if (!mover.walk(mover.any_cut_halfedge(), &ears)) throw InternalError("repair_junction_ears: the cut given is not one walk");
  for (const auto& e : ears) (e.fixed ? out.fixed_ears : out.ears_before) += 1;
  out.ears_after = out.ears_before;
  bool improved = out.ears_before > 0 && out.fixed_ears <= 4;
  while (improved && out.judged < budget) {
    improved = false;
    for (const auto& ear : ears) {
      if (ear.fixed || !mover.is_ear(ear.h) || out.judged >= budget) continue;
      struct Scored {
        int delta;
        double added;
        std::size_t index;
      };
      auto moves = mover.candidates(ear.h);
      std::vector<Scored> scored;
      for (std::size_t i = 0; i < moves.size(); ++i) {
        ++out.judged;
        const auto a = mover.apply(moves[i]);
        const auto around = mover.touched(a);
        const int after = mover.ears_on(around);
        mover.revert(a);
        const int delta = after - mover.ears_on(around);
        if (delta < 0 && out.added + moves[i].added <= max_added) scored.push_back({delta, moves[i].added, i});
      }
      std::sort(scored.begin(), scored.end(), [](const Scored& x, const Scored& y) {
        return x.added != y.added ? x.added < y.added : x.delta < y.delta;
      });
      for (const auto& s : scored) {
        if (out.judged >= budget) break;
        out.judged += 8;  // a walk costs about as much as eight local judgements on a short cut
        const auto a = mover.apply(moves[s.index]);
        H start = SurfaceMesh::null_halfedge();
        for (std::uint32_t e : a.flipped)
          if (mover.in_cut()[e]) {
            const H h = m.halfedge(E(e), 0);
            start = m.is_border(h) ? m.opposite(h) : h;
          }
        // The cut graph's Euler characteristic kept and one walk round it:
        // the complement is one disc (proofs/chord_free_disc.md).
        if (a.euler == 0 && start != SurfaceMesh::null_halfedge() && mover.walk(start, nullptr)) {
          ++out.moved;
          out.added += moves[s.index].added;
          improved = true;
          break;
        }
        mover.revert(a);
      }
    }
    ears.clear();
    mover.walk(mover.any_cut_halfedge(), &ears);
  }
  out.ears_after = 0;
  for (const auto& e : ears) out.ears_after += !e.fixed;
  out.in_cut = mover.in_cut();
  return out;
}

// `cut` with its edges replaced by `in_cut` (walked again by
// cut_from_edges, which throws when they are not one walk); the rest of
// its record (how it was found, its augmentation) kept.
CutGraph with_edges(const ConnectedMesh& mesh, const CutGraph& cut, std::vector<char> in_cut) {
  const CutGraph walked = cut_from_edges(mesh, std::move(in_cut), cut.method);
  CutGraph c = cut;
  c.walk = walked.walk;
  c.in_cut = walked.in_cut;
  c.final_cut = walked.final_cut;
  c.surface_boundary = walked.surface_boundary;
  return c;
}

}  // namespace

CutGraph repair_junction_ears(const ConnectedMesh& mesh, const CutGraph& cut, EarRepair* report, int tail,
                              int budget, double max_imbalance, double max_growth, std::size_t local_budget) {
  EarRepair r;
  Needs now = needs_of(mesh, cut);
  r.corners_before = r.corners_after = now.corners;
  if (now.corners <= 4) {
    if (report) *report = r;
    return cut;
  }
  // Phase one: ears taken away by local moves, judged without opening the
  // disc; the disc is opened once, after.
  CutGraph current = cut;
  const double longest_seam = cut.final_cut.length * max_growth;
  const PhaseOne one = move_ears(mesh.mesh(), cut.in_cut, tail, local_budget,
                                 longest_seam - cut.final_cut.length);
  r.ears_before = one.ears_before;
  r.ears_after = one.ears_after;
  r.surface_ears = one.fixed_ears;
  r.judged = one.judged;
  if (one.moved > 0) {
    try {
      CutGraph c = with_edges(mesh, current, one.in_cut);
      Needs n = needs_of(mesh, c);
      ++r.tried;
      r.moved = one.moved;
      current = std::move(c);
      now = std::move(n);
    } catch (const Error&) {
      // Every kept move keeps V - E and one walk, so the edges are a cut
      // (proofs/chord_free_disc.md) and this is not expected; were they
      // not, the cut given is kept and phase two starts from it.
    }
  }
  const Repairer repairer(mesh, tail);
  bool improved = now.corners <= 6;
  // Better: fewer corners needed while more than four are; then sides
  // nearer equal (each corner the chords no longer pin is one the
  // placement may put nearer its quarter point), by 2% at least.
  auto better = [](const Needs& a, const Needs& b) {
    if (b.corners > 4 || a.corners > 4) return a.corners < b.corners;
    return a.imbalance < b.imbalance * 0.98;
  };
  while (improved && now.imbalance > 1.05 && static_cast<int>(r.tried) < budget) {
    improved = false;
    std::optional<CutGraph> best;
    Needs best_needs = now;
    double best_length = HUGE_VAL;
    for (const auto& ear : now.ears) {
      for (auto& in_cut : repairer.candidates(current.in_cut, ear[0], ear[1], ear[2])) {
        if (static_cast<int>(r.tried) >= budget) break;
        ++r.tried;
        CutGraph c;
        Needs n;
        try {
          c = with_edges(mesh, current, std::move(in_cut));
          n = needs_of(mesh, c);
        } catch (const Error&) {
          continue;  // the edges do not open the surface into one disc: not a cut
        }
        if (c.final_cut.length > longest_seam) continue;
        if (better(n, best_needs) || (best && !better(best_needs, n) && c.final_cut.length < best_length)) {
          best_needs = n;
          best_length = c.final_cut.length;
          best = std::move(c);
        }
      }
      if (best && better(best_needs, now)) break;  // one ear at a time
    }
    if (best && better(best_needs, now)) {
      current = std::move(*best);
      now = std::move(best_needs);
      ++r.moved;
      improved = true;
    }
  }
  r.corners_after = now.corners;
  r.side_imbalance = now.imbalance;
  r.seam_growth = cut.final_cut.length > 0 ? current.final_cut.length / cut.final_cut.length : 1;
  r.repaired = now.corners <= 4 && r.moved > 0 && now.imbalance <= max_imbalance;
  if (report) *report = r;
  return r.repaired ? current : cut;
}

}  // namespace cutfold
