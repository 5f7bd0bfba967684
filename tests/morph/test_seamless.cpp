// Seamless morphs: consistent chain cuts through landmarks, equal boundary
// identifications, closed frames, exact landmarks, landmark files and their
// errors, the similarity fit, tampered version 2 files.
//
// The checks here share no code with the producer: they read the discs,
// drawings and frames the run returns and re-derive each property from
// them (the walk's pattern, the copies' uv, edges counted after welding
// equal points).
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>

#include "cutfold/error.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/morph/morph.hpp"
#include "shapes.hpp"
#include "validate_glb.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {

ConnectedMesh mesh_of(const PolygonSoup& s) { return ConnectedMesh::from(build_surface(s)); }

ConnectedMesh sphere_like(int k) {
  if (k % 2 == 0) {
    PlateOptions p;
    p.genus = 0;
    p.resolution = 2 + (k / 2) % 2;
    p.seed = 11 + static_cast<std::uint64_t>(k);
    return mesh_of(generate_plate_surface(p));
  }
  return mesh_of(capsule_soup(3.0 + k, 12 + 2 * (k % 3)));
}

// Random distinct file points of a mesh (all referenced here).
std::vector<std::int64_t> random_points(const ConnectedMesh& m, std::size_t n, std::mt19937_64& rng) {
  std::set<std::int64_t> s;
  const auto& iv = m.surface().input_vertex();
  while (s.size() < n) s.insert(iv[std::uniform_int_distribution<std::size_t>(0, iv.size() - 1)(rng)]);
  std::vector<std::int64_t> out(s.begin(), s.end());
  std::shuffle(out.begin(), out.end(), rng);
  return out;
}

// A boundary point's perimeter parameter in ticks (2^24 to a side, 0 at
// (0, 0), counter-clockwise); the uv of a seamless map's boundary are exact
// multiples of 2^-24.
std::int64_t tick(const std::array<double, 2>& uv) {
  const double S = 16777216.0;
  if (uv[1] == 0) return static_cast<std::int64_t>(uv[0] * S);
  if (uv[0] == 1) return static_cast<std::int64_t>((1 + uv[1]) * S);
  if (uv[1] == 1) return static_cast<std::int64_t>((3 - uv[0]) * S);
  return static_cast<std::int64_t>((4 - uv[1]) * S) % (4 * 16777216);
}

// Per seam point (surface vertex on the boundary) of one map: its copies' ticks.
std::map<std::uint32_t, std::vector<std::int64_t>> copies_of(const UnfoldResult& u) {
  std::map<std::uint32_t, std::vector<std::int64_t>> c;
  for (auto v : u.disc.boundary()) {
    const auto& uv = u.drawing.uv[v];
    EXPECT_TRUE(uv[0] == 0 || uv[0] == 1 || uv[1] == 0 || uv[1] == 1);
    EXPECT_EQ(std::ldexp(uv[0], 24), std::floor(std::ldexp(uv[0], 24))) << "a boundary coordinate off the 2^-24 grid";
    EXPECT_EQ(std::ldexp(uv[1], 24), std::floor(std::ldexp(uv[1], 24))) << "a boundary coordinate off the 2^-24 grid";
    c[u.disc.data().surface_vertex[v]].push_back(tick(uv));
  }
  return c;
}

