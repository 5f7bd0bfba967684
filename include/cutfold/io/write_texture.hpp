// Writers for textured meshes.
#pragma once

#include <ostream>
#include <string>

#include "cutfold/cut/disc.hpp"
#include "cutfold/draw/drawing.hpp"
#include "cutfold/render/render.hpp"

namespace cutfold {

// The shortest decimal that reads back as exactly x (std::to_chars).
std::string format_double(double x);

// The disc as an OBJ-style mesh: positions are the surface points (mesh
// vertices and chord midpoints), uv are the drawing's, one per disc vertex
// (so a seam vertex has one uv per side of the cut).
TexturedMesh textured_mesh(const Disc& disc, const Drawing& drawing);

// "mtllib", "usemtl", v, vt and f v/vt lines; every number with
// format_double, so the file holds exactly the doubles certified.
void write_obj(std::ostream& out, const TexturedMesh& mesh, const std::string& mtl_file,
               const std::string& material, const std::string& header_comment);

// Writes text to path; throws IoError naming the path on failure.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace cutfold
