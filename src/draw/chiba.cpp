// Chiba, Yamanouchi and Nishizeki's convex drawing, in its peeling form on
// a triangulated disc, on exact dyadic coordinates (proofs/chiba_drawing.md).
#include "cutfold/draw/chiba.hpp"

#include <mpfr.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <string>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

// (x, y) * 2^e: a point with dyadic coordinates sharing one exponent.
struct Point {
  mpz_class x, y;
  long e = 0;
};

// Strips the trailing zero bits the two mantissas share (a canonical,
// smallest form; zero gets exponent 0).
void normalize(Point& p) {
  if (p.x == 0 && p.y == 0) {
    p.e = 0;
    return;
  }
  mp_bitcnt_t t = ~mp_bitcnt_t{0};
  if (p.x != 0) t = std::min(t, mpz_scan1(p.x.get_mpz_t(), 0));
  if (p.y != 0) t = std::min(t, mpz_scan1(p.y.get_mpz_t(), 0));
  if (t > 0) {
    mpz_fdiv_q_2exp(p.x.get_mpz_t(), p.x.get_mpz_t(), t);
    mpz_fdiv_q_2exp(p.y.get_mpz_t(), p.y.get_mpz_t(), t);
    p.e += static_cast<long>(t);
  }
}

Point point_of(const std::array<double, 2>& uv) {
  const Dyadic dx = dyadic_from_double(uv[0]), dy = dyadic_from_double(uv[1]);
  Point p;
  const long ex = dx.mantissa == 0 ? dy.exponent : dx.exponent;
  const long ey = dy.mantissa == 0 ? ex : dy.exponent;
  p.e = std::min(ex, ey);
  mpz_mul_2exp(p.x.get_mpz_t(), dx.mantissa.get_mpz_t(), static_cast<mp_bitcnt_t>(dx.mantissa == 0 ? 0 : ex - p.e));
  mpz_mul_2exp(p.y.get_mpz_t(), dy.mantissa.get_mpz_t(), static_cast<mp_bitcnt_t>(dy.mantissa == 0 ? 0 : ey - p.e));
  normalize(p);
  return p;
}

// Exact predicates and the arc placement on Points, with scratch integers
// so that a call allocates only when the numbers outgrow them.
class Arithmetic {
 public:
  // The sign of orient2d(a, b, c): +1 for a strict left turn.
  int orient(const Point& a, const Point& b, const Point& c) {
    const long e = std::min({a.e, b.e, c.e});
    align(a, e, ax_, ay_);
    align(b, e, bx_, by_);
    align(c, e, cx_, cy_);
    bx_ -= ax_;
    by_ -= ay_;
    cx_ -= ax_;
    cy_ -= ay_;
    t1_ = bx_ * cy_;
    t2_ = by_ * cx_;
    return cmp(t1_, t2_) > 0 ? 1 : (cmp(t1_, t2_) < 0 ? -1 : 0);
  }
  // The sign of the dot product (b - a) . (c - b): negative when the path
  // a, b, c turns back on itself.
  int forward(const Point& a, const Point& b, const Point& c) {
    const long e = std::min({a.e, b.e, c.e});
    align(a, e, ax_, ay_);
    align(b, e, bx_, by_);
    align(c, e, cx_, cy_);
    t1_ = (bx_ - ax_) * (cx_ - bx_) + (by_ - ay_) * (cy_ - by_);
    return sgn(t1_);
  }
  // The quadratic Bezier arc from a to b with control point v at parameter
  // s / 2^m: ((2^m - s)^2 a + 2 s (2^m - s) v + s^2 b) / 2^(2m), exactly.
  // Written into p, which is sized once: on the deep vertices the
  // coordinates run to thousands of bits, and growing them step by step
  // (or building them from temporaries) is what the drawing's time went to.
  void arc(const Point& a, const Point& v, const Point& b, unsigned long s, unsigned m, Point& p) {
    const long e = std::min({a.e, v.e, b.e});
    align(a, e, ax_, ay_);
    align(v, e, bx_, by_);
    align(b, e, cx_, cy_);
    const unsigned long K = 1ul << m;
    const unsigned long wa = (K - s) * (K - s), wv = 2 * s * (K - s), wb = s * s;
    const std::size_t bits = std::max({mpz_sizeinbase(ax_.get_mpz_t(), 2), mpz_sizeinbase(bx_.get_mpz_t(), 2),
                                       mpz_sizeinbase(cx_.get_mpz_t(), 2), mpz_sizeinbase(ay_.get_mpz_t(), 2),
                                       mpz_sizeinbase(by_.get_mpz_t(), 2), mpz_sizeinbase(cy_.get_mpz_t(), 2)}) +
                             2 * m + 2;
    combine(p.x, ax_, bx_, cx_, wa, wv, wb, bits);
    combine(p.y, ay_, by_, cy_, wa, wv, wb, bits);
    p.e = e - 2 * static_cast<long>(m);
    normalize(p);
  }

