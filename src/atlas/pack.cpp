// pack_charts: drawn charts into the unit square with a gutter, bottom-left
// fill on a texel raster.
//
// Glossary:
//   cell        one texel of the texture_size^2 raster of [0, 1]^2.
//   footprint   the cells a chart's triangles touch (conservative: every
//               point of a triangle lies in one of them), and the same
//               dilated by g = gutter_cells cells every way.
//   taken       the cells of the charts placed so far (undilated).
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
};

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

std::vector<std::vector<std::array<int, 2>>> spans_of(const std::vector<std::vector<char>>& grid) {
  std::vector<std::vector<std::array<int, 2>>> out(grid.size());
  for (std::size_t y = 0; y < grid.size(); ++y) {
    const auto& row = grid[y];
    for (int x = 0; x < static_cast<int>(row.size());) {
      if (!row[x]) { ++x; continue; }
      int e = x;
      while (e + 1 < static_cast<int>(row.size()) && row[e + 1]) ++e;
      out[y].push_back({x, e});
      x = e + 1;
    }
  }
  return out;
}

Footprint footprint(const PackInput& c, const Affine2& linear, int g) {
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
  std::vector<std::vector<char>> cells(f.height, std::vector<char>(f.width, 0));
  for (const auto& t : c.triangles) {
    const std::array<const std::array<double, 2>*, 3> v = {&q[t[0]], &q[t[1]], &q[t[2]]};
    double ymin = INFINITY, ymax = -INFINITY;
    for (auto* p : v) ymin = std::min(ymin, (*p)[1]), ymax = std::max(ymax, (*p)[1]);
    const int r0 = std::max(0, static_cast<int>(std::floor(ymin - kSlack)));
    const int r1 = std::min(f.height - 1, static_cast<int>(std::floor(ymax + kSlack)));
    for (int row = r0; row <= r1; ++row) {
      double xlo = 0, xhi = 0;
      if (!strip_range(v, row - kSlack, row + 1 + kSlack, xlo, xhi)) continue;
      const int c0 = std::max(0, static_cast<int>(std::floor(xlo - kSlack)));
      const int c1 = std::min(f.width - 1, static_cast<int>(std::floor(xhi + kSlack)));
      for (int col = c0; col <= c1; ++col) cells[row][col] = 1;
    }
  }
  f.own = spans_of(cells);
  // Dilated by g cells every way (a square of side 2g + 1): rows, then columns.
  std::vector<std::vector<char>> wide(f.height, std::vector<char>(f.width, 0));
  for (int y = 0; y < f.height; ++y)
    for (const auto& s : f.own[y])
      for (int x = std::max(0, s[0] - g); x <= std::min(f.width - 1, s[1] + g); ++x) wide[y][x] = 1;
  std::vector<std::vector<char>> tall(f.height, std::vector<char>(f.width, 0));
  for (int y = 0; y < f.height; ++y)
    for (int x = 0; x < f.width; ++x)
      if (wide[y][x])
        for (int d = std::max(0, y - g); d <= std::min(f.height - 1, y + g); ++d) tall[d][x] = 1;
  f.spans = spans_of(tall);
  return f;
}

// The texels taken, and per row, for each column, how many free cells
// start there (0 where taken) and the next free column at or after it.
struct Raster {
  int size = 0;
  std::vector<std::vector<char>> taken;
  std::vector<std::vector<int>> free_run, next_free;
  explicit Raster(int n)
      : size(n), taken(n, std::vector<char>(n, 0)), free_run(n, std::vector<int>(n)), next_free(n, std::vector<int>(n)) {
    for (int y = 0; y < n; ++y) refresh(y);
  }
  // Takes the cells [x0, x1] of row y.
  void take(int y, int x0, int x1) {
    std::fill(taken[y].begin() + x0, taken[y].begin() + x1 + 1, 1);
    refresh(y);
  }

 private:
  void refresh(int y) {
    const std::vector<char>& row = taken[y];
    int run = 0, next = size;
    for (int x = size - 1; x >= 0; --x) {
      run = row[x] ? 0 : run + 1;
      if (!row[x]) next = x;
      free_run[y][x] = run;
      next_free[y][x] = next;
    }
  }
};