// Checks a seamless run's discs, from their boundaries alone: the seam
// intervals tile the perimeter; on A and on B the copies of every seam
// point are glued to each other by the run's seam map and to nothing else;
// the points with other than two copies (the trees' nodes) sit at the same
// ticks on A and on B, so both walks visit the same nodes in the same
// order; every landmark is drawn at the same points on A and on B.
void expect_consistent(const MorphResult& run) {
  const std::int64_t P = 4 * 16777216;
  std::vector<std::pair<std::int64_t, std::int64_t>> iv;
  for (const auto& s : run.seams) iv.push_back({s.forward, s.forward + s.length}), iv.push_back({s.backward, s.backward + s.length});
  std::sort(iv.begin(), iv.end());
  std::int64_t at = 0;
  for (const auto& [lo, hi] : iv) {
    EXPECT_EQ(lo, at);
    at = hi;
  }
  EXPECT_EQ(at, P);
  auto glued = [&](std::int64_t t) {
    std::set<std::int64_t> g;
    for (const auto& s : run.seams)
      for (auto [from, to] : {std::pair{s.forward, s.backward}, std::pair{s.backward, s.forward}})
        for (std::int64_t u : {t, t == 0 ? P : t})
          if (u >= from && u <= from + s.length) g.insert((to + s.length - (u - from)) % P);
    return g;
  };
  std::vector<std::set<std::int64_t>> nodes(2);
  for (int side = 0; side < 2; ++side) {
    const UnfoldResult& u = side == 0 ? run.a : run.b;
    for (const auto& [point, ticks] : copies_of(u)) {
      const std::set<std::int64_t> mine(ticks.begin(), ticks.end());
      EXPECT_EQ(mine.size(), ticks.size());
      std::set<std::int64_t> images;
      for (auto t : ticks)
        for (auto g : glued(t)) images.insert(g);
      EXPECT_EQ(images, mine) << "surface point " << point << " on " << (side == 0 ? "A" : "B");
      if (ticks.size() != 2) nodes[side].insert(mine.begin(), mine.end());
    }
  }
  EXPECT_EQ(nodes[0], nodes[1]) << "the trees' nodes are not at the same places of the square";
  for (const auto& l : run.landmarks) {
    std::set<std::array<double, 2>> pa, pb;
    for (auto v : run.a.disc.boundary())
      if (run.a.disc.data().surface_vertex[v] == l[0]) pa.insert(run.a.drawing.uv[v]);
    for (auto v : run.b.disc.boundary())
      if (run.b.disc.data().surface_vertex[v] == l[1]) pb.insert(run.b.drawing.uv[v]);
    EXPECT_FALSE(pa.empty());
    EXPECT_EQ(pa, pb);
  }
}

// Welds equal points, then counts: edges with one triangle, edges with more
// than two, and V - E + F.
struct Closure {
  std::size_t open = 0, over = 0, degenerate = 0;
  long euler = 0;
};
Closure closure(const std::vector<std::array<double, 3>>& points, const std::vector<std::array<std::uint32_t, 3>>& tris) {
  std::map<std::array<double, 3>, std::uint32_t> id;
  std::vector<std::uint32_t> of(points.size());
  for (std::size_t v = 0; v < points.size(); ++v)
    of[v] = id.emplace(points[v], static_cast<std::uint32_t>(id.size())).first->second;
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  std::set<std::uint32_t> used;
  Closure c;
  for (const auto& t : tris) {
    const std::array<std::uint32_t, 3> w{of[t[0]], of[t[1]], of[t[2]]};
    if (w[0] == w[1] || w[1] == w[2] || w[0] == w[2]) ++c.degenerate;
    for (int k = 0; k < 3; ++k) ++edges[std::minmax(w[k], w[(k + 1) % 3])], used.insert(w[k]);
  }
  for (const auto& [e, n] : edges) c.open += n == 1, c.over += n > 2;
  c.euler = static_cast<long>(used.size()) - static_cast<long>(edges.size()) + static_cast<long>(tris.size());
  return c;
}

// Reads an OBJ frame's v and f (v/vt/vn or v//vn) lines.
void read_obj(const fs::path& p, std::vector<std::array<double, 3>>& V, std::vector<std::array<std::uint32_t, 3>>& F,
              std::size_t& vt) {
  std::ifstream in(p);
  std::string line;
  vt = 0;
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "v") {
      std::array<double, 3> x{};
      s >> x[0] >> x[1] >> x[2];
      V.push_back(x);
    } else if (tag == "vt") {
      ++vt;
    } else if (tag == "f") {
      std::array<std::uint32_t, 3> f{};
      for (auto& c : f) {
        std::string w;
        s >> w;
        c = static_cast<std::uint32_t>(std::stoul(w.substr(0, w.find('/')))) - 1;
      }
      F.push_back(f);
    }
  }
}

}  // namespace

