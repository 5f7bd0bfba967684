#include "cutfold/draw/lattice.hpp"

#include <boost/graph/adjacency_list.hpp>  // before Boost's planar algorithms, which need its properties
#include <boost/graph/chrobak_payne_drawing.hpp>
#include <boost/graph/planar_canonical_ordering.hpp>
#include <boost/property_map/property_map.hpp>
#include <chrono>
#include <algorithm>
#include <array>
#include <cmath>

#include "cutfold/error.hpp"
#include "cutfold/graph/boost_skeleton.hpp"
#include "closed_sphere.hpp"

namespace cutfold {

ClosedSphere close_with_apex(const Disc& disc, const char* who) {
  ClosedSphere c{skeleton_of(disc), {}, {}};
  const Skeleton& s = c.s;
  const std::size_t V = s.vertices, n = V + 1;
  if (n > (std::size_t{1} << 25))
    throw Unsupported(std::string(who) + ": " + std::to_string(V) + " vertices, beyond the 2^25 whose lattice "
                      "coordinates cutfold keeps exact in doubles");
  c.b = boost_skeleton(s, 1);
  BoostGraph& g = c.b.g;
  int id = static_cast<int>(s.edges.size());
  std::vector<BoostEdge> apex_edge(V);
  for (auto v : s.outer) {
    BoostEdge d = boost::add_edge(0, v + 1, g).first;
    boost::put(boost::edge_index, g, d, id++);
    apex_edge[v] = d;
  }
  // The rotation system of the closed sphere: a boundary vertex's list ends
  // with the edge from its predecessor, the outer face follows, so the apex
  // goes last; around the apex the boundary runs backwards.
  std::vector<std::vector<BoostEdge>>& emb = c.b.embedding;
  for (auto v : s.outer) emb[v + 1].push_back(apex_edge[v]);
  for (auto it = s.outer.rbegin(); it != s.outer.rend(); ++it) emb[0].push_back(apex_edge[*it]);
  auto embedding = boost::make_iterator_property_map(emb.begin(), boost::get(boost::vertex_index, g));
  c.order.reserve(n);
  boost::planar_canonical_ordering(g, embedding, std::back_inserter(c.order));
  if (c.order.size() != n || c.order[0] != 0)
    throw InternalError(std::string(who) + ": the canonical ordering has " + std::to_string(c.order.size()) + " of " +
                        std::to_string(n) + " vertices or does not start at the apex");
  return c;
}

namespace {


struct Coord {
  std::size_t x = 0, y = 0;
};

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}


// Integer lattice coordinates of the disc's vertices (lattice vertex v + 1
// for disc vertex v) as doubles: each axis divided by the least power of two
// not below its extent (an affine map of positive determinant keeps the
// embedding), x reflected when the first triangle came out clockwise.
template <typename Coordinate>
Drawing lattice_doubles(const Skeleton& s, const std::vector<Coordinate>& xy, const char* method, LatticeStats& st) {
  const std::size_t V = s.vertices;
  std::size_t w = 0, h = 0;
  for (std::size_t v = 1; v <= V; ++v) {
    w = std::max<std::size_t>(w, static_cast<std::size_t>(xy[v].x));
    h = std::max<std::size_t>(h, static_cast<std::size_t>(xy[v].y));
  }
  int k = 0, ky = 0;
  while ((std::size_t{1} << k) < std::max<std::size_t>(w, 1)) ++k;
  while ((std::size_t{1} << ky) < std::max<std::size_t>(h, 1)) ++ky;
  Drawing out;
  out.method = method;
  out.arithmetic = "integer lattice";
  out.bits = std::max(k, ky);
  out.uv.resize(V);
  for (std::size_t v = 0; v < V; ++v)
    out.uv[v] = {std::ldexp(static_cast<double>(xy[v + 1].x), -k), std::ldexp(static_cast<double>(xy[v + 1].y), -ky)};
  bool mirrored = false;
  if (!s.triangles.empty()) {
    const auto& tri = s.triangles[0];
    const auto &a = xy[tri[0] + 1], &b = xy[tri[1] + 1], &c = xy[tri[2] + 1];
    const long long det = (static_cast<long long>(b.x) - static_cast<long long>(a.x)) *
                              (static_cast<long long>(c.y) - static_cast<long long>(a.y)) -
                          (static_cast<long long>(c.x) - static_cast<long long>(a.x)) *
                              (static_cast<long long>(b.y) - static_cast<long long>(a.y));
    if (det < 0) {
      mirrored = true;
      for (std::size_t v = 0; v < V; ++v)
        out.uv[v][0] = std::ldexp(static_cast<double>(w - static_cast<std::size_t>(xy[v + 1].x)), -k);
    }
  }
  st.grid_width = w;
  st.grid_height = h;
  st.scale_exponent = k;
  st.scale_exponent_y = ky;
  st.mirrored = mirrored;
  return out;
}

}  // namespace

