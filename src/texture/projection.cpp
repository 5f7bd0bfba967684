// Figure 1's baselines: planar, sphere and box projections (projection.hpp).
#include "cutfold/texture/projection.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <tuple>

namespace cutfold {
namespace {

using Vec3 = std::array<double, 3>;

Vec3 sub(const Vec3& a, const Vec3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot(const Vec3& a, const Vec3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

// The surface as points and triangles, in mesh order.
struct Triangles {
  std::vector<Vec3> points;
  std::vector<std::array<std::uint32_t, 3>> faces;
  std::vector<std::int64_t> lines;
};

Triangles triangles_of(const Surface& surface) {
  const SurfaceMesh& m = surface.mesh();
  Triangles t;
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    t.points.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }
  for (auto f : m.faces()) {
    std::array<std::uint32_t, 3> c{};
    int k = 0;
    for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) c[k++] = static_cast<std::uint32_t>(m.target(h));
    t.faces.push_back(c);
    t.lines.push_back(surface.input_line()[static_cast<std::size_t>(f)]);
  }
  return t;
}

// The positions in the projection frame: (p - centre) . axis[k].
std::vector<Vec3> in_frame(const Triangles& t, const ProjectionFrame& fr) {
  std::vector<Vec3> q(t.points.size());
  for (std::size_t v = 0; v < q.size(); ++v) {
    const Vec3 d = sub(t.points[v], fr.centre);
    q[v] = {dot(d, fr.axis[0]), dot(d, fr.axis[1]), dot(d, fr.axis[2])};
  }
  return q;
}

// The vt of corner (v, uv): one vt per distinct pair, so that faces whose
// corners agree share their vt and form charts.
class Corners {
 public:
  explicit Corners(UvMap& m) : m_(m) {}
  std::uint32_t at(std::uint32_t v, const std::array<double, 2>& uv) {
    const auto [it, added] = vt_.try_emplace({v, uv[0], uv[1]}, static_cast<std::uint32_t>(m_.uv.size()));
    if (added) {
      m_.uv.push_back(uv);
      m_.uv_line.push_back(-1);
    }
    return it->second;
  }

 private:
  UvMap& m_;
  std::map<std::tuple<std::uint32_t, double, double>, std::uint32_t> vt_;
};

UvMap map_with(const Triangles& t, const std::string& source) {
  UvMap m;
  m.source = source;
  m.positions = t.points;
  return m;
}

// Scales points of the plane uniformly into the unit square, centred.
void fit_into_square(std::vector<std::array<double, 2>>& uv, double lo_u, double lo_v, double size_u, double size_v,
                     double cell_u, double cell_v, double cell_w, double cell_h) {
  const double margin = 0.05;
  const double s = std::min(cell_w / std::max(size_u, 1e-300), cell_h / std::max(size_v, 1e-300)) * (1 - 2 * margin);
  const double ou = cell_u + (cell_w - s * size_u) / 2, ov = cell_v + (cell_h - s * size_v) / 2;
  for (auto& p : uv) p = {ou + (p[0] - lo_u) * s, ov + (p[1] - lo_v) * s};
}

UvMap planar(const Triangles& t, const std::vector<Vec3>& q, const std::string& source) {
  UvMap m = map_with(t, source);
  std::vector<std::array<double, 2>> uv(q.size());
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (std::size_t v = 0; v < q.size(); ++v) {
    uv[v] = {q[v][0], q[v][1]};
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], uv[v][k]), hi[k] = std::max(hi[k], uv[v][k]);
  }
  fit_into_square(uv, lo[0], lo[1], hi[0] - lo[0], hi[1] - lo[1], 0, 0, 1, 1);
  m.uv = uv;
  m.uv_line.assign(uv.size(), -1);
  for (std::size_t f = 0; f < t.faces.size(); ++f) {
    const auto& c = t.faces[f];
    m.add_polygon({c[0], c[1], c[2]}, {c[0], c[1], c[2]}, t.lines[f]);
  }
  return m;
}

UvMap sphere(const Triangles& t, const std::vector<Vec3>& q, const std::string& source) {
  UvMap m = map_with(t, source);
  Corners corners(m);
  constexpr double pi = std::numbers::pi;
  for (std::size_t f = 0; f < t.faces.size(); ++f) {
    std::array<double, 3> u{}, v{};
    std::array<bool, 3> pole{};
    for (int k = 0; k < 3; ++k) {
      const Vec3& d = q[t.faces[f][k]];
      const double r = std::sqrt(dot(d, d)), side = std::hypot(d[1], d[2]);
      pole[k] = !(side > 1e-12 * r);
      u[k] = pole[k] ? 0 : std::atan2(d[2], d[1]) / (2 * pi) + 0.5;
      v[k] = r > 0 ? 1 - std::acos(std::clamp(d[0] / r, -1.0, 1.0)) / pi : 0.5;
    }
    // Across the seam: the corners' longitudes taken on one side of it.
    double lo = HUGE_VAL, hi = -HUGE_VAL;
    for (int k = 0; k < 3; ++k)
      if (!pole[k]) lo = std::min(lo, u[k]), hi = std::max(hi, u[k]);
    if (hi - lo > 0.5)
      for (int k = 0; k < 3; ++k)
        if (!pole[k] && u[k] < 0.5) u[k] += 1;
    double sum = 0;
    int n = 0;
    for (int k = 0; k < 3; ++k)
      if (!pole[k]) sum += u[k], ++n;
    const auto& c = t.faces[f];
    std::vector<std::uint32_t> vt(3);
    for (int k = 0; k < 3; ++k) vt[k] = corners.at(c[k], {pole[k] ? (n ? sum / n : 0.5) : u[k], v[k]});
    m.add_polygon({c[0], c[1], c[2]}, vt, t.lines[f]);
  }
  return m;
}

