// read_landmarks, landmark_vertices, automatic_landmarks, fit_similarity.
#include "cutfold/morph/landmarks.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

constexpr std::size_t kMaxLine = 4096, kMaxPairs = 100000;
using Vec3 = std::array<double, 3>;

// The file point index -> mesh vertex (UINT32_MAX: no face uses it).
std::vector<std::uint32_t> vertex_of_point(const ConnectedMesh& m) {
  std::vector<std::uint32_t> of(m.surface().report().input_points, UINT32_MAX);
  const auto& iv = m.surface().input_vertex();
  for (std::uint32_t v = 0; v < iv.size(); ++v)
    if (iv[v] < of.size()) of[iv[v]] = v;
  return of;
}

}  // namespace

LandmarkFile read_landmarks(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError("read_landmarks: cannot open " + quote_input(path), {path});
  LandmarkFile f;
  f.path = path;
  std::string line;
  std::int64_t number = 0;
  auto fail = [&](const std::string& what) {
    throw ParseError("read_landmarks: " + quote_input(path) + " line " + std::to_string(number) + ": " + what,
                     Location{path, number, -1, -1});
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.size() > kMaxLine) fail("a line of more than " + std::to_string(kMaxLine) + " characters");
    if (const auto hash = line.find('#'); hash != std::string::npos) line.resize(hash);
    std::vector<std::string_view> tokens;
    for (std::size_t i = 0; i < line.size();) {
      while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r' || line[i] == ',')) ++i;
      std::size_t j = i;
      while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r' && line[j] != ',') ++j;
      if (j > i) tokens.emplace_back(line.data() + i, j - i);
      i = j;
    }
    if (tokens.empty()) continue;
    if (tokens.size() != 2)
      fail("expected a pair 'IA IB' of vertex indices, found " + std::to_string(tokens.size()) + " fields in " +
           quote_input(line));
    LandmarkPair p{};
    for (int k = 0; k < 2; ++k) {
      const auto t = tokens[static_cast<std::size_t>(k)];
      const auto r = std::from_chars(t.data(), t.data() + t.size(), p[static_cast<std::size_t>(k)]);
      if (r.ec == std::errc::result_out_of_range) fail("the index " + quote_input(t) + " is beyond 2^63");
      if (r.ec != std::errc() || r.ptr != t.data() + t.size() || p[static_cast<std::size_t>(k)] < 0)
        fail("expected a non-negative integer vertex index, found " + quote_input(t));
    }
    if (f.pairs.size() == kMaxPairs) fail("more than " + std::to_string(kMaxPairs) + " pairs");
    f.pairs.push_back(p);
    f.lines.push_back(number);
  }
  if (in.bad()) throw IoError("read_landmarks: reading " + quote_input(path) + " failed", {path});
  return f;
}

std::vector<std::array<std::uint32_t, 2>> landmark_vertices(const std::vector<LandmarkPair>& pairs,
                                                            const ConnectedMesh& a, const ConnectedMesh& b,
                                                            const LandmarkFile* file, const std::string& what) {
  const std::vector<std::uint32_t> of_a = vertex_of_point(a), of_b = vertex_of_point(b);
  std::vector<std::size_t> used_a(a.mesh().number_of_vertices(), SIZE_MAX), used_b(b.mesh().number_of_vertices(), SIZE_MAX);
  std::vector<std::array<std::uint32_t, 2>> out;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const bool from_file = file && i < file->lines.size();
    auto fail = [&](const std::string& problem) {
      const std::string where = from_file ? quote_input(file->path) + " line " + std::to_string(file->lines[i])
                                          : what + " pair " + std::to_string(i);
      throw ParseError("landmarks: " + where + ": " + problem,
                       Location{from_file ? file->path : what, from_file ? file->lines[i] : -1, -1, -1});
    };
    std::array<std::uint32_t, 2> v{};
    for (int k = 0; k < 2; ++k) {
      const ConnectedMesh& m = k == 0 ? a : b;
      const auto& of = k == 0 ? of_a : of_b;
      const std::int64_t p = pairs[i][static_cast<std::size_t>(k)];
      const char* side = k == 0 ? "A" : "B";
      if (p < 0 || static_cast<std::uint64_t>(p) >= of.size())
        fail(std::string(side) + "'s vertex " + std::to_string(p) + " is out of range: " + quote_input(m.source()) +
             " has " + std::to_string(of.size()) + " points");
      const std::uint32_t mv = of[static_cast<std::size_t>(p)];
      if (mv == UINT32_MAX)
        fail(std::string(side) + "'s vertex " + std::to_string(p) + " is used by no face of " + quote_input(m.source()));
      auto& used = k == 0 ? used_a : used_b;
      if (used[mv] != SIZE_MAX) {
        const std::size_t j = used[mv];
        fail(std::string(side) + "'s vertex " + std::to_string(p) + " is already in the pair " +
             (from_file ? "on line " + std::to_string(file->lines[j]) : std::to_string(j)));
      }
      used[mv] = i;
      v[static_cast<std::size_t>(k)] = mv;
    }
    out.push_back(v);
  }
  return out;
}

