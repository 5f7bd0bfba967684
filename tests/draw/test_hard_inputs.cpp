// The precision ladder on generated hard inputs (benchmarks/hard): nested
// layers beyond what doubles hold, many chords, extreme coordinates. The
// written maps are judged by the independent checker from the files,
// exact side file included.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/error.hpp"
#include "cutfold/exact/dixon.hpp"
#include "cutfold/texture/texture.hpp"
#include "disc_map.hpp"
#include "hard_inputs.hpp"
#include "independent_checker.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {
// The paper's method: §2.1's cut, uniform Tutte; the precision ladder's ground.
UnfoldOptions paper_method() {
  UnfoldOptions o;
  o.cut.method = CutMethod::Paper;
  o.draw.method = DrawingMethod::Tutte;
  o.draw.weights = TutteWeights::Uniform;
  return o;
}
}  // namespace

TEST(HardInputs, DefaultHoldsAClosedTubeInDoublesWhereThePaperNeedsBigFloats) {
  // The paper's slit at one end of a tube of 300 rings nests the rings in
  // uniform Tutte's drawing beyond what doubles hold; the default's slit
  // runs along the tube and its map is certified in doubles and float32.
  ClosedMesh m = ClosedMesh::from(build_surface(hard::closed_tube(300, 6, 0.5)));
  UnfoldResult paper = unfold(m, paper_method());
  ASSERT_TRUE(paper.certificate.bijective);
  EXPECT_FALSE(paper.double_certificate.bijective);
  EXPECT_EQ(paper.drawing.arithmetic, "bigfloat");
  fs::path dir = fs::temp_directory_path() / ("cutfold-tube-" + std::to_string(::getpid()));
  TextureOptions o;
  o.picture_size = 64;
  TextureResult run = texture(m, "tube", dir.string(), o);
  EXPECT_EQ(run.result.drawing.arithmetic, "double");
  EXPECT_TRUE(run.exact_uv_path.empty());
  EXPECT_TRUE(run.result.float32_bijective);
  EXPECT_EQ(run.result.quality.starved_faces, 0u);
  auto v = checker::check_map(checker::read_obj_map(run.obj_path, run.exact_uv_path));
  EXPECT_TRUE(v.bijective) << v.why;
  fs::remove_all(dir);
}

TEST(HardInputs, DefaultHoldsNestedLayersInDoublesAndFloat32) {
  // Where the paper's method needs big floats (k >= 40), the default's cut
  // and optimizer give a map certified in doubles and in float32.
  for (int k : {40, 120}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    ClosedMesh m = ClosedMesh::from(build_surface(hard::nested_squares_sphere(k)));
    fs::path dir = fs::temp_directory_path() / ("cutfold-hard-default-" + std::to_string(::getpid()));
    TextureOptions o;
    o.picture_size = 64;
    TextureResult run = texture(m, "nested", dir.string(), o);
    ASSERT_TRUE(run.result.certificate.bijective);
    EXPECT_EQ(run.result.drawing.arithmetic, "double");
    EXPECT_TRUE(run.exact_uv_path.empty());
    EXPECT_TRUE(run.result.float32_bijective);
    EXPECT_TRUE(std::isfinite(run.result.quality.l2_stretch));
    auto v = checker::check_map(checker::read_obj_map(run.obj_path, ""));
    EXPECT_TRUE(v.bijective) << v.why;
    fs::remove_all(dir);
  }
}

TEST(HardInputs, NestedLayersNeedBigFloatsAndCertify) {
  for (int k : {20, 40, 120}) {
    SCOPED_TRACE("k = " + std::to_string(k));
    ClosedMesh m = ClosedMesh::from(build_surface(hard::nested_squares_sphere(k)));
    fs::path dir = fs::temp_directory_path() / ("cutfold-hard-" + std::to_string(::getpid()) + "-" + std::to_string(k));
    TextureOptions o;
    o.unfold = paper_method();
    o.picture_size = 64;
    TextureResult run = texture(m, "nested", dir.string(), o);
    ASSERT_TRUE(run.result.certificate.bijective);
    if (k >= 40) {
      EXPECT_EQ(run.result.drawing.arithmetic, "bigfloat");
      EXPECT_FALSE(run.result.double_certificate.bijective) << "doubles were expected to fail at k = " << k;
      ASSERT_FALSE(run.exact_uv_path.empty());
    }
    auto v = checker::check_map(checker::read_obj_map(run.obj_path, run.exact_uv_path));
    EXPECT_TRUE(v.bijective) << v.why;
    fs::remove_all(dir);
  }
}

namespace {
// The independent checker's verdict on a map unfold returned, beside the
// pipeline's own certificate.
void expect_checked(const UnfoldResult& r) {
  EXPECT_TRUE(r.certificate.bijective);
  const checker::Verdict v = checker::check_map(obj_map(r.disc, r.drawing));
  EXPECT_TRUE(v.bijective) << v.why;
}
}  // namespace