// Property test: random sphere-like pairs with random landmark sets (2 to
// 8), both drawings; the cuts have the same combinatorics, the
// identifications are equal, the correspondence (with its seam claims)
// holds, landmarks are exact and every frame is closed.
TEST(SeamlessMorph, GeneratedSpheresWithRandomLandmarks) {
  for (int k = 0; k < 8; ++k) {
    const std::uint64_t seed = 1000 + static_cast<std::uint64_t>(k);
    SCOPED_TRACE("pair " + std::to_string(k) + " seed " + std::to_string(seed));
    std::mt19937_64 rng(seed);
    const ConnectedMesh a = sphere_like(k), b = sphere_like(k + 3);
    const std::size_t n = 2 + static_cast<std::size_t>(k) % 7;
    const auto pa = random_points(a, n, rng), pb = random_points(b, n, rng);
    MorphOptions o;
    o.frames = 3;
    o.threads = 1 + k % 2;
    if (k % 2 == 0) {
      o.unfold.draw.method = DrawingMethod::Tutte;
      o.unfold.draw.weights = TutteWeights::MeanValue;
    }
    for (std::size_t i = 0; i < n; ++i) o.landmarks.pairs.push_back({pa[i], pb[i]});
    const MorphResult run = make_morph(a, b, o);
    ASSERT_TRUE(run.seamless) << run.seamed_because << " landmarks " << pa[0] << "," << pb[0] << " " << pa[1] << "," << pb[1];
    EXPECT_TRUE(run.correspondence.holds) << run.correspondence.problem;
    EXPECT_EQ(run.correspondence.claims.size(), 13u);
    EXPECT_TRUE(run.correspondence_file.seamless);
    EXPECT_EQ(run.landmark_error, 0.0);
    expect_consistent(run);
    EXPECT_EQ(run.open_edges, 0u);
    for (const MorphFrame& f : run.frames) {
      const Closure c = closure(f.points, run.closed.triangles);
      EXPECT_EQ(c.open, 0u);
      EXPECT_EQ(c.over, 0u);
      EXPECT_EQ(c.degenerate, 0u);
      EXPECT_EQ(c.euler, 2);
    }
    // B is moved by the landmark similarity (two pairs and the boxes' centres, or more pairs).
    EXPECT_EQ(run.aligned_by, Alignment::Landmarks);
  }
}

// Without landmarks the automatic set is used; a mesh and a rotated,
// scaled, moved copy with the same numbering get the same vertices on both
// sides, and the alignment undoes the similarity.
TEST(SeamlessMorph, AutomaticLandmarksFindTheSameVerticesOnAMovedCopy) {
  PolygonSoup s = capsule_soup(5.0, 16);
  // Break the capsule's symmetries (no turn but the identity maps it onto
  // itself) so its principal axes and extremities are unique: bent in x,
  // wider at the top, flattened in y.
  for (auto& p : s.points) p[0] = p[0] * (1.0 + 0.3 * (p[2] > 0)) + 0.1 * p[2] * p[2], p[1] *= 0.6;
  PolygonSoup moved = s;
  const double c = std::cos(0.7), sn = std::sin(0.7);
  for (auto& p : moved.points) {
    const double x = p[0], y = p[1];
    p = {2.5 * (c * x - sn * y) + 1, 2.5 * (sn * x + c * y) - 2, 2.5 * p[2] + 3};
  }
  const ConnectedMesh a = mesh_of(s), b = mesh_of(moved);
  const auto auto_pairs = automatic_landmarks(a, b);
  ASSERT_GE(auto_pairs.size(), 3u);
  for (const auto& p : auto_pairs) EXPECT_EQ(a.surface().input_vertex()[p[0]], b.surface().input_vertex()[p[1]]);
  MorphOptions o;
  o.frames = 2;
  const MorphResult run = make_morph(a, b, o);
  EXPECT_TRUE(run.seamless);
  EXPECT_TRUE(run.automatic_landmarks);
  EXPECT_TRUE(run.correspondence.holds) << run.correspondence.problem;
  EXPECT_NEAR(run.alignment.scale, 1 / 2.5, 1e-9);
  EXPECT_LT(run.alignment.rms_after, 1e-9);
  // Aligned, B's landmarks land on A's.
  for (const auto& l : run.landmarks) {
    const auto q = run.alignment.apply(run.b.disc.data().points[l[1]]);
    const auto& p = run.a.disc.data().points[l[0]];
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(q[k], p[k], 1e-9);
  }
}