 private:
  // out = a wa + b wb + c wc, out allocated once with room for `bits`.
  static void combine(mpz_class& out, const mpz_class& a, const mpz_class& b, const mpz_class& c, unsigned long wa,
                      unsigned long wb, unsigned long wc, std::size_t bits) {
    mpz_realloc2(out.get_mpz_t(), static_cast<mp_bitcnt_t>(bits));
    mpz_mul_ui(out.get_mpz_t(), a.get_mpz_t(), wa);
    mpz_addmul_ui(out.get_mpz_t(), b.get_mpz_t(), wb);
    mpz_addmul_ui(out.get_mpz_t(), c.get_mpz_t(), wc);
  }
  static void align(const Point& p, long e, mpz_class& x, mpz_class& y) {
    const auto shift = static_cast<mp_bitcnt_t>(p.e - e);
    mpz_mul_2exp(x.get_mpz_t(), p.x.get_mpz_t(), shift);
    mpz_mul_2exp(y.get_mpz_t(), p.y.get_mpz_t(), shift);
  }
  mpz_class ax_, ay_, bx_, by_, cx_, cy_, t1_, t2_;
};

std::string vtx(std::uint32_t v) { return "disc vertex " + std::to_string(v); }

constexpr std::uint32_t kNone = 0xffffffffu;

// One chiba_drawing call: the disc's rotation (per vertex its sorted
// neighbours and, per directed edge a -> b, the next neighbour of a
// counter-clockwise), the cycle being peeled (state, prev, next, each
// vertex's neighbours on it), and the exact points.
class ChibaRun {
 public:
  ChibaRun(const Disc& disc, const BoundaryPlacement& placement)
      : V_(disc.vertex_count()), tris_(disc.triangles()), boundary_(disc.boundary()), L_(boundary_.size()),
        placement_(placement) {}

  Drawing run(ChibaStats* stats);

 private:
  // The next neighbour of a counter-clockwise after b.
  std::uint32_t next_ccw(std::uint32_t a, std::uint32_t b) const {
    const auto first = nbr_.begin() + nstart_[a], last = nbr_.begin() + nstart_[a + 1];
    const auto it = std::lower_bound(first, last, b);
    if (it == last || *it != b || ccw_[it - nbr_.begin()] == kNone)
      throw InternalError("chiba_drawing: " + vtx(a) + " has no face after its neighbour " + std::to_string(b));
    return ccw_[it - nbr_.begin()];
  }
  void join(std::uint32_t v) {
    state_[v] = kOnCycle;
    for (std::uint32_t i = nstart_[v]; i < nstart_[v + 1]; ++i) ++on_cycle_nbrs_[nbr_[i]];
  }
  void build_rotation();
  void place_boundary_cycle();
  std::vector<int> convex_corners();
  void refuse_side_chords(const std::vector<int>& corner) const;
  // A vertex placed by the peeling: on the arc from a to b about the
  // removed corner v, at parameter s / 2^m.
  struct ArcPlacement {
    std::uint32_t x, a, v, b;
    std::uint32_t s;
    unsigned m;
  };
  std::vector<ArcPlacement> peel(const std::vector<int>& corner, std::size_t& removed, std::size_t& max_depth);
  Drawing exact_drawing(ChibaStats& st);

  enum : unsigned char { kUnplaced, kOnCycle, kRemoved };
  const std::size_t V_;
  const std::vector<std::array<std::uint32_t, 3>>& tris_;
  const std::vector<std::uint32_t>& boundary_;
  const std::size_t L_;
  const BoundaryPlacement& placement_;
  std::vector<std::uint32_t> nstart_, nbr_, ccw_;
  std::vector<unsigned char> state_;
  std::vector<std::uint32_t> prev_, next_, on_cycle_nbrs_, depth_;
  std::vector<Point> pos_;
  Arithmetic ar_;
};

