// Readers for OFF, OBJ, PLY and STL into a PolygonSoup.
//
// Written by hand rather than with CGAL::IO because the readers must (1)
// name the line of every problem, (2) never size an allocation from a
// header count (CGAL's OFF scanner reserves what the header claims), and
// (3) tell a truncated file from a valid one. Everything is read into memory
// first; text is scanned with std::from_chars.
#include <algorithm>
#include <bit>
#include <charconv>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unordered_map>

#include "cutfold/error.hpp"
#include "cutfold/mesh/soup.hpp"

namespace cutfold {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

// Whitespace-separated tokens with line tracking. '#' starts a comment that
// runs to the end of the line when `hash_comments` is set.
class Scanner {
 public:
  Scanner(const std::string& name, const std::string& text, std::size_t pos = 0,
          bool hash_comments = true)
      : name_(name), s_(text), pos_(pos), hash_comments_(hash_comments) {
    for (std::size_t i = 0; i < pos; ++i) line_ += s_[i] == '\n';
  }

  // Next token, or an empty view at the end of input.
  std::string_view next() {
    skip_space();
    token_line_ = line_;
    std::size_t b = pos_;
    while (pos_ < s_.size() && !is_space(s_[pos_])) {
      if (hash_comments_ && s_[pos_] == '#') break;
      ++pos_;
    }
    return std::string_view(s_).substr(b, pos_ - b);
  }

  bool at_end() {
    skip_space();
    return pos_ >= s_.size();
  }

  // Skips to just past the next newline.
  void skip_line() {
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    if (pos_ < s_.size()) {
      ++pos_;
      ++line_;
    }
  }

  std::string_view rest_of_line() {
    while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t')) ++pos_;
    std::size_t b = pos_;
    while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
    std::size_t e = pos_;
    while (e > b && (s_[e - 1] == '\r' || s_[e - 1] == ' ')) --e;
    return std::string_view(s_).substr(b, e - b);
  }

  double number(const char* what) {
    std::string_view t = next();
    if (t.empty()) fail(std::string("unexpected end of file, expected ") + what);
    double v = 0;
    if (!parse_number(t, v)) fail(std::string("expected ") + what + ", found " + quote_input(t));
    return v;
  }

  std::int64_t integer(const char* what) {
    std::string_view t = next();
    if (t.empty()) fail(std::string("unexpected end of file, expected ") + what);
    std::int64_t v = 0;
    if (!parse_integer(t, v)) fail(std::string("expected ") + what + ", found " + quote_input(t));
    return v;
  }

  [[noreturn]] void fail(const std::string& msg) const {
    throw ParseError(name_ + ":" + std::to_string(token_line_) + ": " + msg,
                     Location{name_, token_line_, -1, -1});
  }

