// Writers for textured meshes.
#pragma once

#include <gmpxx.h>

#include <cstdio>
#include <ostream>
#include <string>
#include <string_view>

#include "cutfold/cut/disc.hpp"
#include "cutfold/core/drawing.hpp"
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

// Text written to a file as it is made, in blocks of about a megabyte (so
// a large file is never held whole). Numbers are appended without
// temporaries. Throws IoError naming the path when it cannot be opened or
// written; close() reports a failed final write, the destructor closes
// silently (an unfinished file is the caller's output set's to discard).
class TextWriter {
 public:
  explicit TextWriter(const std::string& path);
  TextWriter() = default;  // to memory: str() holds everything
  ~TextWriter();
  const std::string& str() const { return buf_; }
  TextWriter(const TextWriter&) = delete;
  TextWriter& operator=(const TextWriter&) = delete;
  TextWriter& text(std::string_view s);
  TextWriter& real(double x);              // format_double's digits
  TextWriter& integer(std::uint64_t x);
  TextWriter& rational(const mpq_class& x);  // "n" or "n/d"
  TextWriter& put(char c) {
    buf_ += c;
    return *this;
  }
  void close();

 private:
  void spill(bool all);
  std::string path_, buf_;
  std::FILE* f_ = nullptr;
};

}  // namespace cutfold
