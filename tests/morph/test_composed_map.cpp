// The composed map's optimizer: optimize_against_metric on a known answer,
// and a seamless morph whose B drawing it lowered, checked from the run's
// own surfaces (the composed map's L2 stretch recomputed from the
// refinement's points on A and on B, B's drawing judged by the independent
// checker, B's boundary unchanged).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "cutfold/certify/certify.hpp"
#include "cutfold/draw/optimize.hpp"
#include "cutfold/morph/morph.hpp"
#include "disc_map.hpp"
#include "shapes.hpp"

using namespace cutfold;

namespace {

// psi(x, y) = (x + a sin(pi x) sin(pi y), y): a diffeomorphism of the unit
// square onto itself (for a pi < 1) that is the identity on its boundary.
constexpr double kA = 0.1;
std::array<double, 2> psi(double x, double y) {
  return {x + kA * std::sin(std::numbers::pi * x) * std::sin(std::numbers::pi * y), y};
}
// Its Jacobian's metric G = Dpsi^T Dpsi.
std::array<double, 3> psi_metric(double x, double y) {
  const double pi = std::numbers::pi;
  const double a = 1 + kA * pi * std::cos(pi * x) * std::sin(pi * y);  // dpsi_x / dx
  const double b = kA * pi * std::sin(pi * x) * std::cos(pi * y);      // dpsi_x / dy
  // Dpsi = [[a, b], [0, 1]]: G = [[a^2, a b], [a b, b^2 + 1]].
  return {a * a, a * b, b * b + 1};
}
// psi^-1 by Newton's method in x (psi keeps y).
std::array<double, 2> psi_inverse(double X, double Y) {
  double x = X;
  for (int k = 0; k < 50; ++k) {
    const double pi = std::numbers::pi;
    const double f = x + kA * std::sin(pi * x) * std::sin(pi * Y) - X;
    const double df = 1 + kA * pi * std::cos(pi * x) * std::sin(pi * Y);
    x -= f / df;
  }
  return {x, Y};
}

// The metric of psi at each face's centroid in drawing d.
std::vector<std::array<double, 3>> metric_at_centroids(const Disc& disc, const Drawing& d) {
  std::vector<std::array<double, 3>> out;
  for (const auto& t : disc.triangles()) {
    const double x = (d.uv[t[0]][0] + d.uv[t[1]][0] + d.uv[t[2]][0]) / 3;
    const double y = (d.uv[t[0]][1] + d.uv[t[1]][1] + d.uv[t[2]][1]) / 3;
    out.push_back(psi_metric(x, y));
  }
  return out;
}

// A flat unit square, drawn as itself, measured against psi's metric: the
// map rest -> uv -> psi is an isometry where uv = psi^-1, so the optimizer
// must carry every vertex towards psi^-1 of its own position (within the
// discretization), keeping the boundary and every iterate certified.
TEST(ComposedMap, AgainstAWarpedMetricTheDrawingApproachesTheInverseWarp) {
  const int n = 16;
  const Disc disc = strip_disc(n, n, 1.0 / n);
  BoundaryPlacement placement;
  placement.shape = BoundaryShape::Square;
  for (auto v : disc.boundary()) placement.uv.push_back({disc.data().points[v][0], disc.data().points[v][1]});
  placement.corners = {0, static_cast<std::size_t>(n), static_cast<std::size_t>(2 * n), static_cast<std::size_t>(3 * n)};
  Drawing start;
  start.method = "identity";
  for (const auto& p : disc.data().points) start.uv.push_back({p[0], p[1]});
  OptimizeOptions o;
  o.slide_boundary = false;
  o.max_iterations = 50;
  int accepted = 0;
  const AcceptDrawing accept = [&](const Drawing& d) {
    const bool ok = certify_drawing(disc, d, &placement).bijective;
    accepted += ok;
    return ok;
  };
  std::size_t calls = 0;
  const MetricOfDrawing metric = [&](const Drawing& d) {
    ++calls;
    return metric_at_centroids(disc, d);
  };
  const OptimizeResult r = optimize_against_metric(disc, placement, start, metric, o, accept);
  ASSERT_GT(r.iterations, 0);
  EXPECT_LT(r.energy, r.start_energy);
  EXPECT_LT(r.energy, 4.005);  // near an isometry
  EXPECT_GT(calls, static_cast<std::size_t>(r.iterations));  // the start and every trial measured with its own metric
  double before = 0, after = 0;
  for (std::size_t v = 0; v < start.uv.size(); ++v) {
    const auto target = psi_inverse(disc.data().points[v][0], disc.data().points[v][1]);
    before = std::max(before, std::hypot(start.uv[v][0] - target[0], start.uv[v][1] - target[1]));
    after = std::max(after, std::hypot(r.drawing.uv[v][0] - target[0], r.drawing.uv[v][1] - target[1]));
  }
  EXPECT_GT(before, 0.05);
  // psi_inverse inverts psi (the reference the test measures against).
  const auto back = psi(psi_inverse(0.3, 0.6)[0], 0.6);
  EXPECT_NEAR(back[0], 0.3, 1e-14);
  EXPECT_LT(after, 0.02 * before) << "before " << before << " after " << after;
  // The boundary stayed; the result passes the independent checker.
  for (std::size_t i = 0; i < disc.boundary().size(); ++i) EXPECT_EQ(r.drawing.uv[disc.boundary()[i]], placement.uv[i]);
  const checker::Verdict v = checker::check_map(obj_map(disc, r.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
  // With max_iterations 0 it only measures: the start, unchanged.
  o.max_iterations = 0;
  const OptimizeResult measured = optimize_against_metric(disc, placement, start, metric, o, accept);
  EXPECT_EQ(measured.iterations, 0);
  EXPECT_EQ(measured.start_energy, r.start_energy);
  EXPECT_EQ(measured.drawing.uv, start.uv);
}

// The composed map's L2 stretch from the refinement's points alone: per
// triangle the affine map from its triangle on A to its triangle on B (B
// scaled to A's area), its squared singular values' mean, weighted by the
// triangle's area on A.
double composed_l2_from_points(const CommonRefinement& r) {
  auto frame = [](const std::array<double, 3>& p0, const std::array<double, 3>& p1, const std::array<double, 3>& p2,
                  double m[2][2]) {
    double e1[3], e2[3];
    for (int k = 0; k < 3; ++k) e1[k] = p1[k] - p0[k], e2[k] = p2[k] - p0[k];
    const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
    const double d = (e1[0] * e2[0] + e1[1] * e2[1] + e1[2] * e2[2]) / l1;
    const double h2 = e2[0] * e2[0] + e2[1] * e2[1] + e2[2] * e2[2] - d * d;
    m[0][0] = l1, m[0][1] = d, m[1][0] = 0, m[1][1] = std::sqrt(std::max(0.0, h2));
    return m[0][0] * m[1][1] / 2;  // the area
  };
  double area_a = 0, area_b = 0;
  for (const auto& t : r.triangles) {
    double ma[2][2], mb[2][2];
    area_a += frame(r.on_a[t[0]], r.on_a[t[1]], r.on_a[t[2]], ma);
    area_b += frame(r.on_b[t[0]], r.on_b[t[1]], r.on_b[t[2]], mb);
  }
  const double k2 = area_a / area_b;  // B's squared lengths scaled to A's area
  double w = 0, sum = 0;
  for (const auto& t : r.triangles) {
    double ma[2][2], mb[2][2];
    const double wa = frame(r.on_a[t[0]], r.on_a[t[1]], r.on_a[t[2]], ma);
    frame(r.on_b[t[0]], r.on_b[t[1]], r.on_b[t[2]], mb);
    const double det = ma[0][0] * ma[1][1];
    if (!(det > 0)) continue;
    // J = mb ma^-1, ma^-1 = [[1/a, -b/(a d)], [0, 1/d]] for ma = [[a, b], [0, d]].
    const double i00 = 1 / ma[0][0], i01 = -ma[0][1] / det, i11 = 1 / ma[1][1];
    const double j00 = mb[0][0] * i00, j01 = mb[0][0] * i01 + mb[0][1] * i11;
    const double j10 = mb[1][0] * i00, j11 = mb[1][0] * i01 + mb[1][1] * i11;
    sum += wa * k2 * (j00 * j00 + j01 * j01 + j10 * j10 + j11 * j11) / 2;
    w += wa;
  }
  return std::sqrt(sum / w);
}

// cow -> bull with the benchmark's landmarks, with and without the
// optimizer: lower composed stretch, recomputed from the points; B's
// boundary (the seams) unchanged; B's drawing bijective by the independent
// checker; the correspondence still proved and the frames still closed.
TEST(ComposedMap, CowToBullLowersTheComposedStretchAndKeepsTheSeams) {
  const std::string data = CUTFOLD_DATA_DIR;
  const ConnectedMesh a = load_connected_mesh(data + "/cow.off"), b = load_connected_mesh(data + "/bull.off");
  MorphOptions o;
  o.frames = 2;
  o.landmarks = read_landmarks(std::string(CUTFOLD_SOURCE_DIR) + "/benchmarks/landmarks/cow-bull.txt");
  o.self_intersections_up_to = 0;
  MorphOptions off = o;
  off.composed.iterations = 0;
  const MorphResult plain = make_morph(a, b, off);
  const MorphResult lowered = make_morph(a, b, o);
  ASSERT_TRUE(plain.seamless && lowered.seamless);
  EXPECT_FALSE(plain.composed_optimization.ran);
  ASSERT_TRUE(lowered.composed_optimization.ran);
  EXPECT_TRUE(lowered.composed_optimization.kept);
  EXPECT_GT(lowered.composed_optimization.iterations, 0);
  EXPECT_LT(lowered.composed_optimization.energy, lowered.composed_optimization.start_energy);
  const double l2_plain = composed_l2_from_points(plain.refinement);
  const double l2_lowered = composed_l2_from_points(lowered.refinement);
  EXPECT_NEAR(l2_plain, plain.composed_l2, 1e-5 * l2_plain);
  EXPECT_NEAR(l2_lowered, lowered.composed_l2, 1e-5 * l2_lowered);
  EXPECT_LT(l2_lowered, 0.95 * l2_plain) << l2_plain << " -> " << l2_lowered;
  // A's map is untouched; B's boundary is where the consistent placement put it.
  EXPECT_EQ(plain.a.drawing.uv, lowered.a.drawing.uv);
  ASSERT_EQ(plain.b.disc.boundary(), lowered.b.disc.boundary());
  for (auto v : plain.b.disc.boundary()) EXPECT_EQ(plain.b.drawing.uv[v], lowered.b.drawing.uv[v]);
  EXPECT_NE(plain.b.drawing.uv, lowered.b.drawing.uv);
  const checker::Verdict v = checker::check_map(obj_map(lowered.b.disc, lowered.b.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_TRUE(lowered.b.certificate.bijective);
  EXPECT_TRUE(lowered.correspondence.holds) << lowered.correspondence.problem;
  EXPECT_EQ(lowered.landmark_error, 0.0);
  EXPECT_EQ(lowered.open_edges, 0u);
}

// Seamed morphs (independent cuts) are not touched by it.
TEST(ComposedMap, SeamedMorphsKeepBothMapsAsDrawn) {
  const std::string data = CUTFOLD_DATA_DIR;
  const ConnectedMesh a = load_connected_mesh(data + "/cow.off"), b = load_connected_mesh(data + "/bull.off");
  MorphOptions o;
  o.frames = 2;
  o.seams = SeamMode::Independent;
  o.self_intersections_up_to = 0;
  const MorphResult run = make_morph(a, b, o);
  EXPECT_FALSE(run.seamless);
  EXPECT_FALSE(run.composed_optimization.ran);
}

}  // namespace
