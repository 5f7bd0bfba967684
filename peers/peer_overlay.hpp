// CGAL's exact overlay (Arrangement_2 + CGAL::overlay on the
// Exact_predicates_exact_constructions_kernel) of two drawings of the
// square: the baseline that overlay_drawings is measured and checked
// against. CGAL stays in peer_overlay.cpp.
#pragma once

#include <gmpxx.h>

#include <array>
#include <cstdint>
#include <vector>

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"

namespace peer {

struct CgalOverlay {
  std::size_t faces = 0, edges = 0, vertices = 0;     // bounded faces of the overlay arrangement
  std::vector<std::array<std::uint32_t, 2>> face_pairs;  // per bounded face: (A triangle, B triangle), sorted
  std::vector<std::array<mpq_class, 2>> points;          // every vertex, exactly, sorted
  double build_ms = 0;    // both arrangements from the drawings' edges
  double overlay_ms = 0;  // CGAL::overlay alone
};

// Builds an arrangement of each drawing's edges (insert_non_intersecting_curves:
// the drawings are certified, so edges meet only at shared ends), tags each
// bounded face with its triangle, and overlays them with
// Arr_face_overlay_traits. Requires double drawings (exact_uv empty); with
// `collect` false only the counts and times are filled.
CgalOverlay cgal_overlay(const cutfold::Disc& a, const cutfold::Drawing& da, const cutfold::Disc& b,
                         const cutfold::Drawing& db, bool collect = true);

}  // namespace peer
