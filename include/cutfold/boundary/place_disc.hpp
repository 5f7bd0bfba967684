// A cut opened into a disc, its chords split or corners chosen so that none
// needs it, its boundary placed: the disc a drawing is made on.
#pragma once

#include <functional>
#include <string>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/cut/find_cut.hpp"

namespace cutfold {

// Where a disc's boundary goes, given the disc after chord splitting.
using DiscPlacer = std::function<BoundaryPlacement(const Disc&)>;

struct PlacedDisc {
  Disc disc;                     // after chord splitting, when chords were split
  std::size_t chords_split = 0;  // chords split (their midpoints are new surface points)
  BoundaryPlacement placement;
  std::size_t chords = 0;        // the opened disc's chords (interior edges with both ends on the boundary)
  std::string chords_note;       // when chords were split: why corners could not leave them alone
  double open_ms = 0, split_ms = 0, place_ms = 0;
};

// open_along_cut, then: when corners_for_chords and drawing_keeps_chords
// (a drawing that may draw chords, DrawingMethodInfo::keeps_chords), on
// the square without a placer, and four
// corners put the two ends of every chord on different sides
// (corners_avoiding_chords), those corners and no split, so the map sits
// on the input mesh (proofs/chord_free_disc.md); otherwise split_chords
// and the boundary placed by `placer` when given, else by place_boundary
// with `shape`. Throws what those throw. Cost: O(F log F).
PlacedDisc place_disc(const ConnectedMesh& mesh, const CutGraph& cut, BoundaryShape shape, bool corners_for_chords,
                      bool drawing_keeps_chords, const DiscPlacer* placer = nullptr);

}  // namespace cutfold
