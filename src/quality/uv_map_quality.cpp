// measure_quality of any tool's uv map: its polygons as mapped triangles.
#include <string>

#include "cutfold/quality/quality.hpp"
#include "cutfold/error.hpp"

namespace cutfold {

QualityReport measure_quality(const UvMap& map, int texel_size) {
  const std::size_t P = map.polygon_count();
  std::vector<MappedTriangle> triangles;
  double signed_total = 0;
  for (std::size_t p = 0; p < P; ++p) {
    const std::uint32_t c0 = map.polygon_offsets[p], end = map.polygon_offsets[p + 1];
    for (std::uint32_t c = c0; c < end; ++c)
      if (map.corner_v[c] >= map.positions.size() || map.corner_vt[c] >= map.uv.size())
        throw BadIndex(map.source + ": polygon " + std::to_string(p) + " names a position or uv outside the map");
    for (std::uint32_t c = c0 + 1; c + 1 < end; ++c) {
      MappedTriangle t;
      const std::uint32_t k[3] = {c0, c, c + 1};
      for (int i = 0; i < 3; ++i) {
        t.surface[i] = map.positions[map.corner_v[k[i]]];
        t.uv[i] = map.uv[map.corner_vt[k[i]]];
      }
      signed_total += (t.uv[1][0] - t.uv[0][0]) * (t.uv[2][1] - t.uv[0][1]) -
                      (t.uv[2][0] - t.uv[0][0]) * (t.uv[1][1] - t.uv[0][1]);
      triangles.push_back(t);
    }
  }
  // The orientation counted as positive: the sign of the total signed uv
  // area (a mirrored map is measured, not rejected).
  if (signed_total < 0)
    for (MappedTriangle& t : triangles)
      for (auto& q : t.uv) q[1] = -q[1];
  return measure_quality(triangles, texel_size);
}

}  // namespace cutfold
