// measure_quality, vertex_stretch.
#include "cutfold/quality/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

namespace cutfold {
namespace {

struct FaceMap {
  double area3 = 0;   // surface area
  double area2 = 0;   // signed uv area
  double a = 0, b = 0, c = 0;  // metric of the map uv -> surface: a = |S_s|^2, b = S_s . S_t, c = |S_t|^2
};

// Sander et al.'s per-face quantities, for the uv triangle (s_k, t_k) and
// the surface triangle q_k.
FaceMap face_map(const std::array<double, 3>& q1, const std::array<double, 3>& q2, const std::array<double, 3>& q3,
                 const std::array<double, 2>& p1, const std::array<double, 2>& p2, const std::array<double, 2>& p3) {
  FaceMap f;
  const double s1 = p1[0], t1 = p1[1], s2 = p2[0], t2 = p2[1], s3 = p3[0], t3 = p3[1];
  f.area2 = ((s2 - s1) * (t3 - t1) - (s3 - s1) * (t2 - t1)) / 2;
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) {
    e1[k] = q2[k] - q1[k];
    e2[k] = q3[k] - q1[k];
  }
  const double cx = e1[1] * e2[2] - e1[2] * e2[1], cy = e1[2] * e2[0] - e1[0] * e2[2],
               cz = e1[0] * e2[1] - e1[1] * e2[0];
  f.area3 = 0.5 * std::sqrt(cx * cx + cy * cy + cz * cz);
  if (!(f.area2 > 0)) return f;
  double Ss[3], St[3];
  for (int k = 0; k < 3; ++k) {
    Ss[k] = (q1[k] * (t2 - t3) + q2[k] * (t3 - t1) + q3[k] * (t1 - t2)) / (2 * f.area2);
    St[k] = (q1[k] * (s3 - s2) + q2[k] * (s1 - s3) + q3[k] * (s2 - s1)) / (2 * f.area2);
  }
  f.a = Ss[0] * Ss[0] + Ss[1] * Ss[1] + Ss[2] * Ss[2];
  f.b = Ss[0] * St[0] + Ss[1] * St[1] + Ss[2] * St[2];
  f.c = St[0] * St[0] + St[1] * St[1] + St[2] * St[2];
  return f;
}

std::vector<FaceMap> face_maps(const Disc& disc, const std::vector<std::array<double, 2>>& uv, double& area3,
                               double& area2) {
  const auto& d = disc.data();
  std::vector<FaceMap> out(d.triangles.size());
  area3 = area2 = 0;
  for (std::size_t f = 0; f < d.triangles.size(); ++f) {
    const auto& t = d.triangles[f];
    out[f] = face_map(d.points[d.surface_vertex[t[0]]], d.points[d.surface_vertex[t[1]]],
                      d.points[d.surface_vertex[t[2]]], uv[t[0]], uv[t[1]], uv[t[2]]);
    area3 += out[f].area3;
    area2 += std::max(0.0, out[f].area2);
  }
  return out;
}

}  // namespace

std::vector<double> face_area_ratios(const Disc& disc, const std::vector<std::array<double, 2>>& uv) {
  double A3 = 0, A2 = 0;
  const auto maps = face_maps(disc, uv, A3, A2);
  std::vector<double> out(maps.size(), 0.0);
  for (std::size_t f = 0; f < maps.size(); ++f)
    if (maps[f].area2 > 0 && maps[f].area3 > 0 && A2 > 0 && A3 > 0)
      out[f] = (maps[f].area2 / A2) / (maps[f].area3 / A3);
    else if (maps[f].area2 > 0)
      out[f] = std::numeric_limits<double>::infinity();
  return out;
}

