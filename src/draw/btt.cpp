// The visibility (Battista-Tamassia-Tollis) drawing of a disc with its bends
// made vertices (proofs/btt_drawing.md).
#include "cutfold/draw/btt.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gmpxx.h>

#include "closed_sphere.hpp"
#include "cutfold/core/union_find.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {

__extension__ typedef __int128 Wide;  // exact products of 63-bit coordinates

struct P {
  std::int64_t x = 0, y = 0;
  bool operator==(const P& o) const { return x == o.x && y == o.y; }
};

int orient(const P& a, const P& b, const P& c) {
  const Wide d = static_cast<Wide>(b.x - a.x) * (c.y - a.y) - static_cast<Wide>(b.y - a.y) * (c.x - a.x);
  return (d > 0) - (d < 0);
}

// A point of the original face in its barycentric frame (corner 0 at
// (0, 0), corner 1 at (1, 0), corner 2 at (0, 1)): dyadics of a few bits, so
// orientations in doubles are exact.
struct B {
  double x = 0, y = 0;
};

int orient(const B& a, const B& b, const B& c) {
  const double d = (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
  return (d > 0) - (d < 0);
}

// A triangulation of the simple polygon q[0..m-1] (counter-clockwise) into
// strictly positive triangles, by dynamic programming over the chains
// (i, j): ok[i][j] when the chain i..j closed by (j, i) has one. With
// `face` (the polygon's vertices in the face's barycentric frame), every
// triangle must be strictly positive there too: a triangulation of the face
// on the surface as well (no triangle along one side, with no area).
bool triangulate(const std::vector<P>& q, const std::vector<B>* face, std::vector<std::array<int, 3>>& out) {
  constexpr int kMax = 9;  // three corners and at most two points per side
  const int m = static_cast<int>(q.size());
  if (m > kMax) throw InternalError("btt_drawing: a face polygon of more than nine vertices");
  std::array<std::array<signed char, kMax>, kMax> split{};
  std::array<std::array<bool, kMax>, kMax> ok{};
  for (int i = 0; i + 1 < m; ++i) ok[i][i + 1] = true;
  for (int len = 2; len < m; ++len)
    for (int i = 0; i + len < m; ++i) {
      const int j = i + len;
      for (int k = i + 1; k < j && !ok[i][j]; ++k)
        if (ok[i][k] && ok[k][j] && orient(q[i], q[k], q[j]) > 0 &&
            (!face || orient((*face)[i], (*face)[k], (*face)[j]) > 0)) {
          ok[i][j] = true;
          split[i][j] = static_cast<signed char>(k);
        }
    }
  if (!ok[0][m - 1]) return false;
  std::vector<std::array<int, 2>> stack{{0, m - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j == i + 1) continue;
    const int k = split[i][j];
    out.push_back({i, k, j});
    stack.push_back({i, k});
    stack.push_back({k, j});
  }
  return true;
}

// One btt_drawing call: the closed sphere, its st-numbering and its dual,
// the polylines, the refined disc being built, and the lattice points.
// Each step is a method; they run in the order run() calls them.
struct BttRun {
  static constexpr std::uint32_t kNone = UINT32_MAX;
  const Disc& disc;
  const ClosedSphere c;
  const Skeleton& s;
  const std::size_t V, E;
  const std::vector<std::array<std::uint32_t, 3>>& tris;
  const std::size_t F;
  const std::uint32_t S_FACE, T_FACE;  // the outer face, left and right of the left path
  std::vector<std::uint32_t> psi;      // st-numbers
  std::vector<std::uint64_t> keys;     // sorted undirected edge keys
  std::vector<std::uint32_t> ids;      // ... -> skeleton edge
  std::vector<std::uint32_t> fwd, bwd;  // per edge: the face with edges[e][0] -> edges[e][1] counter-clockwise, and the other
  std::vector<std::uint32_t> left, right;  // per upward edge: its faces (S_FACE, T_FACE outside)
  std::vector<std::uint32_t> phi;      // per dual vertex (a face): the longest dual path from S
  std::vector<std::int64_t> col;       // per vertex: its column
  std::vector<std::vector<P>> line;    // per edge: its polyline from the lower end to the upper, ends included
  BttStats st;
  DiscData out;                        // the refined disc
  std::vector<std::vector<std::uint32_t>> inner;  // the new disc vertices of edge e, from its lower end
  // Per new disc vertex (index - V): the surface point its edge's
  // parameter is measured from, and the parameter (1/2 or 3/4).
  std::vector<std::pair<std::uint32_t, double>> from_lower;
  std::uint32_t next_vertex = 0;
  std::vector<P> pos;                  // per refined disc vertex: its lattice point
  std::vector<std::uint32_t> poly;     // face_polygon's polygon
  std::vector<unsigned> sides;         // per polygon vertex: the sides of the face it is on (bit k: corner k to k + 1)

  BttRun(const Disc& d, ClosedSphere closed)
      : disc(d), c(std::move(closed)), s(c.s), V(s.vertices), E(s.edges.size()), tris(d.triangles()), F(tris.size()),
        S_FACE(static_cast<std::uint32_t>(F)), T_FACE(static_cast<std::uint32_t>(F + 1)) {}

  BttDrawing run(std::chrono::steady_clock::time_point t0) {
    // st-numbers: the canonical ordering without the apex (proofs/btt_drawing.md).
    psi.resize(V);
    for (std::size_t k = 1; k <= V; ++k) psi[c.order[k] - 1] = static_cast<std::uint32_t>(k - 1);
    index_edges();
    split_faces();
    longest_dual_paths();
    place_vertices();
    draw_polylines();
    subdivide_edges();
    place_new_vertices();
    unmirror();
    // Room for the Steiner points: a kernel point rounded to a lattice
    // refined 2^16 times.
    for (P& p : pos) p.x *= 65536, p.y *= 65536;
    out.triangles.clear();
    for (std::uint32_t f = 0; f < F; ++f) triangulate_face(f);
    walk_boundary();
    return doubles(t0);
  }

  std::uint32_t edge_id(std::uint32_t a, std::uint32_t b) const {
    const std::uint64_t key = std::uint64_t{std::min(a, b)} << 32 | std::max(a, b);
    const auto it = std::lower_bound(keys.begin(), keys.end(), key);
    if (it == keys.end() || *it != key) throw InternalError("btt_drawing: a face edge is not in the skeleton");
    return ids[static_cast<std::size_t>(it - keys.begin())];
  }
  // The face after neighbour w counter-clockwise about v: the one with v -> w.
  std::uint32_t face_after(std::uint32_t v, std::uint32_t e) const { return s.edges[e][0] == v ? fwd[e] : bwd[e]; }
  // Upward edge e: its lower end by st-number.
  std::uint32_t low(std::uint32_t e) const {
    return psi[s.edges[e][0]] < psi[s.edges[e][1]] ? s.edges[e][0] : s.edges[e][1];
  }
  P point_of(std::uint32_t v) const { return P{12 * col[v], 24 * static_cast<std::int64_t>(psi[v])}; }
  // The new disc vertices of the edge from a to b, in order from a.
  void walk(std::uint32_t a, std::uint32_t b, std::vector<std::uint32_t>& to) const {
    const std::uint32_t e = edge_id(a, b);
    const auto& in = inner[e];
    if (low(e) == a) to.insert(to.end(), in.begin(), in.end());
    else to.insert(to.end(), in.rbegin(), in.rend());
  }
  // Face f as the polygon of its corners and its edges' new vertices.
  void face_polygon(std::uint32_t f) {
    poly.clear();
    sides.clear();
    for (int k = 0; k < 3; ++k) {
      poly.push_back(tris[f][k]);
      sides.push_back(1u << k | 1u << ((k + 2) % 3));
      walk(tris[f][k], tris[f][(k + 1) % 3], poly);
      sides.resize(poly.size(), 1u << k);
    }
  }

  void index_edges();
  void split_faces();
  void longest_dual_paths();
  void place_vertices();
  void draw_polylines();
  void subdivide_edges();
  void place_new_vertices();
  void unmirror();
  void triangulate_face(std::uint32_t f);
  void fan_region(std::uint32_t f, const std::vector<std::size_t>& region, const std::vector<std::array<int, 3>>& pieces,
                  const std::vector<P>& q, const std::vector<B>& fb, std::size_t m);
  bool plane_point(const std::vector<int>& cycle, const std::vector<P>& q, P& zq) const;
  void walk_boundary();
  BttDrawing doubles(std::chrono::steady_clock::time_point t0);
};

// Each edge's faces: fwd = the face with edges[e][0] -> edges[e][1]
// counter-clockwise, bwd the other (kNone on the disc's boundary).
void BttRun::index_edges() {
  keys.resize(E);
  ids.resize(E);
  {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kp(E);
    for (std::uint32_t e = 0; e < E; ++e) {
      const auto [a, b] = s.edges[e];
      kp[e] = {std::uint64_t{std::min(a, b)} << 32 | std::max(a, b), e};
    }
    std::sort(kp.begin(), kp.end());
    for (std::size_t i = 0; i < E; ++i) keys[i] = kp[i].first, ids[i] = kp[i].second;
  }
  fwd.assign(E, kNone);
  bwd.assign(E, kNone);
  for (std::uint32_t f = 0; f < F; ++f)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tris[f][k], b = tris[f][(k + 1) % 3];
      const std::uint32_t e = edge_id(a, b);
      (s.edges[e][0] == a ? fwd : bwd)[e] = f;
    }
}

