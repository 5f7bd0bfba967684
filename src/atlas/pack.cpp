// pack_charts: drawn charts into the unit square with a gutter, bottom-left
// fill on a texel raster.
//
// Glossary:
//   cell        one texel of the texture_size^2 raster of [0, 1]^2.
//   footprint   the cells a chart's triangles touch (conservative: every
//               point of a triangle lies in one of them): those its
//               boundary edges touch and those whose centres are inside,
//               as spans per row; and the same dilated by g = gutter_cells
//               cells every way.
//   taken       the cells of the charts placed so far (undilated), as
//               spans per row.
// A chart goes where its dilated footprint meets no taken cell, so any two
// charts' cells are g + 1 apart in rows or in columns and their points at
// least g cells apart: the gutter (docs/atlas.md).
#include <algorithm>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstring>
#include <future>
#include <map>
#include <mutex>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <tuple>
#include <unordered_map>

#include "cutfold/atlas/atlas.hpp"

namespace cutfold {
namespace {

using Affine2 = std::array<double, 4>;  // a b; c d, row-major

std::array<double, 2> apply(const Affine2& m, const std::array<double, 2>& p) {
  return {m[0] * p[0] + m[1] * p[1], m[2] * p[0] + m[3] * p[1]};
}

double cross(const std::array<double, 2>& o, const std::array<double, 2>& a, const std::array<double, 2>& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// The convex hull (Andrew's monotone chain, in doubles: it only chooses
// the chart's turn, nothing rests on it).
std::vector<std::array<double, 2>> hull(std::vector<std::array<double, 2>> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<std::array<double, 2>> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// The rotation taking the chart's least-area bounding rectangle (one side
// on a hull edge) to the axes.
Affine2 least_rectangle_turn(const std::vector<std::array<double, 2>>& uv, double* rectangle_area = nullptr) {
  const auto h = hull(uv);
  Affine2 best{1, 0, 0, 1};
  double best_area = INFINITY;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    const double dx = b[0] - a[0], dy = b[1] - a[1], len = std::hypot(dx, dy);
    if (!(len > 0)) continue;
    const Affine2 r{dx / len, dy / len, -dy / len, dx / len};
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (const auto& p : h) {
      const auto q = apply(r, p);
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
    }
    const double area = (hi[0] - lo[0]) * (hi[1] - lo[1]);
    if (area < best_area) best_area = area, best = r;
  }
  if (rectangle_area) *rectangle_area = std::isfinite(best_area) ? best_area : 0;
  return best;
}

Affine2 quarter_turns(int j) {
  static const Affine2 turns[4] = {{1, 0, 0, 1}, {0, -1, 1, 0}, {-1, 0, 0, -1}, {0, 1, -1, 0}};
  return turns[j & 3];
}

Affine2 compose(const Affine2& m, const Affine2& n) {  // m n
  return {m[0] * n[0] + m[1] * n[2], m[0] * n[1] + m[1] * n[3], m[2] * n[0] + m[3] * n[2], m[2] * n[1] + m[3] * n[3]};
}

using Span = std::array<int, 2>;    // [first, last] columns
using Spans = std::vector<Span>;    // sorted, apart

// Spans per row, all rows' in one array: row r's are
// span[first[r]] .. span[first[r + 1] - 1].
struct RowSpans {
  Spans span;
  std::vector<int> first{0};
  const Span* begin(int r) const { return span.data() + first[r]; }
  const Span* end(int r) const { return span.data() + first[r + 1]; }
  std::size_t bytes() const { return span.size() * sizeof(Span) + first.size() * sizeof(int); }
};

// A chart at one scale and turn: its linear map into texel units, the
// offset taking its lowest corner to (0, 0), and the cells its triangles
// touch, dilated by the gutter, as spans per row.
struct Footprint {
  Affine2 linear{};
  std::array<double, 2> offset{};
  int width = 0, height = 0;        // of the dilated mask, in cells
  RowSpans spans;                   // per dilated row
  RowSpans own;                     // per row of the chart itself (undilated), shifted by g
  std::vector<int> widest;          // per dilated row: its longest span
  std::vector<int> rows_by_width;   // the rows, widest first
  std::size_t bytes() const { return sizeof(*this) + spans.bytes() + own.bytes() + 2 * widest.size() * sizeof(int); }
};

// The least area, in cells, a chart is packed at.
constexpr double kLeastCells = 4;

// Slack added on every side of each triangle before it is rasterized: the
// final uv are computed by another sequence of roundings than these.
constexpr double kSlack = 1e-6;

// The triangle's x range over the horizontal strip [y0, y1]: its corners
// inside, and its edges' crossings of the strip's two lines.
bool strip_range(const std::array<const std::array<double, 2>*, 3>& v, double y0, double y1, double& lo, double& hi) {
  lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k < 3; ++k) {
    const auto& p = *v[k];
    const auto& r = *v[(k + 1) % 3];
    if (p[1] >= y0 && p[1] <= y1) lo = std::min(lo, p[0]), hi = std::max(hi, p[0]);
    for (double y : {y0, y1})
      if ((p[1] - y) * (r[1] - y) < 0) {
        const double x = p[0] + (r[0] - p[0]) * (y - p[1]) / (r[1] - p[1]);
        lo = std::min(lo, x), hi = std::max(hi, x);
      }
  }
  return lo <= hi;
}

// The union of the spans, clipped to [0, width), sorted and merged where
// they meet or touch.
void merge_spans(Spans& s, int width) {
  for (auto& e : s) e[0] = std::max(e[0], 0), e[1] = std::min(e[1], width - 1);
  s.erase(std::remove_if(s.begin(), s.end(), [](const std::array<int, 2>& e) { return e[0] > e[1]; }), s.end());
  std::sort(s.begin(), s.end());
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (k > 0 && s[i][0] <= s[k - 1][1] + 1) s[k - 1][1] = std::max(s[k - 1][1], s[i][1]);
    else s[k++] = s[i];
  }
  s.resize(k);
}

// Items (row, value) grouped by row, rows ascending, each row's in the
// order given: a counting sort (rows in [0, rows)).
// sorted, at: scratch.
template <class T>
void group_by_row(std::vector<std::pair<int, T>>& items, int rows, std::vector<int>& first,
                  std::vector<std::pair<int, T>>& sorted, std::vector<int>& at) {
  first.assign(rows + 1, 0);
  for (const auto& e : items) ++first[e.first + 1];
  for (int r = 0; r < rows; ++r) first[r + 1] += first[r];
  sorted.resize(items.size());
  at.assign(first.begin(), first.end() - 1);
  for (const auto& e : items) sorted[at[e.first]++] = e;
  items.swap(sorted);
}

// footprint's working arrays, kept from one call to the next (per thread).
struct FootprintScratch {
  std::vector<std::array<double, 2>> q;
  std::vector<std::pair<int, Span>> cells, cells_sorted;
  std::vector<std::pair<int, double>> crossings, crossings_sorted;
  std::vector<int> first, at;
  Spans row_spans;
};

// The chart's region, a disc (or discs) whose boundary edges do not cross,
// is what its boundary encloses: the cells it touches are those its
// boundary edges touch and those wholly inside, whose centres are inside
// (even-odd along each row's centre line). points: the boundary's
// vertices (in the chart's uv); outline: its edges, loop after loop (an
// edge's cells in its last row and the next edge's in its first then
// join as one span).
Footprint footprint(const std::vector<std::array<double, 2>>& points,
                    const std::vector<std::array<std::uint32_t, 2>>& outline, const Affine2& linear, int g) {
  Footprint f;
  f.linear = linear;
  thread_local FootprintScratch scratch;
  std::vector<std::array<double, 2>>& q = scratch.q;
  q.resize(points.size());
  double lo[2] = {INFINITY, INFINITY};
  for (std::size_t i = 0; i < q.size(); ++i) {
    q[i] = apply(linear, points[i]);
    lo[0] = std::min(lo[0], q[i][0]), lo[1] = std::min(lo[1], q[i][1]);
  }
  // The chart's cells start at (g, g) of the dilated mask.
  f.offset = {-lo[0] + kSlack + g, -lo[1] + kSlack + g};
  double hi[2] = {0, 0};
  for (auto& p : q) {
    p[0] += f.offset[0], p[1] += f.offset[1];
    hi[0] = std::max(hi[0], p[0]), hi[1] = std::max(hi[1], p[1]);
  }
  f.width = static_cast<int>(std::floor(hi[0] + kSlack)) + 1 + g;
  f.height = static_cast<int>(std::floor(hi[1] + kSlack)) + 1 + g;
  // Each boundary edge's cells, row by row from its first end to its last
  // (a degenerate triangle for strip_range), joined to the span before
  // where they meet it in the same row; then the cells whose centres are
  // inside. Grouped by row, then merged row by row.
  auto& cells = scratch.cells;
  auto& crossings = scratch.crossings;  // (row, x) of the centre lines
  cells.clear(), crossings.clear();
  for (const auto& e : outline) {
    const std::array<double, 2>&a = q[e[0]], &b = q[e[1]];
    const std::array<const std::array<double, 2>*, 3> v = {&a, &b, &b};
    const double ymin = std::min(a[1], b[1]), ymax = std::max(a[1], b[1]);
    const int r0 = std::max(0, static_cast<int>(std::floor(ymin - kSlack)));
    const int r1 = std::min(f.height - 1, static_cast<int>(std::floor(ymax + kSlack)));
    const bool up = a[1] <= b[1];
    for (int i = 0; i <= r1 - r0; ++i) {
      const int row = up ? r0 + i : r1 - i;
      double xlo = 0, xhi = 0;
      if (strip_range(v, row - kSlack, row + 1 + kSlack, xlo, xhi)) {
        const Span s{static_cast<int>(std::floor(xlo - kSlack)), static_cast<int>(std::floor(xhi + kSlack))};
        if (!cells.empty() && cells.back().first == row && s[0] <= cells.back().second[1] + 1 &&
            s[1] + 1 >= cells.back().second[0])
          cells.back().second = {std::min(s[0], cells.back().second[0]), std::max(s[1], cells.back().second[1])};
        else
          cells.push_back({row, s});
      }
      const double yc = row + 0.5;
      if ((a[1] <= yc) != (b[1] <= yc)) crossings.push_back({row, a[0] + (yc - a[1]) * (b[0] - a[0]) / (b[1] - a[1])});
    }
  }
  // Each row's crossings in order, paired (even-odd).
  std::vector<int>& first = scratch.first;
  group_by_row(crossings, f.height, first, scratch.crossings_sorted, scratch.at);
  for (int row = 0; row < f.height; ++row) {
    const auto b = crossings.begin() + first[row], e = crossings.begin() + first[row + 1];
    std::sort(b, e);
    for (auto j = b; j != e && j + 1 != e; j += 2) {
      const int c0 = static_cast<int>(std::ceil(j->second - 0.5));
      const int c1 = static_cast<int>(std::floor((j + 1)->second - 0.5));
      if (c0 <= c1) cells.push_back({row, {c0, c1}});
    }
  }
  group_by_row(cells, f.height, first, scratch.cells_sorted, scratch.at);
  Spans& row_spans = scratch.row_spans;
  f.own.span.reserve(cells.size());
  f.own.first.reserve(f.height + 1);
  f.spans.first.reserve(f.height + 1);
  for (int row = 0; row < f.height; ++row) {
    row_spans.clear();
    for (int k = first[row]; k < first[row + 1]; ++k) row_spans.push_back(cells[k].second);
    merge_spans(row_spans, f.width);
    f.own.span.insert(f.own.span.end(), row_spans.begin(), row_spans.end());
    f.own.first.push_back(static_cast<int>(f.own.span.size()));
  }
  // Dilated by g cells every way (a square of side 2g + 1): each span
  // widened by g, then each row the union of the g rows either side.
  f.spans.span.reserve(f.own.span.size());
  for (int y = 0; y < f.height; ++y) {
    row_spans.clear();
    for (int d = std::max(0, y - g); d <= std::min(f.height - 1, y + g); ++d)
      for (const Span* e = f.own.begin(d); e != f.own.end(d); ++e) row_spans.push_back({(*e)[0] - g, (*e)[1] + g});
    merge_spans(row_spans, f.width);
    f.spans.span.insert(f.spans.span.end(), row_spans.begin(), row_spans.end());
    f.spans.first.push_back(static_cast<int>(f.spans.span.size()));
  }
  f.widest.assign(f.height, 0);
  for (int y = 0; y < f.height; ++y)
    for (const Span* e = f.spans.begin(y); e != f.spans.end(y); ++e) f.widest[y] = std::max(f.widest[y], (*e)[1] - (*e)[0] + 1);
  f.rows_by_width.resize(f.height);
  std::iota(f.rows_by_width.begin(), f.rows_by_width.end(), 0);
  std::stable_sort(f.rows_by_width.begin(), f.rows_by_width.end(), [&](int a, int b) { return f.widest[a] > f.widest[b]; });
  return f;
}

// The footprint of the chart turned a half turn further (its linear map
// negated): the same cells mirrored in both axes, cell c of a side of n
// cells going to n - 1 - c, with the offset that mirrors the chart's
// points, a point at p going to (width, height) - p. A point's cells (the
// cells within kSlack of it) go to the mirrored point's, and a cell whose
// centre is inside to one whose centre is inside the mirrored chart, so
// the mirrored footprint is conservative as the one computed would be
// (only the chart's place within its cells differs, by under a cell).
Footprint half_turned(const Footprint& f) {
  Footprint h;
  h.linear = {-f.linear[0], -f.linear[1], -f.linear[2], -f.linear[3]};
  h.offset = {f.width - f.offset[0], f.height - f.offset[1]};
  h.width = f.width, h.height = f.height;
  auto mirror = [&](const RowSpans& from, RowSpans& to) {
    to.span.reserve(from.span.size());
    for (int r = f.height - 1; r >= 0; --r) {
      for (const Span* e = from.end(r); e != from.begin(r);) {
        --e;
        to.span.push_back({f.width - 1 - (*e)[1], f.width - 1 - (*e)[0]});
      }
      to.first.push_back(static_cast<int>(to.span.size()));
    }
  };
  mirror(f.spans, h.spans);
  mirror(f.own, h.own);
  h.widest.assign(f.widest.rbegin(), f.widest.rend());
  h.rows_by_width.resize(h.height);
  std::iota(h.rows_by_width.begin(), h.rows_by_width.end(), 0);
  std::stable_sort(h.rows_by_width.begin(), h.rows_by_width.end(), [&](int a, int b) { return h.widest[a] > h.widest[b]; });
  return h;
}

// The texels taken, per row as sorted spans apart from each other, and
// each row's longest free run. Nothing is stored per cell: a raster costs
// what the charts placed on it cost, whatever its size.
struct Raster {
  int size = 0;
  std::vector<Spans> taken;
  std::vector<int> longest;
  // Empty, n by n (what the rows held before is cleared, their storage kept).
  void reset(int n) {
    size = n;
    if (taken.size() < static_cast<std::size_t>(n)) taken.resize(n);
    for (int y = 0; y < n; ++y) taken[y].clear();
    longest.assign(n, n);
  }
  // Takes the cells [x0, x1] of row y.
  void take(int y, int x0, int x1) {
    Spans& t = taken[y];
    // Joined with the spans it meets or touches.
    auto at = std::lower_bound(t.begin(), t.end(), x0 - 1, [](const Span& e, int v) { return e[1] < v; });
    auto past = at;
    Span joined{x0, x1};
    for (; past != t.end() && (*past)[0] <= x1 + 1; ++past)
      joined = {std::min(joined[0], (*past)[0]), std::max(joined[1], (*past)[1])};
    if (at == past) {
      t.insert(at, joined);
    } else {
      *at = joined;
      t.erase(at + 1, past);
    }
    int best = 0, free_from = 0;
    for (const auto& e : t) best = std::max(best, e[0] - free_from), free_from = e[1] + 1;
    longest[y] = std::max(best, size - free_from);
  }
};

// Bottom-left fill (Chazelle 1983's rule, on texels): the lowest row, then
// the leftmost column, where the dilated mask meets no taken cell, of the
// masks given (the chart at its quarter turns; the first of them on a
// tie). A row whose longest free run is shorter than the mask's widest
// span there rules its offset out at once; a failed span moves the column
// on past what blocked it. Returns the mask's index, or -1.
int bottom_left(const std::vector<Footprint>& masks, const Raster& r, int& x_out, int& y_out) {
  const int n = r.size;
  // Per row of the mask, where in the raster row's spans its last query
  // ended: the offsets tried at one y0 only grow, so each query walks on
  // from there (a step or two) instead of searching the row again.
  thread_local std::vector<std::size_t> cursor;
  thread_local std::vector<std::uint32_t> stamp;
  thread_local std::uint32_t now = 0;
  for (int y0 = 0; y0 < n; ++y0) {
    int chosen = -1, chosen_x = 0;
    for (std::size_t j = 0; j < masks.size(); ++j) {
      const Footprint& f = masks[j];
      if (f.width > n || y0 + f.height > n) continue;
      bool possible = true;
      for (int row : f.rows_by_width) {
        if (f.widest[row] == 0) break;
        if (r.longest[y0 + row] < f.widest[row]) { possible = false; break; }
      }
      if (!possible) continue;
      if (cursor.size() < static_cast<std::size_t>(f.height)) cursor.resize(f.height), stamp.resize(f.height, 0);
      if (++now == 0) std::fill(stamp.begin(), stamp.end(), 0), now = 1;
      // Each jump is over offsets the blocking span rules out whatever
      // the other rows hold, so the rows may be tried in any order: the
      // row that blocked last first (it most often blocks again).
      int x0 = 0, first = 0;
      while (x0 + f.width <= n && (chosen < 0 || x0 < chosen_x)) {
        int jump = 0;
        for (int k = 0; k < f.height && !jump; ++k) {
          int row = first + k;
          if (row >= f.height) row -= f.height;
          const Spans& t = r.taken[y0 + row];
          std::size_t at = stamp[row] == now ? cursor[row] : 0;
          stamp[row] = now;
          for (const Span* s = f.spans.begin(row); s != f.spans.end(row); ++s) {
            const int x = x0 + (*s)[0], last = x0 + (*s)[1];
            // The first taken span of the row that ends at x or beyond.
            while (at > 0 && t[at - 1][1] >= x) --at;
            while (at < t.size() && t[at][1] < x) ++at;
            if (at == t.size() || t[at][0] > last) continue;
            // Every start from x to the blocking span's end would cover a
            // cell of it.
            jump = t[at][1] + 1 - x;
            first = row;
            break;
          }
          cursor[row] = at;
        }
        if (!jump) {
          chosen = static_cast<int>(j), chosen_x = x0;
          break;
        }
        x0 += jump;
      }
    }
    if (chosen >= 0) {
      x_out = chosen_x, y_out = y0;
      return chosen;
    }
  }
  return -1;
}

struct Attempt {
  bool fits = false;
  std::vector<PackedChart> charts;
};

// The charts placed one after another in `order`, each by bottom-left
// fill among its masks (its quarter turns, made on first use).
// `give_up`: asked between charts; true ends the packing (not fitting).
template <class MasksOf, class GiveUp>
Attempt place(std::size_t n, const MasksOf& masks_of, const std::vector<std::size_t>& order, int size,
              const GiveUp& give_up) {
  Attempt a;
  a.charts.resize(n);
  thread_local Raster raster;  // (its rows' storage reused from packing to packing)
  raster.reset(size);
  for (std::size_t i : order) {
    if (give_up()) return a;
    const std::vector<Footprint>& masks = masks_of(i);
    int bx = 0, by = 0;
    const int turn = bottom_left(masks, raster, bx, by);
    if (turn < 0) return a;
    const Footprint& chosen = masks[turn];
    for (int row = 0; row < chosen.height; ++row)
      for (const Span* s = chosen.own.begin(row); s != chosen.own.end(row); ++s) raster.take(by + row, bx + (*s)[0], bx + (*s)[1]);
    PackedChart& p = a.charts[i];
    p.rotation = turn;
    const Affine2& m = chosen.linear;
    p.affine = {m[0] / size, m[1] / size, (chosen.offset[0] + bx) / size,
                m[2] / size, m[3] / size, (chosen.offset[1] + by) / size};
  }
  a.fits = true;
  return a;
}

double uv_area(const PackInput& c) {
  double a = 0;
  for (const auto& t : c.triangles)
    a += cross(c.uv[t[0]], c.uv[t[1]], c.uv[t[2]]) / 2;
  return a;
}

// What packing needs of a chart whatever the scale: its map to surface
// units (its uv area made its surface area) turned to its least
// rectangle, its area, that rectangle's sides and its outline; and its
// masks (four quarter turns) per scale, texture size and gutter, made on
// first use. `input` is the chart itself, compared in full on a hash hit.
struct Prepared {
  PackInput input;
  Affine2 to_surface{};
  double area = 0;                    // in surface units
  std::array<double, 2> sides{};      // of the least rectangle, in surface units: longer, shorter
  // The boundary (the edges one triangle has): its vertices' uv, and its
  // edges as indices into them, loop after loop.
  std::vector<std::array<double, 2>> boundary;
  std::vector<std::array<std::uint32_t, 2>> outline;
  std::map<std::tuple<double, int, int>, std::shared_ptr<const std::vector<Footprint>>> masks;
  std::size_t bytes() const {
    return sizeof(*this) + input.uv.size() * sizeof(input.uv[0]) + input.triangles.size() * sizeof(input.triangles[0]) +
           boundary.size() * sizeof(boundary[0]) + outline.size() * sizeof(outline[0]);
  }
};

Prepared prepare(const PackInput& c) {
  Prepared p;
  p.input = c;
  std::vector<std::array<std::uint32_t, 2>> e;  // lower end, upper end
  for (const auto& t : c.triangles)
    for (int k = 0; k < 3; ++k) e.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
  std::sort(e.begin(), e.end());
  std::vector<std::array<std::uint32_t, 2>> edges;
  for (std::size_t k = 0; k < e.size();) {
    std::size_t j = k;
    while (j < e.size() && e[j] == e[k]) ++j;
    if (j - k == 1) edges.push_back(e[k]);
    k = j;
  }
  // Walked loop by loop: from each edge not yet walked, on through an
  // unwalked edge at its far end while there is one.
  std::unordered_map<std::uint32_t, std::uint32_t> local;  // uv index -> boundary index
  std::vector<std::vector<std::uint32_t>> at;               // boundary index -> its edges
  for (std::size_t k = 0; k < edges.size(); ++k)
    for (std::uint32_t v : edges[k]) {
      auto [it, fresh] = local.emplace(v, static_cast<std::uint32_t>(p.boundary.size()));
      if (fresh) p.boundary.push_back(c.uv[v]), at.emplace_back();
      at[it->second].push_back(static_cast<std::uint32_t>(k));
    }
  std::vector<char> walked(edges.size(), 0);
  for (std::size_t k0 = 0; k0 < edges.size(); ++k0) {
    if (walked[k0]) continue;
    std::uint32_t from = local[edges[k0][0]];
    for (std::size_t k = k0; k != SIZE_MAX;) {
      walked[k] = 1;
      const std::uint32_t a = local[edges[k][0]], b = local[edges[k][1]];
      const std::uint32_t to = a == from ? b : a;
      p.outline.push_back({from, to});
      from = to;
      k = SIZE_MAX;
      for (std::uint32_t n : at[to])
        if (!walked[n]) {
          k = n;
          break;
        }
    }
  }
  // Turned to the least rectangle of its boundary, which encloses it (the
  // same hull as all its points', in fewer).
  const double a = uv_area(c);
  const double s = a > 0 && c.surface_area > 0 ? std::sqrt(c.surface_area / a) : 1;
  Affine2 m = least_rectangle_turn(p.boundary.empty() ? c.uv : p.boundary);
  for (double& x : m) x *= s;
  p.to_surface = m;
  p.area = a > 0 && c.surface_area > 0 ? c.surface_area : std::max(a, 0.0);
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const auto& u : c.uv) {
    const auto q = (apply)(m, u);  // not std::apply (ADL)
    for (int d = 0; d < 2; ++d) lo[d] = std::min(lo[d], q[d]), hi[d] = std::max(hi[d], q[d]);
  }
  const double w = c.uv.empty() ? 0 : hi[0] - lo[0], h = c.uv.empty() ? 0 : hi[1] - lo[1];
  p.sides = {std::max(w, h), std::min(w, h)};
  return p;
}

