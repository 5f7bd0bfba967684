// certify_uv_map's verdict as the certify command, texture's baselines and
// the viewer pages report it.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/certify/gutter.hpp"
#include "cutfold/certify/uv_map.hpp"

namespace cutfold {

// One line for a chart pair with overlapping faces (or a chart folded over
// itself): which lies on which, face pairs, area shares. Cost: O(1).
std::string describe_overlap(const UvMapVerdict& v, const ChartOverlap& o);

// The colour of every checked triangle (v.triangle_uv): charts with
// overlapping faces light purple, overlapping faces dark purple, touching
// faces orange, faces at fault red, others light blue; the triangles of
// faces with any fault are appended to `marked`. Cost: O(triangles).
std::vector<std::array<std::uint8_t, 3>> fault_colours(const UvMapVerdict& v, std::vector<std::uint32_t>& marked);

// certify --json's object as text: the verdict, its counts and witnesses,
// per chart and per overlapping chart pair. Cost: O(charts + witnesses).
std::string verdict_json(const std::string& file, const UvMap& map, const UvMapVerdict& v);

// check_gutter's verdict as JSON text (certify --gutter --json's "gutter",
// the atlas certificate's): the gutter asked, held, the close pairs and
// witnesses, the closest charts in texels (null when none within the
// search). Cost: O(witnesses).
std::string gutter_json(const GutterVerdict& g);

}  // namespace cutfold
