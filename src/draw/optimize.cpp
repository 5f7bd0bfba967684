// optimize_drawing (SLIM on the symmetric Dirichlet energy).
//
// Glossary:
//   coord[2v + r]  index of coordinate r (0 = u, 1 = v) of disc vertex v
//                  among the unknowns, or kNone when it is fixed (corners,
//                  a side's fixed coordinate, the whole boundary of a circle).
//   D[t]           2x2 rest matrix inverse of face t: J_t = X_t D[t], X_t
//                  the uv edge vectors (x2 - x1, x3 - x1) as columns.
//   area[t]        rest area of face t (surface scaled to the placement's area).
//   slot(t, i, j)  where the (i, j) entry of face t's 6x6 block goes in
//                  the compressed matrix's value array (-1: a fixed coordinate).
//   x              current doubles of every coordinate (fixed ones included).
// Loop invariant: x is a drawing that options.accept said yes to.
#include "cutfold/draw/optimize.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

#include "cutfold/error.hpp"
#include "cutfold/draw/detail/rest_shapes.hpp"

namespace cutfold {
namespace {

constexpr std::uint32_t kNone = detail::kFixed;

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

using detail::Mat2;
using detail::mul;
using detail::svd2;

}  // namespace

struct OptimizerSystem::Impl {
  const Disc* disc = nullptr;
  const BoundaryPlacement* placement = nullptr;
  std::vector<std::uint32_t> coord;  // see the glossary; in the factorization's order once `pattern` is made
  std::uint32_t n = 0;               // unknowns
  detail::RestShapes rest;
  detail::Cholesky cholesky;         // analysed for pattern.matrix (when n > 0 and rest.valid)
  detail::FacePattern pattern;
};

OptimizerSystem::OptimizerSystem() = default;
OptimizerSystem::OptimizerSystem(OptimizerSystem&&) noexcept = default;
OptimizerSystem& OptimizerSystem::operator=(OptimizerSystem&&) noexcept = default;
OptimizerSystem::~OptimizerSystem() = default;

OptimizerSystem prepare_optimizer(const Disc& disc, const BoundaryPlacement& placement, const OptimizeOptions& o) {
  OptimizerSystem system;
  system.impl_ = std::make_unique<OptimizerSystem::Impl>();
  OptimizerSystem::Impl& s = *system.impl_;
  s.disc = &disc;
  s.placement = &placement;
  const auto& dd = disc.data();
  const std::size_t nV = disc.vertex_count();

  // ---- Free coordinates.
  std::vector<std::uint32_t>& coord = s.coord;
  coord.assign(2 * nV, 0);
  const auto& B = dd.boundary;
  const std::size_t nb = B.size();
  for (std::size_t i = 0; i < nb; ++i) coord[2 * B[i]] = coord[2 * B[i] + 1] = kNone;
  if (o.free_boundary) {
    for (std::size_t i = 1; i < nb; ++i) coord[2 * B[i]] = coord[2 * B[i] + 1] = 0;
  } else if (o.slide_boundary && placement.shape == BoundaryShape::Square) {
    // Bottom and top (sides 0, 2) free u; right and left (1, 3) free v.
    const std::vector<int> side = square_sides(placement);
    for (std::size_t i = 0; i < nb; ++i)
      if (side[i] >= 0) coord[2 * B[i] + (side[i] % 2 == 0 ? 0 : 1)] = 0;
  }
  for (auto& c : coord)
    if (c != kNone) c = s.n++;
  if (s.n == 0) return system;

  // ---- Rest shapes, scaled so the surface's area is the placement's.
  s.rest = detail::rest_shapes(disc, placement);
  if (!s.rest.valid) return system;

  // ---- The matrix pattern, once: each face couples its six coordinates
  // (the unknowns renumbered in the factorization's order).
  s.cholesky.set_threads(o.threads);
  s.pattern = detail::ordered_face_pattern(disc, coord, s.n, s.cholesky, o.supernodal_unknowns);
  return system;
}

namespace {
// What a call runs: the whole optimization (then no starvation rounds), or
// the starvation rounds alone from a drawing already optimized.
enum class Run { Optimize, FeedStarved };

// One progress line per kept iterate.
void say_iteration(const Progress& progress, int iteration, double energy) {
  if (!progress) return;
  std::ostringstream s;
  s << "iteration " << iteration << ", energy " << energy << " (4 = isometric), certified";
  progress(s.str());
}

// metric_of: optimize_against_metric's metric (nullptr: the surface's own energy).
OptimizeResult run_optimizer(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                             const OptimizeOptions& o, OptimizerSystem::Impl* system, Run what,
                             const AcceptDrawing& accept, const Progress& progress,
                             const MetricOfDrawing* metric_of = nullptr);

// The symmetric square root of a 2x2 symmetric positive definite matrix
// {g11, g12, g22}: (G + sqrt(det G) I) / sqrt(tr G + 2 sqrt(det G)).
Mat2 symmetric_sqrt(const std::array<double, 3>& g) {
  const double s = std::sqrt(std::max(0.0, g[0] * g[2] - g[1] * g[1]));
  const double t = std::sqrt(std::max(1e-300, g[0] + g[2] + 2 * s));
  return Mat2{(g[0] + s) / t, g[1] / t, g[1] / t, (g[2] + s) / t};
}

// A face's energy terms in J' = L J taken back to J: gradient K^T g,
// Hessian K^T H K, K the 4x4 matrix of J -> L J on row-major entries
// (still positive semidefinite).
FaceEnergy pulled_back(const FaceEnergy& fe, const Mat2& L) {
  Eigen::Matrix4d K = Eigen::Matrix4d::Zero();
  const double l[2][2] = {{L.a, L.b}, {L.c, L.d}};
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j) K(2 * i + j, 2 * k + j) = l[i][k];
  const Eigen::Map<const Eigen::Vector4d> g(fe.gradient.data());
  const Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>> H(fe.hessian.data());
  FaceEnergy out;
  out.energy = fe.energy;
  const Eigen::Vector4d gj = K.transpose() * g;
  const Eigen::Matrix4d Hj = K.transpose() * H * K;
  for (int r = 0; r < 4; ++r) {
    out.gradient[r] = gj[r];
    for (int c = 0; c < 4; ++c) out.hessian[4 * r + c] = 0.5 * (Hj(r, c) + Hj(c, r));
  }
  return out;
}
}  // namespace

