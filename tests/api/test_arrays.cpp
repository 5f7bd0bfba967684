// The array entry points of cutfold.hpp: the same validation and typed
// errors as the readers, and the same map as from the file.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "disc_map.hpp"
#include "cutfold/stages.hpp"

using namespace cutfold;

namespace {
const std::vector<std::array<double, 3>> kV{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
const std::vector<std::array<std::int64_t, 3>> kF{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                                  {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

template <typename E, typename Fn>
E thrown(Fn&& fn) {
  try {
    fn();
  } catch (const E& e) {
    return e;
  }
  ADD_FAILURE() << "no error of the expected kind";
  return E("");
}
}  // namespace

TEST(Arrays, AnOctahedronMapsAndCertifies) {
  const UnfoldResult r = unfold(mesh_from_arrays(kV, kF, "octahedron"));
  EXPECT_TRUE(r.certificate.bijective);
  const checker::Verdict v = checker::check_map(obj_map(r.disc, r.drawing));  // independent of the library
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_EQ(r.disc.data().input_vertex.size(), r.disc.data().points.size());
  EXPECT_STREQ(version(), "0.2.0");
}

TEST(Arrays, BadInputGetsTheReadersTypedErrors) {
  auto bad_index = kF;
  bad_index[3][1] = 6;
  const BadIndex bi = thrown<BadIndex>([&] { mesh_from_arrays(kV, bad_index, "m"); });
  EXPECT_EQ(bi.where().face, 3);
  EXPECT_NE(std::string(bi.what()).find("face 3"), std::string::npos) << bi.what();
  auto negative = kF;
  negative[0][0] = -1;
  EXPECT_THROW(mesh_from_arrays(kV, negative), BadIndex);
  auto nan = kV;
  nan[2][1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(thrown<NonFinite>([&] { mesh_from_arrays(nan, kF); }).where().vertex, 2);
  auto repeated = kF;
  repeated[0] = {0, 0, 4};
  EXPECT_THROW(mesh_from_arrays(kV, repeated), DegenerateFace);
  auto doubled = kF;
  doubled.push_back(kF[0]);
  EXPECT_THROW(mesh_from_arrays(kV, doubled), Error);  // a face twice: not a manifold
  EXPECT_THROW(mesh_from_arrays(kV, {}), EmptyMesh);
  auto two = kV;
  for (const auto& p : kV) two.push_back({p[0] + 5, p[1], p[2]});
  auto faces = kF;
  for (const auto& t : kF) faces.push_back({t[0] + 6, t[1] + 6, t[2] + 6});
  EXPECT_THROW(mesh_from_arrays(two, faces), NotConnected);
}

TEST(Arrays, AUvMapFromArraysIsCertifiedOrRefused) {
  const std::vector<std::array<double, 2>> uv{{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  const std::vector<std::array<double, 3>> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}};
  std::vector<std::array<std::int64_t, 3>> f{{0, 1, 2}, {1, 3, 2}};
  EXPECT_TRUE(certify_uv_map(uv_map_from_arrays(v, f, uv, f)).injective);
  auto flipped = f;
  std::swap(flipped[1][0], flipped[1][1]);
  EXPECT_FALSE(certify_uv_map(uv_map_from_arrays(v, f, uv, flipped)).injective);
  EXPECT_THROW(uv_map_from_arrays(v, f, uv, {f[0]}), Unsupported);
  auto out_of_range = f;
  out_of_range[1][2] = 4;
  EXPECT_EQ(thrown<BadIndex>([&] { uv_map_from_arrays(v, f, uv, out_of_range); }).where().face, 1);
}
