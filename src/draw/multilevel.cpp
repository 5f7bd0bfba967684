// disc_proxy and carry_drawing (the multilevel start of the optimizer).
//
// Glossary:
//   chosen[v]     the proxy vertex of disc vertex v, or kNone.
//   ring          the interior vertices chosen are at least ring + 1 edges
//                 apart (a vertex chosen blocks its ring-neighbourhood).
#include "cutfold/draw/multilevel.hpp"

#include "cutfold/draw/detail/rest_shapes.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <utility>

namespace cutfold {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<std::uint32_t, Kernel>;
using Tds = CGAL::Triangulation_data_structure_2<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_2<Kernel, Tds>;
using Plane = CGAL::Triangulation_2<Kernel, Tds>;  // the proxy's triangulation once flipped (no longer Delaunay)
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

using detail::Adjacency;

// The boundary positions the proxy keeps: all of them, or (`spaced`) the
// corners and, between two corners, every (ring + 1)-th vertex, so that
// the proxy's boundary is as fine as its interior.
std::vector<std::size_t> boundary_kept(const BoundaryPlacement& placement, std::size_t nb, int ring, bool spaced) {
  std::vector<std::size_t> kept;
  if (!spaced) {
    for (std::size_t i = 0; i < nb; ++i) kept.push_back(i);
    return kept;
  }
  const std::vector<int> side = square_sides(placement);
  const std::size_t step = static_cast<std::size_t>(ring) + 1;
  std::size_t since = 0;
  for (std::size_t i = 0; i < nb; ++i, ++since) {
    // Keep a corner; and a side's vertex `step` after the last kept, unless
    // the next corner is nearer than `step` (the gap before it would be a
    // crumb).
    if (side[i] < 0) {
      kept.push_back(i), since = 0;
      continue;
    }
    if (since < step) continue;
    std::size_t ahead = 1;
    while (ahead < step && side[(i + ahead) % nb] >= 0) ++ahead;
    if (ahead < step) continue;
    kept.push_back(i), since = 0;
  }
  return kept;
}

// The vertices chosen with blocking radius `ring`: the kept boundary
// vertices first, in the boundary's order, then, in index order, each
// interior vertex not within `ring` edges of one chosen before. Each chosen
// vertex marks its neighbourhood by a breadth-first search cut at depth
// `ring`. Stops once more than stop_after are chosen.
std::vector<std::uint32_t> choose(const Disc& disc, const Adjacency& a, const std::vector<std::size_t>& kept, int ring,
                                  std::size_t stop_after) {
  const std::size_t nV = disc.vertex_count();
  std::vector<int> depth(nV, -1);  // the search's depth when a vertex was reached
  std::vector<char> blocked(nV, 0);
  std::vector<std::uint32_t> chosen, queue, touched;
  auto block_around = [&](std::uint32_t v) {
    queue.assign(1, v);
    touched.assign(1, v);
    depth[v] = 0;
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::uint32_t u = queue[q];
      blocked[u] = 1;
      if (depth[u] == ring) continue;
      for (std::uint32_t i = a.start[u]; i < a.start[u + 1]; ++i) {
        const std::uint32_t w = a.nbr[i];
        if (depth[w] >= 0) continue;
        depth[w] = depth[u] + 1;
        queue.push_back(w);
        touched.push_back(w);
      }
    }
    for (std::uint32_t u : touched) depth[u] = -1;
  };
  for (std::uint32_t b : disc.boundary()) blocked[b] = 1;  // only the kept ones are chosen
  for (std::size_t i : kept) chosen.push_back(disc.boundary()[i]);
  for (std::size_t i : kept) block_around(disc.boundary()[i]);
  for (std::uint32_t v = 0; v < nV && chosen.size() <= stop_after; ++v) {
    if (blocked[v]) continue;
    chosen.push_back(v);
    block_around(v);
  }
  return chosen;
}
}  // namespace

struct DiscProxy::Triangulation {
  Plane plane;
};

namespace {
// The angle at c of the surface triangle (a, b, c).
double angle_at(const std::array<double, 3>& a, const std::array<double, 3>& b, const std::array<double, 3>& c) {
  const double u[3] = {a[0] - c[0], a[1] - c[1], a[2] - c[2]}, v[3] = {b[0] - c[0], b[1] - c[1], b[2] - c[2]};
  const double x[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  return std::atan2(std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]), u[0] * v[0] + u[1] * v[1] + u[2] * v[2]);
}

