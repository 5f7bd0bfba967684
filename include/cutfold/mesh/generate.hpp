// Generated closed surfaces: the built-in default input (a two-holed torus,
// the paper's Figure 8) and the families the property tests loop over.
#pragma once

#include <cstdint>

#include "cutfold/mesh/soup.hpp"

namespace cutfold {

struct PlateOptions {
  int genus = 2;          // number of holes through the plate (>= 0; 0 gives a rounded box)
  int resolution = 4;     // cells per unit: hole side 2r, wall r, thickness 2r
  int smoothing = 30;     // smoothing rounds; topology is untouched
  bool taubin = true;     // Taubin (lambda 0.5, mu -0.53: keeps the size and the blocky shape); false: plain Laplacian (rounds the plate)
  std::uint64_t seed = 0; // 0: as built; otherwise diagonals, a small jitter, vertex labels and face order are shuffled
};

// The boundary of a plate with `genus` square holes in a row, as voxels
// (every boundary square split into two triangles along a diagonal), then
// smoothed. Closed, connected, orientable, of the requested genus, with
// V - E + F = 2 - 2 genus. Throws Unsupported for genus < 0 or resolution < 1.
// Cost: O(genus * resolution^3 + smoothing * V).
PolygonSoup generate_plate_surface(const PlateOptions& options);

// The default input: generate_plate_surface with genus 2, resolution 5 and
// 12 rounds of plain Laplacian smoothing (a rounded two-holed torus).
PolygonSoup double_torus();

}  // namespace cutfold