std::uint64_t content_hash(const PackInput& c) {
  std::uint64_t h = 1469598103934665603ull;
  auto mix = [&h](std::uint64_t x) {
    h ^= x + 0x9e3779b97f4a7c15ull + (h << 6) + (h >> 2);
  };
  for (const auto& p : c.uv)
    for (double x : p) {
      std::uint64_t b = 0;
      std::memcpy(&b, &x, sizeof b);
      mix(b);
    }
  for (const auto& t : c.triangles) mix((std::uint64_t{t[0]} << 32 | t[1]) ^ (std::uint64_t{t[2]} << 17));
  std::uint64_t b = 0;
  std::memcpy(&b, &c.surface_area, sizeof b);
  mix(b);
  return h;
}

bool same_chart(const PackInput& a, const PackInput& b) {
  return a.surface_area == b.surface_area && a.uv == b.uv && a.triangles == b.triangles;
}

}  // namespace

struct PackCache::Impl {
  std::mutex mutex;
  std::size_t budget = 0, bytes = 0;
  std::unordered_map<std::uint64_t, std::vector<std::shared_ptr<Prepared>>> charts;
  // Whole packings, by their charts in order (each entry holds its charts,
  // so no address in a key is reused while it stands), gutter and size.
  using PackingKey = std::tuple<std::vector<const Prepared*>, int, int>;
  std::map<PackingKey, std::pair<std::vector<std::shared_ptr<Prepared>>, PackResult>> packings;

