#include "cutfold/boundary/split_chords.hpp"

#include <algorithm>
#include <unordered_map>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {
std::uint64_t key(std::uint32_t a, std::uint32_t b) {
  return std::uint64_t(std::min(a, b)) << 32 | std::max(a, b);
}
}  // namespace

ChordSplitResult split_chords(const Disc& disc) {
  DiscData d = disc.data();
  const std::size_t V = d.surface_vertex.size();
  std::vector<char> on_boundary(V, 0);
  for (auto v : d.boundary) on_boundary[v] = 1;

  // Edge -> faces, for edges whose both ends are on the boundary.
  std::unordered_map<std::uint64_t, std::array<std::uint32_t, 2>> faces_of;
  for (std::uint32_t t = 0; t < d.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = d.triangles[t][k], b = d.triangles[t][(k + 1) % 3];
      if (!on_boundary[a] || !on_boundary[b]) continue;
      auto [it, inserted] = faces_of.try_emplace(key(a, b), std::array<std::uint32_t, 2>{t, UINT32_MAX});
      if (!inserted) it->second[1] = t;
    }
  std::vector<std::uint64_t> chords;
  for (const auto& [k, f] : faces_of)
    if (f[1] != UINT32_MAX) chords.push_back(k);
  std::sort(chords.begin(), chords.end());  // deterministic order

  auto replace = [&](std::uint64_t k, std::uint32_t from, std::uint32_t to) {
    auto it = faces_of.find(k);
    if (it == faces_of.end()) return;  // an edge with an interior end: not tracked
    for (auto& f : it->second)
      if (f == from) f = to;
  };
  auto third = [&](std::uint32_t t, std::uint32_t a, std::uint32_t b) {
    for (auto v : d.triangles[t])
      if (v != a && v != b) return v;
    throw InternalError("split_chords: face " + std::to_string(t) + " lost its third corner");
  };
  std::size_t split = 0;
  for (std::uint64_t k : chords) {
    auto [f1, f2] = faces_of.at(k);
    std::uint32_t a = static_cast<std::uint32_t>(k >> 32), b = static_cast<std::uint32_t>(k);
    // Orient so that f1 runs a->b.
    auto runs = [&](std::uint32_t t, std::uint32_t x, std::uint32_t y) {
      for (int i = 0; i < 3; ++i)
        if (d.triangles[t][i] == x && d.triangles[t][(i + 1) % 3] == y) return true;
      return false;
    };
    if (!runs(f1, a, b)) std::swap(f1, f2);
    if (!runs(f1, a, b) || !runs(f2, b, a))
      throw InternalError("split_chords: the faces of a chord do not run it in opposite directions");
    std::uint32_t c = third(f1, a, b), e = third(f2, a, b);
    // New surface point at the midpoint of the chord's surface edge.
    std::uint32_t pa = d.surface_vertex[a], pb = d.surface_vertex[b];
    std::array<double, 3> mid{};
    for (int i = 0; i < 3; ++i) mid[i] = 0.5 * (d.points[pa][i] + d.points[pb][i]);
    std::uint32_t p = static_cast<std::uint32_t>(d.points.size());
    d.points.push_back(mid);
    d.input_vertex.push_back(-1);
    d.midpoint_of.push_back({pa, pb});
    std::uint32_t mv = static_cast<std::uint32_t>(d.surface_vertex.size());
    d.surface_vertex.push_back(p);
    // f1 = (a,b,c) -> (a,m,c) in place + n1 = (m,b,c);
    // f2 = (b,a,e) -> (b,m,e) in place + n2 = (m,a,e).
    std::uint32_t n1 = static_cast<std::uint32_t>(d.triangles.size()), n2 = n1 + 1;
    d.triangles[f1] = {a, mv, c};
    d.triangles[f2] = {b, mv, e};
    d.triangles.push_back({mv, b, c});
    d.triangles.push_back({mv, a, e});
    replace(key(b, c), f1, n1);
    replace(key(a, e), f2, n2);
    faces_of.erase(k);
    ++split;
  }
  return ChordSplitResult{Disc::make(std::move(d), "split_chords"), split};
}

}  // namespace cutfold