TEST(HardInputs, ChordStripIsSplitEverywhere) {
  Disc d = hard::chord_strip_disc(50);
  ChordSplitResult s = split_chords(d);
  EXPECT_EQ(s.chords_split, 99u);
  BoundaryPlacement p = place_boundary(s.disc, BoundaryShape::Square);
  const Drawing drawn = tutte_drawing(s.disc, p, TutteWeights::Uniform);
  EXPECT_TRUE(certify_drawing(s.disc, drawn).bijective);
  const checker::Verdict v = checker::check_map(obj_map(s.disc, drawn));
  EXPECT_TRUE(v.bijective) << v.why;
}

TEST(HardInputs, ExtremeCoordinatesAndWeights) {
  for (auto w : {TutteWeights::Uniform, TutteWeights::Length, TutteWeights::MeanValue, TutteWeights::Stretch,
                 TutteWeights::StretchOnce}) {
    SCOPED_TRACE(weights_name(w));
    UnfoldOptions o;
    o.draw.weights = w;
    for (const auto& soup : {hard::transformed_plate(1, 1, 1, 1e9, "offset"),
                             hard::transformed_plate(1e-12, 1e-12, 1e-12, 0, "scaled"),
                             hard::transformed_plate(1, 1, 1e-6, 0, "slivers")}) {
      SCOPED_TRACE(soup.source);
      expect_checked(unfold(ClosedMesh::from(build_surface(soup)), o));
    }
  }
}

// Found by the fuzzer: a vertex at -1e308 overflowed the weights into an
// internal error; such scales are refused up front with a typed error.
TEST(HardInputs, ScalesBeyondDoublesAreRefusedNotCrashed) {
  EXPECT_THROW(unfold(ClosedMesh::from(build_surface(hard::transformed_plate(1e300, 1, 1, 0, "huge")))), Unsupported);
  EXPECT_THROW(unfold(ClosedMesh::from(build_surface(hard::transformed_plate(1e-300, 1e-300, 1e-300, 0, "tiny")))),
               Unsupported);
  expect_checked(unfold(ClosedMesh::from(build_surface(hard::transformed_plate(1e-50, 1e-50, 1e-50, 0, "small")))));
  expect_checked(unfold(ClosedMesh::from(build_surface(hard::transformed_plate(1e50, 1e50, 1e50, 0, "big")))));
}

// Found by the fuzzer: a tetrahedron with two vertices at one point made the
// mean value system singular, an internal error. Geometric weights that are
// singular on a degenerate surface are an input property (unsupported), and
// the default drawing falls back to uniform weights.
TEST(HardInputs, CoincidentVerticesFallBackToUniformWeights) {
  const std::string off = "OFF\n4 4 0\n0 1 0\n0 1 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  auto mesh = [&] { return ClosedMesh::from(build_surface(parse_polygon_soup("dup.off", off))); };
  expect_checked(unfold(mesh()));
  UnfoldOptions mv;
  mv.draw.method = DrawingMethod::Tutte;
  mv.draw.weights = TutteWeights::MeanValue;
  // With every chord split (the paper's Figure 7) the midpoints are interior
  // vertices whose mean value rows are singular; with the corners chosen
  // instead, this disc has no interior vertex and no system to solve.
  mv.corners_for_chords = false;
  EXPECT_THROW(unfold(mesh(), mv), Unsupported);
}

TEST(HardInputs, HighValenceVertex) {
  expect_checked(unfold(ClosedMesh::from(build_surface(hard::bipyramid(400)))));
}

TEST(HardInputs, EachRunReplacesEveryFileOfItsName) {
  // Three runs for one NAME in one folder: the paper's method (big floats,
  // a side file), the default (doubles: the side file must go), and the
  // paper's method with the ladder cut off after doubles (not certified:
  // only the certificate may remain, every earlier map must go).
  ClosedMesh m = ClosedMesh::from(build_surface(hard::nested_squares_sphere(60)));
  fs::path dir = fs::temp_directory_path() / ("cutfold-nomap-" + std::to_string(::getpid()));
  auto read = [&](const char* f) {
    std::ifstream in(dir / f);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  auto no_staging_left = [&] {
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".cutfold-"), std::string::npos) << "left: " << e.path();
  };
  TextureOptions o;
  o.picture_size = 64;
  o.unfold = paper_method();
  TextureResult big = texture(m, "nested", dir.string(), o);
  ASSERT_FALSE(big.exact_uv_path.empty()) << "the paper's method was expected to need big floats here";
  EXPECT_TRUE(fs::exists(dir / "nested.exact-uv.txt"));

  o.unfold = UnfoldOptions{};
  TextureResult doubles = texture(m, "nested", dir.string(), o);
  ASSERT_TRUE(doubles.exact_uv_path.empty());
  EXPECT_FALSE(fs::exists(dir / "nested.exact-uv.txt")) << "a side file of the earlier run was left";
  EXPECT_NE(read("nested.certificate.json").find("\"exact_uv_file\": null"), std::string::npos);
  no_staging_left();

  o.unfold = paper_method();
  o.unfold.draw.max_bits = 64;  // no refinement rung
  o.unfold.draw.exact_rung = false;
  EXPECT_THROW(texture(m, "nested", dir.string(), o), NotCertified);
  EXPECT_NE(read("nested.certificate.json").find("\"bijective\": false"), std::string::npos);
  for (const char* f : {"nested.obj", "nested.mtl", "nested.png", "nested_texture.png", "nested.exact-uv.txt"})
    EXPECT_FALSE(fs::exists(dir / f)) << f << " of an earlier run sits beside a certificate saying not bijective";
  no_staging_left();
  fs::remove_all(dir);
}

