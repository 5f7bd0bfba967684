#include "cutfold/cut/disc.hpp"

#include <algorithm>
#include <numeric>
#include <string>
#include <unordered_map>

#include "cutfold/error.hpp"

namespace cutfold {

std::string disc_problem(const std::vector<std::array<std::uint32_t, 3>>& T, std::size_t V,
                         std::vector<std::uint32_t>* loop) {
  const std::size_t F = T.size();
  if (F == 0) return "it has no faces";
  // Directed sides sorted by undirected key: a counting sort on the smaller
  // end (linear), then each vertex's few sides by the larger end.
  struct Side {
    std::uint64_t key;
    std::uint32_t from, to, tri;
  };
  std::vector<char> used(V, 0);
  std::vector<std::uint32_t> first(V + 1, 0);  // sides with smaller end v: first[v] .. first[v + 1] - 1
  for (std::uint32_t t = 0; t < F; ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = T[t][k], b = T[t][(k + 1) % 3];
      if (a >= V || b >= V) return "face " + std::to_string(t) + " uses a missing vertex";
      if (a == b) return "face " + std::to_string(t) + " repeats a vertex";
      used[a] = 1;
      ++first[std::min(a, b) + 1];
    }
  for (std::size_t v = 0; v < V; ++v)
    if (!used[v]) return "vertex " + std::to_string(v) + " is in no face";
  for (std::size_t v = 0; v < V; ++v) first[v + 1] += first[v];
  std::vector<Side> sides(3 * F);
  {
    std::vector<std::uint32_t> next(first.begin(), first.end() - 1);
    for (std::uint32_t t = 0; t < F; ++t)
      for (int k = 0; k < 3; ++k) {
        const std::uint32_t a = T[t][k], b = T[t][(k + 1) % 3];
        sides[next[std::min(a, b)]++] = {std::uint64_t(std::min(a, b)) << 32 | std::max(a, b), a, b, t};
      }
  }
  for (std::size_t v = 0; v < V; ++v)
    std::sort(sides.begin() + first[v], sides.begin() + first[v + 1],
              [](const Side& x, const Side& y) { return x.key < y.key; });

  std::vector<std::uint32_t> parent(F);
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::size_t E = 0;
  std::unordered_map<std::uint32_t, std::uint32_t> border_next;  // boundary side from -> to
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    ++E;
    if (j - i > 2) return "an edge has " + std::to_string(j - i) + " faces";
    if (j - i == 2) {
      if (sides[i].from == sides[i + 1].from) return "two faces run an edge in the same direction";
      parent[find(sides[i].tri)] = find(sides[i + 1].tri);
    } else if (!border_next.emplace(sides[i].from, sides[i].to).second) {
      return "boundary vertex " + std::to_string(sides[i].from) + " starts two boundary edges";
    }
    i = j;
  }
  for (std::uint32_t t = 0; t < F; ++t)
    if (find(t) != find(0)) return "face " + std::to_string(t) + " is not connected to face 0";
  const std::int64_t chi = std::int64_t(V) - std::int64_t(E) + std::int64_t(F);
  if (chi != 1) return "Euler characteristic " + std::to_string(chi) + ", expected 1";
  if (border_next.size() < 3) return "the boundary has fewer than 3 edges";
  // The boundary sides must form exactly one loop.
  std::vector<std::uint32_t> walk;
  const std::uint32_t start = border_next.begin()->first;
  std::uint32_t v = start;
  do {
    walk.push_back(v);
    auto it = border_next.find(v);
    if (it == border_next.end()) return "the boundary stops at vertex " + std::to_string(v);
    v = it->second;
  } while (v != start && walk.size() <= border_next.size());
  if (walk.size() != border_next.size())
    return "the boundary edges form more than one loop (" + std::to_string(border_next.size()) +
           " edges, the loop through vertex " + std::to_string(start) + " has " + std::to_string(walk.size()) + ")";
  if (loop) *loop = std::move(walk);
  return {};
}

Disc Disc::make(DiscData d, const char* made_by) {
  auto fail = [&](const std::string& what) {
    throw InternalError(std::string(made_by) + ": the result is not a disc: " + what);
  };
  for (auto s : d.surface_vertex)
    if (s >= d.points.size()) fail("a disc vertex maps to a missing surface point");
  if (d.input_vertex.size() != d.points.size()) fail("input_vertex and points differ in size");
  if (d.midpoint_of.size() + d.mesh_vertices != d.points.size()) fail("midpoint table and points differ in size");
  std::vector<std::uint32_t> loop;
  if (std::string p = disc_problem(d.triangles, d.surface_vertex.size(), &loop); !p.empty()) fail(p);
  // `boundary` must walk that loop, from any of its vertices.
  const auto& B = d.boundary;
  if (B.size() != loop.size())
    fail("the boundary has " + std::to_string(loop.size()) + " edges but the loop lists " +
         std::to_string(B.size()) + " vertices");
  std::unordered_map<std::uint32_t, std::uint32_t> next;
  for (std::size_t i = 0; i < loop.size(); ++i) next.emplace(loop[i], loop[(i + 1) % loop.size()]);
  for (std::size_t i = 0; i < B.size(); ++i) {
    auto it = next.find(B[i]);
    if (it == next.end() || it->second != B[(i + 1) % B.size()])
      fail("the boundary loop does not follow the boundary edges at position " + std::to_string(i));
  }
  return Disc(std::move(d));
}

}  // namespace cutfold
