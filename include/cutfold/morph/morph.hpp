// Metamorphosis (§5): two objects mapped to the unit square, their exact
// overlay and common refinement (modified-A and modified-B, one
// connectivity), and frames interpolating between them: positions
// linearly, vertex normals either linearly or in the local frames of §5.2.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cutfold/io/output_set.hpp"
#include "cutfold/morph/correspondence.hpp"
#include "cutfold/overlay/overlay.hpp"
#include "cutfold/pipeline.hpp"

namespace cutfold {

enum class NormalInterpolation { Frames, Linear };

struct MorphOptions {
  int frames = 10;                                        // at least 2: frame 0 is A, the last is B
  NormalInterpolation normals = NormalInterpolation::Frames;
  UnfoldOptions unfold;                                   // both maps
  int picture_size = 240;                                 // pixels per frame in the strip
  // Frames from A to B moved and scaled uniformly (s > 0) so that B's
  // bounding box has A's centre and diagonal: objects modelled at different
  // scales then morph in shape rather than shrink. The last frame is then B
  // up to that similarity (stated in the report); the correspondence, which
  // is of the maps, is the same either way.
  bool fit_b = false;
  // 2: the maps drawn at once, the check beside the frames and pictures, the
  // files on two threads (faster; both working sets at once, ~15% more
  // peak memory); 1: all in turn.
  int threads = 2;
  OutputSetOptions output;
};

// One frame: positions and unit vertex normals over the refinement's
// triangles (shared by every frame).
struct MorphFrame {
  std::vector<std::array<double, 3>> points, normals;
};

// Vertex normals of modified-A (or B) as the surface's own smooth normals:
// per original vertex the area-weighted normal of its faces, interpolated
// at each refinement vertex by its barycentric coordinates, normalized.
std::vector<std::array<double, 3>> surface_normals_at(const Disc& disc, const std::vector<std::uint32_t>& face,
                                                      const std::vector<std::array<double, 3>>& bary);

// The frames at t = k / (frames - 1). Frames (§5.2): each vertex normal is
// written in the basis (e, n x e, n) at its vertex, n the average of the
// normals of the refinement triangles around it, e the first edge of the
// vertex made orthogonal to n; the coordinates are interpolated linearly,
// the basis rebuilt from the frame's positions, and the normal taken back
// to world space. Where n vanishes or e is parallel to n (a degenerate
// fan), the normal is interpolated linearly instead (proofs/morph.md).
std::vector<MorphFrame> morph_frames(const CommonRefinement& r, const std::vector<std::array<double, 3>>& normals_a,
                                     const std::vector<std::array<double, 3>>& normals_b, int frames,
                                     NormalInterpolation how);

struct MorphRun {
  UnfoldResult a, b;
  Overlay overlay{};
  CommonRefinement refinement{};
  std::vector<MorphFrame> frames{};
  std::string json{};
  std::vector<std::string> frame_paths{};
  std::string strip_path{}, json_path{}, correspondence_path{}, glb_path{};
  CorrespondenceVerdict correspondence{};  // verify_correspondence on what NAME.correspondence holds
  // What NAME.correspondence holds, but for its vertices, which are the
  // refinement's (write it with them put back: Correspondence::vertices).
  Correspondence correspondence_file{};
  std::vector<std::array<double, 3>> normals_a{}, normals_b{};  // surface_normals_at per refinement vertex
  // The bounding boxes of A and B (B's before any fit): diagonals, centres.
  double diagonal_a = 0, diagonal_b = 0;
  std::array<double, 3> fit_from{}, fit_to{};  // c_B, c_A
  // With fit_b: refinement.on_b is B's point moved by q = fit_scale (p - c_B) + c_A.
  double fit_scale = 1;
};

// The files a morph run for NAME (A-B) owns: frames 0 .. 199 (the most a
// run writes, so an earlier run's extra frames are removed), the strip and
// the report.
std::vector<std::string> morph_files(const std::string& name);

// Maps both objects, overlays them, refines, interpolates, builds the
// correspondence and checks it with verify_correspondence, writing nothing:
// what morph() writes, in memory (`json` is NAME.morph.json's text but for
// the writing times; `name` only names the pair in messages). Throws as
// morph() does. Runs on two threads (options.threads): B is mapped while A
// is, and the correspondence is checked while the frames are interpolated (each
// options.unfold.progress line is prefixed "A: " or "B: " and the calls are
// serialized).
MorphRun make_morph(const ConnectedMesh& a, const ConnectedMesh& b, const MorphOptions& options = {},
                    const std::string& name = "A-B");

// make_morph, then writes (the frame OBJs, the correspondence and the glb on
// a second thread while the pictures render) in
// out_dir (together or not at all): NAME.frame-K.obj for every frame (v,
// vn, f v//vn; K from 0), NAME.frames.png (the frames rendered side by
// side from one camera, the square's checkerboard on every frame so the
// correspondence shows) and NAME.morph.json (both maps' verdicts, the
// overlay's counts, bits and times). Throws NotCertified when a map is not
// certified, Unsupported for fewer than 2 or more than 200 frames.
MorphRun morph(const ConnectedMesh& a, const ConnectedMesh& b, const std::string& name, const std::string& out_dir,
               const MorphOptions& options = {});

}  // namespace cutfold
