// Every mesh of CGAL's data set in the manifest: closed ones must give a
// certified map that the independent checker accepts from the written
// files; the others must fail with the listed error kind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "cutfold/error.hpp"
#include "cutfold/texture/texture.hpp"
#include "cutfold/topology/topology.hpp"
#include "independent_checker.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {
struct Entry {
  std::string family, file, expect;
};
void PrintTo(const Entry& e, std::ostream* os) { *os << e.family << " " << e.file << " " << e.expect; }
std::vector<Entry> manifest() {
  std::vector<Entry> out;
  std::ifstream in(CUTFOLD_MANIFEST);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    Entry e;
    ls >> e.family >> e.file >> e.expect;
    out.push_back(e);
  }
  return out;
}
std::string test_name(const testing::TestParamInfo<Entry>& info) {
  std::string n = info.param.file;
  for (char& c : n)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return n;
}
}  // namespace

class DataSet : public testing::TestWithParam<Entry> {};

TEST_P(DataSet, BehavesAsListed) {
  const Entry& e = GetParam();
  const std::string path = std::string(CUTFOLD_DATA_DIR) + "/" + e.file;
  ASSERT_TRUE(fs::exists(path)) << path << " is missing: the set-up unpacks libcgal-demo's data";
  if (e.family == "reject") {
    try {
      ConnectedMesh m = load_connected_mesh(path);
      TextureOptions o;
      o.picture_size = 64;
      texture(m, "map", (fs::temp_directory_path() / ("cutfold-reject-" + std::to_string(::getpid()))).string(), o);
      FAIL() << "expected " << e.expect;
    } catch (const Error& err) {
      EXPECT_EQ(kind_name(err.kind()), e.expect) << err.what();
      EXPECT_NE(std::string(err.what()).find(e.file), std::string::npos) << "the message must name the file";
    }
    return;
  }
  ConnectedMesh m = load_connected_mesh(path);
  EXPECT_EQ(std::to_string(topology_of(m.surface()).genus), e.expect);
  EXPECT_EQ(m.closed(), e.family == "closed");
  fs::path dir = fs::temp_directory_path() / ("cutfold-data-" + std::to_string(::getpid()) + "-" + e.file);
  TextureOptions o;
  o.picture_size = 64;
  TextureResult run = texture(m, "map", dir.string(), o);
  ASSERT_TRUE(run.result.certificate.bijective);
  // The written doubles hold the map (no side file needed), and so does
  // their rounding to float32, on every mesh of the data set.
  EXPECT_TRUE(run.result.double_certificate.bijective);
  EXPECT_TRUE(run.exact_uv_path.empty());
  EXPECT_TRUE(run.result.float32_bijective);
  EXPECT_TRUE(run.result.float32_written);
  if (!run.result.cut_fallback.empty()) {
    // The paper's cut replaced the short-loops cut only for an optimized
    // map in doubles.
    EXPECT_EQ(run.result.cut.method, CutMethod::Paper);
    EXPECT_TRUE(run.result.drawn.optimized);
    EXPECT_TRUE(run.result.double_certificate.bijective);
    EXPECT_NE(run.result.cut_fallback.find("starved"), std::string::npos);
  }
  const GraphVerdict& g = run.result.graph;
  EXPECT_TRUE(g.planar) << g.problem;
  EXPECT_TRUE(g.embedding_verified) << g.problem;
  // A disc with chords is not 3-connected (each chord's ends are a
  // separation pair); kept chords rely on the corners instead (Floater
  // 2003: no chord along a side), and the map is then on the input mesh.
  const bool kept_chords = run.result.chords > 0 && run.result.chords_split == 0;
  if (!kept_chords) {
    EXPECT_TRUE(g.triconnected) << g.problem;
  }
  auto map = checker::read_obj_map(run.obj_path, run.exact_uv_path);
  if (run.result.chords_split == 0) {
    EXPECT_EQ(map.v.size(), m.mesh().number_of_vertices()) << "the map is on the input mesh: no vertex added";
    EXPECT_EQ(map.fv.size(), m.mesh().number_of_faces()) << "and no face";
  }
  auto v = checker::check_map(map);
  EXPECT_TRUE(v.bijective) << v.why;
  EXPECT_EQ(v.surface_closed, e.family == "closed");
  EXPECT_EQ(v.surface_euler, topology_of(m.surface()).euler_characteristic);
  fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(Cgal, DataSet, testing::ValuesIn(manifest()), test_name);