OptimizeResult optimize_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const OptimizeOptions& o, const AcceptDrawing& accept, const Progress& progress) {
  OptimizerSystem system = prepare_optimizer(disc, placement, o);
  return run_optimizer(disc, placement, start, o, system.impl_.get(), Run::Optimize, accept, progress);
}

OptimizeResult optimize_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const OptimizeOptions& o, OptimizerSystem system, const AcceptDrawing& accept,
                                const Progress& progress) {
  return run_optimizer(disc, placement, start, o, system.impl_.get(), Run::Optimize, accept, progress);
}

OptimizeResult feed_starved_faces(const Disc& disc, const BoundaryPlacement& placement, const Drawing& optimized,
                                  const OptimizeOptions& o, const AcceptDrawing& accept, const Progress& progress) {
  OptimizerSystem system = prepare_optimizer(disc, placement, o);
  return run_optimizer(disc, placement, optimized, o, system.impl_.get(), Run::FeedStarved, accept, progress);
}

OptimizeResult optimize_against_metric(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                       const MetricOfDrawing& metric, const OptimizeOptions& o,
                                       const AcceptDrawing& accept, const Progress& progress) {
  if (!metric) throw InternalError("optimize_against_metric: no metric");
  OptimizerSystem system = prepare_optimizer(disc, placement, o);
  return run_optimizer(disc, placement, start, o, system.impl_.get(), Run::Optimize, accept, progress, &metric);
}

namespace {
// One call of the optimizer: the state its phases share (the iterate x, its
// energy E, the faces' weights, the lowest kept iterate) and the phases,
// each a method: SLIM (progressive, then against the surface), projected
// Newton, the starvation rounds. Every kept iterate goes through
// keep_if_certified; the lowest-energy one is the result.
class OptimizerRun {
 public:
  OptimizerRun(const Disc& disc, const Drawing& start, const OptimizeOptions& o, OptimizerSystem::Impl& sys,
               const AcceptDrawing& accept, const Progress& progress, const MetricOfDrawing* metric_of)
      : dd_(disc.data()),
        nV_(disc.vertex_count()),
        nF_(dd_.triangles.size()),
        start_(start),
        o_(o),
        sys_(sys),
        accept_(accept),
        progress_(progress),
        metric_of_(metric_of),
        rs_(sys.rest),
        D_(rs_.inverse),
        area_(rs_.area),
        target_(rs_.target),
        logK_(std::log(o.progressive_bound)) {}

  OptimizeResult run(Run what, OptimizeResult res);

 private:
  Mat2 X_of(std::size_t t, const std::vector<double>& y) const { return detail::uv_edges(dd_.triangles[t], y); }
  void factors_at(const std::vector<double>& y, std::vector<Mat2>& out) const;
  double energy_against(const std::vector<double>& y, const std::vector<Mat2>& M, const std::vector<double>& w) const;
  double energy(const std::vector<double>& y);
  bool set_references(const std::vector<double>& y);
  double flip_free_bound(const std::vector<double>& y, const std::vector<double>& dir) const;
  bool keep_if_certified(const std::vector<double>& y);
  void note_kept();
  bool next_phase();
  enum class Next { Iterate, Stop, Newton };
  void slim_system(Eigen::VectorXd& rhs);
  Next slim_stopping_rules(double gain, double excess, bool on_surface);
  Next slim_iteration();
  void newton_steps();
  double predicted_gain(Eigen::VectorXd& g);
  std::size_t starved_faces(const std::vector<double>& y, std::vector<char>* low) const;
  void starvation_rounds();

