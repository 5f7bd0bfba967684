// The drawing stage's one entry point: a disc (chords split) and its
// boundary placement in, a drawing judged by the caller's certificate out,
// with the precision ladder inside for the drawings that can be repeated at
// higher precision (Tutte's). The stage does not know the certificate (it
// comes later in the pipeline): the caller passes a judge.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/core/names.hpp"
#include "cutfold/core/progress.hpp"
#include "cutfold/cut/disc.hpp"
#include "cutfold/draw/btt.hpp"
#include "cutfold/draw/chiba.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/draw/lattice.hpp"
#include "cutfold/draw/multilevel.hpp"
#include "cutfold/draw/optimize.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/draw/untangle.hpp"

namespace cutfold {

enum class DrawingMethod {
  Tutte,      // §2.2 item 1 with `weights`: the paper's drawing (with uniform weights)
  Optimized,  // a certified Tutte drawing, then optimize_drawing: low distortion, every kept iterate certified
  Fpp,        // de Fraysseix-Pach-Pollack on the integer lattice (fpp_drawing): the disc's own boundary, not the square
  Relax,      // §2.2 item 3: springs of stiffness proportional to 3D length, relaxed from Chiba's drawing (or Tutte's)
  Schnyder,   // Schnyder's face-counting drawing on the integer lattice (schnyder_drawing, uniform weights)
  WeightedSchnyder,  // the same with face weights proportional to 3D area: drawn area follows surface area
  Chiba,      // §2.2 item 2: Chiba, Yamanouchi and Nishizeki's convex drawing on the placement, exact dyadics
  Btt,        // §2.2 item 4: Battista, Tamassia and Tollis's visibility drawing, bends made vertices (refines the disc)
};

// Where the spring relaxation starts.
enum class RelaxStart {
  Chiba,  // the paper's suggestion: Chiba's drawing (its nearest doubles; Chiba's exact drawing if no iterate certifies)
  Tutte,  // the uniform Tutte drawing (with the precision ladder): closer to the springs' equilibrium
};
const NameTable<RelaxStart>& relax_start_names();  // "chiba", "tutte"

// The drawing methods' registry: one entry per method, read by the
// pipeline (which disc and placement a method needs), the CLI (its
// --drawing choices and their help), the Python module (its `drawing=`
// values) and the certificate (the method's name). A new method is an
// entry here, its branch in draw_disc and its own files.
struct DrawingMethodInfo {
  DrawingMethod method;
  const char* name;       // as the CLI, Python and the certificate spell it
  const char* summary;    // one line, for help texts
  bool uses_placement;    // drawn onto the boundary placement (else the method has a boundary of its own)
  bool keeps_chords;      // may draw a disc with chords (Tutte-type drawings; Floater 2003); else chords are split
  bool refines_disc;      // replaces the disc by a refinement (draw_disc's Disc& overload)
};
const std::vector<DrawingMethodInfo>& drawing_methods();  // in the CLI's order, the default first
const DrawingMethodInfo& drawing_method_info(DrawingMethod m);
std::optional<DrawingMethod> parse_drawing_method(std::string_view name);
std::vector<std::string> drawing_method_names();  // the registry's names, in its order

const char* drawing_method_name(DrawingMethod m);

// Whether a drawing uses the boundary placement (the square or circle);
// lattice drawings have a boundary of their own.
bool uses_placement(DrawingMethod m);

// One rung of the precision ladder: the drawing it produced and its verdict.
struct LadderRung {
  std::string arithmetic;  // "double", "bigfloat" (a refinement rung), "rational" (the exact rung, rounded), "integer lattice"
  int bits = 53;
  int iterations = 0;      // refinement steps (0 for the double solve)
  bool bijective = false;
  std::size_t flipped = 0, zero_area = 0;
  double ms = 0;
};

// What the caller's certificate says of a drawing.
struct DrawVerdict {
  bool bijective = false;
  std::size_t flipped = 0, zero_area = 0;
};
using DrawingJudge = std::function<DrawVerdict(const Drawing&)>;
// A judge of a drawing of any disc onto its placement, as the disc's own
// judge: the multilevel start's proxy is judged by it (draw_disc's
// proxy_judge).
using DiscJudge = std::function<DrawVerdict(const Disc&, const BoundaryPlacement&, const Drawing&)>;

struct DrawOptions {
  DrawingMethod method = DrawingMethod::Optimized;
  // Tutte's weights; for Optimized the start (if it does not certify in
  // doubles, uniform weights are tried, then the ladder climbs on those).
  TutteWeights weights = TutteWeights::StretchOnce;
  int max_bits = 8192;     // the ladder's last refinement rung (bits of MPFR precision)
  bool exact_rung = true;  // after the refinement rungs: the exact rational solution (Dixon lifting)
  OptimizeOptions optimize;  // Optimized: the optimizer's settings (the judge accepts its iterates)
  // Optimized: when no Tutte solve certifies in doubles, untangle_drawing
  // on the doubles before the ladder (the judge accepting).
  bool untangle = true;
  UntangleOptions untangling;
  // Optimized: when the optimizer ends above this symmetric Dirichlet
  // energy (per unit area; 4 = isometric) from a degenerate Tutte start
  // (energy above retry_start_energy: faces far below their share), the
  // start is also run through untangle_drawing with polish rounds (its
  // regularized energy moves degenerate faces that SLIM's barrier holds
  // back), that result is optimized too, and the map of lower energy is
  // kept. A start of moderate energy that stays high (a long tube's strip
  // pressed into the square) is what the disc costs, not a stall.
  double retry_energy = 50;
  double retry_start_energy = 1e6;
  int retry_polish_rounds = 10;
  // Optimized, on a disc of at least polish_first_faces faces: a Tutte
  // start above polish_first_energy (symmetric Dirichlet per unit area;
  // SLIM's ground, above Newton's OptimizeOptions::newton_below) is
  // polished, as the retry does, before the optimizer's first run, which
  // then starts from the polished drawing: the polish's Newton steps on
  // the untangler's energy replace SLIM's progressive iterations. On
  // eight.off subdivided 4 times (162k faces), whose Tutte start had
  // energy 1.9e4 when this was measured (today's stretch-once start there
  // is below the threshold), the map took 12.2 s instead of 24.3 s, L2
  // 1.537 against 1.533; on eight.off subdivided 3 times (41k faces) the
  // optimizer took 1.8 s instead of 4.5 s, the same map (SLIM stalled and
  // the retry polished). Small discs keep
  // SLIM from such starts: their iterations cost milliseconds, and over
  // CGAL's data set polishing first was up to 5% worse in L2
  // (degtri_sliding.off 1.126 against 1.070). 0: never.
  double polish_first_energy = 1000;
  std::size_t polish_first_faces = 10000;
  // Optimized, on a disc of at least multilevel.from_faces faces whose
  // Tutte start is above polish_first_energy, when draw_disc has a
  // proxy_judge: the optimizer starts from a proxy's optimized drawing
  // carried to the disc (docs/multilevel.md), in place of the polished
  // Tutte start; when the proxy or the carried drawing does not certify,
  // the polished start, as without it.
  MultilevelOptions multilevel;
  RelaxOptions relax;        // Relax: the stopping rule (the judge accepts its checkpoints)
  RelaxStart relax_start = RelaxStart::Chiba;
  // 2: Optimized prepares the optimizer's system (prepare_optimizer) on a
  // second thread while the start is drawn; 1: one thread. The same map.
  int threads = 2;
};

struct DrawResult {
  Drawing drawing;
  DrawVerdict verdict;             // the judge's verdict on `drawing`: the judge's last call was on it
  std::vector<LadderRung> ladder;  // every rung tried, in order
  TutteStats stats;                // of the double Tutte solve (empty for lattice drawings)
  TutteWeights weights = TutteWeights::Uniform;  // the Tutte weights of the drawing (or of its start)
  OptimizeResult optimization;     // Optimized: iterations, energies (its drawing moved to `drawing`)
  bool optimized = false;
  UntangleResult untangling;       // Optimized: when untangle_ran (its drawing moved to `drawing` when untangled)
  bool untangle_ran = false;
  bool retried = false;            // Optimized: the retry through the untangler ran (see DrawOptions::retry_energy)
  bool retry_kept = false;         // ... and its map was kept (or the polished start was used)
  bool polished_first = false;     // Optimized: the start was polished before the first run (DrawOptions::polish_first_energy)
  MultilevelStats multilevel;      // Optimized: the multilevel start (DrawOptions::multilevel)
  LatticeStats lattice;            // Fpp, Schnyder, WeightedSchnyder: the grid
  RelaxStats relaxation;           // Relax: sweeps, checkpoints
  ChibaStats chiba;                // Chiba, and Relax from Chiba: depth, bits
  BttStats btt;                    // Btt: grid, bends, the refinement
  bool relaxed = false;            // the relaxation ran (from a certified double start)
  double solve_ms = 0, judge_ms = 0, optimize_ms = 0;  // judge_ms: outside the optimizer (its own split is in `optimization`)
  double untangle_ms = 0;  // untangling refused Tutte doubles before the optimizer (a polish after it is in optimize_ms)
};

// Tutte: the double solve, judged; while the judge refuses, refinement at
// 128, 256, ... max_bits bits, then the exact rung (proofs/precision_ladder.md).
// Optimized: the same Tutte drawing; when neither solve is judged bijective
// in doubles, untangle_drawing on the doubles (the judge deciding), and only
// if that fails the ladder; then, if the result is a judged double drawing,
// optimize_drawing with the judge accepting each iterate
// (proofs/optimized_drawing.md). Relax: the first guess by relax_start
// (Chiba's drawing, the paper's suggestion and the default, or the uniform
// Tutte drawing), then TutteSolver::relax on the length-weighted springs,
// every checkpoint judged, the last accepted kept. Fpp, Schnyder,
// WeightedSchnyder: fpp_drawing or schnyder_drawing, judged once
// (proofs/lattice_drawings.md). The returned drawing is the one the judge
// saw last, so a caller that keeps the judge's last certificate has the
// drawing's. Whatever the verdict, the caller must not hand out a drawing
// the judge refused. Cost: the method's, plus one judge call per rung or
// iterate.
// `progress` hears one line per step ("drawing: ...").
// `proxy_judge` judges the multilevel start's proxy (DrawOptions::
// multilevel); empty: no multilevel start.
// Throws InternalError for Btt, which refines the disc: use the overload below.
DrawResult draw_disc(const Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                     const DrawingJudge& judge, const Progress& progress = {}, const DiscJudge& proxy_judge = {});

// The same, and for Btt: btt_drawing, `disc` replaced by its refinement
// (every bend a vertex) before the judge is called, so a judge that
// refers to `disc` judges the drawing on the disc it belongs to; judged
// once (proofs/btt_drawing.md).
DrawResult draw_disc(Disc& disc, const BoundaryPlacement& placement, const DrawOptions& options,
                     const DrawingJudge& judge, const Progress& progress = {}, const DiscJudge& proxy_judge = {});

}  // namespace cutfold
