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
#include <climits>
#include <cmath>
#include <future>

#include "cutfold/error.hpp"
#include "cutfold/exact/rational_points.hpp"
#include "cutfold/locate/locate.hpp"

namespace cutfold {
namespace {

using Point = std::array<mpq_class, 2>;
using Tri = std::array<std::uint32_t, 3>;
constexpr std::uint32_t kNone = UINT32_MAX;
constexpr std::uint32_t kASide = 0x80000000u;  // support flag: an A side (low bits: k)
constexpr double kRho = 0x1p-53 / (1 - 0x1p-53);  // |fl(x) - x| <= kRho |fl(x)|
constexpr double kGrow = 1 + 0x1p-40;             // covers the rounding of an error bound's own terms

// Per triangle side k (corners k, k+1): the undirected edge id and the
// triangle across it (kNone on the boundary). Built by sorting the sides.
struct Adjacency {
  std::vector<Tri> edge, across;
  std::size_t edges = 0;
  explicit Adjacency(const std::vector<Tri>& tris) : edge(tris.size()), across(tris.size()) {
    struct Side {
      std::uint64_t key;
      std::uint32_t tri, k;
    };
    std::vector<Side> sides;
    sides.reserve(3 * tris.size());
    for (std::uint32_t t = 0; t < tris.size(); ++t)
      for (std::uint32_t k = 0; k < 3; ++k) {
        const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
        sides.push_back({std::uint64_t(std::min(a, b)) << 32 | std::max(a, b), t, k});
      }
    std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) { return x.key < y.key; });
    for (std::size_t i = 0; i < sides.size();) {
      std::size_t j = i + 1;
      while (j < sides.size() && sides[j].key == sides[i].key) ++j;
      const auto id = static_cast<std::uint32_t>(edges++);
      for (std::size_t m = i; m < j; ++m) {
        edge[sides[m].tri][sides[m].k] = id;
        across[sides[m].tri][sides[m].k] = j - i == 2 ? sides[i + (m == i ? 1 : 0)].tri : kNone;
      }
      i = j;
    }
  }
};

// Crossing ids by their (A edge, B edge) key: open addressing with linear
// probing in one table that doubles when half full (no allocation per entry).
class CrossingTable {
 public:
  explicit CrossingTable(std::size_t expected) { rehash(std::max<std::size_t>(64, 2 * expected)); }
  // The id stored for key, or kNone.
  std::uint32_t find(std::uint64_t key) const {
    for (std::size_t i = slot(key);; i = (i + 1) & mask_) {
      if (keys_[i] == kEmpty) return kNone;
      if (keys_[i] == key) return ids_[i];
    }
  }
  void insert(std::uint64_t key, std::uint32_t id) {
    if (2 * (size_ + 1) > keys_.size()) rehash(2 * keys_.size());
    std::size_t i = slot(key);
    while (keys_[i] != kEmpty) i = (i + 1) & mask_;
    keys_[i] = key;
    ids_[i] = id;
    ++size_;
  }

 private:
  static constexpr std::uint64_t kEmpty = UINT64_MAX;
  std::size_t slot(std::uint64_t key) const { return (key * 0x9E3779B97F4A7C15ull >> 17) & mask_; }
  void rehash(std::size_t n) {
    std::size_t cap = 64;
    while (cap < n) cap *= 2;
    std::vector<std::uint64_t> keys(cap, kEmpty);
    std::vector<std::uint32_t> ids(cap, kNone);
    keys.swap(keys_);
    ids.swap(ids_);
    mask_ = cap - 1;
    size_ = 0;
    for (std::size_t i = 0; i < keys.size(); ++i)
      if (keys[i] != kEmpty) insert(keys[i], ids[i]);
  }
  std::vector<std::uint64_t> keys_;
  std::vector<std::uint32_t> ids_;
  std::size_t mask_ = 0, size_ = 0;
};

struct Corner {
  std::uint32_t pt, support;
  std::uint8_t on;
};

// A convex polygon of a triangle clipped by three half-planes: at most 6
// corners (each clip of a convex polygon adds at most one).
struct Poly {
  std::array<Corner, 8> c;
  std::size_t n = 0;
  void push(const Corner& x) {
    if (n == c.size()) throw InternalError("overlay_drawings: a clipped polygon has too many corners");
    c[n++] = x;
  }
  void erase(std::size_t i) {
    for (std::size_t j = i; j + 1 < n; ++j) c[j] = c[j + 1];
    --n;
  }
};