// Lawson's flips towards the surface's Delaunay criterion: an interior
// edge ab whose two opposite angles on the surface (triangles abc, abd of
// the chosen points) sum to more than pi is flipped to cd, when the
// quadrilateral acbd is strictly convex in the plane (exact orientations),
// so the triangulation stays one of the plane. The Delaunay triangulation
// in the drawing is shaped by the drawing's distortion; these flips shape
// it by the surface. At most `budget` flips.
std::size_t flip_towards_surface(Plane& plane, const std::vector<std::array<double, 3>>& point, std::size_t budget) {
  using VH = Plane::Vertex_handle;
  std::vector<std::pair<VH, VH>> queue;
  for (auto e = plane.finite_edges_begin(); e != plane.finite_edges_end(); ++e)
    queue.emplace_back(e->first->vertex(Plane::cw(e->second)), e->first->vertex(Plane::ccw(e->second)));
  // In an order of the vertices' own (the container's follows addresses
  // once copied): the flips, whose criterion is not a metric's, depend on it.
  auto key = [](const std::pair<VH, VH>& e) {
    return std::minmax(e.first->info(), e.second->info());
  };
  std::sort(queue.begin(), queue.end(), [&](const auto& x, const auto& y) { return key(x) > key(y); });
  std::size_t flips = 0;
  while (!queue.empty() && flips < budget) {
    const auto [a, b] = queue.back();
    queue.pop_back();
    Plane::Face_handle f;
    int i;
    if (!plane.is_edge(a, b, f, i)) continue;
    const Plane::Face_handle g = f->neighbor(i);
    if (plane.is_infinite(f) || plane.is_infinite(g)) continue;
    const VH c = f->vertex(i), d = g->vertex(g->index(f));
    const auto &pa = point[a->info()], &pb = point[b->info()];
    if (angle_at(pa, pb, point[c->info()]) + angle_at(pa, pb, point[d->info()]) <= M_PI + 1e-9) continue;
    if (CGAL::orientation(c->point(), d->point(), a->point()) == CGAL::orientation(c->point(), d->point(), b->point()) ||
        CGAL::orientation(c->point(), d->point(), a->point()) == CGAL::COLLINEAR ||
        CGAL::orientation(c->point(), d->point(), b->point()) == CGAL::COLLINEAR)
      continue;
    plane.flip(f, i);
    ++flips;
    // The four sides, in the same order whichever of the edge's faces f is.
    std::array<std::pair<VH, VH>, 4> sides{{{a, c}, {c, b}, {b, d}, {d, a}}};
    std::sort(sides.begin(), sides.end(), [&](const auto& x, const auto& y) { return key(x) > key(y); });
    for (const auto& e : sides) queue.push_back(e);
  }
  return flips;
}
}  // namespace

// The proxy's target size: MultilevelOptions::proxy_vertices, at most
// proxy_share of the disc's interior vertices.
std::size_t proxy_target(const Disc& disc, const MultilevelOptions& options) {
  const std::size_t interior = disc.vertex_count() - disc.boundary().size();
  const auto share = static_cast<std::size_t>(options.proxy_share * static_cast<double>(interior));
  return std::max<std::size_t>(1, options.proxy_share > 0 ? std::min(options.proxy_vertices, share) : options.proxy_vertices);
}

