// The charts' common ground for make_atlas's stages (src/atlas only, not
// installed): the mesh as the segmentation reads it, a chart's disc (a
// region of faces as a disc of its own, opened along a cut inside it where
// it must be), and a chart's certified drawing.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

#include "cutfold/cut/disc.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold::detail {

constexpr std::uint32_t kNone = UINT32_MAX;

using Vec3 = std::array<double, 3>;

inline Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline double norm(const Vec3& a) { return std::sqrt(dot(a, a)); }

// The mesh as the segmentation reads it: per face its vertices, the face
// across each edge (edge k runs tri[k] -> tri[k + 1]; kNone on the
// surface's boundary), unit normal, area and centroid.
struct Faces {
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> tri, across;
  std::vector<Vec3> normal, centroid;
  std::vector<double> area;
  double total_area = 0;
};

Faces faces_of(const SurfaceMesh& m);

// The corner (0, 1 or 2) of triangle t at vertex v, which it has.
inline int corner_of(const std::array<std::uint32_t, 3>& t, std::uint32_t v) { return t[0] == v ? 0 : t[1] == v ? 1 : 2; }

// A chart's disc: the region's faces (triangle k is region face k) on
// disc vertices, each a mesh vertex (mesh_vertex); a region that is a disc
// on the surface has one disc vertex per mesh vertex, one opened along a
// cut inside it has two or more along that cut (its slits).
struct ChartDisc {
  Disc disc;
  std::vector<std::uint32_t> mesh_vertex;
  double slit_length = 0;  // 3D length of the cut opened inside the region
  bool opened = false;
};

// The region as a disc of its own vertices, when it is one (disc_problem).
std::optional<ChartDisc> embedded_disc(const Faces& f, const std::vector<std::uint32_t>& region,
                                       const std::vector<std::uint32_t>& input_vertex);

// A region that is not a disc on the surface (several boundary loops,
// handles, or faces meeting at a vertex only), opened into one the way the
// whole surface is: its own surface (a vertex per fan of region faces
// round it, so a pinch becomes two vertices), short_loops_cut on it (the
// boundary loops joined by shortest paths, each handle cut by a short
// loop: proofs/cut_is_a_disc.md), open_along_cut.
// genus_only_zero: nothing (nullopt) for a region with handles.
std::optional<ChartDisc> opened_disc(const Faces& f, const std::vector<std::uint32_t>& region,
                                     const std::vector<std::uint32_t>& input_vertex, bool genus_only_zero);

// The 3D length of the region's own edges that the disc has opened (its
// two faces on different disc vertices): the chart's slits, each once.
// triangles: the disc's, triangle k on region face k in its corner order.
double slit_length(const Faces& f, const std::vector<std::uint32_t>& region,
                   const std::vector<std::array<std::uint32_t, 3>>& triangles);

// One chart's certified drawing: Tutte onto a circle, then the optimizer
// with a free boundary, each iterate judged by certify_drawing without a
// placement (faces positive, boundary simple and counter-clockwise).
struct ChartDrawing {
  bool certified = false;
  std::vector<std::array<double, 2>> uv;
  double l2 = INFINITY, linf = INFINITY;
  int iterations = 0;
};

ChartDrawing draw_chart(const Disc& disc);

// Whether no two edges of the drawing's boundary come within 1e-5 of its
// box diagonal of each other, in doubles, but where the boundary between
// them is itself that short (the surface's own small detail). Every
// drawing of a chart is judged by it too, after the certificate: a free
// boundary that the optimizer presses against itself, each step held back
// only by the certificate's simplicity, came within 1.4e-8 of itself on a
// chart of refined_elephant.off, closer than the float32 rounding of the
// packed atlas, which then overlapped. A margin, not a proof: the
// certificate decides simplicity exactly, the atlas's float32 check the
// rest.
bool boundary_clear(const Disc& disc, const std::vector<std::array<double, 2>>& uv);

// Tutte's drawing onto the circle alone (uniform weights, no optimizer): a
// round drawing whatever the surface's shape, for a chart of (almost) no
// surface area, whose optimized drawing follows its slivers.
ChartDrawing round_chart(const Disc& disc);

// The same optimizer from a drawing of the disc it is given (scaled to the
// circle's area first): certified false when that start does not certify.
ChartDrawing redraw_chart(const Disc& disc, std::vector<std::array<double, 2>> start);

double area_of(const Faces& f, const std::vector<std::uint32_t>& faces);

}  // namespace cutfold::detail