// Upward edge e (lower st-number first): its left and right faces, the
// outer face split into S (on the left of the left path) and T.
void BttRun::split_faces() {
  left.resize(E);
  right.resize(E);
  for (std::uint32_t e = 0; e < E; ++e) {
    const std::uint32_t u = low(e), v = s.other(e, u);
    const std::uint32_t l = face_after(u, e), r = face_after(v, e);
    left[e] = l == kNone ? S_FACE : l;
    right[e] = r == kNone ? T_FACE : r;
  }
}

// The dual st-graph, left(e) -> right(e); phi = longest path from S.
void BttRun::longest_dual_paths() {
  std::vector<std::uint32_t> indeg(F + 2, 0), dstart(F + 3, 0), dadj(E);
  phi.assign(F + 2, 0);
  for (std::uint32_t e = 0; e < E; ++e) ++dstart[left[e] + 1], ++indeg[right[e]];
  for (std::size_t f = 0; f < F + 2; ++f) dstart[f + 1] += dstart[f];
  {
    std::vector<std::uint32_t> fill(dstart.begin(), dstart.end() - 1);
    for (std::uint32_t e = 0; e < E; ++e) dadj[fill[left[e]]++] = right[e];
  }
  std::vector<std::uint32_t> queue;
  queue.reserve(F + 2);
  for (std::uint32_t f = 0; f < F + 2; ++f)
    if (indeg[f] == 0) queue.push_back(f);
  if (queue.size() != 1 || queue[0] != S_FACE)
    throw InternalError("btt_drawing: the dual has " + std::to_string(queue.size()) + " sources, not the left outer face alone");
  for (std::size_t i = 0; i < queue.size(); ++i) {
    const std::uint32_t f = queue[i];
    for (std::uint32_t k = dstart[f]; k < dstart[f + 1]; ++k) {
      const std::uint32_t g = dadj[k];
      phi[g] = std::max(phi[g], phi[f] + 1);
      if (--indeg[g] == 0) queue.push_back(g);
    }
  }
  if (queue.size() != F + 2) throw InternalError("btt_drawing: the dual of the st-orientation has a cycle");

}

