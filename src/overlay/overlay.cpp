// overlay_drawings (a simultaneous traversal of the two triangulations,
// clipping with symbolic points) and common_refinement.
//
// Glossary:
//   pts        RationalPoints: A's vertices [0, nA), B's [nA, nA + nB), then
//              the crossings, each added once (exact rationals + doubles)
//   crossing   the point where the line of an A edge meets the line of a B
//              edge, keyed by the two undirected edge ids (cache: xing)
//   Corner     a corner of the polygon being clipped: its point (into pts),
//              the support of the polygon side leaving it (an A side k of
//              the current A triangle, or a side j of the B triangle) and
//              `on`, the bit set of A sides whose lines hold the point
//   stamp[b]   the A triangle for which B triangle b was last queued
//   seed[t]    a B triangle whose intersection with A triangle t has
//              positive area, set when t is queued
// Invariant of the traversal: every A triangle is processed once, from a
// seed meeting it in positive area; within it, every B triangle meeting it
// in positive area is reached through polygon sides in its interior
// (proofs/overlay.md §2).
#include "cutfold/overlay/overlay.hpp"

#include <algorithm>
#include <chrono>
#include <unordered_map>

#include "cutfold/error.hpp"
#include "cutfold/exact/rational_points.hpp"
#include "cutfold/locate/locate.hpp"

namespace cutfold {
namespace {

using Point = std::array<mpq_class, 2>;
using Tri = std::array<std::uint32_t, 3>;
constexpr std::uint32_t kNone = UINT32_MAX;
constexpr std::uint32_t kASide = 0x80000000u;  // support flag: an A side (low bits: k)

// Per triangle side k (corners k, k+1): the undirected edge id and the
// triangle across it (kNone on the boundary).
struct Adjacency {
  std::vector<Tri> edge, across;
  std::size_t edges = 0;
  explicit Adjacency(const std::vector<Tri>& tris) : edge(tris.size()), across(tris.size()) {
    std::unordered_map<std::uint64_t, std::pair<std::uint32_t, int>> open;
    open.reserve(tris.size() * 2);
    for (std::uint32_t t = 0; t < tris.size(); ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
        const std::uint64_t key = std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
        auto [it, fresh] = open.emplace(key, std::make_pair(t, k));
        if (fresh) {
          edge[t][k] = static_cast<std::uint32_t>(edges++);
          across[t][k] = kNone;
        } else {
          const auto [u, j] = it->second;
          edge[t][k] = edge[u][j];
          across[t][k] = u;
          across[u][j] = t;
        }
      }
  }
};

struct Corner {
  std::uint32_t pt, support;
  std::uint8_t on;
};

std::size_t bits(const mpq_class& x) {
  return std::max(mpz_sizeinbase(x.get_num_mpz_t(), 2), mpz_sizeinbase(x.get_den_mpz_t(), 2));
}

int popcount3(std::uint8_t m) { return (m & 1) + ((m >> 1) & 1) + ((m >> 2) & 1); }

// The corner of the triangle shared by its sides j and k (j != k).
std::uint32_t common_corner(const Tri& t, std::uint32_t j, std::uint32_t k) {
  return (j + 1) % 3 == k ? t[k] : t[j];
}

class Traversal {
 public:
  Traversal(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db)
      : ta_(a.triangles()), tb_(b.triangles()), adj_a_(ta_), adj_b_(tb_) {
    nA_ = static_cast<std::uint32_t>(da.uv.size());
    const std::size_t nB = db.uv.size();
    pts_.reserve(nA_ + nB + 4 * (ta_.size() + tb_.size()));
    for (const Drawing* d : {&da, &db}) {
      if (d->exact_uv.empty()) {
        for (const auto& p : d->uv) pts_.add_double(p[0], p[1]);
      } else {
        const auto q = exact_drawing_points(*d);
        for (std::size_t i = 0; i < q.size(); ++i)
          pts_.add(q[i][0], q[i][1], d->uv[i][0], d->uv[i][1],
                   std::max(rounding_error(d->uv[i][0]), rounding_error(d->uv[i][1])));
      }
    }
    xing_.reserve(2 * (ta_.size() + tb_.size()));
    overlay_id_.assign(pts_.size(), kNone);
    stamp_.assign(tb_.size(), kNone);
  }

