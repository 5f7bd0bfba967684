// certify_uv_map against a brute-force checker that shares no code with it,
// on thousands of generated small maps, half of them broken on purpose;
// then on cutfold's own outputs and through the command.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "cutfold/certify/uv_map.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/error.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/texture/texture.hpp"
#include "overlap_checker.hpp"

using namespace cutfold;

namespace {

struct Builder {
  UvMap map;
  checker::SmallMap small;
  std::uint32_t next_v = 0;

  std::uint32_t add_point(double u, double v, std::uint32_t pos) {
    map.uv.push_back({u, v});
    small.uv.push_back({mpq_class(u), mpq_class(v)});
    if (pos >= map.positions.size()) map.positions.resize(pos + 1, {0, 0, 0});
    return static_cast<std::uint32_t>(map.uv.size() - 1);
  }
  void add_face(std::array<std::uint32_t, 3> t, std::array<std::uint32_t, 3> v) {
    map.add_polygon({t[0], t[1], t[2]}, {v[0], v[1], v[2]}, static_cast<std::int64_t>(map.polygon_line.size()) + 1);
    small.uv_faces.push_back({int(t[0]), int(t[1]), int(t[2])});
    small.v_faces.push_back({int(v[0]), int(v[1]), int(v[2])});
  }
  // A k x k grid chart at (x0, y0) with cell size h, jittered by multiples
  // of h/64 (exact in doubles and rationals); returns its vt indices.
  std::vector<std::uint32_t> chart(int k, double x0, double y0, double h, std::mt19937_64& rng, bool mirror) {
    std::vector<std::uint32_t> id((k + 1) * (k + 1));
    for (int i = 0; i <= k; ++i)
      for (int j = 0; j <= k; ++j) {
        double jx = (static_cast<int>(rng() % 17) - 8) * h / 64, jy = (static_cast<int>(rng() % 17) - 8) * h / 64;
        double x = i * h + jx, y = j * h + jy;
        if (mirror) x = -x;
        id[i * (k + 1) + j] = add_point(x0 + x, y0 + y, next_v);
        ++next_v;
      }
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        auto a = id[i * (k + 1) + j], b = id[(i + 1) * (k + 1) + j], c = id[(i + 1) * (k + 1) + j + 1],
             d = id[i * (k + 1) + j + 1];
        // vt index = v index within the builder (each point its own surface vertex)
        if ((i + j) % 2) {
          add_face({a, b, c}, {a, b, c});
          add_face({a, c, d}, {a, c, d});
        } else {
          add_face({a, b, d}, {a, b, d});
          add_face({b, c, d}, {b, c, d});
        }
      }
    return id;
  }
};

}  // namespace

