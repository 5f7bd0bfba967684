// Corners that leave the disc's chords alone: where four corners can be
// chosen so that no chord has both ends on one side of the square, the
// chords need no splitting (Floater 2003: a convex placement on which no
// interior edge joins two points of one straight side has a one-to-one
// Tutte drawing; proofs/chord_free_disc.md, "Corners instead of splits"),
// and the map sits on the input mesh itself.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include "cutfold/cut/disc.hpp"

namespace cutfold {

// The disc's chords (interior edges with both ends on the boundary) as
// positions in Disc::boundary(), i < j, sorted. Cost: O(F log F).
std::vector<std::array<std::size_t, 2>> boundary_chords(const Disc& disc);

// Four corners, positions in Disc::boundary() in increasing order, such
// that both open arcs of the boundary between the ends of every chord hold
// a corner (so no chord lies along a side), chosen as follows, the first
// that works: the corners at the quarter points of arc length, turned
// round the loop (the sides keep equal length; every turn that puts a
// corner at a boundary vertex is tried, nearest to the default first);
// then, from the turn that leaves the fewest chords on a side, each such
// chord's arc given the corner nearest to it, while no earlier chord is
// undone; then the fewest corners that do it (corners_needed), when four
// or fewer, with the rest added half-way along the longest gaps. nullopt
// exactly when no four corners do it (more than four ears, say: a boundary
// triangle whose apex must be a corner). Cost: O(n c) for n boundary
// vertices and c chords, at most about 10^8 steps (beyond that only the
// default's turns at every n / 4096-th vertex are tried).
std::optional<std::array<std::size_t, 4>> corners_avoiding_chords(const Disc& disc,
                                                                  const std::vector<std::array<std::size_t, 2>>& chords);

// The fewest corners that put a corner inside both open arcs of every
// chord, with one such set (positions, increasing). Each chord gives two
// arcs of positions on the loop; every such set holds a position of the
// shortest arc, and once one position p is fixed the arcs without p are
// intervals of a line, which the greedy choice (each next corner at the
// right end of the first interval not yet holding one) covers with the
// fewest points. So trying every p of the shortest arc gives the minimum
// (proofs/chord_free_disc.md, "When four corners exist, they are found").
// Cost: O(a c log c) for a shortest arc of a positions. `exact` is false
// when a * c passes 5 * 10^7 and only every k-th p was tried (then
// `count` is an upper bound).
struct CornersNeeded {
  std::size_t count = 0;
  std::vector<std::size_t> corners;
  std::size_t ears = 0;  // chords with a single position on one arc: that position must be a corner
  bool exact = true;
};
CornersNeeded corners_needed(std::size_t boundary_size, const std::vector<std::array<std::size_t, 2>>& chords);

}  // namespace cutfold
