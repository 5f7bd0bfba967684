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
// undone. nullopt when neither works (more than four ears, say: a boundary
// triangle whose apex must be a corner). Cost: O(n c) for n boundary
// vertices and c chords, at most about 10^8 steps (beyond that only the
// default's turns at every n / 4096-th vertex are tried).
std::optional<std::array<std::size_t, 4>> corners_avoiding_chords(const Disc& disc,
                                                                  const std::vector<std::array<std::size_t, 2>>& chords);

}  // namespace cutfold
