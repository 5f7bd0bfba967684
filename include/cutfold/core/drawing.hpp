// Drawing: a position in the plane for every disc vertex. A shared type:
// the drawing stage makes it; certify, locate, overlay and io read it.
#pragma once

#include <array>
#include <functional>
#include <string>
#include <vector>

#include "cutfold/exact/dyadic.hpp"

namespace cutfold {

struct Drawing {
  // Per disc vertex: the coordinates as doubles. For a big-float drawing,
  // the nearest doubles to exact_uv.
  std::vector<std::array<double, 2>> uv;
  // Empty for a double drawing; otherwise per disc vertex the big-float
  // coordinates, exactly, and these are what the certificate checks.
  std::vector<std::array<Dyadic, 2>> exact_uv;
  std::string arithmetic = "double";  // "double" or "bigfloat"
  int bits = 53;                      // mantissa bits of the coordinates
  std::string method;                 // e.g. "tutte/uniform"
};

// The caller's exact certificate, as the optimizer, the untangler and the
// relaxation consult it: true when the drawing is certified bijective. A
// required parameter of each; they keep only drawings it accepts.
using AcceptDrawing = std::function<bool(const Drawing&)>;

}  // namespace cutfold