// Vertex points: on the vertex's segment [phi(left(v)), phi(right(v)) - 1],
// at the column of its middle outgoing edge (incoming for t), so that
// edge leaves straight up; the segment's ends are checked.
void BttRun::place_vertices() {
  col.assign(V, 0);
  std::vector<std::uint32_t> outs;
  for (std::uint32_t v = 0; v < V; ++v) {
    const auto& rot = s.rotation[v];
    const std::size_t d = rot.size();
    outs.clear();
    std::size_t out_to_in = 0, in_to_out = 0;
    std::uint32_t lface = S_FACE, rface = T_FACE;
    for (std::size_t i = 0; i < d; ++i) {
      const std::uint32_t e = rot[i], e2 = rot[(i + 1) % d];
      const bool out = psi[s.other(e, v)] > psi[v], out2 = psi[s.other(e2, v)] > psi[v];
      if (out) outs.push_back(e);
      if (out && !out2) {
        ++out_to_in;
        const std::uint32_t f = face_after(v, e);
        lface = f == kNone ? S_FACE : f;
      }
      if (!out && out2) {
        ++in_to_out;
        const std::uint32_t f = face_after(v, e);
        rface = f == kNone ? T_FACE : f;
      }
    }
    const bool terminal = outs.empty() || outs.size() == d;
    if (!terminal && (out_to_in != 1 || in_to_out != 1))
      throw InternalError("btt_drawing: the edges at disc vertex " + std::to_string(v) + " are not st-planar");
    if (outs.empty()) outs.assign(rot.begin(), rot.end());  // t: its incoming edges
    std::vector<std::int64_t> xs;
    for (std::uint32_t e : outs) xs.push_back(phi[left[e]]);
    std::sort(xs.begin(), xs.end());
    col[v] = xs[xs.size() / 2];
    if (!terminal && (col[v] < phi[lface] || col[v] > static_cast<std::int64_t>(phi[rface]) - 1))
      throw InternalError("btt_drawing: disc vertex " + std::to_string(v) + " lies outside its segment");
  }

}

