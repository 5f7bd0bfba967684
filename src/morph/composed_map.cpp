// lower_composed_distortion: B's drawing optimized against A's metric.
//
// Glossary:
//   G_A(f)   the metric A's surface induces on the square over face f of
//            A's drawing: J^T J, J (3 x 2) the Jacobian of the affine map
//            from f's uv triangle to its surface triangle, A scaled so its
//            area is the square's (what rest shapes of B are scaled to).
//   metric   per face of B, the mean of G_A over its sample points.
#include "cutfold/morph/composed_map.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <cstdlib>

#include "cutfold/certify/certify.hpp"
#include "cutfold/draw/optimize.hpp"
#include "cutfold/locate/locate.hpp"

namespace cutfold {
namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}


// A's metric as a field on the square (lower_composed_distortion says how).
class MetricField {
 public:
  MetricField(const Disc& a, const Drawing& da);
  // The field at (x, y); false when no face of A's drawing is near.
  bool at(double x, double y, std::array<double, 3>& g) const;
  std::vector<std::array<double, 3>> over_faces(const Disc& b, const Drawing& db, int samples_side) const;

 private:
  const Disc& a_;
  const Drawing& da_;
  FaceGrid grid_;
  std::vector<std::array<double, 3>> vertex_;  // per vertex of A's drawing, scaled
};

MetricField::MetricField(const Disc& a, const Drawing& da) : a_(a), da_(da), grid_(a, da.uv, 1e-9) {
  const DrawingMetrics metrics = drawing_metrics(a, da);
  const auto& GA = metrics.face;
  // A scaled so its area is the square's: G times square / surface.
  const double scale = metrics.surface_area > 0 ? metrics.square_area / metrics.surface_area : 1;
  // Per vertex of A's drawing, the mean of G over its faces weighted by
  // their areas in the square: a field continuous over the square (linear
  // on each face), so that the metric a face of B samples changes little
  // when the face moves a little (with G constant per face of A, Newton
  // steps against a frozen sample chased the jumps between A's faces).
  const auto& TA = a.data().triangles;
  vertex_.assign(a.vertex_count(), std::array<double, 3>{0, 0, 0});
  std::vector<double> weight(a.vertex_count(), 0.0);
  for (std::size_t f = 0; f < TA.size(); ++f) {
    const auto& t = TA[f];
    const double w = 2 * GA[f][3];  // the face's |det| in the square
    for (const std::uint32_t v : t) {
      for (int k = 0; k < 3; ++k) vertex_[v][k] += w * GA[f][k];
      weight[v] += w;
    }
  }
  for (std::size_t v = 0; v < vertex_.size(); ++v)
    for (int k = 0; k < 3; ++k) vertex_[v][k] = weight[v] > 0 ? vertex_[v][k] / weight[v] * scale : (k == 1 ? 0 : 1);
}

// In the face of A's drawing of (x, y)'s cell whose smallest barycentric
// coordinate is largest (the one holding it, or the nearest), its corners'
// values combined by the coordinates clamped to it.
bool MetricField::at(double x, double y, std::array<double, 3>& g) const {
  const auto& TA = a_.data().triangles;
  const int cx = grid_.cell_of(x), cy = grid_.cell_of(y);
  std::uint32_t best = UINT32_MAX;
  double best_min = -std::numeric_limits<double>::infinity(), b1 = 0, b2 = 0;
  for (const std::uint32_t* it = grid_.begin(cx, cy); it != grid_.end(cx, cy); ++it) {
    const auto& t = TA[*it];
    const auto &p0 = da_.uv[t[0]], &p1 = da_.uv[t[1]], &p2 = da_.uv[t[2]];
    const double det = (p1[0] - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (p1[1] - p0[1]);
    if (!(det > 0)) continue;
    const double l1 = ((x - p0[0]) * (p2[1] - p0[1]) - (p2[0] - p0[0]) * (y - p0[1])) / det;
    const double l2 = ((p1[0] - p0[0]) * (y - p0[1]) - (x - p0[0]) * (p1[1] - p0[1])) / det;
    const double low = std::min({1 - l1 - l2, l1, l2});
    if (low > best_min) best_min = low, best = *it, b1 = l1, b2 = l2;
    if (low >= 0) break;
  }
  if (best == UINT32_MAX) return false;
  const double l[3] = {std::max(0.0, 1 - b1 - b2), std::max(0.0, b1), std::max(0.0, b2)};
  const double sum = l[0] + l[1] + l[2];
  const auto& t = TA[best];
  for (int k = 0; k < 3; ++k) g[k] = (l[0] * vertex_[t[0]][k] + l[1] * vertex_[t[1]][k] + l[2] * vertex_[t[2]][k]) / sum;
  return true;
}

std::vector<std::array<double, 3>> MetricField::over_faces(const Disc& b, const Drawing& db, int samples_side) const {
  const auto& TB = b.data().triangles;
  const int m = std::max(1, samples_side);
  std::vector<std::array<double, 3>> out(TB.size(), std::array<double, 3>{1, 0, 1});
  for (std::size_t f = 0; f < TB.size(); ++f) {
    const auto& t = TB[f];
    const auto &q0 = db.uv[t[0]], &q1 = db.uv[t[1]], &q2 = db.uv[t[2]];
    std::array<double, 3> sum{0, 0, 0};
    int n = 0;
    auto sample = [&](double s, double r) {
      std::array<double, 3> g{};
      if (!at(q0[0] + s * (q1[0] - q0[0]) + r * (q2[0] - q0[0]), q0[1] + s * (q1[1] - q0[1]) + r * (q2[1] - q0[1]), g))
        return;
      for (int k = 0; k < 3; ++k) sum[k] += g[k];
      ++n;
    };
    // Centroids of the m^2 triangles of the regular subdivision: at
    // barycentric (i + 1/3, j + 1/3) / m (upright) and (i + 2/3, j + 2/3) / m
    // (inverted, i + j < m - 1).
    for (int i = 0; i < m; ++i)
      for (int j = 0; i + j < m; ++j) {
        sample((i + 1.0 / 3) / m, (j + 1.0 / 3) / m);
        if (i + j < m - 1) sample((i + 2.0 / 3) / m, (j + 2.0 / 3) / m);
      }
    if (n > 0)
      for (int k = 0; k < 3; ++k) out[f][k] = sum[k] / n;
  }
  return out;
}

}  // namespace