namespace {

// A surface in its principal frame: per vertex, coordinates along the
// axes (decreasing variance) over the root mean square radius.
struct Frame {
  Eigen::Vector3d centre;
  Eigen::Matrix3d axes;  // columns e1, e2, e3, a proper rotation
  double radius = 1;
  Eigen::Vector3d variance = Eigen::Vector3d::Zero();  // along e1, e2, e3 (decreasing)
  // Whether axis k is determined: its variance differs from the others' by
  // more than a tenth (on a body of revolution the two cross axes are not).
  bool determined(int k) const {
    for (int j = 0; j < 3; ++j)
      if (j != k && std::fabs(variance[k] - variance[j]) <= 0.1 * std::max(variance[k], variance[j])) return false;
    return true;
  }
};

Frame principal_frame(const SurfaceMesh& m) {
  std::vector<double> area(m.number_of_vertices(), 0.0);
  for (auto f : m.faces()) {
    auto h = m.halfedge(f);
    const auto &p = m.point(m.source(h)), &q = m.point(m.target(h)), &r = m.point(m.target(m.next(h)));
    const double A = std::sqrt(CGAL::squared_area(p, q, r)) / 3;
    for (auto v : CGAL::vertices_around_face(h, m)) area[v.idx()] += A;
  }
  double total = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    c += area[v.idx()] * Eigen::Vector3d(p.x(), p.y(), p.z());
    total += area[v.idx()];
  }
  if (!(total > 0)) {  // no area: equal weights
    std::fill(area.begin(), area.end(), 1.0);
    total = static_cast<double>(area.size());
    c.setZero();
    for (auto v : m.vertices()) c += Eigen::Vector3d(m.point(v).x(), m.point(v).y(), m.point(v).z());
  }
  c /= total;
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (auto v : m.vertices()) {
    const Eigen::Vector3d d = Eigen::Vector3d(m.point(v).x(), m.point(v).y(), m.point(v).z()) - c;
    C += area[v.idx()] * d * d.transpose();
  }
  C /= total;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Frame f;
  f.centre = c;
  // Eigen sorts eigenvalues increasingly: reverse for decreasing variance.
  for (int k = 0; k < 3; ++k) f.axes.col(k) = es.eigenvectors().col(2 - k), f.variance[k] = es.eigenvalues()[2 - k];
  if (f.axes.determinant() < 0) f.axes.col(2) = -f.axes.col(2);
  f.radius = std::sqrt(std::max(C.trace(), 1e-300));
  return f;
}

std::vector<Eigen::Vector3d> sample_in_frame(const SurfaceMesh& m, const Frame& f, std::size_t most) {
  std::vector<Eigen::Vector3d> s;
  const std::size_t n = m.number_of_vertices(), step = std::max<std::size_t>(1, n / most);
  for (std::size_t i = 0; i < n; i += step) {
    const auto& p = m.point(SurfaceMesh::Vertex_index(static_cast<std::uint32_t>(i)));
    s.push_back(f.axes.transpose() * (Eigen::Vector3d(p.x(), p.y(), p.z()) - f.centre) / f.radius);
  }
  return s;
}

double mean_nearest(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  double sum = 0;
  for (const auto& p : from) {
    double best = INFINITY;
    for (const auto& q : to) best = std::min(best, (p - q).squaredNorm());
    sum += std::sqrt(best);
  }
  return sum / static_cast<double>(std::max<std::size_t>(1, from.size()));
}

}  // namespace

