// The JSON form of a cut's length, shared by the texture
// certificate and the cut report.
#pragma once

#include <nlohmann/json.hpp>

#include "cutfold/cut/find_cut.hpp"

namespace cutfold {

inline nlohmann::json cut_length_json(const CutLength& c) { return {{"edges", c.edges}, {"length", c.length}}; }

}  // namespace cutfold