// A crossing of A side p q and B side r s (pts indices, in the order the
// clip met them); wa, wb (along p -> q and r -> s) are made when needed.
struct CrossingOrigin {
  std::uint32_t p, q, r, s;
};

// Exact integer arithmetic on the doubles of four points, brought to one
// scale 2^e (e the smallest exponent of a unit in the last place among
// them), in scratch integers reused from crossing to crossing (GMP grows
// them once; no allocation after that).
class FixedScratch {
 public:
  // Loads the eight coordinates of p, q, r, s.
  void load(const std::array<const std::array<double, 2>*, 4>& p) {
    e_ = INT_MAX;
    for (const auto* q : p)
      for (double x : *q)
        if (x != 0) {
          int ex = 0;
          std::frexp(x, &ex);
          e_ = std::min(e_, ex - 53);
        }
    if (e_ == INT_MAX) e_ = 0;
    for (int i = 0; i < 4; ++i)
      for (int k = 0; k < 2; ++k) {
        mpz_t& z = v_[2 * i + k];
        const double x = (*p[i])[k];
        if (x == 0) {
          mpz_set_ui(z, 0);
          continue;
        }
        int ex = 0;
        const double m = std::frexp(x, &ex);  // x = m 2^ex, |m| in [1/2, 1): m 2^53 is an integer
        mpz_set_d(z, std::ldexp(m, 53));
        mpz_mul_2exp(z, z, static_cast<mp_bitcnt_t>(ex - 53 - e_));
      }
  }
  // out = orient2d of points i, j, k, scaled by 2^(-2e), exactly.
  void orient(int i, int j, int k, mpz_t out) {
    mpz_sub(t_[0], v_[2 * j], v_[2 * i]);
    mpz_sub(t_[1], v_[2 * k + 1], v_[2 * i + 1]);
    mpz_sub(t_[2], v_[2 * j + 1], v_[2 * i + 1]);
    mpz_sub(t_[3], v_[2 * k], v_[2 * i]);
    mpz_mul(out, t_[0], t_[1]);
    mpz_submul(out, t_[2], t_[3]);
  }
  int e() const { return e_; }
  mpz_t& coordinate(int i) { return v_[i]; }
  mpz_t& temp(int i) { return t_[i]; }
  FixedScratch() {
    for (auto& z : v_) mpz_init(z);
    for (auto& z : t_) mpz_init(z);
  }
  ~FixedScratch() {
    for (auto& z : v_) mpz_clear(z);
    for (auto& z : t_) mpz_clear(z);
  }
  FixedScratch(const FixedScratch&) = delete;
  FixedScratch& operator=(const FixedScratch&) = delete;

 private:
  std::array<mpz_t, 8> v_;
  std::array<mpz_t, 10> t_;
  int e_ = 0;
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
  Traversal(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db, bool exact_points)
      : ta_(a.triangles()), tb_(b.triangles()), adj_a_(ta_), adj_b_(tb_), exact_points_(exact_points),
        xing_(2 * (ta_.size() + tb_.size())) {
    nA_ = static_cast<std::uint32_t>(da.uv.size());
    const std::size_t nB = db.uv.size();
    nAB_ = static_cast<std::uint32_t>(nA_ + nB);
    doubles_ = da.exact_uv.empty() && db.exact_uv.empty();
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
    pts_.set_resolver([this](std::uint32_t i) { return resolve_crossing(crossing_origin_[i - nAB_]); });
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
    emit_points();
    out_.crossings = crossings_;
    out_.exact_orientations = pts_.exact_calls();
    out_.filtered_orientations = pts_.filtered();
    return std::move(out_);
  }

 private:
  std::uint32_t A(std::uint32_t t, int k) const { return ta_[t][k]; }
  std::uint32_t B(std::uint32_t b, int j) const { return nA_ + tb_[b][j]; }

