// The texture application (§3): a certified map of a closed surface onto the
// unit square, written as a textured OBJ with its certificate and a picture.
#pragma once

#include <optional>
#include <string>

#include "cutfold/atlas/atlas.hpp"
#include "cutfold/certify/uv_map.hpp"
#include "cutfold/core/progress.hpp"
#include "cutfold/io/output_set.hpp"
#include "cutfold/pipeline.hpp"
#include "cutfold/texture/projection.hpp"

namespace cutfold {

struct TextureOptions {
  UnfoldOptions unfold;     // boundary shape, weights, cut steps
  std::string image_path;   // PNG to map; empty: default_texture()
  int picture_size = 600;   // pixels per view in NAME.png
  OutputSetOptions output;    // extra inputs to protect, and the test hook; the mesh and image are always protected
  bool viewer = false;        // also NAME.html, the viewer page (docs/viewer.md)
};

// What a texture_by_projection run found and wrote: certify_uv_map's
// verdict on the written map, its quality, and how much of the uv area is
// drawn more than once.
struct ProjectionResult {
  Projection projection = Projection::Planar;
  UvMap map;
  UvMapVerdict verdict;
  QualityReport quality;
  // Of the uv area (counted with multiplicity), the share lying over other
  // faces: sum over pixels of (faces covering it - 1) over sum of faces
  // covering it, at pixel centres of a reuse_raster^2 raster of the uv
  // bounding box. 0 for an injective map (up to edges through centres).
  double reused_share = 0;
  int reuse_raster = 1024;
  std::string certificate_json{};
  std::string obj_path{}, mtl_path{}, texture_path{}, picture_path{}, drawing_picture_path{}, viewer_path{},
      certificate_path{};
};

struct TextureResult {
  UnfoldResult result;
  std::string certificate_json{};  // what NAME.certificate.json holds
  double write_ms = 0;
  std::string obj_path{}, mtl_path{}, texture_path{}, certificate_path{}, picture_path{};
  std::string drawing_picture_path{};  // NAME.drawing.png (and NAME.drawing.svg beside it)
  std::string exact_uv_path{};  // empty unless the map needed big floats
  std::string glb_path{};       // NAME.glb: the map as glTF (empty when the float32 uv did not certify)
  std::string faces_path{};     // NAME.faces.txt: empty unless chords were split (the input polygon of each face)
  std::string viewer_path{};    // NAME.html, with TextureOptions::viewer
};

// Unfolds `mesh` and writes, in out_dir: NAME.obj (v, vt, f v/vt; every
// number the shortest decimal that reads back as the certified double),
// M.mtl, M_texture.png (M = material_file_stem(NAME)), NAME.certificate.json, NAME.png (front and
// back views) and NAME.drawing.png and .svg (the planar drawing in the
// square, faces coloured by area ratio on a log scale, boundary and corners). When the certified drawing is big-float (the precision
// ladder climbed), the OBJ gets the nearest doubles, the certificate says
// whether those certify too, and NAME.exact-uv.txt holds the exact
// coordinates (format in docs/cli.md). When chords were split (no corners
// could leave them alone), NAME.faces.txt gives each OBJ face's input
// polygon (input_faces). The written vt text is parsed back and compared bit for bit
// with the certified doubles before anything is moved into place.
// If the certificate is not bijective, only NAME.certificate.json is
// written, and NotCertified is thrown: no uncertified map leaves.
// The run owns every file texture_files(name) lists in out_dir: they appear
// together, and files of an earlier run for NAME that this run does not
// write (a side file, or the map of a run now not certified) are removed
// (OutputSet). Throws IoError before any work when a target is the mesh or
// the image, or is a folder; IoError on write failures, leaving the folder
// as it was.
// `context`: the progress lines, and the load time the certificate reports.
TextureResult texture(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                   const TextureOptions& options = {}, const RunContext& context = {});

// texture --projection: a baseline of the paper's Figure 1 instead of
// cutfold's map (projection.hpp), written whatever its verdict: NAME.obj,
// the MTL and texture, NAME.png, NAME.drawing.png (the uv layout, faults
// marked as certify --picture marks them), NAME.html with options.viewer,
// and NAME.certificate.json (the verdict as certify --json gives it, the
// quality, the reused share). The folder is owned as texture() owns it.
// Nothing is thrown for a map that folds: the certificate says so.
// Cost: O(F log F + k) for k face pairs at fault, plus the pictures.
ProjectionResult texture_by_projection(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                                       Projection projection, const TextureOptions& options = {});

// texture --charts: an atlas (make_atlas) instead of one disc.
struct AtlasTextureResult {
  Atlas atlas;
  std::string certificate_json{};
  std::string obj_path{}, mtl_path{}, texture_path{}, picture_path{}, drawing_picture_path{}, viewer_path{},
      certificate_path{};
  std::string glb_path{};  // NAME.glb: empty unless the written uv are float32 values (Atlas::float32_written)
};

// Makes the atlas and writes, in out_dir, what texture() writes for one
// disc: NAME.obj (v the mesh's vertices, vt every chart's, each number the
// shortest decimal that reads back as the certified double, checked),
// the MTL and texture, NAME.png, NAME.drawing.png (the layout in the
// square, each chart its colour), NAME.glb (when the written uv are float32
// values, certified as such), NAME.html with options.viewer, and
// NAME.certificate.json (the exact verdicts on the written doubles: the
// map's injectivity, the gutter, both again on float32; per chart its
// stretch, area and seam; the atlas's totals and coverage). When the
// atlas does not certify (injective with the gutter held), only the
// certificate is written and NotCertified is thrown. The folder is owned
// as texture() owns it. Cost: make_atlas's, plus the pictures.
AtlasTextureResult texture_atlas(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                                 const AtlasOptions& atlas, const TextureOptions& options = {},
                                 const RunContext& context = {});

// What NAME.certificate.json holds for this map (texture writes it; the
// Python module returns it as a dict), without writing anything. Cost: O(F).
std::string certificate_text(const ConnectedMesh& mesh, const UnfoldResult& result, const TextureOptions& options = {});

// A quality report as the certificate's "quality" object (JSON text; an
// infinite measure is null). Cost: O(1).
std::string quality_text(const QualityReport& quality);

// The file names a texture run for NAME owns in its folder.
std::vector<std::string> texture_files(const std::string& name);

// NAME as the material files' names (NAME.mtl, NAME_texture.png, which
// the OBJ's mtllib and the MTL's map_Kd name): every byte that is ASCII
// whitespace, a control character or '#' replaced by '_', since OBJ and
// MTL readers split those lines at whitespace and end them at '#'
// (tinyobjloader, for one, then looks for one file per word). Unchanged
// for a NAME without them.
std::string material_file_stem(const std::string& name);

}  // namespace cutfold
