// The charts' common ground (chart_disc.hpp): the mesh's face tables, a
// region's disc, a chart's drawing.
#include "chart_disc.hpp"

#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <numeric>
#include <set>
#include <unordered_map>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/core/union_find.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/draw_disc.hpp"
#include "cutfold/draw/optimize.hpp"
#include "cutfold/error.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold::detail {

Faces faces_of(const SurfaceMesh& m) {
  Faces f;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    f.points.push_back({p.x(), p.y(), p.z()});
  }
  const std::size_t nF = m.number_of_faces();
  f.tri.resize(nF), f.across.resize(nF), f.normal.resize(nF), f.centroid.resize(nF), f.area.resize(nF);
  for (auto face : m.faces()) {
    const std::size_t i = face.idx();
    SurfaceMesh::Halfedge_index hs[3];
    int k = 0;
    for (auto h : CGAL::halfedges_around_face(m.halfedge(face), m)) {
      hs[k] = h;
      f.tri[i][k++] = static_cast<std::uint32_t>(m.target(h).idx());
    }
    for (k = 0; k < 3; ++k) {
      const auto opp = m.opposite(hs[(k + 1) % 3]);
      f.across[i][k] = m.is_border(opp) ? kNone : static_cast<std::uint32_t>(m.face(opp).idx());
    }
    const Vec3 &a = f.points[f.tri[i][0]], &b = f.points[f.tri[i][1]], &c = f.points[f.tri[i][2]];
    const Vec3 e1 = sub(b, a), e2 = sub(c, a);
    Vec3 n{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    const double len = norm(n);
    f.area[i] = len / 2;
    f.total_area += f.area[i];
    f.normal[i] = len > 0 ? Vec3{n[0] / len, n[1] / len, n[2] / len} : Vec3{0, 0, 0};
    f.centroid[i] = {(a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3};
  }
  return f;
}


// The region as a disc of its own vertices, when it is one (disc_problem).
std::optional<ChartDisc> embedded_disc(const Faces& f, const std::vector<std::uint32_t>& region,
                                       const std::vector<std::uint32_t>& input_vertex) {
  std::vector<std::uint32_t> verts;
  for (std::uint32_t t : region)
    for (std::uint32_t v : f.tri[t]) verts.push_back(v);
  std::sort(verts.begin(), verts.end());
  verts.erase(std::unique(verts.begin(), verts.end()), verts.end());
  DiscData d;
  for (std::uint32_t t : region) {
    std::array<std::uint32_t, 3> lt{};
    for (int k = 0; k < 3; ++k)
      lt[k] = static_cast<std::uint32_t>(std::lower_bound(verts.begin(), verts.end(), f.tri[t][k]) - verts.begin());
    d.triangles.push_back(lt);
  }
  std::vector<std::uint32_t> loop;
  if (!disc_problem(d.triangles, verts.size(), &loop).empty()) return std::nullopt;
  d.boundary = std::move(loop);
  d.surface_vertex.resize(verts.size());
  std::iota(d.surface_vertex.begin(), d.surface_vertex.end(), 0u);
  for (std::uint32_t v : verts) {
    d.points.push_back(f.points[v]);
    d.input_vertex.push_back(input_vertex[v]);
  }
  d.mesh_vertices = verts.size();
  return ChartDisc{Disc::make(std::move(d), "make_atlas"), std::move(verts), 0, false};
}

// A region that is not a disc on the surface (several boundary loops,
// handles, or faces meeting at a vertex only), opened into one the way the
// whole surface is: its own surface (a vertex per fan of region faces
// round it, so a pinch becomes two vertices), short_loops_cut on it (the
// boundary loops joined by shortest paths, each handle cut by a short
// loop: proofs/cut_is_a_disc.md), open_along_cut.
// genus_only_zero: nothing (nullopt) for a region with handles.
std::optional<ChartDisc> opened_disc(const Faces& f, const std::vector<std::uint32_t>& region,
                                     const std::vector<std::uint32_t>& input_vertex, bool genus_only_zero) {
  std::unordered_map<std::uint32_t, std::uint32_t> pos;
  for (std::size_t k = 0; k < region.size(); ++k) pos[region[k]] = static_cast<std::uint32_t>(k);
  // Corners glued across the region's own edges: one class per fan.
  UnionFind corners(3 * region.size());
  for (std::size_t k = 0; k < region.size(); ++k) {
    const auto& t = f.tri[region[k]];
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t nb = f.across[region[k]][e];
      const auto it = nb == kNone ? pos.end() : pos.find(nb);
      if (it == pos.end()) continue;
      const auto& u = f.tri[nb];
      for (int end = 0; end < 2; ++end) {
        const std::uint32_t v = t[(e + end) % 3];
        corners.unite(static_cast<std::uint32_t>(3 * k + (e + end) % 3), 3 * it->second + corner_of(u, v));
      }
    }
  }
  if (genus_only_zero) {
    // The region's surface's Euler characteristic and boundary loops from
    // the fans alone (a vertex per corner class, each boundary edge from
    // its first corner's class to its second's), before the surface is
    // built: a closed region, or one with handles, is refused at once
    // (refined_elephant.off: the whole surface's was built and refused in
    // 73 ms).
    std::unordered_map<std::uint32_t, std::uint32_t> vertex_of_class;
    std::size_t boundary_edges = 0;
    std::vector<std::pair<std::uint32_t, std::uint32_t>> boundary;  // class -> class
    for (std::size_t k = 0; k < region.size(); ++k)
      for (int e = 0; e < 3; ++e) {
        vertex_of_class.emplace(corners.find(static_cast<std::uint32_t>(3 * k + e)), 0);
        const std::uint32_t nb = f.across[region[k]][e];
        if (nb != kNone && pos.count(nb)) continue;
        ++boundary_edges;
        boundary.push_back({corners.find(static_cast<std::uint32_t>(3 * k + e)),
                            corners.find(static_cast<std::uint32_t>(3 * k + (e + 1) % 3))});
      }
    // Loops: the boundary edges joined where one ends at a class another starts at.
    std::uint32_t id = 0;
    for (auto& [c, v] : vertex_of_class) v = id++;
    UnionFind joined(static_cast<std::uint32_t>(vertex_of_class.size()));
    for (const auto& [a, b] : boundary) joined.unite(vertex_of_class[a], vertex_of_class[b]);
    std::set<std::uint32_t> loop_roots;
    for (const auto& [a, b] : boundary) loop_roots.insert(joined.find(vertex_of_class[a]));
    const std::size_t loops = loop_roots.size();
    const long faces = static_cast<long>(region.size());
    const long edges = (3 * faces + static_cast<long>(boundary_edges)) / 2;
    const long euler = static_cast<long>(vertex_of_class.size()) - edges + faces;
    // A closed region (the whole of a closed surface) is bisected instead:
    // one slit in a sphere stretches any drawing.
    if (loops == 0 || 2 - euler - static_cast<long>(loops) != 0) return std::nullopt;
  }
  PolygonSoup soup;
  soup.source = "atlas region";
  std::unordered_map<std::uint32_t, std::uint32_t> point_of_class;
  std::vector<std::uint32_t> point_vertex;  // soup point -> mesh vertex
  for (std::size_t k = 0; k < region.size(); ++k) {
    for (int j = 0; j < 3; ++j) {
      const std::uint32_t c = corners.find(static_cast<std::uint32_t>(3 * k + j));
      auto [it, fresh] = point_of_class.emplace(c, static_cast<std::uint32_t>(soup.points.size()));
      if (fresh) {
        soup.points.push_back(f.points[f.tri[region[k]][j]]);
        point_vertex.push_back(f.tri[region[k]][j]);
      }
      soup.indices.push_back(it->second);
    }
    soup.offsets.push_back(static_cast<std::uint32_t>(soup.indices.size()));
    soup.polygon_line.push_back(-1);
  }
  const ConnectedMesh cm = ConnectedMesh::from(build_surface(soup));
  const CutGraph cut = short_loops_cut(cm);
  const Disc opened = open_along_cut(cm, cut);
  const auto& od = opened.data();
  DiscData d;
  d.triangles.resize(region.size());
  d.boundary = od.boundary;
  std::vector<std::uint32_t> mesh_vertex(opened.vertex_count());
  for (std::size_t v = 0; v < mesh_vertex.size(); ++v) {
    mesh_vertex[v] = point_vertex[cm.surface().input_vertex()[od.surface_vertex[v]]];
    d.points.push_back(f.points[mesh_vertex[v]]);
    d.input_vertex.push_back(input_vertex[mesh_vertex[v]]);
  }
  // Each triangle in its region face's corner order (the region surface's
  // halfedges may start a face at another corner).
  for (std::size_t i = 0; i < od.triangles.size(); ++i) {
    const std::uint32_t k = cm.surface().input_face()[i];
    const auto& t = od.triangles[i];
    int r = 0;
    while (r < 3 && mesh_vertex[t[r]] != f.tri[region[k]][0]) ++r;
    if (r == 3) throw InternalError("make_atlas: an opened region's face lost its corners");
    d.triangles[k] = {t[r], t[(r + 1) % 3], t[(r + 2) % 3]};
  }
  d.surface_vertex.resize(mesh_vertex.size());
  std::iota(d.surface_vertex.begin(), d.surface_vertex.end(), 0u);
  d.mesh_vertices = mesh_vertex.size();
  ChartDisc c{Disc::make(std::move(d), "make_atlas"), std::move(mesh_vertex), 0, true};
  c.slit_length = slit_length(f, region, c.disc.triangles());
  return std::optional<ChartDisc>(std::move(c));
}



