#include "cutfold/graph/skeleton.hpp"

#include <algorithm>
#include <string>

#include "cutfold/error.hpp"

namespace cutfold {

Skeleton skeleton_of(const Disc& disc) {
  const auto& d = disc.data();
  Skeleton s;
  s.vertices = disc.vertex_count();
  s.outer = d.boundary;
  s.triangles = d.triangles;
  // Edge ids by sorting the sides.
  struct Side {
    std::uint64_t key;
    std::uint32_t from, to;
  };
  std::vector<Side> sides;
  sides.reserve(3 * d.triangles.size());
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      sides.push_back({std::uint64_t(std::min(a, b)) << 32 | std::max(a, b), a, b});
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) { return x.key < y.key; });
  std::vector<std::uint64_t> keys;
  for (std::size_t i = 0; i < sides.size(); ++i)
    if (i == 0 || sides[i].key != sides[i - 1].key) {
      keys.push_back(sides[i].key);
      s.edges.push_back({static_cast<std::uint32_t>(sides[i].key >> 32), static_cast<std::uint32_t>(sides[i].key)});
    }
  auto edge_id = [&](std::uint32_t a, std::uint32_t b) {
    std::uint64_t k = std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
    return static_cast<std::uint32_t>(std::lower_bound(keys.begin(), keys.end(), k) - keys.begin());
  };
  // succ at v: for face (v, a, b), the neighbour after a is b. Stored per
  // vertex as (a, b) pairs, sorted for lookup.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> succ(s.vertices);
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) succ[t[k]].emplace_back(t[(k + 1) % 3], t[(k + 2) % 3]);
  std::vector<std::uint32_t> next_on_boundary(s.vertices, UINT32_MAX);
  for (std::size_t i = 0; i < d.boundary.size(); ++i)
    next_on_boundary[d.boundary[i]] = d.boundary[(i + 1) % d.boundary.size()];
  s.rotation.resize(s.vertices);
  for (std::uint32_t v = 0; v < s.vertices; ++v) {
    auto& sv = succ[v];
    std::sort(sv.begin(), sv.end());
    auto find = [&](std::uint32_t a) -> std::uint32_t {
      auto it = std::lower_bound(sv.begin(), sv.end(), std::make_pair(a, 0u));
      return it != sv.end() && it->first == a ? it->second : UINT32_MAX;
    };
    std::uint32_t start = next_on_boundary[v] != UINT32_MAX ? next_on_boundary[v] : sv.front().first;
    std::uint32_t a = start;
    for (std::size_t guard = 0; guard <= sv.size(); ++guard) {
      s.rotation[v].push_back(edge_id(v, a));
      std::uint32_t b = find(a);
      if (b == UINT32_MAX || b == start) break;  // end of a boundary fan, or the cycle closed
      a = b;
    }
    const std::size_t expected = sv.size() + (next_on_boundary[v] != UINT32_MAX ? 1 : 0);
    if (s.rotation[v].size() != expected)
      throw InternalError("skeleton_of: the faces around disc vertex " + std::to_string(v) + " do not form one fan");
  }
  return s;
}

}  // namespace cutfold
