// The consistent boundary of a landmark chain's disc (cut/landmark_cut.hpp):
// both surfaces' discs placed on the unit square so that the two sides of
// every chain segment land on the same intervals on A and on B. The two
// copies of a seam point then sit at (u, v) and (v, u): the boundary
// identification of either disc is the reflection of the square's boundary
// in its diagonal, the same for both (proofs/seamless_correspondence.md).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"

namespace cutfold {

// Positions on the square's boundary are counted in ticks from (0, 0),
// counter-clockwise, 2^24 to a side: k ticks along a side is the coordinate
// k / 2^24, exact in doubles and in float32, so the float32 rounding of a
// written map never moves a boundary vertex, and a position and its
// reflection (4 * 2^24 - k) are exact integers.
constexpr std::int64_t kSideTicks = std::int64_t{1} << 24;

struct ChainTicks {
  // Per landmark, in chain order: its tick on the first pass along the
  // chain (0 for the first, 2 * kSideTicks for the last). Its other copy
  // (every landmark but the first and the last has two) is at
  // 4 * kSideTicks minus that.
  std::vector<std::int64_t> node;
  std::size_t corner_node = 0;  // the landmark at kSideTicks: the corner (1, 0), its other copy at (0, 1)
};

// The landmarks' ticks, shared by both surfaces: segment k's share of its
// half of the first pass is the mean of its share of A's chain length and
// of B's; the corner node is the landmark nearest the middle of the chain
// in that measure (never an end). Each segment gets at least as many ticks
// as it has edges on either surface. Throws Unsupported for fewer than 2
// segments, for sizes that disagree, or when a half's segments have more
// edges than a side has ticks. Cost: O(segments).
ChainTicks chain_ticks(const std::vector<double>& length_a, const std::vector<std::size_t>& edges_a,
                       const std::vector<double>& length_b, const std::vector<std::size_t>& edges_b);

// The uv of a tick (0 <= tick < 4 * kSideTicks) on the unit square's boundary.
std::array<double, 2> tick_uv(std::int64_t tick);

// The placement of a chain's disc: `path` the chain's mesh vertices (the
// disc's surface points), `node_at` each landmark's position in it. The
// disc's boundary, from the first landmark's one copy, must visit path[0],
// path[1], ..., path.back(), ..., path[1] (what opening a chain gives);
// every copy of path[j] between two landmarks is placed by 3D arc length
// within its segment, strictly increasing in whole ticks; corners go to
// the first landmark, the corner node, the last landmark and the corner
// node's other copy. Throws InternalError when the boundary is not that
// walk. Cost: O(boundary).
BoundaryPlacement place_along_chain(const Disc& disc, const std::vector<std::uint32_t>& path,
                                    const std::vector<std::size_t>& node_at, const ChainTicks& ticks);

}  // namespace cutfold
