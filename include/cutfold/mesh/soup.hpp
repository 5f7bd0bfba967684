// A polygon soup: what a mesh file says, before any check of its topology.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace cutfold {

// Points and polygons exactly as read. Polygons are stored compressed:
// polygon f has the vertex indices indices[offsets[f] .. offsets[f+1]).
// Invariant (established by the readers): every index is < points.size(),
// offsets is non-decreasing and starts at 0. Nothing else is checked here:
// polygons may be degenerate, non-manifold, inconsistently oriented.
struct PolygonSoup {
  std::string source;                          // file path or a description
  std::vector<std::array<double, 3>> points;
  std::vector<std::uint32_t> offsets{0};       // size = polygon count + 1
  std::vector<std::uint32_t> indices;
  std::vector<std::int64_t> polygon_line;      // 1-based line (text) or record (binary); per polygon
  std::vector<std::int64_t> point_line;        // same, per point
  std::size_t welded_points = 0;               // STL only: duplicate corners merged
  std::vector<std::string> notices;            // what the reader ignored or guessed, one line each

  std::size_t polygon_count() const { return offsets.size() - 1; }
  std::size_t polygon_size(std::size_t f) const { return offsets[f + 1] - offsets[f]; }
};

// A number token: an optional '+', then what std::from_chars accepts, the
// whole token. from_chars reports overflow and underflow alike; strtod
// keeps the sign and the scale (an overflow becomes an infinity), so that
// the NonFinite check names the vertex later. False when the token is not a
// number. Shared by every text reader.
bool parse_number(std::string_view token, double& value);

// An integer token: an optional '+' or '-', then decimal digits, the whole
// token, within int64. False otherwise.
bool parse_integer(std::string_view token, std::int64_t& value);

// OBJ text as logical lines: a line whose last character (before any
// '\r' and trailing blanks) is '\' continues on the next line, as Rhino
// writes long f lines; the backslash becomes a blank. Shared by the mesh
// reader and the uv map reader.
class ObjLines {
 public:
  explicit ObjLines(std::string_view text) : text_(text) {}
  // The next logical line, without its newline; false at the end.
  bool next(std::string_view& line);
  // The 1-based physical line the last logical line started on.
  std::int64_t line() const { return first_line_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::int64_t physical_ = 0, first_line_ = 0;
  std::string joined_;
};

// Reads OFF (ASCII, also COFF/NOFF and friends; and "OFF BINARY", big
// endian), OBJ, PLY (ASCII, binary little and big endian) and STL (ASCII
// and binary; identical corners are welded). The format is chosen by the file's extension, case-insensitive.
// Throws IoError (cannot read), ParseError (malformed, with file and line;
// also a header count the file cannot hold: counts never size an
// allocation), BadIndex (a polygon refers to a missing vertex, with line),
// Unsupported (unknown extension; binary OFF with per-vertex colours). Cost: linear in file size.
PolygonSoup read_polygon_soup(const std::string& path);

// Throws IoError unless path names a regular file (after links) or nothing
// (then opening it reports the error): a folder, device, pipe or socket has
// no content to read, or none that ends. Every reader of a file calls it.
void require_regular_file(const std::string& path);

// The same, from bytes already in memory; `name` is used in messages and to
// pick the format by extension.
PolygonSoup parse_polygon_soup(const std::string& name, const std::string& bytes);

}  // namespace cutfold