TEST(HardInputs, ExactRungCertifiesWhereRefinementIsSkipped) {
  for (auto w : {TutteWeights::Uniform, TutteWeights::MeanValue}) {
    SCOPED_TRACE(weights_name(w));
    ClosedMesh m = ClosedMesh::from(build_surface(hard::nested_squares_sphere(w == TutteWeights::Uniform ? 40 : 50)));
    fs::path dir = fs::temp_directory_path() / ("cutfold-exact-" + std::to_string(::getpid()));
    TextureOptions o;
    o.unfold = paper_method();
    o.unfold.draw.max_bits = 64;  // no refinement rung: doubles, then the exact rung
    o.unfold.draw.weights = w;
    o.picture_size = 64;
    TextureResult run = texture(m, "nested", dir.string(), o);
    ASSERT_TRUE(run.result.certificate.bijective);
    // The input is chosen so that doubles fail: the exact rung must be what certified.
    ASSERT_FALSE(run.result.drawn.ladder.front().bijective);
    EXPECT_EQ(run.result.drawn.ladder.back().arithmetic, "rational");
    auto v = checker::check_map(checker::read_obj_map(run.obj_path, run.exact_uv_path));
    EXPECT_TRUE(v.bijective) << v.why;
    fs::remove_all(dir);
  }
}

TEST(HardInputs, ExactSolverAgreesWithRefinementAndRefusesHugeAnswers) {
  Disc d = split_chords(hard::nested_squares_disc(25)).disc;
  BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
  TutteSolver s(d, p, TutteWeights::Uniform);
  Drawing exact = s.exact_drawing();
  Drawing refined = s.refine(s.solve_double(), 512);
  // The refined solution is within 2^-400 of the exact one, which is
  // rounded at exact.bits.
  const long tol = std::min(exact.bits, 400) - 2;
  for (std::size_t v = 0; v < d.vertex_count(); ++v)
    for (int k = 0; k < 2; ++k) {
      mpq_class a = mpq_class(exact.exact_uv[v][k].mantissa), b = mpq_class(refined.exact_uv[v][k].mantissa);
      auto scale = [](mpq_class q, long e) {
        if (e >= 0) return mpq_class(q * mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(e)));
        return mpq_class(q / mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(-e)));
      };
      mpq_class diff = abs(scale(a, exact.exact_uv[v][k].exponent) - scale(b, refined.exact_uv[v][k].exponent));
      EXPECT_LT(diff, mpq_class(1, mpz_class(1) << static_cast<mp_bitcnt_t>(tol)));
    }
  // An integer system whose answer would be too large is refused up front.
  IntegerSystem big;
  big.n = 2;
  big.rows = {{{0, mpz_class(1) << 4000}, {1, 1}}, {{0, 1}, {1, mpz_class(1) << 4000}}};
  big.rhs = {{mpz_class(1), mpz_class(1)}, {mpz_class(1), mpz_class(1)}};
  EXPECT_THROW(solve_exact(big, {0, 1}, 1e3), Unsupported);
  // And a small one is solved exactly: [[2,1],[1,3]] x = [1, 2] -> x = (1/5, 3/5).
  IntegerSystem small;
  small.n = 2;
  small.rows = {{{0, 2}, {1, 1}}, {{0, 1}, {1, 3}}};
  small.rhs = {{mpz_class(1), mpz_class(0)}, {mpz_class(2), mpz_class(0)}};
  ExactSolution x = solve_exact(small, {1, 0});
  EXPECT_EQ(mpq_class(x.numerator[0][0], x.denominator), mpq_class(1, 5));
  EXPECT_EQ(mpq_class(x.numerator[1][0], x.denominator), mpq_class(3, 5));
  EXPECT_EQ(x.numerator[0][1], 0);
}
