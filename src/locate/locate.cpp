// PointLocator: bucket grid, double filter, exact rational test with the
// tie rule of proofs/point_location.md.
//
// Glossary:
//   q_[i]         disc vertex i's drawing coordinates as rationals (exact)
//   d_[i]         the same as doubles (the filter's copy)
//   cell (cx, cy) the square [cx / G, (cx + 1) / G] x [cy / G, (cy + 1) / G]
//   faces_        (FaceGrid) the faces whose bounding box meets each cell,
//                 cell after cell; cell c's run starts at start_[c]
#include "cutfold/locate/locate.hpp"

#include <algorithm>
#include <cmath>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

mpq_class rational(const Dyadic& x) {
  mpq_class r(x.mantissa);
  if (x.exponent > 0) mpq_mul_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(x.exponent));
  if (x.exponent < 0) mpq_div_2exp(r.get_mpq_t(), r.get_mpq_t(), static_cast<mp_bitcnt_t>(-x.exponent));
  return r;
}

int sign(const mpq_class& x) { return sgn(x); }

// cross(b - a, w) for a rational vector w.
mpq_class cross(const std::array<mpq_class, 2>& a, const std::array<mpq_class, 2>& b, const mpq_class& wx,
                const mpq_class& wy) {
  return (b[0] - a[0]) * wy - (b[1] - a[1]) * wx;
}

}  // namespace

std::vector<std::array<mpq_class, 2>> exact_drawing_points(const Drawing& drawing) {
  std::vector<std::array<mpq_class, 2>> q(drawing.uv.size());
  for (std::size_t i = 0; i < q.size(); ++i)
    for (int k = 0; k < 2; ++k)
      q[i][k] = drawing.exact_uv.empty() ? mpq_class(drawing.uv[i][k]) : rational(drawing.exact_uv[i][k]);
  return q;
}

std::array<double, 3> surface_point(const Disc& disc, std::uint32_t face, const std::array<mpq_class, 3>& bary) {
  const auto& d = disc.data();
  const auto& t = d.triangles[face];
  std::array<double, 3> x{};
  for (int c = 0; c < 3; ++c) {
    mpq_class s = 0;
    for (int k = 0; k < 3; ++k) s += bary[k] * mpq_class(d.points[d.surface_vertex[t[k]]][c]);
    x[c] = s.get_d();
  }
  return x;
}

FaceGrid::FaceGrid(const Disc& disc, const std::vector<std::array<double, 2>>& uv, double margin) {
  const auto& tris = disc.triangles();
  const std::size_t nF = tris.size();
  G_ = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(nF))));
  // Two passes (count, then fill).
  std::vector<std::array<int, 4>> box(nF);
  std::vector<std::uint32_t> count(static_cast<std::size_t>(G_) * G_ + 1, 0);
  for (std::size_t f = 0; f < nF; ++f) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (auto v : tris[f])
      for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], uv[v][k]), hi[k] = std::max(hi[k], uv[v][k]);
    box[f] = {cell_of(lo[0] - margin), cell_of(hi[0] + margin), cell_of(lo[1] - margin), cell_of(hi[1] + margin)};
    for (int y = box[f][2]; y <= box[f][3]; ++y)
      for (int x = box[f][0]; x <= box[f][1]; ++x) ++count[index(x, y) + 1];
  }
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  start_ = count;
  faces_.assign(count.back(), 0);
  for (std::size_t f = 0; f < nF; ++f)
    for (int y = box[f][2]; y <= box[f][3]; ++y)
      for (int x = box[f][0]; x <= box[f][1]; ++x) faces_[count[index(x, y)]++] = static_cast<std::uint32_t>(f);
}

int FaceGrid::cell_of(double x) const { return std::clamp(static_cast<int>(std::floor(x * G_)), 0, G_ - 1); }

// The filter's margin, 1e-9 of the square, widens every bounding box, so a
// point the exact test may accept is never in a cell that misses the face.
PointLocator::PointLocator(const Disc& disc, const Drawing& drawing)
    : disc_(&disc), q_(exact_drawing_points(drawing)), d_(drawing.uv), grid_(disc, drawing.uv, 1e-9) {
  if (drawing.uv.size() != disc.vertex_count() ||
      (!drawing.exact_uv.empty() && drawing.exact_uv.size() != disc.vertex_count()))
    throw InternalError("PointLocator: the drawing does not match the disc");
  stats_.cells = static_cast<std::size_t>(grid_.cells_per_side()) * grid_.cells_per_side();
  stats_.face_entries = grid_.entries();
}