  const DiscData& dd_;
  const std::size_t nV_, nF_;
  const Drawing& start_;
  const OptimizeOptions& o_;
  OptimizerSystem::Impl& sys_;
  const AcceptDrawing& accept_;
  const Progress& progress_;
  const MetricOfDrawing* metric_of_;  // optimize_against_metric's metric (nullptr: the surface's own energy)
  const detail::RestShapes& rs_;
  const std::vector<Mat2>& D_;
  // Each face's weight in the energy: its rest area, times the boost of the
  // starvation rounds once they run; `isometric_` is the energy of an
  // isometry, 4 per unit of weighted area.
  std::vector<double> area_;
  const double target_;
  double isometric_ = 4.0;
  // Against another metric: its factors L_t at the iterate x (the Newton
  // systems') and at the point the energy was last measured on.
  std::vector<Mat2> left_x_, left_y_;
  const std::vector<Mat2>* left_ = nullptr;  // the factors the energy uses, when against a metric
  // Progressive rest shapes (after Liu, Ye, Wang, Ma, Fu, Liu and Tong,
  // "Progressive parameterizations", 2018): face t's reference is the
  // surface triangle deformed by H = U diag(s1^a, s2^a) V, J = U diag(s1, s2) V
  // its current Jacobian, with a in [0, 1] the smallest exponent that leaves
  // J H^-1 (singular values s^(1-a)) within [1/K, K]. The SLIM system
  // against these references has weights bounded by K, however small the
  // faces of the start; a = 0 (the surface itself) once every face is
  // within the bound. A face's a never increases. Rest inverse D H^-1, rest area area * det H.
  std::vector<Mat2> Dp_;
  std::vector<double> areap_;
  const double logK_;
  std::vector<double> exponent_;  // a of each face's reference, never increasing

