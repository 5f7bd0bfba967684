// The pipeline, as a table of contents: each stage called once, in order
// (docs/how-it-works.md). Applications start from unfold().
#pragma once

#include "cutfold/augment/augment_cut.hpp"
#include "cutfold/augment/ear_repair.hpp"
#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/place_disc.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/core/progress.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/draw_disc.hpp"
#include "cutfold/graph/drawing_order.hpp"
#include "cutfold/graph/embedding.hpp"
#include "cutfold/graph/planarity.hpp"
#include "cutfold/graph/skeleton.hpp"
#include "cutfold/graph/triconnectivity.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/quality/quality.hpp"

#include <functional>

namespace cutfold {

struct UnfoldOptions {
  BoundaryShape boundary = BoundaryShape::Square;  // the paper's unit square
  CutOptions cut;                                  // short loops by default; CutMethod::Paper for §2.1
  AugmentOptions augment;                          // of a short-loops cut
  // The drawing stage, as draw_disc takes it: the method (Optimized by
  // default, what users want; Tutte with uniform weights for the paper's),
  // Tutte's weights (for Optimized the start: mean value weights
  // reweighted once by the vertices' L2 stretch, whose symmetric Dirichlet
  // energy is 10-40 where mean value's alone reaches 1e5-1e12 on shapes
  // with limbs), the precision ladder, the optimizer, untangler and
  // relaxation settings. draw.threads = 2 also searches each augmentation
  // round's paths on a second thread; 1: one thread. The same map.
  DrawOptions draw;
  // Optimized on a closed surface: when the short-loops cut's drawing could
  // not be optimized (no certified double start), map again with the
  // paper's cut and keep that map if it is optimized and has fewer starved faces.
  bool cut_fallback = true;
  // Square, Tutte-type drawings: four corners chosen so that no chord has
  // both ends on one side (the corners at the quarter points turned round,
  // else moved), so that chords need no splitting and the map sits on the
  // input mesh; only where no such corners exist are chords split.
  // false: every chord split (the paper's Figure 7).
  bool corners_for_chords = true;
  // With corners_for_chords, on the short-loops cut: when the chords would
  // need more than four corners (ears where two cut paths meet), move those
  // junctions along the cut until four suffice, where a few moves do it
  // (repair_junction_ears); the cut is kept as it was otherwise.
  bool repair_junction_ears = true;
  bool float32 = true;           // write uv rounded to float32 when that rounding certifies (then doubles and float32 are one certified map)
  // Boyer-Myrvold runs as a cross-check on skeletons of at most this many
  // vertices (it is far from linear on mesh graphs), or always when asked.
  std::size_t boyer_myrvold_limit = 20000;
  bool boyer_myrvold = false;
};

// The three facts §2.2 rests on, each checked on the disc's skeleton (after
// chord splitting), and the drawing's agreement with the embedding.
struct GraphVerdict {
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


// Wall-clock milliseconds per stage.
struct StageTimes {
  double cut = 0, augment = 0, open = 0, split = 0, place = 0, solve = 0, certify = 0, untangle = 0, optimize = 0, quality = 0;
};

struct UnfoldResult {
  CutGraph cut;
  std::vector<AugmentRound> augmentation;  // every path tried, in order
  EarRepair ear_repair;       // the junctions moved off ears so that four corners leave every chord alone
  std::string cut_fallback;   // non-empty: why the paper's cut replaced the short-loops cut
  Disc disc;                  // after chord splitting
  std::size_t chords = 0;     // the opened disc's chords (interior edges with both ends on the boundary)
  std::size_t chords_split = 0;  // chords split (their midpoints are new surface points)
  std::string chords_note;    // when chords were split: why corners could not leave them alone
  BoundaryPlacement placement;
  GraphVerdict graph;
  Drawing drawing;
  // The drawing stage's own result (draw_disc's, its drawing moved to
  // `drawing`): the precision ladder, the Tutte solve's stats, and what the
  // method ran (the optimizer, the untangler, the relaxation, the lattice,
  // Chiba's or BTT's stats), each method's part filled by that method only.
  DrawResult drawn;
  Certificate certificate;    // computed exactly on the drawing's own numbers
  // When the drawing is big-float: the certificate of its nearest doubles
  // (what an OBJ can hold); otherwise equal to `certificate`.
  Certificate double_certificate;
  // The written uv (the drawing's doubles) rounded to float32, certified:
  bool float32_bijective = false;
  bool float32_written = false;   // the doubles are float32 values (then `certificate` covers both)
  QualityReport quality;          // of the drawing's doubles (its surface_area: for seam length over sqrt(area))
  StageTimes times;
};

// find_cut (-> augmentation: extend_cut while Tutte's L2 stretch improves)
// -> open_along_cut -> split_chords -> place_boundary -> Tutte solve ->
// certify_drawing, and while the certificate fails, the precision ladder:
// refine to 128, 256, ... draw.max_bits bits and certify each
// (proofs/precision_ladder.md). Optimized: from the certified double Tutte
// drawing (the uniform one if draw.weights does not certify), optimize_drawing
// with the exact certificate accepting each iterate; then the float32
// rounding, kept when it certifies. Returns whatever the last certificate says;
// callers must not hand out a map whose certificate is not bijective
// (the texture command refuses to write one). Throws Unsupported (naming the
// vertex) when a coordinate exceeds 2^200 in magnitude or the surface spans
// less than 2^-200: its lengths and areas would overflow or underflow.
// `progress` hears one line per stage, augmentation round and kept
// iterate.
UnfoldResult unfold(const ConnectedMesh& mesh, const UnfoldOptions& options = {}, const Progress& progress = {});

// unfold on a cut made elsewhere (no augmentation, no fallback to the
// paper's cut) with the boundary placed by `placer`, which must return a
// square placement; the optimizer keeps every boundary vertex where the
// placement puts it (OptimizeOptions::slide_boundary is turned off), so the
// drawing's boundary is the placement exactly. Throws as unfold does, and
// whatever `placer` throws.
UnfoldResult unfold_along_cut(const ConnectedMesh& mesh, CutGraph cut, const DiscPlacer& placer,
                              const UnfoldOptions& options = {}, const Progress& progress = {});

// Per face of r.disc (the written OBJ's faces, in order): the polygon of
// the input file it lies in (Surface::input_face), found from its corners'
// mesh vertices, a point that chord splitting or a BTT bend added standing
// for the mesh vertices it lies between.
// Without added points, disc face k is the surface's face k. Throws
// InternalError when a face lies in no face of `mesh` (r is of another
// mesh). Cost: O(F log F).
std::vector<std::uint32_t> input_faces(const ConnectedMesh& mesh, const UnfoldResult& r);

// Replaces r's drawing by `drawing`, a drawing of r.disc, and measures it
// again as unfold does: the exact certificate on its own numbers, the
// float32 rounding (written when options.float32 and it certifies), the
// exact angular order against the rotation system, the quality report.
// r's cut, disc, placement and the stats of how the first drawing was
// made stay. Throws InternalError when the certificate refuses `drawing`
// (r is then unchanged): callers hand in certified drawings only, such as
// an optimizer's kept iterates. Cost: O(F log F) and the certificate's.
void replace_drawing(UnfoldResult& r, Drawing drawing, const UnfoldOptions& options);

}  // namespace cutfold
