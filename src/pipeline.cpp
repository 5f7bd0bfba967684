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
  TutteSolver solver(split.disc, placement, options.weights);
  Drawing drawing = solver.solve_double(&stats);
  times.solve = ms_since(t);
  t = clock::now();
  Certificate cert = certify_drawing(split.disc, drawing);
  times.certify = ms_since(t);
  std::vector<LadderRung> ladder{{"double", 53, 0, cert.bijective, cert.flipped, cert.zero_area,
                                  times.solve + times.certify}};
  Certificate double_cert = cert;
  for (int bits = 128; !cert.bijective && bits <= options.max_bits; bits *= 2) {
    t = clock::now();
    RefineStats rs;
    drawing = solver.refine(drawing, bits, &rs);
    cert = certify_drawing(split.disc, drawing);
    ladder.push_back({"bigfloat", bits, rs.iterations, cert.bijective, cert.flipped, cert.zero_area, ms_since(t)});
  }
  if (!drawing.exact_uv.empty()) {
    Drawing nearest;
    nearest.uv = drawing.uv;
    double_cert = certify_drawing(split.disc, nearest);
  }
  return UnfoldResult{std::move(cut), std::move(split.disc), split.chords_split, std::move(placement),
                      std::move(drawing), stats, std::move(cert), std::move(double_cert), std::move(ladder), times};
}

}  // namespace cutfold
