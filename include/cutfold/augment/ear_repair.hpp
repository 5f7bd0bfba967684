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
  std::size_t moved = 0;           // moves kept (0 unless repaired)
  std::size_t tried = 0;           // candidate cuts opened into a disc and judged
  // Phase one, judged on the cut without opening the disc:
  std::size_t ears_before = 0;     // ears where the cut turns round one face, on the cut given
  std::size_t ears_after = 0;      // after the local moves
  std::size_t surface_ears = 0;    // faces with two edges on the surface's own boundary (no cut moves them)
  std::size_t judged = 0;          // local moves judged
  // The longest side's boundary length over a quarter of the perimeter, at
  // the corners the placement takes on the cut returned (1: equal sides).
  double side_imbalance = 0;
  double seam_growth = 1;          // the seams' length on the cut reached over the cut given
  // Set by unfold on small surfaces, where both maps are drawn: the L2
  // stretch of the map on the repaired cut and of the split map.
  bool compared = false;
  double l2_on_mesh = 0, l2_split = 0;
  bool repaired = false;           // the cut returned needs four corners or fewer and differs from the one given
                                   // (unfold: and its map was kept)
};

// When the disc `cut` opens into needs more than four corners for its
// chords (corners_needed), tries to bring it to four or fewer by moving
// the cut off its ears, in two phases.
// Phase one works on the cut's edges alone. An ear is where the boundary
// walk turns round a single face; per ear, the moves are: where the cut
// passes through the apex, the ear's third edge instead of its two; and
// one of its two cut edges and the branch beyond it up to `tail` edges
// (through vertices of that branch alone) out of the cut, the branch's new
// end joined to a cut vertex within four rings, one candidate per edge it
// may arrive by (the shortest path through vertices off the cut to that
// edge's other end), spurs pruned. A move is judged by the ears at the
// vertices it touches; among those that remove some, the one adding the
// least seam is kept when its change of the cut graph's V - E is 0 and the
// walk still covers every cut side; passes go on while one removes an ear.
// Phase two, when five or six corners are still needed or four make
// unequal sides, opens the disc per candidate (a branch taken back and
// rejoined by the shortest path to each cut vertex within three rings) and
// keeps the one whose chords need the fewest corners, then the one with
// the most equal sides.
// No move or candidate may make the seams longer than `max_growth` times
// the cut given (on a coarse mesh each move costs long edges, and a longer
// seam is a more stretched map: splitting chords is then the better map).
// Returns the repaired cut when four corners then suffice with sides at
// most `max_imbalance` times a quarter of the boundary, else the cut as
// given (a partial repair would change the map and still split chords).
// Any cut that opens the surface into a disc serves the map; the cut
// returned is opened and checked again, and the drawing is certified.
// Cost: two openings of the disc, O(F log F) each; phase one judges at
// most `local_budget` moves, O(1) each, and walks the cut, O(cut), per
// move it may keep; phase two at most `budget` more openings (0: none).
CutGraph repair_junction_ears(const ConnectedMesh& mesh, const CutGraph& cut, EarRepair* report = nullptr,
                              int tail = 3, int budget = 240, double max_imbalance = 1.5,
                              double max_growth = 1.1, std::size_t local_budget = 100000);

}  // namespace cutfold
