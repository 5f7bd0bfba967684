// line_split (line_split.hpp).
//
// Glossary:
//   local face   index k into the chart's region (triangle k of its disc).
//   side         per local face, which side of the line its uv centroid is.
//   piece        a connected set of local faces of one side (across the
//                disc's own edges: a slit separates, as in the drawing).
#include "line_split.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "cutfold/atlas/atlas.hpp"

namespace cutfold::detail {
namespace {

constexpr double kCrumb = 0.05;      // of the chart's area: a piece this small joins a neighbour
constexpr double kLeastGain = 0.03;  // of the chart's rectangle
constexpr double kStrip = 2;         // long side over short side
constexpr std::uint32_t kNoFace = UINT32_MAX;

using UV = std::array<double, 2>;

// Per local face, the local face across each of its edges in the disc
// (kNoFace on the disc's boundary).
std::vector<std::array<std::uint32_t, 3>> disc_neighbours(const std::vector<std::array<std::uint32_t, 3>>& tris) {
  struct Edge {
    std::uint32_t a, b, face;
    int k;
  };
  std::vector<Edge> edges;
  edges.reserve(3 * tris.size());
  for (std::size_t t = 0; t < tris.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = tris[t][k], b = tris[t][(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<std::uint32_t>(t), k});
    }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.a != y.a ? x.a < y.a : x.b < y.b; });
  std::vector<std::array<std::uint32_t, 3>> nb(tris.size(), {kNoFace, kNoFace, kNoFace});
  for (std::size_t i = 0; i + 1 < edges.size(); ++i)
    if (edges[i].a == edges[i + 1].a && edges[i].b == edges[i + 1].b) {
      nb[edges[i].face][edges[i].k] = edges[i + 1].face;
      nb[edges[i + 1].face][edges[i + 1].k] = edges[i].face;
    }
  return nb;
}

double uv_area(const std::vector<UV>& uv, const std::array<std::uint32_t, 3>& t) {
  const UV &a = uv[t[0]], &b = uv[t[1]], &c = uv[t[2]];
  return ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])) / 2;
}

// The faces given as a piece: its own disc vertices (the chart's, in the
// order first met) and drawing.
struct Renumbered {
  std::vector<std::array<std::uint32_t, 3>> tris;
  std::vector<std::uint32_t> chart_vertex;
  std::vector<UV> uv;
};

Renumbered renumber(const std::vector<std::uint32_t>& faces, const std::vector<std::array<std::uint32_t, 3>>& tris,
                    const std::vector<UV>& uv, std::vector<std::uint32_t>& slot) {
  Renumbered r;
  for (std::uint32_t k : faces) {
    std::array<std::uint32_t, 3> t{};
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t v = tris[k][j];
      if (slot[v] == kNoFace) {
        slot[v] = static_cast<std::uint32_t>(r.chart_vertex.size());
        r.chart_vertex.push_back(v);
        r.uv.push_back(uv[v]);
      }
      t[j] = slot[v];
    }
    r.tris.push_back(t);
  }
  for (std::uint32_t v : r.chart_vertex) slot[v] = kNoFace;
  return r;
}

// The pieces of a side assignment: connected components of one side, then
// crumbs joined to the neighbouring piece they share most edges with.
std::vector<std::vector<std::uint32_t>> pieces_of(std::vector<int> label, const std::vector<std::array<std::uint32_t, 3>>& nb,
                                                  const std::vector<double>& area, double total) {
  const std::size_t n = label.size();
  std::vector<std::uint32_t> piece(n);
  std::vector<std::vector<std::uint32_t>> out;
  for (int round = 0; round < 4; ++round) {
    // Components of equal labels.
    std::fill(piece.begin(), piece.end(), kNoFace);
    out.clear();
    for (std::uint32_t s = 0; s < n; ++s) {
      if (piece[s] != kNoFace) continue;
      const auto id = static_cast<std::uint32_t>(out.size());
      out.emplace_back(1, s);
      piece[s] = id;
      for (std::size_t i = 0; i < out[id].size(); ++i)
        for (std::uint32_t o : nb[out[id][i]])
          if (o != kNoFace && piece[o] == kNoFace && label[o] == label[out[id][i]]) piece[o] = id, out[id].push_back(o);
    }
    // Crumbs take the label of the piece they share most edges with.
    bool changed = false;
    for (std::size_t p = 0; p < out.size(); ++p) {
      double a = 0;
      for (std::uint32_t t : out[p]) a += area[t];
      if (a >= kCrumb * total) continue;
      std::vector<std::pair<std::uint32_t, int>> shared;
      for (std::uint32_t t : out[p])
        for (std::uint32_t o : nb[t])
          if (o != kNoFace && piece[o] != p) shared.push_back({piece[o], 0});
      if (shared.empty()) continue;
      std::sort(shared.begin(), shared.end());
      std::uint32_t best = shared[0].first;
      std::size_t best_count = 0;
      for (std::size_t i = 0; i < shared.size();) {
        std::size_t j = i;
        while (j < shared.size() && shared[j].first == shared[i].first) ++j;
        if (j - i > best_count) best_count = j - i, best = shared[i].first;
        i = j;
      }
      const int to = label[out[best][0]];
      for (std::uint32_t t : out[p]) label[t] = to;
      changed = true;
    }
    if (!changed) break;
  }
  return out;
}

}  // namespace

