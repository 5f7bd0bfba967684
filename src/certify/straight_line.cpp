#include "cutfold/certify/straight_line.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/box_intersection_d.h>

#include <algorithm>

namespace cutfold {

StraightLineVerdict check_straight_line_drawing(const std::vector<std::array<double, 2>>& pos,
                                              const std::vector<std::array<std::uint32_t, 2>>& edges) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using P = K::Point_2;
  using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;
  StraightLineVerdict r;
  // Distinct positions.
  std::vector<std::uint32_t> order(pos.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return pos[a] < pos[b]; });
  for (std::size_t i = 1; i < order.size(); ++i)
    if (pos[order[i]] == pos[order[i - 1]]) {
      r.problem = "vertices " + std::to_string(order[i - 1]) + " and " + std::to_string(order[i]) + " are at one point";
      return r;
    }
  auto pt = [&](std::uint32_t v) { return P(pos[v][0], pos[v][1]); };
  std::vector<Box> boxes;
  boxes.reserve(edges.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const auto &a = pos[edges[i][0]], &b = pos[edges[i][1]];
    double lo[2] = {std::min(a[0], b[0]), std::min(a[1], b[1])};
    double hi[2] = {std::max(a[0], b[0]), std::max(a[1], b[1])};
    boxes.emplace_back(lo, hi, i);
  }
  bool plane = true;
  CGAL::box_self_intersection_d(
      boxes.begin(), boxes.end(),
      [&](const Box& x, const Box& y) {
        if (!plane) return;
        const auto &e = edges[x.info()], &f = edges[y.info()];
        std::uint32_t shared = UINT32_MAX;
        for (auto u : e)
          for (auto w : f)
            if (u == w) shared = u;
        bool bad = false;
        if (shared == UINT32_MAX) {
          bad = CGAL::do_intersect(K::Segment_2(pt(e[0]), pt(e[1])), K::Segment_2(pt(f[0]), pt(f[1])));
        } else {
          // Sharing an end: they may meet only there, so not collinear
          // pointing the same way.
          std::uint32_t a = e[0] == shared ? e[1] : e[0], b = f[0] == shared ? f[1] : f[0];
          bad = a == b || (CGAL::collinear(pt(a), pt(shared), pt(b)) &&
                           !CGAL::collinear_are_ordered_along_line(pt(a), pt(shared), pt(b)));
        }
        if (bad) {
          plane = false;
          r.problem = "edges " + std::to_string(x.info()) + " and " + std::to_string(y.info()) + " meet";
        }
      },
      std::ptrdiff_t(1), CGAL::Box_intersection_d::CLOSED);
  r.plane = plane;
  return r;
}

}  // namespace cutfold