double slit_length(const Faces& f, const std::vector<std::uint32_t>& region,
                   const std::vector<std::array<std::uint32_t, 3>>& tris) {
  std::unordered_map<std::uint32_t, std::uint32_t> pos;
  for (std::size_t k = 0; k < region.size(); ++k) pos[region[k]] = static_cast<std::uint32_t>(k);
  double length = 0;
  for (std::size_t k = 0; k < region.size(); ++k)
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t nb = f.across[region[k]][e];
      const auto it = nb == kNone ? pos.end() : pos.find(nb);
      if (it == pos.end() || it->second < k) continue;
      const std::uint32_t a = f.tri[region[k]][e], b = f.tri[region[k]][(e + 1) % 3];
      const auto& u = f.tri[nb];
      const int ja = corner_of(u, a), jb = corner_of(u, b);
      if (tris[k][e] != tris[it->second][ja] || tris[k][(e + 1) % 3] != tris[it->second][jb])
        length += norm(sub(f.points[a], f.points[b]));
    }
  return length;
}

namespace {

// The clearance asked of a chart's free boundary, as a share of its
// drawing's box diagonal (chart_disc.hpp, boundary_clear).
constexpr double kClearance = 1e-5;

// The distance between segments ab and cd, which do not cross (doubles).
double segment_distance(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c,
                        const std::array<double, 2>& d) {
  auto to_segment = [](const std::array<double, 2>& p, const std::array<double, 2>& u, const std::array<double, 2>& w) {
    const double dx = w[0] - u[0], dy = w[1] - u[1], l = dx * dx + dy * dy;
    const double t = l > 0 ? std::clamp(((p[0] - u[0]) * dx + (p[1] - u[1]) * dy) / l, 0.0, 1.0) : 0.0;
    return std::hypot(p[0] - u[0] - t * dx, p[1] - u[1] - t * dy);
  };
  return std::min({to_segment(a, c, d), to_segment(b, c, d), to_segment(c, a, b), to_segment(d, a, b)});
}

}  // namespace