  Overlay run() {
    std::vector<std::uint32_t> seed(ta_.size(), kNone);
    seed[0] = first_seed();
    std::vector<std::uint32_t> queue{0};
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const std::uint32_t t = queue[head];
      std::array<std::uint32_t, 3> next_seed{kNone, kNone, kNone};
      process(t, seed[t], next_seed);
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t u = adj_a_.across[t][k];
        if (u == kNone || seed[u] != kNone) continue;
        if (next_seed[k] == kNone)
          throw InternalError("overlay_drawings: no B triangle crosses into A triangle " + std::to_string(u));
        seed[u] = next_seed[k];
        queue.push_back(u);
      }
    }
    if (queue.size() != ta_.size()) throw InternalError("overlay_drawings: A's triangles are not connected");
    out_.crossings = crossings_;
    out_.exact_orientations = pts_.exact_calls();
    out_.filtered_orientations = pts_.filtered();
    return std::move(out_);
  }

 private:
  std::uint32_t A(std::uint32_t t, int k) const { return ta_[t][k]; }
  std::uint32_t B(std::uint32_t b, int j) const { return nA_ + tb_[b][j]; }

  // The point where A side k of t meets the line of B side j of b: one of
  // A's endpoints when the B line passes through it, else the crossing.
  std::uint32_t crossing(std::uint32_t t, int k, std::uint32_t b, int j) {
    const std::uint64_t key = std::uint64_t(adj_a_.edge[t][k]) * adj_b_.edges + adj_b_.edge[b][j];
    auto it = xing_.find(key);
    if (it != xing_.end()) return it->second;
    const std::uint32_t p = A(t, k), q = A(t, (k + 1) % 3), r = B(b, j), s = B(b, (j + 1) % 3);
    std::uint32_t id;
    if (pts_.orient(r, s, p) == 0) {
      id = p;
    } else if (pts_.orient(r, s, q) == 0) {
      id = q;
    } else {
      const mpq_class op = pts_.orient_value(r, s, p), oq = pts_.orient_value(r, s, q);
      const mpq_class w = op / (op - oq);
      const Point& P = pts_.exact(p);
      const Point& Q = pts_.exact(q);
      id = pts_.add(P[0] + w * (Q[0] - P[0]), P[1] + w * (Q[1] - P[1]));
      overlay_id_.push_back(kNone);
      ++crossings_;
    }
    xing_.emplace(key, id);
    return id;
  }

