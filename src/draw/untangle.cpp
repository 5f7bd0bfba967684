// untangle_drawing (regularized barrier energy, projected Newton, a
// shrinking eps).
//
// Glossary:
//   coord[2v + r]  index among the unknowns of coordinate r (0 = u, 1 = v) of
//                  disc vertex v, or kFixed on the boundary
//   y         interleaved coordinates of every disc vertex (u at 2v, v at 2v + 1);
//             boundary entries never change
//   g         the energy's gradient over the unknowns
//   H         its Hessian with each face's 4x4 block (in J) projected to
//             positive semidefinite, lower triangle (pattern.matrix)
// Loop invariant: y holds the best iterate of the current round.
#include "cutfold/draw/untangle.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cutfold/error.hpp"
#include "cutfold/draw/detail/rest_shapes.hpp"

namespace cutfold {
namespace {
using detail::Mat2;
using detail::mul;

// chi(d, eps) = (d + sqrt(eps^2 + d^2)) / 2 without cancellation for d < 0.
double chi(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  return d >= 0 ? (d + r) / 2 : eps * eps / (2 * (r - d));
}
double chi_prime(double d, double eps) { return (1 + d / std::sqrt(eps * eps + d * d)) / 2; }

// chi''(d, eps).
double chi_second(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  return eps * eps / (2 * r * r * r);
}
}  // namespace

namespace {
// The untangler's systems on one disc: the free coordinates (interior
// vertices), the rest shapes, the pattern of the projected Hessian and its
// factorization; the regularized energy and its Newton steps.
class Untangler {
 public:
  Untangler(const Disc& disc, const detail::RestShapes& rs, const UntangleOptions& o, UntangleResult& res)
      : disc_(disc), dd_(disc.data()), nV_(disc.vertex_count()), nF_(dd_.triangles.size()), rs_(rs), o_(o), res_(res) {
    coord_.assign(2 * nV_, 0);
    for (auto b : dd_.boundary) coord_[2 * b] = coord_[2 * b + 1] = detail::kFixed;
    if (!o.movable.empty())
      for (std::size_t v = 0; v < nV_; ++v)
        if (!o.movable[v]) coord_[2 * v] = coord_[2 * v + 1] = detail::kFixed;
    for (auto& c : coord_)
      if (c != detail::kFixed) c = n_++;
    // The faces the unknowns move: all of them, or those with a movable
    // vertex (the others' energy is a constant, left out of the sums).
    for (std::size_t t = 0; t < nF_; ++t) {
      bool moves = o.movable.empty();
      for (std::uint32_t v : dd_.triangles[t]) moves = moves || coord_[2 * v] != detail::kFixed;
      if (moves) faces_.push_back(static_cast<std::uint32_t>(t));
    }
  }
  std::uint32_t unknowns() const { return n_; }

  // The smallest determinant over the faces, and how many are not positive.
  std::pair<double, std::size_t> min_det(const std::vector<double>& z) const {
    double m = std::numeric_limits<double>::infinity();
    std::size_t bad = 0;
    for (std::uint32_t t : faces_) {
      const double d = mul(detail::uv_edges(dd_.triangles[t], z), rs_.inverse[t]).det();
      m = std::min(m, d);
      bad += !(d > 0);
    }
    return std::pair{m, bad};
  }

  // The energy only (for the line search).
  double energy(const std::vector<double>& z, double eps) {
    ++res_.evaluations;
    double e = 0;
    for (std::uint32_t t : faces_) {
      const Mat2 J = mul(detail::uv_edges(dd_.triangles[t], z), rs_.inverse[t]);
      const double d = J.det();
      e += rs_.area[t] * (J.frob2() + d * d + 1) / (2 * chi(d, eps));
    }
    return e;
  }