PointLocator::~PointLocator() = default;
PointLocator::PointLocator(PointLocator&&) noexcept = default;

// Face f holds the perturbed point p + e d1 + e^2 d2 (proofs/point_location.md):
// for each edge (a, b) of the counter-clockwise face, the first non-zero of
// orient(a, b, p), cross(b - a, d1), cross(b - a, d2) is positive.
bool PointLocator::holds(std::uint32_t f, const Query& q, FaceLocation* out) const {
  const auto& t = disc_->triangles()[f];
  // Double filter: a face whose closed triangle misses p by more than the
  // margin cannot hold the perturbed point.
  for (int k = 0; k < 3; ++k) {
    const auto& a = d_[t[k]];
    const auto& b = d_[t[(k + 1) % 3]];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double o = ex * (q.dv - a[1]) - ey * (q.du - a[0]);
    if (o < -1e-9 * (std::abs(ex) + std::abs(ey)) - 1e-12) return false;
  }
  ++stats_.exact_tests;
  std::array<mpq_class, 3> o;
  for (int k = 0; k < 3; ++k) {
    const auto& a = q_[t[k]];
    const auto& b = q_[t[(k + 1) % 3]];
    o[k] = (b[0] - a[0]) * (q.v - a[1]) - (b[1] - a[1]) * (q.u - a[0]);
    int s = sign(o[k]);
    if (s == 0) s = sign(cross(a, b, q.d1x, q.d1y));
    if (s == 0) s = sign(cross(a, b, q.d2x, q.d2y));
    if (s <= 0) return false;
  }
  if (out) {
    // o[k] is twice the area of (corner k, corner k + 1, p): the weight of
    // the corner opposite that edge, corner k + 2.
    const mpq_class total = o[0] + o[1] + o[2];
    out->face = f;
    for (int k = 0; k < 3; ++k) out->bary[(k + 2) % 3] = o[k] / total;
  }
  return true;
}

PointLocator::Query PointLocator::query(const mpq_class& u, const mpq_class& v) {
  // GMP's rationals must be canonical for arithmetic and comparison;
  // mpq_class(i, n) is not until canonicalized.
  Query q{u, v, 0, 0, 0, 0};
  q.u.canonicalize();
  q.v.canonicalize();
  if (q.u < 0 || q.u > 1 || q.v < 0 || q.v > 1) throw Unsupported("locate: the point is outside the unit square");
  q.d1x = mpq_class(1, 2) - q.u;
  q.d1y = mpq_class(1, 2) - q.v;
  if (q.d1x == 0 && q.d1y == 0) q.d1x = 1;
  q.d2x = -q.d1y;
  q.d2y = q.d1x;
  q.du = q.u.get_d();
  q.dv = q.v.get_d();
  return q;
}

FaceLocation PointLocator::locate(const mpq_class& u, const mpq_class& v) const {
  const Query q = query(u, v);
  const int cx = grid_.cell_of(q.du), cy = grid_.cell_of(q.dv);
  FaceLocation loc;
  for (const std::uint32_t* f = grid_.begin(cx, cy); f != grid_.end(cx, cy); ++f)
    if (holds(*f, q, &loc)) return loc;
  // The filter's margin covers the cell's own faces; a miss means the
  // drawing does not tile the square.
  throw InternalError("locate: no face of the drawing holds the point (" + q.u.get_str() + ", " + q.v.get_str() + ")");
}

FaceLocation PointLocator::locate_brute_force(const mpq_class& u, const mpq_class& v) const {
  const Query q = query(u, v);
  FaceLocation loc;
  for (std::uint32_t f = 0; f < disc_->triangles().size(); ++f)
    if (holds(f, q, &loc)) return loc;
  throw InternalError("locate: no face of the drawing holds the point (" + q.u.get_str() + ", " + q.v.get_str() + ")");
}

}  // namespace cutfold