  // B triangle b clipped to A triangle t; empty when they meet in less
  // than a positive area. Sutherland-Hodgman on symbolic corners.
  std::vector<Corner> clip(std::uint32_t t, std::uint32_t b) {
    std::vector<Corner> poly{{B(b, 0), 0, 0}, {B(b, 1), 1, 0}, {B(b, 2), 2, 0}};
    std::vector<Corner> next;
    std::vector<int> sign;
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t p = A(t, k), q = A(t, (k + 1) % 3);
      const std::size_t n = poly.size();
      sign.resize(n);
      bool any_in = false, any_out = false;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t x = poly[i].pt;
        sign[i] = (x == p || x == q) ? 0 : pts_.orient(p, q, x);
        if (sign[i] == 0) poly[i].on |= std::uint8_t(1u << k);
        any_in |= sign[i] > 0;
        any_out |= sign[i] < 0;
      }
      if (!any_in) return {};  // on or outside the line: no area
      if (!any_out) continue;
      next.clear();
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t i1 = (i + 1) % n;
        const Corner& c = poly[i];
        if (sign[i] >= 0) next.push_back({c.pt, sign[i1] < 0 && sign[i] == 0 ? (kASide | k) : c.support, c.on});
        if ((sign[i] > 0 && sign[i1] < 0) || (sign[i] < 0 && sign[i1] > 0)) {
          const std::uint32_t x = (c.support & kASide) ? common_corner(ta_[t], c.support & 3u, k)
                                                       : crossing(t, static_cast<int>(k), b, static_cast<int>(c.support));
          const std::uint8_t on = std::uint8_t((poly[i].on & poly[i1].on) | (1u << k));
          next.push_back({x, sign[i] > 0 ? (kASide | k) : c.support, on});
        }
      }
      poly.swap(next);
    }
    // A B vertex or a crossing on two A lines is the A vertex they share.
    for (auto& c : poly)
      if (c.pt >= nA_ && popcount3(c.on) >= 2) {
        const std::uint32_t j = (c.on & 1) ? 0 : 1, k = (c.on & 4) ? 2 : 1;
        c.pt = common_corner(ta_[t], j, k);
      }
    // Repeated points and straight corners go (their sides are one line).
    for (bool changed = true; changed && poly.size() >= 3;) {
      changed = false;
      const std::size_t n = poly.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Corner& prev = poly[(i + n - 1) % n];
        const Corner& c = poly[i];
        const Corner& nx = poly[(i + 1) % n];
        bool drop = c.pt == nx.pt;
        if (!drop) {
          const std::uint32_t in = prev.support, out = c.support;
          if (in == out) drop = true;
          else if ((in & kASide) && !(out & kASide)) drop = (nx.on >> (in & 3u)) & 1u;
          else if (!(in & kASide) && (out & kASide)) drop = (prev.on >> (out & 3u)) & 1u;
        }
        if (drop) {
          if (c.pt == nx.pt) poly[(i + 1) % n].on |= c.on;
          poly.erase(poly.begin() + static_cast<std::ptrdiff_t>(i));
          changed = true;
          break;
        }
      }
    }
    if (poly.size() < 3) poly.clear();
    return poly;
  }

  // A B triangle meeting A's triangle 0 in positive area: the pairs whose
  // bounding boxes (doubles, widened far beyond their rounding) meet, clipped.
  std::uint32_t first_seed() {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 2; ++c)
        lo[c] = std::min(lo[c], pts_.approx(A(0, k))[c]), hi[c] = std::max(hi[c], pts_.approx(A(0, k))[c]);
    for (std::uint32_t b = 0; b < tb_.size(); ++b) {
      bool meets = true;
      for (int c = 0; c < 2; ++c) {
        double blo = 1e300, bhi = -1e300;
        for (int j = 0; j < 3; ++j) blo = std::min(blo, pts_.approx(B(b, j))[c]), bhi = std::max(bhi, pts_.approx(B(b, j))[c]);
        meets &= blo <= hi[c] + 1e-9 && bhi >= lo[c] - 1e-9;
      }
      if (meets && !clip(0, b).empty()) return b;
    }
    throw InternalError("overlay_drawings: no triangle of B meets A's triangle 0");
  }

  void process(std::uint32_t t, std::uint32_t seed_b, std::array<std::uint32_t, 3>& next_seed) {
    std::vector<std::uint32_t> todo{seed_b};
    stamp_[seed_b] = t;
    while (!todo.empty()) {
      const std::uint32_t b = todo.back();
      todo.pop_back();
      ++out_.candidate_pairs;
      std::vector<Corner> poly = clip(t, b);
      if (poly.empty()) {
        if (b == seed_b) throw InternalError("overlay_drawings: a seed misses A triangle " + std::to_string(t));
        continue;
      }
      OverlayFace face;
      face.face_a = t;
      face.face_b = b;
      const std::size_t n = poly.size();
      for (std::size_t i = 0; i < n; ++i) {
        const Corner& c = poly[i];
        const Corner& nx = poly[(i + 1) % n];
        face.corners.push_back(overlay_point(c.pt));
        if (c.support & kASide) {
          const std::uint32_t k = c.support & 3u;
          if (next_seed[k] == kNone) next_seed[k] = b;
          continue;
        }
        const std::uint8_t line = c.on & nx.on;  // the side lies on these A lines
        const std::uint32_t nb = adj_b_.across[b][c.support];
        if (line) {
          for (int k = 0; k < 3; ++k)
            if (((line >> k) & 1) && next_seed[k] == kNone && nb != kNone) next_seed[k] = nb;
        } else if (nb != kNone && stamp_[nb] != t) {
          stamp_[nb] = t;
          todo.push_back(nb);
        }
      }
      out_.faces.push_back(std::move(face));
    }
  }

  std::uint32_t overlay_point(std::uint32_t pt) {
    if (overlay_id_[pt] == kNone) {
      overlay_id_[pt] = static_cast<std::uint32_t>(out_.points.size());
      const Point& p = pts_.exact(pt);
      out_.points.push_back(p);
      out_.max_bits = std::max({out_.max_bits, bits(p[0]), bits(p[1])});
    }
    return overlay_id_[pt];
  }

  const std::vector<Tri>& ta_;
  const std::vector<Tri>& tb_;
  Adjacency adj_a_, adj_b_;
  std::uint32_t nA_ = 0;
  RationalPoints pts_;
  std::unordered_map<std::uint64_t, std::uint32_t> xing_;
  std::vector<std::uint32_t> overlay_id_, stamp_;
  std::size_t crossings_ = 0;
  Overlay out_;
};

