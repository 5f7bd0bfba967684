// The viewer pages (docs/viewer.md): one self-contained HTML file per
// result, which opens from its folder with no server and no network. The
// page inlines three.js (Debian's libjs-three), its own script and the
// result's data (arrays as base64 little-endian float32 or uint32: a
// picture's numbers, not the certified ones, which stay in the result's
// own files).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "cutfold/render/render.hpp"

namespace cutfold {

// The figures shown beside a view, as label and value.
using ViewerLegend = std::vector<std::pair<std::string, std::string>>;

// texture: the textured model (turned and zoomed with the mouse) beside
// its uv layout over the texture; the face under the pointer highlighted
// in both. `fault_triangles` (faces of `mesh`) are ringed in the layout.
struct TextureView {
  PictureView camera;  // the view the page opens with (picture_view)
  std::string title;
  ViewerLegend legend;
  const TexturedMesh* mesh = nullptr;
  std::string texture_png;  // PNG bytes
  std::vector<std::uint32_t> fault_triangles;
};

// certify: the uv layout, triangles coloured by fault (fault_colours), the
// faults ringed and listed; a click on an entry zooms to its triangles.
struct CertifyView {
  std::string title;
  ViewerLegend legend;
  const std::vector<std::array<double, 2>>* uv = nullptr;
  const std::vector<std::array<std::uint32_t, 3>>* triangles = nullptr;
  std::vector<std::array<std::uint8_t, 3>> colours;  // per triangle
  struct Fault {
    std::string text;
    std::vector<std::uint32_t> triangles;
  };
  std::vector<Fault> faults;
  std::vector<std::uint32_t> fault_triangles;  // ringed
};

// patch: the object, the control net and the patch surface, each toggled,
// and the point where the patch is farthest from the surface.
struct PatchView {
  PictureView camera;  // the view the page opens with (picture_view)
  std::string title;
  ViewerLegend legend;
  const TexturedMesh* object = nullptr;  // positions and position_faces
  const TexturedMesh* patch = nullptr;
  int grid = 0;                                // control points per side
  std::vector<std::array<double, 3>> net;      // grid x grid, row by row
  std::array<double, 3> worst{};
};

// morph: a slider from A (t = 0) to B (t = 1) over the frames' positions
// (A's and B's, linearly, as every frame), their normals at `normal_times`
// in each mode, interpolated between; landmarks as (A's point, B's point).
struct MorphView {
  PictureView camera;  // the view the page opens with (picture_view)
  std::string title;
  ViewerLegend legend;
  const std::vector<std::array<double, 3>>* a = nullptr;
  const std::vector<std::array<double, 3>>* b = nullptr;
  const std::vector<std::array<std::uint32_t, 3>>* triangles = nullptr;
  std::vector<double> normal_times;  // first 0, last 1, increasing
  std::vector<std::pair<std::string, std::vector<std::vector<std::array<double, 3>>>>> normals;  // per mode, per time
  std::string normal_mode;  // the mode shown first
  std::vector<std::array<double, 6>> landmarks;
};

// The page's HTML. Throws Unsupported when three.js is not where
// viewer_library_problem() looks. Cost: O(size of the data).
std::string viewer_page(const TextureView& view);
std::string viewer_page(const CertifyView& view);
std::string viewer_page(const PatchView& view);
std::string viewer_page(const MorphView& view);

// Empty when the pages can be written; else what is missing (three.js's
// files, looked for in the environment's CUTFOLD_THREE_DIR or the folder
// the build was configured with). The commands check it before any work.
std::string viewer_library_problem();

}  // namespace cutfold