// Bottom-left fill (Chazelle 1983's rule, on texels): the lowest row, then
// the leftmost column, where the dilated mask meets no taken cell. A
// failed span moves the column on past what blocked it.
bool bottom_left(const Footprint& f, const Raster& r, int& x_out, int& y_out) {
  const int n = r.size;
  if (f.width > n || f.height > n) return false;
  for (int y0 = 0; y0 + f.height <= n; ++y0) {
    int x0 = 0;
    while (x0 + f.width <= n) {
      int jump = 0;
      for (int row = 0; row < f.height && !jump; ++row)
        for (const auto& s : f.spans[row]) {
          const int x = x0 + s[0], need = s[1] - s[0] + 1;
          const int run = r.free_run[y0 + row][x];
          if (run >= need) continue;
          jump = run > 0 ? run + 1 : std::max(1, r.next_free[y0 + row][x] - x);
          break;
        }
      if (!jump) {
        x_out = x0, y_out = y0;
        return true;
      }
      x0 += jump;
    }
  }
  return false;
}

struct Attempt {
  bool fits = false;
  std::vector<PackedChart> charts;
};

// Every chart, largest first, at `scale` texels per surface unit, in the
// turn of the four that lands lowest (then leftmost).
Attempt pack_at(const std::vector<PackInput>& charts, const std::vector<Affine2>& to_surface,
                const std::vector<std::size_t>& order, double scale, int g, int size) {
  Attempt a;
  a.charts.resize(charts.size());
  Raster raster(size);
  for (std::size_t i : order) {
    int bx = 0, by = 0, turn = -1;
    Footprint chosen;
    for (int j = 0; j < 4; ++j) {
      Affine2 m = compose(quarter_turns(j), to_surface[i]);
      for (double& e : m) e *= scale;
      Footprint f = footprint(charts[i], m, g);
      int x = 0, y = 0;
      if (!bottom_left(f, raster, x, y)) continue;
      if (turn < 0 || y < by || (y == by && x < bx)) bx = x, by = y, turn = j, chosen = std::move(f);
    }
    if (turn < 0) return a;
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

PackResult pack_charts(const std::vector<PackInput>& charts, int gutter_cells, int texture_size) {
  if (gutter_cells < 0 || texture_size < 8) throw std::invalid_argument("pack_charts: a negative gutter or a texture below 8 pixels");
  PackResult r;
  if (charts.empty()) return r;
  // Each chart to surface units (its uv area made its surface area), then
  // turned to its least rectangle.
  std::vector<Affine2> to_surface(charts.size());
  double total = 0;
  for (std::size_t i = 0; i < charts.size(); ++i) {
    const double a = uv_area(charts[i]);
    const double s = a > 0 && charts[i].surface_area > 0 ? std::sqrt(charts[i].surface_area / a) : 1;
    Affine2 m = least_rectangle_turn(charts[i].uv);
    for (double& e : m) e *= s;
    to_surface[i] = m;
    total += a > 0 && charts[i].surface_area > 0 ? charts[i].surface_area : std::max(a, 0.0);
  }
  std::vector<std::size_t> order(charts.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return charts[a].surface_area > charts[b].surface_area;
  });
  // The scale: at most what covers the whole square; from what covers 70%
  // of it down by a tenth until it fits, then bisected five times.
  double hi = texture_size / std::sqrt(std::max(total, 1e-300)), lo = hi * std::sqrt(0.7);
  Attempt best;
  for (int k = 0; k < 200; ++k, hi = lo, lo *= 0.9) {
    ++r.attempts;
    best = pack_at(charts, to_surface, order, lo, gutter_cells, texture_size);
    if (best.fits) break;
  }
  if (!best.fits) throw std::invalid_argument("pack_charts: the charts do not fit at any scale tried");
  for (int k = 0; k < 5; ++k) {
    const double mid = (lo + hi) / 2;
    ++r.attempts;
    Attempt a = pack_at(charts, to_surface, order, mid, gutter_cells, texture_size);
    if (a.fits) lo = mid, best = std::move(a);
    else hi = mid;
  }
  r.charts = std::move(best.charts);
  r.coverage = total * lo * lo / (static_cast<double>(texture_size) * texture_size);
  return r;
}

}  // namespace cutfold
