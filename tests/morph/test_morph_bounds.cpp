// The morph's bounds: a map that holds only in long big floats, and a
// common refinement far larger than its inputs, are refused before the
// overlay with a typed error giving the estimate, and nothing is written.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "cutfold/error.hpp"
#include "cutfold/morph/morph.hpp"
#include "shapes.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {

// A double cone over an m-gon: its two apexes are in m faces each, and
// every map draws their fans as long thin triangles.
ConnectedMesh bipyramid(int m) {
  PolygonSoup s;
  s.source = "bipyramid(" + std::to_string(m) + ")";
  const double pi = std::acos(-1.0);
  for (int k = 0; k < m; ++k) s.points.push_back({std::cos(2 * pi * k / m), std::sin(2 * pi * k / m), 0});
  s.points.push_back({0, 0, 1});
  s.points.push_back({0, 0, -1});
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    s.indices.insert(s.indices.end(), {a, b, c});
    s.offsets.push_back(static_cast<std::uint32_t>(s.indices.size()));
    s.polygon_line.push_back(-1);
  };
  const auto M = static_cast<std::uint32_t>(m);
  for (std::uint32_t k = 0; k < M; ++k) {
    tri(k, (k + 1) % M, M);
    tri((k + 1) % M, k, M + 1);
  }
  return ConnectedMesh::from(build_surface(s));
}

std::string message_of(const ConnectedMesh& a, const ConnectedMesh& b, const MorphOptions& o, const fs::path& dir) {
  try {
    morph(a, b, "a-b", dir.string(), o);
  } catch (const Unsupported& e) {
    return e.what();
  }
  return "";
}

TEST(MorphBounds, ARefinementFarLargerThanTheInputsIsRefusedUpFront) {
  const ConnectedMesh a = bipyramid(3000), b = ConnectedMesh::from(build_surface(capsule_soup(4.0, 40)));
  MorphOptions o;
  o.frames = 2;
  o.max_refinement_growth = 2;
  const fs::path dir = fs::temp_directory_path() / "cutfold-morph-bounds";
  fs::remove_all(dir);
  const std::string m = message_of(a, b, o, dir);
  EXPECT_NE(m.find("cross more than"), std::string::npos) << m;
  EXPECT_NE(m.find("--max-refinement-growth"), std::string::npos) << m;
  EXPECT_NE(m.find("in 3000 faces"), std::string::npos) << m;  // the fan's apex is named
  EXPECT_FALSE(fs::exists(dir)) << "nothing is written";
  fs::remove_all(dir);
}

TEST(MorphBounds, AMapBeyondTheOverlaysBitsIsRefusedUpFront) {
  // The uniform Tutte drawing of a bipyramid over 600 points on its own cut
  // holds only in big floats (512 bits); a bound of 256 refuses it, the default keeps it.
  const ConnectedMesh a = bipyramid(600), b = ConnectedMesh::from(build_surface(capsule_soup(3.0, 16)));
  MorphOptions o;
  o.frames = 2;
  o.unfold.draw.method = DrawingMethod::Tutte;
  o.unfold.draw.weights = TutteWeights::Uniform;
  o.seams = SeamMode::Independent;  // the paper's morph: each surface its own cut
  o.unfold.corners_for_chords = false;  // and its chords split (Figure 7), as the 512 bits were measured
  o.max_overlay_bits = 256;
  const fs::path dir = fs::temp_directory_path() / "cutfold-morph-bits";
  fs::remove_all(dir);
  const std::string m = message_of(a, b, o, dir);
  EXPECT_NE(m.find("-bit coordinates, beyond the overlay's limit of 256"), std::string::npos) << m;
  EXPECT_FALSE(fs::exists(dir));
  o.max_overlay_bits = MorphOptions{}.max_overlay_bits;
  o.self_intersections_up_to = 0;
  const MorphResult run = make_morph(a, b, o);
  EXPECT_FALSE(run.a.drawing.exact_uv.empty()) << "A's map is big-float, so the bound above was tested";
  EXPECT_TRUE(run.correspondence.holds);
  fs::remove_all(dir);
}

}  // namespace
