// split_chords: Figure 7.
#pragma once

#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct ChordSplitResult {
  Disc disc;
  std::size_t chords_split = 0;
};

// A chord is an interior edge whose two ends are both on the boundary.
// Each is split at its midpoint on the surface, the new vertex joined to the
// two opposite corners (2 faces become 4). The new vertex is interior and
// its four edges each have an interior end, so no new chord appears and one
// pass removes them all (proofs/chord_free_disc.md). The midpoint is a new
// surface point: the written mesh is the input refined there, with
// DiscData::midpoint_of recording which edge. Cost: O(F log F) to find the
// chords, O(1) expected per split.
ChordSplitResult split_chords(const Disc& disc);

}  // namespace cutfold
