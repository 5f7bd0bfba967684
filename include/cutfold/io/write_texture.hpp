// Writers for textured meshes, and all-or-nothing output.
#pragma once

#include <ostream>
#include <string>
#include <vector>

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

// Files written under temporary names and renamed into place only by
// commit(); destroyed without commit, it removes them: a failed run leaves
// no half-written output. Throws IoError on any write failure.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::string dir);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;
  // The temporary path to write `name` (a file name inside dir) to.
  std::string stage(const std::string& name);
  void commit();
  const std::string& dir() const { return dir_; }

 private:
  std::string dir_;
  std::vector<std::pair<std::string, std::string>> files_;  // temp, final
  bool committed_ = false;
};

}  // namespace cutfold
