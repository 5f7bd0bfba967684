// Rounding a drawing to float32 (what GPUs and glTF hold) without breaking it.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct Float32Rounding {
  std::vector<std::array<double, 2>> uv;  // every coordinate a float32 value
  bool unchanged = false;                 // the doubles were float32 values already
  std::size_t broken = 0;                 // triangles not positive right after rounding to nearest
  std::size_t repaired_vertices = 0;      // interior vertices moved off their nearest float32
  std::size_t broken_left = 0;            // triangles still not positive (exact orient on the result)
};

// Each coordinate rounded to the nearest float32; then, in up to `passes`
// passes, every interior vertex of a triangle the rounding left
// non-positive (decided exactly on the rounded values, ExactPoints) tries
// the float32 values within `radius` float32 ulps of its rounding in u and
// v and takes the one that makes all its triangles positive and is nearest
// its double position. Boundary vertices are never moved (their place on
// the square is the placement's). A heuristic: the caller certifies the
// result and keeps it only if the certificate holds.
// Cost: O(F) plus O(radius^2 * valence) per broken vertex and pass.
Float32Rounding round_to_float32(const Disc& disc, const std::vector<std::array<double, 2>>& uv, int passes = 4,
                                 int radius = 3);

}  // namespace cutfold
