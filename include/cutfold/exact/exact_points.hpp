// The exact point layer: exact predicates over an indexed set of points in
// the plane, on the two number types cutfold certifies: doubles (CGAL's
// filtered exact Epick predicates) and dyadics (FixedPointSet, GMP
// integers). Used by the drawing-order check and by certify_uv_map; CGAL
// stays inside the .cpp.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "cutfold/exact/dyadic.hpp"

namespace cutfold {

class ExactPoints {
 public:
  // The doubles, held by reference (they must outlive this object).
  explicit ExactPoints(const std::vector<std::array<double, 2>>& points);
  // Dyadics, brought to one exponent once (FixedPointSet). Throws
  // Unsupported when their exponents span more than 2^32 bits.
  explicit ExactPoints(const std::vector<std::array<Dyadic, 2>>& points);
  ~ExactPoints();
  ExactPoints(ExactPoints&&) noexcept;

  // Sign of orient2d(a, b, c): +1 counter-clockwise, -1 clockwise, 0
  // collinear (or two points equal). Exact.
  int orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const;
  int cmp_x(std::uint32_t a, std::uint32_t b) const;  // sign of x_a - x_b, exact
  int cmp_y(std::uint32_t a, std::uint32_t b) const;
  bool equal(std::uint32_t a, std::uint32_t b) const { return cmp_x(a, b) == 0 && cmp_y(a, b) == 0; }
  std::size_t size() const;
  // "double" or "dyadic".
  const char* arithmetic() const { return fixed_ ? "dyadic" : "double"; }

 private:
  const std::vector<std::array<double, 2>>* doubles_ = nullptr;
  std::unique_ptr<FixedPointSet> fixed_;
};

}  // namespace cutfold
