// corners_avoiding_chords: the square's corners chosen so that no chord
// lies along a side.
#include "cutfold/boundary/corners.hpp"

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace cutfold {

std::vector<std::array<std::size_t, 2>> boundary_chords(const Disc& disc) {
  const auto& d = disc.data();
  std::vector<std::size_t> pos(disc.vertex_count(), SIZE_MAX);
  for (std::size_t i = 0; i < d.boundary.size(); ++i) pos[d.boundary[i]] = i;
  std::map<std::array<std::uint32_t, 2>, int> uses;  // edges with both ends on the boundary
  for (const auto& t : d.triangles)
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (pos[a] == SIZE_MAX || pos[b] == SIZE_MAX) continue;
      ++uses[{std::min(a, b), std::max(a, b)}];
    }
  std::vector<std::array<std::size_t, 2>> out;
  for (const auto& [e, n] : uses)
    if (n == 2) out.push_back({std::min(pos[e[0]], pos[e[1]]), std::max(pos[e[0]], pos[e[1]])});
  std::sort(out.begin(), out.end());
  return out;
}

namespace {

// Whether corner positions c (increasing) put a corner strictly inside both
// arcs of chord (i, j): inside (i, j), and outside [i, j].
bool separated(const std::array<std::size_t, 4>& c, const std::array<std::size_t, 2>& ch) {
  bool inside = false, outside = false;
  for (std::size_t x : c) {
    if (x > ch[0] && x < ch[1]) inside = true;
    if (x < ch[0] || x > ch[1]) outside = true;
  }
  return inside && outside;
}

std::size_t violated(const std::array<std::size_t, 4>& c, const std::vector<std::array<std::size_t, 2>>& chords) {
  std::size_t n = 0;
  for (const auto& ch : chords) n += !separated(c, ch);
  return n;
}

bool distinct_sorted(std::array<std::size_t, 4> c, std::array<std::size_t, 4>& out) {
  std::sort(c.begin(), c.end());
  for (int k = 1; k < 4; ++k)
    if (c[k] == c[k - 1]) return false;
  out = c;
  return true;
}

}  // namespace

std::optional<std::array<std::size_t, 4>> corners_avoiding_chords(const Disc& disc,
                                                                  const std::vector<std::array<std::size_t, 2>>& chords) {
  const std::size_t n = disc.boundary().size();
  if (n < 4) return std::nullopt;
  // Arc length from boundary()[0], as place_boundary measures it.
  const std::vector<double> s = boundary_arc_length(disc).s;
  const double L = s[n];
  // The vertex nearest arc length t (mod L).
  auto nearest = [&](double t) {
    t = std::fmod(t, L);
    if (t < 0) t += L;
    const auto it = std::lower_bound(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(n), t);
    std::size_t j = static_cast<std::size_t>(it - s.begin());
    if (j == n) return (t - s[n - 1] <= L - t) ? n - 1 : std::size_t{0};
    if (j > 0 && t - s[j - 1] <= s[j] - t) --j;
    return j;
  };
  // Turns of the equal-sided corners: one per boundary vertex (the turn
  // that puts the first corner there), ordered by how far they turn.
  std::vector<std::size_t> starts(n);
  std::iota(starts.begin(), starts.end(), std::size_t{0});
  const std::size_t budget = 100000000;
  if (static_cast<double>(n) * static_cast<double>(std::max<std::size_t>(chords.size(), 1)) > budget) {
    starts.clear();
    for (std::size_t i = 0; i < n; i += std::max<std::size_t>(1, n / 4096)) starts.push_back(i);
  }
  auto turn = [&](std::size_t v) { return std::min(s[v], L - s[v]); };
  std::stable_sort(starts.begin(), starts.end(), [&](std::size_t a, std::size_t b) {
    return std::fmod(turn(a), L / 4) < std::fmod(turn(b), L / 4);
  });
  std::array<std::size_t, 4> best{};
  std::size_t best_bad = SIZE_MAX;
  for (std::size_t v : starts) {
    std::array<std::size_t, 4> c;
    if (!distinct_sorted({v, nearest(s[v] + L / 4), nearest(s[v] + L / 2), nearest(s[v] + 3 * L / 4)}, c)) continue;
    const std::size_t bad = violated(c, chords);
    if (bad == 0) return c;
    if (bad < best_bad) best_bad = bad, best = c;
  }
  if (best_bad == SIZE_MAX) return std::nullopt;
  // Repair: a chord with an arc that holds no corner gets the corner
  // nearest that arc moved to the arc's vertex nearest it, when that leaves
  // fewer chords on a side.
  std::array<std::size_t, 4> c = best;
  std::size_t bad = best_bad;
  for (int round = 0; round < 64 && bad > 0; ++round) {
    bool moved = false;
    for (const auto& ch : chords) {
      if (separated(c, ch)) continue;
      // The empty arc: (i, j) or (j, i + n), as positions i + 1 .. j - 1 or j + 1 .. i + n - 1 (mod n).
      bool inside = false;
      for (std::size_t x : c) inside |= x > ch[0] && x < ch[1];
      const std::size_t lo = inside ? ch[1] + 1 : ch[0] + 1, hi = inside ? ch[0] + n - 1 : ch[1] - 1;
      if (lo > hi) continue;  // an arc without vertices: not a chord of a disc
      std::array<std::size_t, 4> trial_best{};
      std::size_t trial_bad = bad;
      for (int k = 0; k < 4; ++k)
        for (std::size_t target : {lo % n, hi % n}) {
          std::array<std::size_t, 4> t = c, sorted;
          t[k] = target;
          if (!distinct_sorted(t, sorted)) continue;
          const std::size_t b = violated(sorted, chords);
          if (b < trial_bad) trial_bad = b, trial_best = sorted;
        }
      if (trial_bad < bad) {
        c = trial_best;
        bad = trial_bad;
        moved = true;
      }
    }
    if (!moved) break;
  }
  if (bad == 0) return c;
  // The fewest corners that do it, when four or fewer, padded to four.
  const CornersNeeded need = corners_needed(n, chords);
  if (need.count > 4 || need.corners.size() != need.count) return std::nullopt;
  std::vector<std::size_t> chosen = need.corners;
  while (chosen.size() < 4) {
    // Half-way (in positions) along the longest gap between chosen corners.
    std::size_t best_gap = 0, at = 0;
    for (std::size_t k = 0; k < chosen.size(); ++k) {
      const std::size_t a = chosen[k], b = k + 1 < chosen.size() ? chosen[k + 1] : chosen[0] + n;
      if (b - a > best_gap) best_gap = b - a, at = (a + (b - a) / 2) % n;
    }
    if (best_gap < 2 && !chosen.empty()) return std::nullopt;  // fewer than four positions: cannot happen for n >= 4
    chosen.push_back(at);
    std::sort(chosen.begin(), chosen.end());
  }
  std::array<std::size_t, 4> out{};
  if (!distinct_sorted({chosen[0], chosen[1], chosen[2], chosen[3]}, out) || violated(out, chords) != 0)
    throw InternalError("corners_avoiding_chords: the fewest corners do not separate every chord");
  return out;
}