TEST(SeamlessMorph, FitSimilarityRecoversAKnownOne) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  // A random rotation from a random unit quaternion.
  double q[4] = {g(rng), g(rng), g(rng), g(rng)};
  const double l = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  for (double& x : q) x /= l;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double R[3][3] = {{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
                          {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
                          {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}};
  std::vector<std::array<double, 3>> from, to;
  for (int i = 0; i < 9; ++i) {
    std::array<double, 3> p{g(rng), g(rng), g(rng)}, r{};
    for (int a = 0; a < 3; ++a) r[a] = 0.3 * (R[a][0] * p[0] + R[a][1] * p[1] + R[a][2] * p[2]) + (a + 1.0);
    from.push_back(p);
    to.push_back(r);
  }
  const Similarity s = fit_similarity(from, to);
  EXPECT_NEAR(s.scale, 0.3, 1e-12);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(s.translation[a], a + 1.0, 1e-12);
    for (int b = 0; b < 3; ++b) EXPECT_NEAR(s.rotation[a][b], R[a][b], 1e-12);
  }
  EXPECT_LT(s.rms_after, 1e-12);
  EXPECT_THROW(fit_similarity({from[0], from[1]}, {to[0], to[1]}), Unsupported);
}

// On CGAL's meshes: cow -> bull with six landmarks on feet, head and tail
// (benchmarks/landmarks/cow-bull.txt), the default drawing; the OBJ frames
// as written are closed after welding equal points, and carry the uv.
TEST(SeamlessMorph, CowToBullWithLandmarksWritesClosedFrames) {
  const std::string data = CUTFOLD_DATA_DIR;
  const ConnectedMesh a = load_connected_mesh(data + "/cow.off"), b = load_connected_mesh(data + "/bull.off");
  MorphOptions o;
  o.frames = 3;
  o.picture_size = 64;
  o.landmarks = read_landmarks(std::string(CUTFOLD_SOURCE_DIR) + "/benchmarks/landmarks/cow-bull.txt");
  ASSERT_EQ(o.landmarks.pairs.size(), 6u);
  o.consistent.max_added = 0;  // exactly the file's six
  const fs::path dir = fs::temp_directory_path() / "cutfold-seamless-cow-bull";
  fs::remove_all(dir);
  const MorphResult run = morph(a, b, "cow-bull", dir.string(), o);
  ASSERT_TRUE(run.seamless) << run.seamed_because;
  EXPECT_TRUE(run.correspondence.holds);
  EXPECT_EQ(run.landmark_error, 0.0);
  expect_consistent(run);
  for (int k = 0; k < o.frames; ++k) {
    std::vector<std::array<double, 3>> V;
    std::vector<std::array<std::uint32_t, 3>> F;
    std::size_t vt = 0;
    read_obj(dir / ("cow-bull.frame-" + std::to_string(k) + ".obj"), V, F, vt);
    // Welded by equal points (the cow has distinct vertices at one point,
    // so V - E + F is judged on the file's own indices below).
    const Closure c = closure(V, F);
    EXPECT_EQ(c.open, 0u) << "frame " << k;
    EXPECT_EQ(c.over, 0u) << "frame " << k;
    std::vector<std::array<double, 3>> by_index(V.size());
    for (std::size_t i = 0; i < V.size(); ++i) by_index[i] = {static_cast<double>(i), 0, 0};
    const Closure own = closure(by_index, F);
    EXPECT_EQ(own.open, 0u) << "frame " << k;
    EXPECT_EQ(own.over, 0u) << "frame " << k;
    EXPECT_EQ(own.euler, 2) << "frame " << k;
    EXPECT_EQ(vt, run.overlay.uv.size());
  }
  // verify-correspondence's reader on the written file.
  const Correspondence back = read_correspondence((dir / "cow-bull.correspondence").string());
  EXPECT_TRUE(back.seamless);
  EXPECT_EQ(back.landmarks.size(), 6u);
  EXPECT_EQ(back.seams.size(), run.seams.size());
  EXPECT_TRUE(verify_correspondence(a, b, back).holds);
  fs::remove_all(dir);
}

