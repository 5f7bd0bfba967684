#include "cutfold/pipeline.hpp"

#include <chrono>

namespace cutfold {
namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

UnfoldResult unfold(const ClosedMesh& mesh, const UnfoldOptions& options) {
  using clock = std::chrono::steady_clock;
  StageTimes times;
  auto t = clock::now();
  CutGraph cut = find_cut(mesh, options.cut);
  times.cut = ms_since(t);
  t = clock::now();
  Disc opened = open_along_cut(mesh, cut);
  times.open = ms_since(t);
  t = clock::now();
  ChordSplitResult split = split_chords(opened);
  times.split = ms_since(t);
  t = clock::now();
  BoundaryPlacement placement = place_boundary(split.disc, options.boundary);
  times.place = ms_since(t);
  t = clock::now();
  TutteStats stats;
  Drawing drawing = tutte_drawing(split.disc, placement, options.weights, &stats);
  times.solve = ms_since(t);
  t = clock::now();
  Certificate cert = certify_drawing(split.disc, drawing);
  times.certify = ms_since(t);
  return UnfoldResult{std::move(cut), std::move(split.disc), split.chords_split, std::move(placement),
                      std::move(drawing), stats, std::move(cert), times};
}

}  // namespace cutfold
