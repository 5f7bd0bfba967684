// Reading a mesh with texture coordinates (any tool's OBJ) and cutfold's
// exact side file.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/core/uv_map.hpp"

namespace cutfold {

// OBJ: v, vt and f lines (v/vt, v/vt/vn; negative indices relative; a line
// ending in '\\' continues on the next; "vt u" means v = 0), other lines
// ignored; polygons kept as written (certify_uv_map splits them).
// Throws IoError (also for a folder), ParseError (with line), BadIndex (a
// face's v or vt out of range, with line and corner), Unsupported (a corner
// without vt, naming its line), EmptyMesh (no f lines).
UvMap read_uv_map(const std::string& path);

// Bounds on what a side file may hold: what `texture` can ever write (the
// exact rung's limit of 4e8 bits in all, dixon.hpp) with margin.
inline constexpr std::size_t kMaxSideFileMantissaDigits = 400'000'000;  // about 1.3e9 bits
inline constexpr std::int64_t kMaxSideFileExponent = std::int64_t{1} << 31;

// The side file written by `cutfold texture` (docs/cli.md: "cutfold exact-uv 1",
// then "vertices N", then N lines of U_MANTISSA U_EXPONENT V_MANTISSA
// V_EXPONENT). Sets map.exact_uv (unchanged on error). Throws IoError, and
// ParseError (with line) when the file is malformed, its count differs from
// the map's vt count, a mantissa or exponent is beyond the bounds above, or
// the fixed-point form the check builds (every coordinate with the span
// from the lowest exponent to the highest top bit) would need more than 64
// bytes per byte of the file (and more than 16 MB): the check's cost stays
// proportional to the file.
void read_exact_uv(const std::string& path, UvMap& map);

}  // namespace cutfold
