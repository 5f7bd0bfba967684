// Patchifying: the control net through exact point location, the patch
// surfaces, their distance to the object, and the files of a patch run.
//
// Glossary:
//   n         control points per side; net point (i, j) at index j n + i,
//             grid position (i / (n - 1), j / (n - 1))
//   (s, t)    the patch's parameters, s along i, t along j
//   twin      the boundary edge of the disc that is the other side of the
//             same cut edge (same surface vertices, opposite direction)
#include "cutfold/patch/patch.hpp"

#include "cutfold/io/viewer.hpp"

#include <CGAL/Random.h>
#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Orthogonal_k_neighbor_search.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Search_traits_3.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <tuple>

#include "cutfold/error.hpp"
#include "cutfold/io/write_texture.hpp"
#include "cutfold/quality/quality.hpp"
#include "cutfold/render/image.hpp"
#include "cutfold/render/render.hpp"

namespace cutfold {
namespace {

using Vec3 = std::array<double, 3>;
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalMesh = CGAL::Surface_mesh<K::Point_3>;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Vec3 lerp(const Vec3& a, const Vec3& b, double t) {
  return {a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]), a[2] + t * (b[2] - a[2])};
}
double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

double triangle_area(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 e1{b[0] - a[0], b[1] - a[1], b[2] - a[2]}, e2{c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  return 0.5 * std::sqrt(std::pow(e1[1] * e2[2] - e1[2] * e2[1], 2) + std::pow(e1[2] * e2[0] - e1[0] * e2[2], 2) +
                         std::pow(e1[0] * e2[1] - e1[1] * e2[0], 2));
}

// de Casteljau on the points in place (they are overwritten).
Vec3 de_casteljau(std::vector<Vec3>& p, double t) {
  for (std::size_t r = p.size(); r-- > 1;)
    for (std::size_t k = 0; k < r; ++k) p[k] = lerp(p[k], p[k + 1], t);
  return p[0];
}

// The four non-zero cubic B-spline basis values at x of the clamped
// uniform knot vector for n control points (0 four times, (k - 3) / (n - 3)
// for k = 4 .. n - 1, 1 four times), and the first of the four control
// points they weigh (Cox-de Boor).
int cubic_basis(int n, double x, double w[4]) {
  const int spans = n - 3;
  auto knot = [&](int k) { return std::clamp(static_cast<double>(k - 3) / spans, 0.0, 1.0); };
  int span = std::clamp(static_cast<int>(std::floor(x * spans)), 0, spans - 1) + 3;  // t_span <= x < t_span+1
  double left[4], right[4];
  w[0] = 1;
  for (int j = 1; j <= 3; ++j) {
    left[j] = x - knot(span + 1 - j);
    right[j] = knot(span + j) - x;
    double saved = 0;
    for (int r = 0; r < j; ++r) {
      const double den = right[r + 1] + left[j - r];
      const double tmp = den != 0 ? w[r] / den : 0;
      w[r] = saved + right[r + 1] * tmp;
      saved = left[j - r] * tmp;
    }
    w[j] = saved;
  }
  return span - 3;
}

CgalMesh cgal_mesh(const std::vector<Vec3>& points, const std::vector<std::array<std::uint32_t, 3>>& faces) {
  CgalMesh m;
  for (const auto& p : points) m.add_vertex(K::Point_3(p[0], p[1], p[2]));
  using V = CgalMesh::Vertex_index;
  // Both callers give an oriented manifold (the disc, the sample grid).
  for (const auto& f : faces) m.add_face(V(f[0]), V(f[1]), V(f[2]));
  return m;
}

std::vector<Vec3> surface_points_of_disc(const Disc& disc) {
  const auto& d = disc.data();
  std::vector<Vec3> p(disc.vertex_count());
  for (std::size_t v = 0; v < p.size(); ++v) p[v] = d.points[d.surface_vertex[v]];
  return p;
}

}  // namespace

const char* patch_surface_name(PatchSurface s) {
  switch (s) {
    case PatchSurface::BSpline: return "bspline";
    case PatchSurface::Interpolating: return "interpolating";
    case PatchSurface::Bezier: return "bezier";
  }
  return "bspline";
}

