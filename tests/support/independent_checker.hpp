// An independent checker for written texture maps. It shares no code with
// cutfold's certify stage or its writers: its own OBJ and side-file reader,
// GMP rationals for every sign, brute force where it is simple.
#pragma once

#include <gmpxx.h>

#include <array>
#include <string>
#include <vector>

namespace checker {

struct ObjMap {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<mpq_class, 2>> vt;  // exact: the decimal text, or the side file
  std::vector<std::array<int, 3>> fv, ft;    // 0-based
};

// Reads v, vt and f a/b lines; when `exact_side_file` is given, vt values
// are replaced by its exact dyadics. Throws std::runtime_error.
ObjMap read_obj_map(const std::string& path, const std::string& exact_side_file = "");

struct Verdict {
  bool bijective = false;
  std::string why;                 // first failure
  std::size_t positive = 0, nonpositive = 0;
  std::size_t uv_boundary_edges = 0;
  long uv_euler = 0;               // of the uv complex (must be 1)
  long surface_euler = 0;          // of the v-indexed faces
  bool surface_closed = false;     // every v-edge has exactly two faces
};

// uv side: every face strictly counter-clockwise (mpq); the complex of vt
// indices is a disc (edges used at most twice, oppositely; connected;
// Euler characteristic 1; boundary edges form one cycle) whose boundary
// cycle is a simple polygon (sweep over x with exact segment tests).
// Surface side: Euler characteristic and closedness of the v-indexed faces.
Verdict check_map(const ObjMap& map);

}  // namespace checker
