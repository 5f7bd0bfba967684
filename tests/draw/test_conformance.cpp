// One conformance test over every drawing algorithm: on generated discs
// (genus 0 to 6 opened, two sizes, shuffled and not) and on meshes of CGAL's
// data set, the drawing the pipeline returns is certified, the test-side
// independent checker (rationals, sharing no code with cutfold) agrees, the
// certificate names the drawing and its arithmetic, and on small discs a
// brute-force check of every pair of triangles finds no overlap.
#include <gtest/gtest.h>

#include <string>

#include "cutfold/pipeline.hpp"
#include "disc_map.hpp"
#include "generated.hpp"
#include "independent_checker.hpp"
#include "overlap_checker.hpp"

using namespace cutfold;

namespace {

class Conformance : public ::testing::TestWithParam<DrawingMethod> {};

void expect_conforms(const UnfoldResult& r, DrawingMethod m, bool closed) {
  EXPECT_TRUE(r.certificate.bijective);
  EXPECT_EQ(r.certificate.arithmetic, r.drawing.arithmetic) << "the certificate judged the drawing's own numbers";
  const bool lattice = m == DrawingMethod::Fpp || m == DrawingMethod::Schnyder || m == DrawingMethod::WeightedSchnyder ||
                       m == DrawingMethod::Btt;
  if (lattice) {
    EXPECT_EQ(r.drawing.arithmetic, "integer lattice");
  }
  if (m == DrawingMethod::Chiba) {
    EXPECT_EQ(r.drawing.arithmetic, r.drawing.exact_uv.empty() ? "double" : "bigfloat");
  }
  const checker::Verdict v = checker::check_map(obj_map(r.disc, r.drawing));  // on the exact numbers
  EXPECT_TRUE(v.bijective) << v.why;
  if (closed) {
    EXPECT_TRUE(v.surface_closed) << "the disc's faces close up on the surface (btt: a seam's two sides split alike)";
  }
  if (r.disc.triangles().size() <= 500) {
    EXPECT_TRUE(checker::brute_force_injective(small_map(r.disc, r.drawing)));
  }
}

}  // namespace

TEST_P(Conformance, GeneratedDiscsOfEveryGenus) {
  const DrawingMethod m = GetParam();
  for (int genus : {0, 1, 2, 4, 6})
    for (int resolution : {1, 2})
      for (std::uint64_t seed : {0u, 12345u}) {
        SCOPED_TRACE("genus " + std::to_string(genus) + " resolution " + std::to_string(resolution) + " seed " +
                     std::to_string(seed));
        PlateOptions p;
        p.genus = genus;
        p.resolution = resolution;
        p.seed = seed;
        UnfoldOptions o;
        o.draw.method = m;
        expect_conforms(unfold(ClosedMesh::from(build_surface(generate_plate_surface(p))), o), m, true);
      }
}

TEST_P(Conformance, MeshesOfCgalsDataSet) {
  const DrawingMethod m = GetParam();
  const std::string dir = CUTFOLD_DATA_DIR;
  for (const char* mesh : {"sphere.off", "elk.off", "mushroom.off", "cube.off"}) {
    SCOPED_TRACE(mesh);
    UnfoldOptions o;
    o.draw.method = m;
    expect_conforms(unfold(load_connected_mesh(dir + "/" + mesh), o), m, std::string(mesh) != "mushroom.off");
  }
}

INSTANTIATE_TEST_SUITE_P(EveryDrawing, Conformance,
                         ::testing::Values(DrawingMethod::Tutte, DrawingMethod::Optimized, DrawingMethod::Relax,
                                           DrawingMethod::Fpp, DrawingMethod::Schnyder,
                                           DrawingMethod::WeightedSchnyder, DrawingMethod::Chiba,
                                           DrawingMethod::Btt),
                         [](const ::testing::TestParamInfo<DrawingMethod>& i) {
                           std::string n = drawing_method_name(i.param);
                           for (char& c : n)
                             if (c == '-') c = '_';
                           return n;
                         });
