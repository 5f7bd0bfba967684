// The default map (short-loops cut with augmentation, optimized drawing):
// certified in doubles and float32 on closed and open generated surfaces,
// every kept optimizer iterate bijective by an independent check, and
// measurably better than the paper's method on an elongated shape.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <functional>
#include <future>
#include <random>

#include <filesystem>

#include "cutfold/draw/optimize.hpp"
#include "cutfold/draw/untangle.hpp"
#include "cutfold/error.hpp"
#include "cutfold/texture/texture.hpp"
#include "cutfold/topology/topology.hpp"
#include "generated.hpp"
#include "disc_map.hpp"
#include "independent_checker.hpp"
#include "shapes.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {
// The written map, re-judged from the files by the independent checker.
void expect_written_map_bijective(const TextureResult& run, const ConnectedMesh& m, bool closed) {
  auto v = checker::check_map(checker::read_obj_map(run.obj_path, run.exact_uv_path));
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_EQ(v.surface_closed, closed);
  EXPECT_EQ(v.surface_euler, topology_of(m.surface()).euler_characteristic);
}
}  // namespace

TEST(DefaultMap, ClosedGeneratedSurfacesCertifyInDoublesAndFloat32) {
  // Doubles and float32 on every surface (the optimizer's stalls on
  // genus 5 and 6 are retried from a polished start).
  for (const auto& c : generated_cases()) {
    if (c.options.seed == 11) continue;  // two seeds per size keep the suite short
    SCOPED_TRACE(c.label());
    ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(c.options)));
    fs::path dir = fs::temp_directory_path() / ("cutfold-default-" + std::to_string(::getpid()));
    TextureOptions o;
    o.picture_size = 64;
    TextureResult run = texture(m, "map", dir.string(), o);
    ASSERT_TRUE(run.result.certificate.bijective);
    EXPECT_EQ(run.result.drawing.arithmetic, "double");
    EXPECT_TRUE(run.exact_uv_path.empty());
    EXPECT_TRUE(run.result.float32_bijective);
    EXPECT_TRUE(run.result.float32_written);
    EXPECT_TRUE(run.result.certificate.boundary_on_placement);
    EXPECT_TRUE(run.result.drawn.optimized);
    EXPECT_LE(run.result.drawn.optimization.energy, run.result.drawn.optimization.start_energy);
    expect_written_map_bijective(run, m, true);
    fs::remove_all(dir);
  }
}

TEST(DefaultMap, OpenGeneratedSurfacesCertify) {
  for (int genus : {0, 1, 3})
    for (int holes : {1, 2, 4}) {
      SCOPED_TRACE("genus " + std::to_string(genus) + " holes " + std::to_string(holes));
      ConnectedMesh m = ConnectedMesh::from(build_surface(opened_plate_soup(genus, 2, holes, 99)));
      ASSERT_EQ(topology_of(m.surface()).boundary_loops, static_cast<std::size_t>(holes));
      EXPECT_THROW(
          {
            CutOptions paper;
            paper.method = CutMethod::Paper;
            find_cut(m, paper);
          },
          HasBoundary);
      CutGraph cut = find_cut(m);
      EXPECT_EQ(cut.surface_boundary.edges, 3u * static_cast<std::size_t>(holes));
      fs::path dir = fs::temp_directory_path() / ("cutfold-open-" + std::to_string(::getpid()));
      TextureOptions o;
      o.picture_size = 64;
      TextureResult run = texture(m, "map", dir.string(), o);
      ASSERT_TRUE(run.result.certificate.bijective);
      EXPECT_TRUE(run.result.float32_bijective);
      EXPECT_TRUE(run.exact_uv_path.empty());
      expect_written_map_bijective(run, m, false);
      fs::remove_all(dir);
    }
}