  // The point where A side k of t meets the line of B side j of b: one of
  // A's endpoints when the B line passes through it, else the crossing,
  // added once, as doubles with an error bound (proofs/filtered_orientation.md,
  // "Crossings"); its exact parameters and coordinates are made only when a
  // sign or the output needs them (weigh, resolve).
  std::uint32_t crossing(std::uint32_t t, int k, std::uint32_t b, int j) {
    const std::uint64_t key = std::uint64_t(adj_a_.edge[t][k]) * adj_b_.edges + adj_b_.edge[b][j];
    if (const std::uint32_t known = xing_.find(key); known != kNone) return known;
    const std::uint32_t p = A(t, k), q = A(t, (k + 1) % 3), r = B(b, j), s = B(b, (j + 1) % 3);
    const auto &P = pts_.approx(p), &Q = pts_.approx(q), &R = pts_.approx(r), &S = pts_.approx(s);
    const double eP = pts_.error(p), eQ = pts_.error(q);
    const OrientEstimate op = orient_estimate(R, pts_.error(r), S, pts_.error(s), P, eP);
    const OrientEstimate oq = orient_estimate(R, pts_.error(r), S, pts_.error(s), Q, eQ);
    const bool decided = std::fabs(op.det) > op.bound && std::fabs(oq.det) > oq.bound;
    std::uint32_t id = kNone;
    if (!decided) {
      if (pts_.orient(r, s, p) == 0) id = p;
      else if (pts_.orient(r, s, q) == 0) id = q;
    }
    if (id == kNone) {
      crossing_origin_.push_back({p, q, r, s});
      double x = 0, y = 0, err = -1;
      if (decided) {
        // w = op / (op - oq), anywhere on the line (the clip crosses the
        // line of p q, not always the side itself); |w~ - w| <= Ew with
        // Ew = (Bp + |w~| Bd) / (|d~| - Bd) plus the division's rounding.
        const double d = op.det - oq.det;
        const double bd = kGrow * (op.bound + oq.bound + kRho * std::fabs(d));
        if (std::fabs(d) > bd) {
          const double w = op.det / d, aw = std::fabs(w);
          const double ew = kGrow * ((op.bound + aw * bd) / (std::fabs(d) - bd) + kRho * aw);
          const double dx = Q[0] - P[0], dy = Q[1] - P[1];
          x = P[0] + w * dx;
          y = P[1] + w * dy;
          // X = (1 - w) p + w q: the input errors weighted by |1 - w| and |w|.
          const double e_in = (std::fabs(1 - w) + ew) * eP + (aw + ew) * eQ;
          const double ex = e_in + ew * std::fabs(dx) + 3 * kRho * (aw * std::fabs(dx) + std::fabs(x));
          const double ey = e_in + ew * std::fabs(dy) + 3 * kRho * (aw * std::fabs(dy) + std::fabs(y));
          err = kGrow * std::max(ex, ey) + 0x1p-1000;
        }
      }
      if (err >= 0) {
        id = pts_.add_pending(x, y, err);
      } else {  // the doubles cannot place it: exactly, now
        auto xy = resolve_crossing(crossing_origin_.back());
        id = pts_.add(std::move(xy[0]), std::move(xy[1]));
      }
      overlay_id_.push_back(kNone);
      ++crossings_;
    }
    xing_.insert(key, id);
    return id;
  }

  // The crossing's exact parameters: wa along p -> q, wb along r -> s, from
  // op, oq (p and q against the line r s) and or, os (r and s against p q):
  // wa = op / (op - oq), wb = or / (or - os). Both denominators are
  // +-(q - p) x (s - r), non-zero: the clip met two points of the line r s
  // strictly on opposite sides of the line p q, so the lines are not
  // parallel (wa itself may lie outside [0, 1] while the clip goes on).
  // Integers on one scale for double drawings (one gcd per rational),
  // GMP rationals otherwise.
  void weigh(const CrossingOrigin& c, mpq_class& wa, mpq_class& wb) {
    if (doubles_) {
      fx_.load({&pts_.approx(c.p), &pts_.approx(c.q), &pts_.approx(c.r), &pts_.approx(c.s)});
      mpz_t &op = fx_.temp(4), &oq = fx_.temp(5), &or_ = fx_.temp(6), &os = fx_.temp(7);
      fx_.orient(2, 3, 0, op);
      fx_.orient(2, 3, 1, oq);
      fx_.orient(0, 1, 2, or_);
      fx_.orient(0, 1, 3, os);
      mpz_sub(oq, op, oq);   // op - oq
      mpz_sub(os, or_, os);  // or - os
      mpq_set_num(wa.get_mpq_t(), op);
      mpq_set_den(wa.get_mpq_t(), oq);
      mpq_set_num(wb.get_mpq_t(), or_);
      mpq_set_den(wb.get_mpq_t(), os);
      wa.canonicalize();
      wb.canonicalize();
    } else {
      const mpq_class op = pts_.orient_value(c.r, c.s, c.p), oq = pts_.orient_value(c.r, c.s, c.q);
      const mpq_class or_ = pts_.orient_value(c.p, c.q, c.r), os = pts_.orient_value(c.p, c.q, c.s);
      wa = op / (op - oq);
      wb = or_ / (or_ - os);
    }
  }

