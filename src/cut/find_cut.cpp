// find_cut (§2.1).
//
// Glossary:
//   nxt, prv   the boundary walk as a doubly linked cyclic list over halfedge
//              indices; kNone marks a halfedge not on the walk. Written by
//              every operation, read by every operation.
//   in_S       faces already in the open disc (growing only).
//   in_cut     edges on the walk (both halfedges of an edge are on the walk
//              exactly when the edge is in the cut, once growing has ended).
//   deg        number of cut edges at each vertex (switching only).
//   work       halfedges whose neighbourhood on the walk changed and must be
//              looked at again.
// Invariant of every step: the walk traces the boundary of an open disc
// (proofs/cut_is_a_disc.md), each walk halfedge has its face on its left,
// target(h) == source(nxt[h]).
#include "cutfold/cut/find_cut.hpp"

#include <cmath>
#include <deque>
#include <utility>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;
using H = SurfaceMesh::Halfedge_index;

struct Walk {
  const SurfaceMesh& m;
  std::vector<std::uint32_t> nxt, prv;
  std::size_t size = 0;
  std::uint32_t any = kNone;  // some halfedge on the walk

  explicit Walk(const SurfaceMesh& mesh)
      : m(mesh), nxt(mesh.number_of_halfedges(), kNone), prv(mesh.number_of_halfedges(), kNone) {}

  bool on(std::uint32_t h) const { return nxt[h] != kNone; }
  void link(std::uint32_t a, std::uint32_t b) {
    nxt[a] = b;
    prv[b] = a;
  }
  void unlink(std::uint32_t h) {
    nxt[h] = prv[h] = kNone;
    if (any == h) any = kNone;
  }
};

std::uint32_t idx(H h) { return static_cast<std::uint32_t>(h.idx()); }
H hal(std::uint32_t i) { return H(i); }

double edge_length(const SurfaceMesh& m, std::uint32_t h) {
  const auto& p = m.point(m.source(hal(h)));
  const auto& q = m.point(m.target(hal(h)));
  return std::sqrt(CGAL::squared_distance(p, q));
}

CutLength measure(const SurfaceMesh& m, const Walk& w) {
  CutLength c;
  c.edges = w.size / 2;
  if (w.size == 0) return c;
  std::uint32_t h = w.any;
  do {
    c.length += edge_length(m, h);
    h = w.nxt[h];
  } while (h != w.any);
  c.length /= 2;  // every cut edge is walked twice
  return c;
}

}  // namespace

const NameTable<CutMethod>& cut_method_names() {
  static const NameTable<CutMethod> table{{CutMethod::ShortLoops, "short-loops"}, {CutMethod::Paper, "paper"}};
  return table;
}

const char* cut_method_name(CutMethod m) { return name_in(cut_method_names(), m); }