namespace {

// The report over per-face maps, A3 the surface area, A2 the positive uv area.
QualityReport report(const std::vector<FaceMap>& maps, double A3, double A2, int texel_size) {
  QualityReport q;
  q.faces = maps.size();
  q.surface_area = A3;
  q.texel_size = texel_size;
  const double inf = std::numeric_limits<double>::infinity();
  // uv scaled to the surface's area: lengths on the surface per uv length
  // shrink by sqrt(A2 / A3).
  const double norm2 = A3 > 0 ? A2 / A3 : 1.0;
  double sum = 0, angle_sum = 0, weight = 0;
  q.area_ratio_min = inf;
  q.area_ratio_max = 0;
  double min_area = inf;
  const double texel = 1.0 / (static_cast<double>(texel_size) * texel_size);
  for (const auto& f : maps) {
    if (f.area2 < texel) ++q.faces_below_texel;
    min_area = std::min(min_area, f.area2);
    if (!(f.area2 > 0)) {
      ++q.degenerate_faces;
      ++q.starved_faces;
      q.area_ratio_min = 0;
      continue;
    }
    if (!(f.area3 > 0)) continue;
    const double ratio = (f.area2 / A2) / (f.area3 / A3);
    q.area_ratio_min = std::min(q.area_ratio_min, ratio);
    q.area_ratio_max = std::max(q.area_ratio_max, ratio);
    if (ratio < 0.01) ++q.starved_faces;
    const double disc_ = std::sqrt((f.a - f.c) * (f.a - f.c) + 4 * f.b * f.b);
    // The smaller eigenvalue from the product of the two, det [a b; b c] =
    // |dq/ds x dq/dt|^2 = (area3 / area2)^2, not as (a + c - disc) / 2: on a
    // surface sliver (CSG output has many) that difference cancels to 0 and
    // made a finite angle distortion infinite.
    const double G2 = (f.a + f.c + disc_) / 2 * norm2, jac = f.area3 / f.area2 * norm2;
    const double g2 = G2 > 0 ? jac * jac / G2 : 0.0;
    sum += f.area3 * (G2 + g2) / 2;
    weight += f.area3;
    q.linf_stretch = std::max(q.linf_stretch, std::sqrt(G2));
    const double angle = g2 > 0 ? std::sqrt(G2 / g2) : inf;
    angle_sum += f.area3 * angle;
    q.angle_distortion_max = std::max(q.angle_distortion_max, angle);
  }
  if (q.degenerate_faces) {
    q.l2_stretch = q.linf_stretch = q.angle_distortion_mean = q.angle_distortion_max = q.area_distortion = inf;
  } else {
    q.l2_stretch = weight > 0 ? std::sqrt(sum / weight) : 1.0;
    q.angle_distortion_mean = weight > 0 ? angle_sum / weight : 1.0;
    q.area_distortion = q.area_ratio_min > 0 ? q.area_ratio_max / q.area_ratio_min : inf;
  }
  if (q.area_ratio_min == inf) q.area_ratio_min = 0;
  q.min_area_over_mean = maps.empty() ? 0 : min_area / (A2 / static_cast<double>(maps.size()));
  q.starved_share = maps.empty() ? 0 : static_cast<double>(q.starved_faces) / static_cast<double>(maps.size());
  return q;
}

}  // namespace

