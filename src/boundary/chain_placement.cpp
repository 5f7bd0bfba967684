// chain_ticks, tick_uv, place_along_chain.
#include "cutfold/boundary/chain_placement.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

// Splits `total` ticks among segments by weight, each at least its minimum.
std::vector<std::int64_t> share(std::int64_t total, const std::vector<double>& weight,
                                const std::vector<std::int64_t>& minimum) {
  const std::size_t n = weight.size();
  const double w = std::accumulate(weight.begin(), weight.end(), 0.0);
  std::vector<std::int64_t> t(n);
  std::int64_t sum = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double x = w > 0 ? static_cast<double>(total) * weight[k] / w : static_cast<double>(total) / static_cast<double>(n);
    t[k] = std::max(minimum[k], static_cast<std::int64_t>(std::floor(x)));
    sum += t[k];
  }
  // Too many: take from the segments with the most ticks above their
  // minimum; too few: give to the longest.
  while (sum > total) {
    std::size_t k = 0;
    for (std::size_t j = 1; j < n; ++j)
      if (t[j] - minimum[j] > t[k] - minimum[k]) k = j;
    const std::int64_t take = std::min(sum - total, t[k] - minimum[k]);
    if (take <= 0) throw Unsupported("chain_ticks: a side of the square has too few ticks for its boundary edges");
    t[k] -= take;
    sum -= take;
  }
  if (sum < total) t[static_cast<std::size_t>(std::max_element(t.begin(), t.end()) - t.begin())] += total - sum;
  return t;
}

}  // namespace

ChainTicks chain_ticks(const std::vector<double>& length_a, const std::vector<std::size_t>& edges_a,
                       const std::vector<double>& length_b, const std::vector<std::size_t>& edges_b) {
  const std::size_t n = length_a.size();
  if (n < 2 || length_b.size() != n || edges_a.size() != n || edges_b.size() != n)
    throw Unsupported("chain_ticks: the chains need the same number of segments, at least 2");
  const double la = std::accumulate(length_a.begin(), length_a.end(), 0.0);
  const double lb = std::accumulate(length_b.begin(), length_b.end(), 0.0);
  std::vector<double> w(n);
  for (std::size_t k = 0; k < n; ++k)
    w[k] = ((la > 0 ? length_a[k] / la : 1.0 / static_cast<double>(n)) +
            (lb > 0 ? length_b[k] / lb : 1.0 / static_cast<double>(n))) / 2;
  // The corner node c (1 .. n - 1 among the n + 1 landmarks): the
  // cumulative share before it nearest one half.
  ChainTicks out;
  double before = 0, best = INFINITY;
  for (std::size_t c = 1; c < n; ++c) {
    before += w[c - 1];
    if (std::fabs(before - 0.5) < best) best = std::fabs(before - 0.5), out.corner_node = c;
  }
  const std::size_t c = out.corner_node;
  std::vector<std::int64_t> minimum(n);
  for (std::size_t k = 0; k < n; ++k) minimum[k] = static_cast<std::int64_t>(std::max(edges_a[k], edges_b[k]));
  const auto first = share(kSideTicks, {w.begin(), w.begin() + static_cast<std::ptrdiff_t>(c)},
                           {minimum.begin(), minimum.begin() + static_cast<std::ptrdiff_t>(c)});
  const auto second = share(kSideTicks, {w.begin() + static_cast<std::ptrdiff_t>(c), w.end()},
                            {minimum.begin() + static_cast<std::ptrdiff_t>(c), minimum.end()});
  out.node.push_back(0);
  for (auto t : first) out.node.push_back(out.node.back() + t);
  for (auto t : second) out.node.push_back(out.node.back() + t);
  return out;
}

std::array<double, 2> tick_uv(std::int64_t t) {
  const double S = static_cast<double>(kSideTicks);
  if (t <= kSideTicks) return {static_cast<double>(t) / S, 0.0};
  if (t <= 2 * kSideTicks) return {1.0, static_cast<double>(t - kSideTicks) / S};
  if (t <= 3 * kSideTicks) return {static_cast<double>(3 * kSideTicks - t) / S, 1.0};
  return {0.0, static_cast<double>(4 * kSideTicks - t) / S};
}

BoundaryPlacement place_along_chain(const Disc& disc, const std::vector<std::uint32_t>& path,
                                    const std::vector<std::size_t>& node_at, const ChainTicks& ticks) {
  const DiscData& d = disc.data();
  const auto& B = disc.boundary();
  const std::size_t N = path.size(), n = B.size();
  if (N < 3 || n != 2 * (N - 1) || node_at.size() != ticks.node.size() || node_at.front() != 0 ||
      node_at.back() != N - 1)
    throw InternalError("place_along_chain: the disc's boundary of " + std::to_string(n) +
                        " vertices is not a chain of " + std::to_string(N) + " vertices walked twice");
  std::size_t i0 = n;
  for (std::size_t i = 0; i < n && i0 == n; ++i)
    if (d.surface_vertex[B[i]] == path[0]) i0 = i;
  auto at = [&](std::size_t j) { return d.surface_vertex[B[(i0 + j) % n]]; };
  for (std::size_t j = 0; j < n && i0 < n; ++j) {
    const std::size_t expect = j < N ? j : 2 * (N - 1) - j;
    if (at(j) != path[expect])
      throw InternalError("place_along_chain: boundary position " + std::to_string((i0 + j) % n) +
                          " is not the chain's vertex " + std::to_string(expect));
  }
  if (i0 == n) throw InternalError("place_along_chain: the first landmark is not on the disc's boundary");
  // First-pass ticks per path vertex, by arc length within each segment.
  std::vector<std::int64_t> tick(N);
  auto dist = [&](std::size_t j) {
    const auto &p = d.points[path[j - 1]], &q = d.points[path[j]];
    return std::hypot(q[0] - p[0], q[1] - p[1], q[2] - p[2]);
  };
  for (std::size_t k = 0; k + 1 < node_at.size(); ++k) {
    const std::size_t a = node_at[k], b = node_at[k + 1];
    const std::int64_t ta = ticks.node[k], tb = ticks.node[k + 1];
    if (tb - ta < static_cast<std::int64_t>(b - a))
      throw InternalError("place_along_chain: segment " + std::to_string(k) + " has fewer ticks than edges");
    double len = 0;
    for (std::size_t j = a + 1; j <= b; ++j) len += dist(j);
    tick[a] = ta;
    double s = 0;
    for (std::size_t j = a + 1; j < b; ++j) {
      s += dist(j);
      const double f = len > 0 ? s / len : static_cast<double>(j - a) / static_cast<double>(b - a);
      const auto want = ta + static_cast<std::int64_t>(std::llround(f * static_cast<double>(tb - ta)));
      tick[j] = std::clamp(want, tick[j - 1] + 1, tb - static_cast<std::int64_t>(b - j));
    }
    tick[b] = tb;
  }
  BoundaryPlacement p;
  p.shape = BoundaryShape::Square;
  p.uv.resize(n);
  for (std::size_t j = 0; j < n; ++j) {
    const std::int64_t t = j < N ? tick[j] : 4 * kSideTicks - tick[2 * (N - 1) - j];
    p.uv[(i0 + j) % n] = tick_uv(t);
  }
  const std::size_t jc = node_at[ticks.corner_node];
  p.corners = {i0, (i0 + jc) % n, (i0 + N - 1) % n, (i0 + 2 * (N - 1) - jc) % n};
  return p;
}

}  // namespace cutfold
