// Consistent cuts of two closed genus-0 surfaces through the same ordered
// landmarks (cut/landmark_cut.hpp), their shared boundary ticks
// (boundary/chain_placement.hpp), and their consistent augmentation: Gu,
// Gortler and Hoppe's (2002) augmentation, where a path added to one cut
// needs its partner on the other, done by adding a landmark pair.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/boundary/chain_placement.hpp"
#include "cutfold/cut/landmark_cut.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

struct ConsistentCutOptions {
  // Landmark pairs added at most (each a round of two uniform Tutte
  // drawings); 0: the given landmarks only.
  int max_added = 16;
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
  std::vector<std::array<std::uint32_t, 2>> landmarks;  // chain order, added pairs included
  std::vector<char> added;                              // per landmark: 1 if the augmentation added it
  LandmarkChainCut a, b;
  ChainTicks ticks;
  std::size_t starved = 0;  // the kept cuts' uniform Tutte drawings: starved faces of both
  double l2 = 0;            // ... and the larger L2 stretch
  std::vector<ConsistentRound> rounds;
};

// Chains the landmarks (chain_order), cuts both surfaces along the chain,
// then augments: each round draws both discs with uniform Tutte weights on
// the shared placement, takes the worse of the two surfaces' extremities
// (local maxima of the distance to the cut, by the largest vertex
// stretch), finds its partner on the other surface (the vertex nearest its
// point of the square in the other drawing, then uphill in the distance to
// that surface's cut to a local maximum), and appends the pair to the end
// of the chain it is nearer; the pair is kept while the score falls by the
// margin. Throws what landmark_chain_cut and chain_ticks throw for the
// given landmarks; an added pair whose chain cannot be traced ends the
// augmentation. Cost: per round two chain cuts, two openings, two uniform
// Tutte solves.
ConsistentCuts consistent_cuts(const ConnectedMesh& a, const ConnectedMesh& b,
                               std::vector<std::array<std::uint32_t, 2>> landmarks,
                               const ConsistentCutOptions& options = {});

}  // namespace cutfold
