// check_gutter: an exact verdict on an atlas's packing (cutfold certify
// --gutter): no two charts closer than a gutter of G texels at a texture
// size of P pixels, decided on the written numbers.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/core/uv_map.hpp"

namespace cutfold {

struct GutterVerdict {
  double texels = 0;           // the gutter asked, G
  int texture_size = 0;        // P: the gutter in uv units is G / P, exactly (G is the double given)
  // No two triangles of different charts closer than G / P (closed
  // triangles: touching is distance 0); with G = 0, charts may touch but
  // no two may overlap (the verdict's overlapping chart pairs).
  bool ok = false;
  // G > 0: polygon pairs of different charts closer than the gutter.
  // G = 0: pairs of charts whose faces overlap (the verdict's count).
  std::size_t close_pairs = 0;
  bool pairs_capped = false;    // close_pairs is then a lower bound (the verdict is not)
  std::vector<std::array<std::uint32_t, 2>> witnesses;  // the first 32 such polygon pairs
  // The two closest charts found within `search_texels` (the larger of
  // 2G and 4 texels): their distance in texels (from the exact squared
  // distance, rounded), and a polygon of each. No pair within the search:
  // closest_texels is infinite and closest is {0, 0}.
  double search_texels = 0;
  double closest_texels = 0;
  std::array<std::uint32_t, 2> closest{};
  std::size_t charts = 0;
  std::size_t exact_pairs = 0;  // triangle pairs the doubles left open, decided in rationals
};

// Judges the charts of `verdict` (certify_uv_map of `map`) as an atlas.
// The decision is exact on the numbers the verdict judged (the doubles, or
// the side file's dyadics): per pair of triangles of different charts,
// their distance in doubles with a proven error bound decides when it is
// clearly above or below G / P; otherwise the squared distance between the
// two closed triangles, 0 when they meet (exact orientation tests), else
// the least of their vertex-to-edge squared distances, is compared with
// (G / P)^2 in rationals (proofs/atlas_gutter.md). The closest distance
// reported is the doubles' (or the rationals', rounded). Candidate
// pairs come from boxes widened outward by half the search radius, so no
// pair within it is missed. Throws std::invalid_argument for a negative or
// non-finite G or a texture size below 1.
// Cost: O(T log T + k) for T triangles and k box pairs, each pair of
// different charts O(1) rational operations.
GutterVerdict check_gutter(const UvMap& map, const UvMapVerdict& verdict, double texels, int texture_size,
                           std::size_t pair_cap = UvMapVerdict::kPairCap);

}  // namespace cutfold