CornersNeeded corners_needed(std::size_t n, const std::vector<std::array<std::size_t, 2>>& chords) {
  CornersNeeded out;
  if (chords.empty()) return out;
  // Both open arcs of each chord (i, j): positions i+1 .. j-1, and j+1 ..
  // i-1 round the loop; as (first position, length).
  struct Arc {
    std::size_t first, length;
  };
  std::vector<Arc> arcs;
  arcs.reserve(2 * chords.size());
  for (const auto& [i, j] : chords) {
    if (!(i < j && j < n) || j - i < 2 || n - (j - i) < 2)
      throw InternalError("corners_needed: a chord whose arc holds no position");
    arcs.push_back({i + 1, j - i - 1});
    arcs.push_back({(j + 1) % n, n - (j - i) - 1});
    out.ears += (j - i - 1 == 1) || (n - (j - i) - 1 == 1);
  }
  const Arc shortest = *std::min_element(arcs.begin(), arcs.end(),
                                         [](const Arc& a, const Arc& b) { return a.length < b.length; });
  const double work = static_cast<double>(shortest.length) * static_cast<double>(arcs.size());
  const std::size_t stride = work > 5e7 ? static_cast<std::size_t>(std::ceil(work / 5e7)) : 1;
  out.exact = stride == 1;
  out.count = SIZE_MAX;
  std::vector<std::pair<std::size_t, std::size_t>> line;  // (last, first), positions relative to p
  for (std::size_t q = 0; q < shortest.length; q += stride) {
    const std::size_t p = (shortest.first + q) % n;
    line.clear();
    for (const Arc& a : arcs) {
      const std::size_t first = (a.first + n - p) % n;
      if (first == 0 || first + a.length > n) continue;  // holds p
      line.push_back({first + a.length - 1, first});
    }
    std::sort(line.begin(), line.end());
    // Greedy on the line: each interval not yet holding a corner gets one
    // at its right end (the ends of the chosen rise, so all are distinct).
    std::vector<std::size_t> chosen{p};
    bool placed = false;
    std::size_t last = 0;
    for (const auto& [end, first] : line) {
      if (placed && first <= last) continue;
      last = end;
      placed = true;
      chosen.push_back((p + end) % n);
      if (chosen.size() >= out.count) break;  // no better than the best so far
    }
    if (chosen.size() < out.count) {
      out.count = chosen.size();
      out.corners = std::move(chosen);
    }
  }
  std::sort(out.corners.begin(), out.corners.end());
  return out;
}

}  // namespace cutfold