ControlNet control_net(const UnfoldResult& unfolded, int n) {
  if (!unfolded.certificate.bijective) throw NotCertified("control_net: the map is not certified");
  if (n < 4) throw Unsupported("control_net: a grid of " + std::to_string(n) + " is below 4 points per side");
  const auto t0 = std::chrono::steady_clock::now();
  PointLocator loc(unfolded.disc, unfolded.drawing);
  ControlNet net;
  net.n = n;
  const std::size_t count = static_cast<std::size_t>(n) * n;
  net.points.resize(count);
  net.face.resize(count);
  net.zeros.resize(count);
  net.bary.resize(count);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      mpq_class u(i, n - 1), v(j, n - 1);
      u.canonicalize();
      v.canonicalize();
      const FaceLocation f = loc.locate(u, v);
      const std::size_t at = static_cast<std::size_t>(j) * n + i;
      // On the square's boundary the point lies on the cut (proofs/point_location.md §4).
      net.points[at] = surface_point(unfolded.disc, f.face, f.bary);
      for (int k = 0; k < 3; ++k) net.bary[at][k] = f.bary[k].get_d();
      net.face[at] = f.face;
      net.zeros[at] = static_cast<std::uint8_t>(f.zeros());
    }
  net.locate = loc.stats();
  net.locate_ms = ms_since(t0);
  return net;
}

std::array<double, 3> patch_point(const std::vector<std::array<double, 3>>& net, int n, PatchSurface surface,
                                  double s, double t) {
  if (surface == PatchSurface::Bezier) {
    std::vector<Vec3> column(n), row(n);
    for (int j = 0; j < n; ++j) {
      std::copy(net.begin() + static_cast<std::ptrdiff_t>(j) * n, net.begin() + static_cast<std::ptrdiff_t>(j + 1) * n,
                row.begin());
      column[j] = de_casteljau(row, s);
    }
    return de_casteljau(column, t);
  }
  if (surface == PatchSurface::Interpolating) {
    // Catmull-Rom in both directions: cell (i, j) of the grid, local
    // parameters (a, b) in [0, 1], weights over net points i - 1 .. i + 2;
    // beyond the net, points are extrapolated linearly (P_-1 = 2 P_0 - P_1),
    // so the surface passes through every net point with C1 continuity.
    auto cell = [&](double x, double& local) {
      const double g = x * (n - 1);
      const int c = std::clamp(static_cast<int>(std::floor(g)), 0, n - 2);
      local = g - c;
      return c;
    };
    auto weights = [](double u, double w[4]) {
      const double u2 = u * u, u3 = u2 * u;
      w[0] = (-u3 + 2 * u2 - u) / 2;
      w[1] = (3 * u3 - 5 * u2 + 2) / 2;
      w[2] = (-3 * u3 + 4 * u2 + u) / 2;
      w[3] = (u3 - u2) / 2;
    };
    std::function<Vec3(int, int)> at = [&](int i, int j) -> Vec3 {
      if (i < 0) return lerp(at(1, j), at(0, j), 2.0);
      if (i > n - 1) return lerp(at(n - 2, j), at(n - 1, j), 2.0);
      if (j < 0) return lerp(at(i, 1), at(i, 0), 2.0);
      if (j > n - 1) return lerp(at(i, n - 2), at(i, n - 1), 2.0);
      return net[static_cast<std::size_t>(j) * n + i];
    };
    double a, b, wa[4], wb[4];
    const int ci = cell(s, a), cj = cell(t, b);
    weights(a, wa);
    weights(b, wb);
    Vec3 p{0, 0, 0};
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const Vec3 c = at(ci - 1 + x, cj - 1 + y);
        for (int k = 0; k < 3; ++k) p[k] += wa[x] * wb[y] * c[k];
      }
    return p;
  }
  double ws[4], wt[4];
  const int i0 = cubic_basis(n, s, ws), j0 = cubic_basis(n, t, wt);
  Vec3 p{0, 0, 0};
  for (int b = 0; b < 4; ++b)
    for (int a = 0; a < 4; ++a) {
      const Vec3& c = net[static_cast<std::size_t>(j0 + b) * n + (i0 + a)];
      for (int k = 0; k < 3; ++k) p[k] += ws[a] * wt[b] * c[k];
    }
  return p;
}

