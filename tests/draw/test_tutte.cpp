// The Tutte system's carried elimination order (TutteOrder), the held
// factorization of a growing cut's discs (GrowingCutTutte), and the
// optimizer's face pattern with its vertex-level order, judged by checks
// written here from the definitions: every interior vertex at the mean of
// its neighbours, the independent checker's bijectivity, and the set of
// coordinate pairs that share a face, enumerated face by face.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "cutfold/draw/detail/rest_shapes.hpp"
#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/growing_cut_tutte.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/mesh/surface.hpp"
#include "disc_map.hpp"
#include "generated.hpp"
#include "shapes.hpp"
#include "independent_checker.hpp"

using namespace cutfold;

namespace {
struct Placed {
  Disc disc;
  BoundaryPlacement placement;
};

Placed place(const ConnectedMesh& m, const CutGraph& cut) {
  Disc d = split_chords(open_along_cut(m, cut)).disc;
  BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
  return Placed{std::move(d), std::move(p)};
}

// Largest distance of an interior vertex from the mean of its neighbours
// (uniform weights), over the drawing's extent.
double uniform_residual(const Disc& disc, const Drawing& d) {
  std::vector<char> fixed(disc.vertex_count(), 0);
  for (auto b : disc.boundary()) fixed[b] = 1;
  std::vector<std::set<std::uint32_t>> nbr(disc.vertex_count());
  for (const auto& t : disc.triangles())
    for (int k = 0; k < 3; ++k) {
      nbr[t[k]].insert(t[(k + 1) % 3]);
      nbr[t[(k + 1) % 3]].insert(t[k]);
    }
  double worst = 0;
  for (std::uint32_t v = 0; v < disc.vertex_count(); ++v) {
    if (fixed[v]) continue;
    double mean[2] = {0, 0};
    for (auto w : nbr[v])
      for (int k = 0; k < 2; ++k) mean[k] += d.uv[w][k] / static_cast<double>(nbr[v].size());
    worst = std::max({worst, std::abs(mean[0] - d.uv[v][0]), std::abs(mean[1] - d.uv[v][1])});
  }
  return worst;
}
}  // namespace

TEST(TutteOrder, CarriedToTheNextCutGivesTheSameDrawing) {
  int carried = 0;
  for (const auto& c : generated_cases()) {
    if (c.options.resolution != 1 || c.options.seed != 11) continue;
    SCOPED_TRACE(c.label());
    ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(c.options)));
    CutGraph cut = find_cut(m);
    const Placed first = place(m, cut);
    TutteOrder order;
    const Drawing d0 = tutte_drawing(first.disc, first.placement, TutteWeights::Uniform, nullptr, &order);
    // The order AMD chose: a distinct position for each mesh vertex inside the disc.
    ASSERT_EQ(order.rank.size(), m.mesh().number_of_vertices());
    std::set<std::uint32_t> positions;
    std::size_t interior = 0;
    std::vector<char> on_boundary(first.disc.vertex_count(), 0);
    for (auto b : first.disc.boundary()) on_boundary[b] = 1;
    for (std::uint32_t v = 0; v < first.disc.vertex_count(); ++v) {
      const auto p = first.disc.data().surface_vertex[v];
      if (on_boundary[v] || p >= first.disc.data().mesh_vertices) continue;
      ++interior;
      ASSERT_NE(order.rank[p], UINT32_MAX);
      positions.insert(order.rank[p]);
    }
    EXPECT_EQ(positions.size(), interior);
    EXPECT_LT(uniform_residual(first.disc, d0), 1e-13);

    // Three cuts further, each drawn in the carried order and afresh.
    for (int round = 0; round < 3; ++round) {
      const PathsToCut paths = paths_to_cut(m, cut);
      std::uint32_t far = 0;
      for (std::uint32_t v = 0; v < paths.distance.size(); ++v)
        if (paths.distance[v] > paths.distance[far]) far = v;
      if (!(paths.distance[far] > 0)) break;
      cut = extend_cut(m, cut, far, &paths);
      const Placed next = place(m, cut);
      const std::vector<std::uint32_t> before = order.rank;
      const Drawing in_order = tutte_drawing(next.disc, next.placement, TutteWeights::Uniform, nullptr, &order);
      EXPECT_EQ(order.rank, before) << "a carried order is used, not replaced";
      const Drawing fresh = tutte_drawing(next.disc, next.placement, TutteWeights::Uniform);
      double diff = 0;
      for (std::size_t v = 0; v < fresh.uv.size(); ++v)
        for (int k = 0; k < 2; ++k) diff = std::max(diff, std::abs(fresh.uv[v][k] - in_order.uv[v][k]));
      EXPECT_LT(diff, 1e-11);
      EXPECT_LT(uniform_residual(next.disc, in_order), 1e-13);
      const auto verdict = checker::check_map(obj_map(next.disc, in_order));
      EXPECT_TRUE(verdict.bijective) << verdict.why;
      ++carried;
    }
  }
  EXPECT_GT(carried, 6);
}

