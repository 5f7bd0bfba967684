// Patchifying (§4): an N x N control net placed through the certified map
// (each grid point of the unit square located exactly in the drawing, its
// 3D position the barycentric combination of its face's surface points),
// a tensor-product surface over the net (a bicubic B-spline, or the
// single Bézier patch of degree N - 1), and how far that surface is from
// the object.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "cutfold/core/progress.hpp"
#include "cutfold/io/output_set.hpp"
#include "cutfold/locate/locate.hpp"
#include "cutfold/pipeline.hpp"

namespace cutfold {

// Interpolating: piecewise bicubic through every net point (Catmull-Rom in
// both directions, C1, each grid cell's piece depending on the 4 x 4 net
// points around it); BSpline: the bicubic B-spline with the net as its
// control points (smoother, and off the net); Bezier: one patch of degree
// N - 1 (the paper's).
enum class PatchSurface { BSpline, Interpolating, Bezier };
const char* patch_surface_name(PatchSurface s);

struct PatchMove {
  int i = 0, j = 0;               // control point (column i along u, row j along v), 0-based
  std::array<double, 3> delta{};  // its displacement
};

struct PatchOptions {
  int grid = 70;                                // N: control points per side (at least 4)
  PatchSurface surface = PatchSurface::Interpolating;
  int resolution = 0;                           // samples per side of the tessellation; 0: 3 (N - 1) + 1
  std::optional<PatchMove> move;                // also write the patch with this control point displaced
  UnfoldOptions unfold;                         // the map (drawing, cut, boundary)
  int picture_size = 500;                       // pixels per view in NAME.patch.png
  bool viewer = false;                          // also NAME.patch.html, the viewer page (docs/viewer.md)
  OutputSetOptions output;
};

// The control net: point (i, j) at index j N + i, at grid position
// (i / (N - 1), j / (N - 1)) of the square.
struct ControlNet {
  int n = 0;
  std::vector<std::array<double, 3>> points;   // the surface points, rounded to doubles
  std::vector<std::uint32_t> face;             // the disc face each grid point was located in
  std::vector<std::uint8_t> zeros;             // 0 interior of that face, 1 on an edge, 2 on a vertex
  std::vector<std::array<double, 3>> bary;     // barycentric coordinates (rounded; exact ones are rational)
  LocateStats locate;
  double locate_ms = 0;                        // building the locator and locating every grid point
};

// Locates every grid point in the unfolded drawing (the certificate must be
// bijective) and places it on the surface. Throws NotCertified otherwise.
// Cost: O(F + N^2 x faces per cell).
ControlNet control_net(const UnfoldResult& unfolded, int n);

// A tessellated surface: R x R samples, two triangles per grid square,
// vertex normals from the area-weighted face normals.
struct Tessellation {
  int resolution = 0;
  std::vector<std::array<double, 3>> points, normals;
  std::vector<std::array<std::uint32_t, 3>> faces;
};

// The point of the tensor-product surface over the net at (s, t) in
// [0, 1]^2: Bézier of degree N - 1 by de Casteljau in both directions; the
// bicubic B-spline with clamped uniform knots (it interpolates the corner
// control points; its boundary curves are the B-splines of the boundary
// rows); or the Catmull-Rom bicubic through the net points. Cost per
// point: O(N^2) Bézier, O(N) + O(16) B-spline, O(16) Catmull-Rom.
std::array<double, 3> patch_point(const std::vector<std::array<double, 3>>& net, int n, PatchSurface surface,
                                  double s, double t);
// The surface over the net sampled on an R x R grid of parameters. Bézier
// rows are reduced once per s (O(R N^3 + R^2 N^2) in all).
Tessellation tessellate(const std::vector<std::array<double, 3>>& net, int n, PatchSurface surface, int resolution);

struct PatchReport {
  double diagonal = 0;                          // the surface's bounding-box diagonal
  // Hausdorff distances over the diagonal, each direction by CGAL's
  // approximate_Hausdorff_distance (samples on the first mesh, exact
  // distance to the second).
  double patch_to_surface = 0, surface_to_patch = 0, two_sided = 0;
  std::size_t hausdorff_samples = 0;            // per direction
  // 3D distances between grid neighbours over the diagonal.
  double spacing_min = 0, spacing_median = 0, spacing_max = 0;
  // Share of the surface's area (by face centroids) farther than two median
  // spacings from every control point.
  double far_area_share = 0;
  // The largest distance, over the diagonal, between the patch's boundary
  // curves at the two sides of one cut edge (zero for a surface with no
  // cut, never for a real one), sampled at `gap_samples` boundary points.
  double cut_gap = 0;
  std::size_t gap_samples = 0;
  // Where the patch is farthest from the surface, and why. Each direction's
  // worst point among vertices (the disc's, the tessellation's), distance
  // exact to the other mesh's triangles (CGAL's AABB tree): a lower bound
  // of that direction's Hausdorff distance, found where it is attained.
  struct Worst {
    double distance = 0;                  // over the diagonal
    std::array<double, 3> point{};        // on the mesh it was measured from
    std::array<double, 2> square{};       // its place in the square: the map's uv (surface), (s, t) (patch)
    double boundary_cells = 0;            // its distance to the square's boundary in grid spacings 1 / (N - 1)
    // Texture density around it: the share of the square that its faces
    // (the disc's faces around the disc vertex; for a patch point, the
    // disc face under (s, t)) cover over their share of the surface's
    // area (1 = the average, 0.01 = a hundred times sparser).
    double density = 0;
    // "cut": within one grid spacing of the square's boundary (the two
    // sides of a cut edge are different places of the grid, so the patch
    // cannot close there); "compressed": the map squeezes the surface
    // there (density below 1/4: control points at least twice as far apart
    // as on average); "detail": surface detail finer than the grid.
    std::string cause;
  };
  Worst worst_surface, worst_patch;     // surface -> patch, patch -> surface
  double target = 0.02;                 // two-sided Hausdorff over the diagonal that a modeller accepts
  bool target_met = false;              // two_sided <= target
  double diagnosis_ms = 0;
  double hausdorff_ms = 0, evaluate_ms = 0;
};

// Measures the tessellation against the unfolded surface.
// One sentence on the target: met, or where the patch misses by most and
// the cause (what NAME.patch.json's target.why holds).
std::string target_text(const PatchReport& report);

PatchReport measure_patch(const UnfoldResult& unfolded, const ControlNet& net, PatchSurface surface,
                          const Tessellation& tess);

struct PatchResult {  // aggregate: built from unfold()'s result
  UnfoldResult result;
  ControlNet net{};
  Tessellation surface{}, moved{};              // moved: empty without a move
  PatchReport report{};
  std::string json{};                           // what NAME.patch.json holds
  std::string net_path{}, patch_path{}, moved_path{}, picture_path{}, json_path{};
  std::string viewer_path{};                    // NAME.patch.html, with PatchOptions::viewer
};

// The files a patch run for NAME owns in its folder.
std::vector<std::string> patch_files(const std::string& name);

// Unfolds `mesh`, builds the net, the surface (and the moved one) and the
// report, writing nothing: what patch() writes, in memory (`json` is
// NAME.patch.json's text; `name` only names the mesh in messages). Throws
// as patch() does. Cost: unfold + O(N^2 x faces per cell + R^2 N) + the
// Hausdorff sampling.
// `context`: the progress lines, and the load time NAME.patch.json reports.
PatchResult make_patch(const ConnectedMesh& mesh, const PatchOptions& options = {}, const std::string& name = "mesh",
                    const RunContext& context = {});

// make_patch, then writes in out_dir
// (all together or nothing, OutputSet): NAME.patch-net.obj (the control
// points as v, the net as l lines), NAME.patch.obj (the tessellated
// surface with vn normals), NAME.patch-moved.obj (with a move), NAME.patch.png
// (the original and the patch side by side, same view and light; and the
// moved patch) and NAME.patch.json (grid, times, the report). Throws
// NotCertified when the map is not certified (nothing written), Unsupported
// for a grid below 4 or a move outside the net.
PatchResult patch(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
               const PatchOptions& options = {}, const RunContext& context = {});

}  // namespace cutfold