Drawing fpp_drawing(const Disc& disc, LatticeStats* stats) {
  auto t = std::chrono::steady_clock::now();
  ClosedSphere c = close_with_apex(disc, "fpp_drawing");
  const std::size_t n = c.s.vertices + 1;
  BoostGraph& g = c.b.g;
  auto embedding = boost::make_iterator_property_map(c.b.embedding.begin(), boost::get(boost::vertex_index, g));
  const auto& order = c.order;
  const double ordering_ms = since(t);
  t = std::chrono::steady_clock::now();
  std::vector<Coord> xy(n);
  auto drawing = boost::make_iterator_property_map(xy.begin(), boost::get(boost::vertex_index, g));
  boost::chrobak_payne_straight_line_drawing(g, embedding, order.begin(), order.end(), drawing);
  LatticeStats st;
  Drawing out = lattice_doubles(c.s, xy, "fpp", st);
  st.ordering_ms = ordering_ms;
  st.drawing_ms = since(t);
  if (stats) *stats = st;
  return out;
}

namespace {

// One schnyder_drawing call on the closed sphere (the disc and an apex).
// Glossary:
//   rot_[u]       u's neighbours in the sphere's rotation order
//   index_[u]     u's place in the canonical ordering
//   parent_[i][u] u's outgoing edge in tree T_(i+1) (kNo for the three outer vertices' roots)
//   label        an angle of a face at an inner vertex u lies between two of u's outgoing edges,
//                out_j and out_k; its label is the third tree (Schnyder's angle labelling)
//   W_[i][u]      the weight of the faces whose angle labelled i+1 is at u
//   S_[i][u]      W_[i] summed over u's subtree in T_(i+1)
//   Q[i][j][u]   S_[i] summed along u's path in T_(j+1) to its root (path_sum)
class SchnyderRun {
 public:
  static constexpr std::uint32_t kNo = UINT32_MAX;
  struct XY {
    std::uint64_t x = 0, y = 0;
  };

  SchnyderRun(const Disc& disc, ClosedSphere c) : disc_(disc), c_(std::move(c)), n_(c_.s.vertices + 1) {}

  // The lattice coordinates of every sphere vertex (the apex first).
  std::vector<XY> coordinates(SchnyderWeights weights) {
    rotations();
    schnyder_wood();
    outer_vertices();
    label_positions();
    sum_face_weights(face_weights(weights));
    subtree_sums();
    regions();
    std::vector<XY> xy = by_face_weights();  // its check that the regions add up holds for every weighting
    return weights == SchnyderWeights::Vertices ? by_vertex_counts() : xy;
  }
  std::uint64_t total_weight() const { return total_weight_; }
  const ClosedSphere& sphere() const { return c_; }

 private:
  int outer_index(std::uint32_t u) const { return u == outer_[0] ? 0 : u == outer_[1] ? 1 : u == outer_[2] ? 2 : -1; }
  std::uint32_t position(std::uint32_t u, std::uint32_t w) const {
    const std::uint64_t key = std::uint64_t(u) << 32 | w;
    const auto it = std::lower_bound(keys_.begin(), keys_.end(), key);
    if (it == keys_.end() || *it != key) throw InternalError("schnyder_drawing: a face edge is not in the rotation");
    return key_pos_[static_cast<std::size_t>(it - keys_.begin())];
  }
  int label(std::uint32_t u, std::uint32_t q) const;
  void add_face(std::array<std::uint32_t, 3> f, std::uint64_t w);
  std::vector<std::uint64_t> path_sum(int i, int j) const;
  void rotations();
  void schnyder_wood();
  void outer_vertices();
  std::vector<std::uint64_t> face_weights(SchnyderWeights weights) const;
  void label_positions();
  void sum_face_weights(const std::vector<std::uint64_t>& face_weight);
  void subtree_sums();
  void regions();
  std::vector<XY> by_face_weights() const;
  std::vector<XY> by_vertex_counts() const;