Tessellation tessellate(const std::vector<std::array<double, 3>>& net, int n, PatchSurface surface, int R) {
  Tessellation out;
  out.resolution = R;
  out.points.resize(static_cast<std::size_t>(R) * R);
  if (surface == PatchSurface::Bezier) {
    // Reduce every row once per s, then each column per t.
    std::vector<Vec3> row(n), column(n), work(n);
    for (int a = 0; a < R; ++a) {
      const double s = static_cast<double>(a) / (R - 1);
      for (int j = 0; j < n; ++j) {
        std::copy(net.begin() + static_cast<std::ptrdiff_t>(j) * n,
                  net.begin() + static_cast<std::ptrdiff_t>(j + 1) * n, row.begin());
        column[j] = de_casteljau(row, s);
      }
      for (int b = 0; b < R; ++b) {
        work = column;
        out.points[static_cast<std::size_t>(b) * R + a] = de_casteljau(work, static_cast<double>(b) / (R - 1));
      }
    }
  } else {
    for (int b = 0; b < R; ++b)
      for (int a = 0; a < R; ++a)
        out.points[static_cast<std::size_t>(b) * R + a] =
            patch_point(net, n, surface, static_cast<double>(a) / (R - 1), static_cast<double>(b) / (R - 1));
  }
  for (int b = 0; b + 1 < R; ++b)
    for (int a = 0; a + 1 < R; ++a) {
      const auto v = static_cast<std::uint32_t>(b * R + a);
      const auto r = static_cast<std::uint32_t>(R);
      out.faces.push_back({v, v + 1, v + r + 1});
      out.faces.push_back({v, v + r + 1, v + r});
    }
  out.normals.assign(out.points.size(), Vec3{0, 0, 0});
  for (const auto& f : out.faces) {
    const Vec3 &p0 = out.points[f[0]], &p1 = out.points[f[1]], &p2 = out.points[f[2]];
    const Vec3 e1{p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]}, e2{p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
    const Vec3 c{e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
    for (auto v : f)
      for (int k = 0; k < 3; ++k) out.normals[v][k] += c[k];  // |c| = twice the area: area weights
  }
  for (auto& nrm : out.normals) {
    const double l = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    if (l > 0)
      for (auto& x : nrm) x /= l;
  }
  return out;
}

// Where each direction of the Hausdorff distance is worst, and why: the
// point, its place in the square, the texture density there, and whether
// it is at the cut, compressed, or detail the grid is too coarse for.
void diagnose_worst(PatchReport& r, const UnfoldResult& u, const ControlNet& net, const Tessellation& tess,
                    const std::vector<Vec3>& sp, const CgalMesh& original, const CgalMesh& patch, double diag) {
  const auto& d = u.disc.data();
  const int n = net.n;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<CgalMesh>>>;
  const auto& uv = u.drawing.uv;
  const std::vector<double> ratio = face_area_ratios(u.disc, uv);  // texture density per disc face
  auto finish = [&](PatchReport::Worst& w) {
    const double e = std::min({w.square[0], 1 - w.square[0], w.square[1], 1 - w.square[1]});
    w.boundary_cells = std::max(e, 0.0) * (n - 1);
    w.cause = w.boundary_cells <= 1 ? "cut" : w.density < 0.25 ? "compressed" : "detail";
  };
  // The point farthest from `to`'s triangles, and its distance over the diagonal.
  auto farthest = [&](const std::vector<Vec3>& points, const CgalMesh& to) {
    Tree tree(faces(to).first, faces(to).second, to);
    tree.accelerate_distance_queries();
    std::pair<double, std::size_t> worst{0.0, 0};
    for (std::size_t i = 0; i < points.size(); ++i) {
      const Vec3& p = points[i];
      const double e = std::sqrt(tree.squared_distance(K::Point_3(p[0], p[1], p[2])));
      if (e > worst.first) worst = {e, i};  // the first of equals (a cut vertex's copies tie)
    }
    worst.first /= diag;
    return worst;
  };

  // Surface -> patch: the density around a disc vertex is its faces'
  // ratios weighted by their surface areas.
  std::size_t v;
  std::tie(r.worst_surface.distance, v) = farthest(sp, patch);
  double weighted = 0, weight = 0;
  for (std::size_t f = 0; f < d.triangles.size(); ++f) {
    const auto& t = d.triangles[f];
    if (t[0] != v && t[1] != v && t[2] != v) continue;
    const double a = triangle_area(sp[t[0]], sp[t[1]], sp[t[2]]);
    if (a > 0) weighted += ratio[f] * a, weight += a;
  }
  r.worst_surface.point = sp[v];
  r.worst_surface.square = uv[v];
  r.worst_surface.density = weight > 0 ? weighted / weight : 0;
  finish(r.worst_surface);

  // Patch -> surface: the map under (s, t), sampled at the nearest
  // control point's face.
  const int R = tess.resolution;
  std::size_t q;
  std::tie(r.worst_patch.distance, q) = farthest(tess.points, original);
  r.worst_patch.point = tess.points[q];
  const double s = static_cast<double>(q % R) / (R - 1), t = static_cast<double>(q / R) / (R - 1);
  r.worst_patch.square = {s, t};
  const std::size_t cp = static_cast<std::size_t>(std::lround(t * (n - 1))) * n + std::lround(s * (n - 1));
  r.worst_patch.density = ratio[net.face[cp]];
  finish(r.worst_patch);
}

// The spread of the control points: neighbour distances, and the surface
// area farther than two median spacings from every control point.
void measure_spread(PatchReport& r, const ControlNet& net, const DiscData& d, const std::vector<Vec3>& sp, double diag) {
  const int n = net.n;
  std::vector<double> gaps;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const Vec3& p = net.points[static_cast<std::size_t>(j) * n + i];
      if (i + 1 < n) gaps.push_back(dist(p, net.points[static_cast<std::size_t>(j) * n + i + 1]));
      if (j + 1 < n) gaps.push_back(dist(p, net.points[static_cast<std::size_t>(j + 1) * n + i]));
    }
  std::sort(gaps.begin(), gaps.end());
  r.spacing_min = gaps.front() / diag;
  r.spacing_max = gaps.back() / diag;
  const double median = gaps[gaps.size() / 2];
  r.spacing_median = median / diag;
  using Traits = CGAL::Search_traits_3<K>;
  using Search = CGAL::Orthogonal_k_neighbor_search<Traits>;
  std::vector<K::Point_3> cps;
  for (const auto& p : net.points) cps.emplace_back(p[0], p[1], p[2]);
  Search::Tree tree(cps.begin(), cps.end());
  double far = 0, total = 0;
  for (const auto& t : d.triangles) {
    const Vec3 &a = sp[t[0]], &b = sp[t[1]], &c = sp[t[2]];
    const double area = triangle_area(a, b, c);
    const K::Point_3 centroid((a[0] + b[0] + c[0]) / 3, (a[1] + b[1] + c[1]) / 3, (a[2] + b[2] + c[2]) / 3);
    Search search(tree, centroid, 1);
    const double nearest = std::sqrt(search.begin()->second);
    total += area;
    if (nearest > 2 * median) far += area;
  }
  r.far_area_share = total > 0 ? far / total : 0;

}