// Polylines (x: 12 per column; y: 24 per st-number, bends half a row off;
// multiples of 12 so that two halvings and a centroid stay integers).
void BttRun::draw_polylines() {
  line.assign(E, {});
  for (std::uint32_t e = 0; e < E; ++e) {
    const std::uint32_t u = low(e), v = s.other(e, u);
    const std::int64_t x = 12 * static_cast<std::int64_t>(phi[left[e]]);
    auto& l = line[e];
    l.push_back(point_of(u));
    if (col[u] * 12 != x) l.push_back({x, point_of(u).y + 12});
    if (col[v] * 12 != x) {
      const P q{x, point_of(v).y - 12};
      if (!(l.back() == q)) l.push_back(q);
    }
    l.push_back(point_of(v));
    st.bends += l.size() - 2;
  }
}

// Every surface edge gets as many points as the most bent of its disc
// copies (two across the cut); a copy with fewer bends gets midpoints of
// its longest segments (exact: coordinates are multiples of 12, at most two splits).
void BttRun::subdivide_edges() {
  const auto& dd = disc.data();
  auto surface_key = [&](std::uint32_t e) {
    const std::uint32_t a = dd.surface_vertex[s.edges[e][0]], b = dd.surface_vertex[s.edges[e][1]];
    return std::uint64_t{std::min(a, b)} << 32 | std::max(a, b);
  };
  std::vector<std::pair<std::uint64_t, std::uint32_t>> by_surface(E);
  for (std::uint32_t e = 0; e < E; ++e) by_surface[e] = {surface_key(e), e};
  std::sort(by_surface.begin(), by_surface.end());
  out = dd;
  inner.assign(E, {});
  next_vertex = static_cast<std::uint32_t>(V);
  for (std::size_t i = 0; i < E;) {
    std::size_t j = i;
    std::size_t k = 0;
    while (j < E && by_surface[j].first == by_surface[i].first) k = std::max(k, line[by_surface[j++].second].size() - 2);
    if (k > 2) throw InternalError("btt_drawing: an edge with more than two bends");
    // The surface points: at 1/2 of the edge from its lower point index, then at 3/4.
    const std::uint32_t sa = static_cast<std::uint32_t>(by_surface[i].first >> 32),
                        sb = static_cast<std::uint32_t>(by_surface[i].first);
    std::vector<std::uint32_t> pts;
    for (std::size_t q = 0; q < k; ++q) {
      const std::uint32_t from = q == 0 ? sa : pts.back();
      const auto& pa = out.points[from];
      const auto& pb = out.points[sb];
      out.points.push_back({(pa[0] + pb[0]) / 2, (pa[1] + pb[1]) / 2, (pa[2] + pb[2]) / 2});
      out.input_vertex.push_back(-1);
      out.midpoint_of.push_back({from, sb});
      pts.push_back(static_cast<std::uint32_t>(out.points.size() - 1));
    }
    st.subdivision_points += k;
    for (std::size_t q = i; q < j; ++q) {
      const std::uint32_t e = by_surface[q].second;
      auto& l = line[e];
      while (l.size() - 2 < k) {
        std::size_t best = 0;
        std::int64_t len = -1;
        for (std::size_t z = 0; z + 1 < l.size(); ++z) {
          const std::int64_t dl = std::llabs(l[z + 1].x - l[z].x) + std::llabs(l[z + 1].y - l[z].y);
          if (dl > len) len = dl, best = z;
        }
        l.insert(l.begin() + static_cast<std::ptrdiff_t>(best) + 1,
                 P{(l[best].x + l[best + 1].x) / 2, (l[best].y + l[best + 1].y) / 2});
      }
      const bool from_a = dd.surface_vertex[low(e)] == sa;
      for (std::size_t z = 0; z < k; ++z) {
        inner[e].push_back(next_vertex++);
        const std::size_t w = from_a ? z : k - 1 - z;
        out.surface_vertex.push_back(pts[w]);
        from_lower.push_back({sa, w == 0 ? 0.5 : 0.75});
      }
    }
    i = j;
  }
}