// One digit of a seam vertex's uv, a landmark index, or the seams record
// removed with the landmarks kept: refused, by the claim each breaks.
TEST(SeamlessMorph, TamperedSeamsAndLandmarksAreRefused) {
  const ConnectedMesh a = sphere_like(0), b = sphere_like(1);
  MorphOptions o;
  o.frames = 2;
  o.unfold.draw.method = DrawingMethod::Tutte;
  const MorphResult run = make_morph(a, b, o);
  ASSERT_TRUE(run.seamless);
  Correspondence c = run.correspondence_file;
  c.vertices = run.refinement.vertices;
  ASSERT_TRUE(verify_correspondence(a, b, c).holds);
  // A seam vertex of A (two copies on the boundary) moved along its side by
  // one unit of its last decimal digit.
  {
    Correspondence t = c;
    std::map<std::int64_t, int> count;
    for (auto v : run.a.disc.boundary()) ++count[t.a.vertex[v][0]];
    std::uint32_t seam = UINT32_MAX;
    for (auto v : run.a.disc.boundary())
      if (count[t.a.vertex[v][0]] == 2 && t.a.uv[v][1] == 0 && t.a.uv[v][0] != 0 && t.a.uv[v][0] != 1) seam = v;
    if (seam == UINT32_MAX)
      for (auto v : run.a.disc.boundary())
        if (count[t.a.vertex[v][0]] == 2 && t.a.uv[v][0] == 1 && t.a.uv[v][1] != 0 && t.a.uv[v][1] != 1) seam = v;
    ASSERT_NE(seam, UINT32_MAX);
    const mpq_class u = t.a.uv[seam][0];
    t.a.uv[seam][0] = u + mpq_class(1, u.get_den() * 10);
    const CorrespondenceVerdict v = verify_correspondence(a, b, t);
    EXPECT_FALSE(v.holds) << "the refinement no longer meets A's moved vertex";
  }
  // A seamed correspondence that claims to be seamless: claims 1 to 6
  // hold, the gluing does not.
  {
    MorphOptions seamed = o;
    seamed.seams = SeamMode::Independent;
    const MorphResult other = make_morph(a, b, seamed);
    Correspondence t = other.correspondence_file;
    t.vertices = other.refinement.vertices;
    t.seamless = true;
    t.seams = c.seams;  // the seamless run's seam map, which the seamed discs do not follow
    const CorrespondenceVerdict v = verify_correspondence(a, b, t);
    EXPECT_FALSE(v.holds);
    EXPECT_EQ(v.claims.size(), 10u);  // the eight of every file, the seams' tiling, then A's gluing
    EXPECT_NE(v.problem.find("glued by the seam map"), std::string::npos) << v.problem;
  }
  // A landmark's B point replaced by another vertex of B.
  {
    Correspondence t = c;
    t.landmarks[1][1] = t.landmarks[1][1] == 0 ? 1 : t.landmarks[1][1] - 1;
    const CorrespondenceVerdict v = verify_correspondence(a, b, t);
    EXPECT_FALSE(v.holds);
    EXPECT_NE(v.problem.find("landmark 1"), std::string::npos) << v.problem;
  }
  // Landmarks without the seams record.
  {
    Correspondence t = c;
    t.seamless = false;
    const CorrespondenceVerdict v = verify_correspondence(a, b, t);
    EXPECT_FALSE(v.holds);
  }
  // Through the file: the text with one landmark digit changed reads back
  // and fails; a version 1 header with version 2 records is a parse error.
  const fs::path dir = fs::temp_directory_path() / "cutfold-seamless-tamper";
  fs::create_directories(dir);
  std::string text = correspondence_text(c);
  ASSERT_EQ(text.rfind("cutfold-correspondence 2\n", 0), 0u);
  const auto at = text.find("\nl ");
  ASSERT_NE(at, std::string::npos);
  std::string changed = text;
  const auto digit = changed.find_first_of("0123456789", at + 3);
  changed[digit] = changed[digit] == '9' ? '8' : static_cast<char>(changed[digit] + 1);
  std::ofstream(dir / "changed.correspondence") << changed;
  const Correspondence back = read_correspondence((dir / "changed.correspondence").string());
  EXPECT_FALSE(verify_correspondence(a, b, back).holds);
  // One digit of a seam interval's record changed: refused.
  {
    std::string seam = text;
    const auto s_at = seam.find("\ns ");
    ASSERT_NE(s_at, std::string::npos);
    const auto d = seam.find_first_of("123456789", s_at + 3);
    seam[d] = seam[d] == '9' ? '8' : static_cast<char>(seam[d] + 1);
    std::ofstream(dir / "seam.correspondence") << seam;
    const CorrespondenceVerdict v = verify_correspondence(a, b, read_correspondence((dir / "seam.correspondence").string()));
    EXPECT_FALSE(v.holds);
    EXPECT_NE(v.problem.find("seam"), std::string::npos) << v.problem;
  }
  std::string v1 = text;
  v1[text.find('2')] = '1';
  std::ofstream(dir / "v1.correspondence") << v1;
  EXPECT_THROW(read_correspondence((dir / "v1.correspondence").string()), ParseError);
  fs::remove_all(dir);
}