  OptimizeResult res_;
  std::vector<double> x_, y_;
  double E_ = 0;
  double lowest_ = 0;
  std::vector<std::array<double, 2>> lowest_uv_;
  // SLIM's phases: progressive (references within K of the iterate) until
  // its best surface energy stalls, then plain SLIM until it stalls; when a
  // cycle of both lowered the energy by more than 10 x tolerance and faces
  // are still beyond the bound, a new cycle starts from fresh references.
  // The surface's energy is not monotone over a progressive phase: the
  // kept iterate of lowest energy is the result.
  bool progressive_ = false;
  bool beyond_bound_ = false;  // some face's reference was not the surface, last time they were set
  double best_ = 0;            // the progressive phase's best surface energy
  int stale_ = 0;              // its iterations without improvement
  double cycle_start_ = 0;     // the energy when the last progressive phase began
  int small_ = 0;              // small gains in a row
  std::vector<double> surface_lowest_;  // `lowest_` after each kept iterate
};

void OptimizerRun::factors_at(const std::vector<double>& y, std::vector<Mat2>& out) const {
  const std::vector<std::array<double, 3>> m = (*metric_of_)(detail::drawing_of(y, start_.method));
  if (m.size() != nF_) throw InternalError("optimize_against_metric: one metric per face of the disc is needed");
  out.resize(nF_);
  for (std::size_t t = 0; t < nF_; ++t) out[t] = symmetric_sqrt(m[t]);
}

// Symmetric Dirichlet per unit area against the rest shapes (M, w).
double OptimizerRun::energy_against(const std::vector<double>& y, const std::vector<Mat2>& M,
                                    const std::vector<double>& w) const {
  double e = 0;
  for (std::size_t t = 0; t < nF_; ++t) {
    Mat2 J = mul(X_of(t, y), M[t]);
    if (left_) J = mul((*left_)[t], J);
    const double det = J.det();
    if (!(det > 0)) return std::numeric_limits<double>::infinity();
    const double f = J.frob2();
    e += w[t] * (f + f / (det * det));
  }
  return e / target_;
}

// The surface's energy; against a metric, measured with the metric of the
// drawing measured.
double OptimizerRun::energy(const std::vector<double>& y) {
  if (metric_of_) {
    factors_at(y, left_y_);
    left_ = &left_y_;
  }
  return energy_against(y, D_, area_);
}

// Sets the progressive references for the iterate y; true when every face
// is within the bound (the references are the surface).
bool OptimizerRun::set_references(const std::vector<double>& y) {
  bool reached = true;
  for (std::size_t t = 0; t < nF_; ++t) {
    const Mat2 J = mul(X_of(t, y), D_[t]);
    Mat2 U, V;
    double s1, s2;
    svd2(J, U, s1, s2, V);
    const double worst = std::max(std::abs(std::log(s1)), std::abs(std::log(s2)));
    // References only ever move towards the surface: a face the last step
    // squeezed further keeps its earlier exponent and pushes back.
    const double a = std::min(exponent_[t], worst > logK_ ? 1 - logK_ / worst : 0.0);
    exponent_[t] = a;
    if (a <= 0 || !(s2 > 0)) {
      Dp_[t] = D_[t];
      areap_[t] = area_[t];
      continue;
    }
    reached = false;
    const double h1 = std::pow(s1, a), h2 = std::pow(s2, a);
    // H^-1 = V^T diag(1/h1, 1/h2) U^T
    const Mat2 Hinv = mul(mul(Mat2{V.a, V.c, V.b, V.d}, Mat2{1 / h1, 0, 0, 1 / h2}), Mat2{U.a, U.c, U.b, U.d});
    Dp_[t] = mul(D_[t], Hinv);
    areap_[t] = area_[t] * h1 * h2;
  }
  return reached;
}

// The first s > 0 at which a triangle of y + s dir has zero area (Smith
// and Schaefer 2015: each signed area is a quadratic in s), at most 1 / 0.8.
double OptimizerRun::flip_free_bound(const std::vector<double>& y, const std::vector<double>& dir) const {
  double tmax = 1.0 / 0.8;
  for (std::size_t t = 0; t < nF_; ++t) {
    const Mat2 X = X_of(t, y), dX = X_of(t, dir);
    // det(X + s dX) = qa s^2 + qb s + qc, qc > 0.
    const double qa = dX.det(), qb = X.a * dX.d + dX.a * X.d - X.b * dX.c - dX.b * X.c, qc = X.det();
    double root = std::numeric_limits<double>::infinity();
    if (std::abs(qa) < 1e-300 * std::abs(qb) || qa == 0) {
      if (qb < 0) root = -qc / qb;
    } else {
      const double disc2 = qb * qb - 4 * qa * qc;
      if (disc2 >= 0) {
        const double sq = std::sqrt(disc2);
        // Stable roots: q = -(qb + sign(qb) sq) / 2; roots q / qa and qc / q.
        const double qq = -0.5 * (qb + (qb >= 0 ? sq : -sq));
        for (double r : {qq / qa, qq != 0 ? qc / qq : std::numeric_limits<double>::infinity()})
          if (r > 0) root = std::min(root, r);
      }
    }
    tmax = std::min(tmax, root);
  }
  return tmax;
}

// Whether the certificate accepts the drawing y; if it does, y becomes the
// result's drawing (the loop invariant's "accepted" iterate).
bool OptimizerRun::keep_if_certified(const std::vector<double>& y) {
  Drawing cand = detail::drawing_of(y, start_.method);
  const auto t0 = std::chrono::steady_clock::now();
  const bool ok = accept_(cand);
  res_.certify_ms += ms_since(t0);
  if (!ok) {
    ++res_.rejected;
    return false;
  }
  res_.drawing.uv = std::move(cand.uv);
  return true;
}

// A kept iterate of energy E_: every kept iterate is certified, so the
// lowest one may be returned.
void OptimizerRun::note_kept() {
  if (E_ < lowest_) {
    lowest_ = E_;
    lowest_uv_ = res_.drawing.uv;
  }
  ++res_.iterations;
  say_iteration(progress_, res_.iterations, E_);
}

// false: stop.
bool OptimizerRun::next_phase() {
  small_ = 0;
  if (progressive_) {
    progressive_ = false;
    return true;
  }
  if (o_.progressive_bound > 1 && beyond_bound_ && E_ < cycle_start_ * (1 - 10 * o_.tolerance)) {
    progressive_ = true;
    std::fill(exponent_.begin(), exponent_.end(), 1.0);
    best_ = cycle_start_ = E_;
    stale_ = 0;
    return true;
  }
  return false;
}

// SLIM's local step at x_ against the references (Dp_, areap_): per face
// its weights and target rotation, assembled into the pattern's matrix
// and `rhs` (fixed coordinates moved to the right-hand side).
void OptimizerRun::slim_system(Eigen::VectorXd& rhs) {
  const std::vector<std::uint32_t>& coord = sys_.coord;
  detail::FacePattern& pattern = sys_.pattern;
  Eigen::SparseMatrix<double>& K = pattern.matrix;
  std::fill(K.valuePtr(), K.valuePtr() + K.nonZeros(), 0.0);
  rhs.setZero();
  for (std::size_t t = 0; t < nF_; ++t) {
    const Mat2 J = mul(X_of(t, x_), Dp_[t]);
    Mat2 U, Vt;
    double s1, s2;
    svd2(J, U, s1, s2, Vt);
    // Symmetric Dirichlet per singular value: f(s) = s^2 + s^-2; SLIM's
    // weight w^2 = f'(s) / (2 (s - 1)) = (s + 1)(s^2 + 1) / s^3 (> 0).
    const double w1 = std::sqrt((s1 + 1) * (s1 * s1 + 1) / (s1 * s1 * s1));
    const double w2 = std::sqrt((s2 + 1) * (s2 * s2 + 1) / (s2 * s2 * s2));
    const Mat2 W = mul(mul(U, Mat2{w1, 0, 0, w2}), Mat2{U.a, U.c, U.b, U.d});
    const Mat2 R = mul(U, Vt);
    const Mat2 WR = mul(W, R);
    // Gradient coefficients: column j of J is sum_k g[k][j] x_k.
    const Mat2& M = Dp_[t];
    const double g[3][2] = {{-(M.a + M.c), -(M.b + M.d)}, {M.a, M.b}, {M.c, M.d}};
    const auto& tri = dd_.triangles[t];
    // Residual (i, j): sum_r W_ir sum_k g[k][j] x^(r)_k - (W R)_ij over the
    // six coordinates (k + 3 r).
    const double Wm[2][2] = {{W.a, W.b}, {W.c, W.d}};
    const double WRm[2][2] = {{WR.a, WR.b}, {WR.c, WR.d}};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        double a[6];
        for (int r = 0; r < 2; ++r)
          for (int k = 0; k < 3; ++k) a[k + 3 * r] = Wm[i][r] * g[k][j];
        double b = WRm[i][j];
        // Fixed coordinates move to the right-hand side.
        for (int p = 0; p < 6; ++p) {
          const std::uint32_t cp = coord[2 * tri[p % 3] + p / 3];
          if (cp == kNone) b -= a[p] * x_[2 * tri[p % 3] + p / 3];
        }
        for (int p = 0; p < 6; ++p) {
          const std::uint32_t cp = coord[2 * tri[p % 3] + p / 3];
          if (cp == kNone) continue;
          rhs[cp] += areap_[t] * a[p] * b;
          for (int q = 0; q < 6; ++q) {
            const int s = pattern.slot(t, p, q);
            if (s >= 0) K.valuePtr()[s] += areap_[t] * a[p] * a[q];
          }
        }
      }
  }
}