// Every vertex's lattice point: the disc's at their columns, the new ones
// at their polylines' bends.
void BttRun::place_new_vertices() {
  pos.assign(next_vertex, P{});
  for (std::uint32_t v = 0; v < V; ++v) pos[v] = point_of(v);
  for (std::uint32_t e = 0; e < E; ++e)
    for (std::size_t z = 0; z < inner[e].size(); ++z) pos[inner[e][z]] = line[e][z + 1];
}

// The visibility drawing may come out mirrored (every face clockwise):
// then reflect x, decided on the first face's polygon (all faces of a
// planar drawing turn the same way; the certificate checks every one).
void BttRun::unmirror() {
  if (F > 0) {
    face_polygon(0);
    Wide area = 0;
    for (std::size_t i = 0; i < poly.size(); ++i) {
      const P &p0 = pos[poly[i]], &p1 = pos[poly[(i + 1) % poly.size()]];
      area += static_cast<Wide>(p0.x) * p1.y - static_cast<Wide>(p1.x) * p0.y;
    }
    if (area < 0) {
      st.mirrored = true;
      for (P& p : pos) p.x = -p.x;
    }
  }
}

// Face f's polygon triangulated positively in the plane and on the
// surface; where no such triangulation of its vertices exists, its regions
// fanned from Steiner vertices (fan_region).
void BttRun::triangulate_face(std::uint32_t f) {
  std::vector<P> q;
  std::vector<B> fb;
  std::vector<std::array<int, 3>> pieces;
  face_polygon(f);
  const std::size_t m = poly.size();
  const std::array<B, 3> corner{B{0, 0}, B{1, 0}, B{0, 1}};
  for (std::size_t i = 0; i < m; ++i) {
    q.push_back(pos[poly[i]]);
    const std::uint32_t v = poly[i];
    if (v < V) {
      fb.push_back(corner[tris[f][0] == v ? 0 : tris[f][1] == v ? 1 : 2]);
      continue;
    }
    // On side k from corner k to k + 1, at its parameter from corner k.
    const int k = sides[i] == 1u ? 0 : sides[i] == 2u ? 1 : 2;
    const auto [sa, t] = from_lower[v - V];
    const double u = out.surface_vertex[tris[f][k]] == sa ? t : 1 - t;
    const B &c0 = corner[k], &c1 = corner[(k + 1) % 3];
    fb.push_back({c0.x + u * (c1.x - c0.x), c0.y + u * (c1.y - c0.y)});
  }
  pieces.clear();
  if (triangulate(q, &fb, pieces)) {
    for (const auto& t : pieces) out.triangles.push_back({poly[t[0]], poly[t[1]], poly[t[2]]});
    return;
  }
  // Every positive triangulation in the plane has a triangle along one
  // side of the face (no area on the surface). Take one, remove its
  // diagonals along a side (each borders such a triangle), and fan each
  // region they opened from one Steiner vertex: on the surface the
  // midpoint of two of the region's points that sees every region edge
  // (the region is convex there), in the plane the centroid of the region's
  // exact kernel rounded to the lattice refined 2^16 times
  // (proofs/btt_drawing.md).
  pieces.clear();
  if (!triangulate(q, nullptr, pieces))
    throw InternalError("btt_drawing: the polygon of face " + std::to_string(f) + " has no positive triangulation");
  const std::size_t T = pieces.size();
  UnionFind group(T);
  auto find = [&](std::size_t i) { return group.find(static_cast<std::uint32_t>(i)); };
  auto is_polygon_edge = [&](int i, int j) { return (i + 1) % static_cast<int>(m) == j || (j + 1) % static_cast<int>(m) == i; };
  for (std::size_t i = 0; i < T; ++i)
    for (int e = 0; e < 3; ++e) {
      const int a0 = pieces[i][e], a1 = pieces[i][(e + 1) % 3];
      if (is_polygon_edge(a0, a1) || (sides[a0] & sides[a1]) == 0) continue;
      for (std::size_t j = 0; j < T; ++j)  // the triangle across the diagonal
        for (int g = 0; g < 3; ++g)
          if (j != i && pieces[j][g] == a1 && pieces[j][(g + 1) % 3] == a0) group.unite(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j));
    }
  std::vector<std::vector<std::size_t>> regions(T);
  for (std::size_t i = 0; i < T; ++i) regions[find(i)].push_back(i);
  for (const auto& region : regions)
    if (!region.empty()) fan_region(f, region, pieces, q, fb, m);
}