UvMap cube(const Triangles& t, const std::vector<Vec3>& q, const std::string& source) {
  UvMap m = map_with(t, source);
  Corners corners(m);
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& p : q)
    for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  // The side of face f: axis a with sign s. Its plane's coordinates (i, j)
  // are the other two axes in cyclic order, the first mirrored on a
  // negative side so that the side is seen from outside.
  for (std::size_t f = 0; f < t.faces.size(); ++f) {
    const auto& c = t.faces[f];
    const Vec3 n = cross(sub(q[c[1]], q[c[0]]), sub(q[c[2]], q[c[0]]));
    int a = 0;
    for (int k = 1; k < 3; ++k)
      if (std::abs(n[k]) > std::abs(n[a])) a = k;
    const bool negative = n[a] < 0;
    const int i = (a + 1) % 3, j = (a + 2) % 3;
    const double size_i = hi[i] - lo[i], size_j = hi[j] - lo[j];
    const double s = std::min(1.0 / 3 / std::max(size_i, 1e-300), 0.5 / std::max(size_j, 1e-300)) * 0.9;
    const double cell_u = a / 3.0, cell_v = negative ? 0 : 0.5;
    std::vector<std::uint32_t> vt(3);
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = q[c[k]];
      const double x = negative ? hi[i] - p[i] : p[i] - lo[i];
      vt[k] = corners.at(c[k], {cell_u + (1.0 / 3 - s * size_i) / 2 + x * s, cell_v + (0.5 - s * size_j) / 2 + (p[j] - lo[j]) * s});
    }
    m.add_polygon({c[0], c[1], c[2]}, vt, t.lines[f]);
  }
  return m;
}

}  // namespace

const NameTable<Projection>& projection_names() {
  static const NameTable<Projection> table{
      {Projection::Planar, "planar"}, {Projection::Sphere, "sphere"}, {Projection::Cube, "cube"}};
  return table;
}

namespace {

ProjectionFrame frame_of(const Triangles& t) {
  // Area-weighted moments of the triangles (each a uniform sheet).
  double area = 0;
  Vec3 c{};
  for (const auto& f : t.faces) {
    const Vec3& a = t.points[f[0]];
    const Vec3& b = t.points[f[1]];
    const Vec3& d = t.points[f[2]];
    const Vec3 n = cross(sub(b, a), sub(d, a));
    const double w = 0.5 * std::sqrt(dot(n, n));
    area += w;
    for (int k = 0; k < 3; ++k) c[k] += w * (a[k] + b[k] + d[k]) / 3;
  }
  ProjectionFrame fr;
  if (area > 0)
    for (int k = 0; k < 3; ++k) fr.centre[k] = c[k] / area;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& f : t.faces) {
    const Vec3 a = sub(t.points[f[0]], fr.centre), b = sub(t.points[f[1]], fr.centre), d = sub(t.points[f[2]], fr.centre);
    const Vec3 n = cross(sub(b, a), sub(d, a));
    const double w = 0.5 * std::sqrt(dot(n, n));
    // The second moment of a triangle: w/12 (sum of p p^T + (sum p)(sum p)^T).
    for (int r = 0; r < 3; ++r)
      for (int s = 0; s < 3; ++s)
        cov(r, s) += w / 12 * (a[r] * a[s] + b[r] * b[s] + d[r] * d[s] + (a[r] + b[r] + d[r]) * (a[s] + b[s] + d[s]));
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d e = eig.eigenvectors().col(2 - k);  // widest first
    fr.axis[k] = {e[0], e[1], e[2]};
  }
  // Signs: the third moment along each of the first two axes not negative.
  for (int k = 0; k < 2; ++k) {
    double m3 = 0;
    for (const auto& p : t.points) m3 += std::pow(dot(sub(p, fr.centre), fr.axis[k]), 3);
    if (m3 < 0)
      for (double& x : fr.axis[k]) x = -x;
  }
  fr.axis[2] = cross(fr.axis[0], fr.axis[1]);
  return fr;
}

}  // namespace

ProjectionFrame projection_frame(const Surface& surface) { return frame_of(triangles_of(surface)); }

UvMap project(const Surface& surface, Projection p) {
  const Triangles t = triangles_of(surface);
  const std::vector<Vec3> q = in_frame(t, frame_of(t));
  switch (p) {
    case Projection::Planar: return planar(t, q, surface.source());
    case Projection::Sphere: return sphere(t, q, surface.source());
    case Projection::Cube: return cube(t, q, surface.source());
  }
  return planar(t, q, surface.source());
}

}  // namespace cutfold