// SLIM's stopping rules after a kept step that gained `gain` with
// `excess` over the isometric energy before it.
OptimizerRun::Next OptimizerRun::slim_stopping_rules(double gain, double excess, bool on_surface) {
  if (o_.newton_switch > 0 && E_ < o_.newton_below && gain < o_.newton_switch * std::max(excess, 1e-12))
    return Next::Newton;
  if (o_.window > 0) {
    surface_lowest_.push_back(lowest_);
    const std::size_t w = static_cast<std::size_t>(o_.window);
    if (surface_lowest_.size() > w) {
      const double then = surface_lowest_[surface_lowest_.size() - 1 - w];
      if (then - lowest_ < o_.window_gain * std::max(then - isometric_, 1e-12)) return Next::Stop;
    }
  }
  // A step cut short by the flip barrier gains little and the next may
  // gain much: stop after `patience` small gains in a row of the
  // surface's energy. While references are intermediate, a stall ends
  // the progressive phase instead, and plain SLIM against the surface
  // finishes (faces that must stay distorted, near cones, would keep
  // their references off the surface for ever).
  if (progressive_ && !on_surface) {
    // The surface's energy is not monotone while references move: the
    // phase ends when its best value has not improved for 4 x patience.
    if (best_ - E_ > o_.tolerance * std::max(best_ - isometric_, 1e-12)) {
      best_ = E_;
      stale_ = 0;
    } else if (o_.degenerate_energy > 0 && best_ > o_.degenerate_energy) {
      // A degenerate start whose energy climbs again: the caller polishes it.
      if (++stale_ >= o_.patience) return Next::Stop;
    } else if (++stale_ >= 4 * o_.patience) {
      next_phase();
    }
    return Next::Iterate;
  }
  small_ = gain < o_.tolerance * std::max(excess, 1e-12) ? small_ + 1 : 0;
  if (small_ >= o_.patience && !next_phase()) return Next::Stop;
  return Next::Iterate;
}

// One SLIM iteration: references, the local step (per face, SLIM's weights
// and target rotation), the global solve, the largest flip-free step
// backtracked on energy and kept only when certified; then the stopping
// rules.
OptimizerRun::Next OptimizerRun::slim_iteration() {
  const std::vector<std::uint32_t>& coord = sys_.coord;
  Eigen::SparseMatrix<double>& K = sys_.pattern.matrix;
  // ---- References (the surface itself when every face is within the bound).
  auto t0 = std::chrono::steady_clock::now();
  const bool on_surface = progressive_ ? set_references(x_) : true;
  if (progressive_) beyond_bound_ = !on_surface;
  const double Eref = on_surface ? E_ : energy_against(x_, Dp_, areap_);
  Eigen::VectorXd rhs(sys_.n);
  slim_system(rhs);
  res_.assemble_ms += ms_since(t0);
  // ---- Global step.
  detail::Cholesky& ldlt = sys_.cholesky;
  t0 = std::chrono::steady_clock::now();
  ldlt.factorize(K);
  res_.factor_ms += ms_since(t0);
  if (ldlt.info() != Eigen::Success) return next_phase() ? Next::Iterate : Next::Stop;
  t0 = std::chrono::steady_clock::now();
  Eigen::VectorXd sol = ldlt.solve(rhs);
  res_.solve_ms += ms_since(t0);

  // ---- Direction, the largest flip-free step, backtracking on energy.
  std::vector<double> dir(2 * nV_, 0.0);
  for (std::size_t c = 0; c < 2 * nV_; ++c)
    if (coord[c] != kNone) dir[c] = sol[coord[c]] - x_[c];
  const double tmax = flip_free_bound(x_, dir);
  double step = 0.8 * tmax;
  bool kept = false;
  double Enew = E_;
  for (int tries = 0; tries < 40 && step > 1e-14; ++tries) {
    for (std::size_t c = 0; c < 2 * nV_; ++c) y_[c] = coord[c] == kNone ? x_[c] : x_[c] + step * dir[c];
    // Descent on the energy the step was built for: against this
    // iteration's references, the surface's once they are reached.
    Enew = on_surface ? energy(y_) : energy_against(y_, Dp_, areap_);
    if (!(Enew < (on_surface ? E_ : Eref))) {
      step /= 2;
      continue;
    }
    if (!keep_if_certified(y_)) {
      step /= 2;
      continue;
    }
    kept = true;
    break;
  }
  if (!kept) return next_phase() ? Next::Iterate : Next::Stop;
  x_.swap(y_);
  if (!on_surface) Enew = energy(x_);
  const double gain = E_ - Enew, excess = E_ - isometric_;
  E_ = Enew;
  res_.energy = E_;
  note_kept();
  return slim_stopping_rules(gain, excess, on_surface);
}