// One region of face f's plane triangulation (its triangles joined across
// diagonals along a side): kept when a single triangle, else fanned from a
// Steiner vertex, on the surface the midpoint of two region vertices that
// sees the whole region, in the plane a lattice point that does
// (plane_point).
void BttRun::fan_region(std::uint32_t f, const std::vector<std::size_t>& region,
                        const std::vector<std::array<int, 3>>& pieces, const std::vector<P>& q, const std::vector<B>& fb,
                        std::size_t m) {
  if (region.size() == 1) {
    const auto& t = pieces[region[0]];
    if (orient(fb[t[0]], fb[t[1]], fb[t[2]]) <= 0)
      throw InternalError("btt_drawing: face " + std::to_string(f) + " has a flat triangle without a diagonal");
    out.triangles.push_back({poly[t[0]], poly[t[1]], poly[t[2]]});
    return;
  }
  // The region's boundary cycle: its triangles' edges used once, chained.
  std::vector<int> next(m, -1);
  std::vector<std::array<int, 2>> edges;
  for (std::size_t i : region)
    for (int e = 0; e < 3; ++e) {
      const int a0 = pieces[i][e], a1 = pieces[i][(e + 1) % 3];
      bool inner_edge = false;
      for (std::size_t j : region)
        for (int g = 0; g < 3; ++g)
          if (j != i && pieces[j][g] == a1 && pieces[j][(g + 1) % 3] == a0) inner_edge = true;
      if (!inner_edge) edges.push_back({a0, a1});
    }
  for (const auto& e : edges) next[e[0]] = e[1];
  std::vector<int> cycle{edges[0][0]};
  while (next[cycle.back()] >= 0 && next[cycle.back()] != cycle[0] && cycle.size() <= edges.size())
    cycle.push_back(next[cycle.back()]);
  if (cycle.size() != edges.size())
    throw InternalError("btt_drawing: a region of face " + std::to_string(f) + " is not bounded by one cycle");
  const std::size_t n = cycle.size();
  auto sees = [&](auto&& at, const auto& z) {
    for (std::size_t i = 0; i < n; ++i)
      if (orient(at(cycle[i]), at(cycle[(i + 1) % n]), z) <= 0) return false;
    return true;
  };
  // On the surface: the midpoint of two region vertices.
  int sa = -1, sb = -1;
  for (std::size_t i = 0; i < n && sa < 0; ++i)
    for (std::size_t j = i + 1; j < n && sa < 0; ++j) {
      const B z{(fb[cycle[i]].x + fb[cycle[j]].x) / 2, (fb[cycle[i]].y + fb[cycle[j]].y) / 2};
      if (sees([&](int v) { return fb[v]; }, z)) sa = cycle[i], sb = cycle[j];
    }
  P zq;
  const bool found = plane_point(cycle, q, zq);
  if (sa < 0 || !found)
    throw Unsupported("btt_drawing: face " + std::to_string(f) + " of the disc has a region of " + std::to_string(n) +
                      " vertices with no point seeing all of it " + (sa < 0 ? "on the surface" : "in the plane") +
                      ": no triangulation valid in both found");
  const std::uint32_t pa = out.surface_vertex[poly[sa]], pb = out.surface_vertex[poly[sb]];
  const auto &A = out.points[pa], &Bp = out.points[pb];
  out.points.push_back({(A[0] + Bp[0]) / 2, (A[1] + Bp[1]) / 2, (A[2] + Bp[2]) / 2});
  out.input_vertex.push_back(-1);
  out.midpoint_of.push_back({pa, pb});
  out.surface_vertex.push_back(static_cast<std::uint32_t>(out.points.size() - 1));
  const std::uint32_t x = next_vertex++;
  pos.push_back(zq);
  for (std::size_t i = 0; i < n; ++i) out.triangles.push_back({poly[cycle[i]], poly[cycle[(i + 1) % n]], x});
  ++st.steiner_points;
}

