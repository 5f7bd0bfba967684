#include "cutfold/pipeline.hpp"

#include "cutfold/boundary/corners.hpp"

#include <chrono>
#include <map>
#include <future>
#include <cstdio>
#include <cmath>
#include <sstream>

#include "cutfold/draw/float32.hpp"
#include "cutfold/error.hpp"

namespace cutfold {
namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// A cut opened, chords split (or corners chosen so that none needs it),
// boundary placed: a disc ready to draw.
struct PlacedDisc {
  Disc disc;
  std::size_t chords_split = 0;
  BoundaryPlacement placement;
  std::size_t chords = 0;  // the opened disc's chords
  std::string chords_note;  // why they were split, when they were
};

// Whether a drawing method's disc may keep chords whose ends the corners
// put on different sides: the Tutte-type drawings (Floater 2003), not the
// combinatorial ones, which need a chord-free disc.
bool keeps_chords(DrawingMethod m) { return m == DrawingMethod::Tutte || m == DrawingMethod::Optimized; }

PlacedDisc place_cut(const ConnectedMesh& mesh, const CutGraph& cut, const UnfoldOptions& o, StageTimes* times,
                     const DiscPlacer* placer = nullptr) {
  auto t = std::chrono::steady_clock::now();
  Disc opened = open_along_cut(mesh, cut);
  if (times) times->open += ms_since(t);
  t = std::chrono::steady_clock::now();
  // Corners instead of splits (proofs/chord_free_disc.md): when four
  // corners put the ends of every chord on different sides, the disc keeps
  // its chords and the map sits on the input mesh.
  std::vector<std::array<std::size_t, 2>> chords = boundary_chords(opened);
  std::string note;
  if (!chords.empty() && !placer && o.boundary == BoundaryShape::Square && o.corners_for_chords &&
      keeps_chords(o.drawing)) {
    if (const auto corners = corners_avoiding_chords(opened, chords)) {
      if (times) times->split += ms_since(t);
      t = std::chrono::steady_clock::now();
      BoundaryPlacement placement = place_boundary(opened, o.boundary, &*corners);
      if (times) times->place += ms_since(t);
      return PlacedDisc{std::move(opened), 0, std::move(placement), chords.size(), ""};
    }
    note = "no four corners put the two ends of each of the " + std::to_string(chords.size()) +
           " chords on different sides of the square (more than four ears, or chords that cross the quarters)";
  } else if (!chords.empty()) {
    note = placer                                      ? "the boundary is placed by the caller (consistent cuts)"
           : o.boundary != BoundaryShape::Square       ? "the circle has no corners to choose"
           : !o.corners_for_chords                      ? "asked for (the paper's Figure 7)"
                                                        : "the drawing method needs a disc without chords";
  }
  ChordSplitResult split = split_chords(opened);
  if (times) times->split += ms_since(t);
  t = std::chrono::steady_clock::now();
  BoundaryPlacement placement = placer ? (*placer)(split.disc) : place_boundary(split.disc, o.boundary);
  if (times) times->place += ms_since(t);
  return PlacedDisc{std::move(split.disc), split.chords_split, std::move(placement), chords.size(), note};
}

// The augmentation's measure of a cut: its Tutte drawing's starved faces
// (texture density 100x below average, the faces without positive area
// among them), then its L2 stretch, which is infinite as soon as one face
// is degenerate in doubles (smaller is better).
struct CutScore {
  std::size_t starved = 0, degenerate = 0;
  double l2 = 0;
  bool better_than(const CutScore& o, double margin) const {
    if (static_cast<double>(starved) < static_cast<double>(o.starved) * (1 - margin)) return true;
    if (starved > o.starved) return false;
    return l2 < o.l2 * (1 - margin);
  }
};

// Gu, Gortler and Hoppe (2002), section 3.2: draw, find the vertex of worst
// stretch off the cut, add the shortest path from it to the cut, draw again;
// keep the new cut while it lowers the score by the margin.
CutGraph augment_cut(const ConnectedMesh& mesh, CutGraph cut, const UnfoldOptions& o, std::vector<AugmentRound>& rounds) {
  PathsToCut paths;          // from each mesh vertex to the cut last scored
  TutteOrder order;          // the first disc's elimination order, carried to the others
  auto score_of = [&](const CutGraph& c, std::vector<double>* worst) {
    // The paths to the cut (a Dijkstra over the mesh) do not depend on the
    // drawing: on a second thread while the disc is opened and drawn.
    std::future<PathsToCut> searched;
    if (worst) searched = std::async(o.threads > 1 ? std::launch::async : std::launch::deferred,
                                     [&] { return paths_to_cut(mesh, c); });
    PlacedDisc pd = place_cut(mesh, c, o, nullptr);
    Drawing d = tutte_drawing(pd.disc, pd.placement, o.augment_weights, nullptr, &order);
    QualityReport q = measure_quality(pd.disc, d.uv);
    if (worst) {
      // Per mesh vertex off the cut: the largest stretch of its disc copies.
      const auto& dd = pd.disc.data();
      std::vector<double> vs = vertex_stretch(pd.disc, d.uv);
      worst->assign(mesh.mesh().number_of_vertices(), 0.0);
      for (std::size_t v = 0; v < vs.size(); ++v) {
        const auto p = dd.surface_vertex[v];
        if (p < dd.mesh_vertices) (*worst)[p] = std::max((*worst)[p], vs[v]);
      }
      // Candidates are the surface's extremities as seen from the cut: the
      // local maxima of the distance to it (a slit's tip, where Tutte's
      // drawing is also squeezed, is never one).
      paths = searched.get();
      const std::vector<double>& dist = paths.distance;
      const SurfaceMesh& m = mesh.mesh();
      for (auto v : m.vertices()) {
        bool peak = dist[v.idx()] > 0;
        for (auto h : CGAL::halfedges_around_target(v, m)) peak = peak && dist[m.source(h).idx()] <= dist[v.idx()];
        if (!peak) (*worst)[v.idx()] = -1;
      }
    }
    return CutScore{q.starved_faces, q.degenerate_faces, q.l2_stretch};
  };
  std::vector<double> worst;
  CutScore best = score_of(cut, &worst), last = best;
  CutGraph best_cut = cut;
  int since_best = 0;
  for (int round = 0; round < o.max_augment && since_best < std::max(1, o.augment_patience); ++round) {
    // The candidate of worst stretch; stretches beyond kHopeless (infinite
    // ones included, where doubles lost a face) tie, and the farthest from
    // the cut among them goes first.
    constexpr double kHopeless = 1e3;
    auto key = [&](std::uint32_t v) { return std::pair{std::min(worst[v], kHopeless), paths.distance[v]}; };
    std::uint32_t from = 0;
    for (std::uint32_t v = 1; v < worst.size(); ++v)
      if (key(v) > key(from)) from = v;
    if (worst.empty() || !(worst[from] > 0)) break;
    cut = extend_cut(mesh, cut, from, &paths);
    last = score_of(cut, &worst);
    AugmentRound r{static_cast<std::uint32_t>(mesh.surface().input_vertex()[from]), cut.final_cut.edges,
                   cut.final_cut.length, last.l2, last.degenerate, last.better_than(best, o.augment_margin),
                   last.starved};
    if (r.kept) {
      // Paths tried since the best cut, and this one, are kept with it.
      for (std::size_t k = rounds.size() - static_cast<std::size_t>(since_best); k < rounds.size(); ++k)
        rounds[k].kept = true;
      best = last;
      best_cut = cut;
      since_best = 0;
    } else {
      ++since_best;
    }
    rounds.push_back(r);
    if (o.progress) {
      std::ostringstream s;
      s << "cut: path " << round + 1 << " from vertex " << r.from_vertex << ", Tutte: " << last.starved
        << " starved faces, L2 " << last.l2
        << (r.kept ? " (gain)" : " (no gain)");
      o.progress(s.str());
    }
  }
  cut = std::move(best_cut);
  return cut;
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
                                StageTimes& times, GraphChecks& graph) {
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
  EmbeddingCheck order = drawing_realizes_rotation(skeleton, drawing);
  graph.drawing_order_ms = ms_since(t);
  graph.embedding_verified = rotation_ok && order.ok;
  graph.embedding_method = "exact angular order of neighbours at every vertex equals the rotation system";
  if (!order.ok && graph.problem.empty()) graph.problem = order.problem;
  t = clock::now();
  m.quality = measure_quality(disc, drawing.uv);
  times.quality = ms_since(t);
  return m;
}

// Everything after the cut: open, split chords, place (by `placer` when
// given), check the skeleton, draw, certify, round to float32, measure.
UnfoldResult draw_on_cut(const ConnectedMesh& mesh, CutGraph cut, std::vector<AugmentRound> rounds, StageTimes times,
                         const UnfoldOptions& options, const DiscPlacer* placer) {
  using clock = std::chrono::steady_clock;
  auto t = clock::now();
  PlacedDisc pd = place_cut(mesh, cut, options, &times, placer);
  ChordSplitResult split{std::move(pd.disc), pd.chords_split};
  const std::size_t pd_chords = pd.chords;
  const std::string pd_note = pd.chords_split > 0 ? pd.chords_note : "";
  BoundaryPlacement placement = std::move(pd.placement);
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

  // The drawing stage, judged by the exact certificate; the judge keeps the
  // certificate of the drawing it saw last, which draw_disc returns.
  const bool on_placement = uses_placement(options.drawing);
  Certificate cert;
  const Disc& disc = split.disc;
  DrawingJudge judge = [&](const Drawing& d) {
    cert = certify_drawing(disc, d, on_placement ? &placement : nullptr);
    return DrawVerdict{cert.bijective, cert.flipped, cert.zero_area};
  };
  DrawOptions dopt;
  dopt.method = options.drawing;
  dopt.weights = options.weights;
  dopt.max_bits = options.max_bits;
  dopt.exact_rung = options.exact_rung;
  dopt.optimize = options.optimize;
  dopt.untangle = options.untangle;
  dopt.untangling = options.untangling;
  dopt.retry_energy = options.retry_energy;
  dopt.relax = options.relax;
  dopt.relax_start = options.relax_start;
  dopt.progress = options.progress;
  dopt.threads = options.threads;
  t = clock::now();
  DrawResult drawn = draw_disc(split.disc, placement, dopt, judge);  // btt refines split.disc (the judge's `disc`)
  times.solve = drawn.solve_ms;
  times.certify = drawn.judge_ms;
  times.untangle = drawn.untangle_ms;
  times.optimize = drawn.optimize_ms;
  Drawing drawing = std::move(drawn.drawing);
  TutteStats stats = drawn.stats;
  std::vector<LadderRung> ladder = std::move(drawn.ladder);
  OptimizeResult opt = std::move(drawn.optimization);
  const bool optimized = drawn.optimized;
  const bool write32 = options.float32 && optimized && drawing.exact_uv.empty();
  DrawingMeasures measured = measure_drawing(split.disc, on_placement ? &placement : nullptr, skeleton, rot.ok,
                                             write32, drawing, cert, times, graph);
  Certificate double_cert = std::move(measured.double_cert);
  const Certificate& c32 = measured.float32;
  const bool float32_written = measured.float32_written;
  QualityReport quality = std::move(measured.quality);
  UnfoldResult out{std::move(cut), std::move(split.disc), split.chords_split, std::move(placement),
                   std::move(drawing), stats, std::move(cert), std::move(double_cert), std::move(ladder),
                   std::move(graph), times, {}, {}, false, {}, false, {}, {}, {}, false, false, {}, {}, false, {}, false, false, 0, {}};
  out.augmentation = std::move(rounds);
  out.optimization = std::move(opt);
  out.optimization.drawing = Drawing{};
  out.optimized = optimized;
  out.relaxation = drawn.relaxation;
  out.relaxed = drawn.relaxed;
  out.lattice = drawn.lattice;
  out.chiba = drawn.chiba;
  out.btt = drawn.btt;
  out.float32_bijective = c32.bijective;
  out.float32_written = float32_written;
  out.quality = quality;
  out.untangling = std::move(drawn.untangling);
  out.untangle_ran = drawn.untangle_ran;
  out.chords = pd_chords;
  out.chords_note = pd_note;
  out.retried = drawn.retried;
  out.retry_kept = drawn.retry_kept;
  return out;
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
  const BoundaryPlacement* placement = uses_placement(options.drawing) ? &r.placement : nullptr;
  Certificate cert = certify_drawing(r.disc, drawing, placement);
  if (!cert.bijective) throw InternalError("replace_drawing: the new drawing is not certified");
  const Skeleton skeleton = skeleton_of(r.disc);
  const EmbeddingCheck rot = verify_rotation_system(skeleton);
  const bool write32 = options.float32 && drawing.exact_uv.empty();
  DrawingMeasures m = measure_drawing(r.disc, placement, skeleton, rot.ok, write32, drawing, cert, r.times, r.graph);
  r.drawing = std::move(drawing);
  r.certificate = std::move(cert);
  r.double_certificate = std::move(m.double_cert);
  r.float32_bijective = m.float32.bijective;
  r.float32_written = m.float32_written;
  r.quality = std::move(m.quality);
}

UnfoldResult unfold(const ConnectedMesh& mesh, const UnfoldOptions& options) {
  using clock = std::chrono::steady_clock;
  auto say = [&](const std::string& s) {
    if (options.progress) options.progress(s);
  };
  require_representable_scale(mesh);
  StageTimes times;
  auto t = clock::now();
  say("cut: " + std::string(cut_method_name(options.cut.method)));
  CutGraph cut = find_cut(mesh, options.cut);
  times.cut = ms_since(t);
  std::vector<AugmentRound> rounds;
  if (options.cut.method == CutMethod::ShortLoops && options.augment) {
    t = clock::now();
    cut = augment_cut(mesh, std::move(cut), options, rounds);
    times.augment = ms_since(t);
  }
  UnfoldResult out = draw_on_cut(mesh, std::move(cut), std::move(rounds), times, options, nullptr);
  // The short-loops cut can leave regions whose every Tutte drawing is
  // beyond doubles and beyond the untangler (a system of loops far from
  // much of the surface); the paper's cut of a closed surface, whose
  // drawing then often holds in doubles, is tried before giving up the
  // optimization. The certificate names the cut that was used.
  if (options.drawing == DrawingMethod::Optimized && options.cut.method == CutMethod::ShortLoops &&
      options.cut_fallback && !out.optimized && mesh.closed()) {
    say("cut: the short-loops cut's drawing does not hold in doubles; trying the paper's cut");
    UnfoldOptions paper = options;
    paper.cut.method = CutMethod::Paper;
    try {
      UnfoldResult alt = unfold(mesh, paper);
      if (alt.optimized && alt.certificate.bijective && alt.quality.starved_faces < out.quality.starved_faces) {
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
                              const UnfoldOptions& options) {
  require_representable_scale(mesh);
  UnfoldOptions fixed = options;
  fixed.optimize.slide_boundary = false;  // the placement is the point: it must stay
  return draw_on_cut(mesh, std::move(cut), {}, {}, fixed, &placer);
}

}  // namespace cutfold