  // The minimization of one round at eps: projected Newton steps with an
  // Armijo line search, from y (moved in place), until a step gains less
  // than the tolerance or max_steps. Returns the energy reached.
  double minimize(std::vector<double>& y, double eps) {
    prepare();
    double E = 0;
    for (int step = 0; step < o_.max_steps; ++step) {
      E = evaluate(y, eps);
      Eigen::VectorXd dir;
      if (!newton_direction(dir)) break;
      const double slope = g_.dot(dir);
      if (!(slope < 0)) break;
      double s = 1, En = E;
      bool moved = false;
      for (int tries = 0; tries < 40; ++tries, s /= 2) {
        trial_ = y;
        for (std::size_t v = 0; v < 2 * nV_; ++v)
          if (coord_[v] != detail::kFixed) trial_[v] += s * dir[coord_[v]];
        En = energy(trial_, eps);
        if (En <= E + 1e-4 * s * slope) {
          moved = true;
          break;
        }
      }
      if (!moved) break;
      ++res_.steps;
      y.swap(trial_);
      const double gain = E - En;
      E = En;
      if (gain <= o_.tolerance * std::abs(E)) break;
    }
    return E;
  }

 private:
  // The pattern and its analysis, once.
  void prepare() {
    if (prepared_) return;
    llt_.set_threads(o_.threads);
    pattern_ = detail::ordered_face_pattern(disc_, coord_, n_, llt_, o_.supernodal_unknowns);
    diagonal_ = detail::diagonal_slots(pattern_.matrix);
    g_.resize(n_);
    prepared_ = true;
  }

  // Energy, gradient over the unknowns, and the projected Hessian into the
  // pattern's matrix (untangling_energy per face).
  double evaluate(const std::vector<double>& z, double eps) {
    ++res_.evaluations;
    g_.setZero();
    std::fill(pattern_.matrix.valuePtr(), pattern_.matrix.valuePtr() + pattern_.matrix.nonZeros(), 0.0);
    double e = 0;
    for (std::uint32_t t : faces_) {
      const Mat2 J = mul(detail::uv_edges(dd_.triangles[t], z), rs_.inverse[t]);
      const FaceEnergy fe = untangling_energy({J.a, J.b, J.c, J.d}, eps);
      e += rs_.area[t] * fe.energy;
      detail::add_face_terms(pattern_, coord_, t, dd_.triangles[t], rs_.inverse[t], rs_.area[t], fe, g_);
    }
    return e;
  }

  // The Newton direction: a small multiple of the mean diagonal keeps the
  // projected Hessian (semidefinite) invertible, raised when the
  // factorization fails. False when none is found.
  bool newton_direction(Eigen::VectorXd& dir) {
    const std::uint32_t n = n_;
    double mean = 0;
    for (std::uint32_t k = 0; k < n; ++k) mean += pattern_.matrix.valuePtr()[diagonal_[k]];
    mean = std::max(mean / n, 1e-300);
    double shift = 1e-8 * mean;
    for (int tries = 0; tries < 8; ++tries, shift *= 100) {
      for (std::uint32_t k = 0; k < n; ++k) pattern_.matrix.valuePtr()[diagonal_[k]] += shift;
      llt_.factorize(pattern_.matrix);
      for (std::uint32_t k = 0; k < n; ++k) pattern_.matrix.valuePtr()[diagonal_[k]] -= shift;
      if (llt_.info() != Eigen::Success) continue;
      dir = llt_.solve(-g_);
      if (llt_.info() == Eigen::Success && dir.allFinite()) return true;
      dir.resize(0);
    }
    return false;
  }

