#include "cutfold/draw/draw_disc.hpp"

#include <algorithm>
#include <chrono>
#include <future>
#include <optional>
#include <limits>
#include <memory>
#ifdef __GLIBC__
#include <malloc.h>  // malloc_trim
#endif

#include "cutfold/error.hpp"
#include "cutfold/draw/detail/rest_shapes.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {
namespace {
// Discs from this many vertices hand the Tutte start's freed rows back to
// the system before the optimizer (draw_disc).
constexpr std::size_t kTrimVertices = 100000;
double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

const std::vector<DrawingMethodInfo>& drawing_methods() {
  static const std::vector<DrawingMethodInfo> table{
      {DrawingMethod::Optimized, "optimized", "a certified Tutte drawing optimized for low distortion (the default)",
       true, true, false},
      {DrawingMethod::Tutte, "tutte", "the paper's drawing: Tutte's barycentric map (§2.2 item 1)", true, true, false},
      {DrawingMethod::Chiba, "chiba", "Chiba, Yamanouchi and Nishizeki's convex drawing (§2.2 item 2)", true, false,
       false},
      {DrawingMethod::Relax, "relax", "springs relaxed from Chiba's (or Tutte's) drawing (§2.2 item 3)", true, false,
       false},
      {DrawingMethod::Fpp, "fpp", "de Fraysseix-Pach-Pollack on the integer lattice", false, false, false},
      {DrawingMethod::Schnyder, "schnyder", "Schnyder's face-counting drawing on the integer lattice", false, false,
       false},
      {DrawingMethod::WeightedSchnyder, "weighted-schnyder", "Schnyder's drawing with faces weighted by 3D area",
       false, false, false},
      {DrawingMethod::Btt, "btt", "Battista, Tamassia and Tollis's visibility drawing, bends made vertices (§2.2 item 4)",
       false, false, true},
  };
  return table;
}

const DrawingMethodInfo& drawing_method_info(DrawingMethod m) {
  for (const auto& info : drawing_methods())
    if (info.method == m) return info;
  throw InternalError("drawing_method_info: a method without an entry in drawing_methods()");
}

std::optional<DrawingMethod> parse_drawing_method(std::string_view name) {
  for (const auto& info : drawing_methods())
    if (name == info.name) return info.method;
  return std::nullopt;
}

std::vector<std::string> drawing_method_names() {
  std::vector<std::string> out;
  for (const auto& info : drawing_methods()) out.emplace_back(info.name);
  return out;
}

const char* drawing_method_name(DrawingMethod m) { return drawing_method_info(m).name; }

bool uses_placement(DrawingMethod m) { return drawing_method_info(m).uses_placement; }

const NameTable<RelaxStart>& relax_start_names() {
  static const NameTable<RelaxStart> table{{RelaxStart::Chiba, "chiba"}, {RelaxStart::Tutte, "tutte"}};
  return table;
}

namespace {
using clock = std::chrono::steady_clock;

// A drawing made in one step (a lattice, Chiba's, BTT's): its single rung.
void single_rung(DrawResult& r) {
  r.ladder = {{r.drawing.arithmetic, r.drawing.bits, 0, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
               r.solve_ms + r.judge_ms}};
}

// One call of draw_disc: what every phase reads, and the result it builds.
struct DrawingRun {
  const Disc& disc;
  const BoundaryPlacement& placement;
  const DrawOptions& options;
  const DrawingJudge& judge;
  const Progress& progress;
  const DiscJudge& proxy_judge;
  DrawResult r{};

  void say(const std::string& line) const {
    if (progress) progress(line);
  }
  // The judge's verdict, its time counted in judge_ms.
  DrawVerdict judged(const Drawing& d) {
    auto t = clock::now();
    DrawVerdict v = judge(d);
    r.judge_ms += ms_since(t);
    return v;
  }
  // The judge as the optimizer, the untangler and the relaxation consult
  // it (they time their own calls).
  AcceptDrawing accept() const {
    return [this](const Drawing& d) { return judge(d).bijective; };
  }
  // The untangler's settings for one of its two uses ("untangling" refused
  // doubles, "polishing" a start the optimizer stalled on).
  UntangleOptions untangler() const {
    UntangleOptions uo = options.untangling;
    uo.threads = options.threads;
    return uo;
  }
  UntangleResult untangle(const Drawing& start, const UntangleOptions& uo, const char* what) const {
    return untangle_drawing(disc, placement, start, uo, accept(), prefixed(progress, std::string("drawing: ") + what + " "));
  }
  // The Tutte start polished with the untangler's energy (retry_polish_rounds).
  UntangleResult polish_tutte_start() const {
    UntangleOptions uo = untangler();
    uo.polish_rounds = options.retry_polish_rounds;
    return untangle(r.drawing, uo, "polishing");
  }
  // The untangler's record kept for the report (its drawing dropped).
  void keep_untangling(UntangleResult&& u) {
    u.drawing = Drawing{};
    r.untangling = std::move(u);
    r.untangle_ran = true;
  }