  const Disc& disc_;
  const ClosedSphere c_;
  const std::size_t n_;
  std::vector<std::vector<std::uint32_t>> rot_;
  std::vector<std::uint32_t> index_;
  std::uint32_t v1_ = 0, v2_ = 0, vn_ = 0;
  std::array<std::vector<std::uint32_t>, 3> parent_;
  std::array<std::uint32_t, 3> outer_{};
  std::vector<std::uint64_t> keys_;       // sorted (u, neighbour)
  std::vector<std::uint32_t> key_pos_;    // ... -> position in rot_[u]
  std::vector<std::array<std::uint32_t, 3>> out_pos_;  // per inner vertex: its three outgoing edges' positions
  std::array<std::vector<std::uint64_t>, 3> W_, S_, region_;
  std::uint64_t total_weight_ = 0;
};

void SchnyderRun::rotations() {
  const std::size_t n = n_;
  const ClosedSphere& c = c_;
  rot_.assign(n, {});
  auto& rot = rot_;
  const BoostGraph& g = c.b.g;
  for (std::size_t u = 0; u < n; ++u)
    for (const BoostEdge& e : c.b.embedding[u]) {
      const auto a = static_cast<std::uint32_t>(boost::source(e, g)), b = static_cast<std::uint32_t>(boost::target(e, g));
      rot[u].push_back(a == u ? b : a);
    }
  index_.assign(n, 0);
  auto& index = index_;
  for (std::size_t k = 0; k < n; ++k) index[c.order[k]] = static_cast<std::uint32_t>(k);
  v1_ = static_cast<std::uint32_t>(c.order[0]);
  v2_ = static_cast<std::uint32_t>(c.order[1]);
  vn_ = static_cast<std::uint32_t>(c.order[n - 1]);
}

// The Schnyder wood of the canonical ordering: v_k's earlier neighbours are
// a run c_first .. c_last of its rotation (the contour under it); v_k points
// to c_first in T1 and c_last in T2, and the run's inner vertices point to
// v_k in T3. At v_n the run is its whole rotation, starting after the outer
// face (v_1, v_2, v_n).
void SchnyderRun::schnyder_wood() {
  const std::size_t n = n_;
  const ClosedSphere& c = c_;
  const auto& rot = rot_;
  const auto& index = index_;
  const std::uint32_t v1 = v1_, v2 = v2_;
  auto& parent = parent_;
  for (auto& p : parent) p.assign(n, kNo);
  for (std::size_t k = 2; k < n; ++k) {
    const std::uint32_t x = static_cast<std::uint32_t>(c.order[k]);
    const auto& r = rot[x];
    const std::size_t d = r.size();
    std::size_t start = d;
    if (k + 1 < n) {
      for (std::size_t q = 0; q < d; ++q)
        if (index[r[q]] < k && index[r[(q + d - 1) % d]] > k) start = q;
    } else {
      for (std::size_t q = 0; q < d; ++q) {
        const std::uint32_t a = r[q], b = r[(q + 1) % d];
        if ((a == v1 && b == v2) || (a == v2 && b == v1)) start = (q + 1) % d;
      }
    }
    if (start == d) throw InternalError("schnyder_drawing: no contour run at canonical vertex " + std::to_string(k));
    std::size_t len = 0;
    while (len < d && index[r[(start + len) % d]] < k) ++len;
    if (len < 2) throw InternalError("schnyder_drawing: canonical vertex " + std::to_string(k) + " has one earlier neighbour");
    if (k + 1 < n) {
      parent[0][x] = r[start];
      parent[1][x] = r[(start + len - 1) % d];
    }
    for (std::size_t q = 1; q + 1 < len; ++q) parent[2][r[(start + q) % d]] = x;
  }
}

// The outer vertices: a1, a2 the roots of T1 and T2 (v_1 and v_2 in some
// order), a3 = v_n; every inner vertex has an edge in each tree.
void SchnyderRun::outer_vertices() {
  const std::size_t n = n_;
  const ClosedSphere& c = c_;
  const auto& parent = parent_;
  const std::uint32_t v1 = v1_, v2 = v2_, vn = vn_;
  const std::uint32_t v3 = static_cast<std::uint32_t>(c.order[2]);
  outer_ = {parent[0][v3] != kNo ? parent[0][v3] : v1,
                                           parent[1][v3] != kNo ? parent[1][v3] : v2, vn};
  const auto& outer = outer_;
  if (n > 3 && !((outer[0] == v1 && outer[1] == v2) || (outer[0] == v2 && outer[1] == v1)))
    throw InternalError("schnyder_drawing: the third canonical vertex does not sit on v1 v2");
  for (std::uint32_t u = 0; u < n; ++u)
    if (outer_index(u) < 0)
      for (int i = 0; i < 3; ++i)
        if (parent[i][u] == kNo)
          throw InternalError("schnyder_drawing: inner vertex " + std::to_string(u) + " has no edge in tree " +
                              std::to_string(i + 1));
}

