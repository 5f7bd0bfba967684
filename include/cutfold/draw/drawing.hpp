// Drawing: a position in the plane for every disc vertex.
#pragma once

#include <array>
#include <string>
#include <vector>

namespace cutfold {

struct Drawing {
  std::vector<std::array<double, 2>> uv;  // per disc vertex
  std::string arithmetic = "double";      // the number type the coordinates are held in
  std::string method;                     // e.g. "tutte/uniform"
};

}  // namespace cutfold