bool boundary_clear(const Disc& disc, const std::vector<std::array<double, 2>>& uv) {
  const auto& loop = disc.boundary();
  const std::size_t n = loop.size();
  if (n < 4) return true;
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (const auto& p : uv)
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double clearance = kClearance * std::hypot(hi[0] - lo[0], hi[1] - lo[1]);
  // Arc length along the loop up to each edge (edge i runs loop[i] -> loop[i + 1]).
  std::vector<double> arc(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto &a = uv[loop[i]], &b = uv[loop[(i + 1) % n]];
    arc[i + 1] = arc[i] + std::hypot(b[0] - a[0], b[1] - a[1]);
  }
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  std::vector<Box> boxes;
  boxes.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto &a = uv[loop[i]], &b = uv[loop[(i + 1) % n]];
    double bl[2] = {std::min(a[0], b[0]) - clearance, std::min(a[1], b[1]) - clearance};
    double bh[2] = {std::max(a[0], b[0]) + clearance, std::max(a[1], b[1]) + clearance};
    boxes.emplace_back(bl, bh, i);
  }
  bool clear = true;
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const Box& x, const Box& y) {
        if (!clear) return;
        const std::size_t i = std::min(x.info(), y.info()), j = std::max(x.info(), y.info());
        if (j == i + 1 || (i == 0 && j == n - 1)) return;  // adjacent: they share a vertex
        // The boundary between them, the shorter way round: where it is
        // short, the edges are near by the surface's own detail.
        const double between = std::min(arc[j] - arc[i + 1], arc[n] - arc[j + 1] + arc[i]);
        if (between <= 4 * clearance) return;
        const std::size_t ni = (i + 1) % n, nj = (j + 1) % n;
        if (segment_distance(uv[loop[i]], uv[loop[ni]], uv[loop[j]], uv[loop[nj]]) < clearance) clear = false;
      },
      std::ptrdiff_t(1), CGAL::Box_intersection_d::CLOSED);
  return clear;
}