  // Face weights: 1, or (area weights) the mean of the disc face's share of
  // the faces and its share of the surface's area, in units of about 2^-20
  // of the whole (below 2^17 vertices), at least 1; the apex faces weigh 1.
std::vector<std::uint64_t> SchnyderRun::face_weights(SchnyderWeights weights) const {
  const Skeleton& s = c_.s;
  const Disc& disc = disc_;
  const std::size_t n = n_;
  std::vector<std::uint64_t> face_weight(s.triangles.size(), 1);
  if (weights == SchnyderWeights::Area) {
    const auto& d = disc.data();
    std::vector<double> area(s.triangles.size());
    double total = 0;
    for (std::size_t f = 0; f < s.triangles.size(); ++f) {
      const auto& tr = disc.triangles()[f];
      const auto &p = d.points[d.surface_vertex[tr[0]]], &q = d.points[d.surface_vertex[tr[1]]],
                 &r = d.points[d.surface_vertex[tr[2]]];
      const double ux = q[0] - p[0], uy = q[1] - p[1], uz = q[2] - p[2], wx = r[0] - p[0], wy = r[1] - p[1],
                   wz = r[2] - p[2];
      const double cx = uy * wz - uz * wy, cy = uz * wx - ux * wz, cz = ux * wy - uy * wx;
      area[f] = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
      total += area[f];
    }
    // The unit leaves room for the rounding (at most 1.5 per face) and the
    // apex faces (at most n), so that W stays at or below the power of two
    // T and the drawing is not scaled down by a further factor 2.
    const double faces = static_cast<double>(area.size());
    std::uint64_t T = std::uint64_t{1} << 20;
    while (T < 16 * static_cast<std::uint64_t>(n)) T *= 2;
    const double unit = static_cast<double>(T / 2 - 2 * n);
    for (std::size_t f = 0; f < area.size(); ++f)
      face_weight[f] = static_cast<std::uint64_t>(
          std::max<long long>(1, std::llround(unit * (1 / faces + (total > 0 ? area[f] / total : 1 / faces)))));
  }
  return face_weight;
}

// The angle labels' positions: sorted (u, neighbour) -> position in
// rot_[u], and per inner vertex the positions of its three outgoing edges.
void SchnyderRun::label_positions() {
  const std::size_t n = n_;
  const auto& rot = rot_;
  {
    std::vector<std::pair<std::uint64_t, std::uint32_t>> kp;
    for (std::uint32_t u = 0; u < n; ++u)
      for (std::uint32_t q = 0; q < rot[u].size(); ++q) kp.push_back({std::uint64_t(u) << 32 | rot[u][q], q});
    std::sort(kp.begin(), kp.end());
    for (const auto& [k, q] : kp) keys_.push_back(k), key_pos_.push_back(q);
  }
  out_pos_.assign(n, {kNo, kNo, kNo});
  for (std::uint32_t u = 0; u < n; ++u)
    if (outer_index(u) < 0)
      for (int i = 0; i < 3; ++i) out_pos_[u][i] = position(u, parent_[i][u]);
}

// The label (0, 1, 2) of the angle at u between rotation positions q and q + 1.
int SchnyderRun::label(std::uint32_t u, std::uint32_t q) const {
  if (const int o = outer_index(u); o >= 0) return o;
  const auto& p = out_pos_[u];
  std::array<int, 3> by{0, 1, 2};
  std::sort(by.begin(), by.end(), [&](int a, int b) { return p[a] < p[b]; });
  int before = by[2];  // the last out-edge at or before q (cyclically)
  for (int m = 0; m < 3; ++m)
    if (p[by[m]] <= q) before = by[m];
  int after = by[0];  // the first out-edge after q
  for (int m = 2; m >= 0; --m)
    if (p[by[m]] > q) after = by[m];
  return 3 - before - after;
}

// A face of weight w: each of its angles adds w to W_ of its label at its vertex.
void SchnyderRun::add_face(std::array<std::uint32_t, 3> f, std::uint64_t w) {
  int seen = 0;
  for (int m = 0; m < 3; ++m) {
    const std::uint32_t u = f[m], y = f[(m + 1) % 3], z = f[(m + 2) % 3];
    const std::uint32_t py = position(u, y), pz = position(u, z), d = static_cast<std::uint32_t>(rot_[u].size());
    const std::uint32_t q = (py + 1) % d == pz ? py : pz;  // the angle between y and z
    const int l = label(u, q);
    seen |= 1 << l;
    if (outer_index(u) < 0) W_[l][u] += w;
  }
  if (seen != 7) throw InternalError("schnyder_drawing: a face without the labels 1, 2, 3");
  total_weight_ += w;
}

// W_ over the disc's faces and the apex faces (the outer face v2 vn aside).
void SchnyderRun::sum_face_weights(const std::vector<std::uint64_t>& face_weight) {
  const Skeleton& s = c_.s;
  for (auto& w : W_) w.assign(n_, 0);
  for (std::size_t f = 0; f < s.triangles.size(); ++f) {
    const auto& tr = s.triangles[f];
    add_face({tr[0] + 1, tr[1] + 1, tr[2] + 1}, face_weight[f]);
  }
  for (std::size_t i = 0; i < s.outer.size(); ++i) {
    const std::uint32_t a = s.outer[i] + 1, b = s.outer[(i + 1) % s.outer.size()] + 1;
    const bool is_outer_face = (a == v2_ || a == vn_) && (b == v2_ || b == vn_);
    if (!is_outer_face) add_face({0, a, b}, 1);
  }
}

// Subtree sums (T1, T2: parents come earlier in the ordering; T3: later).
void SchnyderRun::subtree_sums() {
  const std::size_t n = n_;
  const ClosedSphere& c = c_;
  const auto& parent = parent_;
  S_ = W_;
  auto& S = S_;
  for (std::size_t k = n; k-- > 0;) {
    const auto u = static_cast<std::uint32_t>(c.order[k]);
    if (outer_index(u) >= 0) continue;
    for (int i = 0; i < 2; ++i)
      if (outer_index(parent[i][u]) < 0) S[i][parent[i][u]] += S[i][u];
  }
  for (std::size_t k = 0; k < n; ++k) {
    const auto u = static_cast<std::uint32_t>(c.order[k]);
    if (outer_index(u) >= 0) continue;
    if (outer_index(parent[2][u]) < 0) S[2][parent[2][u]] += S[2][u];
  }
}

// Path sums Q[i][j]: S_[i] along the path in T_(j+1), top-down.
std::vector<std::uint64_t> SchnyderRun::path_sum(int i, int j) const {
  const std::size_t n = n_;
  const ClosedSphere& c = c_;
  std::vector<std::uint64_t> Q(n, 0);
  auto visit = [&](std::uint32_t u) {
    if (outer_index(u) >= 0) return;
    const std::uint32_t p = parent_[j][u];
    Q[u] = S_[i][u] + (outer_index(p) >= 0 ? 0 : Q[p]);
  };
  if (j < 2)
    for (std::size_t k = 0; k < n; ++k) visit(static_cast<std::uint32_t>(c.order[k]));
  else
    for (std::size_t k = n; k-- > 0;) visit(static_cast<std::uint32_t>(c.order[k]));
  return Q;
}

// Region R_i(v) (bounded by v's paths in the two other trees) weighs
// Q[i][i+1](v) + Q[i][i-1](v) - S[i](v) (proofs/lattice_drawings.md).
void SchnyderRun::regions() {
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::uint64_t> a = path_sum(i, (i + 1) % 3), b = path_sum(i, (i + 2) % 3);
    region_[i].assign(n_, 0);
    for (std::uint32_t u = 0; u < n_; ++u)
      if (outer_index(u) < 0) region_[i][u] = a[u] + b[u] - S_[i][u];
  }
}

