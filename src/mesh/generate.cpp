#include "cutfold/mesh/generate.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#include "cutfold/error.hpp"

namespace cutfold {

namespace {
// The plate's voxels: a W x H x D block with `genus` square holes through it.
struct Plate {
  const PlateOptions& o;
  int r, hole, wall, W, H, D;
  explicit Plate(const PlateOptions& opts)
      : o(opts), r(opts.resolution), hole(2 * r), wall(r),
        W(std::max(1, opts.genus) * (hole + wall) + wall - (opts.genus == 0 ? hole : 0)),
        H(opts.genus == 0 ? wall + 2 * r : hole + 2 * wall), D(2 * r) {}
  bool solid(int x, int y, int z) const {
    if (x < 0 || y < 0 || z < 0 || x >= W || y >= H || z >= D) return false;
    if (o.genus == 0) return true;
    if (y >= wall && y < wall + hole) {
      int xx = x - wall;
      if (xx >= 0 && xx % (hole + wall) < hole && xx / (hole + wall) < o.genus) return false;
    }
    return true;
  }
};

// For each voxel face between solid and empty, a quad whose corners run
// counter-clockwise seen from outside, split into two triangles (along a
// random diagonal with a seed); its corners are soup's points.
std::vector<std::array<std::uint32_t, 3>> voxel_boundary(const Plate& plate, PolygonSoup& soup, std::mt19937_64& rng) {
  const PlateOptions& o = plate.o;
  const int W = plate.W, H = plate.H, D = plate.D;
  auto solid = [&](int x, int y, int z) { return plate.solid(x, y, z); };
  std::map<std::array<int, 3>, std::uint32_t> index;
  auto vertex = [&](int x, int y, int z) {
    auto [it, inserted] = index.try_emplace({x, y, z}, static_cast<std::uint32_t>(soup.points.size()));
    if (inserted) soup.points.push_back({double(x), double(y), double(z)});
    return it->second;
  };
  std::vector<std::array<std::uint32_t, 3>> tris;
  static const int dirs[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  for (int x = 0; x < W; ++x)
    for (int y = 0; y < H; ++y)
      for (int z = 0; z < D; ++z) {
        if (!solid(x, y, z)) continue;
        for (const auto& d : dirs) {
          if (solid(x + d[0], y + d[1], z + d[2])) continue;
          int axis = d[0] ? 0 : d[1] ? 1 : 2;
          int sign = d[0] + d[1] + d[2];
          int u = (axis + 1) % 3, v = (axis + 2) % 3;
          std::array<int, 3> base{x, y, z};
          if (sign > 0) base[axis] += 1;
          std::array<std::array<int, 3>, 4> q;
          for (int k = 0; k < 4; ++k) {
            q[k] = base;
            int du = (k == 1 || k == 2), dv = (k >= 2);
            q[k][u] += du;
            q[k][v] += dv;
          }
          std::array<std::uint32_t, 4> id;
          for (int k = 0; k < 4; ++k) id[k] = vertex(q[k][0], q[k][1], q[k][2]);
          if (sign < 0) std::swap(id[1], id[3]);
          if (o.seed != 0 && (rng() & 1)) {
            tris.push_back({id[0], id[1], id[2]});
            tris.push_back({id[0], id[2], id[3]});
          } else {
            tris.push_back({id[0], id[1], id[3]});
            tris.push_back({id[1], id[2], id[3]});
          }
        }
      }
  return tris;
}

// Taubin smoothing (or plain Laplacian) over the vertex graph.
void smooth(std::vector<std::array<double, 3>>& P, const std::vector<std::array<std::uint32_t, 3>>& tris,
            const PlateOptions& o) {
  const std::size_t n = P.size();
  std::vector<std::vector<std::uint32_t>> nb(n);
  for (const auto& t : tris)
    for (int k = 0; k < 3; ++k) {
      nb[t[k]].push_back(t[(k + 1) % 3]);
      nb[t[(k + 1) % 3]].push_back(t[k]);
    }
  for (auto& l : nb) {
    std::sort(l.begin(), l.end());
    l.erase(std::unique(l.begin(), l.end()), l.end());
  }
  std::vector<std::array<double, 3>> Q(n);
  for (int it = 0; it < (o.taubin ? 2 : 1) * o.smoothing; ++it) {
    double f = !o.taubin ? 0.5 : it % 2 == 0 ? 0.5 : -0.53;
    for (std::size_t i = 0; i < n; ++i) {
      std::array<double, 3> c{0, 0, 0};
      for (auto j : nb[i])
        for (int k = 0; k < 3; ++k) c[k] += P[j][k];
      for (int k = 0; k < 3; ++k) Q[i][k] = P[i][k] + f * (c[k] / nb[i].size() - P[i][k]);
    }
    P.swap(Q);
  }
}

// Scaled into about [-1, 1] and, with a seed, jittered, relabelled and
// shuffled; the triangles written into the soup.
void finish(const Plate& plate, PolygonSoup& soup, std::vector<std::array<std::uint32_t, 3>>& tris,
            std::mt19937_64& rng) {
  const PlateOptions& o = plate.o;
  const int r = plate.r, W = plate.W, H = plate.H, D = plate.D;
  auto& P = soup.points;
  const std::size_t n = P.size();
  double scale = 2.0 / std::max({W, H, D});
  std::uniform_real_distribution<double> jitter(-0.05 / r, 0.05 / r);
  for (auto& p : P) {
    p = {(p[0] - W / 2.0) * scale, (p[1] - H / 2.0) * scale, (p[2] - D / 2.0) * scale};
    if (o.seed != 0)
      for (double& c : p) c += jitter(rng) * scale;
  }
  std::vector<std::uint32_t> label(n);
  std::iota(label.begin(), label.end(), 0u);
  if (o.seed != 0) {
    std::shuffle(label.begin(), label.end(), rng);
    std::shuffle(tris.begin(), tris.end(), rng);
    for (auto& t : tris) std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
  }
  std::vector<std::array<double, 3>> relabelled(n);
  for (std::size_t i = 0; i < n; ++i) relabelled[label[i]] = P[i];
  P.swap(relabelled);
  for (const auto& t : tris) {
    for (auto v : t) soup.indices.push_back(label[v]);
    soup.offsets.push_back(static_cast<std::uint32_t>(soup.indices.size()));
    soup.polygon_line.push_back(-1);
  }
  soup.point_line.assign(n, -1);
}
}  // namespace

PolygonSoup generate_plate_surface(const PlateOptions& o) {
  if (o.genus < 0 || o.resolution < 1)
    throw Unsupported("generate_plate_surface: expected genus >= 0 and resolution >= 1, found genus " +
                      std::to_string(o.genus) + ", resolution " + std::to_string(o.resolution));
  const Plate plate(o);
  PolygonSoup soup;
  soup.source = "plate(genus=" + std::to_string(o.genus) + ",resolution=" + std::to_string(o.resolution) +
                ",seed=" + std::to_string(o.seed) + ")";
  std::mt19937_64 rng(o.seed);
  std::vector<std::array<std::uint32_t, 3>> tris = voxel_boundary(plate, soup, rng);
  smooth(soup.points, tris, o);
  finish(plate, soup, tris, rng);
  return soup;
}

PolygonSoup double_torus() {
  PlateOptions o;
  o.genus = 2;
  o.resolution = 5;
  o.smoothing = 12;
  o.taubin = false;
  PolygonSoup s = generate_plate_surface(o);
  s.source = "double-torus (built in)";
  return s;
}

}  // namespace cutfold