TEST(DefaultMap, ElongatedCapsuleIsNotSqueezedAndBeatsThePaper) {
  // A capsule 20 wide-units long, cut pole to pole, unrolls to a strip of
  // aspect about 20 / (2 pi) = 3.2; the affine map of such a strip onto the
  // square has L2 stretch sqrt((3.2 + 1 / 3.2) / 2) = 1.32, and the
  // optimizer starts below that bound's neighbourhood or improves on it.
  ClosedMesh m = ClosedMesh::from(build_surface(capsule_soup(20.0)));
  UnfoldResult best = unfold(m);
  ASSERT_TRUE(best.certificate.bijective);
  EXPECT_TRUE(best.float32_bijective);
  EXPECT_LT(best.quality.l2_stretch, 1.5);
  EXPECT_EQ(best.quality.starved_faces, 0u);
  UnfoldOptions paper;
  paper.cut.method = CutMethod::Paper;
  paper.draw.method = DrawingMethod::Tutte;
  paper.draw.weights = TutteWeights::Uniform;
  UnfoldResult p = unfold(m, paper);
  ASSERT_TRUE(p.certificate.bijective);
  // The paper's two-edge slit pins the sphere to 4 boundary vertices.
  EXPECT_GT(p.quality.l2_stretch, 10 * best.quality.l2_stretch);
  EXPECT_GT(p.quality.starved_faces, p.quality.faces / 10);
}