  // Emptied when beyond the budget (what a running call holds stays alive).
  void account(std::size_t more) {
    bytes += more;
    if (bytes > budget) charts.clear(), packings.clear(), bytes = more;
  }
  std::optional<PackResult> packing(const PackingKey& key) {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = packings.find(key);
    if (it == packings.end()) return std::nullopt;
    return it->second.second;
  }
  void keep(PackingKey key, const std::vector<std::shared_ptr<Prepared>>& in, const PackResult& r) {
    std::lock_guard<std::mutex> lock(mutex);
    account(r.charts.size() * (sizeof(PackedChart) + 2 * sizeof(void*)));
    packings.emplace(std::move(key), std::make_pair(in, r));
  }
  std::shared_ptr<Prepared> chart(const PackInput& c) {
    const std::uint64_t h = content_hash(c);
    {
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& p : charts[h])
        if (same_chart(p->input, c)) return p;
    }
    auto made = std::make_shared<Prepared>(prepare(c));
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& p : charts[h])
      if (same_chart(p->input, c)) return p;
    account(made->bytes());
    charts[h].push_back(made);
    return made;
  }
  template <class Make>
  std::shared_ptr<const std::vector<Footprint>> masks(Prepared& p, const std::tuple<double, int, int>& key, const Make& make) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      const auto it = p.masks.find(key);
      if (it != p.masks.end()) return it->second;
    }
    auto made = std::make_shared<const std::vector<Footprint>>(make());
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = p.masks.find(key);
    if (it != p.masks.end()) return it->second;
    std::size_t more = 0;
    for (const Footprint& f : *made) more += f.bytes();
    account(more);
    p.masks.emplace(key, made);
    return made;
  }
};