// Neighbours (CSR, sorted) and, per directed edge a -> b, the next
// neighbour of a counter-clockwise: the third vertex of the face a b c.
void ChibaRun::build_rotation() {
  const std::size_t V = V_;
  const auto& tris = tris_;
  std::vector<std::uint32_t> start(V + 1, 0);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      ++start[t[k] + 1];
      ++start[t[(k + 1) % 3] + 1];
    }
  for (std::size_t v = 0; v < V; ++v) start[v + 1] += start[v];
  std::vector<std::uint64_t> half(start[V]);  // neighbour << 32 | ccw (or kNone), per vertex
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : tris)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
        half[fill[a]++] = std::uint64_t{b} << 32 | c;       // a -> b has c next
        half[fill[b]++] = std::uint64_t{a} << 32 | kNone;  // b's neighbour a (its ccw comes from b -> a, if any)
      }
  }
  // Merge the two records of each undirected edge per vertex.
  std::vector<std::uint32_t>& nstart = nstart_;
  std::vector<std::uint32_t>& nbr = nbr_;
  std::vector<std::uint32_t>& ccw = ccw_;
  nstart.assign(V + 1, 0);
  nbr.reserve(start[V] / 2 + V);
  ccw.reserve(start[V] / 2 + V);
  for (std::size_t v = 0; v < V; ++v) {
    std::sort(half.begin() + start[v], half.begin() + start[v + 1]);
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const auto w = static_cast<std::uint32_t>(half[i] >> 32);
      const auto c = static_cast<std::uint32_t>(half[i]);
      if (!nbr.empty() && nbr.size() > nstart[v] && nbr.back() == w) {
        if (c != kNone) ccw.back() = c;
        continue;
      }
      nbr.push_back(w);
      ccw.push_back(c);
    }
    nstart[v + 1] = static_cast<std::uint32_t>(nbr.size());
  }
  std::vector<std::uint64_t>().swap(half);
}

// The boundary cycle on the placement's points.
void ChibaRun::place_boundary_cycle() {
  state_.assign(V_, kUnplaced);
  prev_.assign(V_, kNone);
  next_.assign(V_, kNone);
  on_cycle_nbrs_.assign(V_, 0);
  depth_.assign(V_, 0);
  pos_.resize(V_);
  for (std::size_t i = 0; i < L_; ++i) {
    const std::uint32_t v = boundary_[i];
    pos_[v] = point_of(placement_.uv[i]);
    prev_[v] = boundary_[(i + L_ - 1) % L_];
    next_[v] = boundary_[(i + 1) % L_];
  }
  for (std::uint32_t v : boundary_) join(v);
}

// The placement must be a convex polygon winding once counter-clockwise:
// no right turn, no turn back, the edge direction passing the positive x
// axis direction exactly once. Per boundary position: whether it is a
// corner (a strict left turn).
std::vector<int> ChibaRun::convex_corners() {
  const auto& boundary = boundary_;
  const std::size_t L = L_;
  const auto& pos = pos_;
  Arithmetic& ar = ar_;
  std::vector<int> corner(L);
  std::size_t wraps = 0, corners = 0;
  auto upper = [](const Point& a, const Point& b) {  // direction a -> b in [0, pi)
    const long e = std::min(a.e, b.e);
    const mpz_class dy = (b.y << static_cast<mp_bitcnt_t>(b.e - e)) - (a.y << static_cast<mp_bitcnt_t>(a.e - e));
    const mpz_class dx = (b.x << static_cast<mp_bitcnt_t>(b.e - e)) - (a.x << static_cast<mp_bitcnt_t>(a.e - e));
    return sgn(dy) > 0 || (sgn(dy) == 0 && sgn(dx) > 0);
  };
  for (std::size_t i = 0; i < L; ++i) {
    const std::uint32_t a = boundary[(i + L - 1) % L], v = boundary[i], b = boundary[(i + 1) % L];
    const int o = ar.orient(pos[a], pos[v], pos[b]);
    if (o < 0 || (o == 0 && ar.forward(pos[a], pos[v], pos[b]) <= 0))
      throw Unsupported("chiba_drawing: the boundary placement is not a convex polygon: it turns " +
                        std::string(o < 0 ? "right" : "back or repeats a point") + " at " + vtx(v) +
                        " (boundary position " + std::to_string(i) + ")");
    corner[i] = o > 0;
    corners += o > 0;
    if (!upper(pos[a], pos[v]) && upper(pos[v], pos[b])) ++wraps;
  }
  if (wraps != 1 || corners < 3)
    throw Unsupported("chiba_drawing: the boundary placement is not a convex polygon winding once (" +
                      std::to_string(wraps) + " turns, " + std::to_string(corners) + " corners)");
  return corner;
}