  std::int64_t line() const { return token_line_; }
  std::int64_t current_line() const { return line_; }
  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return s_.size() - pos_; }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v'; }
  void skip_space() {
    while (pos_ < s_.size()) {
      char c = s_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (is_space(c)) {
        ++pos_;
      } else if (hash_comments_ && c == '#') {
        while (pos_ < s_.size() && s_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  const std::string& name_;
  const std::string& s_;
  std::size_t pos_;
  bool hash_comments_;
  std::int64_t line_ = 1;
  std::int64_t token_line_ = 1;
};

// Lines of whitespace-separated tokens, '#' comments stripped, blank lines
// skipped; the ASCII OFF body is read with it.
class LineTokens {
 public:
  LineTokens(const std::string& name, const std::string& text, std::size_t pos) : name_(name), s_(text), pos_(pos) {
    for (std::size_t i = 0; i < pos; ++i) line_ += s_[i] == '\n';
    --line_;  // next_line() counts the line it reads
  }
  // What follows the header token on its line.
  std::vector<std::string_view> tokens_after_header() {
    std::vector<std::string_view> tk;
    read_line(tk);
    return tk;
  }
  // The next line with a token; false at the end of the file.
  bool next_line(std::vector<std::string_view>& tk) {
    while (pos_ < s_.size()) {
      read_line(tk);
      if (!tk.empty()) return true;
    }
    tk.clear();
    return false;
  }
  double number(std::string_view t, const char* what) const {
    double v = 0;
    if (!parse_number(t, v)) parse_fail_at(std::string("expected ") + what + ", found " + quote_input(t));
    return v;
  }
  std::int64_t integer(std::string_view t, const char* what) const {
    std::int64_t v = 0;
    if (!parse_integer(t, v)) parse_fail_at(std::string("expected ") + what + ", found " + quote_input(t));
    return v;
  }
  std::int64_t line() const { return line_; }
  std::size_t remaining() const { return s_.size() - pos_; }

 private:
  [[noreturn]] void parse_fail_at(const std::string& msg) const {
    throw ParseError(name_ + ":" + std::to_string(line_) + ": " + msg, Location{name_, line_, -1, -1});
  }
  void read_line(std::vector<std::string_view>& tk) {
    tk.clear();
    ++line_;
    std::size_t e = s_.find('\n', pos_);
    if (e == std::string::npos) e = s_.size();
    std::string_view l(s_.data() + pos_, e - pos_);
    pos_ = e < s_.size() ? e + 1 : e;
    if (auto c = l.find('#'); c != std::string_view::npos) l = l.substr(0, c);
    std::size_t i = 0;
    while (i < l.size()) {
      while (i < l.size() && std::isspace(static_cast<unsigned char>(l[i]))) ++i;
      std::size_t b = i;
      while (i < l.size() && !std::isspace(static_cast<unsigned char>(l[i]))) ++i;
      if (i > b) tk.push_back(l.substr(b, i - b));
    }
  }
  const std::string& name_;
  const std::string& s_;
  std::size_t pos_;
  std::int64_t line_ = 1;
};

std::string format_number(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

[[noreturn]] void parse_fail(const std::string& name, std::int64_t line, const std::string& msg) {
  throw ParseError(name + ":" + std::to_string(line) + ": " + msg, Location{name, line, -1, -1});
}

// A header count must fit in what is left of the file, `min_bytes` per item.
void check_count(const std::string& name, std::int64_t line, const char* what, std::int64_t count,
                 std::size_t remaining, std::size_t min_bytes) {
  if (count < 0) parse_fail(name, line, std::string("negative ") + what + " count " + std::to_string(count));
  if (static_cast<std::uint64_t>(count) > remaining / min_bytes + 1)
    parse_fail(name, line,
               std::string("header claims ") + std::to_string(count) + " " + what + " but only " +
                   std::to_string(remaining) + " bytes follow");
}

// `base`: how the file numbers its vertices (0 for OFF and PLY, 1 for
// OBJ), for the message; indices in idx are 0-based.
void add_polygon(PolygonSoup& soup, const std::vector<std::int64_t>& idx, std::int64_t line, int base = 0) {
  for (std::int64_t i : idx) {
    if (i < 0 || static_cast<std::uint64_t>(i) >= soup.points.size() || i > UINT32_MAX)
      throw BadIndex(soup.source + ":" + std::to_string(line) + ": face " +
                         std::to_string(soup.polygon_count()) + " refers to vertex " + std::to_string(i + base) +
                         (base == 1 ? " (numbered from 1)" : "") + " but there are " +
                         std::to_string(soup.points.size()) + " vertices",
                     Location{soup.source, line, static_cast<std::int64_t>(soup.polygon_count()), i});
    soup.indices.push_back(static_cast<std::uint32_t>(i));
  }
  if (soup.indices.size() > UINT32_MAX) parse_fail(soup.source, line, "more than 2^32 face corners");
  soup.offsets.push_back(static_cast<std::uint32_t>(soup.indices.size()));
  soup.polygon_line.push_back(line);
}

// ---------------------------------------------------------------- OFF
class BigEndian {
 public:
  BigEndian(const PolygonSoup& soup, const std::string& s, std::size_t pos) : soup_(soup), s_(s), pos_(pos) {}
  template <class T>
  T read(const char* what) {
    if (pos_ + 4 > s_.size())
      parse_fail(soup_.source, -1, std::string("binary OFF ends in the middle of ") + what + " at byte " + std::to_string(pos_));
    unsigned char b[4];
    std::memcpy(b, s_.data() + pos_, 4);
    pos_ += 4;
    if (std::endian::native == std::endian::little) std::reverse(b, b + 4);
    T v;
    std::memcpy(&v, b, 4);
    return v;
  }
  std::size_t remaining() const { return s_.size() - pos_; }

 private:
  const PolygonSoup& soup_;
  const std::string& s_;
  std::size_t pos_;
};

void read_binary_off(PolygonSoup& soup, const std::string& text, std::size_t pos, std::int64_t header_line,
                     bool has_normals, bool has_colors, bool has_tex) {
  if (has_colors || has_tex)
    throw Unsupported(soup.source + ":" + std::to_string(header_line) +
                          ": binary OFF with per-vertex colours or texture coordinates is not supported",
                      Location{soup.source, header_line, -1, -1});
  BigEndian in(soup, text, pos);
  std::int32_t nv = in.read<std::int32_t>("the vertex count"), nf = in.read<std::int32_t>("the face count");
  in.read<std::int32_t>("the edge count");
  const std::size_t per_vertex = has_normals ? 24 : 12;
  check_count(soup.source, header_line, "vertices", nv, in.remaining(), per_vertex);
  check_count(soup.source, header_line, "faces", nf, in.remaining(), 16);
  for (std::int32_t i = 0; i < nv; ++i) {
    std::array<double, 3> p{};
    for (auto& c : p) c = in.read<float>("a vertex");
    if (has_normals)
      for (int k = 0; k < 3; ++k) in.read<float>("a normal");
    soup.points.push_back(p);
    soup.point_line.push_back(-1);
  }
  std::vector<std::int64_t> idx;
  for (std::int32_t f = 0; f < nf; ++f) {
    std::int32_t k = in.read<std::int32_t>("a face size");
    if (k < 0 || static_cast<std::uint64_t>(k) > in.remaining() / 4)
      parse_fail(soup.source, -1, "binary OFF face " + std::to_string(f) + " claims " + std::to_string(k) + " vertices");
    idx.clear();
    for (std::int32_t j = 0; j < k; ++j) idx.push_back(in.read<std::int32_t>("a vertex index"));
    std::int32_t colours = in.read<std::int32_t>("a colour count");
    if (colours < 0 || colours > 4) parse_fail(soup.source, -1, "binary OFF face " + std::to_string(f) + " has " + std::to_string(colours) + " colour components");
    for (std::int32_t c = 0; c < colours; ++c) in.read<float>("a face colour");
    add_polygon(soup, idx, f + 1);
  }
}

// ASCII OFF's vertex lines: x y z, then values of unknown width (normals,
// colours with or without the C prefix, texture coordinates), ignored; a
// notice when undeclared values are found.
void read_off_vertices(PolygonSoup& soup, LineTokens& lt, std::int64_t nv, bool extras_declared) {
  std::vector<std::string_view> tk;
  std::size_t extra_lines = 0;
  std::int64_t first_extra = -1;
  for (std::int64_t i = 0; i < nv; ++i) {
    if (!lt.next_line(tk))
      parse_fail(soup.source, lt.line(), "the file ends after " + std::to_string(i) + " of " + std::to_string(nv) + " vertices");
    if (tk.size() < 3)
      parse_fail(soup.source, lt.line(),
                 "vertex " + std::to_string(i) + " has " + std::to_string(tk.size()) +
                     " values on its line; a vertex needs x y z (OFF is read one vertex per line)");
    std::array<double, 3> p{};
    for (int k = 0; k < 3; ++k) p[k] = lt.number(tk[k], "a vertex coordinate");
    if (tk.size() > 3 && !extras_declared && extra_lines++ == 0) first_extra = lt.line();
    soup.points.push_back(p);
    soup.point_line.push_back(lt.line());
  }
  if (extra_lines)
    soup.notices.push_back(std::to_string(extra_lines) + " vertex lines of this OFF file carry values after x y z " +
                           "(colours without the C prefix?), ignored; the first is line " + std::to_string(first_extra));
}

// ASCII OFF's face lines: k, k indices, then optional colour values, ignored.
void read_off_faces(PolygonSoup& soup, LineTokens& lt, std::int64_t nf) {
  std::vector<std::string_view> tk;
  std::vector<std::int64_t> idx;
  for (std::int64_t f = 0; f < nf; ++f) {
    if (!lt.next_line(tk))
      parse_fail(soup.source, lt.line(), "the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    const std::int64_t k = lt.integer(tk[0], "face vertex count");
    if (k < 0 || static_cast<std::uint64_t>(k) > tk.size() - 1)
      parse_fail(soup.source, lt.line(),
                 "face " + std::to_string(f) + " says " + std::to_string(k) + " vertices but its line has " +
                     std::to_string(tk.size() - 1) + " indices");
    idx.clear();
    for (std::int64_t j = 0; j < k; ++j) idx.push_back(lt.integer(tk[1 + j], "vertex index"));
    add_polygon(soup, idx, lt.line());  // values after the k indices: a face colour
  }
}

void read_off(PolygonSoup& soup, const std::string& text) {
  Scanner sc(soup.source, text);
  std::string_view head = sc.next();
  const std::size_t after_head = static_cast<std::size_t>(head.data() - text.data()) + head.size();
  std::string h(head);
  // [ST][C][N][4][n]OFF, possibly followed by BINARY.
  if (h.size() < 3 || h.substr(h.size() - 3) != "OFF") sc.fail("expected an OFF header, found " + quote_input(h));
  std::string prefix = h.substr(0, h.size() - 3);
  bool has_normals = false, has_colors = false, has_tex = false;
  for (char c : prefix) {
    if (c == 'N') has_normals = true;
    else if (c == 'C') has_colors = true;
    else if (c == 'S' || c == 'T') has_tex = true;
    else if (c == '4' || c == 'n') sc.fail("OFF variant " + quote_input(h) + " (4D or nD) is not supported");
    else sc.fail("unknown OFF header " + quote_input(h));
  }
  // "OFF BINARY" on the header line: the rest of the file is big-endian
  // binary (int32 counts, float32 coordinates, int32 face sizes and
  // indices, then per face an int32 colour count and that many float32s).
  {
    std::int64_t header_line = sc.current_line();
    std::string_view r = sc.rest_of_line();
    if (r.rfind("BINARY", 0) == 0) {
      std::size_t pos = text.find('\n', sc.pos() > 0 ? sc.pos() - 1 : 0);
      pos = pos == std::string::npos ? text.size() : pos + 1;
      read_binary_off(soup, text, pos, header_line, has_normals, has_colors, has_tex);
      return;
    }
  }
  // ASCII OFF, read line by line as other readers do: after the header
  // and the counts, one vertex per line (x y z, then values of unknown
  // width: normals, colours with or without the C prefix, texture
  // coordinates, all ignored) and one face per line (k, k indices, then
  // optional colour values, ignored). The counts may share the header line.
  const bool extras_declared = has_normals || has_colors || has_tex;
  LineTokens lt(soup.source, text, after_head);
  std::vector<std::string_view> tk = lt.tokens_after_header();
  if (tk.empty() && !lt.next_line(tk)) parse_fail(soup.source, lt.line(), "unexpected end of file, expected the counts");
  if (tk.size() < 2) parse_fail(soup.source, lt.line(), "expected the vertex, face and edge counts");
  const std::int64_t count_line = lt.line();
  const std::int64_t nv = lt.integer(tk[0], "vertex count"), nf = lt.integer(tk[1], "face count");
  check_count(soup.source, count_line, "vertices", nv, lt.remaining(), 6);
  check_count(soup.source, count_line, "faces", nf, lt.remaining(), 6);
  read_off_vertices(soup, lt, nv, extras_declared);
  read_off_faces(soup, lt, nf);
  // More data after the declared faces is ignored, as other readers do
  // (CGAL's own prim.off has a face beyond its header's count), but never
  // without a word: a header that undercounts drops faces (a closed
  // surface read as open).
  if (lt.next_line(tk))
    soup.notices.push_back("line " + std::to_string(lt.line()) + " and after: data after the " + std::to_string(nf) +
                           " faces the header declares, ignored (if they are faces, the header undercounts them)");
}

// ---------------------------------------------------------------- OBJ
void read_obj(PolygonSoup& soup, const std::string& text) {
  ObjLines lines_of(text);
  std::vector<std::int64_t> idx;
  std::int64_t line = 0;
  std::vector<std::vector<std::int64_t>> faces;
  std::vector<std::int64_t> lines;
  std::string_view l;
  while (lines_of.next(l)) {
    line = lines_of.line();
    if (auto c = l.find('#'); c != std::string_view::npos) l = l.substr(0, c);
    auto skip_ws = [&](std::size_t i) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r')) ++i;
      return i;
    };
    std::size_t i = skip_ws(0);
    std::size_t j = i;
    while (j < l.size() && l[j] != ' ' && l[j] != '\t' && l[j] != '\r') ++j;
    std::string_view key = l.substr(i, j - i);
    auto next_token = [&](std::size_t& at) -> std::string_view {
      at = skip_ws(at);
      std::size_t b = at;
      while (at < l.size() && l[at] != ' ' && l[at] != '\t' && l[at] != '\r') ++at;
      return l.substr(b, at - b);
    };
    if (key == "v") {
      std::array<double, 3> p{};
      std::size_t at = j;
      for (int k = 0; k < 3; ++k) {
        std::string_view t = next_token(at);
        if (t.empty()) parse_fail(soup.source, line, "vertex needs 3 coordinates");
        if (!parse_number(t, p[k])) parse_fail(soup.source, line, "expected a coordinate, found " + quote_input(t));
      }
      soup.points.push_back(p);
      soup.point_line.push_back(line);
    } else if (key == "f") {
      idx.clear();
      std::size_t at = j;
      for (;;) {
        std::string_view t = next_token(at);
        if (t.empty()) break;
        std::int64_t v = 0;
        if (!parse_integer(t.substr(0, t.find('/')), v) || v == 0)
          parse_fail(soup.source, line, "expected a vertex index, found " + quote_input(t));
        // 1-based; negative counts back from the last vertex read so far.
        if (v < 0 && static_cast<std::int64_t>(soup.points.size()) + v < 0)
          parse_fail(soup.source, line,
                     "the vertex index " + std::to_string(v) + " counts back past the first vertex: only " +
                         std::to_string(soup.points.size()) + " vertices are read by this line");
        idx.push_back(v > 0 ? v - 1 : static_cast<std::int64_t>(soup.points.size()) + v);
      }
      faces.push_back(idx);
      lines.push_back(line);
    }
    // vt, vn, l, p, g, o, s, usemtl, mtllib, ...: not needed for the surface.
  }
  for (std::size_t f = 0; f < faces.size(); ++f) add_polygon(soup, faces[f], lines[f], 1);
}

// ---------------------------------------------------------------- PLY
enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64 };

PlyType ply_type(const std::string& name, std::int64_t line, const std::string& t) {
  if (t == "char" || t == "int8") return PlyType::I8;
  if (t == "uchar" || t == "uint8") return PlyType::U8;
  if (t == "short" || t == "int16") return PlyType::I16;
  if (t == "ushort" || t == "uint16") return PlyType::U16;
  if (t == "int" || t == "int32") return PlyType::I32;
  if (t == "uint" || t == "uint32") return PlyType::U32;
  if (t == "float" || t == "float32") return PlyType::F32;
  if (t == "double" || t == "float64") return PlyType::F64;
  parse_fail(name, line, "unknown PLY property type " + quote_input(t));
}

std::size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
  }
  return 1;
}

struct PlyProperty {
  std::string name;
  bool is_list = false;
  PlyType count_type = PlyType::U8;
  PlyType type = PlyType::F32;
};

struct PlyElement {
  std::string name;
  std::int64_t count = 0;
  std::int64_t line = 0;
  std::vector<PlyProperty> props;
};

class PlyBinary {
 public:
  PlyBinary(const std::string& name, const std::string& s, std::size_t pos, bool big)
      : name_(name), s_(s), pos_(pos), big_(big) {}
  double read(PlyType t, std::int64_t record) {
    std::size_t n = ply_size(t);
    if (pos_ + n > s_.size()) parse_fail(name_, record, "binary PLY ends in the middle of record " + std::to_string(record));
    unsigned char b[8];
    std::memcpy(b, s_.data() + pos_, n);
    pos_ += n;
    if (big_ != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    switch (t) {
      case PlyType::I8: { std::int8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::U8: { std::uint8_t v; std::memcpy(&v, b, 1); return v; }
      case PlyType::I16: { std::int16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::U16: { std::uint16_t v; std::memcpy(&v, b, 2); return v; }
      case PlyType::I32: { std::int32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::U32: { std::uint32_t v; std::memcpy(&v, b, 4); return v; }
      case PlyType::F32: { float v; std::memcpy(&v, b, 4); return v; }
      case PlyType::F64: { double v; std::memcpy(&v, b, 8); return v; }
    }
    return 0;
  }
  std::size_t remaining() const { return s_.size() - pos_; }

 private:
  const std::string& name_;
  const std::string& s_;
  std::size_t pos_;
  bool big_;
};

// A PLY header, read line by line: its format, its elements with their
// properties, where the body starts (`pos`) and the header's last line.
struct PlyHeader {
  std::string format;
  std::vector<PlyElement> elements;
  std::size_t pos = 0;
  std::int64_t line = 0;
};

PlyHeader read_ply_header(const PolygonSoup& soup, const std::string& text) {
  PlyHeader h;
  std::size_t& pos = h.pos;
  std::int64_t& line = h.line;
  std::string& format = h.format;
  std::vector<PlyElement>& elements = h.elements;
  auto getline = [&](std::string& out) {
    if (pos >= text.size()) parse_fail(soup.source, line, "PLY header has no end_header");
    std::size_t e = text.find('\n', pos);
    if (e == std::string::npos) e = text.size();
    out.assign(text, pos, e - pos);
    if (!out.empty() && out.back() == '\r') out.pop_back();
    pos = std::min(e + 1, text.size());
    ++line;
  };
  std::string l;
  getline(l);
  if (l != "ply") parse_fail(soup.source, 1, "expected 'ply' on the first line");
  for (;;) {
    getline(l);
    std::istringstream is(l);
    std::string key;
    is >> key;
    if (key == "format") {
      is >> format;
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian")
        parse_fail(soup.source, line, "unknown PLY format " + quote_input(format));
    } else if (key == "element") {
      PlyElement el;
      std::string count;
      is >> el.name >> count;
      auto [p, ec] = std::from_chars(count.data(), count.data() + count.size(), el.count);
      if (ec != std::errc() || p != count.data() + count.size() || el.count < 0)
        parse_fail(soup.source, line, "bad element count " + quote_input(count));
      el.line = line;
      elements.push_back(el);
    } else if (key == "property") {
      if (elements.empty()) parse_fail(soup.source, line, "property before any element");
      PlyProperty pr;
      std::string t;
      is >> t;
      if (t == "list") {
        std::string ct, it;
        is >> ct >> it >> pr.name;
        pr.is_list = true;
        pr.count_type = ply_type(soup.source, line, ct);
        pr.type = ply_type(soup.source, line, it);
        if (pr.count_type == PlyType::F32 || pr.count_type == PlyType::F64)
          parse_fail(soup.source, line, "a PLY list count must have an integer type, found " + quote_input(ct));
      } else {
        pr.type = ply_type(soup.source, line, t);
        is >> pr.name;
      }
      if (pr.name.empty()) parse_fail(soup.source, line, "property without a name");
      elements.back().props.push_back(pr);
    } else if (key == "end_header") {
      break;
    } else if (key == "comment" || key == "obj_info" || key.empty()) {
    } else {
      parse_fail(soup.source, line, "unknown PLY header line " + quote_input(l));
    }
  }
  if (format.empty()) parse_fail(soup.source, line, "PLY header has no format line");
  return h;
}

// The elements' records, ASCII or binary: vertices into soup.points,
// faces into its polygons, other elements read and skipped.
void read_ply_body(PolygonSoup& soup, const std::string& text, const PlyHeader& h) {
  const std::string& format = h.format;
  const std::vector<PlyElement>& elements = h.elements;
  const std::size_t pos = h.pos;
  const bool ascii = format == "ascii";
  bool seen_vertex = false;
  Scanner sc(soup.source, text, pos, false);
  PlyBinary bin(soup.source, text, pos, format == "binary_big_endian");
  std::vector<std::int64_t> idx;
  std::int64_t record = 0;
  for (const auto& el : elements) {
    int xi = -1, yi = -1, zi = -1, fi = -1;
    for (std::size_t k = 0; k < el.props.size(); ++k) {
      const auto& n = el.props[k].name;
      if (n == "x") xi = static_cast<int>(k);
      if (n == "y") yi = static_cast<int>(k);
      if (n == "z") zi = static_cast<int>(k);
      if ((n == "vertex_indices" || n == "vertex_index") && el.props[k].is_list) fi = static_cast<int>(k);
    }
    const bool is_vertex = el.name == "vertex";
    const bool is_face = el.name == "face";
    if (is_vertex && (xi < 0 || yi < 0 || zi < 0))
      parse_fail(soup.source, el.line, "PLY vertex element lacks x, y or z");
    if (is_face && fi < 0) parse_fail(soup.source, el.line, "PLY face element lacks a vertex_indices list");
    if (is_face && !seen_vertex) parse_fail(soup.source, el.line, "PLY face element comes before the vertices");
    seen_vertex |= is_vertex;
    for (std::int64_t r = 0; r < el.count; ++r) {
      ++record;
      std::int64_t rec_line = ascii ? -1 : record;
      std::array<double, 3> p{};
      idx.clear();
      for (std::size_t k = 0; k < el.props.size(); ++k) {
        const auto& pr = el.props[k];
        if (pr.is_list) {
          double c = ascii ? static_cast<double>(sc.integer("list count")) : bin.read(pr.count_type, record);
          if (ascii && rec_line < 0) rec_line = sc.line();
          if (!(c >= 0) || c > static_cast<double>(ascii ? sc.remaining() : bin.remaining()))
            parse_fail(soup.source, ascii ? sc.line() : record, "list of " + format_number(c) + " items cannot fit");
          auto n = static_cast<std::int64_t>(c);
          for (std::int64_t j = 0; j < n; ++j) {
            double v = ascii ? static_cast<double>(sc.integer("list item")) : bin.read(pr.type, record);
            if (static_cast<int>(k) != fi) continue;
            // Float-typed indices (outside the PLY spec, but written) must
            // hold an integer before they are converted.
            if (!(std::fabs(v) <= 9007199254740992.0) || v != std::floor(v))
              parse_fail(soup.source, ascii ? sc.line() : record,
                         "face vertex index " + format_number(v) + " is not an integer");
            idx.push_back(static_cast<std::int64_t>(v));
          }
        } else {
          double v = ascii ? sc.number(("property " + quote_input(pr.name)).c_str()) : bin.read(pr.type, record);
          if (ascii && rec_line < 0) rec_line = sc.line();
          if (static_cast<int>(k) == xi) p[0] = v;
          if (static_cast<int>(k) == yi) p[1] = v;
          if (static_cast<int>(k) == zi) p[2] = v;
        }
      }
      if (is_vertex) {
        soup.points.push_back(p);
        soup.point_line.push_back(rec_line);
      } else if (is_face) {
        add_polygon(soup, idx, rec_line);
      }
    }
  }
}

void read_ply(PolygonSoup& soup, const std::string& text) {
  const PlyHeader h = read_ply_header(soup, text);
  const bool ascii = h.format == "ascii";
  const std::size_t remaining = text.size() - h.pos;
  for (const auto& el : h.elements) {
    std::size_t min_bytes = 0;
    for (const auto& pr : el.props) min_bytes += ascii ? 2 : ply_size(pr.is_list ? pr.count_type : pr.type);
    check_count(soup.source, el.line, (quote_input(el.name) + " elements").c_str(), el.count, remaining,
                std::max<std::size_t>(min_bytes, 1));
  }
  read_ply_body(soup, text, h);
}

// ---------------------------------------------------------------- STL
struct PointHash {
  std::size_t operator()(const std::array<double, 3>& p) const {
    std::uint64_t h = 1469598103934665603ull;
    for (double d : p) {
      std::uint64_t b;
      double z = d + 0.0;  // -0 and +0 weld together
      std::memcpy(&b, &z, 8);
      h = (h ^ b) * 1099511628211ull;
      h ^= h >> 29;
    }
    return h;
  }
};

class Welder {
 public:
  explicit Welder(PolygonSoup& soup) : soup_(soup) {}
  std::int64_t add(std::array<double, 3> p, std::int64_t line) {
    for (double& d : p) d += 0.0;
    auto [it, inserted] = map_.try_emplace(p, static_cast<std::int64_t>(soup_.points.size()));
    if (inserted) {
      soup_.points.push_back(p);
      soup_.point_line.push_back(line);
    } else {
      ++soup_.welded_points;
    }
    return it->second;
  }

 private:
  PolygonSoup& soup_;
  std::unordered_map<std::array<double, 3>, std::int64_t, PointHash> map_;
};

void read_stl(PolygonSoup& soup, const std::string& text) {
  Welder weld(soup);
  std::vector<std::int64_t> idx;
  bool binary_size_matches = false;
  if (text.size() >= 84) {
    std::uint32_t n;
    std::memcpy(&n, text.data() + 80, 4);
    binary_size_matches = 84 + 50ull * n == text.size();
  }
  const bool starts_solid = text.compare(0, 5, "solid") == 0;
  if (binary_size_matches || !starts_solid) {
    if (text.size() < 84) parse_fail(soup.source, 1, "binary STL shorter than its 84-byte header");
    std::uint32_t n;
    std::memcpy(&n, text.data() + 80, 4);
    if (!binary_size_matches)
      parse_fail(soup.source, 1,
                 "binary STL header claims " + std::to_string(n) + " triangles, which needs " +
                     std::to_string(84 + 50ull * n) + " bytes, but the file has " + std::to_string(text.size()));
    PlyBinary bin(soup.source, text, 84, false);
    for (std::uint32_t t = 0; t < n; ++t) {
      for (int k = 0; k < 3; ++k) bin.read(PlyType::F32, t + 1);  // normal
      idx.clear();
      for (int c = 0; c < 3; ++c) {
        std::array<double, 3> p{};
        for (int k = 0; k < 3; ++k) p[k] = bin.read(PlyType::F32, t + 1);
        idx.push_back(weld.add(p, t + 1));
      }
      bin.read(PlyType::U16, t + 1);  // attribute byte count
      add_polygon(soup, idx, t + 1);
    }
    return;
  }
  Scanner sc(soup.source, text, 0, false);
  sc.next();        // "solid"
  sc.rest_of_line();  // its name
  for (;;) {
    std::string_view t = sc.next();
    if (t.empty()) sc.fail("ASCII STL ends without 'endsolid'");
    if (t == "endsolid") break;
    if (t != "facet") sc.fail("expected 'facet', found " + quote_input(t));
    std::int64_t line = sc.line();
    if (sc.next() != "normal") sc.fail("expected 'normal'");
    for (int k = 0; k < 3; ++k) sc.number("normal component");
    if (sc.next() != "outer" || sc.next() != "loop") sc.fail("expected 'outer loop'");
    idx.clear();
    for (;;) {
      std::string_view w = sc.next();
      if (w == "endloop") break;
      if (w != "vertex") sc.fail("expected 'vertex' or 'endloop', found " + quote_input(w));
      std::array<double, 3> p{};
      for (int k = 0; k < 3; ++k) p[k] = sc.number("vertex coordinate");
      idx.push_back(weld.add(p, sc.line()));
    }
    if (sc.next() != "endfacet") sc.fail("expected 'endfacet'");
    add_polygon(soup, idx, line);
  }
}

}  // namespace

bool parse_number(std::string_view t, double& v) {
  if (t.empty()) return false;
  const char* first = t.data() + (t[0] == '+');
  auto [p, ec] = std::from_chars(first, t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range) {
    v = std::strtod(std::string(t).c_str(), nullptr);
    return true;
  }
  return ec == std::errc() && p == t.data() + t.size();
}

bool parse_integer(std::string_view t, std::int64_t& v) {
  if (t.empty()) return false;
  const char* first = t.data() + (t[0] == '+');
  auto [p, ec] = std::from_chars(first, t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size();
}

bool ObjLines::next(std::string_view& out) {
  if (pos_ >= text_.size()) return false;
  auto physical = [&]() {
    ++physical_;
    std::size_t e = text_.find('\n', pos_);
    if (e == std::string_view::npos) e = text_.size();
    std::string_view l = text_.substr(pos_, e - pos_);
    pos_ = e < text_.size() ? e + 1 : e;
    return l;
  };
  auto continued = [](std::string_view& l) {
    std::size_t e = l.size();
    while (e > 0 && (l[e - 1] == '\r' || l[e - 1] == ' ' || l[e - 1] == '\t')) --e;
    if (e == 0 || l[e - 1] != '\\') return false;
    l = l.substr(0, e - 1);
    return true;
  };
  std::string_view l = physical();
  first_line_ = physical_;
  if (!continued(l)) {
    out = l;
    return true;
  }
  joined_.assign(l);
  for (;;) {
    joined_ += ' ';
    if (pos_ >= text_.size()) break;
    std::string_view n = physical();
    const bool more = continued(n);
    joined_ += n;
    if (!more) break;
  }
  out = joined_;
  return true;
}

PolygonSoup parse_polygon_soup(const std::string& name, const std::string& bytes) {
  PolygonSoup soup;
  soup.source = name;
  std::string ext = lower(name.substr(name.find_last_of('.') == std::string::npos ? name.size() : name.find_last_of('.')));
  if (ext == ".off") read_off(soup, bytes);
  else if (ext == ".obj") read_obj(soup, bytes);
  else if (ext == ".ply") read_ply(soup, bytes);
  else if (ext == ".stl") read_stl(soup, bytes);
  else
    throw Unsupported(name + ": unknown mesh format " + quote_input(ext) + " (expected .off, .obj, .ply or .stl)",
                      Location{name, -1, -1, -1});
  return soup;
}

void require_regular_file(const std::string& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(st)) return;
  if (std::filesystem::is_directory(st)) throw IoError(path + ": is a folder, not a file", Location{path});
  // A device or a pipe (a link to /dev/zero, say) has no end to read to.
  if (!std::filesystem::is_regular_file(st))
    throw IoError(path + ": is not a regular file (a device, pipe or socket); cutfold reads files only", Location{path});
}

PolygonSoup read_polygon_soup(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading", Location{path, -1, -1, -1});
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path + ": read error", Location{path, -1, -1, -1});
  return parse_polygon_soup(path, ss.str());
}

}  // namespace cutfold