namespace {
// The cut `rounds` paths further, each from the vertex farthest from it.
std::vector<CutGraph> growing_cuts(const ConnectedMesh& m, int rounds) {
  std::vector<CutGraph> cuts{find_cut(m)};
  for (int round = 0; round < rounds; ++round) {
    const PathsToCut paths = paths_to_cut(m, cuts.back());
    std::uint32_t far = 0;
    for (std::uint32_t v = 0; v < paths.distance.size(); ++v)
      if (paths.distance[v] > paths.distance[far]) far = v;
    if (!(paths.distance[far] > 0)) break;
    cuts.push_back(extend_cut(m, cuts.back(), far, &paths));
  }
  return cuts;
}

// Odd cuts are placed with their chords split (midpoints inside the disc),
// even ones as opened.
Placed place_alternating(const ConnectedMesh& m, const CutGraph& cut, std::size_t k) {
  if (k % 2 == 1) return place(m, cut);
  Disc d = open_along_cut(m, cut);
  BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
  return Placed{std::move(d), std::move(p)};
}

// The held factorization's drawing against a fresh one of the same disc,
// and against the definition (every interior vertex at its neighbours' mean).
void expect_as_fresh(GrowingCutTutte& growing, const Placed& p) {
  const Drawing held = growing.draw(p.disc, p.placement);
  const Drawing fresh = tutte_drawing(p.disc, p.placement, TutteWeights::Uniform);
  ASSERT_EQ(held.uv.size(), fresh.uv.size());
  double diff = 0;
  for (std::size_t v = 0; v < fresh.uv.size(); ++v)
    for (int k = 0; k < 2; ++k) diff = std::max(diff, std::abs(fresh.uv[v][k] - held.uv[v][k]));
  EXPECT_LT(diff, 1e-10);
  EXPECT_LT(uniform_residual(p.disc, held), 1e-12);
}

std::size_t interior_midpoints(const Disc& disc) {
  std::vector<char> on_boundary(disc.vertex_count(), 0);
  for (auto b : disc.boundary()) on_boundary[b] = 1;
  std::size_t n = 0;
  for (std::uint32_t v = 0; v < disc.vertex_count(); ++v)
    n += !on_boundary[v] && disc.data().surface_vertex[v] >= disc.data().mesh_vertices;
  return n;
}
}  // namespace

