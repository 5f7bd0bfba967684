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
#include <climits>
#include <cmath>
#include <numeric>
#include <stdexcept>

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

// A chart at one scale and turn: its linear map into texel units, the
// offset taking its lowest corner to (0, 0), and the cells its triangles
// touch, dilated by the gutter, as spans per row.
struct Footprint {
  Affine2 linear{};
  std::array<double, 2> offset{};
  int width = 0, height = 0;                             // of the dilated mask, in cells
  std::vector<std::vector<std::array<int, 2>>> spans;    // per dilated row: [first, last] columns
  std::vector<std::vector<std::array<int, 2>>> own;      // per row of the chart itself (undilated), shifted by g
  std::vector<int> widest;          // per dilated row: its longest span
  std::vector<int> rows_by_width;   // the rows, widest first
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

using Spans = std::vector<std::array<int, 2>>;  // [first, last] columns, sorted, apart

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

// The chart's region, a disc (or discs) whose boundary edges do not cross,
// is what its boundary encloses: the cells it touches are those its
// boundary edges touch and those wholly inside, whose centres are inside
// (even-odd along each row's centre line). outline: the boundary edges.
Footprint footprint(const PackInput& c, const std::vector<std::array<std::uint32_t, 2>>& outline, const Affine2& linear,
                    int g) {
  Footprint f;
  f.linear = linear;
  std::vector<std::array<double, 2>> q(c.uv.size());
  double lo[2] = {INFINITY, INFINITY};
  for (std::size_t i = 0; i < q.size(); ++i) {
    q[i] = apply(linear, c.uv[i]);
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
  // Each boundary edge's cells, row by row (a degenerate triangle for
  // strip_range), then the cells whose centres are inside.
  f.own.assign(f.height, {});
  std::vector<std::pair<int, double>> crossings;  // (row, x) of the centre lines
  for (const auto& e : outline) {
    const std::array<double, 2>&a = q[e[0]], &b = q[e[1]];
    const std::array<const std::array<double, 2>*, 3> v = {&a, &b, &b};
    const double ymin = std::min(a[1], b[1]), ymax = std::max(a[1], b[1]);
    const int r0 = std::max(0, static_cast<int>(std::floor(ymin - kSlack)));
    const int r1 = std::min(f.height - 1, static_cast<int>(std::floor(ymax + kSlack)));
    for (int row = r0; row <= r1; ++row) {
      double xlo = 0, xhi = 0;
      if (strip_range(v, row - kSlack, row + 1 + kSlack, xlo, xhi))
        f.own[row].push_back({static_cast<int>(std::floor(xlo - kSlack)), static_cast<int>(std::floor(xhi + kSlack))});
      const double yc = row + 0.5;
      if ((a[1] <= yc) != (b[1] <= yc)) crossings.push_back({row, a[0] + (yc - a[1]) * (b[0] - a[0]) / (b[1] - a[1])});
    }
  }
  // Each row's crossings in order, paired (even-odd).
  std::sort(crossings.begin(), crossings.end());
  for (std::size_t k = 0; k < crossings.size();) {
    std::size_t end = k;
    while (end < crossings.size() && crossings[end].first == crossings[k].first) ++end;
    for (std::size_t j = k; j + 1 < end; j += 2) {
      const int c0 = static_cast<int>(std::ceil(crossings[j].second - 0.5));
      const int c1 = static_cast<int>(std::floor(crossings[j + 1].second - 0.5));
      if (c0 <= c1) f.own[crossings[k].first].push_back({c0, c1});
    }
    k = end;
  }
  for (Spans& s : f.own) merge_spans(s, f.width);
  // Dilated by g cells every way (a square of side 2g + 1): each span
  // widened by g, then each row the union of the g rows either side (in
  // one scratch row, then copied at its size).
  f.spans.assign(f.height, {});
  Spans window;
  for (int y = 0; y < f.height; ++y) {
    window.clear();
    for (int d = std::max(0, y - g); d <= std::min(f.height - 1, y + g); ++d)
      for (const auto& e : f.own[d]) window.push_back({e[0] - g, e[1] + g});
    merge_spans(window, f.width);
    f.spans[y].assign(window.begin(), window.end());
  }
  f.widest.assign(f.height, 0);
  for (int y = 0; y < f.height; ++y)
    for (const auto& e : f.spans[y]) f.widest[y] = std::max(f.widest[y], e[1] - e[0] + 1);
  f.rows_by_width.resize(f.height);
  std::iota(f.rows_by_width.begin(), f.rows_by_width.end(), 0);
  std::stable_sort(f.rows_by_width.begin(), f.rows_by_width.end(), [&](int a, int b) { return f.widest[a] > f.widest[b]; });
  return f;
}

// The texels taken, per row as sorted spans apart from each other, and
// each row's longest free run. Nothing is stored per cell: a raster costs
// what the charts placed on it cost, whatever its size.
struct Raster {
  int size = 0;
  std::vector<Spans> taken;
  std::vector<int> longest;
  explicit Raster(int n) : size(n), taken(n), longest(n, n) {}
  // How many free cells start at column x of row y (0 where taken), and
  // the first column past the taken span that ends them (the one x is in
  // when taken; size + 1 when the row's end does).
  void free_at(int y, int x, int& run, int& past) const {
    const Spans& t = taken[y];
    const auto it = std::lower_bound(t.begin(), t.end(), x, [](const std::array<int, 2>& s, int v) { return s[1] < v; });
    if (it == t.end()) {
      run = size - x, past = size + 1;
      return;
    }
    run = std::max(0, (*it)[0] - x), past = (*it)[1] + 1;
  }
  // Takes the cells [x0, x1] of row y.
  void take(int y, int x0, int x1) {
    Spans& t = taken[y];
    t.push_back({x0, x1});
    merge_spans(t, size);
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
      // Each jump is over offsets the blocking span rules out whatever
      // the other rows hold, so the rows may be tried in any order: the
      // row that blocked last first (it most often blocks again).
      int x0 = 0, first = 0;
      while (x0 + f.width <= n && (chosen < 0 || x0 < chosen_x)) {
        int jump = 0;
        for (int k = 0; k < f.height && !jump; ++k) {
          const int row = (first + k) % f.height;
          for (const auto& s : f.spans[row]) {
            const int x = x0 + s[0], need = s[1] - s[0] + 1;
            int run = 0, past = 0;
            r.free_at(y0 + row, x, run, past);
            if (run >= need) continue;
            // Every start from x to the blocking span's end would cover a
            // cell of it.
            jump = past - x;
            first = row;
            break;
          }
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
template <class MasksOf>
Attempt place(std::size_t n, const MasksOf& masks_of, const std::vector<std::size_t>& order, int size) {
  Attempt a;
  a.charts.resize(n);
  Raster raster(size);
  for (std::size_t i : order) {
    const std::vector<Footprint>& masks = masks_of(i);
    int bx = 0, by = 0;
    const int turn = bottom_left(masks, raster, bx, by);
    if (turn < 0) return a;
    const Footprint& chosen = masks[turn];
    for (int row = 0; row < chosen.height; ++row)
      for (const auto& s : chosen.own[row]) raster.take(by + row, bx + s[0], bx + s[1]);
    PackedChart& p = a.charts[i];
    p.rotation = turn;
    const Affine2& m = chosen.linear;
    p.affine = {m[0] / size, m[1] / size, (chosen.offset[0] + bx) / size,
                m[2] / size, m[3] / size, (chosen.offset[1] + by) / size};
  }
  a.fits = true;
  return a;
}

// Every chart at `scale` texels per surface unit, at its four quarter
// turns, placed in each of the orders in turn until one fits (a chart's
// masks are made once for all of them).
Attempt pack_at(const std::vector<PackInput>& charts, const std::vector<std::vector<std::array<std::uint32_t, 2>>>& outlines,
                const std::vector<Affine2>& to_surface, const std::vector<double>& areas, const std::vector<std::array<double, 2>>& sides,
                const std::vector<std::vector<std::size_t>>& orders, double scale, int g, int size) {
  std::vector<std::vector<Footprint>> masks(charts.size());
  const auto masks_of = [&](std::size_t i) -> const std::vector<Footprint>& {
    if (!masks[i].empty()) return masks[i];
    // A chart of (almost) no surface area, such as a lone sliver face, at
    // kLeastCells cells at least: at its share it would round to nothing.
    const double cells = areas[i] * scale * scale;
    // (Never beyond a quarter of the raster: a needle stays thin.)
    double k = cells < kLeastCells && cells > 0 ? scale * std::sqrt(kLeastCells / cells) : scale;
    if (k > scale && sides[i][0] > 0) k = std::max(scale, std::min(k, size / (4 * sides[i][0])));
    for (int j = 0; j < 4; ++j) {
      Affine2 m = compose(quarter_turns(j), to_surface[i]);
      for (double& e : m) e *= k;
      masks[i].push_back(footprint(charts[i], outlines[i], m, g));
    }
    return masks[i];
  };
  Attempt a;
  for (const auto& order : orders)
    if ((a = place(charts.size(), masks_of, order, size)).fits) break;
  return a;
}

double uv_area(const PackInput& c) {
  double a = 0;
  for (const auto& t : c.triangles)
    a += cross(c.uv[t[0]], c.uv[t[1]], c.uv[t[2]]) / 2;
  return a;
}

}  // namespace

double rectangle_fill(const PackInput& chart) {
  double rect = 0;
  least_rectangle_turn(chart.uv, &rect);
  const double a = uv_area(chart);
  return rect > 0 && a > 0 ? a / rect : 1;
}

double least_rectangle_angle(const std::vector<std::array<double, 2>>& uv) {
  const Affine2 r = least_rectangle_turn(uv);
  return std::atan2(-r[2], r[0]);  // the turn is by minus this angle
}

PackResult pack_charts(const std::vector<PackInput>& charts, int gutter_cells, int texture_size) {
  if (gutter_cells < 0 || texture_size < 8) throw std::invalid_argument("pack_charts: a negative gutter or a texture below 8 pixels");
  PackResult r;
  if (charts.empty()) return r;
  // Each chart to surface units (its uv area made its surface area), then
  // turned to its least rectangle.
  std::vector<Affine2> to_surface(charts.size());
  std::vector<double> areas(charts.size());  // in surface units
  std::vector<std::array<double, 2>> sides(charts.size());  // of the least rectangle, in surface units: longer, shorter
  double total = 0;
  for (std::size_t i = 0; i < charts.size(); ++i) {
    const double a = uv_area(charts[i]);
    const double s = a > 0 && charts[i].surface_area > 0 ? std::sqrt(charts[i].surface_area / a) : 1;
    Affine2 m = least_rectangle_turn(charts[i].uv);
    for (double& e : m) e *= s;
    to_surface[i] = m;
    areas[i] = a > 0 && charts[i].surface_area > 0 ? charts[i].surface_area : std::max(a, 0.0);
    double lo_[2] = {INFINITY, INFINITY}, hi_[2] = {-INFINITY, -INFINITY};
    for (const auto& p : charts[i].uv) {
      const auto q = (apply)(m, p);  // not std::apply (ADL)
      for (int d = 0; d < 2; ++d) lo_[d] = std::min(lo_[d], q[d]), hi_[d] = std::max(hi_[d], q[d]);
    }
    const double w = charts[i].uv.empty() ? 0 : hi_[0] - lo_[0], h = charts[i].uv.empty() ? 0 : hi_[1] - lo_[1];
    sides[i] = {std::max(w, h), std::min(w, h)};
    total += areas[i];
  }
  // Each chart's boundary: its edges that one triangle has.
  std::vector<std::vector<std::array<std::uint32_t, 2>>> outlines(charts.size());
  for (std::size_t i = 0; i < charts.size(); ++i) {
    std::vector<std::array<std::uint32_t, 2>> e;  // lower end, upper end
    for (const auto& t : charts[i].triangles)
      for (int k = 0; k < 3; ++k) e.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
    std::sort(e.begin(), e.end());
    for (std::size_t k = 0; k < e.size();) {
      std::size_t j = k;
      while (j < e.size() && e[j] == e[k]) ++j;
      if (j - k == 1) outlines[i].push_back(e[k]);
      k = j;
    }
  }
  // The orders tried, largest first by: surface area, the least
  // rectangle's longer side, its area, its shorter side (bottom-left fill
  // depends on the order; each packs some sets of charts best).
  std::vector<std::vector<std::size_t>> orders;
  for (int key = 0; key < 4; ++key) {
    auto value = [&](std::size_t i) {
      return key == 0 ? charts[i].surface_area : key == 1 ? sides[i][0] : key == 2 ? sides[i][0] * sides[i][1] : sides[i][1];
    };
    std::vector<std::size_t> order(charts.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return value(a) > value(b); });
    if (std::find(orders.begin(), orders.end(), order) == orders.end()) orders.push_back(std::move(order));
  }
  // The scale: at most what covers the whole square; from what covers 70%
  // of it down by a tenth until it fits, then bisected seven times (to
  // within 0.1%).
  double hi = texture_size / std::sqrt(std::max(total, 1e-300)), lo = hi * std::sqrt(0.7);
  Attempt best;
  for (int k = 0; k < 200; ++k, hi = lo, lo *= 0.9) {
    ++r.attempts;
    best = pack_at(charts, outlines, to_surface, areas, sides, orders, lo, gutter_cells, texture_size);
    if (best.fits) break;
  }
  if (!best.fits) throw std::invalid_argument("pack_charts: the charts do not fit at any scale tried");
  for (int k = 0; k < 7; ++k) {
    const double mid = (lo + hi) / 2;
    ++r.attempts;
    Attempt a = pack_at(charts, outlines, to_surface, areas, sides, orders, mid, gutter_cells, texture_size);
    if (a.fits) lo = mid, best = std::move(a);
    else hi = mid;
  }
  r.charts = std::move(best.charts);
  r.coverage = total * lo * lo / (static_cast<double>(texture_size) * texture_size);
  return r;
}

}  // namespace cutfold
