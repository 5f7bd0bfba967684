// The pipeline, as a table of contents: each stage called once, in order
// (DESIGN.md). Applications start from unfold().
#pragma once

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/graph/embedding.hpp"
#include "cutfold/graph/planarity.hpp"
#include "cutfold/graph/skeleton.hpp"
#include "cutfold/graph/triconnectivity.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

struct UnfoldOptions {
  BoundaryShape boundary = BoundaryShape::Square;  // the paper's unit square
  TutteWeights weights = TutteWeights::Uniform;    // the paper's Tutte drawing
  CutOptions cut;                                  // both shortening steps on
  int max_bits = 8192;  // the precision ladder's last refinement rung (bits of MPFR precision)
  bool exact_rung = true;  // after the refinement rungs: the exact rational solution (Dixon lifting)
  // Boyer-Myrvold runs as a cross-check on skeletons of at most this many
  // vertices (it is far from linear on mesh graphs), or always when asked.
  std::size_t boyer_myrvold_limit = 20000;
  bool boyer_myrvold = false;
};

// The three facts §2.2 rests on, each checked on the disc's skeleton (after
// chord splitting), and the drawing's agreement with the embedding.
struct GraphChecks {
  bool planar = false;               // the rotation system is a planar embedding (and Boyer-Myrvold agrees when run)
  std::string planar_method;
  bool boyer_myrvold_run = false;
  bool boyer_myrvold_planar = false;
  bool embedding_verified = false;   // the drawing's exact angular orders are the rotation system's
  std::string embedding_method;
  std::string problem;               // the first failure of any check, with its place
  bool triconnected = false;
  std::string triconnected_method;
  double rotation_ms = 0, triconnected_ms = 0, boyer_myrvold_ms = 0, drawing_order_ms = 0;
};

// One rung of the precision ladder: the drawing it produced and its verdict.
struct LadderRung {
  std::string arithmetic;  // "double", "bigfloat" (a refinement rung) or "rational" (the exact rung, rounded)
  int bits = 53;
  int iterations = 0;      // refinement steps (0 for the double solve)
  bool bijective = false;
  std::size_t flipped = 0, zero_area = 0;
  double ms = 0;
};

// Wall-clock milliseconds per stage.
struct StageTimes {
  double cut = 0, open = 0, split = 0, place = 0, solve = 0, certify = 0;
};

struct UnfoldResult {
  CutGraph cut;
  Disc disc;                  // after chord splitting
  std::size_t chords_split = 0;
  BoundaryPlacement placement;
  Drawing drawing;
  TutteStats solve;
  Certificate certificate;    // computed exactly on the drawing's own numbers
  // When the drawing is big-float: the certificate of its nearest doubles
  // (what an OBJ can hold); otherwise equal to `certificate`.
  Certificate double_certificate;
  std::vector<LadderRung> ladder;  // every rung tried, in order
  GraphChecks graph;
  StageTimes times;
};

// find_cut -> open_along_cut -> split_chords -> place_boundary ->
// Tutte solve -> certify_drawing, and while the certificate fails, the
// precision ladder: refine to 128, 256, ... max_bits bits and certify each
// (proofs/precision_ladder.md). Returns whatever the last certificate says;
// callers must not hand out a map whose certificate is not bijective
// (the texture command refuses to write one).
UnfoldResult unfold(const ClosedMesh& mesh, const UnfoldOptions& options = {});

}  // namespace cutfold
