#include "cutfold/exact/exact_points.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

namespace cutfold {
namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
}

ExactPoints::ExactPoints(const std::vector<std::array<double, 2>>& points) : doubles_(&points) {}
ExactPoints::ExactPoints(const std::vector<std::array<Dyadic, 2>>& points)
    : fixed_(std::make_unique<FixedPointSet>(points)) {}
ExactPoints::~ExactPoints() = default;
ExactPoints::ExactPoints(ExactPoints&&) noexcept = default;

int ExactPoints::orient(std::uint32_t a, std::uint32_t b, std::uint32_t c) const {
  if (fixed_) return fixed_->orientation(a, b, c);
  const auto& p = *doubles_;
  return static_cast<int>(
      CGAL::orientation(K::Point_2(p[a][0], p[a][1]), K::Point_2(p[b][0], p[b][1]), K::Point_2(p[c][0], p[c][1])));
}

int ExactPoints::cmp_x(std::uint32_t a, std::uint32_t b) const {
  if (fixed_) return fixed_->compare_x(a, b);
  const auto& p = *doubles_;
  return (p[a][0] > p[b][0]) - (p[a][0] < p[b][0]);
}

int ExactPoints::cmp_y(std::uint32_t a, std::uint32_t b) const {
  if (fixed_) return fixed_->compare_y(a, b);
  const auto& p = *doubles_;
  return (p[a][1] > p[b][1]) - (p[a][1] < p[b][1]);
}

std::size_t ExactPoints::size() const { return fixed_ ? fixed_->size() : doubles_->size(); }

}  // namespace cutfold