// Barycentric coordinates over a1 = (0, 0), a2 = (W, 0), a3 = (0, W).
std::vector<SchnyderRun::XY> SchnyderRun::by_face_weights() const {
  const std::size_t n = n_;
  const auto& region = region_;
  const std::uint64_t total_weight = total_weight_;
  std::vector<XY> xy(n);
  for (std::uint32_t u = 0; u < n; ++u) {
    if (const int o = outer_index(u); o >= 0) {
      xy[u] = o == 0 ? XY{0, 0} : o == 1 ? XY{total_weight, 0} : XY{0, total_weight};
      continue;
    }
    if (region[0][u] + region[1][u] + region[2][u] != total_weight)
      throw InternalError("schnyder_drawing: the regions of vertex " + std::to_string(u) + " do not add up to the whole");
    xy[u] = {region[1][u], region[2][u]};
  }
  return xy;
}

// Schnyder's vertex counting: |R_i(v)| - |P_(i-1)(v)|, the vertex count
// of the closed region from its face count f_i and its two boundary paths
// by Euler's formula: |R_i| = (f_i + |P_(i+1)| + |P_(i-1)| + 1) / 2.
std::vector<SchnyderRun::XY> SchnyderRun::by_vertex_counts() const {
  const std::size_t n = n_;
  const ClosedSphere& c = c_;
  const auto& parent = parent_;
  const auto& region = region_;
  std::vector<XY> xy(n);
  std::array<std::vector<std::uint64_t>, 3> path;  // vertices on u's path in T_(j+1), u and the root included
  for (int j = 0; j < 3; ++j) {
    path[j].assign(n, 1);
    auto visit = [&](std::uint32_t u) {
      if (outer_index(u) < 0) path[j][u] = path[j][parent[j][u]] + 1;
    };
    if (j < 2)
      for (std::size_t k = 0; k < n; ++k) visit(static_cast<std::uint32_t>(c.order[k]));
    else
      for (std::size_t k = n; k-- > 0;) visit(static_cast<std::uint32_t>(c.order[k]));
  }
  auto coordinate = [&](int i, std::uint32_t u) {
    const std::uint64_t twice = region[i][u] + path[(i + 1) % 3][u] + path[(i + 2) % 3][u] + 1 - 2 * path[(i + 2) % 3][u];
    if (twice % 2 != 0 || twice < 2)
      throw InternalError("schnyder_drawing: vertex " + std::to_string(u) + " has a region of odd vertex count");
    return twice / 2;
  };
  const std::uint64_t m = n - 2;
  for (std::uint32_t u = 0; u < n; ++u) {
    const int o = outer_index(u);
    if (o >= 0) {
      std::array<std::uint64_t, 3> b{0, 0, 0};
      b[o] = m;
      b[(o + 1) % 3] = 1;  // Schnyder's a_1 = (n - 2, 1, 0), a_2 = (0, n - 2, 1), a_3 = (1, 0, n - 2)
      xy[u] = {b[1], b[2]};
      continue;
    }
    const std::uint64_t c0 = coordinate(0, u), c1 = coordinate(1, u), c2 = coordinate(2, u);
    if (c0 + c1 + c2 != n - 1)
      throw InternalError("schnyder_drawing: the vertex counts of vertex " + std::to_string(u) + " do not add up to n - 1");
    xy[u] = {c1, c2};
  }
  return xy;
}

}  // namespace

Drawing schnyder_drawing(const Disc& disc, SchnyderWeights weights, LatticeStats* stats) {
  auto t = std::chrono::steady_clock::now();
  ClosedSphere c = close_with_apex(disc, "schnyder_drawing");
  const double ordering_ms = since(t);
  t = std::chrono::steady_clock::now();
  SchnyderRun run(disc, std::move(c));
  const std::vector<SchnyderRun::XY> xy = run.coordinates(weights);
  LatticeStats st;
  Drawing out = lattice_doubles(run.sphere().s, xy,
                                weights == SchnyderWeights::Area    ? "schnyder/area"
                                : weights == SchnyderWeights::Faces ? "schnyder/faces"
                                                                    : "schnyder",
                                st);
  st.total_weight = run.total_weight();
  st.ordering_ms = ordering_ms;
  st.drawing_ms = since(t);
  if (stats) *stats = st;
  return out;
}

}  // namespace cutfold
