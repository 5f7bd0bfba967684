#include "cutfold/pipeline.hpp"

#include <chrono>
#include <map>
#include <future>
#include <cstdio>
#include <cmath>
#include <optional>
#include <sstream>

#include "cutfold/draw/float32.hpp"
#include "cutfold/error.hpp"
#include "cutfold/graph/drawing_order.hpp"
#include "cutfold/graph/embedding.hpp"
#include "cutfold/graph/planarity.hpp"
#include "cutfold/graph/skeleton.hpp"
#include "cutfold/graph/triconnectivity.hpp"

namespace cutfold {

// The largest surface on which repair_junction_ears's phase two (a disc
// opened per candidate) runs; phase one (local moves) runs at every size.
constexpr std::size_t kEarRepairFaces = 200000;
// Up to this many faces the map on the repaired cut is weighed against the
// split map of the cut as augmented, and loses when its L2 stretch is above
// kEarRepairL2Tolerance times the split map's.
constexpr std::size_t kEarRepairCompareFaces = 30000;
constexpr double kEarRepairL2Tolerance = 1.05;
// The repair's bounds: the longest side over a quarter of the boundary,
// and the seams' length over the augmentation's.
constexpr double kEarRepairMaxImbalance = 1.5;
constexpr double kEarRepairMaxGrowth = 1.1;
namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace


namespace {
// Lengths, areas and weights are computed in doubles: a surface must lie
// within 2^200 of the origin and span more than 2^-200, so that the fourth
// powers of its coordinates (cross products squared, in the mean value
// weights and the quality measures) neither overflow nor underflow.
std::string short_number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", x);
  return buf;
}

void require_representable_scale(const ConnectedMesh& mesh) {
  const SurfaceMesh& m = mesh.mesh();
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    const double c[3] = {p.x(), p.y(), p.z()};
    for (int k = 0; k < 3; ++k) {
      if (std::fabs(c[k]) > 0x1p200)
        throw Unsupported(mesh.source() + ": vertex " + std::to_string(mesh.surface().input_vertex()[v.idx()]) +
                              " has a coordinate of magnitude " + short_number(std::fabs(c[k])) +
                              ", beyond 2^200: lengths and areas would overflow doubles; scale the model down",
                          Location{mesh.source(), -1, -1, static_cast<std::int64_t>(mesh.surface().input_vertex()[v.idx()])});
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  const double extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
  if (!(extent > 0x1p-200))
    throw Unsupported(mesh.source() + ": the surface spans " + short_number(extent) +
                          " (below 2^-200): lengths and areas would underflow doubles; scale the model up",
                      Location{mesh.source()});
}
}  // namespace

namespace {
// What is measured on a certified drawing (`cert` its certificate): the
// certificate of its nearest doubles (a big-float drawing), the float32
// rounding (repaired and written into `drawing`, with `cert` replaced,
// when `write32` and it certifies), the exact angular order against the
// rotation system, the quality report.
struct DrawingMeasures {
  Certificate double_cert, float32;
  bool float32_written = false;
  QualityReport quality;
};
DrawingMeasures measure_drawing(const Disc& disc, const BoundaryPlacement* placement, const Skeleton& skeleton,
                                bool rotation_ok, bool write32, Drawing& drawing, Certificate& cert,
                                StageTimes& times, GraphVerdict& graph) {
  using clock = std::chrono::steady_clock;
  DrawingMeasures m;
  m.double_cert = cert;
  if (!drawing.exact_uv.empty()) {
    Drawing nearest;
    nearest.uv = drawing.uv;
    m.double_cert = certify_drawing(disc, nearest, placement);
  }
  // float32: what GPUs and glTF hold.
  auto t = clock::now();
  // Repaired (interior vertices nudged by a few float32 ulps) only when the
  // result will be written; otherwise the verdict is on the nearest
  // float32 values, what a GPU would load from the written doubles.
  Float32Rounding rounded = round_to_float32(disc, drawing.uv, write32 ? 4 : 0);
  const bool already = rounded.unchanged;
  Drawing f32;
  f32.uv = std::move(rounded.uv);
  f32.method = drawing.method;
  f32.arithmetic = drawing.exact_uv.empty() ? drawing.arithmetic : "double";
  f32.bits = drawing.exact_uv.empty() ? drawing.bits : 53;
  m.float32 = certify_drawing(disc, f32, placement);
  if (m.float32.bijective && drawing.exact_uv.empty() && (already || write32)) {
    drawing.uv = std::move(f32.uv);
    cert = m.double_cert = m.float32;
    m.float32_written = true;
  }
  times.certify += ms_since(t);
  t = clock::now();
  EmbeddingVerdict order = drawing_realizes_rotation(skeleton, drawing);
  graph.drawing_order_ms = ms_since(t);
  graph.embedding_verified = rotation_ok && order.ok;
  graph.embedding_method = "exact angular order of neighbours at every vertex equals the rotation system";
  if (!order.ok && graph.problem.empty()) graph.problem = order.problem;
  t = clock::now();
  m.quality = measure_quality(disc, drawing.uv);
  times.quality = ms_since(t);
  return m;
}

// §2.2's facts as checks on the disc's skeleton: the rotation system is a
// planar embedding (Boyer-Myrvold and Boost's face traversal agreeing, on
// skeletons small enough), and the disc is 3-connected.
struct SkeletonChecks {
  Skeleton skeleton;
  bool rotation_ok = false;
  GraphVerdict graph;
};
SkeletonChecks check_skeleton(const Disc& disc, const UnfoldOptions& options) {
  using clock = std::chrono::steady_clock;
  SkeletonChecks out;
  GraphVerdict& graph = out.graph;
  auto t = clock::now();
  out.skeleton = skeleton_of(disc);
  const Skeleton& skeleton = out.skeleton;
  EmbeddingVerdict rot = verify_rotation_system(skeleton);
  graph.rotation_ms = ms_since(t);
  out.rotation_ok = rot.ok;
  graph.planar = rot.ok;
  graph.planar_method = "rotation system traced, Euler's formula, faces = triangles + boundary";
  if (!rot.ok) graph.problem = rot.problem;
  if (options.boyer_myrvold || skeleton.vertices <= options.boyer_myrvold_limit) {
    t = clock::now();
    EmbeddingVerdict boost_rot = verify_rotation_system_boost(skeleton);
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
  TriconnectivityResult tri = triconnected_disc(disc);
  graph.triconnected_ms = ms_since(t);
  graph.triconnected = tri.triconnected;
  graph.triconnected_method = tri.method;
  if (!tri.triconnected && graph.problem.empty())
    graph.problem = tri.separation.size() == 2 ? "separation pair " + std::to_string(tri.separation[0]) + ", " +
                                                     std::to_string(tri.separation[1])
                                               : "fewer than 4 vertices";
  // The drawn order's check (drawing_realizes_rotation) reads the rotation
  // and the edges alone; the faces and the outer loop are not kept through
  // the drawing (14 MB at 1.2M faces).
  std::vector<std::array<std::uint32_t, 3>>().swap(out.skeleton.triangles);
  std::vector<std::uint32_t>().swap(out.skeleton.outer);
  return out;
}

// Everything after the cut: open, split chords, place (by `placer` when
// given), check the skeleton, draw, certify, round to float32, measure.
UnfoldResult draw_on_cut(const ConnectedMesh& mesh, CutGraph cut, std::vector<AugmentRound> rounds, StageTimes times,
                         const UnfoldOptions& options, const DiscPlacer* placer, const Progress& progress) {
  const DrawingMethodInfo& method = drawing_method_info(options.draw.method);
  PlacedDisc pd = place_disc(mesh, cut, options.boundary, options.corners_for_chords, method.keeps_chords, placer);
  times.open += pd.open_ms;
  times.split += pd.split_ms;
  times.place += pd.place_ms;
  SkeletonChecks checks = check_skeleton(pd.disc, options);

  // The drawing stage, judged by the exact certificate; the judge keeps the
  // certificate of the drawing it saw last, which draw_disc returns.
  Certificate cert;
  const Disc& disc = pd.disc;
  const BoundaryPlacement* on_placement = method.uses_placement ? &pd.placement : nullptr;
  DrawingJudge judge = [&](const Drawing& d) {
    cert = certify_drawing(disc, d, on_placement);
    return DrawVerdict{cert.bijective, cert.flipped, cert.zero_area};
  };
  // The multilevel start's proxy, judged the same way (its certificate not kept).
  const DiscJudge proxy_judge = [&method](const Disc& proxy, const BoundaryPlacement& placement, const Drawing& d) {
    const Certificate c = certify_drawing(proxy, d, method.uses_placement ? &placement : nullptr);
    return DrawVerdict{c.bijective, c.flipped, c.zero_area};
  };
  DrawResult drawn = draw_disc(pd.disc, pd.placement, options.draw, judge, progress, proxy_judge);  // btt refines pd.disc (the judge's `disc`)
  times.solve = drawn.solve_ms;
  times.certify = drawn.judge_ms;
  times.untangle = drawn.untangle_ms;
  times.optimize = drawn.optimize_ms;
  const bool write32 = options.float32 && drawn.optimized && drawn.drawing.exact_uv.empty();
  DrawingMeasures measured = measure_drawing(pd.disc, on_placement, checks.skeleton, checks.rotation_ok, write32,
                                             drawn.drawing, cert, times, checks.graph);
  Drawing drawing = std::move(drawn.drawing);
  drawn.drawing = Drawing{};
  drawn.optimization.drawing = Drawing{};  // moved to `drawing`
  std::string chords_note = pd.chords_split > 0 ? pd.chords_note : "";
  return UnfoldResult{std::move(cut),
                      std::move(rounds),
                      /*ear_repair=*/EarRepair{},
                      /*cut_fallback=*/"",
                      std::move(pd.disc),
                      pd.chords,
                      pd.chords_split,
                      std::move(chords_note),
                      std::move(pd.placement),
                      std::move(checks.graph),
                      std::move(drawing),
                      std::move(drawn),
                      std::move(cert),
                      std::move(measured.double_cert),
                      measured.float32.bijective,
                      measured.float32_written,
                      std::move(measured.quality),
                      times};
}
}  // namespace

std::vector<std::uint32_t> input_faces(const ConnectedMesh& mesh, const UnfoldResult& r) {
  const SurfaceMesh& m = mesh.mesh();
  const auto& d = r.disc.data();
  std::map<std::array<std::uint32_t, 3>, std::uint32_t> face_of;  // sorted mesh vertices -> mesh face
  for (auto f : m.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) t[k++] = static_cast<std::uint32_t>(v.idx());
    std::sort(t.begin(), t.end());
    face_of[t] = static_cast<std::uint32_t>(f.idx());
  }
  const auto& input = mesh.surface().input_face();
  // Per added point: the mesh vertices of the smallest mesh simplex it lies
  // in. A chord's midpoint lies between two mesh vertices; a BTT bend lies
  // between two earlier points (on an edge, or across a face), whose own
  // supports it joins. Points are added after the points they lie between.
  std::vector<std::vector<std::uint32_t>> support(d.points.size() - d.mesh_vertices);
  for (std::size_t k = 0; k < support.size(); ++k) {
    std::vector<std::uint32_t>& s = support[k];
    for (const std::uint32_t q : d.midpoint_of.at(k)) {
      if (q < d.mesh_vertices) {
        s.push_back(q);
      } else if (q - d.mesh_vertices < k) {
        s.insert(s.end(), support[q - d.mesh_vertices].begin(), support[q - d.mesh_vertices].end());
      } else {
        throw InternalError("input_faces: point " + std::to_string(d.mesh_vertices + k) +
                            " lies between points added after it");
      }
    }
    std::sort(s.begin(), s.end());
    s.erase(std::unique(s.begin(), s.end()), s.end());
  }
  std::vector<std::uint32_t> out;
  out.reserve(d.triangles.size());
  for (std::size_t t = 0; t < d.triangles.size(); ++t) {
    std::vector<std::uint32_t> ends;
    for (auto v : d.triangles[t]) {
      const std::uint32_t p = d.surface_vertex[v];
      if (p < d.mesh_vertices) ends.push_back(p);
      else ends.insert(ends.end(), support[p - d.mesh_vertices].begin(), support[p - d.mesh_vertices].end());
    }
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    if (ends.size() != 3)
      throw InternalError("input_faces: disc face " + std::to_string(t) + " spans " + std::to_string(ends.size()) +
                          " mesh vertices");
    const auto it = face_of.find({ends[0], ends[1], ends[2]});
    if (it == face_of.end()) throw InternalError("input_faces: disc face " + std::to_string(t) + " is in no mesh face");
    out.push_back(it->second < input.size() ? input[it->second] : it->second);
  }
  return out;
}

void replace_drawing(UnfoldResult& r, Drawing drawing, const UnfoldOptions& options) {
  const BoundaryPlacement* placement = uses_placement(options.draw.method) ? &r.placement : nullptr;
  Certificate cert = certify_drawing(r.disc, drawing, placement);
  if (!cert.bijective) throw InternalError("replace_drawing: the new drawing is not certified");
  const Skeleton skeleton = skeleton_of(r.disc);
  const EmbeddingVerdict rot = verify_rotation_system(skeleton);
  const bool write32 = options.float32 && drawing.exact_uv.empty();
  DrawingMeasures m = measure_drawing(r.disc, placement, skeleton, rot.ok, write32, drawing, cert, r.times, r.graph);
  r.drawing = std::move(drawing);
  r.certificate = std::move(cert);
  r.double_certificate = std::move(m.double_cert);
  r.float32_bijective = m.float32.bijective;
  r.float32_written = m.float32_written;
  r.quality = std::move(m.quality);
}

namespace {
// Why moving the cut off its ears did not put the map on the input mesh,
// appended to the chords' note.
std::string ear_repair_note(const EarRepair& ears) {
  std::ostringstream s;
  s.precision(3);
  if (ears.surface_ears > 4) {
    s << "; " << ears.surface_ears
      << " of the ears are faces with two edges on the surface's own boundary, which no cut moves, so no four "
         "corners can do";
    return s.str();
  }
  s << "; moving the cut off its ears (" << ears.ears_before << " to " << ears.ears_after
    << " where the cut turns round one face";
  if (ears.surface_ears > 0) s << ", and " << ears.surface_ears << " on the surface's own boundary";
  s << ") brought the corners needed to " << ears.corners_after;
  if (ears.compared && ears.corners_after <= 4)
    s << ", but the map on that cut has L2 stretch " << ears.l2_on_mesh << " against " << ears.l2_split
      << " with the chords split (up to " << std::lround((kEarRepairL2Tolerance - 1) * 100) << "% more is taken)";
  else if (ears.corners_after <= 4)
    s << ", but with sides up to " << ears.side_imbalance << " times a quarter of the boundary (at most "
      << kEarRepairMaxImbalance << " is taken)";
  else if (ears.ears_after + ears.surface_ears < ears.corners_after)
    s << " (the others for chords that cut off longer arcs)";
  if (ears.corners_after > 4)
    s << ", with no move lengthening the seams by more than " << std::lround((kEarRepairMaxGrowth - 1) * 100) << "%";
  return s.str();
}
}  // namespace

UnfoldResult unfold(const ConnectedMesh& mesh, const UnfoldOptions& options, const Progress& progress) {
  using clock = std::chrono::steady_clock;
  auto say = [&](const std::string& s) {
    if (progress) progress(s);
  };
  require_representable_scale(mesh);
  StageTimes times;
  auto t = clock::now();
  say("cut: " + std::string(cut_method_name(options.cut.method)));
  CutGraph cut = find_cut(mesh, options.cut);
  times.cut = ms_since(t);
  std::vector<AugmentRound> rounds;
  if (options.cut.method == CutMethod::ShortLoops && options.augment.enabled) {
    t = clock::now();
    const AugmentPlacement placement{options.boundary, options.corners_for_chords,
                                     drawing_method_info(options.draw.method).keeps_chords};
    cut = augment_cut(mesh, std::move(cut), placement, options.augment, options.draw.threads, rounds, progress);
    times.augment = ms_since(t);
  }
  // Junctions at ears moved along the cut where that lets four corners keep
  // every chord off a side (the map then stays on the input mesh).
  EarRepair ears;
  std::optional<CutGraph> unrepaired;  // the augmentation's cut, kept while a repaired one may lose to it
  const std::size_t faces = std::max<std::size_t>(1, mesh.mesh().number_of_faces());
  if (options.cut.method == CutMethod::ShortLoops && options.corners_for_chords && options.repair_junction_ears &&
      options.boundary == BoundaryShape::Square && drawing_method_info(options.draw.method).keeps_chords) {
    t = clock::now();
    // Phase two's candidates each open the disc: at most about 10^7 faces
    // opened in all (240 cuts up to 40k faces, 50 at 200k), and none above
    // 200k faces. Phase one's moves are local: every size.
    const int openings = faces <= kEarRepairFaces ? static_cast<int>(std::min<std::size_t>(240, 10000000 / faces)) : 0;
    CutGraph repaired =
        repair_junction_ears(mesh, cut, &ears, 3, openings, kEarRepairMaxImbalance, kEarRepairMaxGrowth);
    if (ears.repaired) {
      if (faces <= kEarRepairCompareFaces) unrepaired = std::move(cut);
      cut = std::move(repaired);
    }
    times.augment += ms_since(t);
  }
  UnfoldResult out = draw_on_cut(mesh, unrepaired ? CutGraph(cut) : std::move(cut),
                                 unrepaired ? rounds : std::move(rounds), times, options, nullptr, progress);
  // On a small mesh the moved cut's map is weighed against the split one
  // (both drawn, both certified): on a coarse mesh each move lengthens the
  // seams by long edges and pins corners, and a map on the input mesh that
  // stretches much more than the split one is not the better map.
  if (unrepaired) {
    say("cut: drawing the augmentation's cut too, its chords split, to weigh the two maps");
    UnfoldResult split = draw_on_cut(mesh, std::move(*unrepaired), std::move(rounds), times, options, nullptr, progress);
    ears.compared = true;
    ears.l2_on_mesh = out.quality.l2_stretch;
    ears.l2_split = split.quality.l2_stretch;
    if (split.certificate.bijective && split.drawn.optimized == out.drawn.optimized &&
        split.quality.starved_faces <= out.quality.starved_faces &&
        out.quality.l2_stretch > kEarRepairL2Tolerance * split.quality.l2_stretch) {
      ears.repaired = false;
      out = std::move(split);
    }
  }
  out.ear_repair = ears;
  if (out.chords_split > 0 && ears.corners_before > 4) out.chords_note += ear_repair_note(ears);
  // The short-loops cut can leave regions whose every Tutte drawing is
  // beyond doubles and beyond the untangler (a system of loops far from
  // much of the surface); the paper's cut of a closed surface, whose
  // drawing then often holds in doubles, is tried before giving up the
  // optimization. The certificate names the cut that was used.
  if (options.draw.method == DrawingMethod::Optimized && options.cut.method == CutMethod::ShortLoops &&
      options.cut_fallback && !out.drawn.optimized && mesh.closed()) {
    say("cut: the short-loops cut's drawing does not hold in doubles; trying the paper's cut");
    UnfoldOptions paper = options;
    paper.cut.method = CutMethod::Paper;
    try {
      UnfoldResult alt = unfold(mesh, paper, progress);
      if (alt.drawn.optimized && alt.certificate.bijective && alt.quality.starved_faces < out.quality.starved_faces) {
        alt.cut_fallback = "the short-loops cut's drawing did not certify in doubles (" +
                           std::to_string(out.quality.starved_faces) + " starved faces); the paper's cut was used";
        return alt;
      }
    } catch (const InternalError&) {
      throw;  // a broken invariant surfaces, whichever cut broke it
    } catch (const Error&) {
      // keep the short-loops result: certified, though not optimized
    }
  }
  return out;
}

UnfoldResult unfold_along_cut(const ConnectedMesh& mesh, CutGraph cut, const DiscPlacer& placer,
                              const UnfoldOptions& options, const Progress& progress) {
  require_representable_scale(mesh);
  UnfoldOptions fixed = options;
  fixed.draw.optimize.slide_boundary = false;  // the placement is the point: it must stay
  return draw_on_cut(mesh, std::move(cut), {}, {}, fixed, &placer, progress);
}

}  // namespace cutfold