namespace {

// draw_disc onto the placement, every drawing judged by certify_drawing
// without a placement (faces positive, boundary simple): the chart's
// drawing, certified only when that holds in doubles.
ChartDrawing drawn_chart(const Disc& disc, const BoundaryPlacement& placement, const DrawOptions& o) {
  ChartDrawing c;
  const DrawingJudge judge = [&disc](const Drawing& d) {
    const Certificate cert = certify_drawing(disc, d, nullptr);
    return DrawVerdict{cert.bijective && boundary_clear(disc, d.uv), cert.flipped, cert.zero_area};
  };
  DrawResult r = draw_disc(disc, placement, o, judge);
  if (!r.verdict.bijective || !r.drawing.exact_uv.empty()) return c;
  c.certified = true;
  c.uv = std::move(r.drawing.uv);
  c.iterations = r.optimization.iterations;
  const QualityReport q = measure_quality(disc, c.uv);
  c.l2 = q.l2_stretch, c.linf = q.linf_stretch;
  return c;
}

}  // namespace

ChartDrawing draw_chart(const Disc& disc) {
  DrawOptions o;
  o.method = DrawingMethod::Optimized;
  o.optimize.free_boundary = true;
  o.threads = 1;
  o.optimize.threads = 1;
  return drawn_chart(disc, place_boundary(disc, BoundaryShape::Circle), o);
}

ChartDrawing round_chart(const Disc& disc) {
  // The boundary at equal angles (by arc length a sliver's short edge would
  // get next to none: a needle again), a regular polygon: strictly convex.
  BoundaryPlacement circle;
  circle.shape = BoundaryShape::Circle;
  const std::size_t nb = disc.boundary().size();
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < nb; ++i) {
    const double t = 2 * pi * static_cast<double>(i) / static_cast<double>(nb);
    circle.uv.push_back({0.5 + 0.5 * std::cos(t), 0.5 + 0.5 * std::sin(t)});
  }
  DrawOptions o;
  o.method = DrawingMethod::Tutte;
  o.threads = 1;
  return drawn_chart(disc, circle, o);
}

double area_of(const Faces& f, const std::vector<std::uint32_t>& faces) {
  double a = 0;
  for (std::uint32_t t : faces) a += f.area[t];
  return a;
}


ChartDrawing redraw_chart(const Disc& disc, std::vector<std::array<double, 2>> start) {
  ChartDrawing c;
  const BoundaryPlacement circle = place_boundary(disc, BoundaryShape::Circle);
  // The start at the placement's area (the rest shapes' scale): a uniform
  // scale, judged again below like every iterate.
  auto polygon_area = [](const std::vector<std::array<double, 2>>& p) {
    double a = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto &u = p[i], &w = p[(i + 1) % p.size()];
      a += u[0] * w[1] - u[1] * w[0];
    }
    return a / 2;
  };
  std::vector<std::array<double, 2>> loop;
  for (std::uint32_t v : disc.boundary()) loop.push_back(start[v]);
  const double now = polygon_area(loop), want = polygon_area(circle.uv);
  if (!(now > 0) || !(want > 0)) return c;
  const double k = std::sqrt(want / now);
  for (auto& p : start) p = {p[0] * k, p[1] * k};
  const AcceptDrawing accept = [&disc](const Drawing& d) {
    return certify_drawing(disc, d, nullptr).bijective && boundary_clear(disc, d.uv);
  };
  Drawing d;
  d.uv = std::move(start);
  d.method = "restricted";
  if (!accept(d)) return c;
  OptimizeOptions o;
  o.free_boundary = true;
  o.threads = 1;
  const OptimizeResult r = optimize_drawing(disc, circle, d, o, accept);
  c.certified = true;
  c.uv = r.drawing.uv;
  c.iterations = r.iterations;
  const QualityReport q = measure_quality(disc, c.uv);
  c.l2 = q.l2_stretch, c.linf = q.linf_stretch;
  return c;
}

}  // namespace cutfold::detail
