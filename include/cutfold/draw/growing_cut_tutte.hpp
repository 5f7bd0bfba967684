// GrowingCutTutte: the uniform Tutte drawings of the discs of a cut that
// grows, from one Cholesky factorization.
#pragma once

#include <cstddef>
#include <memory>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct GrowingCutStats {
  std::size_t factorizations = 0;  // fresh Cholesky factorizations
  std::size_t deleted_rows = 0;    // rows taken out of a factorization (cholmod_rowdel)
  std::size_t midpoint_updates = 0;  // discs whose chord midpoints entered by Woodbury's identity
  std::size_t fresh_drawings = 0;    // discs drawn by tutte_drawing instead (too many midpoints or too high a rank)
};

// The augmentation (augment_cut) draws the disc of every cut it tries,
// each cut containing the last. With uniform weights the system of such a
// disc is a principal submatrix of the last one's: an interior vertex keeps
// its neighbours and its degree when a path is cut open, and the vertices
// of the new path leave the system (proofs/growing_cut_tutte.md). So the
// first disc's system is factorized once (CHOLMOD, LDL^T), and each later
// disc's factor is made from the last by deleting the rows of the vertices
// it lost (cholmod_rowdel: a rank-2 update along the elimination tree, far
// cheaper than a factorization); the new boundary's placement is only the
// right-hand side. On bunny00.off subdivided twice (603k unknowns), a
// factorization took 2.7 s and a round's deletions a fraction of it
// (docs/decisions.md, "The augmentation's factorization, kept").
//
// draw(disc, placement) returns the drawing tutte_drawing(disc, placement,
// Uniform) computes, up to rounding (the same system, solved through
// another factorization of it). The disc must come from the same surface
// as the first one drawn: its interior vertices are named by surface
// vertex. A disc whose system is not a principal submatrix of the held
// one (an interior vertex the held system had lost, or whose neighbours
// differ: another surface, a cut that shrank) is factorized afresh and
// held in its place. Chord midpoints inside the disc (not surface
// vertices, so never held) enter through their Schur complement, an
// update of low rank applied by Woodbury's identity in the same solve;
// past 64 midpoints or the update's rank limit the disc is drawn by
// tutte_drawing, the held factor kept.
// Cost of a later disc: the deletions, one solve (two triangular solves
// with L), O(F) to check the rows and assemble the right-hand side.
class GrowingCutTutte {
 public:
  // most_update_rank: the largest rank of the chord midpoints' update
  // (one solve with that many more columns); a disc needing more is drawn
  // by tutte_drawing.
  explicit GrowingCutTutte(std::size_t most_update_rank = 16);
  ~GrowingCutTutte();
  GrowingCutTutte(const GrowingCutTutte&) = delete;
  GrowingCutTutte& operator=(const GrowingCutTutte&) = delete;

  Drawing draw(const Disc& disc, const BoundaryPlacement& placement);
  const GrowingCutStats& stats() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cutfold
