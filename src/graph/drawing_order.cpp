#include "cutfold/graph/drawing_order.hpp"

#include "cutfold/exact/exact_points.hpp"

namespace cutfold {
namespace {

// The exact angular comparisons around a vertex.
EmbeddingVerdict check_orders(const Skeleton& s, const ExactPoints& num) {
  EmbeddingVerdict r;
  for (std::uint32_t v = 0; v < s.vertices; ++v) {
    const auto& rot = s.rotation[v];
    const std::size_t k = rot.size();
    // upper: the direction lies in [0, pi)
    auto upper = [&](std::uint32_t a) {
      int dy = num.cmp_y(a, v);
      return dy > 0 || (dy == 0 && num.cmp_x(a, v) > 0);
    };
    auto less = [&](std::uint32_t a, std::uint32_t b) {
      bool ua = upper(a), ub = upper(b);
      if (ua != ub) return ua;
      return num.orient(v, a, b) > 0;
    };
    std::vector<std::uint32_t> nb(k);
    for (std::size_t i = 0; i < k; ++i) {
      nb[i] = s.other(rot[i], v);
      if (num.cmp_x(nb[i], v) == 0 && num.cmp_y(nb[i], v) == 0) {
        r.problem = "vertex " + std::to_string(v) + " and its neighbour " + std::to_string(nb[i]) + " are drawn at one point";
        return r;
      }
    }
    std::size_t m = 0;
    for (std::size_t i = 1; i < k; ++i)
      if (less(nb[i], nb[m])) m = i;
    for (std::size_t i = 0; i + 1 < k; ++i) {
      std::uint32_t a = nb[(m + i) % k], b = nb[(m + i + 1) % k];
      if (!less(a, b)) {
        r.problem = "at vertex " + std::to_string(v) + " the drawn order of neighbours " + std::to_string(a) + " and " +
                    std::to_string(b) + " is not the rotation system's";
        return r;
      }
    }
  }
  r.ok = true;
  return r;
}

}  // namespace

EmbeddingVerdict drawing_realizes_rotation(const Skeleton& s, const Drawing& drawing) {
  if (!drawing.exact_uv.empty()) return check_orders(s, ExactPoints(drawing.exact_uv));
  return check_orders(s, ExactPoints(drawing.uv));
}

}  // namespace cutfold