TEST(CertifyUvMap, AgreesWithBruteForceOnThousandsOfSmallMaps) {
  std::mt19937_64 rng(2026);
  std::size_t injective = 0, broken = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial) + " kind " + std::to_string(trial % 7));
    Builder b;
    const int kind = trial % 7;
    const int k = 1 + static_cast<int>(rng() % 2);
    const bool mirror = rng() % 4 == 0;
    switch (kind) {
      case 0:  // one valid chart
        b.chart(k, 0, 0, 1.0 / 8, rng, mirror);
        break;
      case 1:  // two charts apart
        b.chart(k, 0, 0, 1.0 / 8, rng, mirror);
        b.chart(k, 1, 0, 1.0 / 8, rng, !mirror);
        break;
      case 2: {  // a vertex pushed across an edge
        auto id = b.chart(2, 0, 0, 1.0 / 8, rng, mirror);
        auto& c = b.map.uv[id[4]];
        static const int neighbours[4] = {1, 3, 5, 7};  // of the centre (1,1) in a 3 x 3 grid
        const auto n = b.map.uv[id[neighbours[rng() % 4]]];
        c = {2 * n[0] - c[0], 2 * n[1] - c[1]};
        b.small.uv[id[4]] = {mpq_class(c[0]), mpq_class(c[1])};
        break;
      }
      case 3: {  // a fan whose boundary winds twice (every face positive)
        const int n = 6 + 2 * static_cast<int>(rng() % 3);
        std::uint32_t centre = b.add_point(0, 0, b.next_v++);
        std::vector<std::uint32_t> ring;
        for (int i = 0; i < n; ++i) {
          double a = 4 * 3.141592653589793 * i / n;
          double r = (i % 2 ? 0.5 : 0.75);
          double u = std::round(r * std::cos(a) * 1024) / 1024, v = std::round(r * std::sin(a) * 1024) / 1024;
          ring.push_back(b.add_point(u, v, b.next_v++));
        }
        for (int i = 0; i < n; ++i) {
          auto p = ring[i], q = ring[(i + 1) % n];
          b.add_face({centre, p, q}, {centre, p, q});
        }
        break;
      }
      case 4:  // two charts overlapping
        b.chart(k, 0, 0, 1.0 / 8, rng, false);
        b.chart(k, 1.0 / 16, 1.0 / 32, 1.0 / 8, rng, false);
        break;
      case 5: {  // a zero-area sliver: one corner exactly between the other two
        b.chart(1, 0, 0, 1.0 / 8, rng, mirror);
        const std::array<std::uint32_t, 3> t{b.map.corner_vt[0], b.map.corner_vt[1], b.map.corner_vt[2]};
        auto& p = b.map.uv[t[0]];
        const auto &q = b.map.uv[t[1]], &r = b.map.uv[t[2]];
        p = {0.5 * (q[0] + r[0]), 0.5 * (q[1] + r[1])};
        b.small.uv[t[0]] = {mpq_class(p[0]), mpq_class(p[1])};
        break;
      }
      case 6: {  // two charts touching at one point that is two surface points
        auto first = b.chart(1, 0, 0, 1.0 / 8, rng, false);
        const auto corner = b.map.uv[first[3]];  // grid (1,1)
        auto second = b.chart(1, corner[0], corner[1], 1.0 / 8, rng, false);
        // Move the second chart's (0,0) exactly onto the first's (1,1).
        b.map.uv[second[0]] = corner;
        b.small.uv[second[0]] = {mpq_class(corner[0]), mpq_class(corner[1])};
        break;
      }
    }
    b.map.source = "generated";
    bool expected = checker::brute_force_injective(b.small);
    UvMapVerdict v = certify_uv_map(b.map);
    ASSERT_EQ(v.injective, expected);
    (expected ? injective : broken) += 1;
  }
  EXPECT_GT(injective, 700u);
  EXPECT_GT(broken, 1200u);
}

TEST(CertifyUvMap, CutfoldsOwnOutputsCertifyAndTheLadderSideFileIsRead) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("cutfold-uv-" + std::to_string(::getpid()));
  ClosedMesh m = ClosedMesh::from(build_surface(double_torus()));
  TextureOptions o;
  o.picture_size = 64;
  TextureRun run = texture(m, "dt", dir.string(), o);
  UvMap map = read_uv_map(run.obj_path);
  UvMapVerdict v = certify_uv_map(map);
  EXPECT_TRUE(v.injective);
  ASSERT_EQ(v.charts.size(), 1u);
  EXPECT_TRUE(v.charts[0].is_disc);
  EXPECT_TRUE(v.charts[0].boundary_simple);
  // A hand-made side file that moves vertex 0 onto vertex 1 exactly.
  std::ofstream side(dir / "bad.txt");
  side << "cutfold exact-uv 1\nvertices " << map.uv.size() << "\n";
  for (std::size_t i = 0; i < map.uv.size(); ++i) {
    const auto& p = map.uv[i == 0 ? 1 : i];
    side << dyadic_text(dyadic_from_double(p[0])) << " " << dyadic_text(dyadic_from_double(p[1])) << "\n";
  }
  side.close();
  read_exact_uv((dir / "bad.txt").string(), map);
  EXPECT_FALSE(certify_uv_map(map).injective);
  fs::remove_all(dir);
}

TEST(CertifyUvMap, FacesWithoutTextureCoordinatesAreRejected) {
  namespace fs = std::filesystem;
  fs::path f = fs::temp_directory_path() / ("cutfold-notex-" + std::to_string(::getpid()) + ".obj");
  std::ofstream(f) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  try {
    read_uv_map(f.string());
    FAIL();
  } catch (const Unsupported& e) {
    EXPECT_EQ(e.where().line, 4);
  }
  fs::remove(f);
}
