// skeleton_of.
//
// Glossary:
//   start, corner   per vertex v, corner[start[v] .. start[v+1]) lists the
//                   faces at v as pairs (a, b): the face (v, a, b), so b
//                   follows a counter-clockwise around v (a counting sort
//                   by vertex: linear).
//   edge ids        an edge {a, b} gets its id when first met from its
//                   smaller end; lookups scan the small bucket of that end.
#include "cutfold/graph/skeleton.hpp"

#include <algorithm>
#include <string>

#include "cutfold/error.hpp"

namespace cutfold {

Skeleton skeleton_of(const Disc& disc) {
  const auto& d = disc.data();
  Skeleton s;
  const std::size_t V = disc.vertex_count();
  s.vertices = V;
  s.outer = d.boundary;
  s.triangles = d.triangles;

  std::vector<std::uint32_t> start(V + 1, 0);
  for (const auto& t : d.triangles)
    for (auto v : t) ++start[v + 1];
  for (std::size_t v = 0; v < V; ++v) start[v + 1] += start[v];
  std::vector<std::pair<std::uint32_t, std::uint32_t>> corner(start[V]);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (const auto& t : d.triangles)
      for (int k = 0; k < 3; ++k) corner[fill[t[k]]++] = {t[(k + 1) % 3], t[(k + 2) % 3]};
  }
  // Edge ids: bucket by smaller end.
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> by_min(V);  // (larger end, id)
  auto edge_id = [&](std::uint32_t a, std::uint32_t b) {
    std::uint32_t lo = std::min(a, b), hi = std::max(a, b);
    for (const auto& [w, id] : by_min[lo])
      if (w == hi) return id;
    std::uint32_t id = static_cast<std::uint32_t>(s.edges.size());
    s.edges.push_back({lo, hi});
    by_min[lo].emplace_back(hi, id);
    return id;
  };
  std::vector<std::uint32_t> next_on_boundary(V, UINT32_MAX);
  for (std::size_t i = 0; i < d.boundary.size(); ++i)
    next_on_boundary[d.boundary[i]] = d.boundary[(i + 1) % d.boundary.size()];
  s.rotation.resize(V);
  for (std::uint32_t v = 0; v < V; ++v) {
    const auto* first = corner.data() + start[v];
    const std::size_t n = start[v + 1] - start[v];
    if (n == 0) throw InternalError("skeleton_of: disc vertex " + std::to_string(v) + " is in no face");
    auto follow = [&](std::uint32_t a) -> std::uint32_t {
      for (std::size_t i = 0; i < n; ++i)
        if (first[i].first == a) return first[i].second;
      return UINT32_MAX;
    };
    const bool on_boundary = next_on_boundary[v] != UINT32_MAX;
    const std::uint32_t begin = on_boundary ? next_on_boundary[v] : first[0].first;
    std::uint32_t a = begin;
    auto& rot = s.rotation[v];
    rot.reserve(n + 1);
    for (std::size_t guard = 0; guard <= n; ++guard) {
      rot.push_back(edge_id(v, a));
      std::uint32_t b = follow(a);
      if (b == UINT32_MAX || b == begin) break;  // end of a boundary fan, or the cycle closed
      a = b;
    }
    if (rot.size() != n + (on_boundary ? 1 : 0))
      throw InternalError("skeleton_of: the faces around disc vertex " + std::to_string(v) + " do not form one fan");
  }
  return s;
}

}  // namespace cutfold
