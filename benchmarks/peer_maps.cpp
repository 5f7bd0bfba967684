// CGAL's parameterizers as the peers of cutfold's drawings, on the very
// disc cutfold wrote: the OBJ of `cutfold texture`, its v as the surface,
// its vt faces as the disc, its vt boundary as the fixed border of the
// barycentric (Tutte), mean value coordinates and discrete conformal maps;
// ARAP and LSCM with free borders (CGAL's defaults: two pinned vertices). Each
// peer map gets cutfold's exact verdict (certify_uv_map on its doubles: flips,
// zero-area faces, overlaps) and cutfold's quality measure, so the numbers
// compare with the default's own on the same terms. One JSON line out.
//
//   bench_peer_maps TEXTURE_OUTPUT.obj [--no-arap]   (ARAP's iterations are the slow part on large discs)
#include <CGAL/Surface_mesh_parameterization/ARAP_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Discrete_conformal_map_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/LSCM_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Mean_value_coordinates_parameterizer_3.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <iostream>
#include <map>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/error.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/quality/quality.hpp"
#include "peer_cgal.hpp"

using namespace cutfold;

namespace {

// The disc the OBJ's vt faces form: vt indices as disc vertices, v as the
// surface points; its boundary loop walked with the faces on its left.
Disc disc_of(const UvMap& m) {
  DiscData d;
  d.points = m.positions;
  d.mesh_vertices = d.points.size();
  for (std::size_t i = 0; i < d.points.size(); ++i) d.input_vertex.push_back(static_cast<std::int64_t>(i));
  d.surface_vertex.assign(m.uv.size(), 0);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t p = 0; p < m.polygon_count(); ++p) {
    if (m.polygon_size(p) != 3) throw std::runtime_error("the OBJ has a polygon that is not a triangle");
    std::array<std::uint32_t, 3> t{};
    for (int k = 0; k < 3; ++k) {
      t[k] = m.corner_vt[m.polygon_offsets[p] + k];
      d.surface_vertex[t[k]] = m.corner_v[m.polygon_offsets[p] + k];
    }
    d.triangles.push_back(t);
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  }
  std::map<std::uint32_t, std::uint32_t> next;
  for (const auto& [e, n] : directed)
    if (!directed.count({e.second, e.first})) next[e.first] = e.second;
  if (next.empty()) throw std::runtime_error("the OBJ's vt faces have no boundary");
  std::uint32_t start = next.begin()->first, v = start;
  do {
    d.boundary.push_back(v);
    v = next.at(v);
  } while (v != start && d.boundary.size() <= next.size());
  return Disc::make(std::move(d), "bench_peer_maps");
}

// Sander's L2 stretch with every face's uv area taken unsigned: what a
// peer's map measures when its flipped faces are read as unflipped (its
// exact L2 is infinite then). The uv is scaled to the surface's area, as in
// measure_quality. Faces of zero uv area are left out.
double l2_unsigned(const Disc& disc, const std::vector<std::array<double, 2>>& uv) {
  const auto& d = disc.data();
  double sum = 0, area3 = 0, area2 = 0;
  for (const auto& t : d.triangles) {
    const auto &q0 = uv[t[0]], &q1 = uv[t[1]], &q2 = uv[t[2]];
    double a = ((q1[0] - q0[0]) * (q2[1] - q0[1]) - (q2[0] - q0[0]) * (q1[1] - q0[1])) / 2;
    std::array<double, 3> p[3];
    for (int k = 0; k < 3; ++k) p[k] = d.points[d.surface_vertex[t[k]]];
    std::array<double, 3> e1{}, e2{};
    for (int c = 0; c < 3; ++c) e1[c] = p[1][c] - p[0][c], e2[c] = p[2][c] - p[0][c];
    double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2], cz = e1[0] * e2[1] - e1[1] * e2[0];
    double a3 = std::sqrt(cx * cx + cy * cy + cz * cz) / 2;
    area3 += a3;
    if (a == 0) continue;
    area2 += std::abs(a);
    double ss = 0, st = 0;
    for (int c = 0; c < 3; ++c) {
      double s = (p[0][c] * (q1[1] - q2[1]) + p[1][c] * (q2[1] - q0[1]) + p[2][c] * (q0[1] - q1[1])) / (2 * a);
      double u = (p[0][c] * (q2[0] - q1[0]) + p[1][c] * (q0[0] - q2[0]) + p[2][c] * (q1[0] - q0[0])) / (2 * a);
      ss += s * s, st += u * u;
    }
    sum += a3 * (ss + st) / 2;
  }
  return std::sqrt(sum / area3) * std::sqrt(area2 / area3);
}

