// Lattice drawings of discs (de Fraysseix-Pach-Pollack, Schnyder uniform
// and area-weighted): certified, on the stated grid, and judged by checkers
// that share no code with cutfold
// (the disc and simple-boundary check of independent_checker on rationals,
// and every pair of triangles clipped exactly on small discs).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/draw/lattice.hpp"
#include "cutfold/pipeline.hpp"
#include "cutfold/texture/texture.hpp"
#include "disc_map.hpp"
#include "generated.hpp"
#include "independent_checker.hpp"
#include "overlap_checker.hpp"

using namespace cutfold;


TEST(Fpp, DiscsOfEveryGenusAreCertifiedOnTheGrid) {
  for (int genus = 0; genus <= 6; ++genus)
    for (int resolution : {1, 2})
      for (std::uint64_t seed : {1u, 7u}) {
        SCOPED_TRACE("genus " + std::to_string(genus) + " resolution " + std::to_string(resolution) + " seed " +
                     std::to_string(seed));
        Disc disc = split_chords(opened_plate(genus, resolution, seed)).disc;
        LatticeStats st;
        Drawing d = fpp_drawing(disc, &st);
        EXPECT_EQ(d.arithmetic, "integer lattice");
        EXPECT_TRUE(certify_drawing(disc, d, nullptr).bijective);
        const std::size_t n = disc.vertex_count() + 1;  // with the apex
        EXPECT_LE(st.grid_width, 2 * n - 4);
        EXPECT_LE(st.grid_height, n - 2);
        for (const auto& p : d.uv) {
          // On the lattice: integer after undoing the power-of-two scaling.
          const double x = std::ldexp(p[0], st.scale_exponent), y = std::ldexp(p[1], st.scale_exponent_y);
          EXPECT_EQ(x, std::floor(x));
          EXPECT_EQ(y, std::floor(y));
          EXPECT_GE(p[0], 0.0);
          EXPECT_LE(p[1], 1.0);
        }
        const checker::Verdict v = checker::check_map(obj_map(disc, d));
        EXPECT_TRUE(v.bijective) << v.why;
      }
}

TEST(Schnyder, DiscsOfEveryGenusAreCertifiedOnTheGrid) {
  for (SchnyderWeights w : {SchnyderWeights::Vertices, SchnyderWeights::Faces, SchnyderWeights::Area})
    for (int genus = 0; genus <= 6; ++genus)
      for (int resolution : {1, 2})
        for (std::uint64_t seed : {1u, 7u}) {
          SCOPED_TRACE(std::string(w == SchnyderWeights::Area ? "area" : w == SchnyderWeights::Faces ? "faces" : "vertices") +
                       ", genus " + std::to_string(genus) +
                       " resolution " + std::to_string(resolution) + " seed " + std::to_string(seed));
          Disc disc = split_chords(opened_plate(genus, resolution, seed)).disc;
          LatticeStats st;
          Drawing d = schnyder_drawing(disc, w, &st);
          EXPECT_EQ(d.arithmetic, "integer lattice");
          EXPECT_TRUE(certify_drawing(disc, d, nullptr).bijective);
          const std::size_t n = disc.vertex_count() + 1;  // with the apex
          if (w != SchnyderWeights::Area) {
            EXPECT_EQ(st.total_weight, 2 * n - 5) << "every inner face weighs 1";
          } else {
            EXPECT_LE(st.total_weight, std::uint64_t{1} << 20) << "area weights keep W within 2^20 below 2^16 vertices";
            EXPECT_GT(st.total_weight, std::uint64_t{1} << 19);
          }
          EXPECT_LE(st.grid_width, st.total_weight);
          EXPECT_LE(st.grid_height, st.total_weight);
          if (w == SchnyderWeights::Vertices) {
            EXPECT_LE(st.grid_width, n - 2) << "Schnyder's (n - 2) x (n - 2) grid";
            EXPECT_LE(st.grid_height, n - 2);
          }
          for (const auto& p : d.uv) {
            const double x = std::ldexp(p[0], st.scale_exponent), y = std::ldexp(p[1], st.scale_exponent_y);
            EXPECT_EQ(x, std::floor(x));
            EXPECT_EQ(y, std::floor(y));
            EXPECT_GE(p[0], 0.0);
            EXPECT_GE(p[1], 0.0);
            EXPECT_LE(p[0], 1.0);
            EXPECT_LE(p[1], 1.0);
            // Inside the outer triangle (0, 0), (W, 0), (0, W): x + y <= W, in lattice units.
            if (!st.mirrored && w != SchnyderWeights::Vertices) {
              EXPECT_LE(x + y, static_cast<double>(st.total_weight));
            }
          }
          const checker::Verdict v = checker::check_map(obj_map(disc, d));
          EXPECT_TRUE(v.bijective) << v.why;
        }
}

