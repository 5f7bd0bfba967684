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
#include "cutfold/core/drawing.hpp"

namespace cutfold {

struct OverlayFace {
  std::uint32_t face_a = 0, face_b = 0;  // the triangles of A and of B whose intersection it is
  std::vector<std::uint32_t> corners;    // Overlay::points, counter-clockwise, no three collinear
};

// Where an overlay point comes from: a vertex of A, a vertex of B (where
// both coincide: A's), or a crossing of an A edge and a B edge at no vertex.
struct OverlayPointOrigin {
  enum Kind : std::uint8_t { AVertex, BVertex, Crossing };
  Kind kind = AVertex;
  std::uint32_t a0 = 0, a1 = 0;  // AVertex: the disc vertex a0 of A; Crossing: the A edge's ends, a0 < a1
  std::uint32_t b0 = 0, b1 = 0;  // BVertex: the disc vertex b0 of B; Crossing: the B edge's ends, b0 < b1
  mpq_class wa, wb;              // Crossing: the point is (1 - wa) a0 + wa a1 = (1 - wb) b0 + wb b1, exactly
};

struct Overlay {
  std::vector<std::array<mpq_class, 2>> points;  // exact, each once (empty unless asked for)
  std::vector<std::array<double, 2>> uv;          // per point: doubles near it (for pictures)
  std::vector<OverlayPointOrigin> origin;         // per point: what it is, exactly
  std::vector<OverlayFace> faces;
  std::size_t candidate_pairs = 0;   // triangle pairs clipped
  std::size_t crossings = 0;         // crossings of an A edge and a B edge at no vertex, each computed once
  std::size_t max_bits = 0;          // the largest numerator or denominator of a point coordinate, in bits (with points)
  std::size_t max_weight_bits = 0;   // the same for a crossing's parameters wa, wb
  std::size_t filtered_orientations = 0, exact_orientations = 0;  // signs decided by doubles / by rationals
  double ms = 0;
};

// The overlay of two drawings that the certificate holds as bijections onto
// the square (their numbers read exactly: doubles, or big floats): a
// simultaneous traversal (Finke and Hinrichs 1995). A's triangles are
// visited across their edges; each carries a seed, a triangle of B meeting
// it in positive area, and the triangles of B meeting it are reached from
// the seed across the B edges that pass through its interior. Each pair is
// intersected exactly: B's triangle clipped by the three closed half-planes
// of A's (Sutherland-Hodgman) on symbolic points (A vertices, B vertices,
// and crossings keyed by their two edges, each computed once in GMP
// rationals), every sign from RationalPoints (a proved double filter, then
// rationals). Pairs meeting in less than a positive area give no face. The
// faces tile the square (proofs/overlay.md). Cost: O(nA + nB + k) clips and
// exact crossings for k overlay faces, plus one linear search for the
// first seed. Crossings are held as doubles with a proved error bound and
// made exact only when a sign or the output needs them; with
// `exact_points` false, `points` stays empty (the origins hold every point
// exactly: a vertex, or an edge and a rational parameter on it).
Overlay overlay_drawings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db, bool exact_points = true);

// An estimate of overlay_drawings' crossings made before it, in doubles:
// the pairs of an edge of A's drawing and an edge of B's whose doubles
// (for a big-float drawing, its nearest doubles) cross properly, each
// sign an orientation in doubles (no exactness: ties and near-ties may
// go either way). Candidate pairs come from CGAL's box intersection of the
// edges' bounding boxes. The count stops at stop_after + 1 (the caller
// only asks whether it is above a limit). Cost: O(nA log nA + nB log nB +
// b) for b pairs of meeting boxes examined, at most nA nB.
std::size_t estimate_crossings(const Disc& a, const Drawing& da, const Disc& b, const Drawing& db,
                               std::size_t stop_after);

struct RefinementVertex {
  std::uint32_t face_a = 0, face_b = 0;  // a triangle of each drawing that holds the vertex
  std::array<mpq_class, 3> bary_a, bary_b;  // its exact barycentric coordinates there (non-negative, sum 1)
};

// The common refinement: every overlay face triangulated by a fan from its
// first corner (faces are convex, so the fan's triangles are positive),
// every overlay point a vertex with its exact coordinates in the A and B
// triangles of one face it is a corner of (from its origin: a corner, a
// point of an edge at its parameter, or areal coordinates computed in
// rationals), and its points on both surfaces (the barycentric combinations
// of the triangles' surface points, evaluated in doubles from the rounded
// coordinates: about one rounding error of the coordinates' size).
struct CommonRefinement {
  std::vector<std::array<std::uint32_t, 3>> triangles;  // into Overlay::points
  std::vector<std::uint32_t> triangle_face;             // the overlay face each triangle is from
  std::vector<RefinementVertex> vertices;               // per overlay point
  std::vector<std::array<double, 3>> on_a, on_b;        // per overlay point: its point on A and on B
};
// With threads = 2 the vertices' coordinates are made half on a second
// thread (the same result). Cost: O(faces + points), a few rational
// operations per point.
CommonRefinement common_refinement(const Overlay& overlay, const Disc& a, const Drawing& da, const Disc& b,
                                   const Drawing& db, int threads = 1);

}  // namespace cutfold