nlohmann::json judge(const UvMap& original, const Disc& disc, const PeerMesh& sm,
                     const PeerMesh::Property_map<PeerV, Epick::Point_2>& uvmap, SMP::Error_code err, double ms) {
  UvMap m = original;
  std::vector<std::array<double, 2>> uv(disc.vertex_count());
  for (std::size_t v = 0; v < uv.size(); ++v) {
    const auto& p = uvmap[PeerV(static_cast<std::uint32_t>(v))];
    uv[v] = {p.x(), p.y()};
  }
  m.uv = uv;
  m.exact_uv.clear();
  nlohmann::json j{{"status", SMP::get_error_message(err)}, {"ms", ms}, {"ok", err == SMP::OK}};
  // A peer that reports a failure has no map to judge: what its uv map
  // holds then (ARAP's, when its flip repair cannot solve its system, is
  // the unrepaired iterate) is not the peer's result. The failure is.
  if (err != SMP::OK) return j;
  bool finite = true;
  for (const auto& p : uv) finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]);
  if (!finite) {
    j["bijective"] = false;
    j["finite"] = false;
    return j;
  }
  UvMapVerdict verdict = certify_uv_map(m);
  PeerResult counts = count_peer(sm, uvmap);
  QualityReport q = measure_quality(disc, uv);
  auto num = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); };
  j.update({{"bijective", verdict.injective},
            {"flipped", counts.flipped},
            {"zero_area", counts.zero},
            {"overlapping_pairs", verdict.overlapping_pairs},
            {"l2", num(q.l2_stretch)},
            {"linf", num(q.linf_stretch)},
            {"area_distortion", num(q.area_distortion)},
            {"angle_distortion_mean", num(q.angle_distortion_mean)},
            {"min_area_over_mean", q.min_area_over_mean},
            {"faces_below_texel", q.faces_below_texel},
            {"l2_unsigned", l2_unsigned(disc, uv)},
            {"starved_share", q.starved_share}});
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  const bool skip_arap = argc == 3 && std::string(argv[2]) == "--no-arap";
  if (argc != 2 && !skip_arap) {
    std::cerr << "usage: bench_peer_maps TEXTURE_OUTPUT.obj [--no-arap]\n";
    return 2;
  }
  try {
    UvMap map = read_uv_map(argv[1]);
    Disc disc = disc_of(map);
    PeerMesh sm = peer_mesh(disc);
    nlohmann::json out{{"obj", argv[1]}, {"faces", disc.triangles().size()}};
    using Clock = std::chrono::steady_clock;
    auto border = std::make_shared<std::map<std::uint32_t, Epick::Point_2>>();
    for (std::uint32_t v : disc.boundary()) (*border)[v] = Epick::Point_2(map.uv[v][0], map.uv[v][1]);
    auto run = [&](const char* name, auto&& parameterizer) {
      auto uvmap = sm.add_property_map<PeerV, Epick::Point_2>(std::string("v:") + name).first;
      auto t0 = Clock::now();
      SMP::Error_code err = SMP::parameterize(sm, parameterizer, border_halfedge(sm), uvmap);
      double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
      out[name] = judge(map, disc, sm, uvmap, err, ms);
      std::cerr << name << " " << ms << " ms\n";
    };
    run("barycentric", SMP::Barycentric_mapping_parameterizer_3<PeerMesh, GivenBorder>{GivenBorder(border)});
    run("mvc", SMP::Mean_value_coordinates_parameterizer_3<PeerMesh, GivenBorder>{GivenBorder(border)});
    run("dcm", SMP::Discrete_conformal_map_parameterizer_3<PeerMesh, GivenBorder>{GivenBorder(border)});
    run("lscm", SMP::LSCM_parameterizer_3<PeerMesh>{});
    if (!skip_arap) run("arap", SMP::ARAP_parameterizer_3<PeerMesh>{});
    std::cout << out.dump() << "\n";
  } catch (const std::exception& e) {
    std::cout << nlohmann::json{{"obj", argv[1]}, {"error", e.what()}}.dump() << "\n";
    return 1;
  }
  return 0;
}