// Independent seams: version 1 file, no seams claimed, the frames on the
// refinement itself (open along the seams).
TEST(SeamlessMorph, IndependentSeamsKeepTheSeamedMorph) {
  const ConnectedMesh a = sphere_like(0), b = sphere_like(1);
  MorphOptions o;
  o.frames = 2;
  o.seams = SeamMode::Independent;
  o.unfold.draw.method = DrawingMethod::Tutte;
  const MorphResult run = make_morph(a, b, o);
  EXPECT_FALSE(run.seamless);
  EXPECT_TRUE(run.landmarks.empty());
  EXPECT_EQ(run.aligned_by, Alignment::None);
  EXPECT_TRUE(run.correspondence.holds);
  EXPECT_FALSE(run.correspondence_file.seamless);
  EXPECT_EQ(run.closed.triangles, run.refinement.triangles);
  EXPECT_GT(run.open_edges, 0u);
  EXPECT_EQ(correspondence_text(run.correspondence_file).rfind("cutfold-correspondence 1\n", 0), 0u);
  // The maps are unfold's own.
  const UnfoldResult ua = unfold(a, o.unfold);
  EXPECT_EQ(ua.drawing.uv, run.a.drawing.uv);
  // A genus-1 surface cannot be seamless: the report says why.
  PlateOptions torus;
  torus.genus = 1;
  torus.resolution = 2;
  const ConnectedMesh t = mesh_of(generate_plate_surface(torus));
  MorphOptions c;
  c.frames = 2;
  c.unfold.draw.method = DrawingMethod::Tutte;
  const MorphResult mixed = make_morph(a, t, c);
  EXPECT_FALSE(mixed.seamless);
  EXPECT_NE(mixed.seamed_because.find("genus-0"), std::string::npos) << mixed.seamed_because;
  EXPECT_TRUE(mixed.correspondence.holds);
}

