// Exact point location in a certified drawing: for a point of the unit
// square given as rationals, the drawing's face that holds it and its
// barycentric coordinates in that face, exactly. Shared by patchifying
// (grid points) and the overlay of two drawings.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"

namespace cutfold {

struct FaceLocation {
  std::uint32_t face = 0;              // disc face index
  std::array<mpq_class, 3> bary;       // of the face's corners, in its order; non-negative, sum 1
  // Which of the face's closed features the point is on: 0 (interior),
  // 1 (one edge: bary has one zero), 2 (a vertex: bary has two zeros).
  int zeros() const { return (bary[0] == 0) + (bary[1] == 0) + (bary[2] == 0); }
};

// A drawing's coordinates as exact rationals: its doubles, or its big
// floats when exact_uv is set (what its certificate judged).
std::vector<std::array<mpq_class, 2>> exact_drawing_points(const Drawing& drawing);

// The point of the surface at exact barycentric coordinates in disc face
// `face`: the combination of its corners' surface points, computed in
// rationals and rounded once (truncated towards zero, GMP's mpq_get_d).
std::array<double, 3> surface_point(const Disc& disc, std::uint32_t face, const std::array<mpq_class, 3>& bary);

// A drawing's faces bucketed on a uniform G x G grid of the unit square
// (G about the square root of the face count): each face listed in every
// cell its bounding box, widened by `margin`, meets. Cost: O(F + total
// bounding-box cells) to build.
class FaceGrid {
 public:
  FaceGrid(const Disc& disc, const std::vector<std::array<double, 2>>& uv, double margin);
  int cells_per_side() const { return G_; }
  int cell_of(double x) const;  // clamped to 0 .. G - 1
  // The faces listed in cell (cx, cy): [first, last).
  const std::uint32_t* begin(int cx, int cy) const { return faces_.data() + start_[index(cx, cy)]; }
  const std::uint32_t* end(int cx, int cy) const { return faces_.data() + start_[index(cx, cy) + 1]; }
  std::size_t entries() const { return faces_.size(); }

 private:
  std::size_t index(int cx, int cy) const { return static_cast<std::size_t>(cy) * G_ + cx; }
  int G_ = 1;
  std::vector<std::uint32_t> start_, faces_;
};

struct LocateStats {
  std::size_t cells = 0;             // bucket grid cells
  std::size_t face_entries = 0;      // face references in the cells
  std::size_t exact_tests = 0;       // faces tested exactly
};

// The tie rule (proofs/point_location.md): a point p belongs to the face
// that holds p + e d1 + e^2 d2 for every small enough e > 0, with
// d1 = (1/2, 1/2) - p (towards the square's centre; (1, 0) at the centre)
// and d2 = d1 turned a quarter turn counter-clockwise. So a point inside a
// face gets that face; on an edge or a vertex, exactly one of the faces
// around it, the same one every time; on the square's boundary, the face
// inside the square. Requires a drawing certified as a bijection onto the
// square (the faces tile it), in the drawing's own numbers: the doubles,
// or the big-float coordinates when exact_uv is set.
//
// Structure: a uniform bucket grid of about F cells over the square, each
// face listed in the cells its bounding box meets; a query tests the faces
// of its cell, first with a double filter (a margin of 1e-9 of the square),
// then exactly (GMP rationals) on the survivors. Cost: O(F + total bounding
// box cells) to build, O(faces per cell) per query.
class PointLocator {
 public:
  PointLocator(const Disc& disc, const Drawing& drawing);
  ~PointLocator();
  PointLocator(PointLocator&&) noexcept;
  // (u, v) need not be canonical. Throws Unsupported when (u, v) is outside the
  // closed unit square, InternalError when no face holds it (the drawing
  // was not a bijection onto the square).
  FaceLocation locate(const mpq_class& u, const mpq_class& v) const;
  // The same, testing every face (no bucket grid): the reference for tests
  // and benchmarks.
  FaceLocation locate_brute_force(const mpq_class& u, const mpq_class& v) const;
  const LocateStats& stats() const { return stats_; }
  // The drawing's coordinates of disc vertex i, exactly.
  const std::array<mpq_class, 2>& point(std::uint32_t i) const { return q_[i]; }

 private:
  // A query point, canonical and inside the square, with its perturbation
  // directions d1, d2 and its doubles (the filter's), made once per query.
  struct Query {
    mpq_class u, v, d1x, d1y, d2x, d2y;
    double du = 0, dv = 0;
  };
  static Query query(const mpq_class& u, const mpq_class& v);
  bool holds(std::uint32_t f, const Query& q, FaceLocation* out) const;
  const Disc* disc_;
  std::vector<std::array<mpq_class, 2>> q_;      // exact coordinates
  std::vector<std::array<double, 2>> d_;         // their doubles (filter)
  FaceGrid grid_;
  mutable LocateStats stats_;
};

}  // namespace cutfold