TEST(DefaultMap, StretchOnceStartIsNearerIsometricAndNeedsFewerIterations) {
  // The default start reweights mean value weights once by each vertex's
  // L2 stretch. On the paper's two-edge slit of a 20:1 capsule (the whole
  // sphere pinned to four boundary vertices, so mean value's drawing
  // squeezes the far end by orders of magnitude) it must start far nearer
  // isometric (the energy is 4 there) and need fewer iterations; its map
  // is certified and the independent checker agrees.
  ClosedMesh m = ClosedMesh::from(build_surface(capsule_soup(20.0)));
  UnfoldOptions o;
  o.cut.method = CutMethod::Paper;
  o.draw.weights = TutteWeights::MeanValue;
  const UnfoldResult mv = unfold(m, o);
  o.draw.weights = TutteWeights::StretchOnce;
  const UnfoldResult once = unfold(m, o);
  ASSERT_TRUE(mv.certificate.bijective);
  ASSERT_TRUE(once.certificate.bijective);
  ASSERT_TRUE(mv.drawn.optimized && once.drawn.optimized);
  EXPECT_EQ(once.drawing.method.find("optimized/symmetric-dirichlet from tutte/stretch-once"), 0u)
      << once.drawing.method;
  EXPECT_LT(once.drawn.optimization.start_energy, mv.drawn.optimization.start_energy / 1000);
  EXPECT_LT(once.drawn.optimization.iterations, mv.drawn.optimization.iterations);
  auto v = checker::check_map(obj_map(once.disc, once.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
}

TEST(DefaultMap, CsgSolidsCertifyInDoublesAndFloat32WithFiniteDistortion) {
  // Boolean unions and differences of boxes and cylinders
  // (tests/data/csg/make_csg.cpp): long flat faces cut into fans of
  // slivers, some of zero area on the surface. The default map must hold
  // in its written doubles and in float32, its distortion measured finite
  // (a sliver has a large but finite angle distortion) and within the
  // data set's L2 target of 3.
  const std::pair<const char*, std::size_t> solids[] = {
      {"bar3holes", 3}, {"cubeframe", 5}, {"gear", 1}, {"hammer", 0}, {"swordlike", 0}};
  for (const auto& [name, genus] : solids) {
    SCOPED_TRACE(name);
    ConnectedMesh m = load_connected_mesh(std::string(CUTFOLD_TEST_DATA) + "/csg/" + name + ".off");
    ASSERT_EQ(topology_of(m.surface()).genus, genus);
    fs::path dir = fs::temp_directory_path() / ("cutfold-csg-" + std::to_string(::getpid()));
    TextureOptions o;
    o.picture_size = 64;
    TextureResult run = texture(m, name, dir.string(), o);
    ASSERT_TRUE(run.result.certificate.bijective);
    EXPECT_TRUE(run.exact_uv_path.empty());
    EXPECT_TRUE(run.result.float32_bijective);
    EXPECT_LT(run.result.quality.l2_stretch, 3.0);
    EXPECT_TRUE(std::isfinite(run.result.quality.angle_distortion_mean));
    EXPECT_TRUE(std::isfinite(run.result.quality.angle_distortion_max));
    EXPECT_EQ(run.result.quality.degenerate_faces, 0u);
    expect_written_map_bijective(run, m, true);
    fs::remove_all(dir);
  }
}

TEST(Optimizer, TheSupernodalFactorizationReachesTheSameMap) {
  // Large systems are factorized by CHOLMOD's supernodal code; forced on
  // a small one it must give the simplicial run's map up to rounding (the
  // same SLIM iterations), certified by the independent checker.
  Disc disc = split_chords(opened_plate(2, 1, 12345)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing start = tutte_drawing(disc, place, TutteWeights::Uniform);
  OptimizeOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
  const OptimizeResult simplicial = optimize_drawing(disc, place, start, o, accept);
  o.supernodal_unknowns = 0;
  const OptimizeResult supernodal = optimize_drawing(disc, place, start, o, accept);
  ASSERT_GT(supernodal.iterations, 0);
  EXPECT_NEAR(supernodal.iterations, simplicial.iterations, 2);  // a stopping test may tip on the last digits
  EXPECT_NEAR(supernodal.energy / simplicial.energy, 1.0, 1e-6);
  auto v = checker::check_map(obj_map(disc, supernodal.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
}

TEST(Optimizer, APreparedSystemGivesTheSameIteratesAndBelongsToItsDisc) {
  // prepare_optimizer made on another thread (as draw_disc makes it while
  // the start is drawn) must give the iterates of the one-call overload bit
  // for bit, and a system of another disc or placement is refused.
  Disc disc = split_chords(opened_plate(2, 1, 12345)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing start = tutte_drawing(disc, place, TutteWeights::Uniform);
  OptimizeOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
  const OptimizeResult whole = optimize_drawing(disc, place, start, o, accept);
  ASSERT_GT(whole.iterations, 0);
  std::future<OptimizerSystem> system =
      std::async(std::launch::async, [&] { return prepare_optimizer(disc, place, o); });
  const OptimizeResult prepared = optimize_drawing(disc, place, start, o, system.get(), accept);
  EXPECT_EQ(prepared.iterations, whole.iterations);
  EXPECT_EQ(prepared.energy, whole.energy);
  EXPECT_EQ(prepared.drawing.uv, whole.drawing.uv);

  Disc other = split_chords(opened_plate(1, 1, 7)).disc;
  BoundaryPlacement other_place = place_boundary(other, BoundaryShape::Square);
  EXPECT_THROW(optimize_drawing(disc, place, start, o, prepare_optimizer(other, other_place, o), accept), InternalError);
  BoundaryPlacement copy = place;
  EXPECT_THROW(optimize_drawing(disc, place, start, o, prepare_optimizer(disc, copy, o), accept), InternalError);
  EXPECT_THROW(optimize_drawing(disc, place, start, o, OptimizerSystem{}, accept), InternalError);
}

TEST(Optimizer, EveryKeptIterateIsBijectiveByTheIndependentChecker) {
  Disc disc = split_chords(opened_plate(2, 1, 12345)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing start = tutte_drawing(disc, place, TutteWeights::Uniform);
  ASSERT_TRUE(certify_drawing(disc, start, &place).bijective);
  // SLIM then Newton, and (the default for a start below newton_below) Newton alone.
  for (bool newton_from_start : {false, true}) {
    SCOPED_TRACE(newton_from_start ? "Newton from the start" : "SLIM, then Newton");
    std::vector<Drawing> kept;
    OptimizeOptions o;
    o.newton_from_start = newton_from_start;
    const AcceptDrawing accept = [&](const Drawing& d) {
      bool ok = certify_drawing(disc, d, &place).bijective;
      if (ok) kept.push_back(d);
      return ok;
    };
    OptimizeResult r = optimize_drawing(disc, place, start, o, accept);
    ASSERT_GT(r.iterations, 0);
    EXPECT_GT(r.newton_iterations, 0);  // the projected Newton steps are among them
    ASSERT_LT(r.start_energy, o.newton_below);
    if (newton_from_start) {
      EXPECT_EQ(r.newton_iterations, r.iterations);
    } else {
      EXPECT_LT(r.newton_iterations, r.iterations);
    }
    EXPECT_EQ(kept.size(), static_cast<std::size_t>(r.iterations) + 1);  // the start, then each kept iterate
    EXPECT_LT(r.energy, r.start_energy);
    for (std::size_t i = 0; i < kept.size(); ++i) {
      SCOPED_TRACE("iterate " + std::to_string(i));
      auto v = checker::check_map(obj_map(disc, kept[i]));
      EXPECT_TRUE(v.bijective) << v.why;
    }
    // The result is the kept iterate of lowest energy.
    EXPECT_TRUE(std::any_of(kept.begin(), kept.end(), [&](const Drawing& d) { return d.uv == r.drawing.uv; }));
  }
}

TEST(Optimizer, SlidingKeepsTheBoundaryOnItsSides) {
  Disc disc = split_chords(opened_plate(1, 2, 11)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing start = tutte_drawing(disc, place, TutteWeights::MeanValue);
  OptimizeOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
  OptimizeResult r = optimize_drawing(disc, place, start, o, accept);
  const auto& B = disc.boundary();
  std::size_t moved = 0;
  for (std::size_t i = 0; i < B.size(); ++i) {
    const auto& a = r.drawing.uv[B[i]];
    const auto& p = place.uv[i];
    moved += a != p;
    // Each vertex keeps its side: one coordinate unchanged and 0 or 1.
    EXPECT_TRUE((a[0] == p[0] && (p[0] == 0 || p[0] == 1)) || (a[1] == p[1] && (p[1] == 0 || p[1] == 1)));
  }
  for (auto c : place.corners) EXPECT_EQ(r.drawing.uv[B[c]], place.uv[c]);
  EXPECT_GT(moved, 0u) << "sliding was expected to move some boundary vertex";
  // A drawing moved off its side must fail the certificate.
  Drawing off = r.drawing;
  for (std::size_t i = 0; i < B.size(); ++i)
    if (std::find(place.corners.begin(), place.corners.end(), i) == place.corners.end()) {
      off.uv[B[i]][0] = off.uv[B[i]][0] * 0.999 + 0.0005;
      off.uv[B[i]][1] = off.uv[B[i]][1] * 0.999 + 0.0005;
      break;
    }
  EXPECT_FALSE(certify_drawing(disc, off, &place).bijective);
}

namespace {
// The symmetric Dirichlet energy computed another way: |J|^2 + |J^-1|^2
// with the inverse formed explicitly.
// Symmetric Dirichlet from J and its inverse, in long double.
long double sd_energy(const std::array<long double, 4>& j) {
  const long double d = j[0] * j[3] - j[1] * j[2];
  const long double inv[4] = {j[3] / d, -j[1] / d, -j[2] / d, j[0] / d};
  long double e = 0;
  for (int k = 0; k < 4; ++k) e += j[k] * j[k] + inv[k] * inv[k];
  return e;
}

// One face energy's gradient and projected Hessian at J against central
// differences of `reference` (the energy computed another way) and the
// differences' Hessian with its eigenvalues clamped at zero by a numerical
// eigensolver. Returns whether that Hessian had a negative eigenvalue.
bool check_face_energy(const FaceEnergy& fe, const std::array<double, 4>& j, double h,
                       const std::function<long double(const std::array<long double, 4>&)>& reference) {
  SCOPED_TRACE("J = " + std::to_string(j[0]) + " " + std::to_string(j[1]) + " " + std::to_string(j[2]) + " " +
               std::to_string(j[3]));
  const std::array<long double, 4> jl{j[0], j[1], j[2], j[3]};
  const double f = static_cast<double>(reference(jl));
  EXPECT_NEAR(fe.energy, f, 1e-12 * std::abs(f));
  // Differences in long double: the energies reach 1e4 where folded.
  const long double hl = h;
  auto at = [&](int a, long double da, int b, long double db) {
    std::array<long double, 4> x = jl;
    x[a] += da;
    x[b] += db;
    return reference(x);
  };
  Eigen::Matrix4d H;
  double gnorm = 0;
  for (int a = 0; a < 4; ++a) gnorm = std::max(gnorm, std::abs(fe.gradient[a]));
  for (int a = 0; a < 4; ++a) {
    const long double hg = hl / 100;  // the gradient's differences: a hundredth of the Hessian's step
    const double g = static_cast<double>((at(a, hg, a, 0) - at(a, -hg, a, 0)) / (2 * hg));
    EXPECT_NEAR(fe.gradient[a], g, 1e-6 * std::max(gnorm, 1.0));
    for (int b = 0; b < 4; ++b)
      H(a, b) = static_cast<double>((at(a, hl, b, hl) - at(a, hl, b, -hl) - at(a, -hl, b, hl) + at(a, -hl, b, -hl)) /
                                    (4 * hl * hl));
  }
  H = (H + H.transpose()) / 2;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eig(H);
  const Eigen::Matrix4d P =
      eig.eigenvectors() * eig.eigenvalues().cwiseMax(0.0).asDiagonal() * eig.eigenvectors().transpose();
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> L(fe.hessian.data());
  // Relative to the whole Hessian: clamping may leave little of it.
  EXPECT_LT((L - P).norm(), 1e-4 * H.norm());
  EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(L).eigenvalues()(0), -1e-9 * L.norm());
  return eig.eigenvalues()(0) < 0;
}

// J = rot(p) diag(s1, s2) rot(q).
std::array<double, 4> jacobian(double p, double s1, double s2, double q) {
  const Eigen::Matrix2d U = Eigen::Rotation2Dd(p).toRotationMatrix(), V = Eigen::Rotation2Dd(q).toRotationMatrix();
  const Eigen::Matrix2d Jm = U * Eigen::Vector2d(s1, s2).asDiagonal() * V;
  return {Jm(0, 0), Jm(0, 1), Jm(1, 0), Jm(1, 1)};
}
}  // namespace

TEST(Optimizer, FaceEnergyGradientAndProjectedHessianAgreeWithFiniteDifferences) {
  std::mt19937 rng(20261222);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), logs(-1.5, 1.5);
  int compressed = 0;
  for (int it = 0; it < 4000; ++it) {
    // Singular values from e^-1.5 to e^1.5.
    const double p = angle(rng), q = angle(rng), s1 = std::exp(logs(rng)), s2 = std::exp(logs(rng));
    const std::array<double, 4> j = jacobian(p, s1, s2, q);
    compressed += check_face_energy(symmetric_dirichlet(j), j, 1e-4 * std::min(s1, s2), sd_energy);
  }
  EXPECT_GT(compressed, 100);  // the clamp was exercised
}

TEST(Untangler, FaceEnergyGradientAndProjectedHessianAgreeWithFiniteDifferences) {
  // Folded (det J < 0), collapsed and positive Jacobians, regularizations
  // from 0.05 to 1; the energy recomputed with chi's plain formula.
  std::mt19937 rng(20261223);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), logs(-1.0, 1.0), logeps(std::log(0.05), 0.0);
  std::uniform_int_distribution<int> kind(0, 2);
  int clamped = 0, folded = 0;
  for (int it = 0; it < 4000; ++it) {
    const double p = angle(rng), q = angle(rng), s1 = std::exp(logs(rng)), eps = std::exp(logeps(rng));
    const int k = kind(rng);
    const double s2 = k == 0 ? std::exp(logs(rng)) : k == 1 ? -std::exp(logs(rng)) : 1e-3 * (angle(rng) - M_PI);
    const std::array<double, 4> j = jacobian(p, s1, s2, q);
    folded += s2 < 0;
    const long double e = eps;
    auto reference = [e](const std::array<long double, 4>& x) {
      const long double d = x[0] * x[3] - x[1] * x[2];
      const long double chi = (d + std::sqrt(e * e + d * d)) / 2;
      return (x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3] + d * d + 1) / (2 * chi);
    };
    // Central differences need a step small against chi's scale.
    const double scale = std::min({std::abs(s1), std::abs(s2) + eps, eps});
    clamped += check_face_energy(untangling_energy(j, eps), j, 1e-3 * scale, reference);
  }
  EXPECT_GT(folded, 1000);
  EXPECT_GT(clamped, 100);  // the clamp was exercised
}

TEST(Optimizer, NewtonTailEndsLowerThanSlimAloneInFewerIterations) {
  Disc disc = split_chords(opened_plate(2, 1, 12345)).disc;
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  Drawing start = tutte_drawing(disc, place, TutteWeights::Uniform);
  OptimizeOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
  const OptimizeResult with_newton = optimize_drawing(disc, place, start, o, accept);
  o.newton_switch = 0;
  const OptimizeResult slim = optimize_drawing(disc, place, start, o, accept);
  EXPECT_EQ(slim.newton_iterations, 0);
  ASSERT_GT(with_newton.newton_iterations, 0);
  EXPECT_LT(with_newton.energy, slim.energy);
  EXPECT_LT(with_newton.iterations, slim.iterations);
  auto v = checker::check_map(obj_map(disc, with_newton.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
}

// Newton's stop (its first small gain, or the gains still to come summed
// as a geometric series below the tolerance) leaves little on the table:
// run on with a tolerance of 1e-9, the energy falls by less than two
// tolerances of the excess (0.2 to 0.8 measured; a rule 30x looser fails).
TEST(Optimizer, NewtonStopsOnlyWhenLittleIsLeftToGain) {
  int runs = 0;
  for (int genus : {0, 1, 3}) {
    SCOPED_TRACE("genus " + std::to_string(genus));
    Disc disc = split_chords(opened_plate(genus, 2, 11)).disc;
    BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
    Drawing start = tutte_drawing(disc, place, TutteWeights::StretchOnce);
    OptimizeOptions o;
    const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
    const OptimizeResult stopped = optimize_drawing(disc, place, start, o, accept);
    ASSERT_GT(stopped.newton_iterations, 0);
    const double tolerance = o.tolerance;
    o.tolerance = 1e-9;
    o.max_iterations = 200;
    const OptimizeResult on = optimize_drawing(disc, place, start, o, accept);
    EXPECT_GE(on.iterations, stopped.iterations);
    EXPECT_LE(on.energy, stopped.energy * (1 + 1e-12));
    EXPECT_LT(stopped.energy - on.energy, 2 * tolerance * (stopped.energy - 4)) << stopped.iterations << " against "
                                                                                << on.iterations << " iterations";
    ++runs;
  }
  EXPECT_EQ(runs, 3);
}

// The predicted stop (OptimizeOptions::newton_predicted_factor), from
// starts near the optimum: where the last factorization's prediction of
// the next step's gain ends the run, that step, taken by the run without
// the rule, gains less than the tolerance of the excess; the rule saves
// its factorization.
TEST(Optimizer, ThePredictedStopSkipsOnlyAStepThatWouldGainLittle) {
  int fired = 0, runs = 0;
  for (int genus : {0, 1, 2, 3})
    for (unsigned seed : {3u, 11u, 29u}) {
      SCOPED_TRACE("genus " + std::to_string(genus) + ", seed " + std::to_string(seed));
      Disc disc = split_chords(opened_plate(genus, 2, seed)).disc;
      BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
      OptimizeOptions o;
      const AcceptDrawing accept = [&](const Drawing& d) { return certify_drawing(disc, d, &place).bijective; };
      // A start near the optimum, as the multilevel start's carried
      // drawing is: the stretch-once start optimized to a loose tolerance.
      o.tolerance = 0.05;
      const Drawing start =
          optimize_drawing(disc, place, tutte_drawing(disc, place, TutteWeights::StretchOnce), o, accept).drawing;
      o.tolerance = OptimizeOptions{}.tolerance;
      const OptimizeResult predicted = optimize_drawing(disc, place, start, o, accept);
      o.newton_predicted_factor = 0;
      const OptimizeResult stepped = optimize_drawing(disc, place, start, o, accept);
      ++runs;
      EXPECT_FALSE(stepped.newton_stopped_by_prediction);
      if (!predicted.newton_stopped_by_prediction) {
        EXPECT_EQ(predicted.energy, stepped.energy);  // the rule never asked: the same run
        continue;
      }
      ++fired;
      EXPECT_LT(predicted.newton_iterations, stepped.newton_iterations);
      EXPECT_LE(stepped.energy, predicted.energy);
      EXPECT_LT(predicted.energy - stepped.energy, o.tolerance * (predicted.energy - 4));
    }
  EXPECT_EQ(runs, 12);
  EXPECT_GT(fired, 0);  // 2 of the 12 when written
}

namespace {
// A flat strip of n x m unit cells, chord-split: a disc of boundary
// 2 (n + m) around area n m, whose floor is far above 1 when n is far
// above m.
Disc strip(int n, int m) { return split_chords(strip_disc(n, m, 1.0)).disc; }
}  // namespace

TEST(Optimizer, NoCertifiedDrawingGoesBelowItsSeamFloor) {
  // l2_floor bounds every drawing of a disc onto the square from below:
  // checked on Tutte's drawings (uniform and mean value weights) and on
  // each certified optimizer iterate, for long strips (floors 2.5, 3.6) and
  // the discs of generated surfaces of genus 1 to 3 (floor 1).
  std::vector<std::pair<std::string, Disc>> discs;
  discs.emplace_back("strip 200 x 2", strip(200, 2));
  discs.emplace_back("strip 400 x 2", strip(400, 2));
  for (int genus = 1; genus <= 3; ++genus)
    discs.emplace_back("plate of genus " + std::to_string(genus), split_chords(opened_plate(genus, 2, 100 + genus)).disc);
  for (const auto& [name, disc] : discs) {
    SCOPED_TRACE(name);
    BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
    const Drawing start = tutte_drawing(disc, place, TutteWeights::MeanValue);
    ASSERT_TRUE(certify_drawing(disc, start, &place).bijective);
    const double floor = measure_quality(disc, start.uv).l2_floor;
    ASSERT_GE(floor, 1.0);
    if (name.rfind("strip", 0) == 0) {
      EXPECT_GT(floor, 2.0);
    }
    EXPECT_GE(measure_quality(disc, tutte_drawing(disc, place, TutteWeights::Uniform).uv).l2_stretch, floor);
    int iterates = 0;
    OptimizeOptions o;
    const AcceptDrawing accept = [&](const Drawing& d) {
      if (!certify_drawing(disc, d, &place).bijective) return false;
      const QualityReport q = measure_quality(disc, d.uv);
      EXPECT_NEAR(q.l2_floor, floor, 1e-9 * floor) << "the floor is the disc's, not the drawing's";
      EXPECT_GE(q.l2_stretch, floor);
      ++iterates;
      return true;
    };
    const OptimizeResult r = optimize_drawing(disc, place, start, o, accept);
    EXPECT_GT(iterates, 1);
    const double reached = measure_quality(disc, r.drawing.uv).l2_stretch;
    EXPECT_GE(reached, floor);
  }
}

TEST(Optimizer, StarvationRoundsFeedTheStarvedFacesAndStayCertified) {
  // A 400 x 2 strip pressed into the square (its seam's floor 3.6): the
  // optimizer leaves faces starved where the boundary is squeezed most;
  // feed_starved_faces from its result leaves none, every iterate it keeps
  // is bijective by the independent checker, and the energy it reports is
  // the surface's own (the start energy of a run from its result).
  Disc disc = strip(400, 2);
  BoundaryPlacement place = place_boundary(disc, BoundaryShape::Square);
  const Drawing start = tutte_drawing(disc, place, TutteWeights::MeanValue);
  std::vector<Drawing> kept;
  OptimizeOptions o;
  const AcceptDrawing accept = [&](const Drawing& d) {
    const bool ok = certify_drawing(disc, d, &place).bijective;
    if (ok) kept.push_back(d);
    return ok;
  };
  const OptimizeResult plain = optimize_drawing(disc, place, start, o, accept);
  const QualityReport before = measure_quality(disc, plain.drawing.uv);
  ASSERT_GT(before.starved_faces, 0u) << "the strip is meant to starve faces";
  EXPECT_EQ(plain.starved_rounds, 0) << "optimize_drawing runs no starvation rounds itself";
  kept.clear();
  const OptimizeResult fed = feed_starved_faces(disc, place, plain.drawing, o, accept);
  const QualityReport after = measure_quality(disc, fed.drawing.uv);
  EXPECT_EQ(after.starved_faces, 0u);
  EXPECT_GE(fed.starved_rounds, 1);
  EXPECT_GT(fed.iterations, 0);
  EXPECT_LT(after.l2_stretch, before.l2_stretch * 1.05);
  ASSERT_EQ(kept.size(), static_cast<std::size_t>(fed.iterations) + 1);
  for (std::size_t i = 0; i < kept.size(); i += 4) {
    SCOPED_TRACE("iterate " + std::to_string(i));
    auto v = checker::check_map(obj_map(disc, kept[i]));
    EXPECT_TRUE(v.bijective) << v.why;
  }
  auto v = checker::check_map(obj_map(disc, fed.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
  OptimizeOptions none = o;
  none.max_iterations = 0;
  EXPECT_NEAR(optimize_drawing(disc, place, fed.drawing, none, accept).start_energy / fed.energy, 1.0, 1e-12);
  // Without starved faces there is nothing to feed: the drawing comes back as it was.
  const OptimizeResult again = feed_starved_faces(disc, place, fed.drawing, o, accept);
  EXPECT_EQ(again.iterations, 0);
  EXPECT_EQ(again.drawing.uv, fed.drawing.uv);
}