  // The crossing's exact coordinates: p + wa (q - p).
  std::array<mpq_class, 2> resolve_crossing(const CrossingOrigin& c) {
    mpq_class wa, wb;
    weigh(c, wa, wb);
    const Point& P = pts_.exact(c.p);
    const Point& Q = pts_.exact(c.q);
    return {mpq_class(P[0] + wa * (Q[0] - P[0])), mpq_class(P[1] + wa * (Q[1] - P[1]))};
  }

  // B triangle b clipped to A triangle t; empty when they meet in less
  // than a positive area. Sutherland-Hodgman on symbolic corners.
  Poly clip(std::uint32_t t, std::uint32_t b) {
    Poly poly, next;
    for (std::uint32_t j = 0; j < 3; ++j) poly.push({B(b, static_cast<int>(j)), j, 0});
    std::array<int, 8> sign{};
    for (std::uint32_t k = 0; k < 3; ++k) {
      const std::uint32_t p = A(t, k), q = A(t, (k + 1) % 3);
      const std::size_t n = poly.n;
      bool any_in = false, any_out = false;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint32_t x = poly.c[i].pt;
        sign[i] = (x == p || x == q) ? 0 : pts_.orient(p, q, x);
        if (sign[i] == 0) poly.c[i].on |= std::uint8_t(1u << k);
        any_in |= sign[i] > 0;
        any_out |= sign[i] < 0;
      }
      if (!any_in) return {};  // on or outside the line: no area
      if (!any_out) continue;
      next.n = 0;
      for (std::size_t i = 0; i < n; ++i) {
        const std::size_t i1 = (i + 1) % n;
        const Corner& c = poly.c[i];
        if (sign[i] >= 0) next.push({c.pt, sign[i1] < 0 && sign[i] == 0 ? (kASide | k) : c.support, c.on});
        if ((sign[i] > 0 && sign[i1] < 0) || (sign[i] < 0 && sign[i1] > 0)) {
          const std::uint32_t x = (c.support & kASide) ? common_corner(ta_[t], c.support & 3u, k)
                                                       : crossing(t, static_cast<int>(k), b, static_cast<int>(c.support));
          const std::uint8_t on = std::uint8_t((poly.c[i].on & poly.c[i1].on) | (1u << k));
          next.push({x, sign[i] > 0 ? (kASide | k) : c.support, on});
        }
      }
      std::swap(poly, next);
    }
    // A B vertex or a crossing on two A lines is the A vertex they share.
    for (std::size_t i = 0; i < poly.n; ++i)
      if (Corner& c = poly.c[i]; c.pt >= nA_ && popcount3(c.on) >= 2) {
        const std::uint32_t j = (c.on & 1) ? 0 : 1, k = (c.on & 4) ? 2 : 1;
        c.pt = common_corner(ta_[t], j, k);
      }
    // Repeated points and straight corners go (their sides are one line).
    for (bool changed = true; changed && poly.n >= 3;) {
      changed = false;
      const std::size_t n = poly.n;
      for (std::size_t i = 0; i < n; ++i) {
        const Corner& prev = poly.c[(i + n - 1) % n];
        const Corner& c = poly.c[i];
        const Corner& nx = poly.c[(i + 1) % n];
        bool drop = c.pt == nx.pt;
        if (!drop) {
          const std::uint32_t in = prev.support, out = c.support;
          if (in == out) drop = true;
          else if ((in & kASide) && !(out & kASide)) drop = (nx.on >> (in & 3u)) & 1u;
          else if (!(in & kASide) && (out & kASide)) drop = (prev.on >> (out & 3u)) & 1u;
        }
        if (drop) {
          if (c.pt == nx.pt) poly.c[(i + 1) % n].on |= c.on;
          poly.erase(i);
          changed = true;
          break;
        }
      }
    }
    if (poly.n < 3) poly.n = 0;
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
      if (meets && clip(0, b).n > 0) return b;
    }
    throw InternalError("overlay_drawings: no triangle of B meets A's triangle 0");
  }

  void process(std::uint32_t t, std::uint32_t seed_b, std::array<std::uint32_t, 3>& next_seed) {
    std::vector<std::uint32_t>& todo = todo_;
    todo.assign(1, seed_b);
    stamp_[seed_b] = t;
    while (!todo.empty()) {
      const std::uint32_t b = todo.back();
      todo.pop_back();
      ++out_.candidate_pairs;
      const Poly poly = clip(t, b);
      if (poly.n == 0) {
        if (b == seed_b) throw InternalError("overlay_drawings: a seed misses A triangle " + std::to_string(t));
        continue;
      }
      OverlayFace face;
      face.face_a = t;
      face.face_b = b;
      const std::size_t n = poly.n;
      face.corners.reserve(n);
      for (std::size_t i = 0; i < n; ++i) {
        const Corner& c = poly.c[i];
        const Corner& nx = poly.c[(i + 1) % n];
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
      overlay_id_[pt] = static_cast<std::uint32_t>(used_.size());
      used_.push_back(pt);
    }
    return overlay_id_[pt];
  }

  // The overlay's points (approximate, and exact when asked) and their
  // origins, in order of first use.
  void emit_points() {
    out_.uv.reserve(used_.size());
    out_.origin.reserve(used_.size());
    if (exact_points_) out_.points.reserve(used_.size());
    for (const std::uint32_t pt : used_) {
      out_.uv.push_back(pts_.approx(pt));
      if (exact_points_) {
        out_.points.push_back(pts_.exact(pt));
        const auto& p = out_.points.back();
        out_.max_bits = std::max({out_.max_bits, bits(p[0]), bits(p[1])});
      }
      OverlayPointOrigin o;
      if (pt < nA_) {
        o.kind = OverlayPointOrigin::AVertex;
        o.a0 = pt;
      } else if (pt < nAB_) {
        o.kind = OverlayPointOrigin::BVertex;
        o.b0 = pt - nA_;
      } else {
        const CrossingOrigin& c = crossing_origin_[pt - nAB_];
        weigh(c, o.wa, o.wb);
        o.kind = OverlayPointOrigin::Crossing;
        o.a0 = c.p, o.a1 = c.q, o.b0 = c.r - nA_, o.b1 = c.s - nA_;
        if (o.a0 > o.a1) std::swap(o.a0, o.a1), o.wa = 1 - o.wa;
        if (o.b0 > o.b1) std::swap(o.b0, o.b1), o.wb = 1 - o.wb;
        out_.max_weight_bits = std::max({out_.max_weight_bits, bits(o.wa), bits(o.wb)});
      }
      out_.origin.push_back(std::move(o));
    }
  }

  const std::vector<Tri>& ta_;
  const std::vector<Tri>& tb_;
  Adjacency adj_a_, adj_b_;
  std::uint32_t nA_ = 0, nAB_ = 0;
  bool doubles_ = true;  // both drawings hold doubles (no big floats)
  bool exact_points_ = true;
  FixedScratch fx_;
  RationalPoints pts_;
  std::vector<CrossingOrigin> crossing_origin_;  // per crossing point (pts index - nA - nB)
  CrossingTable xing_;
  std::vector<std::uint32_t> overlay_id_, stamp_, used_, todo_;  // used_: pts indices in order of first use
  std::size_t crossings_ = 0;
  Overlay out_;
};