PackCache::PackCache(std::size_t budget_bytes) : impl_(std::make_unique<Impl>()) { impl_->budget = budget_bytes; }
PackCache::~PackCache() = default;

namespace {

// Every chart at `scale` texels per surface unit, at its four quarter
// turns, placed in the orders from[0], from[0] + step, ... until one fits
// or `fitted` names an order before the one at hand that did (a chart's
// masks are made once for all of them, and kept in the cache). Returns
// the attempt of the order that fitted, and sets `fitted` to it.
Attempt pack_at(PackCache::Impl& cache, const std::vector<std::shared_ptr<Prepared>>& charts,
                const std::vector<std::vector<std::size_t>>& orders, double scale, int g, int size,
                std::size_t from, std::size_t step, std::atomic<std::size_t>& fitted) {
  std::vector<std::shared_ptr<const std::vector<Footprint>>> masks(charts.size());
  const auto masks_of = [&](std::size_t i) -> const std::vector<Footprint>& {
    if (masks[i]) return *masks[i];
    Prepared& c = *charts[i];
    masks[i] = cache.masks(c, {scale, size, g}, [&] {
      // A chart of (almost) no surface area, such as a lone sliver face, at
      // kLeastCells cells at least: at its share it would round to nothing.
      const double cells = c.area * scale * scale;
      // (Never beyond a quarter of the raster: a needle stays thin.)
      double k = cells < kLeastCells && cells > 0 ? scale * std::sqrt(kLeastCells / cells) : scale;
      if (k > scale && c.sides[0] > 0) k = std::max(scale, std::min(k, size / (4 * c.sides[0])));
      // Turns 0 and 1 rasterized, 2 and 3 their half turns.
      std::vector<Footprint> turns(4);
      for (int j = 0; j < 2; ++j) {
        Affine2 m = compose(quarter_turns(j), c.to_surface);
        for (double& e : m) e *= k;
        turns[j] = footprint(c.boundary, c.outline, m, g);
        turns[j + 2] = half_turned(turns[j]);
      }
      return turns;
    });
    return *masks[i];
  };
  for (std::size_t o = from; o < orders.size() && o < fitted.load(); o += step) {
    Attempt a = place(charts.size(), masks_of, orders[o], size, [&] { return fitted.load() < o; });
    if (!a.fits) continue;
    for (std::size_t f = fitted.load(); o < f && !fitted.compare_exchange_weak(f, o);) {
    }
    return a;
  }
  return {};
}

// The first of the orders that fits at `scale`, as pack_at tries them one
// after another; with two threads, the even orders on one and the odd on
// the other, each giving up once an earlier order has fitted (the same
// attempt either way: each order's packing depends on it alone).
Attempt pack_at(PackCache::Impl& cache, const std::vector<std::shared_ptr<Prepared>>& charts,
                const std::vector<std::vector<std::size_t>>& orders, double scale, int g, int size, int threads) {
  std::atomic<std::size_t> fitted{orders.size()};
  if (threads < 2 || orders.size() < 2) return pack_at(cache, charts, orders, scale, g, size, 0, 1, fitted);
  auto odd = std::async(std::launch::async, [&] { return pack_at(cache, charts, orders, scale, g, size, 1, 2, fitted); });
  Attempt even = pack_at(cache, charts, orders, scale, g, size, 0, 2, fitted);
  Attempt other = odd.get();
  const std::size_t f = fitted.load();
  if (f == orders.size()) return {};
  return f % 2 == 0 ? std::move(even) : std::move(other);
}

}  // namespace