  void lattice();
  void chiba();
  void relax();
  void tutte_start(std::unique_ptr<TutteSolver>& solver, Drawing& first, DrawVerdict& first_verdict);
  void untangle_refused_doubles(const Drawing& first, const DrawVerdict& first_verdict);
  void climb_ladder(TutteSolver& solver);
  void optimize(OptimizeOptions oo, std::future<OptimizerSystem>& system);
  std::optional<Drawing> multilevel_start(std::string& from);
  std::vector<char> nonpositive_faces(const Drawing& d) const;
  std::vector<char> starved_or(const Drawing& d, const std::vector<char>& faces, double density) const;
  bool repair_near(Drawing& d, const std::vector<char>& folded, MultilevelStats& m) const;
  void grow(std::vector<char>& in, int rings) const;
  std::optional<Drawing> polish_first(std::string& from);
  void retry_after_stall(const OptimizeOptions& oo, std::string& from);
  void feed_starved(const OptimizeOptions& oo);
};

// A lattice drawing (Fpp, Schnyder, WeightedSchnyder): exact by
// construction, judged like any other.
void DrawingRun::lattice() {
  auto t = clock::now();
  if (options.method == DrawingMethod::Fpp) {
    say("drawing: de Fraysseix-Pach-Pollack on the integer lattice");
    r.drawing = fpp_drawing(disc, &r.lattice);
  } else {
    const bool area = options.method == DrawingMethod::WeightedSchnyder;
    say(area ? "drawing: Schnyder, faces weighted by area" : "drawing: Schnyder on the integer lattice");
    r.drawing = schnyder_drawing(disc, area ? SchnyderWeights::Area : SchnyderWeights::Vertices, &r.lattice);
  }
  r.solve_ms = ms_since(t);
  r.verdict = judged(r.drawing);
  single_rung(r);
}

// Chiba's convex drawing on the placement: exact by construction (dyadic),
// judged like any other; Relax from Chiba goes on from it when certified.
void DrawingRun::chiba() {
  say("drawing: Chiba, Yamanouchi and Nishizeki's convex drawing");
  auto t = clock::now();
  r.drawing = chiba_drawing(disc, placement, &r.chiba);
  r.solve_ms = ms_since(t);
  r.verdict = judged(r.drawing);
  single_rung(r);
  if (options.method == DrawingMethod::Relax && r.verdict.bijective) relax();
}

// The spring relaxation from r.drawing (judged bijective): every checkpoint
// judged, the last accepted kept, the start when none is.
void DrawingRun::relax() {
  say("drawing: spring relaxation (stiffness proportional to 3D length)");
  const auto t = clock::now();
  TutteSolver springs(disc, placement, TutteWeights::Length);
  const std::string from = r.drawing.method;
  r.drawing = springs.relax(r.drawing, options.relax, accept(), &r.relaxation);
  r.relaxed = true;
  if (r.drawing.method == from) r.drawing.method = "relax/length refused, kept " + from;
  else r.drawing.method += " from " + from;
  r.verdict = judged(r.drawing);  // the judge's last call may have been on a refused checkpoint
  r.optimize_ms = ms_since(t);
}

// The double Tutte solve with r.weights, judged; for Optimized, when the
// weights asked for are refused (or singular), the uniform solve, with the
// refused drawing kept in `first` for the untangler.
void DrawingRun::tutte_start(std::unique_ptr<TutteSolver>& solver, Drawing& first, DrawVerdict& first_verdict) {
  say("drawing: Tutte (" + std::string(weights_name(r.weights)) + " weights)");
  auto t = clock::now();
  const bool may_fall_back = options.method == DrawingMethod::Optimized && r.weights != TutteWeights::Uniform;
  try {
    solver = std::make_unique<TutteSolver>(disc, placement, r.weights);
    r.drawing = solver->solve_double(&r.stats);
    r.verdict = judged(r.drawing);
  } catch (const Unsupported&) {
    if (!may_fall_back) throw;  // the weights asked for are degenerate on this surface
    r.verdict = DrawVerdict{};  // singular geometric weights: go on with uniform ones
  }
  r.solve_ms = ms_since(t);
  if (!r.verdict.bijective && may_fall_back) {
    first = std::move(r.drawing);
    first_verdict = r.verdict;
    // The optimizer needs a certified double start; uniform weights are the
    // best conditioned Tutte system, and the ladder climbs on them if
    // they do not certify either.
    t = clock::now();
    r.weights = TutteWeights::Uniform;
    solver = std::make_unique<TutteSolver>(disc, placement, r.weights);
    r.drawing = solver->solve_double(&r.stats);
    r.solve_ms += ms_since(t);
    r.verdict = judged(r.drawing);
  }
  r.ladder.push_back({"double", 53, 0, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
                      r.solve_ms + r.judge_ms});
}

// The optimizer needs a certified double start: unfold the refused doubles
// (the solve with fewer bad triangles) rather than climb to big floats,
// which the optimizer cannot start from.
void DrawingRun::untangle_refused_doubles(const Drawing& first, const DrawVerdict& first_verdict) {
  const bool from_first =
      !first.uv.empty() && first_verdict.flipped + first_verdict.zero_area < r.verdict.flipped + r.verdict.zero_area;
  say("drawing: untangling the double Tutte drawing (" +
      std::to_string(from_first ? first_verdict.flipped : r.verdict.flipped) + " flipped, " +
      std::to_string(from_first ? first_verdict.zero_area : r.verdict.zero_area) + " zero-area)");
  const auto t = clock::now();
  r.untangling = untangle(from_first ? first : r.drawing, untangler(), "untangling");
  r.untangle_ms = ms_since(t);
  r.untangle_ran = true;
  if (r.untangling.untangled) {
    if (from_first) r.weights = options.weights;
    r.drawing = std::move(r.untangling.drawing);
    r.untangling.drawing = Drawing{};
    r.drawing.method = "untangled " + r.drawing.method;
    r.verdict = judged(r.drawing);
  }
}

// While the judge refuses: refinement at 128, 256, ... max_bits bits, then
// the exact rung (proofs/precision_ladder.md).
void DrawingRun::climb_ladder(TutteSolver& solver) {
  for (int bits = 128; !r.verdict.bijective && bits <= options.max_bits; bits *= 2) {
    auto t = clock::now();
    RefineStats rs;
    say("drawing: precision ladder, " + std::to_string(bits) + " bits");
    r.drawing = solver.refine(r.drawing, bits, &rs);
    r.verdict = judged(r.drawing);
    r.ladder.push_back({"bigfloat", bits, rs.iterations, r.verdict.bijective, r.verdict.flipped, r.verdict.zero_area,
                        ms_since(t)});
  }
  if (!r.verdict.bijective && options.exact_rung) {
    auto t = clock::now();
    std::size_t steps = 0;
    bool held = true;
    try {
      say("drawing: exact rung");
      r.drawing = solver.exact_drawing(&steps);
    } catch (const Unsupported&) {
      held = false;  // the exact answer would be too large to hold: stay uncertified
    }
    if (held) r.verdict = judged(r.drawing);
    r.ladder.push_back({"rational", r.drawing.bits, static_cast<int>(steps), held && r.verdict.bijective,
                        r.verdict.flipped, r.verdict.zero_area, ms_since(t)});
  }
}

// SLIM, then projected Newton, from the certified double start, every kept
// iterate judged (proofs/optimized_drawing.md); the retry and the
// starvation rounds after it.
void DrawingRun::optimize(OptimizeOptions oo, std::future<OptimizerSystem>& system) {
  const auto t = clock::now();
  std::string from = std::string(r.untangling.untangled ? "untangled " : "") + "tutte/" + weights_name(r.weights);
  std::optional<Drawing> start = multilevel_start(from);
#ifdef __GLIBC__
  // The proxy's drawing and the fold repair's solve were freed as the
  // start was made: handed back before the disc's own factorization (as
  // the Tutte start's rows are, draw_disc).
  if (r.multilevel.ran) malloc_trim(0);
#endif
  if (!start) start = polish_first(from);
  r.optimization = optimize_drawing(disc, placement, start ? *start : r.drawing, oo, system.get(), accept(),
                                    prefixed(progress, "drawing: optimizer "));
  r.optimized = true;
  if (options.untangle && !r.untangle_ran && r.optimization.energy > options.retry_energy &&
      r.optimization.start_energy > options.retry_start_energy)
    retry_after_stall(oo, from);
  if (oo.starved_rounds > 0) feed_starved(oo);
  r.drawing = std::move(r.optimization.drawing);
  r.optimization.drawing = Drawing{};
  r.drawing.method = "optimized/symmetric-dirichlet from " + from;
  // The judge's last call may have been on a refused candidate.
  r.verdict = judged(r.drawing);
  r.optimize_ms = ms_since(t);
}

// A large disc (docs/multilevel.md): a proxy of it (disc_proxy, in the
// Tutte start), drawn and optimized by draw_disc as any disc, every drawing
// judged by proxy_judge; its certified drawing carried to the disc
// (carry_drawing). Where the carried doubles fold, the Tutte drawing with
// the carried drawing's mean value coordinates as weights replaces it (an
// embedding in exact arithmetic, whatever the folds); the faces that were
// folded or are far below their share are then polished by the untangler
// on the vertices near them alone. The result, when the judge accepts it;
// else none (the Tutte start goes on, as for a small disc).
// proofs/multilevel_start.md: why the judgements pass; they decide.
std::optional<Drawing> DrawingRun::multilevel_start(std::string& from) {
  const MultilevelOptions& mo = options.multilevel;
  if (!proxy_judge || mo.from_faces == 0 || disc.triangles().size() < mo.from_faces) return std::nullopt;
  // Only where the Tutte start is well above its faces' shares
  // (MultilevelOptions::from_energy): from a start near the optimum the
  // disc's optimizer is as quick alone.
  auto t = clock::now();
  const double e = symmetric_dirichlet_energy(disc, placement, r.drawing);
  if (!(e > mo.from_energy)) return std::nullopt;
  MultilevelStats& m = r.multilevel;
  m.ran = true;
  m.start_energy = e;
  ProxyAttempt attempt = disc_proxy(disc, placement, r.drawing, mo, options.optimize.slide_boundary);
  if (attempt.proxy.empty()) {
    m.why = "no proxy: " + attempt.why;
    m.proxy_ms = ms_since(t);
    return std::nullopt;
  }
  const DiscProxy& proxy = attempt.proxy.front();
  m.proxy_vertices = proxy.disc.vertex_count();
  m.proxy_faces = proxy.disc.triangles().size();
  m.ring = proxy.ring;
  m.flips = proxy.flips;
  say("drawing: a proxy of " + std::to_string(m.proxy_faces) + " faces");
  DrawOptions po = options;
  po.multilevel.from_faces = 0;
  const DrawingJudge judge_proxy = [&](const Drawing& d) { return proxy_judge(proxy.disc, proxy.placement, d); };
  DrawResult pr = draw_disc(proxy.disc, proxy.placement, po, judge_proxy, prefixed(progress, "drawing: proxy, "));
  m.proxy_ms = ms_since(t);
  m.proxy_iterations = pr.optimization.iterations;
  m.proxy_energy = pr.optimization.energy;
  if (!pr.verdict.bijective || !pr.drawing.exact_uv.empty() || !pr.optimized) {
    m.why = "the proxy's drawing did not certify in doubles";
    return std::nullopt;
  }
  t = clock::now();
  Drawing carried;
  carried.uv = carry_drawing(disc, placement, r.drawing, proxy, pr.drawing.uv);
  carried.method = "carried";
  const std::vector<char> folded = nonpositive_faces(carried);
  for (char f : folded) m.folded += f;
  Drawing start = carried;
  bool accepted = false;  // the judge said yes to `start` (the optimizer's precondition)
  if (m.folded > 0) {
    // On a large disc, a few folds (MultilevelOptions::local_folds) are
    // first untangled where they are: a few small systems. Many, a smaller
    // disc, or where the untangler gives up: the Tutte drawing with the
    // carried drawing's mean value coordinates (an embedding whatever the
    // folds), a solve of the whole disc, then repaired.
    bool untangled_there = false;  // repair_near changes `start` only when it is accepted
    if (m.folded <= mo.local_folds && disc.triangles().size() >= mo.local_folds_from_faces) {
      say("drawing: the carried drawing folds " + std::to_string(m.folded) + " triangles; untangling them where they are");
      untangled_there = repair_near(start, folded, m);
    }
    if (untangled_there) {
      accepted = true;
      m.fold_repair = "local";
    } else {
      say("drawing: the carried drawing folds " + std::to_string(m.folded) +
          " triangles; the Tutte drawing with its mean value coordinates");
      try {
        TutteSolver toward(disc, carried, &m.refolded_rows);
        start = toward.solve_double();
      } catch (const Unsupported&) {
        start = carried;  // its LU failed in doubles (weights of a degenerate surface): judged as folded below
      }
      start.method = "carried";
      if (!judged(start).bijective) {
        m.why = "the Tutte drawing with the carried drawing's coordinates did not certify in doubles";
        m.carry_ms = ms_since(t);
        return std::nullopt;
      }
      accepted = true;
      m.fold_repair = "tutte";
    }
  }
  if (m.fold_repair != "local" && repair_near(start, folded, m)) accepted = true;
  if (!accepted && !judged(start).bijective) {
    m.why = "the carried drawing did not certify";
    m.carry_ms = ms_since(t);
    return std::nullopt;
  }
  // A proxy whose optimizer stalled (its line search held back by a face
  // it presses together) can carry a start worse than the Tutte start.
  m.carried_energy = symmetric_dirichlet_energy(disc, placement, start);
  if (!(m.carried_energy < e)) {
    m.why = "the carried drawing's energy is not below the Tutte start's";
    m.carry_ms = ms_since(t);
    return std::nullopt;
  }
  m.carry_ms = ms_since(t);
  m.carried = true;
  from = "a proxy of " + std::to_string(m.proxy_faces) + " faces, carried";
  return start;
}

// The untangler moving only the vertices within repair_rings edges of a
// face of d that folded (marked in `folded`), is not positive, or is
// crushed (symmetric Dirichlet density above starved_density). A fold can
// move to the region's rim (a face with a vertex that may not move): then
// again from where it stopped, the region grown round the faces still
// folded and twice as wide, at most three attempts in all, while each
// leaves fewer folds. True when the judge accepted the result, now d.
bool DrawingRun::repair_near(Drawing& d, const std::vector<char>& folded, MultilevelStats& m) const {
  const MultilevelOptions& mo = options.multilevel;
  std::vector<char> near = starved_or(d, folded, mo.starved_density);
  if (std::find(near.begin(), near.end(), 1) == near.end()) return false;
  const std::vector<char> now = nonpositive_faces(d);
  std::size_t before = static_cast<std::size_t>(std::count(now.begin(), now.end(), 1));
  Drawing at = d;
  int rings = mo.repair_rings;
  for (int attempt = 0; attempt < 3; ++attempt, rings *= 2) {
    UntangleOptions uo = untangler();
    grow(near, rings);
    uo.movable = std::move(near);
    uo.polish_rounds = mo.repair_polish_rounds;
    m.repaired_vertices =
        std::max(m.repaired_vertices, static_cast<std::size_t>(std::count(uo.movable.begin(), uo.movable.end(), 1)));
    UntangleResult u = untangle(at, uo, "repairing the carried drawing");
    m.repair_steps += u.steps;
    if (u.untangled) {
      d = std::move(u.drawing);
      return true;
    }
    at = std::move(u.drawing);
    const std::vector<char> still = nonpositive_faces(at);
    const auto folds = static_cast<std::size_t>(std::count(still.begin(), still.end(), 1));
    if (folds >= before) break;
    before = folds;
    near = starved_or(at, still, mo.starved_density);
  }
  return false;
}

// Per face: not positive in the doubles of d.
std::vector<char> DrawingRun::nonpositive_faces(const Drawing& d) const {
  const auto& T = disc.triangles();
  std::vector<char> out(T.size(), 0);
  for (std::size_t t = 0; t < T.size(); ++t) {
    const auto &a = d.uv[T[t][0]], &b = d.uv[T[t][1]], &c = d.uv[T[t][2]];
    out[t] = !((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) > 0);
  }
  return out;
}

// Per vertex: on a face marked in `faces`, or on a face of d whose
// symmetric Dirichlet density |J|^2 (1 + 1 / det^2) exceeds `density` (4 is
// an isometry's), or that is not positive.
std::vector<char> DrawingRun::starved_or(const Drawing& d, const std::vector<char>& faces, double density) const {
  const auto& T = disc.triangles();
  std::vector<char> in(disc.vertex_count(), 0);
  const detail::RestShapes rs = detail::rest_shapes(disc, placement);
  if (!rs.valid) return in;
  const std::vector<double> y = detail::interleaved(d);
  for (std::size_t t = 0; t < T.size(); ++t) {
    const detail::Mat2 J = detail::mul(detail::uv_edges(T[t], y), rs.inverse[t]);
    const double det = J.det();
    if (faces[t] || !(det > 0) || J.frob2() * (1 + 1 / (det * det)) > density)
      for (std::uint32_t v : T[t]) in[v] = 1;
  }
  return in;
}

// The marked vertices and those within `rings` edges of them.
void DrawingRun::grow(std::vector<char>& in, int rings) const {
  for (int k = 0; k < rings; ++k) {
    std::vector<char> next = in;
    for (const auto& t : disc.triangles())
      if (in[t[0]] || in[t[1]] || in[t[2]])
        for (std::uint32_t v : t) next[v] = 1;
    in.swap(next);
  }
}

// SLIM stalled on a degenerate start: the untangler's regularized energy
// lets the tiny faces grow; its polished result starts SLIM again, and the
// map of lower energy is kept.
// A large disc's start far above its faces' shares (DrawOptions::
// polish_first_energy): polished before the first run, which starts from
// the polished drawing when it held.
std::optional<Drawing> DrawingRun::polish_first(std::string& from) {
  if (!options.untangle || r.untangle_ran || options.polish_first_energy <= 0 ||
      disc.triangles().size() < options.polish_first_faces)
    return std::nullopt;
  const double e = symmetric_dirichlet_energy(disc, placement, r.drawing);
  if (!(e > options.polish_first_energy)) return std::nullopt;
  say("drawing: the Tutte start has energy " + std::to_string(e) + "; polishing it with the untangler's energy");
  UntangleResult polished = polish_tutte_start();
  r.polished_first = true;
  std::optional<Drawing> start;
  if (polished.untangled) {
    start = std::move(polished.drawing);
    r.retry_kept = true;
    from = "polished " + from;
  }
  keep_untangling(std::move(polished));
  return start;
}

void DrawingRun::retry_after_stall(const OptimizeOptions& oo, std::string& from) {
  say("drawing: the optimizer stalled at energy " + std::to_string(r.optimization.energy) +
      "; polishing the Tutte drawing with the untangler's energy");
  UntangleResult polished = polish_tutte_start();
  r.retried = true;
  if (polished.untangled) {
    OptimizeResult second =
        optimize_drawing(disc, placement, polished.drawing, oo, accept(), prefixed(progress, "drawing: optimizer "));
    if (second.energy < r.optimization.energy) {
      r.optimization = std::move(second);
      r.retry_kept = true;
      from = "polished " + from;
    }
  }
  keep_untangling(std::move(polished));
}

// Starved faces left in the map kept (the quality report's count):
// starvation rounds, whose result is kept when it has fewer starved faces
// for at most 10% more L2 stretch (OptimizeOptions::starved_rounds).
void DrawingRun::feed_starved(const OptimizeOptions& oo) {
  const QualityReport q = measure_quality(disc, r.optimization.drawing.uv);
  if (q.starved_faces == 0 || q.degenerate_faces > 0) return;
  say("drawing: " + std::to_string(q.starved_faces) + " starved faces; starvation rounds");
  OptimizeResult fed = feed_starved_faces(disc, placement, r.optimization.drawing, oo, accept(),
                                          prefixed(progress, "drawing: starvation rounds, "));
  const QualityReport qf = measure_quality(disc, fed.drawing.uv);
  OptimizeResult& kept = r.optimization;
  kept.rejected += fed.rejected;
  kept.assemble_ms += fed.assemble_ms;
  kept.factor_ms += fed.factor_ms;
  kept.solve_ms += fed.solve_ms;
  kept.certify_ms += fed.certify_ms;
  kept.starved_rounds = fed.starved_rounds;
  if (qf.starved_faces < q.starved_faces && qf.l2_stretch <= 1.1 * q.l2_stretch) {
    kept.drawing = std::move(fed.drawing);
    kept.energy = fed.energy;
    kept.iterations += fed.iterations;
    kept.newton_iterations += fed.newton_iterations;
    kept.starved_faces_fed = q.starved_faces - qf.starved_faces;
  }
}
}  // namespace

DrawResult draw_disc(Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                     const DrawingJudge& judge, const Progress& progress, const DiscJudge& proxy_judge) {
  if (!drawing_method_info(options.method).refines_disc)
    return draw_disc(static_cast<const Disc&>(disc), placement, options, judge, progress, proxy_judge);
  if (progress) progress("drawing: Battista-Tamassia-Tollis visibility drawing");
  DrawResult r;
  auto t = clock::now();
  BttDrawing b = btt_drawing(disc);
  disc = std::move(b.disc);
  r.drawing = std::move(b.drawing);
  r.btt = b.stats;
  r.solve_ms = ms_since(t);
  t = clock::now();
  r.verdict = judge(r.drawing);
  r.judge_ms = ms_since(t);
  single_rung(r);
  return r;
}

DrawResult draw_disc(const Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                     const DrawingJudge& judge, const Progress& progress, const DiscJudge& proxy_judge) {
  if (drawing_method_info(options.method).refines_disc)
    throw InternalError("draw_disc: the btt drawing refines the disc; call the overload taking Disc&");
  DrawingRun run{disc, placement, options, judge, progress, proxy_judge};
  DrawResult& r = run.r;
  const DrawingMethod m = options.method;
  if (m == DrawingMethod::Fpp || m == DrawingMethod::Schnyder || m == DrawingMethod::WeightedSchnyder) {
    run.lattice();
    return std::move(r);
  }
  if (m == DrawingMethod::Chiba || (m == DrawingMethod::Relax && options.relax_start == RelaxStart::Chiba)) {
    run.chiba();
    return std::move(r);
  }
  r.weights = m == DrawingMethod::Relax ? TutteWeights::Uniform : options.weights;
  // The optimizer's system depends on the disc and the placement, not on
  // the start: with two threads it is prepared while the start is drawn.
  OptimizeOptions oo = options.optimize;
  oo.threads = options.threads;
  std::future<OptimizerSystem> system;
  if (m == DrawingMethod::Optimized)
    system = std::async(options.threads > 1 ? std::launch::async : std::launch::deferred,
                        [&disc, &placement, settings = oo] { return prepare_optimizer(disc, placement, settings); });
  std::unique_ptr<TutteSolver> solver;
  Drawing first;  // the drawing with the weights asked for, when it was solved and refused
  DrawVerdict first_verdict;
  run.tutte_start(solver, first, first_verdict);
  if (!r.verdict.bijective && m == DrawingMethod::Optimized && options.untangle)
    run.untangle_refused_doubles(first, first_verdict);
  run.climb_ladder(*solver);
  if (m == DrawingMethod::Relax && r.verdict.bijective) run.relax();
  // The optimizer does not go back to the Tutte system: its factorization
  // (an LU of every interior vertex, for the stretch-once start) is freed
  // before the optimizer's own factorization is made.
  solver.reset();
  first = Drawing{};
  const bool optimizes = m == DrawingMethod::Optimized && r.verdict.bijective && r.drawing.exact_uv.empty();
#ifdef __GLIBC__
  // Its rows were many small blocks in malloc's heap, which glibc keeps
  // for reuse rather than give back; the optimizer's own blocks are larger
  // and come from elsewhere, so on a large disc the freed ones are handed
  // back here: bunny00.off subdivided twice peaked at 1.83 GB instead of
  // 1.97 GB, in the same time (docs/decisions.md, "Memory and pages"). A
  // small disc's rows are not worth the walk over the heap (an atlas draws
  // hundreds of charts).
  if (optimizes && disc.vertex_count() >= kTrimVertices) malloc_trim(0);
#endif
  if (optimizes) run.optimize(oo, system);
  return std::move(r);
}

}  // namespace cutfold
