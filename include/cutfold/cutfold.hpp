// cutfold's public header: a triangulated surface given as arrays (or read
// from a file) mapped onto the unit square with its exact certificate, the
// files `cutfold texture` writes, and the exact verdict on any tool's uv
// map. It includes no CGAL, Eigen or Boost header (GMP's gmpxx.h, for exact
// uv coordinates, is the one library header; docs/header_cost.md measures
// what a translation unit that includes it costs), and nothing in it exposes the
// library's surface type: the stage-level API (ConnectedMesh, unfold's full
// UnfoldResult, patch, morph, each stage) is cutfold/stages.hpp, which does.
//
//   #include <cutfold/cutfold.hpp>
//   cutfold::MeshArrays mesh = cutfold::load_mesh("elk.off");
//   cutfold::Map m = cutfold::map_to_square(mesh);      // m.uv, m.fuv, m.certificate.bijective
//
// Link `cutfold::cutfold` (find_package(cutfold 0.2 REQUIRED)). Every
// failure is a cutfold::Error (error.hpp) of one ErrorKind; an option name
// that is not one of the command's is a std::invalid_argument.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "cutfold/certify/certify.hpp"
#include "cutfold/certify/uv_map.hpp"
#include "cutfold/error.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/quality/quality.hpp"

namespace cutfold {

// A surface as arrays: vertex positions and triangles (0-based vertex
// indices, counter-clockwise in the surface's orientation).
struct MeshArrays {
  std::vector<std::array<double, 3>> V;
  std::vector<std::array<std::int64_t, 3>> F;
};

// Reads OFF, OBJ, PLY or STL and validates it as `cutfold texture` does
// (typed errors naming the file, the line, the face or the vertex).
// Polygons are split into triangles, faces re-oriented to agree, STL
// corners welded; points no face uses are dropped, so V holds the used
// points in the file's order. Cost: O(F log F).
MeshArrays load_mesh(const std::string& path);

// How the map is made: the names of the command's --drawing, --boundary,
// --cut and --weights (docs/cli.md; drawing_methods() and the name tables
// of cutfold/stages.hpp list them). Empty weights: the method's own (the
// paper's uniform weights for "tutte").
struct MapOptions {
  std::string drawing = "optimized";
  std::string boundary = "square";
  std::string cut = "short-loops";
  std::string weights;
};

// A certified map of a surface onto the unit square, as arrays. Only a map
// whose exact certificate says bijective is ever returned.
struct Map {
  std::vector<std::array<double, 2>> uv;          // the written doubles, one row per disc vertex
  // Each face's rows of uv, counter-clockwise. When on_input_mesh, row k is
  // the input F's face k, corner for corner (vertex_of_uv[fuv[k][j]] ==
  // F[k][j]), so certify_uv_map(uv_map_from_arrays(V, F, uv, fuv)) judges it.
  std::vector<std::array<std::int64_t, 3>> fuv;
  std::vector<std::int64_t> input_face;           // per face: the row of F it lies in
  std::vector<std::int64_t> vertex_of_uv;         // per uv row: the row of V under it, -1 for a point cutfold added
  std::vector<std::array<double, 3>> points;      // every surface point (V's rows, then added ones)
  std::vector<std::int64_t> point_of_uv;          // per uv row: its row of points
  bool on_input_mesh = false;                     // no chord was split: the map is on (V, F) itself
  bool needs_exact_side_file = false;             // only exact coordinates certify; uv are their nearest doubles
  Certificate certificate;                        // exact, on uv's own numbers (or the exact ones)
  bool float32_bijective = false;                 // uv rounded to float32 certify too
  QualityReport quality;                          // L2 and L-infinity stretch, starved faces, ...
  std::string certificate_json;                   // what NAME.certificate.json holds
  std::map<std::string, std::string> files;       // write_texture: the paths written, by kind
};

// Maps the surface (V, F) onto the unit square and certifies it, as
// `cutfold texture` does, writing nothing. `name` plays the file's part in
// error messages. Throws the array errors (NonFinite, BadIndex,
// DegenerateFace, NotManifold, NonOrientable, NotConnected, Empty),
// NotCertified when no certified map was reached (none is returned), and
// std::invalid_argument for an option name the command does not know.
Map map_to_square(const MeshArrays& mesh, const MapOptions& options = {}, const std::string& name = "arrays");

// What write_texture writes besides the map's options.
struct TextureFiles {
  MapOptions map;
  std::string name = "mesh";   // the files' stem: NAME.obj, NAME.certificate.json, ...
  std::string image;           // a PNG to map; empty: the checkerboard
  int picture_size = 600;      // pixels per view in NAME.png (64 .. 4096)
};

// Maps (V, F) as map_to_square does and writes into out_dir (created) what
// `cutfold texture` writes: NAME.obj, its MTL and texture, the certificate,
// the pictures, NAME.glb when the float32 uv certify, the exact side file or
// the faces file when needed; all together or nothing. The Map's `files`
// names them by kind ("obj", "mtl", "texture", "certificate", "picture",
// "drawing_picture", "glb", "exact_uv", "faces"). Throws as map_to_square,
// and Io for an unwritable folder or a target that is an input.
Map write_texture(const MeshArrays& mesh, const std::string& out_dir, const TextureFiles& files = {});

// Any tool's uv map from arrays, for certify_uv_map (certify/uv_map.hpp):
// V positions, F triangles on V, UV texture coordinates, FUV the same
// triangles on UV (F.size() == FUV.size()). Throws NonFinite, BadIndex
// (naming the face), Empty when there are no faces (as read_uv_map for a
// file without f lines), or Unsupported when F and FUV differ in length.
// Cost: O(F).
UvMap uv_map_from_arrays(const std::vector<std::array<double, 3>>& V, const std::vector<std::array<std::int64_t, 3>>& F,
                         const std::vector<std::array<double, 2>>& UV,
                         const std::vector<std::array<std::int64_t, 3>>& FUV, const std::string& name = "arrays");

// The library's version, as find_package sees it ("0.2.0").
const char* version();

}  // namespace cutfold