std::vector<std::array<std::uint32_t, 2>> automatic_landmarks(const ConnectedMesh& a, const ConnectedMesh& b) {
  const Frame fa = principal_frame(a.mesh());
  Frame fb = principal_frame(b.mesh());
  const auto sa = sample_in_frame(a.mesh(), fa, 512);
  // The proper sign choices of B's axes: none, or two of them flipped.
  const std::array<std::array<double, 3>, 4> signs{{{1, 1, 1}, {-1, -1, 1}, {-1, 1, -1}, {1, -1, -1}}};
  double best = INFINITY;
  Eigen::Matrix3d axes = fb.axes;
  for (const auto& s : signs) {
    Frame f = fb;
    for (int k = 0; k < 3; ++k) f.axes.col(k) *= s[static_cast<std::size_t>(k)];
    const auto sb = sample_in_frame(b.mesh(), f, 512);
    const double d = mean_nearest(sa, sb) + mean_nearest(sb, sa);
    if (d < best - 1e-12) best = d, axes = f.axes;
  }
  fb.axes = axes;
  auto farthest = [](const SurfaceMesh& m, const Eigen::Vector3d& dir) {
    std::uint32_t arg = 0;
    double most = -INFINITY;
    for (auto v : m.vertices()) {
      const double x = dir.dot(Eigen::Vector3d(m.point(v).x(), m.point(v).y(), m.point(v).z()));
      if (x > most) most = x, arg = static_cast<std::uint32_t>(v.idx());
    }
    return arg;
  };
  // Only the axes determined on both surfaces (the cross axes of a body of
  // revolution point anywhere, and their extremities would pair arbitrary
  // points of its sides); all three if that leaves fewer than one.
  std::vector<int> axes_used;
  for (int k = 0; k < 3; ++k)
    if (fa.determined(k) && fb.determined(k)) axes_used.push_back(k);
  if (axes_used.empty()) axes_used = {0, 1, 2};
  std::vector<std::array<std::uint32_t, 2>> out;
  for (int k : axes_used)
    for (double s : {1.0, -1.0}) {
      const std::uint32_t va = farthest(a.mesh(), s * fa.axes.col(k)), vb = farthest(b.mesh(), s * fb.axes.col(k));
      bool repeats = false;
      for (const auto& p : out) repeats = repeats || p[0] == va || p[1] == vb;
      if (!repeats) out.push_back({va, vb});
    }
  return out;
}

std::array<double, 3> Similarity::apply(const std::array<double, 3>& p) const {
  std::array<double, 3> q{};
  for (int i = 0; i < 3; ++i) {
    q[static_cast<std::size_t>(i)] = translation[static_cast<std::size_t>(i)];
    for (int j = 0; j < 3; ++j) q[static_cast<std::size_t>(i)] += scale * rotation[i][j] * p[static_cast<std::size_t>(j)];
  }
  return q;
}

Similarity fit_similarity(const std::vector<std::array<double, 3>>& from, const std::vector<std::array<double, 3>>& to) {
  if (from.size() != to.size() || from.size() < 3)
    throw Unsupported("fit_similarity: " + std::to_string(from.size()) + " and " + std::to_string(to.size()) +
                      " points; a similarity fit needs at least 3 pairs");
  const auto n = static_cast<Eigen::Index>(from.size());
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) {
      src(k, i) = from[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
      dst(k, i) = to[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
    }
  const Eigen::Matrix4d T = Eigen::umeyama(src, dst, true);
  Similarity s;
  const Eigen::Matrix3d sR = T.topLeftCorner<3, 3>();
  s.scale = std::cbrt(sR.determinant());
  if (!(s.scale > 0) || !std::isfinite(s.scale)) {  // all points on one spot: no scale to fit
    s.scale = 1;
  }
  for (int i = 0; i < 3; ++i) {
    s.translation[static_cast<std::size_t>(i)] = T(i, 3);
    for (int j = 0; j < 3; ++j) s.rotation[i][j] = sR(i, j) / s.scale;
  }
  double before = 0, after = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const auto q = s.apply(from[i]);
    for (int k = 0; k < 3; ++k) {
      before += std::pow(from[i][static_cast<std::size_t>(k)] - to[i][static_cast<std::size_t>(k)], 2);
      after += std::pow(q[static_cast<std::size_t>(k)] - to[i][static_cast<std::size_t>(k)], 2);
    }
  }
  s.rms_before = std::sqrt(before / static_cast<double>(from.size()));
  s.rms_after = std::sqrt(after / static_cast<double>(from.size()));
  return s;
}

}  // namespace cutfold
