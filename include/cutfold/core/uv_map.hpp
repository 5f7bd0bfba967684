// UvMap: a surface with texture coordinates as a file holds it, from any
// tool. A shared type: io reads it, certify judges it, quality measures it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/exact/dyadic.hpp"

namespace cutfold {

// A surface with texture coordinates, as a file holds it: positions (v),
// texture coordinates (vt) and polygons (f lines) whose corners name one v
// and one vt each. Polygons are kept as written; certify_uv_map decides how
// to split them.
struct UvMap {
  std::string source;
  std::vector<std::array<double, 3>> positions;        // v
  std::vector<std::array<double, 2>> uv;               // vt, as doubles (the nearest double to the text)
  std::vector<std::int64_t> uv_line;                   // 1-based line of each vt (-1: none)
  std::vector<std::array<Dyadic, 2>> exact_uv;         // empty, or the side file's exact coordinates
  std::vector<std::uint32_t> polygon_offsets{0};       // polygon p has corners [offsets[p], offsets[p+1])
  std::vector<std::uint32_t> corner_v, corner_vt;      // 0-based v and vt index of each corner
  std::vector<std::int64_t> polygon_line;              // 1-based line of each polygon's f line (-1: none)

  std::size_t polygon_count() const { return polygon_offsets.size() - 1; }
  std::size_t polygon_size(std::size_t p) const { return polygon_offsets[p + 1] - polygon_offsets[p]; }
  void add_polygon(const std::vector<std::uint32_t>& v, const std::vector<std::uint32_t>& vt, std::int64_t line);
};

}  // namespace cutfold
