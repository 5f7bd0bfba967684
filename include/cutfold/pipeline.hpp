// The pipeline, as a table of contents: each stage called once, in order
// (DESIGN.md). Applications start from unfold().
#pragma once

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {

struct UnfoldOptions {
  BoundaryShape boundary = BoundaryShape::Square;  // the paper's unit square
  TutteWeights weights = TutteWeights::Uniform;    // the paper's Tutte drawing
  CutOptions cut;                                  // both shortening steps on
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
  Certificate certificate;    // computed on drawing.uv exactly
  StageTimes times;
};

// find_cut -> open_along_cut -> split_chords -> place_boundary ->
// tutte_drawing -> certify_drawing. Returns whatever the certificate says;
// callers must not hand out a map whose certificate is not bijective
// (the texture command refuses to write one).
UnfoldResult unfold(const ClosedMesh& mesh, const UnfoldOptions& options = {});

}  // namespace cutfold
