#include "cutfold/core/uv_map.hpp"

#include "cutfold/error.hpp"

namespace cutfold {

void UvMap::add_polygon(const std::vector<std::uint32_t>& v, const std::vector<std::uint32_t>& vt, std::int64_t line) {
  if (v.size() != vt.size()) throw InternalError("UvMap::add_polygon: v and vt lists differ in length");
  corner_v.insert(corner_v.end(), v.begin(), v.end());
  corner_vt.insert(corner_vt.end(), vt.begin(), vt.end());
  polygon_offsets.push_back(static_cast<std::uint32_t>(corner_v.size()));
  polygon_line.push_back(line);
}

}  // namespace cutfold