std::optional<LineSplit> line_split(const Faces& f, const std::vector<std::uint32_t>& region, const ChartDisc& disc,
                                    const std::vector<std::array<double, 2>>& uv) {
  const auto& tris = disc.disc.triangles();
  const std::size_t n = tris.size();
  if (n < 4 || uv.size() != disc.disc.vertex_count()) return std::nullopt;
  const auto nb = disc_neighbours(tris);
  std::vector<double> area(n);
  std::vector<UV> centroid(n);
  double total = 0, total_uv = 0;
  for (std::size_t k = 0; k < n; ++k) {
    area[k] = f.area[region[k]], total += area[k], total_uv += uv_area(uv, tris[k]);
    for (int j = 0; j < 2; ++j) centroid[k][j] = (uv[tris[k][0]][j] + uv[tris[k][1]][j] + uv[tris[k][2]][j]) / 3;
  }
  if (!(total > 0) || !(total_uv > 0)) return std::nullopt;
  const double density = total / total_uv;  // surface area per uv area
  // The sides of the drawing's least bounding rectangle (one on a hull
  // edge): `axis` along the longer; `strip` when it is kStrip times the
  // shorter.
  double axis = least_rectangle_angle(uv);
  bool strip = false;
  {
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (const UV& p : uv) {
      const double a = std::cos(axis) * p[0] + std::sin(axis) * p[1], b = -std::sin(axis) * p[0] + std::cos(axis) * p[1];
      lo[0] = std::min(lo[0], a), hi[0] = std::max(hi[0], a), lo[1] = std::min(lo[1], b), hi[1] = std::max(hi[1], b);
    }
    const double along = hi[0] - lo[0], across_ = hi[1] - lo[1];
    if (across_ > along) axis += std::acos(0.0);
    strip = std::max(along, across_) >= kStrip * std::min(along, across_);
  }
  std::vector<std::uint32_t> slot(uv.size(), kNoFace);
  // A piece's least rectangle: that of its boundary's vertices, the same
  // hull as all its vertices' (the drawing restricted to it is injective,
  // so every other vertex is strictly inside), in O(boundary) points
  // instead of the piece's; divided as rectangle_fill does.
  std::vector<UV> outline;
  auto rectangle_of = [&](double uv_area_sum) {
    const double rect = least_rectangle_area(outline);
    const double fill = rect > 0 && uv_area_sum > 0 ? uv_area_sum / rect : 1;
    return uv_area_sum / std::max(fill, 1e-12);
  };
  for (std::uint32_t v : disc.disc.boundary()) outline.push_back(uv[v]);
  const double before = density * rectangle_of(total_uv);

  struct Candidate {
    std::vector<std::vector<std::uint32_t>> pieces;
    double after = INFINITY;
  };
  Candidate best, across;
  const double pi = std::acos(-1.0);
  std::vector<std::uint32_t> order(n), piece_of(n);
  std::vector<int> label(n);
  for (int d = 0; d < 4; ++d) {
    const double angle = axis + d * pi / 4;
    const double cx = std::cos(angle), cy = std::sin(angle);
    std::iota(order.begin(), order.end(), 0u);
    std::vector<double> s(n);
    for (std::size_t k = 0; k < n; ++k) s[k] = cx * centroid[k][0] + cy * centroid[k][1];
    std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return s[a] < s[b]; });
    for (int q = 0; q < 7; ++q) {
      const double fraction = 0.2 + 0.1 * q;
      double run = 0;
      for (std::uint32_t k : order) label[k] = (run += area[k]) <= fraction * total ? 0 : 1;
      std::vector<std::vector<std::uint32_t>> pieces = pieces_of(label, nb, area, total);
      if (pieces.size() < 2) continue;
      for (std::size_t p = 0; p < pieces.size(); ++p)
        for (std::uint32_t k : pieces[p]) piece_of[k] = static_cast<std::uint32_t>(p);
      double after = 0;
      for (std::size_t p = 0; p < pieces.size(); ++p) {
        double a = 0;
        outline.clear();
        for (std::uint32_t k : pieces[p]) {
          a += uv_area(uv, tris[k]);
          for (int j = 0; j < 3; ++j)
            if (nb[k][j] == kNoFace || piece_of[nb[k][j]] != p) outline.push_back(uv[tris[k][j]]), outline.push_back(uv[tris[k][(j + 1) % 3]]);
        }
        after += density * rectangle_of(a);
      }
      // Only a line that would be chosen needs its pieces to be discs.
      const bool halfway = d == 0 && q == 3;
      if (!(after < best.after) && !halfway) continue;
      bool discs = true;
      for (const auto& p : pieces) {
        const Renumbered r = renumber(p, tris, uv, slot);
        if (!disc_problem(r.tris, r.chart_vertex.size()).empty()) { discs = false; break; }
      }
      if (!discs) continue;
      if (after < best.after) best = {pieces, after};
      if (halfway) across = {std::move(pieces), after};  // across the long axis, at half the area
    }
  }
  Candidate* chosen = nullptr;
  if (best.after <= (1 - kLeastGain) * before) chosen = &best;
  else if (strip && std::isfinite(across.after)) chosen = &across;
  if (!chosen) return std::nullopt;

  LineSplit out;
  out.rectangle_before = before, out.rectangle_after = chosen->after;
  std::fill(piece_of.begin(), piece_of.end(), kNoFace);
  for (std::size_t p = 0; p < chosen->pieces.size(); ++p)
    for (std::uint32_t k : chosen->pieces[p]) piece_of[k] = static_cast<std::uint32_t>(p);
  for (std::size_t k = 0; k < n; ++k)
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t o = nb[k][j];
      if (o != kNoFace && o > k && piece_of[o] != piece_of[k])
        out.seam += norm(sub(f.points[disc.mesh_vertex[tris[k][j]]], f.points[disc.mesh_vertex[tris[k][(j + 1) % 3]]]));
    }
  const auto& dd = disc.disc.data();
  for (const auto& p : chosen->pieces) {
    Renumbered r = renumber(p, tris, uv, slot);
    std::vector<std::uint32_t> loop;
    disc_problem(r.tris, r.chart_vertex.size(), &loop);
    DiscData d;
    d.triangles = r.tris;
    d.boundary = std::move(loop);
    d.surface_vertex.resize(r.chart_vertex.size());
    std::iota(d.surface_vertex.begin(), d.surface_vertex.end(), 0u);
    std::vector<std::uint32_t> mesh_vertex;
    for (std::uint32_t v : r.chart_vertex) {
      d.points.push_back(dd.points[dd.surface_vertex[v]]);
      d.input_vertex.push_back(dd.input_vertex[dd.surface_vertex[v]]);
      mesh_vertex.push_back(disc.mesh_vertex[v]);
    }
    d.mesh_vertices = r.chart_vertex.size();
    std::vector<std::uint32_t> faces;
    for (std::uint32_t k : p) faces.push_back(region[k]);
    ChartDisc piece{Disc::make(std::move(d), "line_split"), std::move(mesh_vertex), 0, false};
    piece.slit_length = slit_length(f, faces, piece.disc.triangles());
    piece.opened = piece.slit_length > 0;
    out.pieces.push_back(ChartPiece{std::move(faces), std::move(piece), std::move(r.uv)});
  }
  return out;
}

}  // namespace cutfold::detail
