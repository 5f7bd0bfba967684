// Reading a mesh with texture coordinates (any tool's OBJ) and cutfold's
// exact side file.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/exact/dyadic.hpp"

namespace cutfold {

struct UvMap {
  std::string source;
  std::vector<std::array<double, 3>> positions;        // v
  std::vector<std::array<double, 2>> uv;               // vt, as doubles (strtod: the nearest double to the text)
  std::vector<std::array<Dyadic, 2>> exact_uv;         // empty, or the side file's exact coordinates
  std::vector<std::array<std::uint32_t, 3>> position_faces;  // 0-based v indices
  std::vector<std::array<std::uint32_t, 3>> uv_faces;        // 0-based vt indices
  std::vector<std::uint32_t> face_polygon;             // triangle -> polygon (f line) it came from
  std::vector<std::int64_t> polygon_line;              // 1-based line of each f line
  std::size_t triangulated_polygons = 0;               // f lines with more than 3 corners, split by a fan
};

// OBJ: v, vt and f lines (v/vt, v/vt/vn; negative indices relative), other
// lines ignored; polygons are fan-triangulated in the order written.
// Throws IoError, ParseError (with line), BadIndex (a face's v or vt out of
// range, with line), Unsupported (a face without vt, naming its line).
UvMap read_uv_map(const std::string& path);

// The side file written by `cutfold texture` (README: "cutfold exact-uv 1",
// then "vertices N", then N lines of U_MANTISSA U_EXPONENT V_MANTISSA
// V_EXPONENT). Sets map.exact_uv. Throws ParseError (with line) when the
// file is malformed or its count differs from the map's vt count.
void read_exact_uv(const std::string& path, UvMap& map);

}  // namespace cutfold