// ---- Projected Newton on the surface's energy: per face the gradient and
// the positive semidefinite Hessian in J (symmetric_dirichlet), through
// J = X D to its six coordinates, into the same pattern; a small multiple
// of the mean diagonal keeps the sum definite. Each step is the flip-free
// bound's (at most the whole Newton step), halved until the energy drops
// enough (Armijo) and the certificate accepts it.
void OptimizerRun::newton_steps() {
  const std::vector<std::uint32_t>& coord = sys_.coord;
  const std::uint32_t n = sys_.n;
  detail::FacePattern& pattern = sys_.pattern;
  Eigen::SparseMatrix<double>& K = pattern.matrix;
  detail::Cholesky& ldlt = sys_.cholesky;
  const std::vector<std::uint32_t> diagonal = detail::diagonal_slots(K);
  Eigen::VectorXd g(n);
  int slow = 0;
  double previous_gain = 0;  // the last kept Newton step's
  while (res_.iterations < o_.max_iterations) {
    auto t0 = std::chrono::steady_clock::now();
    g.setZero();
    std::fill(K.valuePtr(), K.valuePtr() + K.nonZeros(), 0.0);
    for (std::size_t t = 0; t < nF_; ++t) {
      const Mat2 J = mul(X_of(t, x_), D_[t]);
      FaceEnergy fe;
      if (metric_of_) {
        const Mat2 LJ = mul(left_x_[t], J);
        fe = pulled_back(symmetric_dirichlet({LJ.a, LJ.b, LJ.c, LJ.d}), left_x_[t]);
      } else {
        fe = symmetric_dirichlet({J.a, J.b, J.c, J.d});
      }
      detail::add_face_terms(pattern, coord, t, dd_.triangles[t], D_[t], area_[t], fe, g);
    }
    double mean = 0;
    for (std::uint32_t k = 0; k < n; ++k) mean += K.valuePtr()[diagonal[k]];
    const double shift = 1e-8 * std::max(mean / n, 1e-300);
    for (std::uint32_t k = 0; k < n; ++k) K.valuePtr()[diagonal[k]] += shift;
    res_.assemble_ms += ms_since(t0);
    t0 = std::chrono::steady_clock::now();
    ldlt.factorize(K);
    res_.factor_ms += ms_since(t0);
    if (ldlt.info() != Eigen::Success) break;
    t0 = std::chrono::steady_clock::now();
    const Eigen::VectorXd sol = ldlt.solve(-g);
    res_.solve_ms += ms_since(t0);
    if (!sol.allFinite()) break;
    std::vector<double> dir(2 * nV_, 0.0);
    double slope = 0;  // of the energy per unit area along dir
    for (std::size_t c = 0; c < 2 * nV_; ++c)
      if (coord[c] != kNone) dir[c] = sol[coord[c]], slope += g[coord[c]] * sol[coord[c]];
    slope /= target_;
    if (!(slope < 0)) break;
    double step = std::min(1.0, 0.8 * flip_free_bound(x_, dir));
    bool kept = false;
    double Enew = E_;
    int tries = 0;
    for (; tries < 40 && step > 1e-14; ++tries, step /= 2) {
      for (std::size_t c = 0; c < 2 * nV_; ++c) y_[c] = coord[c] == kNone ? x_[c] : x_[c] + step * dir[c];
      Enew = energy(y_);
      if (!(Enew < E_ && Enew <= E_ + 1e-4 * step * slope)) continue;
      if (!keep_if_certified(y_)) continue;
      kept = true;
      break;
    }
    if (!kept) break;
    x_.swap(y_);
    if (metric_of_) left_x_.swap(left_y_);  // the accepted trial was the last one measured
    const double gain = E_ - Enew, excess = E_ - isometric_;
    E_ = res_.energy = Enew;
    ++res_.newton_iterations;
    note_kept();
    slow = gain < o_.tolerance * std::max(excess, 1e-12) ? slow + 1 : 0;
    if (slow >= o_.newton_patience) break;
    // The gains still to come, a geometric series at the last ratio,
    // already below the tolerance: stop (OptimizeOptions::newton_patience).
    if (previous_gain > 0 && gain < previous_gain) {
      const double ratio = gain / previous_gain;
      if (gain * ratio / (1 - ratio) < o_.tolerance * std::max(E_ - isometric_, 1e-12)) break;
    }
    // The next step's gain as this factorization predicts it, below the
    // tolerance with room to spare: stop without it (newton_predicted_factor).
    if (o_.newton_predicted_factor > 0 && tries == 0 && step == 1.0 &&
        gain < 10 * o_.tolerance * std::max(excess, 1e-12) &&
        o_.newton_predicted_factor * predicted_gain(g) < o_.tolerance * std::max(E_ - isometric_, 1e-12)) {
      res_.newton_stopped_by_prediction = true;
      break;
    }
    previous_gain = gain;
  }
}

