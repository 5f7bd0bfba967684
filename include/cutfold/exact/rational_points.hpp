// Exact rational points in the plane with a double filter: the point layer
// of the overlay and of the correspondence check, whose points (crossings
// of two drawings' edges, barycentric combinations) are rationals that no
// double holds. Each point keeps its exact coordinates (GMP rationals), a
// double approximation and a bound on the approximation's error; orient()
// decides with doubles when the error bound allows and falls back to the
// rationals otherwise, so every answer is exact (proofs/filtered_orientation.md).
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <vector>

namespace cutfold {

// The sign of orient2d(a, b, c) = (b - a) x (c - a) when the double
// approximations, each coordinate within e of the exact one, decide it:
// +1 or -1; 0 when they do not (the caller then decides exactly). Never
// wrong when it answers (proofs/filtered_orientation.md). Cost: O(1).
int filtered_orient(const std::array<double, 2>& a, double ea, const std::array<double, 2>& b, double eb,
                    const std::array<double, 2>& c, double ec);

// The same computation's value and bound: |det - orient2d(a, b, c)| <= bound
// for the exact points (proofs/filtered_orientation.md).
struct OrientEstimate {
  double det = 0, bound = 0;
};
OrientEstimate orient_estimate(const std::array<double, 2>& a, double ea, const std::array<double, 2>& b, double eb,
                               const std::array<double, 2>& c, double ec);

// A bound on |x - d| for the double d that GMP's mpq_get_d returns for x
// (truncation: less than one unit in the last place).
double rounding_error(double d);

// Points whose exact coordinates are made on demand: a point added with
// add_double is exactly its doubles (made into rationals when first asked
// for); a point added with add_pending is known by its doubles and an error
// bound until the resolver, which the owner sets, gives its exact
// coordinates. Either way exact() and orient() answer exactly.
class RationalPoints {
 public:
  using Resolver = std::function<std::array<mpq_class, 2>(std::uint32_t)>;
  // A point given exactly; its doubles are the rationals rounded (GMP
  // truncates), with the error bound rounding_error. Returns its index.
  std::uint32_t add(mpq_class x, mpq_class y);
  // A point that doubles hold exactly (error bound 0).
  std::uint32_t add_double(double x, double y);
  // A point given exactly and with doubles known to be within `error` of it.
  std::uint32_t add(mpq_class x, mpq_class y, double dx, double dy, double error);
  // A point known by doubles within `error` of it; its exact coordinates come
  // from the resolver when a sign or exact() needs them.
  std::uint32_t add_pending(double dx, double dy, double error);
  void set_resolver(Resolver r) { resolver_ = std::move(r); }
  double error(std::uint32_t i) const { return e_[i]; }

  // Sign of orient2d(p[a], p[b], p[c]): +1 counter-clockwise, -1 clockwise,
  // 0 collinear. Exact: the double filter, then rationals.
  int orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const;
  // orient2d(p[a], p[b], p[c]) exactly: twice the signed area.
  mpq_class orient_value(std::uint32_t a, std::uint32_t b, std::uint32_t c) const;
  // Point i's exact coordinates (made now if need be); the reference stays
  // valid for the object's lifetime.
  const std::array<mpq_class, 2>& exact(std::uint32_t i) const;
  const std::array<double, 2>& approx(std::uint32_t i) const { return d_[i]; }
  std::size_t size() const { return d_.size(); }
  void reserve(std::size_t n);
  // How many orient() calls the doubles decided, and how many needed rationals.
  std::size_t filtered() const { return filtered_; }
  std::size_t exact_calls() const { return exact_; }

 private:
  static constexpr std::uint32_t kNoSlot = UINT32_MAX;
  std::uint32_t store(mpq_class x, mpq_class y) const;
  // Exact coordinates only for the points that have them so far: point i's
  // are store_[slot_[i]] (kNoSlot: not made yet; pending_ says which of
  // those need the resolver and which are their doubles).
  mutable std::vector<std::uint32_t> slot_;
  mutable std::deque<std::array<mpq_class, 2>> store_;  // a deque: growing it keeps references valid
  std::vector<std::uint8_t> pending_;
  std::vector<std::array<double, 2>> d_;
  std::vector<double> e_;
  Resolver resolver_;
  mutable std::size_t filtered_ = 0, exact_ = 0;
};

}  // namespace cutfold