TEST(Schnyder, SmallDiscsHaveNoOverlappingPairByBruteForce) {
  for (SchnyderWeights w : {SchnyderWeights::Vertices, SchnyderWeights::Faces, SchnyderWeights::Area})
    for (int genus = 0; genus <= 2; ++genus) {
      SCOPED_TRACE(genus);
      Disc disc = split_chords(opened_plate(genus, 1, 5)).disc;
      Drawing d = schnyder_drawing(disc, w);
      EXPECT_TRUE(checker::brute_force_injective(small_map(disc, d)));
    }
}

TEST(Schnyder, MapsOfCgalMeshesAreCertifiedThroughThePipeline) {
  const std::string dir = CUTFOLD_DATA_DIR;
  for (const char* mesh : {"elk.off", "cow.off", "cheese.off", "mushroom.off"})
    for (DrawingMethod m : {DrawingMethod::Schnyder, DrawingMethod::WeightedSchnyder}) {
      SCOPED_TRACE(std::string(mesh) + " " + drawing_method_name(m));
      UnfoldOptions o;
      o.draw.method = m;
      const UnfoldResult r = unfold(load_connected_mesh(dir + "/" + mesh), o);
      EXPECT_TRUE(r.certificate.bijective);
      EXPECT_TRUE(r.float32_bijective);
      EXPECT_EQ(r.drawing.arithmetic, "integer lattice");
      const checker::Verdict v = checker::check_map(obj_map(r.disc, r.drawing));
      EXPECT_TRUE(v.bijective) << v.why;
    }
}

TEST(Fpp, SmallDiscsHaveNoOverlappingPairByBruteForce) {
  for (int genus = 0; genus <= 2; ++genus) {
    SCOPED_TRACE(genus);
    Disc disc = split_chords(opened_plate(genus, 1, 3)).disc;
    Drawing d = fpp_drawing(disc);
    EXPECT_TRUE(checker::brute_force_injective(small_map(disc, d)));
  }
}

TEST(Fpp, TextureWritesACertifiedLatticeMapAndItsPicture) {
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("cutfold-fpp-" + std::to_string(::getpid()));
  TextureOptions o;
  o.unfold.draw.method = DrawingMethod::Fpp;
  o.picture_size = 64;
  PlateOptions p;
  p.genus = 3;
  TextureResult run = texture(ClosedMesh::from(build_surface(generate_plate_surface(p))), "plate", dir.string(), o);
  EXPECT_TRUE(run.result.certificate.bijective);
  EXPECT_EQ(run.result.certificate.arithmetic, "integer lattice");
  EXPECT_TRUE(run.result.float32_written) << "lattice coordinates below 2^24 are float32 values";
  const checker::Verdict v = checker::check_map(checker::read_obj_map(run.obj_path));
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_TRUE(fs::exists(dir / "plate.drawing.png"));
  std::ifstream svg(dir / "plate.drawing.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), {});
  EXPECT_EQ(text.rfind("<svg", 0), 0u);
  EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')),
            run.result.disc.triangles().size() + 7)
      << "one polygon per face, plus the frame";
  fs::remove_all(dir);
}