// The gap along the cut: the patch at both sides of each cut edge, at four
// points along it.
void measure_cut_gap(PatchReport& r, const UnfoldResult& u, const ControlNet& net, PatchSurface surface, double diag) {
  const auto& d = u.disc.data();
  const int n = net.n;
  const auto& B = d.boundary;
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> edge_at;  // (surface a, surface b) -> boundary position
  for (std::size_t k = 0; k < B.size(); ++k)
    edge_at[{d.surface_vertex[B[k]], d.surface_vertex[B[(k + 1) % B.size()]]}] = k;
  const auto& uv = u.drawing.uv;
  const std::vector<Vec3>& control = net.points;
  for (std::size_t k = 0; k < B.size(); ++k) {
    const std::uint32_t a = B[k], b = B[(k + 1) % B.size()];
    auto twin = edge_at.find({d.surface_vertex[b], d.surface_vertex[a]});
    if (twin == edge_at.end()) continue;  // a boundary edge of the surface itself
    const std::uint32_t a2 = B[twin->second], b2 = B[(twin->second + 1) % B.size()];  // a2 ~ b, b2 ~ a
    for (double t : {0.0, 0.25, 0.5, 0.75}) {
      // (1 - t) a + t b on this side is t a2 + (1 - t) b2 on the twin.
      const double s1 = (1 - t) * uv[a][0] + t * uv[b][0], t1 = (1 - t) * uv[a][1] + t * uv[b][1];
      const double s2 = t * uv[a2][0] + (1 - t) * uv[b2][0], t2 = t * uv[a2][1] + (1 - t) * uv[b2][1];
      const Vec3 p = patch_point(control, n, surface, std::clamp(s1, 0.0, 1.0), std::clamp(t1, 0.0, 1.0));
      const Vec3 q = patch_point(control, n, surface, std::clamp(s2, 0.0, 1.0), std::clamp(t2, 0.0, 1.0));
      r.cut_gap = std::max(r.cut_gap, dist(p, q) / diag);
      ++r.gap_samples;
    }
  }
}