// Each disc of a growing cut, from one factorization: the rows its new
// paths took are deleted, chord midpoints enter through the Schur
// complement, and the drawing is the fresh one's, on generated surfaces
// and on real meshes.
TEST(GrowingCutTutte, EachDiscOfAGrowingCutIsItsFreshTutteDrawing) {
  std::vector<ConnectedMesh> meshes;
  for (const auto& c : generated_cases())
    if (c.options.resolution == 1 && c.options.seed == 11)
      meshes.push_back(ClosedMesh::from(build_surface(generate_plate_surface(c.options))));
  for (const char* name : {"elephant.off", "eight.off", "mushroom.off", "cow.off", "refined_elephant.off"})
    meshes.push_back(load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/" + name));
  std::size_t with_midpoints = 0, deleted = 0, updates = 0;
  for (const auto& m : meshes) {
    const std::vector<CutGraph> cuts = growing_cuts(m, 4);
    GrowingCutTutte growing;
    for (std::size_t k = 0; k < cuts.size(); ++k) {
      SCOPED_TRACE(std::to_string(m.mesh().number_of_vertices()) + " vertices, cut " + std::to_string(k));
      const Placed p = place_alternating(m, cuts[k], k);
      with_midpoints += interior_midpoints(p.disc) > 0;
      expect_as_fresh(growing, p);
    }
    EXPECT_EQ(growing.stats().factorizations, 1u) << "one factorization serves every disc of the cut";
    updates += growing.stats().midpoint_updates;
    deleted += growing.stats().deleted_rows;
  }
  EXPECT_GT(with_midpoints, 10u);
  EXPECT_GT(updates, 10u) << "most discs with midpoints are drawn through the held factor";
  EXPECT_GT(deleted, 500u);
}

// A disc the held system cannot serve is factorized afresh and held in
// its place: a cut that shrank (its vertices came back into the system)
// and another surface.
TEST(GrowingCutTutte, ADiscItCannotServeIsFactorizedAfresh) {
  const ConnectedMesh m = load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/elephant.off");
  const std::vector<CutGraph> cuts = growing_cuts(m, 3);
  ASSERT_EQ(cuts.size(), 4u);
  GrowingCutTutte growing;
  expect_as_fresh(growing, place_alternating(m, cuts[3], 0));
  expect_as_fresh(growing, place_alternating(m, cuts[1], 0));
  EXPECT_EQ(growing.stats().factorizations, 2u);
  const std::size_t deleted = growing.stats().deleted_rows;
  expect_as_fresh(growing, place_alternating(m, cuts[2], 1));
  EXPECT_EQ(growing.stats().factorizations, 2u);
  EXPECT_GT(growing.stats().deleted_rows, deleted);
  PlateOptions o;
  o.genus = 2;
  const ClosedMesh other = ClosedMesh::from(build_surface(generate_plate_surface(o)));
  expect_as_fresh(growing, place(other, find_cut(other)));
  EXPECT_EQ(growing.stats().factorizations, 3u);
}

// Chord midpoints with no surface vertex inside (a strip one triangle
// wide: every diagonal a chord) are the whole system; past the update's
// rank the disc is drawn by tutte_drawing.
TEST(GrowingCutTutte, MidpointsAloneAndPastTheUpdatesRank) {
  const Disc strip = split_chords(strip_disc(20, 1, 0.05)).disc;
  ASSERT_EQ(interior_midpoints(strip), 39u);  // 20 diagonals, 19 rungs
  const Placed p{strip, place_boundary(strip, BoundaryShape::Square)};
  GrowingCutTutte growing;
  expect_as_fresh(growing, p);
  EXPECT_EQ(growing.stats().midpoint_updates, 1u);
  EXPECT_EQ(growing.stats().fresh_drawings, 0u);

  const ConnectedMesh m = load_connected_mesh(std::string(CUTFOLD_DATA_DIR) + "/elephant.off");
  const Placed split = place(m, find_cut(m));
  ASSERT_GT(interior_midpoints(split.disc), 0u);
  GrowingCutTutte rank_zero(0);
  expect_as_fresh(rank_zero, split);
  EXPECT_EQ(rank_zero.stats().fresh_drawings, 1u);
  EXPECT_EQ(rank_zero.stats().midpoint_updates, 0u);
}

TEST(TutteOrder, OnlySymmetricWeightsUseIt) {
  PlateOptions o;
  o.genus = 2;
  ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(o)));
  const Placed p = place(m, find_cut(m));
  TutteOrder order;
  tutte_drawing(p.disc, p.placement, TutteWeights::MeanValue, nullptr, &order);
  EXPECT_TRUE(order.rank.empty());
  // An order of another surface (too short) only leaves vertices unranked.
  order.rank.assign(3, 0);
  const Drawing d = tutte_drawing(p.disc, p.placement, TutteWeights::Length, nullptr, &order);
  const auto verdict = checker::check_map(obj_map(p.disc, d));
  EXPECT_TRUE(verdict.bijective) << verdict.why;
}

