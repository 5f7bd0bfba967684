// Ears where two cut paths meet: a junction of the cut whose two branches
// leave it along two edges of one face opens into a disc with an ear (that
// face's third edge is a chord cutting off the junction alone), and every
// ear's apex must be a corner of the square for its chord to stay off a
// side. When more than four corners would be needed, chords are split and
// the map leaves the input mesh. repair_junction_ears moves such junctions
// along the cut until four corners suffice, where it can.
#pragma once

#include <cstddef>

#include "cutfold/cut/find_cut.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

struct EarRepair {
  std::size_t corners_before = 0;  // corners the chords of the cut as given need (corners_needed)
  std::size_t corners_after = 0;   // of the cut returned
  std::size_t moved = 0;           // junctions moved (0 unless repaired)
  std::size_t tried = 0;           // candidate cuts opened and judged
  // The longest side's boundary length over a quarter of the perimeter, at
  // the corners the placement takes on the cut returned (1: equal sides).
  double side_imbalance = 0;
  bool repaired = false;           // the cut returned needs four corners or fewer and differs from the one given
};

// When the disc `cut` opens into needs more than four corners for its
// chords (corners_needed) but at most six, tries to bring it to four
// or fewer by moving the junctions at ears: per ear at a junction, one of
// its two cut edges and the branch beyond it up to `tail` edges (through
// vertices of that branch alone) leave the cut, and the branch's new end is
// joined to a cut vertex near the junction by the shortest path through
// vertices off the cut; each candidate must still cut the surface into a
// disc (cut_from_edges), and the one whose chords need the fewest corners
// is kept while that number falls. Returns the repaired cut when four
// corners then suffice, else the cut as given (a partial repair would
// change the map and still split chords). Any cut that opens the surface
// into a disc serves the map; the drawing is certified as always.
// Cost: at most `budget` openings of the disc, O(F log F) each.
CutGraph repair_junction_ears(const ConnectedMesh& mesh, const CutGraph& cut, EarRepair* report = nullptr,
                              int tail = 3, int budget = 240, double max_imbalance = 1.5);

}  // namespace cutfold
