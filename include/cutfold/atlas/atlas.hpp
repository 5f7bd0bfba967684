// make_atlas: a certified atlas of few charts (texture --charts): the
// surface split into discs, each drawn with a free boundary, packed into
// the unit square with a gutter, and the whole judged exactly on the
// numbers it returns (docs/atlas.md, proofs/atlas_gutter.md).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cutfold/certify/gutter.hpp"
#include "cutfold/certify/uv_map.hpp"
#include "cutfold/core/progress.hpp"
#include "cutfold/core/uv_map.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {

class ConnectedMesh;

struct AtlasOptions {
  // 0 (auto): split while some chart's L2 stretch is above max_stretch, at
  // most auto_chart_cap splits for stretch (splits that make discs are not
  // counted: they are not optional). N > 0: split the chart of most excess
  // stretch until there are N charts (or every chart is isometric to
  // 1e-3); a surface whose discs need more charts than N gets what they need.
  int charts = 0;
  double max_stretch = 1.1;
  int auto_chart_cap = 256;
  double gutter = 2;          // texels between any two charts, at texture_size
  int texture_size = 1024;    // pixels: the gutter in uv is gutter / texture_size
  int threads = 2;            // charts drawn at once
  // auto: merge rounds end once the unions drawn (to try merging two charts)
  // hold this many times the surface's faces: the merging's time bound.
  // count_merge_budget: the same for the passes of --charts N, which join
  // far more at their looser targets (elk.off at 6 charts: L2 1.84 with a
  // budget of 1.5, more than at 2 charts, against 1.71 with 3).
  double merge_budget = 1.5;
  double count_merge_budget = 3;
  // Return (and write) the uv rounded to float32 when that rounding is
  // certified too (injective, the gutter held): then the doubles and float32
  // readings of the file are one certified map, as for one disc.
  bool float32 = true;
};

// One chart: a disc of the surface, its drawing's distortion, its seam.
struct AtlasChart {
  std::size_t faces = 0;
  double l2_stretch = 0, linf_stretch = 0;  // of its own drawing (measure_quality, uv scaled to its surface area)
  double area_share = 0;    // its surface area over the surface's
  double uv_share = 0;      // its uv area over the unit square's
  double seam_length = 0;   // 3D length of its boundary edges that are seams (not the surface's own boundary)
  int iterations = 0;       // certified optimizer iterations of its drawing
  int rotation = 0;         // quarter turns the packing gave it
};

struct Atlas {
  // The atlas as a file holds it: v = the mesh's vertices (mesh order), vt
  // = each chart's vertices, one triangle per mesh face (mesh order).
  UvMap map;
  std::vector<std::uint32_t> chart_of_face;  // per mesh face
  std::vector<AtlasChart> charts;
  // The exact verdicts on map.uv, the doubles returned (and written): the
  // map's injectivity (every chart positively oriented, every pair of
  // faces apart) and the gutter between charts.
  UvMapVerdict verdict;
  GutterVerdict gutter;
  // The same on map.uv rounded to float32.
  UvMapVerdict verdict_float32;
  GutterVerdict gutter_float32;
  // verdict.injective, every chart counter-clockwise, as many charts as
  // made, and gutter.ok: what texture --charts refuses to write without.
  bool certified = false;
  bool float32_written = false;  // map.uv are float32 values (AtlasOptions::float32), verdicts on them
  QualityReport quality;        // of the whole map, uv scaled to the surface's area
  double seam_length = 0;       // 3D, each seam edge once
  double surface_area = 0;
  double coverage = 0;          // uv area of the charts over the unit square's
  double gutter_texels_packed = 0;  // the gutter the packing kept (>= the one asked)
  int splits = 0;               // charts split (for stretch or to make discs)
  int disc_splits = 0;          // of them, splits of a region that was not a disc
  int merges = 0, merges_tried = 0;
  // auto: splits kept for the packing (the estimated coverage rose), and of
  // them those along a straight line of the chart's drawing (its pieces
  // keep that drawing).
  int packing_splits = 0, line_splits = 0;
  int opened_charts = 0;        // charts that are not discs on the surface, opened along a cut inside them (slits)  // auto: adjacent charts joined again (union a disc within the target), of the unions drawn
  int pack_attempts = 0;        // packings tried in the scale search
  // draw_ms: the bisections and the drawings of their charts; merge_ms:
  // the unions drawn to merge charts; then packing and the exact verdicts.
  double draw_ms = 0, merge_ms = 0, pack_ms = 0, certify_ms = 0;
};