mpq_class orient(const Point& a, const Point& b, const Point& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace

Overlay overlay_drawings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db) {
  const auto t0 = std::chrono::steady_clock::now();
  if (da.uv.size() != a.vertex_count() || db.uv.size() != b.vertex_count() ||
      (!da.exact_uv.empty() && da.exact_uv.size() != da.uv.size()) ||
      (!db.exact_uv.empty() && db.exact_uv.size() != db.uv.size()))
    throw InternalError("overlay_drawings: a drawing does not match its disc");
  Overlay out = Traversal(a, da, b, db).run();
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

CommonRefinement common_refinement(const Overlay& o, const Disc& a, const Drawing& da, const Disc& b,
                                   const Drawing& db) {
  const std::vector<Point> qa = exact_drawing_points(da), qb = exact_drawing_points(db);
  CommonRefinement r;
  r.vertices.resize(o.points.size());
  r.on_a.resize(o.points.size());
  r.on_b.resize(o.points.size());
  std::vector<char> done(o.points.size(), 0);
  // Barycentric coordinates of p in triangle t of (disc, q): o_k over the
  // total, o_k the orientation of (corner k+1, corner k+2, p).
  auto bary = [](const std::array<std::uint32_t, 3>& t, const std::vector<Point>& q, const Point& p) {
    std::array<mpq_class, 3> w;
    const mpq_class total = orient(q[t[0]], q[t[1]], q[t[2]]);
    for (int k = 0; k < 3; ++k) w[k] = orient(q[t[(k + 1) % 3]], q[t[(k + 2) % 3]], p) / total;
    return w;
  };
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
    const OverlayFace& face = o.faces[f];
    for (std::size_t k = 1; k + 1 < face.corners.size(); ++k) {
      r.triangles.push_back({face.corners[0], face.corners[k], face.corners[k + 1]});
      r.triangle_face.push_back(f);
    }
    for (auto c : face.corners) {
      if (done[c]) continue;
      done[c] = 1;
      RefinementVertex& v = r.vertices[c];
      v.face_a = face.face_a;
      v.face_b = face.face_b;
      v.bary_a = bary(a.triangles()[face.face_a], qa, o.points[c]);
      v.bary_b = bary(b.triangles()[face.face_b], qb, o.points[c]);
      r.on_a[c] = surface_point(a, face.face_a, v.bary_a);
      r.on_b[c] = surface_point(b, face.face_b, v.bary_b);
    }
  }
  return r;
}

}  // namespace cutfold