// The gain of the next Newton step as the last factorization predicts it
// at the iterate x: its quadratic model's 1/2 g^T H^-1 g per unit area,
// g the energy's gradient at x (into `g`). One gradient and one solve.
double OptimizerRun::predicted_gain(Eigen::VectorXd& g) {
  const auto t0 = std::chrono::steady_clock::now();
  g.setZero();
  for (std::size_t t = 0; t < nF_; ++t) {
    const Mat2 J = mul(X_of(t, x_), D_[t]);
    std::array<double, 4> df;
    if (metric_of_) {
      const Mat2 LJ = mul(left_x_[t], J);
      df = pulled_back(symmetric_dirichlet({LJ.a, LJ.b, LJ.c, LJ.d}), left_x_[t]).gradient;
    } else {
      df = symmetric_dirichlet_gradient({J.a, J.b, J.c, J.d});
    }
    detail::add_face_gradient(sys_.coord, dd_.triangles[t], D_[t], area_[t], df, g);
  }
  const Eigen::VectorXd s = sys_.cholesky.solve(g);
  res_.solve_ms += ms_since(t0);
  const double p = 0.5 * g.dot(s) / target_;
  return std::isfinite(p) ? p : std::numeric_limits<double>::infinity();
}

// The starved faces of y (uv share below 1/100 of their surface share; the
// rest shapes' total is the placement's area, so the ratio is uv area over
// rest area), and in `low` every face below twice that.
std::size_t OptimizerRun::starved_faces(const std::vector<double>& y, std::vector<char>* low) const {
  std::size_t count = 0;
  for (std::size_t t = 0; t < nF_; ++t) {
    const double ratio = X_of(t, y).det() / 2 / rs_.area[t];
    if (ratio < 0.01) ++count;
    if (low) (*low)[t] = ratio < 0.02;
  }
  return count;
}

// ---- Starvation rounds (OptimizeOptions::starved_rounds): the starved
// faces and every face below twice that get their weight in the energy
// multiplied by starved_boost, and Newton goes on from the result. A round
// is kept only when it leaves fewer starved faces.
void OptimizerRun::starvation_rounds() {
  // x_, E_ and res_ are still the start's: nothing ran before.
  std::vector<char> low(nF_, 0);
  std::size_t starved = starved_faces(x_, &low);
  for (int round = 0; round < o_.starved_rounds && starved > 0 && res_.iterations < o_.max_iterations; ++round) {
    const std::vector<std::array<double, 2>> before = res_.drawing.uv;
    double weighted = 0, plain = 0;
    for (std::size_t t = 0; t < nF_; ++t) {
      if (low[t]) area_[t] *= o_.starved_boost;
      weighted += area_[t];
      plain += rs_.area[t];
    }
    isometric_ = 4.0 * weighted / plain;
    E_ = lowest_ = res_.energy = energy(x_);
    lowest_uv_ = res_.drawing.uv;
    newton_steps();
    if (lowest_ < res_.energy) {
      res_.drawing.uv = lowest_uv_;
      res_.energy = lowest_;
    }
    std::vector<double> y_new = detail::interleaved(res_.drawing);
    std::vector<char> low_new(nF_, 0);
    const std::size_t now = starved_faces(y_new, &low_new);
    ++res_.starved_rounds;
    if (now >= starved) {  // no better: the drawing before it (the weights are reset below)
      res_.drawing.uv = before;
      break;
    }
    starved = now;
    x_.swap(y_new);
    low.swap(low_new);
  }
  // The energy reported is the surface's, whatever the weights were.
  if (res_.starved_rounds > 0) {
    area_ = rs_.area;
    res_.energy = energy(detail::interleaved(res_.drawing));
    lowest_ = res_.energy;
  }
}