mpq_class orient(const Point& a, const Point& b, const Point& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

}  // namespace

Overlay overlay_drawings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db, bool exact_points) {
  const auto t0 = std::chrono::steady_clock::now();
  if (da.uv.size() != a.vertex_count() || db.uv.size() != b.vertex_count() ||
      (!da.exact_uv.empty() && da.exact_uv.size() != da.uv.size()) ||
      (!db.exact_uv.empty() && db.exact_uv.size() != db.uv.size()))
    throw InternalError("overlay_drawings: a drawing does not match its disc");
  Overlay out = Traversal(a, da, b, db, exact_points).run();
  out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

namespace {
// Areal coordinates of p in triangle t of (disc, q): o_k over the total,
// o_k the orientation of (corner k+1, corner k+2, p). Exact.
std::array<mpq_class, 3> areal(const Tri& t, const std::vector<Point>& q, const Point& p) {
  std::array<mpq_class, 3> w;
  const mpq_class total = orient(q[t[0]], q[t[1]], q[t[2]]);
  for (int k = 0; k < 3; ++k) w[k] = orient(q[t[(k + 1) % 3]], q[t[(k + 2) % 3]], p) / total;
  return w;
}

int corner_of(const Tri& t, std::uint32_t v) {
  for (int k = 0; k < 3; ++k)
    if (t[k] == v) return k;
  return -1;
}

// Coordinates in triangle t from the point's origin on this side: a corner
// (v0, no edge), a point of the edge v0 v1 at w, or neither (then areal
// coordinates of the point, which `point` makes only then).
template <class MakePoint>
std::array<mpq_class, 3> coordinates(const Tri& t, bool vertex, bool edge, std::uint32_t v0, std::uint32_t v1,
                                     const mpq_class& w, const std::vector<Point>& q, const MakePoint& point) {
  std::array<mpq_class, 3> x{0, 0, 0};
  const int k0 = corner_of(t, v0), k1 = edge ? corner_of(t, v1) : -1;
  if (vertex && k0 >= 0) {
    x[k0] = 1;
    return x;
  }
  if (edge && k0 >= 0 && k1 >= 0) {
    x[k0] = 1 - w;
    x[k1] = w;
    return x;
  }
  return areal(t, q, point());
}

// The surface point at coordinates w in triangle t of d (doubles).
std::array<double, 3> point_on(const Disc& d, const Tri& t, const std::array<mpq_class, 3>& w) {
  const auto& data = d.data();
  std::array<double, 3> x{0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    const double wk = w[k].get_d();
    const auto& P = data.points[data.surface_vertex[t[k]]];
    for (int c = 0; c < 3; ++c) x[c] += wk * P[c];
  }
  return x;
}
}  // namespace

CommonRefinement common_refinement(const Overlay& o, const Disc& a, const Drawing& da, const Disc& b,
                                   const Drawing& db, int threads) {
  if (o.origin.size() != o.uv.size()) throw InternalError("common_refinement: the overlay has no point origins");
  const std::vector<Point> qa = exact_drawing_points(da), qb = exact_drawing_points(db);
  CommonRefinement r;
  r.vertices.resize(o.uv.size());
  r.on_a.resize(o.uv.size());
  r.on_b.resize(o.uv.size());
  // Per point, the first overlay face that has it as a corner: the face
  // whose triangles of A and B its coordinates are in.
  std::vector<std::uint32_t> face_of(o.uv.size(), UINT32_MAX);
  for (std::uint32_t f = 0; f < o.faces.size(); ++f) {
    const OverlayFace& face = o.faces[f];
    for (std::size_t k = 1; k + 1 < face.corners.size(); ++k) {
      r.triangles.push_back({face.corners[0], face.corners[k], face.corners[k + 1]});
      r.triangle_face.push_back(f);
    }
    for (auto c : face.corners)
      if (face_of[c] == UINT32_MAX) face_of[c] = f;
  }
  // Points from .. to - 1 (each writes only its own entries).
  auto points = [&](std::size_t from, std::size_t to) {
    for (std::size_t c = from; c < to; ++c) {
      if (face_of[c] == UINT32_MAX) continue;  // a point no face has (none in an overlay of two drawings)
      const OverlayFace& face = o.faces[face_of[c]];
      const Tri& ta = a.triangles()[face.face_a];
      const Tri& tb = b.triangles()[face.face_b];
      const OverlayPointOrigin& g = o.origin[c];
      const bool crossing = g.kind == OverlayPointOrigin::Crossing;
      RefinementVertex& v = r.vertices[c];
      v.face_a = face.face_a;
      v.face_b = face.face_b;
      // The point exactly, made only should areal coordinates be needed
      // (a crossing on an edge of both triangles never needs it).
      auto point = [&]() -> Point {
        if (g.kind == OverlayPointOrigin::AVertex) return qa[g.a0];
        if (g.kind == OverlayPointOrigin::BVertex) return qb[g.b0];
        Point p;
        for (int k = 0; k < 2; ++k) p[k] = qa[g.a0][k] + g.wa * (qa[g.a1][k] - qa[g.a0][k]);
        return p;
      };
      v.bary_a = coordinates(ta, g.kind == OverlayPointOrigin::AVertex, crossing, g.a0, g.a1, g.wa, qa, point);
      v.bary_b = coordinates(tb, g.kind == OverlayPointOrigin::BVertex, crossing, g.b0, g.b1, g.wb, qb, point);
      r.on_a[c] = point_on(a, ta, v.bary_a);
      r.on_b[c] = point_on(b, tb, v.bary_b);
    }
  };
  const std::size_t n = o.uv.size(), half = n / 2;
  std::future<void> second = std::async(threads > 1 ? std::launch::async : std::launch::deferred,
                                        [&] { points(half, n); });
  points(0, half);
  second.get();
  return r;
}

}  // namespace cutfold
