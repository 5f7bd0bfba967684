// A small z-buffer rasterizer for pictures of textured surfaces.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/render/image.hpp"

namespace cutfold {

// A mesh as written to OBJ: positions and uv indexed separately per corner.
struct TexturedMesh {
  std::vector<std::array<double, 3>> positions;
  std::vector<std::array<double, 2>> uv;
  std::vector<std::array<std::uint32_t, 3>> position_faces;
  std::vector<std::array<std::uint32_t, 3>> uv_faces;  // same count and order as position_faces
};

// The pictures' one camera convention (NAME.png's front view) for a point
// set: it looks from centre + from * distance towards the centre, `up` up;
// `from` is the axis of least spread, the axis of most spread horizontal,
// turned half round when that makes the world axis nearest `up` point up.
// The viewer pages open with it. Cost: O(n).
struct PictureView {
  std::array<double, 3> centre{}, from{0, 0, 1}, up{0, 1, 0};
  double radius = 1;  // the largest distance of a point from the centre
};
PictureView picture_view(const std::vector<std::array<double, 3>>& positions);

struct RenderOptions {
  int view_size = 600;  // pixels per view (square)
};

// Two perspective views side by side, front and back, looking along the
// axis of least spread of the vertices (so a flat object shows its face),
// like the paper's Figure 8. Per pixel: depth test, perspective-correct uv
// (u/w, v/w, 1/w interpolated in screen space), bilinear texture lookup,
// two-sided Lambert shading with a head light. Cost: O(F + pixels covered).
Image render_front_back(const TexturedMesh& mesh, const Image& texture, const RenderOptions& options = {});

// Each mesh in its own view, side by side, all from the one camera fitted
// to the first mesh (front view, same light): an object beside surfaces
// that approximate it (the patch picture). With `facing`, the camera looks
// at the first mesh's centre from the side of that point (a moved control
// point shows). Cost: O(sum of F + pixels).
Image render_side_by_side(const std::vector<TexturedMesh>& meshes, const Image& texture,
                          const RenderOptions& options = {}, const std::array<double, 3>* facing = nullptr);

// Frames of one moving mesh side by side: the faces and uv of `shape`, at
// each frame's positions (shaded per pixel by its unit vertex normals,
// interpolated perspective-correctly, when given; else each face flat),
// from one camera fitted to every frame's points. Cost: O(frames x (F +
// pixels)); the frames are not copied.
struct FrameView {
  const std::vector<std::array<double, 3>>* positions = nullptr;
  const std::vector<std::array<double, 3>>* normals = nullptr;
};
Image render_frames(const TexturedMesh& shape, const std::vector<FrameView>& frames, const Image& texture,
                    const RenderOptions& options = {});

// Pictures of equal width one above the other (a grid from rows). Throws
// Unsupported for pictures of different widths.
Image stack_vertically(const std::vector<Image>& rows);

// The uv layout: every face filled with its colour (RGB per face) and
// outlined, scaled to fit a size x size picture (uv bounding box, aspect
// kept, v up). The `marked` faces are drawn last, each with a 9-pixel
// ringed marker at its centroid so that faces smaller than a pixel show.
// Cost: O(F + pixels covered).
Image render_uv_layout(const std::vector<std::array<double, 2>>& uv,
                       const std::vector<std::array<std::uint32_t, 3>>& faces,
                       const std::vector<std::array<std::uint8_t, 3>>& face_colour,
                       const std::vector<std::uint32_t>& marked = {}, int size = 800);

// A planar drawing in the unit square (NAME.drawing.png): faces filled with
// their colour and outlined, the square in grey, the drawing's boundary
// loop (vertex ids, in order) in black, its `corners` as red dots. The
// square fills the picture with a 3% margin, v up. Cost: O(F + pixels).
Image render_drawing(const std::vector<std::array<double, 2>>& uv, const std::vector<std::array<std::uint32_t, 3>>& faces,
                     const std::vector<std::array<std::uint8_t, 3>>& face_colour,
                     const std::vector<std::uint32_t>& boundary, const std::vector<std::uint32_t>& corners,
                     int size = 800);

// Face colours for an area ratio (a face's share of the uv area over its
// share of the surface area) on a log scale: blue below 1, white at 1, red
// above, saturated at 1/1000 and 1000. Cost: O(F).
std::vector<std::array<std::uint8_t, 3>> area_ratio_colours(const std::vector<double>& ratio);

// The same picture as render_drawing, as SVG text (NAME.drawing.svg):
// one polygon per face, the boundary, the corners, `method` in the title;
// coordinates with 9 digits (a picture, not data). Cost: O(F).
std::string drawing_svg(const std::vector<std::array<double, 2>>& uv, const std::vector<std::array<std::uint32_t, 3>>& faces,
                        const std::vector<std::array<std::uint8_t, 3>>& face_colour,
                        const std::vector<std::uint32_t>& boundary, const std::vector<std::uint32_t>& corners,
                        const std::string& method);

}  // namespace cutfold