DrawingMetrics drawing_metrics(const Disc& disc, const Drawing& d) {
  const auto& D = disc.data();
  DrawingMetrics m;
  m.face.assign(D.triangles.size(), std::array<double, 4>{0, 0, 0, 0});
  auto sub = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    return std::array<double, 3>{x[0] - y[0], x[1] - y[1], x[2] - y[2]};
  };
  auto dot = [](const std::array<double, 3>& x, const std::array<double, 3>& y) {
    return x[0] * y[0] + x[1] * y[1] + x[2] * y[2];
  };
  for (std::size_t f = 0; f < D.triangles.size(); ++f) {
    const auto& t = D.triangles[f];
    const auto &p0 = D.points[D.surface_vertex[t[0]]], &p1 = D.points[D.surface_vertex[t[1]]],
               &p2 = D.points[D.surface_vertex[t[2]]];
    const auto &u0 = d.uv[t[0]], &u1 = d.uv[t[1]], &u2 = d.uv[t[2]];
    const double a = u1[0] - u0[0], b = u2[0] - u0[0], c = u1[1] - u0[1], e = u2[1] - u0[1];
    const double det = a * e - b * c;
    if (det == 0) continue;
    // J = [p1 - p0, p2 - p0] M^-1, M^-1 = [e -b; -c a] / det; G = J^T J.
    const auto x1 = sub(p1, p0), x2 = sub(p2, p0);
    std::array<double, 3> Ju{}, Jv{};
    for (int k = 0; k < 3; ++k) {
      Ju[k] = x1[k] * (e / det) + x2[k] * (-c / det);
      Jv[k] = x1[k] * (-b / det) + x2[k] * (a / det);
    }
    auto& g = m.face[f];
    g = {dot(Ju, Ju), dot(Ju, Jv), dot(Jv, Jv), std::fabs(det) / 2};
    m.square_area += g[3];
    m.surface_area += g[3] * std::sqrt(std::max(0.0, g[0] * g[2] - g[1] * g[1]));
  }
  return m;
}

ComposedOptimization lower_composed_distortion(const UnfoldResult& a, UnfoldResult& b, const ComposedOptions& o,
                                               const UnfoldOptions& unfold_options) {
  ComposedOptimization res;
  if (o.iterations <= 0 || !b.certificate.bijective || !b.drawing.exact_uv.empty() || !a.certificate.bijective ||
      !a.drawing.exact_uv.empty() || b.placement.shape != BoundaryShape::Square)
    return res;
  const auto t0 = std::chrono::steady_clock::now();
  res.ran = true;
  const double ratio = static_cast<double>(a.disc.data().triangles.size()) /
                       static_cast<double>(std::max<std::size_t>(1, b.disc.data().triangles.size()));
  const int side = std::clamp(static_cast<int>(std::ceil(std::sqrt(ratio))), 1, 6);
  res.samples_per_face = side * side;
  const MetricField field(a.disc, a.drawing);
  OptimizeOptions oo = unfold_options.draw.optimize;
  oo.slide_boundary = false;  // the seams stay on their intervals of the square's boundary
  oo.threads = unfold_options.draw.threads;
  oo.max_iterations = o.iterations;
  const AcceptDrawing accept = [&b](const Drawing& d) { return certify_drawing(b.disc, d, &b.placement).bijective; };
  OptimizeResult opt = optimize_against_metric(
      b.disc, b.placement, b.drawing, [&](const Drawing& d) { return field.over_faces(b.disc, d, side); }, oo, accept);
  res.iterations = opt.iterations;
  res.start_energy = opt.start_energy;
  res.energy = std::min(opt.start_energy, opt.energy);
  if (opt.iterations > 0 && opt.energy < opt.start_energy) {
    opt.drawing.method = b.drawing.method + ", then against A's metric (composed map)";
    replace_drawing(b, std::move(opt.drawing), unfold_options);
    res.kept = true;
  }
  res.ms = ms_since(t0);
  return res;
}

}  // namespace cutfold
