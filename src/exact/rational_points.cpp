// filtered_orient and RationalPoints. The error bound is derived in
// proofs/filtered_orientation.md; every term below is one of its terms.
#include "cutfold/exact/rational_points.hpp"

#include <cmath>
#include <stdexcept>

namespace cutfold {
namespace {

constexpr double kEps = 0x1p-53;                 // unit roundoff of round-to-nearest doubles
constexpr double kRel = kEps / (1 - kEps);       // |fl(x) - x| <= kRel |fl(x)|
constexpr double kTiny = 0x1p-1000;              // covers underflow in the few products below
constexpr double kSafety = 1 + 0x1p-40;          // covers the rounding of the bound's own sum

}  // namespace

OrientEstimate orient_estimate(const std::array<double, 2>& a, double ea, const std::array<double, 2>& b, double eb,
                               const std::array<double, 2>& c, double ec) {
  const double u1 = b[0] - a[0], v1 = c[1] - a[1];
  const double u2 = b[1] - a[1], v2 = c[0] - a[0];
  const double t1 = u1 * v1, t2 = u2 * v2;
  const double det = t1 - t2;
  // Errors of the four differences: their own rounding plus the inputs'.
  const double du1 = kRel * std::fabs(u1) + ea + eb, dv1 = kRel * std::fabs(v1) + ea + ec;
  const double du2 = kRel * std::fabs(u2) + ea + eb, dv2 = kRel * std::fabs(v2) + ea + ec;
  const double bound =
      kSafety * (kRel * std::fabs(det) + kRel * std::fabs(t1) + kRel * std::fabs(t2) + std::fabs(u1) * dv1 +
                 std::fabs(v1) * du1 + du1 * dv1 + std::fabs(u2) * dv2 + std::fabs(v2) * du2 + du2 * dv2) +
      kTiny;
  return {det, bound};
}

int filtered_orient(const std::array<double, 2>& a, double ea, const std::array<double, 2>& b, double eb,
                    const std::array<double, 2>& c, double ec) {
  const OrientEstimate o = orient_estimate(a, ea, b, eb, c, ec);
  if (!(std::fabs(o.det) > o.bound)) return 0;  // also for NaN: let the rationals decide
  return o.det > 0 ? 1 : -1;
}

double rounding_error(double d) { return std::ldexp(std::fabs(d), -52) + 0x1p-1074; }

std::uint32_t RationalPoints::add(mpq_class x, mpq_class y) {
  const double dx = x.get_d(), dy = y.get_d();
  return add(std::move(x), std::move(y), dx, dy, std::max(rounding_error(dx), rounding_error(dy)));
}

std::uint32_t RationalPoints::store(mpq_class x, mpq_class y) const {
  store_.push_back({std::move(x), std::move(y)});
  return static_cast<std::uint32_t>(store_.size() - 1);
}

std::uint32_t RationalPoints::add_double(double x, double y) {
  slot_.push_back(kNoSlot);
  pending_.push_back(0);
  d_.push_back({x, y});
  e_.push_back(0.0);
  return static_cast<std::uint32_t>(d_.size() - 1);
}

std::uint32_t RationalPoints::add(mpq_class x, mpq_class y, double dx, double dy, double error) {
  slot_.push_back(store(std::move(x), std::move(y)));
  pending_.push_back(0);
  d_.push_back({dx, dy});
  e_.push_back(error);
  return static_cast<std::uint32_t>(d_.size() - 1);
}

std::uint32_t RationalPoints::add_pending(double dx, double dy, double error) {
  slot_.push_back(kNoSlot);
  pending_.push_back(1);
  d_.push_back({dx, dy});
  e_.push_back(error);
  return static_cast<std::uint32_t>(d_.size() - 1);
}

const std::array<mpq_class, 2>& RationalPoints::exact(std::uint32_t i) const {
  if (slot_[i] == kNoSlot) {
    if (!pending_[i]) {
      slot_[i] = store(mpq_class(d_[i][0]), mpq_class(d_[i][1]));
    } else {
      if (!resolver_) throw std::logic_error("RationalPoints: a pending point and no resolver");
      auto xy = resolver_(i);
      slot_[i] = store(std::move(xy[0]), std::move(xy[1]));
    }
  }
  return store_[slot_[i]];
}

void RationalPoints::reserve(std::size_t n) {
  slot_.reserve(n);
  pending_.reserve(n);
  d_.reserve(n);
  e_.reserve(n);
}

mpq_class RationalPoints::orient_value(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
  const auto &p = exact(a), &q = exact(b), &r = exact(c);
  return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0]);
}

int RationalPoints::orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
  if (const int s = filtered_orient(d_[a], e_[a], d_[b], e_[b], d_[c], e_[c])) {
    ++filtered_;
    return s;
  }
  ++exact_;
  return sgn(orient_value(a, b, c));
}

}  // namespace cutfold