// ordered_face_pattern: the coupled pairs are exactly those of a face's
// six coordinates, each vertex's free coordinates are numbered together,
// every slot names its (row, column), and the analysed factorization
// solves a system assembled on the pattern.
TEST(FacePattern, CouplesExactlyTheCoordinatesThatShareAFace) {
  for (std::uint32_t supernodal_from : {200000u, 0u}) {
    SCOPED_TRACE(supernodal_from ? "simplicial" : "supernodal");
    PlateOptions o;
    o.genus = 3;
    o.seed = 12345;
    ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(o)));
    const Placed p = place(m, find_cut(m));
    const Disc& disc = p.disc;
    const std::size_t nV = disc.vertex_count();
    // Interior vertices free; along the boundary, a mix of one free
    // coordinate (sliding), none (corners) and two.
    std::vector<std::uint32_t> coord(2 * nV, 0);
    std::vector<char> on_boundary(nV, 0);
    for (auto b : disc.boundary()) on_boundary[b] = 1;
    std::uint32_t n = 0;
    for (std::uint32_t v = 0; v < nV; ++v)
      for (int k = 0; k < 2; ++k) {
        const bool fixed = on_boundary[v] && (v % 3 == 0 || (v % 3 == 1 && k == 0));
        coord[2 * v + k] = fixed ? detail::kFixed : n++;
      }
    std::vector<std::uint32_t> renumbered = coord;
    detail::Cholesky chol;
    const detail::FacePattern pattern = detail::ordered_face_pattern(disc, renumbered, n, chol, supernodal_from);
    // A renumbering of the same free coordinates; simplicial puts a vertex's two together.
    std::set<std::uint32_t> seen;
    for (std::size_t k = 0; k < coord.size(); ++k) {
      ASSERT_EQ(coord[k] == detail::kFixed, renumbered[k] == detail::kFixed);
      if (renumbered[k] != detail::kFixed) seen.insert(renumbered[k]);
    }
    ASSERT_EQ(seen.size(), n);
    ASSERT_EQ(*seen.rbegin(), n - 1);
    if (supernodal_from) {
      for (std::uint32_t v = 0; v < nV; ++v)
        if (renumbered[2 * v] != detail::kFixed && renumbered[2 * v + 1] != detail::kFixed) {
          EXPECT_EQ(renumbered[2 * v + 1], renumbered[2 * v] + 1);
        }
    } else {
      EXPECT_EQ(renumbered, coord) << "supernodal leaves the order to CHOLMOD";
    }
    // The pairs, face by face.
    std::set<std::pair<int, int>> pairs;
    const auto& tris = disc.triangles();
    for (const auto& t : tris)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          const auto a = renumbered[2 * t[i % 3] + i / 3], b = renumbered[2 * t[j % 3] + j / 3];
          if (a != detail::kFixed && b != detail::kFixed && a <= b) pairs.insert({static_cast<int>(a), static_cast<int>(b)});
        }
    const auto& K = pattern.matrix;
    ASSERT_EQ(K.rows(), static_cast<Eigen::Index>(n));
    std::set<std::pair<int, int>> stored;
    for (int col = 0; col < K.outerSize(); ++col) {
      const int first = K.outerIndexPtr()[col], last = K.outerIndexPtr()[col + 1];
      ASSERT_GT(last, first);
      EXPECT_EQ(K.innerIndexPtr()[last - 1], col) << "the diagonal closes its column";
      for (int k = first; k < last; ++k) {
        if (k > first) {
          EXPECT_LT(K.innerIndexPtr()[k - 1], K.innerIndexPtr()[k]);
        }
        stored.insert({K.innerIndexPtr()[k], col});
      }
    }
    EXPECT_EQ(stored, pairs);
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j) {
          const auto a = renumbered[2 * tris[t][i % 3] + i / 3], b = renumbered[2 * tris[t][j % 3] + j / 3];
          const int s = pattern.slot(t, i, j);
          if (a == detail::kFixed || b == detail::kFixed || a > b) {
            EXPECT_EQ(s, -1);
            continue;
          }
          ASSERT_GE(s, K.outerIndexPtr()[b]);
          ASSERT_LT(s, K.outerIndexPtr()[b + 1]);
          EXPECT_EQ(K.innerIndexPtr()[s], static_cast<int>(a));
        }
    // A diagonally dominant system assembled through the slots: solved.
    Eigen::SparseMatrix<double> A = K;
    for (std::size_t t = 0; t < tris.size(); ++t)
      for (int i = 0; i < 6; ++i)
        for (int j = 0; j < 6; ++j)
          if (const int s = pattern.slot(t, i, j); s >= 0) A.valuePtr()[s] += i == j ? 40.0 : -1.0;
    chol.factorize(A);
    ASSERT_EQ(chol.info(), Eigen::Success);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -1.0, 2.0);
    const Eigen::VectorXd x = chol.solve(b);
    const Eigen::SparseMatrix<double> full = A.selfadjointView<Eigen::Upper>();
    EXPECT_LT((full * x - b).norm(), 1e-10 * b.norm());
  }
}

// From 300k unknowns the uniform system goes to CHOLMOD's supernodal
// Cholesky: its order is recorded too, and carried it gives the drawing a
// fresh analysis gives.
TEST(TutteOrder, SupernodalSystemsCarryTheirOrderToo) {
  const Disc disc = strip_disc(560, 560, 1.0 / 560);  // 559^2 = 312k interior vertices
  const BoundaryPlacement placement = place_boundary(disc, BoundaryShape::Square);
  TutteOrder order;
  const Drawing first = tutte_drawing(disc, placement, TutteWeights::Uniform, nullptr, &order);
  ASSERT_EQ(order.rank.size(), disc.data().mesh_vertices);
  std::vector<char> on_boundary(disc.vertex_count(), 0);
  for (auto b : disc.boundary()) on_boundary[b] = 1;
  std::vector<char> seen(disc.vertex_count(), 0);
  std::size_t interior = 0;
  for (std::uint32_t v = 0; v < disc.vertex_count(); ++v) {
    if (on_boundary[v]) continue;
    ++interior;
    ASSERT_LT(order.rank[v], disc.vertex_count());
    EXPECT_FALSE(seen[order.rank[v]]) << "two vertices at one position";
    seen[order.rank[v]] = 1;
  }
  ASSERT_GT(interior, 300000u);
  const Drawing carried = tutte_drawing(disc, placement, TutteWeights::Uniform, nullptr, &order);
  double diff = 0;
  for (std::size_t v = 0; v < first.uv.size(); ++v)
    for (int k = 0; k < 2; ++k) diff = std::max(diff, std::abs(first.uv[v][k] - carried.uv[v][k]));
  EXPECT_LT(diff, 1e-11);
  EXPECT_LT(uniform_residual(disc, carried), 1e-12);
}