// A chord between two vertices of one side of the polygon admits no
// convex drawing (Thomassen's condition); Unsupported names it.
void ChibaRun::refuse_side_chords(const std::vector<int>& corner) const {
  const auto& boundary = boundary_;
  const std::size_t L = L_, V = V_;
  const auto& nstart = nstart_;
  const auto& nbr = nbr_;
  const auto& state = state_;
  const auto& prev = prev_;
  const auto& next = next_;
  const auto& on_cycle_nbrs = on_cycle_nbrs_;
    std::size_t first_corner = 0;
    while (!corner[first_corner]) ++first_corner;
    std::vector<std::uint32_t> side(V, kNone), corner_sides(V, kNone);  // a corner is on the side it starts and the one before
    std::uint32_t s = 0;
    for (std::size_t j = 0; j < L; ++j) {
      const std::size_t i = (first_corner + j) % L;
      if (corner[i] && j > 0) {
        corner_sides[boundary[i]] = s;  // the side ending here
        ++s;
      }
      side[boundary[i]] = s;
    }
    corner_sides[boundary[first_corner]] = s;  // the last side ends at the first corner
    auto shares_side = [&](std::uint32_t a, std::uint32_t b) {
      return side[a] == side[b] || side[a] == corner_sides[b] || corner_sides[a] == side[b] ||
             (corner_sides[a] != kNone && corner_sides[a] == corner_sides[b]);
    };
    for (std::uint32_t v : boundary)
      if (on_cycle_nbrs[v] > 2)
        for (std::uint32_t i = nstart[v]; i < nstart[v + 1]; ++i) {
          const std::uint32_t w = nbr[i];
          if (w > v && state[w] == kOnCycle && w != prev[v] && w != next[v] && shares_side(v, w))
            throw Unsupported("chiba_drawing: the boundary placement admits no convex drawing: the chord " + vtx(v) +
                              " - " + vtx(w) + " joins two vertices of one side of the polygon (Thomassen's condition)");
        }
}

  // Peel: take a corner of the cycle without a chord; its inner neighbours
  // join the cycle between its cycle neighbours a and b. Which vertices are
  // corners is combinatorial (proofs/chiba_drawing.md, step 1): the
  // placement's corners, every vertex that joins, and a and b after each
  // removal (their angles shrink strictly and stay positive); a corner stays
  // one. So the peeling needs no coordinates, and the arc placements are
  // computed afterwards, in the order they were made.
std::vector<ChibaRun::ArcPlacement> ChibaRun::peel(const std::vector<int>& corner, std::size_t& removed,
                                                   std::size_t& max_depth) {
  const auto& boundary = boundary_;
  const std::size_t L = L_, V = V_;
  const auto& nstart = nstart_;
  const auto& nbr = nbr_;
  auto& state = state_;
  auto& prev = prev_;
  auto& next = next_;
  auto& on_cycle_nbrs = on_cycle_nbrs_;
  auto& depth = depth_;
  std::vector<ArcPlacement> placements;
  placements.reserve(V - L);
  std::vector<unsigned char> is_corner(V, 0);
  for (std::size_t i = 0; i < L; ++i) is_corner[boundary[i]] = static_cast<unsigned char>(corner[i]);
  std::size_t placed = L;
  removed = max_depth = 0;
  std::deque<std::uint32_t> queue(boundary.begin(), boundary.end());
  std::vector<std::uint32_t> fan;
  while (placed < V) {
    if (queue.empty())
      throw InternalError("chiba_drawing: no removable corner with " + std::to_string(V - placed) +
                          " vertices unplaced (proofs/chiba_drawing.md, step 3, says there is one)");
    const std::uint32_t v = queue.front();
    queue.pop_front();
    if (state[v] != kOnCycle || on_cycle_nbrs[v] != 2 || !is_corner[v]) continue;
    const std::uint32_t a = prev[v], b = next[v];
    // v's neighbours inside the cycle, counter-clockwise from b to a.
    fan.clear();
    for (std::uint32_t x = next_ccw(v, b); x != a; x = next_ccw(v, x)) {
      if (state[x] != kUnplaced)
        throw InternalError("chiba_drawing: " + vtx(x) + " inside the fan of chord-free " + vtx(v) + " is placed");
      fan.push_back(x);
      if (fan.size() > nstart[v + 1] - nstart[v])
        throw InternalError("chiba_drawing: the fan of " + vtx(v) + " does not close");
    }
    state[v] = kRemoved;
    ++removed;
    for (std::uint32_t i = nstart[v]; i < nstart[v + 1]; ++i) {
      const std::uint32_t w = nbr[i];
      if (--on_cycle_nbrs[w] == 2 && state[w] == kOnCycle) queue.push_back(w);
    }
    // The new cycle runs a, fan.back(), ..., fan.front(), b.
    const std::size_t c = fan.size();
    unsigned m = 1;
    while ((std::size_t{1} << m) < 2 * (c + 1)) ++m;
    const std::size_t K = std::size_t{1} << m;
    std::uint32_t last = a;
    const std::uint32_t d = std::max({depth[a], depth[v], depth[b]}) + 1;
    for (std::size_t j = 1; j <= c; ++j) {
      const std::uint32_t x = fan[c - j];
      placements.push_back({x, a, v, b, static_cast<std::uint32_t>(j * K / (c + 1)), m});
      depth[x] = d;
      is_corner[x] = 1;
      next[last] = x;
      prev[x] = last;
      last = x;
      join(x);
      queue.push_back(x);
    }
    next[last] = b;
    prev[b] = last;
    is_corner[a] = is_corner[b] = 1;
    placed += c;
    if (c > 0) max_depth = std::max<std::size_t>(max_depth, d);
    queue.push_back(a);
    queue.push_back(b);
  }
  return placements;
}

