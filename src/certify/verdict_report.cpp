// A verdict of certify_uv_map in words, JSON and colours (verdict_report.hpp).
#include "cutfold/certify/verdict_report.hpp"

#include <nlohmann/json.hpp>
#include <cmath>
#include <sstream>

namespace cutfold {

std::string describe_overlap(const UvMapVerdict& v, const ChartOverlap& o) {
  const auto& A = v.charts[o.a];
  const auto& B = v.charts[o.b];
  auto chart = [](std::uint32_t id, const ChartReport& c) {
    return "chart " + std::to_string(id) + " (" + std::to_string(c.faces) + " faces)";
  };
  std::ostringstream s;
  s.precision(3);
  if (o.a == o.b) {
    s << chart(o.a, A) << " folds over itself: " << (v.pairs_capped ? "at least " : "") << o.face_pairs
      << " face pairs overlap";
    return s.str();
  }
  const double share_a = A.area > 0 ? o.area / A.area : 0, share_b = B.area > 0 ? o.area / B.area : 0;
  if (share_a >= 0.99 && share_b >= 0.99)
    s << chart(o.a, A) << " and " << chart(o.b, B) << " lie on each other";
  else if (share_a >= 0.99)
    s << chart(o.a, A) << " lies on " << chart(o.b, B);
  else if (share_b >= 0.99)
    s << chart(o.b, B) << " lies on " << chart(o.a, A);
  else
    s << chart(o.a, A) << " overlaps " << chart(o.b, B);
  s << ": " << o.face_pairs << " face pairs, overlap area about " << o.area << " (" << 100 * share_a << "% of chart "
    << o.a << ", " << 100 * share_b << "% of chart " << o.b << ")";
  return s.str();
}

std::vector<std::array<std::uint8_t, 3>> fault_colours(const UvMapVerdict& v, std::vector<std::uint32_t>& marked) {
  std::vector<char> overlapping_chart(v.charts.size(), 0);
  for (const auto& o : v.chart_overlaps) overlapping_chart[o.a] = overlapping_chart[o.b] = 1;
  std::vector<std::array<std::uint8_t, 3>> colour(v.triangle_uv.size(), {170, 200, 230});
  for (std::size_t t = 0; t < v.triangle_uv.size(); ++t) {
    const std::uint32_t p = v.triangle_polygon[t];
    const std::uint8_t f = v.face_faults[p];
    if (overlapping_chart[v.chart_of_face[p]]) colour[t] = {215, 175, 225};
    if (f & UvMapVerdict::kFaceTouches) colour[t] = {240, 150, 30};
    if (f & UvMapVerdict::kFaceOverlaps) colour[t] = {140, 40, 160};
    if (f & UvMapVerdict::kFaceBad) colour[t] = {220, 30, 30};
    if (f) marked.push_back(static_cast<std::uint32_t>(t));
  }
  return colour;
}

std::string verdict_json(const std::string& file, const UvMap& map, const UvMapVerdict& v) {
  nlohmann::json j;
  j["file"] = file;
  j["injective"] = v.injective;
  j["arithmetic"] = v.arithmetic;
  j["faces"] = map.polygon_count();
  j["triangles"] = v.triangle_uv.size();
  j["not_simple_polygons"] = v.not_simple_polygons;
  j["zero_area"] = v.zero_area;
  j["flipped"] = v.flipped;
  j["overlapping_pairs"] = v.overlapping_pairs;
  j["touching_pairs"] = v.touching_pairs;
  j["pairs_capped"] = v.pairs_capped;  // the pair counts are lower bounds
  j["touching_same_point_pairs"] = v.touching_same_point_pairs;
  j["overlapping_chart_pairs"] = v.overlapping_chart_pairs;
  j["touching_chart_pairs"] = v.touching_chart_pairs;
  j["shared_uv_conflicts"] = v.shared_uv_conflicts;
  j["bad_faces"] = v.bad_faces;
  j["overlap_witnesses"] = v.overlap_witnesses;
  j["touch_witnesses"] = v.touch_witnesses;
  nlohmann::json overlaps = nlohmann::json::array();
  for (const auto& o : v.chart_overlaps)
    overlaps.push_back({{"chart_a", o.a}, {"chart_b", o.b}, {"face_pairs", o.face_pairs}, {"area", o.area},
                        {"summary", describe_overlap(v, o)}});
  j["chart_overlaps"] = overlaps;
  nlohmann::json charts = nlohmann::json::array();
  for (const auto& c : v.charts)
    charts.push_back({{"faces", c.faces}, {"uv_vertices", c.uv_vertices}, {"flipped", c.flipped},
                      {"zero_area", c.zero_area}, {"counter_clockwise", c.counter_clockwise},
                      {"is_disc", c.is_disc}, {"boundary_loops", c.boundary_loops},
                      {"euler_characteristic", c.euler_characteristic}, {"boundary_simple", c.boundary_simple},
                      {"area", c.area}});
  j["charts"] = charts;
  return j.dump(2);
}

std::string gutter_json(const GutterVerdict& g) {
  nlohmann::json w = nlohmann::json::array();
  for (const auto& p : g.witnesses) w.push_back({p[0], p[1]});
  const nlohmann::json j = {{"texels", g.texels},
          {"texture_size", g.texture_size},
          {"held", g.ok},
          {"charts", g.charts},
          {"close_pairs", g.close_pairs},
          {"pairs_capped", g.pairs_capped},
          {"witnesses", w},
          {"exact_pairs", g.exact_pairs},
          {"search_texels", g.search_texels},
          {"closest_texels", std::isfinite(g.closest_texels) ? nlohmann::json(g.closest_texels) : nlohmann::json(nullptr)},
          {"closest_polygons", std::isfinite(g.closest_texels) ? nlohmann::json({g.closest[0], g.closest[1]})
                                                                : nlohmann::json(nullptr)}};
  return j.dump();
}

}  // namespace cutfold