// A lattice point strictly inside every edge's half-plane of the region
// bounded by `cycle` (indices into q). False when none is found.
bool BttRun::plane_point(const std::vector<int>& cycle, const std::vector<P>& q, P& zq) const {
  const std::size_t n = cycle.size();
  auto sees = [&](auto&& at, const auto& z) {
    for (std::size_t i = 0; i < n; ++i)
      if (orient(at(cycle[i]), at(cycle[(i + 1) % n]), z) <= 0) return false;
    return true;
  };
  // In the plane: the region's kernel, exactly (the box clipped by
  // every edge's half-plane, in rationals), its vertex centroid rounded
  // to the lattice, kept if it sees every region edge strictly.
  bool found = false;
  // Cheap integer candidates first: centroids of three region vertices,
  // then points v + (w - v) / 2^j (exact: coordinates are multiples of 3 * 2^16).
  for (std::size_t i = 0; i < n && !found; ++i)
    for (std::size_t k = i + 1; k < n && !found; ++k)
      for (std::size_t l = k + 1; l < n && !found; ++l) {
        const P &a0 = q[cycle[i]], &a1 = q[cycle[k]], &a2 = q[cycle[l]];
        zq = P{(a0.x + a1.x + a2.x) / 3, (a0.y + a1.y + a2.y) / 3};
        found = sees([&](int x) { return q[x]; }, zq);
      }
  for (int j = 1; j <= 16 && !found; ++j)
    for (std::size_t i = 0; i < n && !found; ++i)
      for (std::size_t k = 0; k < n && !found; ++k) {
        if (k == i) continue;
        const P &v = q[cycle[i]], &w = q[cycle[k]];
        zq = P{v.x + (w.x - v.x) / (std::int64_t{1} << j), v.y + (w.y - v.y) / (std::int64_t{1} << j)};
        found = sees([&](int x) { return q[x]; }, zq);
      }
  if (!found) {
    using Q2 = std::array<mpq_class, 2>;
    std::int64_t x0 = q[cycle[0]].x, x1 = x0, y0 = q[cycle[0]].y, y1 = y0;
    for (int c : cycle) x0 = std::min(x0, q[c].x), x1 = std::max(x1, q[c].x), y0 = std::min(y0, q[c].y), y1 = std::max(y1, q[c].y);
    std::vector<Q2> ker{{mpq_class(x0), mpq_class(y0)}, {mpq_class(x1), mpq_class(y0)},
                        {mpq_class(x1), mpq_class(y1)}, {mpq_class(x0), mpq_class(y1)}};
    for (std::size_t i = 0; i < n && !ker.empty(); ++i) {
      const P &a0 = q[cycle[i]], &a1 = q[cycle[(i + 1) % n]];
      const mpq_class dx(a1.x - a0.x), dy(a1.y - a0.y);
      auto side = [&](const Q2& z) -> mpq_class { return dx * (z[1] - a0.y) - dy * (z[0] - a0.x); };  // > 0: left
      std::vector<Q2> next_ker;
      for (std::size_t k = 0; k < ker.size(); ++k) {
        const Q2 &u = ker[k], &w = ker[(k + 1) % ker.size()];
        const mpq_class su = side(u), sw = side(w);
        if (su > 0) next_ker.push_back(u);
        if ((su > 0) != (sw > 0) && su != sw) {
          const mpq_class t = su / (su - sw);
          next_ker.push_back({u[0] + t * (w[0] - u[0]), u[1] + t * (w[1] - u[1])});
        }
      }
      ker = std::move(next_ker);
    }
    if (!ker.empty()) {
      mpq_class cx = 0, cy = 0;
      for (const Q2& z : ker) cx += z[0], cy += z[1];
      cx /= static_cast<long>(ker.size());
      cy /= static_cast<long>(ker.size());
      auto nearest = [](const mpq_class& v) {
        mpz_class r;
        mpz_fdiv_q(r.get_mpz_t(), mpq_class(v + mpq_class(1, 2)).get_num_mpz_t(),
                   mpq_class(v + mpq_class(1, 2)).get_den_mpz_t());
        return static_cast<std::int64_t>(r.get_si());
      };
      zq = P{nearest(cx), nearest(cy)};
      found = sees([&](int x) { return q[x]; }, zq);
    }
  }
  return found;
}