PatchReport measure_patch(const UnfoldResult& u, const ControlNet& net, PatchSurface surface, const Tessellation& tess) {
  PatchReport r;
  const auto& d = u.disc.data();
  const std::vector<Vec3> sp = surface_points_of_disc(u.disc);
  Vec3 lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (const auto& p : sp)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  r.diagonal = dist(lo, hi);
  const double diag = r.diagonal > 0 ? r.diagonal : 1;

  // ---- Hausdorff, both ways, by CGAL's sampling on the first mesh.
  auto t0 = std::chrono::steady_clock::now();
  namespace PMP = CGAL::Polygon_mesh_processing;
  const CgalMesh original = cgal_mesh(sp, d.triangles);
  const CgalMesh patch = cgal_mesh(tess.points, tess.faces);
  r.hausdorff_samples = 40000;
  const auto np = CGAL::parameters::number_of_points_on_faces(r.hausdorff_samples).random_seed(1);
  // CGAL 5.5 samples points on faces with its default random generator
  // whatever the seed (random_seed reaches the other samplers only), so
  // that generator is reseeded first: the same report on every run.
  CGAL::get_default_random() = CGAL::Random(1);
  r.patch_to_surface = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(patch, original, np) / diag;
  CGAL::get_default_random() = CGAL::Random(2);
  r.surface_to_patch = PMP::approximate_Hausdorff_distance<CGAL::Sequential_tag>(original, patch, np) / diag;
  r.two_sided = std::max(r.patch_to_surface, r.surface_to_patch);
  r.target_met = r.two_sided <= r.target;
  r.hausdorff_ms = ms_since(t0);

  // ---- Where each direction is worst, and why.
  t0 = std::chrono::steady_clock::now();
  diagnose_worst(r, u, net, tess, sp, original, patch, diag);
  r.diagnosis_ms = ms_since(t0);
  measure_spread(r, net, d, sp, diag);
  t0 = std::chrono::steady_clock::now();
  measure_cut_gap(r, u, net, surface, diag);
  r.evaluate_ms = ms_since(t0);
  return r;
}

std::string target_text(const PatchReport& r) {
  std::ostringstream s;
  s << "two-sided Hausdorff " << r.two_sided << " of the diagonal, target " << r.target << ": ";
  if (r.target_met) {
    s << "met";
    return s.str();
  }
  s << "not met. ";
  const bool surface_worse = r.surface_to_patch >= r.patch_to_surface;
  const PatchReport::Worst& w = surface_worse ? r.worst_surface : r.worst_patch;
  s << (surface_worse ? "The surface is farthest from the patch" : "The patch is farthest from the surface") << " at ("
    << w.point[0] << ", " << w.point[1] << ", " << w.point[2] << "), " << w.distance << " of the diagonal, at ("
    << w.square[0] << ", " << w.square[1] << ") in the square, where the map's texture density is " << w.density
    << " of the mean: ";
  if (w.cause == "cut")
    s << "it is within one grid spacing of the cut, where the two sides of a cut edge are different places of the "
         "grid and one patch cannot close";
  else if (w.cause == "compressed")
    s << "the map squeezes this part of the surface, so control points are far apart on it; a map with less area "
         "distortion or a larger grid would follow it";
  else
    s << "surface detail finer than the grid spacing; a larger grid would follow it";
  return s.str();
}