namespace {
// l2_floor on the per-face maps measure_quality has made (their surface
// areas, A3 and the positive uv area A2).
double seam_floor(const Disc& disc, const std::vector<std::array<double, 2>>& uv, const std::vector<FaceMap>& maps,
                  double A3, double A2) {
  // proofs/l2_floor.md: a boundary edge e of 3D length l_e drawn x_e long
  // gives its face f a largest singular value of at least l_e / x_e, so
  // L2^2 >= (A2 / (2 A3^2)) sum_e c_e / x_e^2 with c_e = a_f l_e^2 / k_f
  // (k_f: f's boundary edges, a_f its surface area), and over all x_e of
  // sum P (the drawn boundary's length) that sum is at least
  // (sum_e c_e^(1/3))^3 / P^2.
  const auto& d = disc.data();
  const auto& B = d.boundary;
  const std::size_t nb = B.size();
  if (nb < 3) return 1.0;
  auto key = [](std::uint32_t a, std::uint32_t b) {
    return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
  };
  std::unordered_map<std::uint64_t, std::uint32_t> edge_face;  // boundary edge -> its face (kNoFace until found)
  constexpr std::uint32_t kNoFace = UINT32_MAX;
  edge_face.reserve(2 * nb);
  for (std::size_t i = 0; i < nb; ++i) edge_face.emplace(key(B[i], B[(i + 1) % nb]), kNoFace);
  std::vector<int> boundary_edges(d.triangles.size(), 0);
  for (std::size_t f = 0; f < d.triangles.size(); ++f)
    for (int k = 0; k < 3; ++k)
      if (auto it = edge_face.find(key(d.triangles[f][k], d.triangles[f][(k + 1) % 3])); it != edge_face.end()) {
        it->second = static_cast<std::uint32_t>(f);
        ++boundary_edges[f];
      }
  auto point = [&](std::uint32_t v) { return d.points[d.surface_vertex[v]]; };
  double sum = 0, perimeter = 0;
  for (std::size_t i = 0; i < nb; ++i) {
    const std::uint32_t a = B[i], b = B[(i + 1) % nb];
    perimeter += std::hypot(uv[b][0] - uv[a][0], uv[b][1] - uv[a][1]);
    const std::uint32_t f = edge_face.at(key(a, b));
    if (f == kNoFace) continue;
    const auto p = point(a), q = point(b);
    const double l2 = (q[0] - p[0]) * (q[0] - p[0]) + (q[1] - p[1]) * (q[1] - p[1]) + (q[2] - p[2]) * (q[2] - p[2]);
    sum += std::cbrt(maps[f].area3 * l2 / boundary_edges[f]);
  }
  if (!(A3 > 0) || !(A2 > 0) || !(perimeter > 0)) return 1.0;
  return std::max(1.0, std::sqrt(A2 / (2 * A3 * A3) * sum * sum * sum / (perimeter * perimeter)));
}
}  // namespace

double l2_floor(const Disc& disc, const std::vector<std::array<double, 2>>& uv) {
  double A3 = 0, A2 = 0;
  const auto maps = face_maps(disc, uv, A3, A2);
  return seam_floor(disc, uv, maps, A3, A2);
}

QualityReport measure_quality(const Disc& disc, const std::vector<std::array<double, 2>>& uv, int texel_size) {
  double A3 = 0, A2 = 0;
  const auto maps = face_maps(disc, uv, A3, A2);
  QualityReport q = report(maps, A3, A2, texel_size);
  q.l2_floor = seam_floor(disc, uv, maps, A3, A2);
  return q;
}

QualityReport measure_quality(const std::vector<MappedTriangle>& triangles, int texel_size) {
  std::vector<FaceMap> maps(triangles.size());
  double A3 = 0, A2 = 0;
  for (std::size_t f = 0; f < triangles.size(); ++f) {
    const MappedTriangle& t = triangles[f];
    maps[f] = face_map(t.surface[0], t.surface[1], t.surface[2], t.uv[0], t.uv[1], t.uv[2]);
    A3 += maps[f].area3;
    A2 += std::max(0.0, maps[f].area2);
  }
  return report(maps, A3, A2, texel_size);
}

std::vector<double> vertex_stretch(const Disc& disc, const std::vector<std::array<double, 2>>& uv) {
  double A3 = 0, A2 = 0;
  const auto maps = face_maps(disc, uv, A3, A2);
  const double norm2 = A3 > 0 ? A2 / A3 : 1.0;
  const std::size_t V = disc.vertex_count();
  std::vector<double> num(V, 0.0), den(V, 0.0);
  const auto& tris = disc.triangles();
  for (std::size_t f = 0; f < maps.size(); ++f) {
    const double s2 = maps[f].area2 > 0 ? std::min(1e60, (maps[f].a + maps[f].c) / 2 * norm2) : 1e60;
    const double w = std::max(maps[f].area3, 1e-300);
    for (auto v : tris[f]) {
      num[v] += w * s2;
      den[v] += w;
    }
  }
  std::vector<double> out(V, 1.0);
  for (std::size_t v = 0; v < V; ++v)
    if (den[v] > 0) out[v] = std::sqrt(num[v] / den[v]);
  return out;
}

}  // namespace cutfold
