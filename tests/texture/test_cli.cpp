// The command: exit codes, messages, and no half-written output.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <cmath>
#include <sstream>
#include <vector>

#include "independent_checker.hpp"

namespace fs = std::filesystem;

namespace {
struct CommandResult {
  int code;
  std::string out;
};
CommandResult run(const std::string& args) {
  std::string cmd = std::string(CUTFOLD_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}
fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("cutfold-cli-" + std::to_string(::getpid()) + "-" + name);
}
void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
// The independent checker's verdict on a written map (with its exact side
// file when there is one), not the command's own word.
void expect_checked(const fs::path& obj) {
  const fs::path side = fs::path(obj).replace_extension(".exact-uv.txt");
  const checker::Verdict v =
      checker::check_map(checker::read_obj_map(obj.string(), fs::exists(side) ? side.string() : ""));
  EXPECT_TRUE(v.bijective) << obj << ": " << v.why;
}
// A batch's results.jsonl, one line per input, by the input's file name.
std::map<std::string, nlohmann::json> results_by_file(const fs::path& dir) {
  std::ifstream in(dir / "results.jsonl");
  std::map<std::string, nlohmann::json> by_file;
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    by_file[fs::path(j.at("file").get<std::string>()).filename().string()] = j;
  }
  return by_file;
}
}  // namespace

TEST(Cli, DefaultTextureRunsAndWritesEverything) {
  fs::path dir = temp("demo");
  CommandResult r = run("texture --out " + dir.string() + " --picture-size 64");
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* f : {"double-torus.obj", "double-torus.mtl", "double-torus_texture.png", "double-torus.png",
                        "double-torus.certificate.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  std::ifstream j(dir / "double-torus.certificate.json");
  std::string text((std::istreambuf_iterator<char>(j)), {});
  EXPECT_NE(text.find("\"bijective\": true"), std::string::npos);
  expect_checked(dir / "double-torus.obj");
  fs::remove_all(dir);
}

TEST(Cli, TextureWithOneThreadWritesTheSameMap) {
  const fs::path one = temp("threads-1"), two = temp("threads-2");
  ASSERT_EQ(run("texture " + std::string(CUTFOLD_DATA_DIR) + "/elephant.off --threads 1 --picture-size 64 --out " +
                one.string()).code,
            0);
  ASSERT_EQ(run("texture " + std::string(CUTFOLD_DATA_DIR) + "/elephant.off --picture-size 64 --out " + two.string())
                .code,
            0);
  auto text = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string a = text(one / "elephant.obj");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, text(two / "elephant.obj"));
  EXPECT_NE(run("texture --threads 3 --out " + temp("threads-3").string()).code, 0);
  fs::remove_all(one);
  fs::remove_all(two);
}

// The command starts itself again with glibc's huge-page tunable added
// (docs/cli.md, "Memory: huge pages"): whatever GLIBC_TUNABLES held, the
// arguments (a folder name with a space), the map and the exit code of an
// error come through the second start unchanged.
TEST(Cli, TheStartWithHugePagesKeepsArgumentsMapsAndExitCodes) {
  const std::string file = std::string(CUTFOLD_DATA_DIR) + "/elephant.off";
  auto text = [](const fs::path& f) {
    std::ifstream in(f);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  std::string first;
  int k = 0;
  for (const std::string env : {"env -u GLIBC_TUNABLES", "env GLIBC_TUNABLES=glibc.malloc.hugetlb=0",
                                "env GLIBC_TUNABLES=glibc.malloc.trim_threshold=1073741824"}) {
    const fs::path dir = temp("huge pages " + std::to_string(k++));
    const std::string cmd = env + " " + std::string(CUTFOLD_CLI) + " texture " + file +
                            " --picture-size 64 --out '" + dir.string() + "' > /dev/null 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const std::string obj = text(dir / "elephant.obj");
    EXPECT_GT(obj.size(), 1000u) << env;
    if (first.empty()) first = obj;
    EXPECT_EQ(obj, first) << env;
    fs::remove_all(dir);
    const std::string missing = env + " " + std::string(CUTFOLD_CLI) + " info /nonexistent/x.off > /dev/null 2>&1";
    const int status = std::system(missing.c_str());
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, run("info /nonexistent/x.off").code) << env;
    EXPECT_NE(run("info /nonexistent/x.off").code, 0);
  }
}

TEST(Cli, InfoJson) {
  fs::path f = temp("t.off");
  write(f, "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n");
  CommandResult r = run("info --json " + f.string());
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("\"genus\": 0"), std::string::npos);
  EXPECT_NE(r.out.find("\"euler_characteristic\": 2"), std::string::npos);
  fs::remove(f);
}