// The drawing: exact dyadics and their nearest doubles; plain doubles when
// every coordinate is one.
Drawing ChibaRun::exact_drawing(ChibaStats& st) {
  const std::size_t V = V_;
  auto& pos = pos_;
  Drawing out;
  out.method = "chiba";
  out.uv.resize(V);
  out.exact_uv.resize(V);
  mpfr_t r;
  mpfr_init2(r, 53);
  bool doubles = true;
  for (std::size_t v = 0; v < V; ++v)
    for (int k = 0; k < 2; ++k) {
      Dyadic& q = out.exact_uv[v][k];
      q.mantissa.swap(k == 0 ? pos[v].x : pos[v].y);  // pos[v] is not read again
      q.exponent = pos[v].e;
      if (q.mantissa != 0) {
        const mp_bitcnt_t tz = mpz_scan1(q.mantissa.get_mpz_t(), 0);
        mpz_fdiv_q_2exp(q.mantissa.get_mpz_t(), q.mantissa.get_mpz_t(), tz);
        q.exponent += static_cast<long>(tz);
        st.max_bits = std::max<std::size_t>(st.max_bits, mpz_sizeinbase(q.mantissa.get_mpz_t(), 2));
        st.min_exponent = std::min(st.min_exponent, q.exponent);
      } else {
        q.exponent = 0;
      }
      mpfr_set_z_2exp(r, q.mantissa.get_mpz_t(), q.exponent, MPFR_RNDN);
      out.uv[v][k] = mpfr_get_d(r, MPFR_RNDN);
      if (doubles && dyadic_compare(dyadic_from_double(out.uv[v][k]), q) != 0) doubles = false;
    }
  mpfr_clear(r);
  st.exact_doubles = doubles;
  if (doubles) {
    out.exact_uv.clear();
    out.arithmetic = "double";
    out.bits = 53;
  } else {
    out.arithmetic = "bigfloat";
    out.bits = static_cast<int>(std::max<std::size_t>(53, st.max_bits));
  }
  return out;
}

Drawing ChibaRun::run(ChibaStats* stats) {
  const auto t0 = std::chrono::steady_clock::now();
  if (placement_.uv.size() != L_) throw InternalError("chiba_drawing: the placement does not match the boundary");
  if (L_ < 3) throw Unsupported("chiba_drawing: a boundary of fewer than three vertices has no convex placement");
  build_rotation();
  place_boundary_cycle();
  const std::vector<int> corner = convex_corners();
  refuse_side_chords(corner);
  ChibaStats st;
  const std::vector<ArcPlacement> placements = peel(corner, st.removed, st.depth);
  const double peel_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (const ArcPlacement& p : placements) ar_.arc(pos_[p.a], pos_[p.v], pos_[p.b], p.s, p.m, pos_[p.x]);
  Drawing out = exact_drawing(st);
  st.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  st.peel_ms = peel_ms;
  if (stats) *stats = st;
  return out;
}

}  // namespace

Drawing chiba_drawing(const Disc& disc, const BoundaryPlacement& placement, ChibaStats* stats) {
  return ChibaRun(disc, placement).run(stats);
}

}  // namespace cutfold
