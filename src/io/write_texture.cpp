#include "cutfold/io/write_texture.hpp"

#include <charconv>
#include <cstdio>

#include "cutfold/error.hpp"

namespace cutfold {

std::string format_double(double x) {
  char buf[64];
  auto [p, ec] = std::to_chars(buf, buf + sizeof buf, x);
  if (ec != std::errc()) throw InternalError("format_double: to_chars failed");
  return std::string(buf, p);
}

TexturedMesh textured_mesh(const Disc& disc, const Drawing& drawing) {
  const auto& d = disc.data();
  TexturedMesh t;
  t.positions = d.points;
  t.uv = drawing.uv;
  t.position_faces.reserve(d.triangles.size());
  t.uv_faces = d.triangles;
  for (const auto& f : d.triangles)
    t.position_faces.push_back({d.surface_vertex[f[0]], d.surface_vertex[f[1]], d.surface_vertex[f[2]]});
  return t;
}

void write_obj(std::ostream& out, const TexturedMesh& m, const std::string& mtl_file, const std::string& material,
               const std::string& header_comment) {
  std::string s;
  s.reserve(64 * (m.positions.size() + m.uv.size() + m.position_faces.size()));
  for (std::size_t i = 0; i < header_comment.size();) {
    std::size_t e = header_comment.find('\n', i);
    if (e == std::string::npos) e = header_comment.size();
    s += "# " + header_comment.substr(i, e - i) + "\n";
    i = e + 1;
  }
  s += "mtllib " + mtl_file + "\nusemtl " + material + "\n";
  for (const auto& p : m.positions)
    s += "v " + format_double(p[0]) + " " + format_double(p[1]) + " " + format_double(p[2]) + "\n";
  for (const auto& t : m.uv) s += "vt " + format_double(t[0]) + " " + format_double(t[1]) + "\n";
  for (std::size_t f = 0; f < m.position_faces.size(); ++f) {
    s += "f";
    for (int k = 0; k < 3; ++k)
      s += " " + std::to_string(m.position_faces[f][k] + 1) + "/" + std::to_string(m.uv_faces[f][k] + 1);
    s += "\n";
  }
  out << s;
}

void write_text_file(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw IoError(path + ": cannot open for writing", Location{path});
  bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size();
  ok = std::fclose(f) == 0 && ok;
  if (!ok) throw IoError(path + ": write failed", Location{path});
}

TextWriter::TextWriter(const std::string& path) : path_(path) {
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw IoError(path + ": cannot open for writing", Location{path});
  buf_.reserve(1 << 21);
}

TextWriter::~TextWriter() {
  if (f_) std::fclose(f_);
}

void TextWriter::spill(bool all) {
  if (!f_ || (!all && buf_.size() < (1u << 20))) return;
  if (std::fwrite(buf_.data(), 1, buf_.size(), f_) != buf_.size()) {
    std::fclose(f_);
    f_ = nullptr;
    throw IoError(path_ + ": write failed", Location{path_});
  }
  buf_.clear();
}

TextWriter& TextWriter::text(std::string_view s) {
  buf_.append(s);
  spill(false);
  return *this;
}

TextWriter& TextWriter::real(double x) {
  char b[64];
  auto [p, ec] = std::to_chars(b, b + sizeof b, x);
  if (ec != std::errc()) throw InternalError("TextWriter: to_chars failed");
  buf_.append(b, p);
  spill(false);
  return *this;
}

TextWriter& TextWriter::integer(std::uint64_t x) {
  char b[24];
  auto [p, ec] = std::to_chars(b, b + sizeof b, x);
  (void)ec;
  buf_.append(b, p);
  return *this;
}

TextWriter& TextWriter::rational(const mpq_class& x) {
  const std::size_t n = mpz_sizeinbase(x.get_num_mpz_t(), 10) + mpz_sizeinbase(x.get_den_mpz_t(), 10) + 3;
  const std::size_t at = buf_.size();
  buf_.resize(at + n);
  mpq_get_str(buf_.data() + at, 10, x.get_mpq_t());
  buf_.resize(at + std::char_traits<char>::length(buf_.data() + at));
  spill(false);
  return *this;
}

void TextWriter::close() {
  spill(true);
  if (f_) {
    const bool ok = std::fclose(f_) == 0;
    f_ = nullptr;
    if (!ok) throw IoError(path_ + ": write failed", Location{path_});
  }
}

}  // namespace cutfold