// The refined disc's boundary: the old boundary with its edges' new vertices.
void BttRun::walk_boundary() {
  out.boundary.clear();
  const auto& b = disc.data().boundary;
  for (std::size_t i = 0; i < b.size(); ++i) {
    out.boundary.push_back(b[i]);
    walk(b[i], b[(i + 1) % b.size()], out.boundary);
  }
  st.vertices_added = next_vertex - V;
  st.triangles_added = out.triangles.size() - F;

}

// Doubles: x shifted to start at 0, then per-axis powers of two.
BttDrawing BttRun::doubles(std::chrono::steady_clock::time_point t0) {
  std::int64_t w = 1, h = 1, minx = 0;
  for (const P& p : pos) minx = std::min(minx, p.x);
  for (P& p : pos) p.x -= minx;
  for (const P& p : pos) w = std::max(w, p.x), h = std::max(h, p.y);
  if (w >= (std::int64_t{1} << 52) || h >= (std::int64_t{1} << 52))
    throw Unsupported("btt_drawing: the lattice is wider than 2^52 (coordinates would not be exact doubles)");
  while ((std::int64_t{1} << st.scale_exponent) < w) ++st.scale_exponent;
  while ((std::int64_t{1} << st.scale_exponent_y) < h) ++st.scale_exponent_y;
  st.lattice_width = static_cast<std::size_t>(w);
  st.lattice_height = static_cast<std::size_t>(h);
  st.grid_width = static_cast<std::size_t>((w + 12 * 65536 - 1) / (12 * 65536));
  st.grid_height = static_cast<std::size_t>((h + 24 * 65536 - 1) / (24 * 65536));
  BttDrawing r{Disc::make(std::move(out), "btt_drawing"), Drawing{}, st};
  Drawing& d = r.drawing;
  d.method = "btt";
  d.arithmetic = "integer lattice";
  d.bits = std::max(r.stats.scale_exponent, r.stats.scale_exponent_y);
  d.uv.resize(pos.size());
  for (std::size_t v = 0; v < pos.size(); ++v)
    d.uv[v] = {std::ldexp(static_cast<double>(pos[v].x), -r.stats.scale_exponent),
               std::ldexp(static_cast<double>(pos[v].y), -r.stats.scale_exponent_y)};
  r.stats.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace

BttDrawing btt_drawing(const Disc& disc) {
  const auto t0 = std::chrono::steady_clock::now();
  return BttRun(disc, close_with_apex(disc, "btt_drawing")).run(t0);
}

}  // namespace cutfold