TEST(Cli, ErrorsHaveDocumentedCodesAndNoOutput) {
  struct Case {
    std::string name, text;
    int code;
    std::string kind;
  };
  std::vector<Case> cases = {
      {"parse.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n", 4, "parse"},
      {"huge.off", "OFF\n4000000000 1 0\n0 0 0\n", 4, "parse"},
      {"index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n", 4, "bad-index"},
      {"triangle.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", 7, "unsupported"},
      {"nonmanifold.off", "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 -1 0\n3 0 1 2\n3 1 0 3\n3 0 1 4\n", 5,
       "not-manifold"},
      {"bad.xyz", "nothing", 7, "unsupported"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    fs::path f = temp(c.name), dir = temp("out-" + c.name);
    write(f, c.text);
    CommandResult r = run("texture " + f.string() + " --out " + dir.string());
    EXPECT_EQ(r.code, c.code) << r.out;
    EXPECT_NE(r.out.find("error (" + c.kind + ")"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(c.name), std::string::npos) << "the message names the file: " << r.out;
    EXPECT_FALSE(fs::exists(dir) && !fs::is_empty(dir)) << "no output on error";
    fs::remove(f);
    fs::remove_all(dir);
  }
  {
    // The paper's cut is for closed surfaces only.
    fs::path f = temp("open.off"), dir = temp("out-open");
    write(f, "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 2 3\n");
    CommandResult r = run("texture " + f.string() + " --cut paper --out " + dir.string());
    EXPECT_EQ(r.code, 6) << r.out;
    EXPECT_NE(r.out.find("error (has-boundary)"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir) && !fs::is_empty(dir));
    r = run("texture " + f.string() + " --out " + dir.string());
    EXPECT_EQ(r.code, 0) << r.out;
    fs::remove(f);
    fs::remove_all(dir);
  }
  EXPECT_EQ(run("texture /nonexistent/x.off --out " + temp("none").string()).code, 3);
  EXPECT_EQ(run("frobnicate").code, 2);
}

TEST(Cli, CutWritesPolylinesDiscPictureAndLengths) {
  fs::path dir = temp("cut");
  CommandResult r = run("cut --out " + dir.string() + " --picture-size 64");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("after pruning"), std::string::npos);
  // The polylines' segments, counted from the file, are the cut's edges,
  // each once; the JSON's final count must match.
  std::ifstream cut(dir / "double-torus.cut.obj");
  std::set<std::pair<int, int>> segs;
  std::size_t segments = 0;
  for (std::string line; std::getline(cut, line);) {
    if (line.rfind("l ", 0) != 0) continue;
    std::istringstream ls(line.substr(2));
    std::vector<int> v;
    for (int x; ls >> x;) v.push_back(x);
    for (std::size_t i = 0; i + 1 < v.size(); ++i) {
      segs.insert({std::min(v[i], v[i + 1]), std::max(v[i], v[i + 1])});
      ++segments;
    }
  }
  EXPECT_EQ(segs.size(), segments) << "an edge appears in two polylines";
  std::ifstream js(dir / "double-torus.cut.json");
  std::string json((std::istreambuf_iterator<char>(js)), {});
  auto final_at = json.find("\"final\"");
  ASSERT_NE(final_at, std::string::npos);
  auto edges_at = json.find("\"edges\":", final_at);
  EXPECT_EQ(std::stoul(json.substr(edges_at + 8)), segments);
  // The disc file is a disc: V - E + F = 1 from its faces.
  std::ifstream disc(dir / "double-torus.disc.obj");
  std::set<int> verts;
  std::set<std::pair<int, int>> edges;
  std::size_t faces = 0;
  for (std::string line; std::getline(disc, line);) {
    if (line.rfind("f ", 0) != 0) continue;
    std::istringstream ls(line.substr(2));
    int a, b, c;
    ls >> a >> b >> c;
    ++faces;
    for (auto [x, y] : {std::pair{a, b}, {b, c}, {c, a}}) edges.insert({std::min(x, y), std::max(x, y)});
    verts.insert({a, b, c});
  }
  EXPECT_EQ(static_cast<long>(verts.size()) - static_cast<long>(edges.size()) + static_cast<long>(faces), 1);
  EXPECT_TRUE(fs::exists(dir / "double-torus.cut.png"));
  fs::remove_all(dir);
}

TEST(Cli, CertifyExitCodeIsZeroIffInjective) {
  fs::path good = temp("good.obj"), bad = temp("bad.obj"), pic = temp("bad.png");
  write(good, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 4/4\nf 1/1 4/4 3/3\n");
  // Second face folded over the first.
  write(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 -1\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\n");
  CommandResult g = run("certify " + good.string());
  EXPECT_EQ(g.code, 0) << g.out;
  EXPECT_NE(g.out.find(": injective"), std::string::npos) << g.out;
  EXPECT_EQ(g.out.find("NOT injective"), std::string::npos) << g.out;
  CommandResult b = run("certify " + bad.string() + " --picture " + pic.string());
  EXPECT_EQ(b.code, 10) << b.out;
  EXPECT_NE(b.out.find("NOT injective"), std::string::npos);
  EXPECT_TRUE(fs::exists(pic));
  CommandResult j = run("certify --json " + bad.string());
  EXPECT_NE(j.out.find("\"injective\": false"), std::string::npos);
  EXPECT_EQ(run("certify /nonexistent.obj").code, 3);
  // --picture onto the input itself (or through a link to it) is refused
  // before any work, and the input is left as it was.
  std::ifstream before_in(bad);
  const std::string before((std::istreambuf_iterator<char>(before_in)), std::istreambuf_iterator<char>());
  const fs::path link = temp("bad-link.obj");
  fs::remove(link);
  fs::create_symlink(bad, link);
  for (const fs::path& target : {bad, link}) {
    CommandResult self = run("certify " + bad.string() + " --picture " + target.string());
    EXPECT_EQ(self.code, 3) << self.out;
    EXPECT_NE(self.out.find("is the input file"), std::string::npos) << self.out;
    std::ifstream after_in(bad);
    const std::string after((std::istreambuf_iterator<char>(after_in)), std::istreambuf_iterator<char>());
    EXPECT_EQ(after, before) << "the input OBJ was overwritten";
  }
  // A picture next to the input, by a relative name, lands whole.
  const int rel = std::system(("cd " + bad.parent_path().string() + " && " + std::string(CUTFOLD_CLI) + " certify " +
                               bad.filename().string() + " --picture rel-picture.png >/dev/null 2>&1").c_str());
  EXPECT_EQ(WEXITSTATUS(rel), 10);
  EXPECT_TRUE(fs::exists(bad.parent_path() / "rel-picture.png"));
  fs::remove(bad.parent_path() / "rel-picture.png");
  for (const auto& f : {good, bad, pic, link}) fs::remove(f);
}

// certify --quality: the isometric square measures 1; the folded map has a
// degenerate face and infinite (null) stretch.
TEST(Cli, CertifyQualityMeasuresAnyMap) {
  fs::path good = temp("goodq.obj"), bad = temp("badq.obj");
  write(good, "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 2 2 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 4/4\nf 1/1 4/4 3/3\n");
  write(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 -1\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\n");
  CommandResult g = run("certify --json --quality " + good.string());
  ASSERT_EQ(g.code, 0) << g.out;
  const auto jg = nlohmann::json::parse(g.out);
  EXPECT_NEAR(jg["quality"]["l2_stretch"].get<double>(), 1.0, 1e-12);
  EXPECT_NEAR(jg["quality"]["area_distortion"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(jg["quality"]["degenerate_faces"], 0);
  CommandResult b = run("certify --json --quality " + bad.string());
  EXPECT_EQ(b.code, 10) << b.out;
  const auto jb = nlohmann::json::parse(b.out);
  EXPECT_EQ(jb["quality"]["degenerate_faces"], 1);
  EXPECT_TRUE(jb["quality"]["l2_stretch"].is_null());
  CommandResult t = run("certify --quality " + good.string());
  EXPECT_NE(t.out.find("L2 stretch"), std::string::npos) << t.out;
  EXPECT_EQ(run("certify --json " + good.string()).out.find("\"quality\""), std::string::npos);
  for (const auto& f : {good, bad}) fs::remove(f);
}

// texture --projection: exit 0 whatever the verdict, the verdict printed,
// and --quality's full report as for a map.
TEST(Cli, ProjectionBaselinePrintsItsVerdictAndQuality) {
  const fs::path dir = temp("projection");
  CommandResult r = run("texture " + std::string(CUTFOLD_DATA_DIR) + "/elk.off --out " + dir.string() +
                        " --projection planar --quality --picture-size 64");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("NOT injective"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("quality report"), std::string::npos) << r.out;
  EXPECT_EQ(run("certify " + (dir / "elk.obj").string()).code, 10);
  fs::remove_all(dir);
}

TEST(Cli, TextureRefusesToOverwriteItsInput) {
  // texture DIR/x.obj --out DIR would write DIR/x.obj: refused before any
  // work, the input untouched, nothing written.
  fs::path dir = temp("own-input");
  fs::create_directories(dir);
  const std::string mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 2 3 4\nf 1 4 3\n";
  write(dir / "x.obj", mesh);
  CommandResult r = run("texture " + (dir / "x.obj").string() + " --out " + dir.string() + " --picture-size 64");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("is the input file"), std::string::npos) << r.out;
  std::ifstream in(dir / "x.obj");
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), mesh);
  std::size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path().filename() != "x.obj";
  EXPECT_EQ(entries, 0u) << "something was written";
  fs::remove_all(dir);
}

TEST(Cli, EveryDrawingCertifiesThroughTheCommand) {
  for (const char* drawing : {"tutte", "chiba", "relax", "fpp", "schnyder", "weighted-schnyder", "btt", "optimized"}) {
    SCOPED_TRACE(drawing);
    fs::path dir = temp(std::string("drawing-") + drawing);
    CommandResult r = run(std::string("texture --drawing ") + drawing + " --out " + dir.string() + " --picture-size 64");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("certified bijective"), std::string::npos) << r.out;
    EXPECT_TRUE(fs::exists(dir / "double-torus.drawing.png"));
    EXPECT_TRUE(fs::exists(dir / "double-torus.drawing.svg"));
    std::ifstream j(dir / "double-torus.certificate.json");
    std::string text((std::istreambuf_iterator<char>(j)), {});
    EXPECT_NE(text.find(std::string("\"kind\": \"") + drawing + "\""), std::string::npos) << "the certificate names the drawing";
    expect_checked(dir / "double-torus.obj");
    fs::remove_all(dir);
  }
}

TEST(Cli, CertifySummarizesStackedChartsByChart) {
  // One 2x2 grid of quads drawn twice on the same uv points for two parts
  // of the surface: the summary names the two charts, not face pairs.
  std::string obj;
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i <= 2; ++i)
      for (int j = 0; j <= 2; ++j) obj += "v " + std::to_string(i) + " " + std::to_string(j) + " " + std::to_string(part) + "\n";
  for (int i = 0; i <= 2; ++i)
    for (int j = 0; j <= 2; ++j) obj += "vt " + std::to_string(i / 2.0) + " " + std::to_string(j / 2.0) + "\n";
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        auto c = [&](int a, int b) {
          return std::to_string(part * 9 + a * 3 + b + 1) + "/" + std::to_string(a * 3 + b + 1 + part * 0);
        };
        obj += "f " + c(i, j) + " " + c(i + 1, j) + " " + c(i + 1, j + 1) + " " + c(i, j + 1) + "\n";
      }
  fs::path f = temp("stacked.obj");
  write(f, obj);
  CommandResult r = run("certify " + f.string());
  EXPECT_EQ(r.code, 10) << r.out;
  fs::remove(f);
  // Shared vt between parts glue two surface points: say so, and also
  // with separate vt per part the charts must be named as lying on each other.
  std::string separate = obj.substr(0, obj.find("vt "));
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i <= 2; ++i)
      for (int j = 0; j <= 2; ++j) separate += "vt " + std::to_string(i / 2.0) + " " + std::to_string(j / 2.0) + "\n";
  for (int part = 0; part < 2; ++part)
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        auto c = [&](int a, int b) { return std::to_string(part * 9 + a * 3 + b + 1) + "/" + std::to_string(part * 9 + a * 3 + b + 1); };
        separate += "f " + c(i, j) + " " + c(i + 1, j) + " " + c(i + 1, j + 1) + " " + c(i, j + 1) + "\n";
      }
  write(f, separate);
  r = run("certify " + f.string());
  EXPECT_EQ(r.code, 10) << r.out;
  EXPECT_NE(r.out.find("chart 0 (4 faces) and chart 1 (4 faces) lie on each other"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 pairs of charts"), std::string::npos) << r.out;
  fs::remove(f);
}

TEST(Cli, PatchWritesTheNetTheSurfaceThePictureAndTheReport) {
  fs::path dir = temp("patch");
  CommandResult r = run("patch --grid 12 --move 3,4,0,0,0.5 --picture-size 64 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* f : {"double-torus.patch-net.obj", "double-torus.patch.obj", "double-torus.patch-moved.obj",
                        "double-torus.patch.png", "double-torus.patch.json"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_NE(r.out.find("Hausdorff"), std::string::npos) << r.out;
  // The target line and the report's target say the same.
  {
    std::ifstream in(dir / "double-torus.patch.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    const std::string why = j["target"]["why"];
    EXPECT_NE(r.out.find("target: " + why), std::string::npos) << r.out;
    EXPECT_EQ(j["target"]["met"].get<bool>(), j["hausdorff_over_diagonal"]["two_sided"].get<double>() <= 0.02);
    for (const char* side : {"surface_to_patch_worst", "patch_to_surface_worst"}) {
      const std::string cause = j["target"][side]["cause"];
      EXPECT_TRUE(cause == "cut" || cause == "compressed" || cause == "detail") << cause;
    }
  }
  // A run without a move removes the earlier run's moved surface.
  r = run("patch --grid 12 --surface bezier --picture-size 64 --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(dir / "double-torus.patch-moved.obj"));
  // Bad arguments: a clean error and its code, nothing written.
  fs::path bad = temp("patch-bad");
  r = run("patch --grid 12 --move 12,0,0,0,1 --out " + bad.string());
  EXPECT_EQ(r.code, 7) << r.out;
  EXPECT_NE(r.out.find("outside the 12 x 12 net"), std::string::npos) << r.out;
  r = run("patch --grid 12 --move 1,2,x,0,1 --out " + bad.string());
  EXPECT_EQ(r.code, 7) << r.out;
  EXPECT_NE(r.out.find("I,J,DX,DY,DZ"), std::string::npos) << r.out;
  r = run("patch --grid 3 --out " + bad.string());
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_FALSE(fs::exists(bad / "double-torus.patch.json"));
  fs::remove_all(dir);
  fs::remove_all(bad);
}

// A seamless morph from a landmark file: the console says so, the file
// verifies, a bad landmark file is a parse error (exit 4) naming its line
// with nothing written, and --seams independent keeps the seamed morph.
TEST(Cli, MorphWithLandmarksIsSeamlessAndBadLandmarksWriteNothing) {
  const fs::path dir = temp("morph-landmarks");
  const std::string data = CUTFOLD_DATA_DIR;
  const std::string pairs = (dir / "pairs.txt").string();
  fs::create_directories(dir);
  std::ofstream(pairs) << "# sphere -> ellipsoid\n0 0\n10 10  # second\n\n100 100\n";
  const fs::path out = dir / "out";
  CommandResult r = run("morph " + data + "/sphere.off " + data + "/ellipsoid.off --frames 2 --picture-size 64 "
                        "--drawing tutte --landmarks " + pairs + " --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seams: seamless"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("0 open edges"), std::string::npos) << r.out;
  r = run("verify-correspondence " + data + "/sphere.off " + data + "/ellipsoid.off " +
          (out / "sphere-ellipsoid.correspondence").string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("holds: every landmark is drawn where its partner is"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("holds: A's boundary is glued by the seam map"), std::string::npos) << r.out;
  // Bad landmark files: exit 4, the line named, nothing written.
  const fs::path none = dir / "none";
  for (const auto& [text, line] : std::vector<std::pair<std::string, std::string>>{
           {"0 0\n1 1\n5 99999\n", "line 3"}, {"0 0\nzero one\n", "line 2"}, {"0 0\n0 1\n", "line 2"}}) {
    std::ofstream(pairs) << text;
    r = run("morph " + data + "/sphere.off " + data + "/ellipsoid.off --frames 2 --landmarks " + pairs + " --out " +
            none.string());
    EXPECT_EQ(r.code, 4) << r.out;
    EXPECT_NE(r.out.find("cutfold: error (parse)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(line), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(none / "sphere-ellipsoid.morph.json"));
  }
  r = run("morph " + data + "/sphere.off " + data + "/ellipsoid.off --frames 2 --landmarks " + (dir / "missing").string() +
          " --out " + none.string());
  EXPECT_EQ(r.code, 3) << r.out;
  r = run("morph " + data + "/sphere.off " + data + "/ellipsoid.off --frames 2 --picture-size 64 --seams independent "
          "--out " + out.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seams: seamed (--seams independent"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

// docs/morph.md's example, as written there (with the output folder made
// temporary): cow to bull with benchmarks/landmarks/cow-bull.txt, then
// verify-correspondence on the file it writes.
TEST(Cli, MorphDocsExampleRunsAsDocumented) {
  const fs::path dir = temp("morph-docs");
  const std::string data = CUTFOLD_DATA_DIR;
  CommandResult r = run("morph " + data + "/cow.off " + data + "/bull.off --landmarks " + std::string(CUTFOLD_SOURCE_DIR) +
                        "/benchmarks/landmarks/cow-bull.txt --picture-size 64 --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seams: seamless (consistent cuts through 6 landmarks; every frame closed, 0 open edges)"),
            std::string::npos) << r.out;
  EXPECT_NE(r.out.find("landmarks: 6 pairs, error 0 of B's diagonal; alignment: landmarks"), std::string::npos) << r.out;
  r = run("verify-correspondence " + data + "/cow.off " + data + "/bull.off " + (dir / "cow-bull.correspondence").string());
  EXPECT_EQ(r.code, 0) << r.out;
  fs::remove_all(dir);
}

TEST(Cli, MorphWritesFramesStripAndReport) {
  fs::path dir = temp("morph");
  const std::string data = CUTFOLD_DATA_DIR;
  CommandResult r = run("morph " + data + "/sphere.off " + data + "/torus_quad.off --frames 3 --picture-size 64 --out " +
                        dir.string());
  EXPECT_EQ(r.code, 0) << r.out;
  for (const char* f : {"sphere-torus_quad.frame-0.obj", "sphere-torus_quad.frame-2.obj", "sphere-torus_quad.frames.png",
                        "sphere-torus_quad.morph.json", "sphere-torus_quad.glb", "sphere-torus_quad.correspondence"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "sphere-torus_quad.frame-3.obj"));
  EXPECT_EQ(r.out.find("--fit-b scales"), std::string::npos) << "objects of one size get no note";
  // The elk's box is about 220 times the cow's: unaligned, the command says so and names --fit-b.
  r = run("morph " + data + "/elk.off " + data + "/cow.off --frames 2 --picture-size 64 --drawing tutte --weights "
          "mean-value --align none --out " + dir.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("so the frames mostly shrink; --fit-b scales cow onto elk's box"), std::string::npos) << r.out;
  // The correspondence verifies against the two meshes, and not against others.
  const std::string corr = (dir / "sphere-torus_quad.correspondence").string();
  r = run("verify-correspondence " + data + "/sphere.off " + data + "/torus_quad.off " + corr);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the correspondence holds"), std::string::npos) << r.out;
  r = run("verify-correspondence " + data + "/torus_quad.off " + data + "/sphere.off " + corr);
  EXPECT_EQ(r.code, 8) << r.out;
  EXPECT_NE(r.out.find("FAILS: A's disc refines A's surface"), std::string::npos) << r.out;
  write(dir / "broken.correspondence", "cutfold-correspondence 1\nmap a 1 2\n");
  r = run("verify-correspondence " + data + "/sphere.off " + data + "/torus_quad.off " +
          (dir / "broken.correspondence").string());
  EXPECT_EQ(r.code, 4) << r.out;
  EXPECT_NE(r.out.find("line 2"), std::string::npos) << r.out;
  r = run("morph " + data + "/sphere.off --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("morph " + data + "/sphere.off " + data + "/sphere.off --frames 1 --out " + dir.string());
  EXPECT_EQ(r.code, 2) << r.out;
  fs::remove_all(dir);
}

namespace {
// results.jsonl as (index, file, status, error kind) per line.
struct BatchLine {
  std::size_t index;
  std::string file, status, kind;
};
std::vector<BatchLine> batch_lines(const fs::path& dir) {
  std::vector<BatchLine> out;
  std::ifstream in(dir / "results.jsonl");
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = nlohmann::json::parse(line);
    out.push_back({j.at("index").get<std::size_t>(), j.at("file").get<std::string>(), j.at("status").get<std::string>(),
                   j.value("error_kind", "")});
  }
  return out;
}
}  // namespace

TEST(Cli, BatchOverTheDataSetResumesAndShards) {
  const fs::path list = temp("batch-list.txt");
  std::size_t inputs = 0;
  {
    std::ofstream l(list);
    l << "# every file of CGAL's data set, then one that does not exist\n\n";
    std::vector<std::string> files;
    for (const auto& e : fs::directory_iterator(CUTFOLD_DATA_DIR)) files.push_back(e.path().string());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) l << f << "\n";
    l << "/nonexistent/cutfold-batch-missing.off\n";
    inputs = files.size() + 1;
  }
  const fs::path dir = temp("batch");
  CommandResult r = run("batch " + list.string() + " --out " + dir.string() + " --jobs 2 --command info");
  ASSERT_EQ(r.code, 0) << r.out;
  std::vector<BatchLine> lines = batch_lines(dir);
  ASSERT_EQ(lines.size(), inputs) << "one line per input";
  std::set<std::size_t> indices;
  for (const auto& b : lines) indices.insert(b.index);
  EXPECT_EQ(indices.size(), inputs);
  EXPECT_EQ(*indices.begin(), 1u);
  EXPECT_EQ(*indices.rbegin(), inputs);
  const auto missing = std::find_if(lines.begin(), lines.end(), [](const BatchLine& b) { return b.file.find("missing") != std::string::npos; });
  ASSERT_NE(missing, lines.end());
  EXPECT_EQ(missing->status, "error");
  EXPECT_EQ(missing->kind, "io");
  // Run again: nothing to do, nothing added.
  r = run("batch " + list.string() + " --out " + dir.string() + " --jobs 2 --command info");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(", 0 run now"), std::string::npos) << r.out;
  EXPECT_EQ(batch_lines(dir).size(), inputs);
  // A torn last line (a killed run) is cut off at the next resume, and its
  // input runs again: every line parses, one per input.
  {
    const fs::path results = dir / "results.jsonl";
    std::ifstream in(results);
    std::vector<std::string> all;
    for (std::string l; std::getline(in, l);) all.push_back(l);
    in.close();
    std::ofstream out(results, std::ios::trunc);
    for (std::size_t k = 0; k + 1 < all.size(); ++k) out << all[k] << "\n";
    out << all.back().substr(0, all.back().size() / 2);  // half of the last line, no newline
    out.close();
    r = run("batch " + list.string() + " --out " + dir.string() + " --jobs 2 --command info");
    EXPECT_EQ(r.code, 0) << r.out;
    EXPECT_NE(r.out.find("was torn"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(", 1 run now"), std::string::npos) << r.out;
    std::ifstream again(results);
    std::size_t parsed = 0;
    for (std::string l; std::getline(again, l);) {
      EXPECT_FALSE(nlohmann::json::parse(l, nullptr, false).is_discarded()) << l;
      ++parsed;
    }
    EXPECT_EQ(parsed, inputs);
  }
  // Two shards cover the list exactly once.
  std::multiset<std::size_t> covered;
  for (int k = 1; k <= 2; ++k) {
    const fs::path sd = temp("batch-shard" + std::to_string(k));
    r = run("batch " + list.string() + " --out " + sd.string() + " --shard " + std::to_string(k) + "/2 --command info");
    EXPECT_EQ(r.code, 0) << r.out;
    for (const auto& b : batch_lines(sd)) {
      covered.insert(b.index);
      EXPECT_EQ(b.index % 2, static_cast<std::size_t>(k % 2)) << "shard " << k << " takes inputs k, k + 2, ...";
    }
    fs::remove_all(sd);
  }
  EXPECT_EQ(covered.size(), inputs);
  EXPECT_EQ(std::set<std::size_t>(covered.begin(), covered.end()).size(), inputs);
  EXPECT_EQ(run("batch " + list.string() + " --out " + dir.string() + " --shard 3/2").code, 2) << "a bad shard is a usage error";
  fs::remove_all(dir);
  fs::remove(list);
}

TEST(Cli, BatchTexturesRecordCertificatesAndTimeouts) {
  const fs::path list = temp("batch-texture.txt");
  write(list, std::string(CUTFOLD_DATA_DIR) + "/cube.off\n" + std::string(CUTFOLD_DATA_DIR) + "/bunny00.off\n");
  const fs::path dir = temp("batch-texture");
  CommandResult r = run("batch " + list.string() + " --out " + dir.string() +
                        " --jobs 2 --timeout 0.5 --args \"--drawing tutte --picture-size 64\"");
  ASSERT_EQ(r.code, 0) << r.out;
  std::map<std::string, nlohmann::json> by_file = results_by_file(dir);
  ASSERT_EQ(by_file.size(), 2u);
  const nlohmann::json& cube = by_file["cube.off"];
  EXPECT_EQ(cube.at("status"), "ok");
  EXPECT_TRUE(cube.at("certificate").at("bijective").get<bool>());
  EXPECT_EQ(cube.at("certificate").at("drawing"), "tutte/uniform");
  EXPECT_TRUE(fs::exists(fs::path(cube.at("outputs").get<std::string>()) / "cube.obj"));
  expect_checked(fs::path(cube.at("outputs").get<std::string>()) / "cube.obj");
  EXPECT_EQ(by_file["bunny00.off"].at("status"), "timeout") << "bunny00 takes longer than half a second";
  fs::remove_all(dir);
  fs::remove(list);
}

// batch --command certify --args "--quality": each line carries the verdict
// and the map's quality.
TEST(Cli, BatchCertifyRecordsQuality) {
  const fs::path good = temp("batchq-good.obj"), bad = temp("batchq-bad.obj"), list = temp("batchq.txt");
  write(good, "v 0 0 0\nv 2 0 0\nv 0 2 0\nv 2 2 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nf 1/1 2/2 4/4\nf 1/1 4/4 3/3\n");
  write(bad, "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 0.5 -1\nf 1/1 2/2 3/3\nf 2/2 4/4 3/3\n");
  write(list, good.string() + "\n" + bad.string() + "\n");
  const fs::path dir = temp("batchq");
  CommandResult r = run("batch " + list.string() + " --out " + dir.string() + " --command certify --args \"--quality\"");
  std::map<std::string, nlohmann::json> by_file = results_by_file(dir);
  ASSERT_EQ(by_file.size(), 2u) << r.out;
  const nlohmann::json& g = by_file[good.filename().string()];
  EXPECT_TRUE(g.at("certificate").at("injective").get<bool>());
  EXPECT_NEAR(g.at("quality").at("l2_stretch").get<double>(), 1.0, 1e-12);
  const nlohmann::json& b = by_file[bad.filename().string()];
  EXPECT_FALSE(b.at("certificate").at("injective").get<bool>());
  EXPECT_TRUE(b.at("quality").at("l2_stretch").is_null());
  fs::remove_all(dir);
  for (const auto& f : {good, bad, list}) fs::remove(f);
}

// batch --command certify --args "--gutter 2": each line carries the atlas
// verdict; one held (two charts 4 texels apart at 1024), one not (1 texel).
TEST(Cli, BatchCertifyRecordsTheGutter) {
  const fs::path wide = temp("batchg-wide.obj"), close = temp("batchg-close.obj"), list = temp("batchg.txt");
  auto atlas = [](double x) {
    std::ostringstream o;
    o.precision(17);
    o << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nv 3 0 0\nv 3 1 0\n"
      << "vt 0.125 0.125\nvt 0.375 0.125\nvt 0.375 0.375\nvt " << x << " 0.125\nvt " << x + 0.25 << " 0.125\nvt "
      << x + 0.25 << " 0.375\nf 1/1 2/2 3/3\nf 4/4 5/5 6/6\n";
    return o.str();
  };
  write(wide, atlas(0.375 + 4.0 / 1024));
  write(close, atlas(0.375 + 1.0 / 1024));
  write(list, wide.string() + "\n" + close.string() + "\n");
  const fs::path dir = temp("batchg");
  CommandResult r = run("batch " + list.string() + " --out " + dir.string() + " --command certify --args \"--gutter 2\"");
  std::map<std::string, nlohmann::json> by_file = results_by_file(dir);
  ASSERT_EQ(by_file.size(), 2u) << r.out;
  const nlohmann::json& w = by_file[wide.filename().string()];
  EXPECT_EQ(w.at("exit_code").get<int>(), 0);
  EXPECT_TRUE(w.at("certificate").at("gutter").at("held").get<bool>());
  const nlohmann::json& c = by_file[close.filename().string()];
  EXPECT_EQ(c.at("exit_code").get<int>(), 11);
  EXPECT_TRUE(c.at("certificate").at("injective").get<bool>());
  EXPECT_FALSE(c.at("certificate").at("gutter").at("held").get<bool>());
  EXPECT_NEAR(c.at("certificate").at("gutter").at("closest_texels").get<double>(), 1.0, 1e-9);
  fs::remove_all(dir);
  for (const auto& f : {wide, close, list}) fs::remove(f);
}

// Bad --args, a resume with another command or other --args, and a
// malformed --shard are one-line usage errors (exit 2) before any run.
TEST(Cli, BatchRefusesBadArgsOtherRunsAndMalformedShardsUpFront) {
  const fs::path list = temp("batch-usage.txt");
  write(list, std::string(CUTFOLD_DATA_DIR) + "/cube.off\n");
  const fs::path dir = temp("batch-usage");
  fs::remove_all(dir);
  CommandResult r = run("batch " + list.string() + " --out " + dir.string() + " --args \"--drawing nope\"");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_EQ(r.out.rfind("cutfold: error (usage): batch: --args '--drawing nope' are refused by texture", 0), 0u) << r.out;
  EXPECT_FALSE(fs::exists(dir)) << "no run started";
  for (const char* shard : {"1/3x", "2/2/2", "0/1", "3/2", "-1/2", "1/"}) {
    r = run("batch " + list.string() + " --out " + dir.string() + " --shard " + shard);
    EXPECT_EQ(r.code, 2) << shard << ": " << r.out;
    EXPECT_NE(r.out.find("cutfold: error (usage): batch: --shard"), std::string::npos) << r.out;
  }
  ASSERT_EQ(run("batch " + list.string() + " --out " + dir.string() + " --command info").code, 0);
  r = run("batch " + list.string() + " --out " + dir.string() + " --command certify");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("is a run of 'info', not of this batch's 'certify'"), std::string::npos) << r.out;
  r = run("batch " + list.string() + " --out " + dir.string() + " --command info --args \"--json\"");
  EXPECT_EQ(r.code, 2) << r.out;
  r = run("batch " + list.string() + " --out " + dir.string() + " --command info");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("1 already done, 0 run now"), std::string::npos) << r.out;
  // Any option error of any command: one line, usage, 2.
  r = run("texture --bogus");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "cutfold: error (usage): 'The following argument was not expected: --bogus'; see cutfold --help\n");
  fs::remove_all(dir);
  fs::remove(list);
}

// kill -9 of batch takes its running children with it, and a resume runs
// their inputs again.
TEST(Cli, BatchChildrenDieWithTheBatch) {
  const fs::path list = temp("batch-kill.txt");
  write(list, std::string(CUTFOLD_DATA_DIR) + "/bunny00.off\n");
  const fs::path dir = temp("batch-kill");
  fs::remove_all(dir);
  const pid_t batch = fork();
  ASSERT_GE(batch, 0);
  if (batch == 0) {
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, 1);
    dup2(null, 2);
    const std::string l = list.string(), d = dir.string();
    execl(CUTFOLD_CLI, CUTFOLD_CLI, "batch", l.c_str(), "--out", d.c_str(), "--args", "--picture-size 64",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Its child: a process whose parent is the batch.
  auto children = [&] {
    std::vector<pid_t> out;
    for (const auto& e : fs::directory_iterator("/proc")) {
      const std::string name = e.path().filename().string();
      if (name.empty() || !std::all_of(name.begin(), name.end(), ::isdigit)) continue;
      std::ifstream st(e.path() / "stat");
      std::string stat((std::istreambuf_iterator<char>(st)), {});
      const auto close = stat.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream rest(stat.substr(close + 2));
      char state;
      pid_t ppid;
      rest >> state >> ppid;
      if (ppid == batch) out.push_back(std::stoi(name));
    }
    return out;
  };
  std::vector<pid_t> kids;
  for (int i = 0; i < 200 && kids.empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    kids = children();
  }
  ASSERT_EQ(kids.size(), 1u) << "the batch started its run";
  kill(batch, SIGKILL);
  int status = 0;
  waitpid(batch, &status, 0);
  bool gone = false;
  for (int i = 0; i < 250 && !gone; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    // Gone, or a zombie waiting for a reaper (its parent is dead).
    std::ifstream st("/proc/" + std::to_string(kids[0]) + "/stat");
    std::string stat((std::istreambuf_iterator<char>(st)), {});
    const auto close = stat.rfind(')');
    gone = !st || close == std::string::npos || stat.compare(close + 2, 1, "Z") == 0;
  }
  EXPECT_TRUE(gone) << "run " << kids[0] << " outlived the batch";
  EXPECT_TRUE(batch_lines(dir).empty()) << "nothing was recorded for it";
  const CommandResult r = run("batch " + list.string() + " --out " + dir.string() + " --args \"--picture-size 64\"");
  EXPECT_EQ(r.code, 0) << r.out;
  const auto lines = batch_lines(dir);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0].status, "ok");
  fs::remove_all(dir);
  fs::remove(list);
}

// docs/cli.md, the command-line reference, names every option each
// subcommand's --help lists (docs/morph.md too for morph's), so the
// reference cannot fall behind the command.
TEST(Cli, TheReferenceNamesEveryOptionOfTheHelp) {
  auto read_doc = [](const std::string& name) {
    std::ifstream in(std::string(CUTFOLD_SOURCE_DIR) + "/docs/" + name);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string reference = read_doc("cli.md") + read_doc("morph.md");
  ASSERT_GT(reference.size(), 10000u);
  auto named = [&](const std::string& option) {
    for (std::size_t at = reference.find(option); at != std::string::npos; at = reference.find(option, at + 1)) {
      const std::size_t end = at + option.size();
      const bool whole = end >= reference.size() ||
                         !(std::isalnum(static_cast<unsigned char>(reference[end])) || reference[end] == '-');
      if (whole) return true;
    }
    return false;
  };
  std::size_t checked = 0;
  for (const char* sub : {"texture", "cut", "certify", "morph", "verify-correspondence", "batch", "patch", "info"}) {
    const CommandResult r = run(std::string(sub) + " --help");
    ASSERT_EQ(r.code, 0) << sub;
    std::set<std::string> options;
    for (std::size_t at = r.out.find("--"); at != std::string::npos; at = r.out.find("--", at + 2)) {
      std::size_t end = at + 2;
      while (end < r.out.size() && (std::isalnum(static_cast<unsigned char>(r.out[end])) || r.out[end] == '-')) ++end;
      if (end > at + 2 && std::isalpha(static_cast<unsigned char>(r.out[at + 2]))) options.insert(r.out.substr(at, end - at));
    }
    options.erase("--help");
    EXPECT_FALSE(options.empty()) << sub;
    for (const auto& o : options) {
      EXPECT_TRUE(named(o)) << "cutfold " << sub << " " << o << " is not in docs/cli.md";
      ++checked;
    }
  }
  EXPECT_GT(checked, 40u);
}

// A bare `cutfold` lists the subcommands; --version names the version.
TEST(Cli, BareCommandListsTheSubcommandsAndVersionNamesItself) {
  CommandResult r = run("");
  EXPECT_EQ(r.code, 0);
  for (const char* sub : {"texture", "certify", "morph", "patch", "batch", "verify-correspondence", "cut", "info"})
    EXPECT_NE(r.out.find(std::string("  ") + sub + " "), std::string::npos) << sub << " in\n" << r.out;
  EXPECT_NE(r.out.find("surfaces (closed or with boundary)"), std::string::npos);
  r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.out.rfind("cutfold 0.", 0), 0u) << r.out;
}

// certify --gutter on an atlas of a real mesh: every face of elephant.off
// its own chart (its 3D shape, scaled), one per cell of a grid at 1024
// pixels, each at least 2 texels inside its cell's edges; the charts are
// then at least 4 texels apart. Exit 0 with a gutter of 4, 11 with 12 (the
// map itself stays injective), and the closest distance reported is
// between the two.
TEST(Cli, CertifyGutterJudgesAnAtlasOfARealMesh) {
  std::ifstream in(std::string(CUTFOLD_DATA_DIR) + "/elephant.off");
  std::string magic;
  std::size_t nv = 0, nf = 0, ne = 0;
  in >> magic >> nv >> nf >> ne;
  std::vector<std::array<double, 3>> p(nv);
  for (auto& q : p) in >> q[0] >> q[1] >> q[2];
  std::ostringstream obj;
  obj.precision(17);
  for (const auto& q : p) obj << "v " << q[0] << ' ' << q[1] << ' ' << q[2] << '\n';
  const int grid = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(nf))));
  const double cell = 1.0 / grid, inset = 2.0 / 1024;
  std::ostringstream faces;
  for (std::size_t f = 0; f < nf; ++f) {
    int k, a, b, c;
    in >> k >> a >> b >> c;
    ASSERT_EQ(k, 3);
    auto len = [&](int i, int j) { return std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1], p[i][2] - p[j][2]); };
    const double ab = len(a, b), ac = len(a, c), bc = len(b, c);
    const double cx = (ab * ab + ac * ac - bc * bc) / (2 * ab), cy = std::sqrt(std::max(0.0, ac * ac - cx * cx));
    const double lo = std::min(0.0, cx), w = std::max(ab, cx) - lo, s = (cell - 2 * inset) / std::max(w, cy);
    const double x0 = (f % grid) * cell + inset, y0 = (f / grid) * cell + inset;
    obj << "vt " << x0 + (0 - lo) * s << ' ' << y0 << '\n'
        << "vt " << x0 + (ab - lo) * s << ' ' << y0 << '\n'
        << "vt " << x0 + (cx - lo) * s << ' ' << y0 + cy * s << '\n';
    faces << "f " << a + 1 << '/' << 3 * f + 1 << ' ' << b + 1 << '/' << 3 * f + 2 << ' ' << c + 1 << '/' << 3 * f + 3
          << '\n';
  }
  const fs::path atlas = temp("atlas.obj");
  write(atlas, obj.str() + faces.str());
  const CommandResult held = run("certify " + atlas.string() + " --gutter 3.9 --texture-size 1024");
  EXPECT_EQ(held.code, 0) << held.out;
  EXPECT_NE(held.out.find("no two charts closer (exact)"), std::string::npos) << held.out;
  const CommandResult wide = run("certify " + atlas.string() + " --gutter 12 --texture-size 1024 --json");
  EXPECT_EQ(wide.code, 11) << wide.out;
  const auto j = nlohmann::json::parse(wide.out);
  EXPECT_TRUE(j["injective"].get<bool>());
  EXPECT_FALSE(j["gutter"]["held"].get<bool>());
  EXPECT_EQ(j["gutter"]["charts"].get<std::size_t>(), nf);
  EXPECT_GT(j["gutter"]["close_pairs"].get<std::size_t>(), 0u);
  EXPECT_GE(j["gutter"]["closest_texels"].get<double>(), 3.9);
  EXPECT_LT(j["gutter"]["closest_texels"].get<double>(), 12);
  EXPECT_EQ(run("certify " + atlas.string() + " --texture-size 512").code, 2);  // --texture-size needs --gutter
  EXPECT_EQ(run("certify " + atlas.string() + " --gutter -1").code, 2);
  fs::remove(atlas);
}
