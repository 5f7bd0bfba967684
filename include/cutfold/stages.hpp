// cutfold stage by stage: the surface type (ConnectedMesh, built on CGAL's
// Surface_mesh), unfold and its full UnfoldResult (the cut, the disc, the
// drawing stage's ladder and stats, every certificate), texture, patch and
// morph, and the bridges between them and the arrays of cutfold.hpp. It
// includes CGAL (a translation unit that includes it takes several seconds
// to compile); a program that needs only maps as arrays includes
// cutfold/cutfold.hpp instead.
//
//   #include <cutfold/stages.hpp>
//   cutfold::ConnectedMesh m = cutfold::mesh_from_arrays(V, F);
//   cutfold::UnfoldResult r = cutfold::unfold(m);          // r.certificate.bijective
//
// Link `cutfold::cutfold`, as for cutfold.hpp.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/certify/gutter.hpp"
#include "cutfold/cutfold.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/morph/morph.hpp"
#include "cutfold/patch/patch.hpp"
#include "cutfold/pipeline.hpp"
#include "cutfold/texture/texture.hpp"
#include "cutfold/topology/topology.hpp"

namespace cutfold {

// A connected triangulated surface from arrays: V vertex positions, F
// triangles as 0-based vertex indices. Validated as the readers validate a
// file, with the same typed errors naming the vertex or face (`name` plays
// the file's part in messages): NonFinite (a coordinate), BadIndex (an index
// outside V), DegenerateFace, NotManifold, NonOrientable, NotConnected,
// Empty. Faces are re-oriented to agree, as for files. Cost: O(F log F).
ConnectedMesh mesh_from_arrays(const std::vector<std::array<double, 3>>& V,
                               const std::vector<std::array<std::int64_t, 3>>& F, const std::string& name = "arrays");

// A surface as arrays, in the surface's own vertex order
// (Surface::input_vertex() maps it to the file's; points no face uses are
// not in it). Cost: O(F).
MeshArrays mesh_arrays(const Surface& surface);

// MapOptions' names read into the pipeline's options (std::invalid_argument,
// listing the choices, for a name not in the tables).
UnfoldOptions unfold_options(const MapOptions& options);

// A certified result as cutfold.hpp's Map (its `files` empty), with the
// certificate's text. Cost: O(F).
Map map_of(const ConnectedMesh& mesh, const UnfoldResult& result, std::string certificate_json);

}  // namespace cutfold
