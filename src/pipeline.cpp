#include "cutfold/pipeline.hpp"

#include <chrono>

#include "cutfold/error.hpp"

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
  // §2.2's facts as checks: planar embedding, 3-connected.
  GraphChecks graph;
  t = clock::now();
  Skeleton skeleton = skeleton_of(split.disc);
  EmbeddingCheck rot = verify_rotation_system(skeleton);
  graph.rotation_ms = ms_since(t);
  graph.planar = rot.ok;
  graph.planar_method = "rotation system traced, Euler's formula, faces = triangles + boundary";
  if (!rot.ok) graph.problem = rot.problem;
  if (options.boyer_myrvold || skeleton.vertices <= options.boyer_myrvold_limit) {
    t = clock::now();
    EmbeddingCheck boost_rot = verify_rotation_system_boost(skeleton);
    graph.planar = graph.planar && boost_rot.ok;
    graph.planar_method += "; boost::planar_face_traversal agrees";
    if (!boost_rot.ok && graph.problem.empty()) graph.problem = boost_rot.problem;
    PlanarityResult bm = boyer_myrvold(skeleton.vertices, skeleton.edges, true);
    graph.boyer_myrvold_ms = ms_since(t);
    graph.boyer_myrvold_run = true;
    graph.boyer_myrvold_planar = bm.planar;
    graph.planar = graph.planar && bm.planar;
    graph.planar_method += "; boost::boyer_myrvold_planarity_test agrees";
    if (!bm.planar && graph.problem.empty())
      graph.problem = "Boyer-Myrvold found a Kuratowski subgraph of " + std::to_string(bm.kuratowski.size()) + " edges";
  }
  t = clock::now();
  TriconnectivityResult tri = triconnected_disc(split.disc);
  graph.triconnected_ms = ms_since(t);
  graph.triconnected = tri.triconnected;
  graph.triconnected_method = tri.method;
  if (!tri.triconnected && graph.problem.empty())
    graph.problem = tri.separation.size() == 2 ? "separation pair " + std::to_string(tri.separation[0]) + ", " +
                                                     std::to_string(tri.separation[1])
                                               : "fewer than 4 vertices";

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
  if (!cert.bijective && options.exact_rung) {
    t = clock::now();
    std::size_t steps = 0;
    try {
      drawing = solver.exact_drawing(&steps);
      cert = certify_drawing(split.disc, drawing);
    } catch (const Unsupported&) {
      // the exact answer would be too large to hold: stay uncertified
    } catch (const InternalError&) {
      // the exact solver's own check failed: stay uncertified
    }
    ladder.push_back({"rational", drawing.bits, static_cast<int>(steps), cert.bijective, cert.flipped,
                      cert.zero_area, ms_since(t)});
  }
  t = clock::now();
  EmbeddingCheck order = drawing_realizes_rotation(skeleton, drawing);
  graph.drawing_order_ms = ms_since(t);
  graph.embedding_verified = rot.ok && order.ok;
  graph.embedding_method = "exact angular order of neighbours at every vertex equals the rotation system";
  if (!order.ok && graph.problem.empty()) graph.problem = order.problem;
  if (!drawing.exact_uv.empty()) {
    Drawing nearest;
    nearest.uv = drawing.uv;
    double_cert = certify_drawing(split.disc, nearest);
  }
  return UnfoldResult{std::move(cut), std::move(split.disc), split.chords_split, std::move(placement),
                      std::move(drawing), stats, std::move(cert), std::move(double_cert), std::move(ladder), std::move(graph), times};
}

}  // namespace cutfold
