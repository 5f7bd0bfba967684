// measure_quality: how far a drawing is from isometric (certified is
// necessary, not sufficient).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/core/uv_map.hpp"
#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct QualityReport {
  // Sander, Snyder, Gortler and Hoppe (2001): with Gamma >= gamma the
  // singular values of the map from uv to the surface, uv scaled so that
  // its area equals the surface's, L2 = sqrt(sum A (Gamma^2 + gamma^2) / 2 /
  // sum A) and Linf = max Gamma (A: surface area). 1 = isometric. Infinite
  // when a face has no positive uv area.
  double l2_stretch = 0;
  double linf_stretch = 0;
  // A face's area ratio: its share of the uv area over its share of the
  // surface area (1 = as on the surface). Area distortion = max / min.
  double area_ratio_min = 0, area_ratio_max = 0, area_distortion = 0;
  // Gamma / gamma per face (1 = conformal): surface-area-weighted mean, max.
  double angle_distortion_mean = 0, angle_distortion_max = 0;
  double min_area_over_mean = 0;       // smallest uv face area over the mean uv face area
  std::size_t starved_faces = 0;       // area ratio below 1/100: texture density 100x below average
  double starved_share = 0;            // starved_faces / faces
  std::size_t faces_below_texel = 0;   // uv area below one texel of a texel_size^2 texture of the unit square
  int texel_size = 4096;
  std::size_t degenerate_faces = 0;    // uv area <= 0 in doubles (infinite stretch)
  std::size_t faces = 0;
  double surface_area = 0;             // 3D area of the disc's faces
  // The seam's floor (l2_floor below): no drawing of this disc whose
  // boundary is as long against its area as this one's (every drawing
  // onto the square) has a lower L2 stretch. 0: not measured (a map
  // given triangle by triangle has no disc).
  double l2_floor = 0;
};

// Measures `uv` (one position per disc vertex, doubles) over the disc's
// surface points. Faces of zero surface area count in the area sums only.
// Cost: O(F).
QualityReport measure_quality(const Disc& disc, const std::vector<std::array<double, 2>>& uv, int texel_size = 4096);

// A lower bound on the L2 stretch of every drawing of `disc` whose
// boundary polygon has the same length relative to its area as uv's (for
// the square, every drawing onto it: 16 = perimeter^2 / area): the disc's
// boundary edges share that perimeter, and each compresses its face at
// least by its 3D length over its share (proofs/l2_floor.md). At least 1.
// A long seam on a small square (a surface of high genus) makes it high:
// what no drawing of that cut can undo. Cost: O(F).
double l2_floor(const Disc& disc, const std::vector<std::array<double, 2>>& uv);

// The same measures over triangles given one by one: each with its three
// surface points and three uv points, counter-clockwise in uv when positive
// (measure_quality of a UvMap, below, builds them from any tool's map). Cost: O(triangles).
struct MappedTriangle {
  std::array<std::array<double, 3>, 3> surface;
  std::array<std::array<double, 2>, 3> uv;
};
QualityReport measure_quality(const std::vector<MappedTriangle>& triangles, int texel_size = 4096);

// Per disc face: its area ratio (share of the uv area over share of the
// surface area; 0 when its uv area is not positive, infinity when its
// surface area is zero). What the drawing picture colours. Cost: O(F).
std::vector<double> face_area_ratios(const Disc& disc, const std::vector<std::array<double, 2>>& uv);

// Per disc vertex: the surface-area-weighted root mean square of the L2
// stretch of its faces (normalized as above), with a face of no positive
// uv area counted as stretch 1e30. What a cut is extended towards (Gu,
// Gortler and Hoppe 2002). Cost: O(F).
std::vector<double> vertex_stretch(const Disc& disc, const std::vector<std::array<double, 2>>& uv);

// The quality stage's measures for any tool's uv map (a file's v, vt and f,
// or uv_map_from_arrays): each polygon split by a fan from its first corner,
// in doubles (quality is a measurement, not a proof). The orientation
// taken as positive is the sign of the total signed uv area, so a mirrored
// map is measured, not rejected; faces against it count as degenerate. The
// texel counts are of a texture covering [0, 1]^2. Throws BadIndex for a
// corner outside the map. Cost: O(corners).
QualityReport measure_quality(const UvMap& map, int texel_size = 4096);

}  // namespace cutfold
