// Metamorphosis (§5): two objects mapped to the unit square, their exact
// overlay and common refinement (modified-A and modified-B, one
// connectivity), and frames interpolating between them: positions
// linearly, vertex normals either linearly or in the local frames of §5.2.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "cutfold/io/output_set.hpp"
#include "cutfold/morph/composed_map.hpp"
#include "cutfold/morph/consistent_cuts.hpp"
#include "cutfold/morph/correspondence.hpp"
#include "cutfold/morph/landmarks.hpp"
#include "cutfold/overlay/overlay.hpp"
#include "cutfold/pipeline.hpp"

namespace cutfold {

enum class NormalInterpolation { Frames, Linear };

// How the two discs' boundaries are glued. Consistent: both surfaces cut
// along chains through the same landmarks and placed so that their
// boundary identifications agree, so the correspondence is a homeomorphism
// of the closed surfaces and every frame a closed surface
// (proofs/seamless_correspondence.md); closed genus-0 surfaces only: other
// pairs are mapped as Independent and the report says why. Independent:
// §5 as the paper has it, each surface cut on its own (continuous and
// bijective away from the seams).
enum class SeamMode { Consistent, Independent };

// What moves B before interpolating. Auto: Landmarks when the morph has
// 2 landmark pairs or more (given, or the automatic set of a consistent
// morph), else None.
// Landmarks: the similarity that best fits B's landmarks onto A's
// (Umeyama; with 2 pairs the bounding boxes' centres are a third). Box:
// B's bounding box onto A's centre and diagonal. None: B
// as it is. The correspondence, which is of the maps, is the same either
// way; the last frame is B up to the similarity (in the report).
enum class Alignment { Auto, Landmarks, Box, None };
const char* alignment_name(Alignment a);

struct MorphOptions {
  int frames = 10;                                        // at least 2: frame 0 is A, the last is B
  NormalInterpolation normals = NormalInterpolation::Frames;
  UnfoldOptions unfold;                                   // both maps
  int picture_size = 240;                                 // pixels per frame in the strip
  bool viewer = false;                                    // also NAME.html, the viewer page (docs/viewer.md)
  SeamMode seams = SeamMode::Consistent;                  // seamless where the surfaces allow it
  // Pairs of vertices (as the files number them) the correspondence sends
  // onto each other: with consistent seams, none (the automatic set:
  // automatic_landmarks) or at least 2; with independent seams they only
  // align. `path` and `lines` name the file in errors when read from one.
  LandmarkFile landmarks;
  Alignment align = Alignment::Auto;
  // Consistent seams: pairs the augmentation may add where both cuts leave
  // an extremity uncut (each found on one surface, its partner through the
  // other's drawing); max_added 0 keeps exactly the given landmarks.
  ConsistentCutOptions consistent;
  // Bounds checked before the overlay (Unsupported, naming the estimate):
  // a map drawn in big floats beyond max_overlay_bits (the exact overlay's
  // cost grows with the coordinates' length: a uniform Tutte drawing of a
  // vertex of valence 5000 needs 8192 bits), and a common refinement
  // estimated (from the crossings of the two drawings' edges, counted in
  // doubles) above max_refinement_growth times the two maps' faces plus
  // 100000 triangles (every frame has the refinement's size). 0: no bound.
  std::size_t max_overlay_bits = 1024;
  double max_refinement_growth = 20;
  // Seamless morphs: B's drawing optimized against A's metric, lowering the
  // composed map's distortion (morph/composed_map.hpp); rounds 0: off.
  ComposedOptions composed;
  // The middle frame's self-intersecting face pairs are counted (CGAL) for
  // the report when its closed mesh has at most this many triangles (0:
  // never); information only.
  std::size_t self_intersections_up_to = 400000;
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

struct MorphResult {
  UnfoldResult a, b;
  ComposedOptimization composed_optimization{};  // B's drawing against A's metric (seamless morphs)
  Overlay overlay{};
  CommonRefinement refinement{};
  std::vector<MorphFrame> frames{};
  std::string json{};
  std::vector<std::string> frame_paths{};
  std::string strip_path{}, json_path{}, correspondence_path{}, glb_path{};
  std::string viewer_path{};  // NAME.html, with MorphOptions::viewer
  CorrespondenceVerdict correspondence{};  // verify_correspondence on what NAME.correspondence holds
  // What NAME.correspondence holds, but for its vertices, which are the
  // refinement's (write it with them put back: Correspondence::vertices).
  Correspondence correspondence_file{};
  std::vector<std::array<double, 3>> normals_a{}, normals_b{};  // surface_normals_at per refinement vertex
  // The bounding boxes of A and B (B's before any alignment): diagonals, centres.
  double diagonal_a = 0, diagonal_b = 0;
  std::array<double, 3> box_b{}, box_a{};  // c_B, c_A
  // What moved B: refinement.on_b (and `closed`'s, and the frames) is B's
  // point p moved to alignment.apply(p).
  Alignment aligned_by = Alignment::None;
  Similarity alignment{};
  // Seams: whether the correspondence is seamless, and why not when it is not.
  bool seamless = false;
  std::string seamed_because{};
  // The landmarks as mesh vertices of A and B, in chain order (consistent)
  // or as given; `automatic` when cutfold chose them.
  std::vector<std::array<std::uint32_t, 2>> landmarks{};
  bool automatic_landmarks = false;
  std::vector<char> added_landmarks{};           // per landmark: 1 if the consistent augmentation added it
  std::vector<ConsistentRound> augmentation{};   // its rounds
  std::string rescue{};                          // whether the rescue augmentation ran, and what it did
  std::vector<SeamInterval> seams{};             // seamless: per tree edge, its two walks along the square's boundary
  // The refinement as the frames use it: with seamless seams its twin
  // vertices on the square's boundary welded into one (a closed surface);
  // else the refinement itself. `closed_vertex` maps each refinement vertex
  // to its vertex here; triangles keep the refinement's order.
  CommonRefinement closed{};
  std::vector<std::uint32_t> closed_vertex{};
  std::size_t open_edges = 0;  // edges of `closed` with one triangle (0 when seamless)
  // The composed map A -> B on the refinement, B scaled to A's area:
  // Sander's L2 stretch and the symmetric Dirichlet energy (4 for an
  // isometry), both over A's area; the landmarks' largest distance on B
  // from their partners' images, over B's diagonal.
  double composed_l2 = 0, composed_dirichlet = 0, landmark_error = 0;
  // The middle frame's self-intersecting face pairs (-1: not counted:
  // seamed, or above MorphOptions::self_intersections_up_to triangles).
  std::int64_t middle_self_intersections = -1;
  bool self_intersections_capped = false;
  double self_intersections_ms = 0;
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
// `progress` line of the two maps is prefixed "A: " or "B: " and the calls are
// serialized).
MorphResult make_morph(const ConnectedMesh& a, const ConnectedMesh& b, const MorphOptions& options = {},
                    const std::string& name = "A-B", const Progress& progress = {});

// make_morph, then writes in out_dir (together or not at all; the
// pictures, the frame OBJs and the glb while the correspondence is checked
// on the second thread, each frame made, written and dropped in turn, so
// the returned run's `frames` is empty): NAME.frame-K.obj for every frame (v,
// vn, f v//vn; K from 0), NAME.frames.png (the frames rendered side by
// side from one camera, the square's checkerboard on every frame so the
// correspondence shows) and NAME.morph.json (both maps' verdicts, the
// overlay's counts, bits and times). Throws NotCertified when a map is not
// certified, Unsupported for fewer than 2 or more than 200 frames.
MorphResult morph(const ConnectedMesh& a, const ConnectedMesh& b, const std::string& name, const std::string& out_dir,
               const MorphOptions& options = {}, const Progress& progress = {});

}  // namespace cutfold