OptimizeResult OptimizerRun::run(Run what, OptimizeResult res) {
  res_ = std::move(res);
  x_ = detail::interleaved(start_);
  y_.assign(2 * nV_, 0.0);
  E_ = energy(x_);
  left_x_ = left_y_;
  res_.start_energy = res_.energy = E_;
  lowest_ = E_;
  lowest_uv_ = res_.drawing.uv;
  progressive_ = beyond_bound_ = o_.progressive_bound > 1;
  best_ = cycle_start_ = E_;
  // SLIM hands over to projected Newton (or Newton starts: newton_from_start).
  // Against another metric (optimize_against_metric), Newton alone.
  bool newton = metric_of_ || (o_.newton_from_start && o_.newton_switch > 0 && E_ < o_.newton_below);
  if (what == Run::Optimize) {
    if (!newton) {
      // SLIM's references, made only when SLIM runs: Newton from the start
      // does without these 48 bytes a face.
      Dp_ = D_;
      areap_ = area_;
      exponent_.assign(nF_, 1.0);
    }
    for (int it = 0; it < o_.max_iterations && !newton; ++it) {
      const Next next = slim_iteration();
      if (next == Next::Stop) break;
      if (next == Next::Newton) newton = true;
    }
    if (newton) newton_steps();
  }
  if (what == Run::FeedStarved && o_.starved_rounds > 0) starvation_rounds();
  if (lowest_ < res_.energy) {
    res_.drawing.uv = std::move(lowest_uv_);
    res_.energy = lowest_;
  }
  if (const detail::Cholesky::Split sp = sys_.cholesky.split(); sp.used) {
    res_.factor_share_first = sp.first;
    res_.factor_share_second = sp.second;
    res_.factor_share_after = sp.top;
  }
  return std::move(res_);
}

OptimizeResult run_optimizer(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                             const OptimizeOptions& o, OptimizerSystem::Impl* system, Run what,
                             const AcceptDrawing& accept, const Progress& progress,
                             const MetricOfDrawing* metric_of) {
  const std::size_t nV = disc.vertex_count();
  if (!system || system->disc != &disc || system->placement != &placement)
    throw InternalError("optimize_drawing: the system was prepared for another disc or placement");
  if (!accept) throw InternalError("optimize_drawing: no certificate to accept iterates");
  if (start.uv.size() != nV || !start.exact_uv.empty())
    throw InternalError("optimize_drawing: the start must be a double drawing of the disc");
  OptimizeResult res;
  res.drawing = start;
  if (!accept(start)) throw InternalError("optimize_drawing: the start drawing is not certified");
  if (system->n == 0 || !system->rest.valid) return res;
  return OptimizerRun(disc, start, o, *system, accept, progress, metric_of).run(what, std::move(res));
}

}  // namespace

std::array<double, 4> symmetric_dirichlet_gradient(const std::array<double, 4>& j) {
  // df = 2 (1 + d^-2) J - 2 a d^-3 C, a = |J|^2, d = det J, C = cof J.
  const Mat2 J{j[0], j[1], j[2], j[3]};
  const double d = J.det(), a = J.frob2();
  const double id = 1 / d, id2 = id * id, id3 = id2 * id;
  const double C[4] = {J.d, -J.c, -J.b, J.a};
  std::array<double, 4> g;
  for (int k = 0; k < 4; ++k) g[k] = 2 * (1 + id2) * j[k] - 2 * a * id3 * C[k];
  return g;
}

FaceEnergy symmetric_dirichlet(const std::array<double, 4>& j) {
  // f = a (1 + d^-2) with a = |J|^2, d = det J, C = cof J (= dd/dJ):
  //   df = 2 (1 + d^-2) J - 2 a d^-3 C;
  //   f_a = 1 + d^-2, f_d = -2 a d^-3, f_aa = 0, f_ad = -2 d^-3, f_dd = 6 a d^-4.
  const Mat2 J{j[0], j[1], j[2], j[3]};
  const double d = J.det(), a = J.frob2();
  const double id = 1 / d, id2 = id * id, id3 = id2 * id;
  FaceEnergy out;
  out.energy = a * (1 + id2);
  out.gradient = symmetric_dirichlet_gradient(j);
  const Eigen::Matrix4d H =
      detail::projected_isotropic_hessian(J, {1 + id2, -2 * a * id3, 0, -2 * id3, 6 * a * id2 * id2});
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) out.hessian[4 * r + k] = H(r, k);
  return out;
}

double symmetric_dirichlet_energy(const Disc& disc, const BoundaryPlacement& placement, const Drawing& drawing) {
  const detail::RestShapes rest = detail::rest_shapes(disc, placement);
  if (!rest.valid) return std::numeric_limits<double>::infinity();
  const std::vector<double> y = detail::interleaved(drawing);
  const auto& triangles = disc.data().triangles;
  double e = 0;
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    const detail::Mat2 J = detail::mul(detail::uv_edges(triangles[t], y), rest.inverse[t]);
    const double det = J.det();
    if (!(det > 0)) return std::numeric_limits<double>::infinity();
    const double f = J.frob2();
    e += rest.area[t] * (f + f / (det * det));
  }
  return e / rest.target;
}

}  // namespace cutfold
