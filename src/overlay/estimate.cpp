// estimate_crossings: the overlay's crossings counted in doubles, before it.
#include <CGAL/box_intersection_d.h>

#include <algorithm>
#include <map>
#include <utility>
#include <vector>

#include "cutfold/overlay/overlay.hpp"

namespace cutfold {
namespace {

using EdgeBox = CGAL::Box_intersection_d::Box_with_info_d<double, 2, std::size_t>;

// Each undirected edge of a disc once, as its two disc vertices.
std::vector<std::array<std::uint32_t, 2>> edges_of(const Disc& disc) {
  std::vector<std::array<std::uint32_t, 2>> e;
  for (const auto& t : disc.triangles())
    for (int k = 0; k < 3; ++k) e.push_back({std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])});
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

std::vector<EdgeBox> boxes_of(const std::vector<std::array<std::uint32_t, 2>>& e, const Drawing& d) {
  std::vector<EdgeBox> boxes;
  boxes.reserve(e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    const auto &p = d.uv[e[i][0]], &q = d.uv[e[i][1]];
    double lo[2] = {std::min(p[0], q[0]), std::min(p[1], q[1])}, hi[2] = {std::max(p[0], q[0]), std::max(p[1], q[1])};
    boxes.push_back(EdgeBox(lo, hi, i));
  }
  return boxes;
}

double orient(const std::array<double, 2>& a, const std::array<double, 2>& b, const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

struct Enough {};

}  // namespace

std::size_t estimate_crossings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db,
                               std::size_t stop_after) {
  const auto ea = edges_of(a), eb = edges_of(b);
  std::vector<EdgeBox> ba = boxes_of(ea, da), bb = boxes_of(eb, db);
  std::size_t count = 0;
  try {
    CGAL::box_intersection_d(
        ba.begin(), ba.end(), bb.begin(), bb.end(),
        [&](const EdgeBox& x, const EdgeBox& y) {
          const auto &p = da.uv[ea[x.info()][0]], &q = da.uv[ea[x.info()][1]];
          const auto &r = db.uv[eb[y.info()][0]], &s = db.uv[eb[y.info()][1]];
          const double o1 = orient(p, q, r), o2 = orient(p, q, s), o3 = orient(r, s, p), o4 = orient(r, s, q);
          if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
            if (++count > stop_after) throw Enough{};
        },
        std::ptrdiff_t(16), CGAL::Box_intersection_d::CLOSED);
  } catch (const Enough&) {
  }
  return count;
}

}  // namespace cutfold