double least_rectangle_area(const std::vector<std::array<double, 2>>& points) {
  double rect = 0;
  least_rectangle_turn(points, &rect);
  return rect;
}

double rectangle_fill(const PackInput& chart, const std::vector<std::uint32_t>* outline) {
  std::vector<std::array<double, 2>> points;
  if (outline)
    for (std::uint32_t v : *outline) points.push_back(chart.uv[v]);
  const double rect = least_rectangle_area(outline ? points : chart.uv);
  const double a = uv_area(chart);
  return rect > 0 && a > 0 ? a / rect : 1;
}

double least_rectangle_angle(const std::vector<std::array<double, 2>>& uv) {
  const Affine2 r = least_rectangle_turn(uv);
  return std::atan2(-r[2], r[0]);  // the turn is by minus this angle
}

namespace {

// The charts as the cache holds them, and their total surface area.
std::vector<std::shared_ptr<Prepared>> prepared_charts(const std::vector<PackInput>& charts, PackCache& cache,
                                                       double& total) {
  std::vector<std::shared_ptr<Prepared>> prepared;
  total = 0;
  for (const PackInput& c : charts) {
    prepared.push_back(cache.impl().chart(c));
    total += prepared.back()->area;
  }
  return prepared;
}

// The orders tried, largest first by: surface area, the least rectangle's
// longer side, its area, its shorter side (bottom-left fill depends on the
// order; each packs some sets of charts best).
std::vector<std::vector<std::size_t>> packing_orders(const std::vector<PackInput>& charts,
                                                     const std::vector<std::shared_ptr<Prepared>>& prepared) {
  std::vector<std::vector<std::size_t>> orders;
  for (int key = 0; key < 4; ++key) {
    auto value = [&](std::size_t i) {
      const auto& sides = prepared[i]->sides;
      return key == 0 ? charts[i].surface_area : key == 1 ? sides[0] : key == 2 ? sides[0] * sides[1] : sides[1];
    };
    std::vector<std::size_t> order(charts.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return value(a) > value(b); });
    if (std::find(orders.begin(), orders.end(), order) == orders.end()) orders.push_back(std::move(order));
  }
  return orders;
}

}  // namespace