namespace {
// The proxy of the vertices `chosen` with blocking radius `ring`, `kept`
// the boundary positions among them (disc_proxy's steps 2 and on). A face
// of (almost) zero area on the surface, collinear chosen points, is one
// the rest shapes give their floor's tiny shape (detail::rest_shapes):
// the optimizer would press it to a point, its line search stopping short
// of that collapse at every step. Straight cuts through flat regions (a
// subdivided or CAD surface) make them. Such a proxy is refused.
ProxyAttempt proxy_at_ring(const Disc& disc, const BoundaryPlacement& placement, const Drawing& drawing, int ring,
                           std::vector<std::size_t> kept, std::vector<std::uint32_t> chosen) {
  ProxyAttempt out;
  const DiscData& dd = disc.data();
  const std::size_t nk = kept.size();

  auto tri = std::make_shared<DiscProxy::Triangulation>();
  // Inserted in Morton order (the Z-curve of their positions on a 2^16
  // grid), each located from the last one's face: the same triangulation
  // on every run (CGAL's range insertion shuffles with the process's shared
  // random state first).
  std::vector<Kernel::Point_2> points;
  points.reserve(chosen.size());
  for (std::uint32_t c : chosen) points.emplace_back(drawing.uv[c][0], drawing.uv[c][1]);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order(chosen.size());
  for (std::uint32_t c = 0; c < order.size(); ++c) {
    auto cell = [](double x) { return static_cast<std::uint64_t>(std::clamp(x, 0.0, 1.0) * 65535.0); };
    const std::uint64_t x = cell(points[c].x()), y = cell(points[c].y());
    std::uint64_t key = 0;
    for (int b = 0; b < 16; ++b) key |= ((x >> b) & 1) << (2 * b) | ((y >> b) & 1) << (2 * b + 1);
    order[c] = {key, c};
  }
  std::sort(order.begin(), order.end());
  Delaunay delaunay;
  Delaunay::Face_handle hint;
  for (const auto& [key, c] : order) {
    const Delaunay::Vertex_handle v = delaunay.insert(points[c], hint);
    v->info() = c;
    hint = v->face();
  }
  if (delaunay.number_of_vertices() != chosen.size()) {
    out.why = "two of its vertices are at one position in the drawing";
    return out;
  }

  tri->plane = delaunay;
  std::vector<std::array<double, 3>> point(chosen.size());
  for (std::uint32_t c = 0; c < chosen.size(); ++c) point[c] = dd.points[dd.surface_vertex[chosen[c]]];
  const std::size_t flips = flip_towards_surface(tri->plane, point, 50 * chosen.size());
  DiscData pd;
  pd.triangles.reserve(tri->plane.number_of_faces());
  for (auto f = tri->plane.finite_faces_begin(); f != tri->plane.finite_faces_end(); ++f)
    pd.triangles.push_back({f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info()});
  // The outer boundary must be the disc's loop: each boundary edge b_i ->
  // b_i+1 an edge of the triangulation with the outside on its right.
  std::vector<Plane::Vertex_handle> handle(chosen.size());
  for (auto v = tri->plane.finite_vertices_begin(); v != tri->plane.finite_vertices_end(); ++v)
    handle[v->info()] = v;
  std::size_t hull = 0;
  {
    auto c = tri->plane.incident_vertices(tri->plane.infinite_vertex()), done = c;
    do ++hull;
    while (++c != done);
  }
  bool loop = hull == nk;
  for (std::size_t i = 0; loop && i < nk; ++i) {
    Plane::Face_handle f;
    int k;
    // Proxy vertex i is the i-th kept boundary vertex (chosen first, in order).
    if (!tri->plane.is_edge(handle[i], handle[(i + 1) % nk], f, k)) loop = false;
  }
  if (!loop) {
    out.why = "its triangulation's outer boundary is not the disc's boundary";
    return out;
  }
  pd.boundary.resize(nk);
  for (std::uint32_t i = 0; i < nk; ++i) pd.boundary[i] = i;
  BoundaryPlacement pp;
  pp.shape = placement.shape;
  for (std::size_t i = 0; i < nk; ++i) {
    pp.uv.push_back(placement.uv[kept[i]]);
    for (int c = 0; c < 4; ++c)
      if (kept[i] == placement.corners[c]) pp.corners[c] = i;
  }
  pd.surface_vertex.resize(chosen.size());
  pd.points.resize(chosen.size());
  for (std::uint32_t c = 0; c < chosen.size(); ++c) pd.surface_vertex[c] = c;
  pd.points = std::move(point);
  pd.input_vertex.assign(chosen.size(), -1);
  pd.mesh_vertices = chosen.size();
  Disc proxy = Disc::make(std::move(pd), "disc_proxy");
  if (const detail::RestShapes rs = detail::rest_shapes(proxy, pp); !rs.valid || rs.floored > 0) {
    out.why = "a face of its triangulation is degenerate on the surface (collinear chosen points)";
    out.degenerate_face = true;
    return out;
  }
  out.proxy.push_back(DiscProxy{std::move(proxy), std::move(pp), std::move(chosen), std::move(kept), ring, flips,
                                std::move(tri)});
  return out;
}
}  // namespace