std::vector<std::string> patch_files(const std::string& name) {
  return {name + ".patch-net.obj", name + ".patch.obj", name + ".patch-moved.obj", name + ".patch.png",
          name + ".patch.html", name + ".patch.json"};
}

namespace {

nlohmann::json worst_json(const PatchReport::Worst& w) {
  return {{"distance_over_diagonal", w.distance}, {"point", w.point},      {"square", w.square},
          {"boundary_cells", w.boundary_cells},   {"density", w.density}, {"cause", w.cause}};
}

std::string net_obj(const ControlNet& net) {
  std::ostringstream o;
  o << "# cutfold control net: " << net.n << " x " << net.n << " points, point (i, j) is v " << "j*N+i+1\n";
  for (const auto& p : net.points)
    o << "v " << format_double(p[0]) << ' ' << format_double(p[1]) << ' ' << format_double(p[2]) << '\n';
  for (int j = 0; j < net.n; ++j) {
    o << 'l';
    for (int i = 0; i < net.n; ++i) o << ' ' << j * net.n + i + 1;
    o << '\n';
  }
  for (int i = 0; i < net.n; ++i) {
    o << 'l';
    for (int j = 0; j < net.n; ++j) o << ' ' << j * net.n + i + 1;
    o << '\n';
  }
  return o.str();
}

std::string surface_obj(const Tessellation& t, const std::string& what) {
  std::ostringstream o;
  o << "# cutfold patch surface (" << what << "), " << t.resolution << " x " << t.resolution << " samples\n";
  for (const auto& p : t.points)
    o << "v " << format_double(p[0]) << ' ' << format_double(p[1]) << ' ' << format_double(p[2]) << '\n';
  for (const auto& n : t.normals)
    o << "vn " << format_double(n[0]) << ' ' << format_double(n[1]) << ' ' << format_double(n[2]) << '\n';
  for (int b = 0; b < t.resolution; ++b)
    for (int a = 0; a < t.resolution; ++a)
      o << "vt " << format_double(static_cast<double>(a) / (t.resolution - 1)) << ' '
        << format_double(static_cast<double>(b) / (t.resolution - 1)) << '\n';
  for (const auto& f : t.faces)
    o << "f " << f[0] + 1 << '/' << f[0] + 1 << '/' << f[0] + 1 << ' ' << f[1] + 1 << '/' << f[1] + 1 << '/' << f[1] + 1
      << ' ' << f[2] + 1 << '/' << f[2] + 1 << '/' << f[2] + 1 << '\n';
  return o.str();
}

TexturedMesh textured(const Tessellation& t) {
  TexturedMesh m;
  m.positions = t.points;
  for (int b = 0; b < t.resolution; ++b)
    for (int a = 0; a < t.resolution; ++a)
      m.uv.push_back({static_cast<double>(a) / (t.resolution - 1), static_cast<double>(b) / (t.resolution - 1)});
  m.position_faces = t.faces;
  m.uv_faces = t.faces;
  return m;
}

// Refuses a grid, move or resolution patch() cannot honour (before any work).
int checked_resolution(const PatchOptions& o) {
  const int n = o.grid;
  if (n < 4) throw Unsupported("patch: a grid of " + std::to_string(n) + " is below 4 points per side");
  if (n > 4096) throw Unsupported("patch: a grid of " + std::to_string(n) + " is above 4096 points per side");
  if (o.move && (o.move->i < 0 || o.move->i >= n || o.move->j < 0 || o.move->j >= n))
    throw Unsupported("patch: --move names control point (" + std::to_string(o.move->i) + ", " +
                      std::to_string(o.move->j) + ") outside the " + std::to_string(n) + " x " + std::to_string(n) +
                      " net");
  const int R = o.resolution > 0 ? o.resolution : 3 * (n - 1) + 1;
  if (R < 2 || R > 4096) throw Unsupported("patch: a resolution of " + std::to_string(R) + " is outside 2 .. 4096");
  if (!uses_placement(o.unfold.draw.method))
    throw Unsupported(std::string("patch: --drawing ") + drawing_method_name(o.unfold.draw.method) +
                      " draws the disc inside a polygon of its own, not on the unit square the control grid covers; "
                      "use tutte, optimized, chiba or relax");
  return R;
}

}  // namespace

