// The exact overlay of two certified drawings of the unit square (§5) and
// their common refinement: every face of the overlay is the convex
// intersection of one triangle of A's drawing and one of B's, with exact
// rational corners; each refinement vertex carries exact barycentric
// coordinates in its triangle of A and of B, hence a point on each surface.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/cut/disc.hpp"
#include "cutfold/draw/drawing.hpp"

namespace cutfold {

struct OverlayFace {
  std::uint32_t face_a = 0, face_b = 0;  // the triangles of A and of B whose intersection it is
  std::vector<std::uint32_t> corners;    // Overlay::points, counter-clockwise, no three collinear
};

struct Overlay {
  std::vector<std::array<mpq_class, 2>> points;  // exact, each once
  std::vector<OverlayFace> faces;
  std::size_t candidate_pairs = 0;   // triangle pairs whose bounding boxes meet (clipped exactly)
  std::size_t max_bits = 0;          // the largest numerator or denominator of a corner coordinate, in bits
  double ms = 0;
};

// The overlay of two drawings that the certificate holds as bijections onto
// the square (their numbers read exactly: doubles, or big floats). Each
// pair of triangles whose bounding boxes meet (found through a bucket grid
// of B's triangles) is intersected exactly: B's triangle clipped by the
// three closed half-planes of A's (Sutherland-Hodgman in GMP rationals);
// pairs that meet in less than a positive area (a shared edge or vertex)
// give no face. Since the drawings tile the square, the faces tile it too
// (proofs/overlay.md). Cost: O(k) exact clips for k candidate pairs.
Overlay overlay_drawings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db);

struct RefinementVertex {
  std::uint32_t face_a = 0, face_b = 0;  // a triangle of each drawing that holds the vertex
  std::array<mpq_class, 3> bary_a, bary_b;  // its exact barycentric coordinates there (non-negative, sum 1)
};

// The common refinement: every overlay face triangulated by a fan from its
// first corner (faces are convex, so the fan's triangles are positive),
// every overlay point a vertex with its coordinates in the A and B
// triangles of one face it is a corner of, and its points on both
// surfaces (the barycentric combinations of the triangles' surface points,
// rounded once).
struct CommonRefinement {
  std::vector<std::array<std::uint32_t, 3>> triangles;  // into Overlay::points
  std::vector<std::uint32_t> triangle_face;             // the overlay face each triangle is from
  std::vector<RefinementVertex> vertices;               // per overlay point
  std::vector<std::array<double, 3>> on_a, on_b;        // per overlay point: its point on A and on B
};
CommonRefinement common_refinement(const Overlay& overlay, const Disc& a, const Drawing& da, const Disc& b,
                                   const Drawing& db);

}  // namespace cutfold