ProxyAttempt disc_proxy(const Disc& disc, const BoundaryPlacement& placement, const Drawing& drawing,
                        const MultilevelOptions& options, bool spaced_boundary) {
  const std::size_t nb = disc.boundary().size();
  spaced_boundary = spaced_boundary && placement.shape == BoundaryShape::Square;
  const Adjacency a = detail::vertex_adjacency(disc);
  // The smallest ring whose choice is within half again the target.
  const std::size_t target = proxy_target(disc, options), most = target + target / 2;
  std::vector<std::size_t> kept;
  std::vector<std::uint32_t> chosen;
  int ring = 1;
  for (;; ++ring) {
    kept = boundary_kept(placement, nb, ring, spaced_boundary);
    chosen = choose(disc, a, kept, ring, kept.size() + most);
    if (chosen.size() <= kept.size() + most || ring == 64) break;
  }
  // A proxy with a face degenerate on the surface: the next two rings
  // choose other points.
  ProxyAttempt attempt = proxy_at_ring(disc, placement, drawing, ring, std::move(kept), std::move(chosen));
  for (int more = 1; more < 3 && attempt.degenerate_face; ++more) {
    kept = boundary_kept(placement, nb, ring + more, spaced_boundary);
    chosen = choose(disc, a, kept, ring + more, kept.size() + most);
    attempt = proxy_at_ring(disc, placement, drawing, ring + more, std::move(kept), std::move(chosen));
  }
  return attempt;
}

std::vector<std::array<double, 2>> carry_drawing(const Disc& disc, const BoundaryPlacement& placement,
                                                 const Drawing& drawing, const DiscProxy& proxy,
                                                 const std::vector<std::array<double, 2>>& proxy_uv) {
  const std::size_t nV = disc.vertex_count();
  std::vector<std::array<double, 2>> uv(nV);
  std::vector<std::uint32_t> chosen(nV, kNone);
  for (std::uint32_t c = 0; c < proxy.disc_vertex.size(); ++c) chosen[proxy.disc_vertex[c]] = c;
  // The boundary between two kept positions (on one side of the square):
  // along the side, in proportion to the drawing's coordinate there; the
  // side's fixed coordinate is the kept ends' own, exactly.
  const auto& B = disc.boundary();
  const std::size_t nb = B.size(), nk = proxy.kept.size();
  if (nk < nb) {
    const std::vector<int> side = square_sides(placement);
    for (std::size_t i = 0; i < nk; ++i) {
      const std::size_t from = proxy.kept[i], to = proxy.kept[(i + 1) % nk];
      const auto& g0 = proxy_uv[i];
      const auto& g1 = proxy_uv[(i + 1) % nk];
      for (std::size_t j = (from + 1) % nb; j != to; j = (j + 1) % nb) {
        const int axis = side[j] % 2 == 0 ? 0 : 1;  // the coordinate that varies along the side
        const double s0 = drawing.uv[B[from]][axis], s1 = drawing.uv[B[to]][axis];
        const double t = (drawing.uv[B[j]][axis] - s0) / (s1 - s0);
        uv[B[j]] = {g0[0] + t * (g1[0] - g0[0]), g0[1] + t * (g1[1] - g0[1])};
        chosen[B[j]] = kNone - 1;  // placed
      }
    }
  }
  const Plane& dt = proxy.triangulation->plane;
  Plane::Face_handle hint;
  for (std::uint32_t v = 0; v < nV; ++v) {
    if (chosen[v] == kNone - 1) continue;  // a boundary vertex placed along its side
    if (chosen[v] != kNone) {
      uv[v] = proxy_uv[chosen[v]];
      continue;
    }
    const Kernel::Point_2 p(drawing.uv[v][0], drawing.uv[v][1]);
    Plane::Locate_type lt;
    int li;
    Plane::Face_handle f = dt.locate(p, lt, li, hint);
    if (dt.is_infinite(f)) f = f->neighbor(f->index(dt.infinite_vertex()));  // outside in doubles: the nearest side's triangle
    hint = f;
    // Barycentric coordinates in the drawing, clamped into the triangle.
    double l[3];
    const auto& a = f->vertex(0)->point();
    const auto& b = f->vertex(1)->point();
    const auto& c = f->vertex(2)->point();
    const double area = (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
    l[0] = ((b.x() - p.x()) * (c.y() - p.y()) - (b.y() - p.y()) * (c.x() - p.x())) / area;
    l[1] = ((c.x() - p.x()) * (a.y() - p.y()) - (c.y() - p.y()) * (a.x() - p.x())) / area;
    l[2] = ((a.x() - p.x()) * (b.y() - p.y()) - (a.y() - p.y()) * (b.x() - p.x())) / area;
    double sum = 0;
    for (double& x : l) sum += (x = std::max(0.0, x));
    std::array<double, 2> q{0, 0};
    for (int k = 0; k < 3; ++k) {
      const auto& at = proxy_uv[f->vertex(k)->info()];
      q[0] += l[k] / sum * at[0];
      q[1] += l[k] / sum * at[1];
    }
    uv[v] = q;
  }
  return uv;
}

}  // namespace cutfold