namespace {
// Growing (Figure 3). The walk is the boundary of the grown region S.
void grow(const SurfaceMesh& m, Walk& w) {
  std::vector<char> in_S(m.number_of_faces(), 0);
  std::deque<std::uint32_t> work;
  {
    auto f0 = *m.faces().begin();
    H h0 = m.halfedge(f0), h1 = m.next(h0), h2 = m.next(h1);
    w.link(idx(h0), idx(h1));
    w.link(idx(h1), idx(h2));
    w.link(idx(h2), idx(h0));
    w.size = 3;
    w.any = idx(h0);
    in_S[f0.idx()] = 1;
    work = {idx(h0), idx(h1), idx(h2)};
  }
  while (!work.empty()) {
    std::uint32_t h = work.front();
    work.pop_front();
    if (!w.on(h)) continue;
    H o = m.opposite(hal(h));
    auto f = m.face(o);
    if (in_S[f.idx()]) continue;
    // f joins S through edge(h): h leaves the walk, the two other sides of f
    // take its place, in order (u->w, w->v for h = u->v).
    in_S[f.idx()] = 1;
    std::uint32_t a = idx(m.next(o)), b = idx(m.next(m.next(o)));
    std::uint32_t p = w.prv[h], n = w.nxt[h];
    w.unlink(h);
    w.link(p, a);
    w.link(a, b);
    w.link(b, n);
    w.any = a;
    w.size += 1;
    work.push_back(a);
    work.push_back(b);
  }
  for (auto f : m.faces())
    if (!in_S[f.idx()])
      throw InternalError("find_cut: face " + std::to_string(f.idx()) + " was not reached by growing");
}

// Pruning (Figure 4a): h followed by its own opposite is a dangling
// edge; removing both occurrences glues its two sides back.
void prune(const SurfaceMesh& m, Walk& w, CutGraph& out) {
  std::deque<std::uint32_t> work;
  std::uint32_t h = w.any;
  for (std::size_t i = 0; i < w.size; ++i, h = w.nxt[h]) work.push_back(h);
  while (!work.empty() && w.size > 0) {
    std::uint32_t a = work.back();
    work.pop_back();
    if (!w.on(a)) continue;
    std::uint32_t b = w.nxt[a];
    if (b != idx(m.opposite(hal(a)))) continue;
    ++out.pruned_edges;
    if (w.nxt[b] == a) {  // the walk was exactly this edge, both ways
      w.unlink(a);
      w.unlink(b);
      w.size = 0;
      break;
    }
    std::uint32_t p = w.prv[a], n = w.nxt[b];
    w.unlink(a);
    w.unlink(b);
    w.link(p, n);
    w.any = p;
    w.size -= 2;
    work.push_back(p);
  }
}

// Switching (Figure 4b): a = u->v, b = v->w consecutive on the walk
// and sides of one triangle T (next(a) == b), v of cut-degree 2, and the
// third side c = w->u of T not cut. Then the walk also holds
// opp(b), opp(a) consecutively on the other side; replace a, b by opp(c)
// and opp(b), opp(a) by c. T moves to the other side of the cut.
void switch_faces(const SurfaceMesh& m, Walk& w, CutGraph& out) {
  std::deque<std::uint32_t> work;
  std::vector<std::uint32_t> deg(m.number_of_vertices(), 0);
  std::vector<char> on_edge(m.number_of_edges(), 0);
  std::uint32_t h = w.any;
  for (std::size_t i = 0; i < w.size; ++i, h = w.nxt[h]) {
    ++deg[m.target(hal(h)).idx()];
    on_edge[m.edge(hal(h)).idx()] = 1;
    work.push_back(h);
  }
  while (!work.empty()) {
    std::uint32_t a = work.back();
    work.pop_back();
    if (!w.on(a)) continue;
    std::uint32_t b = w.nxt[a];
    if (idx(m.next(hal(a))) != b) continue;
    auto v = m.target(hal(a));
    if (deg[v.idx()] != 2) continue;
    std::uint32_t c = idx(m.next(hal(b)));
    if (on_edge[m.edge(hal(c)).idx()]) continue;
    std::uint32_t oa = idx(m.opposite(hal(a))), ob = idx(m.opposite(hal(b))), oc = idx(m.opposite(hal(c)));
    if (w.nxt[ob] != oa)
      throw InternalError("find_cut: vertex " + std::to_string(v.idx()) +
                          " has cut-degree 2 but its two cut edges are not consecutive on the other side");
    // Side 1: p, a, b, n  ->  p, oc, n.   Side 2: q, ob, oa, r  ->  q, c, r.
    std::uint32_t p = w.prv[a], n = w.nxt[b], q = w.prv[ob], r = w.nxt[oa];
    // A neighbour that is itself one of the four means u or w has
    // cut-degree 1 (only without pruning): the switch would not shorten.
    bool overlapping = false;
    for (auto x : {p, n, q, r}) overlapping |= x == a || x == b || x == oa || x == ob;
    if (overlapping) continue;
    for (auto x : {a, b, oa, ob}) w.unlink(x);
    w.link(p, oc);
    w.link(oc, n);
    w.link(q, c);
    w.link(c, r);
    w.any = c;
    w.size -= 2;
    deg[v.idx()] = 0;
    on_edge[m.edge(hal(a)).idx()] = 0;
    on_edge[m.edge(hal(b)).idx()] = 0;
    on_edge[m.edge(hal(c)).idx()] = 1;
    ++out.switched_faces;
    for (auto x : {p, oc, q, c}) work.push_back(x);
  }
}

// Genus 0: the boundary is empty; slit two edges u-v-w.
void slit_genus_zero(const SurfaceMesh& m, Walk& w, CutGraph& out) {
  const std::int64_t chi = static_cast<std::int64_t>(m.number_of_vertices()) -
                           static_cast<std::int64_t>(m.number_of_edges()) +
                           static_cast<std::int64_t>(m.number_of_faces());
  if (chi != 2)
    throw InternalError("find_cut: the cut became empty on a surface with Euler characteristic " +
                        std::to_string(chi));
  // The vertex of highest degree, and two neighbours half-way round it,
  // which are not adjacent when the degree is at least 4.
  SurfaceMesh::Vertex_index best = *m.vertices().begin();
  std::size_t best_deg = 0;
  for (auto v : m.vertices()) {
    std::size_t d = m.degree(v);
    if (d > best_deg) {
      best_deg = d;
      best = v;
    }
  }
  std::vector<H> in;  // halfedges into `best`, in rotation order
  for (auto g : CGAL::halfedges_around_target(m.halfedge(best), m)) in.push_back(g);
  H uv = in[0], wv = in[in.size() / 2];
  H vw = m.opposite(wv), vu = m.opposite(uv);
  w.link(idx(uv), idx(vw));
  w.link(idx(vw), idx(wv));
  w.link(idx(wv), idx(vu));
  w.link(idx(vu), idx(uv));
  w.size = 4;
  w.any = idx(uv);
  out.genus_zero_slit = true;
}

// Section 2.1 on a closed surface (find_cut with CutMethod::Paper): grow,
// prune, switch, and on a sphere slit; the walk read out as the cut.
CutGraph paper_cut(const ConnectedMesh& mesh, const CutOptions& options) {
  const SurfaceMesh& m = mesh.mesh();
  CutGraph out;
  out.method = CutMethod::Paper;
  Walk w(m);
  grow(m, w);
  out.after_growing = measure(m, w);
  if (options.prune) prune(m, w, out);
  out.after_pruning = measure(m, w);
  if (options.switch_faces && w.size > 0) switch_faces(m, w, out);
  out.after_switching = measure(m, w);
  if (w.size == 0) slit_genus_zero(m, w, out);
  out.in_cut.assign(m.number_of_edges(), 0);
  out.walk.reserve(w.size);
  std::uint32_t h = w.any;
  for (std::size_t i = 0; i < w.size; ++i, h = w.nxt[h]) {
    out.walk.push_back(h);
    out.in_cut[m.edge(hal(h)).idx()] = 1;
  }
  if (h != w.any) throw InternalError("find_cut: the boundary walk does not close up");
  out.final_cut = measure(m, w);
  return out;
}
}  // namespace

CutGraph find_cut(const ConnectedMesh& mesh, const CutOptions& options) {
  if (options.method == CutMethod::ShortLoops) {
    CutGraph loops = short_loops_cut(mesh);
    // Closed, genus >= 1: the paper's face growing is a second system of
    // loops, sometimes the shorter (refined_elephant.off: 3.40 against
    // 4.24 sqrt(area)); the shorter of the two is the start.
    if (!mesh.closed() || loops.genus_zero_slit) return loops;
    CutGraph grown = paper_cut(mesh, CutOptions{});
    const bool grown_shorter = grown.final_cut.length < loops.final_cut.length;
    CutGraph& kept = grown_shorter ? grown : loops;
    kept.method = CutMethod::ShortLoops;
    kept.loops_from_face_growing = grown_shorter;
    kept.tree_cotree = loops.final_cut;
    kept.face_growing = grown.final_cut;
    return std::move(kept);
  }
  if (!mesh.closed())
    throw HasBoundary(mesh.source() + ": find_cut: the paper's cut (section 2.1) needs a closed surface; "
                          "the default cut (short loops) opens surfaces with boundary",
                      Location{mesh.source()});
  return paper_cut(mesh, options);
}

}  // namespace cutfold