// Every bad landmark input: a typed error naming the file and line.
TEST(SeamlessMorph, BadLandmarkFilesAreParseErrorsWithTheirLine) {
  const fs::path dir = fs::temp_directory_path() / "cutfold-landmarks";
  fs::create_directories(dir);
  // B: a cube-like sphere with one point no face uses (point 8).
  const fs::path off = dir / "unused.off";
  {
    std::ofstream f(off);
    f << "OFF\n9 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n5 5 5\n"
         "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n";
  }
  const ConnectedMesh a = sphere_like(0), b = load_connected_mesh(off.string());
  auto expect_line = [&](const std::string& text, std::int64_t line, const std::string& says) {
    SCOPED_TRACE(text);
    const fs::path p = dir / "pairs.txt";
    std::ofstream(p) << text;
    try {
      MorphOptions o;
      o.landmarks = read_landmarks(p.string());
      o.frames = 2;
      make_morph(a, b, o);
      ADD_FAILURE() << "no error";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.where().line, line) << e.what();
      EXPECT_EQ(e.where().file, p.string());
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line";
    }
  };
  expect_line("# feet\n0 1\n\n1 2 # head\n2 x\n", 5, "non-negative integer");
  expect_line("0 1 2\n", 1, "3 fields");
  expect_line("0 1\n1 99\n2 3\n", 2, "out of range");
  expect_line("0 1\n1 8\n2 3\n", 2, "used by no face");
  expect_line("0 1\n1 2\n0 3\n", 3, "already in the pair on line 1");
  expect_line("0 1\n1 2\n2 1\n", 3, "already in the pair on line 1");
  expect_line("0 1\n99999999999999999999 2\n", 2, "beyond 2^63");
  expect_line("-1 2\n", 1, "non-negative");
  // Too few pairs for a seamless genus-0 map: names the file.
  {
    std::ofstream(dir / "one.txt") << "# one pair\n0 1\n";
    MorphOptions o;
    o.landmarks = read_landmarks((dir / "one.txt").string());
    try {
      make_morph(a, b, o);
      ADD_FAILURE() << "no error";
    } catch (const ParseError& e) {
      EXPECT_NE(std::string(e.what()).find("at least 2"), std::string::npos) << e.what();
      EXPECT_EQ(e.where().file, (dir / "one.txt").string());
    }
  }
  EXPECT_THROW(read_landmarks((dir / "missing.txt").string()), IoError);
  EXPECT_THROW(read_landmarks("/dev/zero"), IoError) << "a device has no end to read to";
  EXPECT_THROW(read_correspondence("/dev/zero"), IoError);
  // Pairs given in code name their position.
  MorphOptions o;
  o.landmarks.pairs = {{0, 1}, {1, 2}, {2, 99}};
  try {
    make_morph(a, b, o);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("landmarks pair 2"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// The written .glb: modified-A with modified-B as a morph target, the
// square's uv and the checkerboard as material; the Khronos validator
// reports no error (skipped when Node or its gltf-validator package is
// missing: scripts/setup.sh installs it where npm is available). The
// vertices with equal positions weld into a closed surface.
TEST(SeamlessMorph, GlbCarriesUvAndPassesTheKhronosValidator) {
  const std::string data = CUTFOLD_DATA_DIR;
  const ConnectedMesh a = load_connected_mesh(data + "/sphere.off"), b = load_connected_mesh(data + "/ellipsoid.off");
  MorphOptions o;
  o.frames = 2;
  o.picture_size = 64;
  o.unfold.draw.method = DrawingMethod::Tutte;
  const fs::path dir = fs::temp_directory_path() / "cutfold-seamless-glb";
  fs::remove_all(dir);
  const MorphResult run = morph(a, b, "s-e", dir.string(), o);
  ASSERT_TRUE(run.seamless);
  std::ifstream in(dir / "s-e.glb", std::ios::binary);
  const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(glb.size(), 20u);
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const std::string json = glb.substr(20, json_length);
  EXPECT_NE(json.find("\"TEXCOORD_0\""), std::string::npos);
  EXPECT_NE(json.find("\"image/png\""), std::string::npos);
  EXPECT_NE(json.find("\"materials\""), std::string::npos);
  const auto report = gltf_validator_report((dir / "s-e.glb").string(), CUTFOLD_NODE_MODULES, CUTFOLD_SOURCE_DIR);
  if (!report)
    GTEST_SKIP() << "Node or the npm package gltf-validator is missing (scripts/setup.sh installs it where npm is available)";
  const std::string& out = report->out;
  EXPECT_EQ(report->status, 0) << out;
  EXPECT_NE(out.find("\"errors\":0"), std::string::npos) << out;
  fs::remove_all(dir);
}

// Every closed genus-0 mesh of CGAL's data set (the manifest's family) of
// at most 6000 faces, morphed onto sphere.off with the automatic landmarks
// (Tutte drawings, for time): seamless, 0 open edges, landmarks exact, the
// correspondence with its seam claims verified. Seamed meshes (none today)
// would be listed by name.
TEST(SeamlessMorph, EverySmallGenusZeroMeshOfTheDataSetOntoTheSphere) {
  const std::string data = CUTFOLD_DATA_DIR;
  const ConnectedMesh sphere = load_connected_mesh(data + "/sphere.off");
  std::ifstream manifest(CUTFOLD_MANIFEST);
  std::string line;
  int tried = 0;
  std::vector<std::string> seamed;
  while (std::getline(manifest, line)) {
    std::istringstream s(line);
    std::string family, file, genus;
    s >> family >> file >> genus;
    if (family != "closed" || genus != "0") continue;
    const ConnectedMesh a = load_connected_mesh(data + "/" + file);
    if (a.mesh().number_of_faces() > 6000) continue;
    SCOPED_TRACE(file);
    MorphOptions o;
    o.frames = 2;
    o.threads = 1;
    o.unfold.draw.method = DrawingMethod::Tutte;
    o.unfold.draw.weights = TutteWeights::MeanValue;
    const MorphResult run = make_morph(a, sphere, o);
    ++tried;
    if (!run.seamless) {
      seamed.push_back(file + ": " + run.seamed_because);
      continue;
    }
    EXPECT_TRUE(run.correspondence.holds) << run.correspondence.problem;
    EXPECT_EQ(run.open_edges, 0u);
    EXPECT_EQ(run.landmark_error, 0.0);
    expect_consistent(run);
  }
  EXPECT_GE(tried, 30);
  std::string list;
  for (const auto& x : seamed) list += "\n  " + x;
  EXPECT_TRUE(seamed.empty()) << "seamed:" << list;
}