PatchResult make_patch(const ConnectedMesh& mesh, const PatchOptions& o, const std::string& name,
                    const RunContext& context) {
  const int n = o.grid;
  const int R = checked_resolution(o);
  auto t0 = std::chrono::steady_clock::now();
  PatchResult run{unfold(mesh, o.unfold, context.progress)};
  const double unfold_ms = ms_since(t0);
  if (!run.result.certificate.bijective)
    throw NotCertified("patch: the map of " + name + " is not certified; no patch is written");
  run.net = control_net(run.result, n);
  t0 = std::chrono::steady_clock::now();
  run.surface = tessellate(run.net.points, n, o.surface, R);
  const double tessellate_ms = ms_since(t0);
  std::vector<Vec3> moved_net;
  if (o.move) {
    moved_net = run.net.points;
    auto& p = moved_net[static_cast<std::size_t>(o.move->j) * n + o.move->i];
    for (int k = 0; k < 3; ++k) p[k] += o.move->delta[k];
    run.moved = tessellate(moved_net, n, o.surface, R);
  }
  run.report = measure_patch(run.result, run.net, o.surface, run.surface);
  const PatchReport& r = run.report;

  std::size_t on_edge = 0, on_vertex = 0;
  for (auto z : run.net.zeros) on_edge += z == 1, on_vertex += z == 2;
  nlohmann::json j{
      {"grid", n},
      {"surface", patch_surface_name(o.surface)},
      {"resolution", R},
      {"map", {{"bijective", run.result.certificate.bijective},
               {"arithmetic", run.result.drawing.arithmetic},
               {"drawing", run.result.drawing.method},
               {"l2_stretch", std::isfinite(run.result.quality.l2_stretch) ? nlohmann::json(run.result.quality.l2_stretch)
                                                                             : nlohmann::json(nullptr)},
               {"starved_share", run.result.quality.starved_share}}},
      {"location", {{"structure", "uniform bucket grid over the square, double filter, exact rational test"},
                    {"tie_rule", "p + e d1 + e^2 d2, d1 towards the square's centre, d2 its quarter turn"},
                    {"cells", run.net.locate.cells},
                    {"face_entries", run.net.locate.face_entries},
                    {"exact_tests", run.net.locate.exact_tests},
                    {"points_on_an_edge", on_edge},
                    {"points_on_a_vertex", on_vertex},
                    {"ms", run.net.locate_ms}}},
      {"hausdorff_over_diagonal", {{"patch_to_surface", r.patch_to_surface},
                                   {"surface_to_patch", r.surface_to_patch},
                                   {"two_sided", r.two_sided},
                                   {"samples_per_direction", r.hausdorff_samples},
                                   {"method", "CGAL approximate_Hausdorff_distance (samples on the first mesh)"}}},
      {"diagonal", r.diagonal},
      {"spread", {{"neighbour_distance_over_diagonal", {{"min", r.spacing_min}, {"median", r.spacing_median},
                                                         {"max", r.spacing_max}}},
                  {"area_share_farther_than_two_spacings", r.far_area_share}}},
      {"target", {{"two_sided_over_diagonal", r.target},
                  {"met", r.target_met},
                  {"surface_to_patch_worst", worst_json(r.worst_surface)},
                  {"patch_to_surface_worst", worst_json(r.worst_patch)},
                  {"why", target_text(r)}}},
      {"cut_gap_over_diagonal", r.cut_gap},
      {"cut_gap_samples", r.gap_samples},
      {"move", o.move ? nlohmann::json{{"i", o.move->i}, {"j", o.move->j}, {"delta", o.move->delta}}
                      : nlohmann::json(nullptr)},
      {"timings_ms", {{"load", context.load_ms}, {"unfold", unfold_ms}, {"locate", run.net.locate_ms},
                      {"tessellate", tessellate_ms}, {"hausdorff", r.hausdorff_ms}, {"diagnosis", r.diagnosis_ms},
                      {"cut_gap", r.evaluate_ms}}}};
  run.json = j.dump(2) + "\n";

  return run;
}