  const Disc& disc_;
  const DiscData& dd_;
  const std::size_t nV_, nF_;
  const detail::RestShapes& rs_;
  const UntangleOptions& o_;
  UntangleResult& res_;
  std::vector<std::uint32_t> coord_;
  std::vector<std::uint32_t> faces_;  // the faces with a movable vertex
  std::uint32_t n_ = 0;
  bool prepared_ = false;
  detail::Cholesky llt_;
  detail::FacePattern pattern_;
  std::vector<std::uint32_t> diagonal_;
  Eigen::VectorXd g_;
  std::vector<double> trial_;
};
}  // namespace

UntangleResult untangle_drawing(const Disc& disc, const BoundaryPlacement& placement, const Drawing& start,
                                const UntangleOptions& o, const AcceptDrawing& accept, const Progress& progress) {
  const auto t_start = std::chrono::steady_clock::now();
  if (!accept) throw InternalError("untangle_drawing: no certificate to accept the result");
  if (start.uv.size() != disc.vertex_count() || !start.exact_uv.empty())
    throw InternalError("untangle_drawing: the start must be a double drawing of the disc");
  UntangleResult res;
  res.drawing = start;
  const detail::RestShapes rs = detail::rest_shapes(disc, placement);
  if (!rs.valid) return res;
  Untangler u(disc, rs, o, res);
  std::vector<double> y = detail::interleaved(start);
  auto [dmin, bad] = u.min_det(y);
  res.start_nonpositive = bad;
  if (u.unknowns() == 0) return res;
  double eps = std::max(1e-3, std::abs(std::min(dmin, 0.0)));
  int stuck = 0;  // rounds in a row whose non-positive triangles did not decrease
  for (int round = 0; round < o.max_rounds; ++round) {
    ++res.rounds;
    const double E_before = u.energy(y, eps);
    const double E = u.minimize(y, eps);
    const std::size_t before = bad;
    std::tie(dmin, bad) = u.min_det(y);
    if (progress)
      progress("round " + std::to_string(res.rounds) + ", " + std::to_string(res.steps) + " Newton steps, " +
               std::to_string(bad) + " triangles not yet positive");
    // Give up when the folded and collapsed triangles stop decreasing.
    stuck = bad < before ? 0 : stuck + 1;
    if (bad > 0 && stuck >= o.patience) break;
    if (bad == 0) {
      Drawing cand = detail::drawing_of(y, start.method);
      if (accept(cand)) {
        const bool polishing = res.untangled;
        res.drawing = std::move(cand);
        res.untangled = true;
        if (polishing) ++res.polished;
        if (res.polished >= o.polish_rounds || (polishing && !(E < 0.99 * E_before))) break;
      } else if (res.untangled) {
        break;  // keep the last accepted drawing
      }
    } else if (res.untangled) {
      break;
    }
    // Garanzha et al.'s schedule: sigma measures how much this round's
    // minimization achieved; mu = (1 - sigma) chi(d_min, eps) is the
    // target for the smallest determinant, and eps shrinks so that a
    // triangle at d_min reaches chi = mu (eps = 2 sqrt(mu (mu - d_min)));
    // with every determinant above mu, eps all but vanishes.
    const double sigma = std::max(1 - E / E_before, 0.1);
    const double mu = (1 - sigma) * chi(dmin, eps);
    eps = dmin < mu ? 2 * std::sqrt(mu * (mu - dmin)) : 1e-10;
  }
  if (!res.untangled) res.drawing = detail::drawing_of(y, start.method);
  res.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return res;
}

FaceEnergy untangling_energy(const std::array<double, 4>& j, double eps) {
  // With N = |J|^2 + d^2 + 1, h = 1 / (2 chi(d, eps)) and C = cof J (= dd/dJ):
  //   f = N h,  df = h dN + N h' C,  dN = 2 J + 2 d C;
  // as a function of a = |J|^2 and d: f_a = h, f_d = 2 d h + N h',
  // f_aa = 0, f_ad = h', f_dd = 2 h + 4 d h' + N h''.
  const Mat2 J{j[0], j[1], j[2], j[3]};
  const double d = J.det(), c = chi(d, eps), N = J.frob2() + d * d + 1;
  const double cp = chi_prime(d, eps), cpp = chi_second(d, eps);
  const double h = 1 / (2 * c), h1 = -cp / (2 * c * c), h2 = -cpp / (2 * c * c) + cp * cp / (c * c * c);
  const double C[4] = {J.d, -J.c, -J.b, J.a};
  FaceEnergy out;
  out.energy = N * h;
  for (int k = 0; k < 4; ++k) out.gradient[k] = h * (2 * j[k] + 2 * d * C[k]) + N * h1 * C[k];
  const Eigen::Matrix4d H =
      detail::projected_isotropic_hessian(J, {h, 2 * d * h + N * h1, 0, h1, 2 * h + 4 * d * h1 + N * h2});
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) out.hessian[4 * r + k] = H(r, k);
  return out;
}

}  // namespace cutfold
