#include "cutfold/draw/float32.hpp"

#include <cmath>
#include <limits>

#include "cutfold/exact/exact_points.hpp"

namespace cutfold {

Float32Rounding round_to_float32(const Disc& disc, const std::vector<std::array<double, 2>>& uv, int passes, int radius) {
  Float32Rounding r;
  r.uv = uv;
  r.unchanged = true;
  for (auto& p : r.uv)
    for (double& c : p) {
      const double f = static_cast<double>(static_cast<float>(c));
      r.unchanged = r.unchanged && f == c;
      c = f;
    }
  const auto& tris = disc.triangles();
  const ExactPoints e(r.uv);  // holds r.uv by reference: it sees every move
  auto positive = [&](const std::array<std::uint32_t, 3>& t) { return e.orient(t[0], t[1], t[2]) > 0; };
  std::vector<std::vector<std::uint32_t>> faces_of(disc.vertex_count());
  for (std::uint32_t f = 0; f < tris.size(); ++f)
    for (auto v : tris[f]) faces_of[v].push_back(f);
  std::vector<char> on_boundary(disc.vertex_count(), 0);
  for (auto v : disc.boundary()) on_boundary[v] = 1;
  auto broken_faces = [&]() {
    std::vector<std::uint32_t> out;
    for (std::uint32_t f = 0; f < tris.size(); ++f)
      if (!positive(tris[f])) out.push_back(f);
    return out;
  };
  std::vector<std::uint32_t> broken = broken_faces();
  r.broken = broken.size();
  std::vector<char> moved(disc.vertex_count(), 0);
  for (int pass = 0; pass < passes && !broken.empty(); ++pass) {
    for (auto f : broken)
      for (auto v : tris[f]) {
        if (on_boundary[v]) continue;
        bool ok = true;
        for (auto g : faces_of[v]) ok = ok && positive(tris[g]);
        if (ok) continue;  // fixed by an earlier move
        const auto keep = r.uv[v];
        const float fu = static_cast<float>(uv[v][0]), fv = static_cast<float>(uv[v][1]);
        double best = std::numeric_limits<double>::infinity();
        std::array<double, 2> best_at = keep;
        for (int du = -radius; du <= radius; ++du)
          for (int dv = -radius; dv <= radius; ++dv) {
            float cu = fu, cv = fv;
            for (int k = 0; k < std::abs(du); ++k) cu = std::nextafter(cu, du > 0 ? 2.0f : -1.0f);
            for (int k = 0; k < std::abs(dv); ++k) cv = std::nextafter(cv, dv > 0 ? 2.0f : -1.0f);
            r.uv[v] = {cu, cv};
            bool all = true;
            for (auto g : faces_of[v]) all = all && positive(tris[g]);
            const double d = std::hypot(cu - uv[v][0], cv - uv[v][1]);
            if (all && d < best) best = d, best_at = r.uv[v];
          }
        r.uv[v] = best_at;
        if (best_at != keep && !moved[v]) moved[v] = 1, ++r.repaired_vertices;
      }
    broken = broken_faces();
  }
  r.broken_left = broken.size();
  return r;
}

}  // namespace cutfold