PatchResult patch(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir, const PatchOptions& o,
               const RunContext& context) {
  const int n = o.grid;
  checked_resolution(o);
  if (o.viewer)
    if (const std::string problem = viewer_library_problem(); !problem.empty()) throw Unsupported(problem);
  OutputSet out(out_dir, name, patch_files(name), o.output);  // checks every target before any work
  PatchResult run = make_patch(mesh, o, name, context);
  write_text_file(out.stage(name + ".patch-net.obj"), net_obj(run.net));
  write_text_file(out.stage(name + ".patch.obj"), surface_obj(run.surface, patch_surface_name(o.surface)));
  if (o.move)
    write_text_file(out.stage(name + ".patch-moved.obj"),
                    surface_obj(run.moved, std::string(patch_surface_name(o.surface)) + ", one control point moved"));
  std::vector<TexturedMesh> views{textured_mesh(run.result.disc, run.result.drawing), textured(run.surface)};
  if (o.move) views.push_back(textured(run.moved));
  RenderOptions ro;
  ro.view_size = o.picture_size;
  // With a move, look from the side of the moved point, across the
  // displacement, so the bump shows in profile.
  std::optional<Vec3> facing;
  if (o.move) {
    Vec3 c{0, 0, 0};
    for (const auto& p : views[0].positions)
      for (int k = 0; k < 3; ++k) c[k] += p[k] / static_cast<double>(views[0].positions.size());
    const Vec3& p = run.net.points[static_cast<std::size_t>(o.move->j) * n + o.move->i];
    const Vec3& dlt = o.move->delta;
    const double dd = dlt[0] * dlt[0] + dlt[1] * dlt[1] + dlt[2] * dlt[2];
    Vec3 w{p[0] - c[0], p[1] - c[1], p[2] - c[2]};
    const double along = dd > 0 ? (w[0] * dlt[0] + w[1] * dlt[1] + w[2] * dlt[2]) / dd : 0;
    for (int k = 0; k < 3; ++k) w[k] -= along * dlt[k];
    facing = Vec3{c[0] + w[0], c[1] + w[1], c[2] + w[2]};
  }
  write_png(out.stage(name + ".patch.png"),
            render_side_by_side(views, default_texture(), ro, facing ? &*facing : nullptr));
  if (o.viewer) {
    // The page: the object, the net, the patch; the point of the larger
    // Hausdorff direction marked.
    const PatchReport& r = run.report;
    PatchView v;
    v.title = name + ": " + std::string(patch_surface_name(o.surface)) + " patch, " + std::to_string(n) + " x " +
              std::to_string(n) + " control net";
    v.object = &views[0];
    v.camera = picture_view(views[0].positions);
    v.patch = &views[1];
    v.grid = n;
    v.net = run.net.points;
    v.worst = (r.surface_to_patch >= r.patch_to_surface ? r.worst_surface : r.worst_patch).point;
    std::ostringstream h;
    h.precision(4);
    h << r.two_sided << " (patch to surface " << r.patch_to_surface << ", surface to patch " << r.surface_to_patch << ")";
    v.legend = {{"map", std::string("certified bijective (") + run.result.drawing.arithmetic + "), " + run.result.drawing.method},
                {"Hausdorff / diagonal", h.str()},
                {"target", r.target_met ? "met" : "not met"},
                {"worst point", "red: where the larger direction is attained"}};
    write_text_file(out.stage(name + ".patch.html"), viewer_page(v));
    run.viewer_path = out.final_path(name + ".patch.html");
  }
  write_text_file(out.stage(name + ".patch.json"), run.json);
  out.commit(name + ".patch.json");
  const std::string dir = out_dir.empty() ? "." : out_dir;
  run.net_path = dir + "/" + name + ".patch-net.obj";
  run.patch_path = dir + "/" + name + ".patch.obj";
  run.moved_path = o.move ? dir + "/" + name + ".patch-moved.obj" : "";
  run.picture_path = dir + "/" + name + ".patch.png";
  run.json_path = dir + "/" + name + ".patch.json";
  return run;
}

}  // namespace cutfold
