// Consistent cuts of two closed genus-0 surfaces: trees through the same
// landmarks (cut/landmark_cut.hpp), their shared boundary walk
// (boundary/tree_placement.hpp), and their consistent augmentation: Gu,
// Gortler and Hoppe's (2002) augmentation, where a path added to one cut
// needs its partner on the other, done by adding a landmark pair.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/boundary/tree_placement.hpp"
#include "cutfold/cut/landmark_cut.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

struct ConsistentCutOptions {
  // Landmark pairs the augmentation adds at most (each a round of two
  // uniform Tutte drawings); 0: the given landmarks only (measured: added
  // pairs raise the composed map's L2 stretch where the given landmarks'
  // maps are good, e.g. cow -> bull 1.68 -> 2.87).
  int max_added = 0;
  // morph: when the maps on the given landmarks' trees have starved faces,
  // augment with up to this many pairs, draw again, keep the better maps.
  int rescue = 16;
  double margin = 0.03;  // a pair is kept when it lowers the score (starved faces, else L2) by this fraction
  int patience = 3;      // stop after this many pairs in a row without a gain
};

// One augmentation round.
struct ConsistentRound {
  std::array<std::uint32_t, 2> pair{};  // the pair tried (mesh vertices of A and B)
  bool from_a = true;                   // the extremity was found on A (its partner on B), else on B
  std::size_t starved = 0;              // both uniform Tutte drawings' starved faces, with the pair
  double l2 = 0;                        // the larger of their L2 stretches
  bool kept = false;
  bool traced = true;                   // false: no chain through the pair could be traced (not scored)
};

struct ConsistentCuts {
  std::vector<std::array<std::uint32_t, 2>> landmarks;  // the given pairs, then the added ones (tree node ids)
  std::vector<char> added;                              // per landmark: 1 if the augmentation added it
  LandmarkTrees trees;
  TreeWalk walk;
  std::size_t starved = 0;  // the kept cuts' uniform Tutte drawings: starved faces of both
  double l2 = 0;            // ... and the larger L2 stretch
  std::vector<ConsistentRound> rounds;
};

// Grows both trees through the landmarks (consistent_landmark_trees) and
// places them (tree_walk), then augments: each round draws both discs with
// uniform Tutte weights on the shared placement, takes the surface with the
// larger share of starved faces and its worst extremity (a local maximum
// of the distance to the cut, by the largest vertex stretch), finds its
// partner on the other surface (the vertex nearest its point of the square
// in the other drawing, then uphill in the distance to that surface's cut
// to a local maximum) and adds the pair as a landmark; the pair is kept
// while the score (starved faces of both, then the larger L2) falls by the
// margin. Throws what consistent_landmark_trees and tree_walk throw for
// the given landmarks; an added pair whose trees cannot be grown or placed
// is dropped. Cost: per round two trees, two openings, two uniform Tutte
// solves.
ConsistentCuts consistent_cuts(const ConnectedMesh& a, const ConnectedMesh& b,
                               std::vector<std::array<std::uint32_t, 2>> landmarks,
                               const ConsistentCutOptions& options = {});

}  // namespace cutfold
