// cutfold's one public header: everything a program needs to map a closed
// (or bounded) triangulated surface to the unit square with a certificate,
// check any tool's uv map, and patchify or morph, from files or from arrays.
//
//   #include <cutfold/cutfold.hpp>
//   cutfold::ConnectedMesh m = cutfold::mesh_from_arrays(V, F);
//   cutfold::UnfoldResult r = cutfold::unfold(m);          // r.certificate.bijective
//
// Link `cutfold::cutfold` (find_package(cutfold 0.2 REQUIRED)). Every
// failure is a cutfold::Error (error.hpp) of one ErrorKind.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/error.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/morph/morph.hpp"
#include "cutfold/patch/patch.hpp"
#include "cutfold/pipeline.hpp"
#include "cutfold/quality/quality.hpp"
#include "cutfold/texture/texture.hpp"
#include "cutfold/topology/topology.hpp"

namespace cutfold {

// A connected triangulated surface from arrays: V vertex positions, F
// triangles as 0-based vertex indices. Validated as the readers validate a
// file, with the same typed errors naming the vertex or face (`name` plays
// the file's part in messages): NonFinite (a coordinate), BadIndex (an index
// outside V), DegenerateFace, NotManifold, NonOrientable, NotConnected,
// EmptyMesh. Faces are re-oriented to agree, as for files. Cost: O(F log F).
ConnectedMesh mesh_from_arrays(const std::vector<std::array<double, 3>>& V,
                               const std::vector<std::array<std::int64_t, 3>>& F, const std::string& name = "arrays");

// Any tool's uv map from arrays, for certify_uv_map: V positions, F
// triangles on V, UV texture coordinates, FUV the same triangles on UV
// (F.size() == FUV.size()). Throws NonFinite, BadIndex (naming the face),
// EmptyMesh when there are no faces (as read_uv_map for a file without f
// lines), or Unsupported when F and FUV differ in length. Cost: O(F).
UvMap uv_map_from_arrays(const std::vector<std::array<double, 3>>& V, const std::vector<std::array<std::int64_t, 3>>& F,
                         const std::vector<std::array<double, 2>>& UV,
                         const std::vector<std::array<std::int64_t, 3>>& FUV, const std::string& name = "arrays");

// A surface as arrays: its vertex positions and its triangles (0-based,
// counter-clockwise in its orientation), in the surface's own vertex order
// (Surface::input_vertex() maps it to the file's; points no face uses are
// not in it). Cost: O(F).
struct MeshArrays {
  std::vector<std::array<double, 3>> V;
  std::vector<std::array<std::int64_t, 3>> F;
};
MeshArrays mesh_arrays(const Surface& surface);

// The library's version, as find_package sees it ("0.2.0").
const char* version();

}  // namespace cutfold
