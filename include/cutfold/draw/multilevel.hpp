// The optimizer's multilevel start: a proxy of the disc, a few tens of
// thousands of faces, drawn and optimized on its own; its certified drawing
// carried to every vertex of the disc as the start of the disc's own
// optimizer (docs/multilevel.md). Nothing here is trusted: the judges
// decide (proofs/multilevel_start.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/core/drawing.hpp"
#include "cutfold/cut/disc.hpp"

namespace cutfold {

struct MultilevelOptions {
  // Discs of at least from_faces faces whose Tutte start is above
  // from_energy (symmetric Dirichlet per unit area, an isometry's 4) start
  // their optimizer from a proxy's drawing instead of the Tutte start, or
  // of the polished one above DrawOptions::polish_first_energy (0: never).
  // Measured one after the other (docs/decisions.md, "Multilevel
  // start"), with the proxy a tenth of the disc: eight.off subdivided 3
  // times (41k faces, start 1.9e7) 0.95 s instead of 2.05 s with the
  // polish; bunny00.off (75k, start 7.6) 1.42 s instead of 1.81 s;
  // bunny00.off subdivided twice (1.2M, start 6.3) 40.8 s instead of
  // 44.8 s; on CGAL's data set 7 maps change, L2 within 0.1%.
  std::size_t from_faces = 20000;
  double from_energy = 6;
  // The proxy's interior vertices, about: every boundary vertex of the
  // disc is one of the proxy's as well.
  std::size_t proxy_vertices = 20000;
  // ... and at most this share of the disc's interior vertices (0: no
  // cap), so that a smaller disc gets a proxy in proportion.
  double proxy_share = 0.1;
  // The carried drawing's repair: the untangler moves the vertices within
  // repair_rings edges of a face that folded, or whose symmetric Dirichlet
  // density exceeds starved_density (an isometry's is 4), with
  // repair_polish_rounds polish rounds.
  double starved_density = 100;  // docs/multilevel.md, step 5
  // On a disc of at least local_folds_from_faces faces, at most
  // local_folds folds are first untangled where they are (the untangler
  // near them, its region grown where a fold reaches its rim), before the
  // Tutte drawing with the carried drawing's coordinates, a solve of the
  // whole disc (docs/multilevel.md, step 5). Below, that solve is cheap
  // and the untangler, from folds ringed by crushed faces, often gives up.
  std::size_t local_folds = 100;
  std::size_t local_folds_from_faces = 200000;
  int repair_rings = 3;
  int repair_polish_rounds = 5;
};

// What the multilevel start did, for the report.
struct MultilevelStats {
  bool ran = false;      // the disc was large enough and its Tutte start degenerate: a proxy was tried
  double start_energy = 0;  // the Tutte start's symmetric Dirichlet energy per unit area
  bool carried = false;  // the optimizer started from the proxy's carried drawing
  std::size_t proxy_vertices = 0, proxy_faces = 0;
  int ring = 0;                   // DiscProxy::ring
  std::size_t flips = 0;          // DiscProxy::flips
  int proxy_iterations = 0;       // the proxy optimizer's certified iterations
  double proxy_energy = 0;        // its symmetric Dirichlet energy per unit area (4 = isometric)
  std::size_t folded = 0;         // triangles of the disc the carried doubles left non-positive
  std::string fold_repair;        // how the folds were repaired: "local" (the untangler near them), "tutte" (the Tutte drawing with the carried drawing's coordinates, then locally); empty: no fold
  std::size_t refolded_rows = 0;  // ... and so the Tutte repair's rows with the surface's weights
  std::size_t repaired_vertices = 0;  // the vertices the local repair moved (0: none needed)
  int repair_steps = 0;           // its Newton steps
  double carried_energy = 0;      // the repaired carried drawing's symmetric Dirichlet energy per unit area (kept only below start_energy)
  std::string why;                // when ran and not carried: why not
  double proxy_ms = 0, carry_ms = 0;  // the proxy (choose, triangulate, draw); carrying and repairing
};

// The proxy of a disc: a subset of its vertices (boundary vertices in the
// boundary's order, the square's corners among them, and interior vertices
// no two within `ring` edges of each other), triangulated in a certified
// drawing of the disc: first the Delaunay triangulation of their positions
// there, then Lawson's flips towards the surface's own Delaunay criterion
// (an edge whose opposite angles on the surface sum to more than pi is
// flipped, where its quadrilateral is convex in the drawing), so that the
// proxy's faces are shaped by the surface, not by the drawing's
// distortion. The drawing's boundary lies on the placement's convex shape,
// so the triangulation's outer boundary is the chosen boundary vertices'
// loop: the proxy is a disc, and its placement is the disc's at those
// positions. On the square with sliding sides (spaced_boundary) the
// boundary is thinned like the interior (every ring + 1-th vertex between
// corners); otherwise every boundary vertex is kept. Its points are the
// chosen vertices' surface points; its faces span the surface between them.
struct DiscProxy {
  Disc disc;
  BoundaryPlacement placement;              // the disc's placement at the kept boundary positions
  std::vector<std::uint32_t> disc_vertex;  // proxy vertex -> vertex of the disc
  std::vector<std::size_t> kept;           // proxy boundary position -> the disc's boundary position
  int ring = 0;
  std::size_t flips = 0;                    // edges flipped towards the surface's Delaunay criterion
  struct Triangulation;  // the triangulation, for carry_drawing's point location
  std::shared_ptr<const Triangulation> triangulation;
};

// The proxy of `disc` in the certified double drawing `drawing` (its
// boundary on `placement`), or an empty optional with `why` when the
// triangulation is not a disc with that boundary (chosen vertices at one
// position in doubles). Cost: O(V ring^2) to choose, O(V' log V') to
// triangulate V' vertices.
struct ProxyAttempt {
  std::vector<DiscProxy> proxy;  // one or none
  std::string why;
  bool degenerate_face = false;  // refused: a face degenerate on the surface (the next rings are tried)
};
// The proxy's interior vertices, about: MultilevelOptions::proxy_vertices,
// at most proxy_share of the disc's.
std::size_t proxy_target(const Disc& disc, const MultilevelOptions& options);

ProxyAttempt disc_proxy(const Disc& disc, const BoundaryPlacement& placement, const Drawing& drawing,
                        const MultilevelOptions& options, bool spaced_boundary);

// The proxy's drawing `proxy_uv` carried to every vertex of the disc: a
// vertex at p in `drawing` (the one the proxy was triangulated in) lying in
// the proxy's triangle abc there, at barycentric coordinates (l_a, l_b,
// l_c), goes to l_a A + l_b B + l_c C, A, B, C the proxy's drawing of a, b,
// c; the proxy's own vertices go where the proxy's drawing has them. The
// map p -> that point is piecewise linear and bijective on the square (both
// triangulations are certified drawings), but the disc's triangles are
// only sampled by it: whether the carried drawing is bijective is the
// certificate's to decide. Cost: O(V) point locations, each walking from
// the last one's triangle.
std::vector<std::array<double, 2>> carry_drawing(const Disc& disc, const BoundaryPlacement& placement,
                                                 const Drawing& drawing, const DiscProxy& proxy,
                                                 const std::vector<std::array<double, 2>>& proxy_uv);

}  // namespace cutfold
