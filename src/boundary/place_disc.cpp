#include "cutfold/boundary/place_disc.hpp"

#include <chrono>

#include "cutfold/boundary/corners.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/cut/open_along_cut.hpp"

namespace cutfold {
namespace {
double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PlacedDisc place_disc(const ConnectedMesh& mesh, const CutGraph& cut, BoundaryShape shape, bool corners_for_chords,
                      bool drawing_keeps_chords, const DiscPlacer* placer) {
  auto t = std::chrono::steady_clock::now();
  Disc opened = open_along_cut(mesh, cut);
  const double open_ms = ms_since(t);
  t = std::chrono::steady_clock::now();
  // Corners instead of splits (proofs/chord_free_disc.md): when four
  // corners put the ends of every chord on different sides, the disc keeps
  // its chords and the map sits on the input mesh.
  std::vector<std::array<std::size_t, 2>> chords = boundary_chords(opened);
  std::string note;
  if (!chords.empty() && !placer && shape == BoundaryShape::Square && corners_for_chords && drawing_keeps_chords) {
    if (const auto corners = corners_avoiding_chords(opened, chords)) {
      const double split_ms = ms_since(t);
      t = std::chrono::steady_clock::now();
      BoundaryPlacement placement = place_boundary(opened, shape, &*corners);
      return PlacedDisc{std::move(opened), 0, std::move(placement), chords.size(), "", open_ms, split_ms, ms_since(t)};
    }
    const CornersNeeded need = corners_needed(opened.boundary().size(), chords);
    note = "the " + std::to_string(chords.size()) + " chords need " + (need.exact ? "" : "about ") +
           std::to_string(need.count) + " corners of the square to keep each off a side, not four (" +
           std::to_string(need.ears) +
           " of them cut off one triangle, an ear, whose apex must be a corner: where two cut paths meet across "
           "one triangle, or at the surface's own boundary)";
  } else if (!chords.empty()) {
    note = placer                           ? "the boundary is placed by the caller (consistent cuts)"
           : shape != BoundaryShape::Square ? "the circle has no corners to choose"
           : !corners_for_chords            ? "asked for (the paper's Figure 7)"
                                            : "the drawing method needs a disc without chords";
  }
  ChordSplitResult split = split_chords(opened);
  const double split_ms = ms_since(t);
  t = std::chrono::steady_clock::now();
  BoundaryPlacement placement = placer ? (*placer)(split.disc) : place_boundary(split.disc, shape);
  return PlacedDisc{std::move(split.disc), split.chords_split, std::move(placement), chords.size(), note,
                    open_ms,                split_ms,           ms_since(t)};
}

}  // namespace cutfold