bool charts_fit(const std::vector<PackInput>& charts, double coverage, int gutter_cells, int texture_size,
                PackCache* cache, int threads) {
  if (gutter_cells < 0 || texture_size < 8) throw std::invalid_argument("charts_fit: a negative gutter or a texture below 8 pixels");
  if (charts.empty()) return true;
  if (!(coverage > 0)) return true;
  std::optional<PackCache> local;
  if (!cache) cache = &local.emplace();
  double total = 0;
  const std::vector<std::shared_ptr<Prepared>> prepared = prepared_charts(charts, *cache, total);
  if (!(total > 0)) return true;
  const double scale = texture_size * std::sqrt(coverage / total);
  return pack_at(cache->impl(), prepared, packing_orders(charts, prepared), scale, gutter_cells, texture_size, threads).fits;
}

PackResult pack_charts(const std::vector<PackInput>& charts, int gutter_cells, int texture_size, PackCache* cache,
                       int threads) {
  if (gutter_cells < 0 || texture_size < 8) throw std::invalid_argument("pack_charts: a negative gutter or a texture below 8 pixels");
  PackResult r;
  if (charts.empty()) return r;
  std::optional<PackCache> local;
  if (!cache) cache = &local.emplace();
  double total = 0;
  const std::vector<std::shared_ptr<Prepared>> prepared = prepared_charts(charts, *cache, total);
  // The same charts in the same order packed before: its result again (the
  // packing is a function of them, the gutter and the size), no attempt made.
  PackCache::Impl::PackingKey key{{}, gutter_cells, texture_size};
  for (const auto& p : prepared) std::get<0>(key).push_back(p.get());
  if (std::optional<PackResult> known = cache->impl().packing(key)) {
    known->attempts = 0;
    return *known;
  }
  const std::vector<std::vector<std::size_t>> orders = packing_orders(charts, prepared);
  // The scale: at most what covers the whole square, rounded up to the
  // grid of 2^(j / 256) (the charts' total area sums to the surface's up
  // to rounding, which then moves no scale tried); from what covers 70%
  // of it down by a tenth until it fits, then bisected seven times (to
  // within 0.1%).
  const double exact_hi = texture_size / std::sqrt(std::max(total, 1e-300));
  double hi = std::exp2(std::ceil(std::log2(exact_hi) * 256) / 256), lo = hi * std::sqrt(0.7);
  if (!std::isfinite(hi)) hi = exact_hi, lo = hi * std::sqrt(0.7);
  Attempt best;
  for (int k = 0; k < 200; ++k, hi = lo, lo *= 0.9) {
    ++r.attempts;
    best = pack_at(cache->impl(), prepared, orders, lo, gutter_cells, texture_size, threads);
    if (best.fits) break;
  }
  if (!best.fits) throw std::invalid_argument("pack_charts: the charts do not fit at any scale tried");
  for (int k = 0; k < 7; ++k) {
    const double mid = (lo + hi) / 2;
    ++r.attempts;
    Attempt a = pack_at(cache->impl(), prepared, orders, mid, gutter_cells, texture_size, threads);
    if (a.fits) lo = mid, best = std::move(a);
    else hi = mid;
  }
  r.charts = std::move(best.charts);
  r.coverage = total * lo * lo / (static_cast<double>(texture_size) * texture_size);
  cache->impl().keep(std::move(key), prepared, r);
  return r;
}

}  // namespace cutfold