// Splits the mesh into charts, each a disc, by recursive bisection: a
// region that is not a disc, or whose certified free-boundary drawing
// stretches more than the target, is split in two by two-proxy Lloyd
// iterations of Variational Shape Approximation (Cohen-Steiner, Alliez
// and Desbrun 2004: each face goes to the proxy normal it deviates least
// from, grown from seeds by a priority queue, with a compactness term for
// flat regions), the split chosen stretch-driven as in Iso-charts (Zhou,
// Snyder, Guo and Shum 2004). Each chart is drawn by draw_disc (a Tutte
// drawing onto a circle, then optimize_drawing with free_boundary), every
// iterate certified bijective with a simple boundary. With auto, the chart
// that bounds the packing (largest least rectangle) is then split while a
// packing at a quarter of the resolution gains: along a straight line of
// its own drawing where that packs best (the pieces keep the drawing,
// restricted), else bisected; the full-resolution packing then chooses
// between the charts with and without these splits. The charts are then
// scaled to one texel density, turned to their least bounding rectangle
// and packed into [0, 1]^2 by bottom-left fill on a texel raster (Chazelle
// 1983: each chart, largest first, at the lowest then leftmost place it
// fits, of its four quarter turns), footprints conservative and dilated by
// the gutter, the scale the largest
// that fits (bisection). The returned map is judged by certify_uv_map and
// check_gutter on its doubles and on their float32 rounding.
// Throws std::invalid_argument for a negative chart count, a max_stretch
// below 1, a negative gutter or a texture size below 8.
// Cost: the drawings' (about log2 of the charts times a drawing of the
// whole surface), plus packing O(charts x texture_size x chart width) per
// scale tried, plus the certificates' O(F log F).
Atlas make_atlas(const ConnectedMesh& mesh, const AtlasOptions& options = {}, const Progress& progress = {});

// Packing alone, for charts already drawn (tests and make_atlas): per
// chart its uv (any frame, counter-clockwise; a drawing its boundary
// encloses, whose footprint and least rectangle are its boundary's) and
// triangles, and its surface area. Returns per chart the 2x3 affine map (a b c; d e f:
// u' = a u + b v + c, v' = d u + e v + f) into [0, 1]^2, and the quarter
// turns used. A chart's footprint is conservative, so charts packed at a
// gutter of g texels are at least g / texture_size apart in exact
// arithmetic up to the doubles' rounding of the map (which make_atlas's
// exact check then judges). A chart whose share would be under 4 cells
// (a sliver face of a CSG solid) is packed at 4 cells, its longest side at
// most a quarter of the texture: at its share its uv would round to nothing.
struct PackedChart {
  std::array<double, 6> affine{};
  int rotation = 0;
};
struct PackInput {
  std::vector<std::array<double, 2>> uv;
  std::vector<std::array<std::uint32_t, 3>> triangles;
  double surface_area = 0;
};
struct PackResult {
  std::vector<PackedChart> charts;
  double coverage = 0;   // the charts' uv area over the square's
  int attempts = 0;
};
// What pack_charts works out per chart, kept for later calls on charts
// of the same content (compared in full, not by a hash alone): its turn to
// the least rectangle, its outline, and its footprints at each scale,
// texture size and gutter tried. A search that packs set after set of
// charts, most of them the same, makes each footprint once. The results
// are those of packing without it. Safe to share between threads; what it
// holds stays within about `budget_bytes` (it is emptied when it would
// go beyond).
class PackCache {
 public:
  explicit PackCache(std::size_t budget_bytes = std::size_t{1} << 29);
  ~PackCache();
  PackCache(const PackCache&) = delete;
  PackCache& operator=(const PackCache&) = delete;
  struct Impl;
  Impl& impl() { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

// The charts are placed largest first by surface area, and where that
// does not fit at a scale, by their least rectangle's longer side, its
// area, then its shorter side; the scale is bisected to within 0.1%,
// from a first scale on a fixed grid (a 256th of an octave apart), so that
// sets of charts of the same total area are tried at the same scales.
// cache: may be null (nothing kept beyond the call). threads: 2 or more
// tries the orders two at a time (the same packing).
PackResult pack_charts(const std::vector<PackInput>& charts, int gutter_cells, int texture_size,
                       PackCache* cache = nullptr, int threads = 1);

// Whether pack_charts's orders place the charts at the scale at which they
// would cover `coverage` of the square (one attempt: the first order that
// fits, else none): the question a search asks of a set of charts before
// it packs them in full (make_atlas's packing splits: does a split raise
// the coverage by at least so much?). The same cache as pack_charts's.
bool charts_fit(const std::vector<PackInput>& charts, double coverage, int gutter_cells, int texture_size,
                PackCache* cache = nullptr, int threads = 1);

// The share of its least bounding rectangle (one side on a hull edge) a
// chart's uv area fills: 1 for a rectangle, about 0.4 for a star.
// outline: the indices of the vertices on the chart's boundary, when the
// caller has them; the hull is then theirs alone, the same as all the
// points' for a chart its boundary encloses. Cost: O(n log n + h^2) for n
// uv points (or outline vertices), h on the hull.
double rectangle_fill(const PackInput& chart, const std::vector<std::uint32_t>* outline = nullptr);

// The area of the least bounding rectangle (one side on a hull edge) of
// the points. Cost: O(n log n + h^2).
double least_rectangle_area(const std::vector<std::array<double, 2>>& points);

// The direction of one side of that rectangle, in radians from the u axis.
double least_rectangle_angle(const std::vector<std::array<double, 2>>& uv);

}  // namespace cutfold
