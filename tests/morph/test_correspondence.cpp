// The correspondence file and verify_correspondence: a morph's file read
// back verifies (a sphere-like object onto a genus-2 one of CGAL's data
// set), and every tampering fails with the claim it breaks: one
// barycentric coordinate changed, a refinement triangle dropped, two
// triangles' faces swapped, two of A's triangles swapped, one uv moved, the
// meshes given the wrong way round; malformed files are parse errors with
// their line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cutfold/error.hpp"
#include "cutfold/morph/correspondence.hpp"
#include "cutfold/morph/morph.hpp"

using namespace cutfold;
namespace fs = std::filesystem;

namespace {

std::vector<std::string> lines_of(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> out;
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

void write_lines(const fs::path& p, const std::vector<std::string>& lines) {
  std::ofstream o(p);
  for (const auto& l : lines) o << l << '\n';
}

std::vector<std::string> split(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> t;
  for (std::string w; in >> w;) t.push_back(w);
  return t;
}

std::string join(const std::vector<std::string>& t) {
  std::string s;
  for (std::size_t i = 0; i < t.size(); ++i) s += (i ? " " : "") + t[i];
  return s;
}

// Index of the first line of `section`'s records (after its header line).
std::size_t section_start(const std::vector<std::string>& lines, const std::string& header) {
  for (std::size_t i = 0; i < lines.size(); ++i)
    if (lines[i].rfind(header, 0) == 0) return i + 1;
  ADD_FAILURE() << "no " << header;
  return 0;
}

struct Fixture {
  ConnectedMesh a, b;
  fs::path dir, file;
  fs::path glb{};
  std::vector<std::array<double, 3>> on_a{}, on_b{};
  std::vector<std::array<std::uint32_t, 3>> triangles{};
  ~Fixture() { fs::remove_all(dir); }
};

Fixture& morph_once() {
  static std::unique_ptr<Fixture> f = [] {
    const std::string data = CUTFOLD_DATA_DIR;
    auto x = std::make_unique<Fixture>(
        Fixture{load_connected_mesh(data + "/sphere.off"), load_connected_mesh(data + "/elk.off"), {}, {}});
    x->dir = fs::temp_directory_path() / ("cutfold-corr-" + std::to_string(::getpid()));
    MorphOptions o;
    o.frames = 2;
    o.picture_size = 64;
    MorphResult run = morph(x->a, x->b, "sphere-elk", x->dir.string(), o);
    EXPECT_TRUE(run.correspondence.holds) << run.correspondence.problem;
    x->file = run.correspondence_path;
    x->glb = run.glb_path;
    x->on_a = run.refinement.on_a;
    x->on_b = run.refinement.on_b;
    x->triangles = run.refinement.triangles;
    return x;
  }();
  return *f;
}

CorrespondenceVerdict verify_lines(const std::vector<std::string>& lines, const std::string& name) {
  Fixture& f = morph_once();
  const fs::path p = f.dir / (name + ".correspondence");
  write_lines(p, lines);
  return verify_correspondence(f.a, f.b, read_correspondence(p.string()));
}

void expect_fails(const CorrespondenceVerdict& v, const std::string& claim) {
  EXPECT_FALSE(v.holds);
  EXPECT_EQ(v.problem.rfind(claim, 0), 0u) << v.problem;
  ASSERT_FALSE(v.claims.empty());
  EXPECT_FALSE(v.claims.back().second);
}

}  // namespace

TEST(Correspondence, AMorphsFileReadsBackAndHolds) {
  Fixture& f = morph_once();
  const Correspondence c = read_correspondence(f.file.string());
  EXPECT_EQ(c.a.mesh_faces, f.a.mesh().number_of_faces());
  EXPECT_EQ(c.b.mesh_faces, f.b.mesh().number_of_faces());
  const CorrespondenceVerdict v = verify_correspondence(f.a, f.b, c);
  EXPECT_TRUE(v.holds) << v.problem;
  EXPECT_EQ(v.claims.size(), 8u);
  for (const auto& [what, held] : v.claims) EXPECT_TRUE(held) << what;
  EXPECT_EQ(v.derived.size(), 1u);
  // The areas, summed exactly, agree with what they follow from.
  const CorrespondenceVerdict full = verify_correspondence(f.a, f.b, c, true);
  EXPECT_TRUE(full.holds) << full.problem;
  EXPECT_TRUE(full.derived.empty());
  EXPECT_GT(v.triangles, c.a.triangles.size());  // the refinement refines A
  EXPECT_GT(v.triangles, c.b.triangles.size());  // and B
  // The text written is the text the reader's data writes again.
  std::ifstream in(f.file);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(correspondence_text(c), text);
}

TEST(Correspondence, OneBarycentricCoordinateChangedFails) {
  auto lines = lines_of(morph_once().file);
  const std::size_t r = section_start(lines, "refinement ");
  // A vertex strictly inside its triangle of A: move weight between two coordinates.
  for (std::size_t i = r;; ++i) {
    ASSERT_EQ(lines[i].rfind("r ", 0), 0u);
    auto t = split(lines[i]);
    if (mpq_class(t[2]) > 0 && mpq_class(t[3]) > 0) {
      mpq_class x0(t[2]), x1(t[3]);
      x0.canonicalize();
      x1.canonicalize();
      const mpq_class d = std::min(x0, x1) / 2;
      t[2] = mpq_class(x0 - d).get_str();
      t[3] = mpq_class(x1 + d).get_str();
      lines[i] = join(t);
      break;
    }
  }
  expect_fails(verify_lines(lines, "bary"), "every refinement vertex is one point of the square");
}

namespace {
// The file's lines with `change` applied to the first two coordinates in A
// of the first vertex where both are positive.
std::vector<std::string> with_two_coordinates_changed(
    const std::function<void(mpq_class&, mpq_class&)>& change) {
  auto lines = lines_of(morph_once().file);
  const std::size_t r = section_start(lines, "refinement ");
  for (std::size_t i = r; i < lines.size() && lines[i].rfind("r ", 0) == 0; ++i) {
    auto t = split(lines[i]);
    mpq_class x0(t[2]), x1(t[3]);
    x0.canonicalize();
    x1.canonicalize();
    if (x0 > 0 && x1 > 0) {
      change(x0, x1);
      t[2] = x0.get_str();
      t[3] = x1.get_str();
      lines[i] = join(t);
      return lines;
    }
  }
  ADD_FAILURE() << "no vertex with two positive coordinates in A";
  return lines;
}
}  // namespace

TEST(Correspondence, AWeightMovedFarBelowDoublePrecisionFails) {
  // The point moves by about 2^-200 of an edge: no double sees it, the
  // integer check does.
  const mpq_class tiny(mpz_class(1), mpz_class(1) << 200);
  auto lines = with_two_coordinates_changed([&](mpq_class& x0, mpq_class& x1) {
    const mpq_class d = std::min(x0, x1) * tiny;
    x0 -= d;
    x1 += d;
  });
  expect_fails(verify_lines(lines, "bary-tiny"), "every refinement vertex is one point of the square");
  EXPECT_NE(verify_lines(lines, "bary-tiny").problem.find("through B's triangle"), std::string::npos);
}

TEST(Correspondence, CoordinatesSummingToOnePlusTwoToTheMinus200Fail) {
  const mpq_class tiny(mpz_class(1), mpz_class(1) << 200);
  auto lines = with_two_coordinates_changed([&](mpq_class& x0, mpq_class&) { x0 += tiny; });
  const CorrespondenceVerdict v = verify_lines(lines, "bary-sum");
  expect_fails(v, "every refinement vertex is one point of the square");
  EXPECT_NE(v.problem.find("do not sum to 1"), std::string::npos) << v.problem;
}

TEST(Correspondence, ADroppedTriangleFails) {
  auto lines = lines_of(morph_once().file);
  const std::size_t r = section_start(lines, "refinement ");
  auto head = split(lines[r - 1]);
  head[2] = std::to_string(std::stoul(head[2]) - 1);
  lines[r - 1] = join(head);
  ASSERT_EQ(lines[lines.size() - 1], "end");
  lines.erase(lines.end() - 2);  // the last refinement triangle
  expect_fails(verify_lines(lines, "drop"), "the refinement is a homeomorphism onto the unit square");
}

TEST(Correspondence, TwoTrianglesFacesSwappedFail) {
  auto lines = lines_of(morph_once().file);
  // Two refinement triangles with different triangles of A: swap their claims.
  const std::size_t last = lines.size() - 2;
  auto t1 = split(lines[last]);
  for (std::size_t i = last - 1;; --i) {
    auto t2 = split(lines[i]);
    ASSERT_EQ(t2[0], "t");
    if (t2[4] != t1[4]) {
      std::swap(t1[4], t2[4]);
      lines[last] = join(t1);
      lines[i] = join(t2);
      break;
    }
  }
  expect_fails(verify_lines(lines, "swap"), "every refinement triangle lies in its triangle of A and of B");
}

TEST(Correspondence, TwoOfAsTrianglesSwappedFail) {
  auto lines = lines_of(morph_once().file);
  const std::size_t a = section_start(lines, "map a ");
  const std::size_t V = std::stoul(split(lines[a - 1])[4]);
  std::swap(lines[a + V], lines[a + V + 1]);
  expect_fails(verify_lines(lines, "swap-a"), "every refinement vertex is one point of the square");
}

TEST(Correspondence, OneUvMovedFails) {
  auto lines = lines_of(morph_once().file);
  const std::size_t a = section_start(lines, "map a ");
  // A disc vertex inside the square: nudge its u.
  for (std::size_t i = a;; ++i) {
    auto t = split(lines[i]);
    ASSERT_TRUE(t[0] == "p" || t[0] == "m");
    const std::size_t u = t.size() - 2;
    mpq_class x(t[u]), y(t[u + 1]);
    x.canonicalize();
    y.canonicalize();
    if (x > 0 && x < 1 && y > 0 && y < 1) {
      t[u] = mpq_class(x + mpq_class(1, 1 << 30)).get_str();
      lines[i] = join(t);
      break;
    }
  }
  const CorrespondenceVerdict v = verify_lines(lines, "uv");
  EXPECT_FALSE(v.holds);
  EXPECT_FALSE(v.problem.empty());
}

TEST(Correspondence, TheMeshesTheWrongWayRoundFail) {
  Fixture& f = morph_once();
  const CorrespondenceVerdict v = verify_correspondence(f.b, f.a, read_correspondence(f.file.string()));
  expect_fails(v, "A's disc refines A's surface");
}

TEST(Correspondence, MalformedFilesAreParseErrorsWithTheirLine) {
  auto lines = lines_of(morph_once().file);
  auto expect_parse = [&](std::vector<std::string> l, const std::string& name, std::int64_t line) {
    const fs::path p = morph_once().dir / (name + ".correspondence");
    write_lines(p, l);
    try {
      read_correspondence(p.string());
      ADD_FAILURE() << name << ": no error";
    } catch (const ParseError& e) {
      EXPECT_EQ(e.where().line, line) << name << ": " << e.what();
      EXPECT_EQ(e.where().file, p.string());
    }
  };
  auto l = lines;
  l.pop_back();
  expect_parse(l, "no-end", static_cast<std::int64_t>(lines.size()) - 1);
  l = lines;
  auto t = split(l[2]);
  t[t.size() - 1] = "1/0";
  l[2] = join(t);
  expect_parse(l, "zero-den", 3);
  l = lines;
  t = split(l[2]);
  t[t.size() - 1] = std::string(5000, '7');
  l[2] = join(t);
  expect_parse(l, "huge", 3);
  l = lines;
  l[0] = "cutfold-correspondence 3";
  expect_parse(l, "version", 1);
  l = lines;
  l[2] = "q 1 2 3";
  expect_parse(l, "record", 3);
  EXPECT_THROW(read_correspondence((morph_once().dir / "missing").string()), IoError);
}

// The .glb read here with its own parser (header, chunks, JSON) and every
// structural rule the viewer relies on checked: lengths, alignment,
// accessor bounds, counts, min/max against the data, the morph target and
// its animation; and its numbers are modified-A and modified-B in float32.
TEST(Morph, GlbHoldsModifiedAWithModifiedBAsAMorphTarget) {
  Fixture& f = morph_once();
  std::ifstream in(f.glb, std::ios::binary);
  const std::string g((std::istreambuf_iterator<char>(in)), {});
  auto u32 = [&](std::size_t at) {
    std::uint32_t x = 0;
    std::memcpy(&x, g.data() + at, 4);
    return x;
  };
  ASSERT_GE(g.size(), 28u);
  EXPECT_EQ(g.substr(0, 4), "glTF");
  EXPECT_EQ(u32(4), 2u);
  EXPECT_EQ(u32(8), g.size());
  const std::uint32_t json_len = u32(12);
  EXPECT_EQ(g.substr(16, 4), "JSON");
  EXPECT_EQ(json_len % 4, 0u);
  ASSERT_LE(20 + json_len + 8, g.size());
  const nlohmann::json j = nlohmann::json::parse(g.substr(20, json_len));
  const std::size_t bin_at = 20 + json_len;
  const std::uint32_t bin_len = u32(bin_at);
  EXPECT_EQ(g.substr(bin_at + 4, 4), std::string("BIN\0", 4));
  EXPECT_EQ(bin_at + 8 + bin_len, g.size());
  const char* bin = g.data() + bin_at + 8;
  EXPECT_EQ(j["asset"]["version"], "2.0");
  ASSERT_EQ(j["buffers"].size(), 1u);
  const std::size_t buffer_len = j["buffers"][0]["byteLength"];
  EXPECT_LE(buffer_len, bin_len);
  EXPECT_GE(buffer_len + 3, bin_len);
  for (const auto& v : j["bufferViews"]) {
    const std::size_t off = v["byteOffset"], len = v["byteLength"];
    EXPECT_EQ(off % 4, 0u);
    EXPECT_LE(off + len, buffer_len);
  }
  auto components = [](const std::string& type) { return type == "VEC3" ? 3 : type == "VEC2" ? 2 : type == "SCALAR" ? 1 : 0; };
  for (const auto& a : j["accessors"]) {
    const auto& v = j["bufferViews"][a["bufferView"].get<std::size_t>()];
    const std::size_t need = a["count"].get<std::size_t>() * 4 * components(a["type"]);
    EXPECT_GT(components(a["type"]), 0);
    EXPECT_TRUE(a["componentType"] == 5126 || a["componentType"] == 5125);
    EXPECT_LE(need, v["byteLength"].get<std::size_t>());
  }
  auto floats = [&](std::size_t accessor) {
    const auto& a = j["accessors"][accessor];
    const auto& v = j["bufferViews"][a["bufferView"].get<std::size_t>()];
    std::vector<float> x(a["count"].get<std::size_t>() * components(a["type"]));
    std::memcpy(x.data(), bin + v["byteOffset"].get<std::size_t>(), 4 * x.size());
    return x;
  };
  const auto& prim = j["meshes"][0]["primitives"][0];
  const std::size_t n = f.on_a.size();
  const std::size_t pos = prim["attributes"]["POSITION"], nor = prim["attributes"]["NORMAL"];
  const std::size_t dpos = prim["targets"][0]["POSITION"], dnor = prim["targets"][0]["NORMAL"];
  for (auto acc : {pos, nor, dpos, dnor}) EXPECT_EQ(j["accessors"][acc]["count"], n);
  EXPECT_EQ(j["meshes"][0]["weights"].size(), prim["targets"].size());
  // min and max of POSITION and of the target's POSITION are the data's.
  for (auto acc : {pos, dpos}) {
    const auto x = floats(acc);
    for (int k = 0; k < 3; ++k) {
      float lo = x[k], hi = x[k];
      for (std::size_t v = 0; v < n; ++v) lo = std::min(lo, x[3 * v + k]), hi = std::max(hi, x[3 * v + k]);
      EXPECT_EQ(j["accessors"][acc]["min"][k].get<float>(), lo);
      EXPECT_EQ(j["accessors"][acc]["max"][k].get<float>(), hi);
    }
  }
  // Indices: the refinement's triangles.
  const auto& ia = j["accessors"][prim["indices"].get<std::size_t>()];
  EXPECT_EQ(ia["componentType"], 5125);
  ASSERT_EQ(ia["count"], 3 * f.triangles.size());
  const auto& iv = j["bufferViews"][ia["bufferView"].get<std::size_t>()];
  for (std::size_t t = 0; t < f.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k) {
      std::uint32_t x = 0;
      std::memcpy(&x, bin + iv["byteOffset"].get<std::size_t>() + 4 * (3 * t + k), 4);
      ASSERT_EQ(x, f.triangles[t][k]);
    }
  // Base = modified-A, base + target = modified-B (float32).
  const auto P = floats(pos), D = floats(dpos);
  for (std::size_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(P[3 * v + k], static_cast<float>(f.on_a[v][k]));
      EXPECT_NEAR(P[3 * v + k] + D[3 * v + k], static_cast<float>(f.on_b[v][k]), 1e-6 * (1 + std::fabs(f.on_b[v][k])));
    }
  // Unit normals at both ends.
  const auto N = floats(nor), DN = floats(dnor);
  for (std::size_t v = 0; v < n; v += 7) {
    double la = 0, lb = 0;
    for (int k = 0; k < 3; ++k) la += N[3 * v + k] * N[3 * v + k], lb += std::pow(N[3 * v + k] + DN[3 * v + k], 2);
    EXPECT_NEAR(la, 1.0, 1e-5);
    EXPECT_NEAR(lb, 1.0, 1e-5);
  }
  // The animation runs the one weight from 0 to 1.
  const auto& anim = j["animations"][0];
  EXPECT_EQ(anim["channels"][0]["target"]["path"], "weights");
  const auto times = floats(anim["samplers"][0]["input"]), w = floats(anim["samplers"][0]["output"]);
  ASSERT_EQ(times.size(), 2u);
  EXPECT_EQ(w, (std::vector<float>{0.0f, 1.0f}));
  EXPECT_LT(times[0], times[1]);
}

// make_morph writes nothing and gives the same morph on one thread as on
// two (the frames, positions and normals, also those of morph_frames); with Alignment::Box the last frame is B moved and scaled onto A's bounding
// box (checked on the frames' own boxes), and the correspondence, which is
// of the maps, still holds.
TEST(Morph, InMemoryOnOneOrTwoThreadsAndFittedOntoAsBox) {
  const std::string dir = CUTFOLD_DATA_DIR;
  const ConnectedMesh a = load_connected_mesh(dir + "/elk.off");
  const ConnectedMesh b = load_connected_mesh(dir + "/sphere.off");
  MorphOptions o;
  o.frames = 3;
  o.unfold.draw.method = DrawingMethod::Tutte;
  o.unfold.draw.weights = TutteWeights::MeanValue;
  o.align = Alignment::None;
  const MorphResult plain = make_morph(a, b, o);
  EXPECT_TRUE(plain.correspondence.holds);
  EXPECT_TRUE(plain.frame_paths.empty());
  o.threads = 1;
  const MorphResult serial = make_morph(a, b, o);
  EXPECT_TRUE(serial.correspondence.holds);
  ASSERT_EQ(serial.frames.size(), plain.frames.size());
  // The frames, made half on each thread, are morph_frames' on one.
  const std::vector<MorphFrame> again =
      morph_frames(plain.closed, plain.normals_a, plain.normals_b, o.frames, o.normals);
  for (std::size_t k = 0; k < plain.frames.size(); ++k) {
    EXPECT_EQ(serial.frames[k].points, plain.frames[k].points) << k;
    EXPECT_EQ(serial.frames[k].normals, plain.frames[k].normals) << k;
    EXPECT_EQ(again[k].points, plain.frames[k].points) << k;
    EXPECT_EQ(again[k].normals, plain.frames[k].normals) << k;
  }
  EXPECT_EQ(serial.refinement.triangles, plain.refinement.triangles);
  o.threads = 3;
  EXPECT_THROW(make_morph(a, b, o), Unsupported);
  o.threads = 2;
  o.align = Alignment::Box;
  const MorphResult fitted = make_morph(a, b, o);
  EXPECT_TRUE(fitted.correspondence.holds);
  using P = std::array<double, 3>;
  auto box = [](const std::vector<P>& p, P& lo, P& hi) {
    lo = hi = p.front();
    for (const auto& q : p)
      for (int k = 0; k < 3; ++k) lo[k] = std::min(lo[k], q[k]), hi[k] = std::max(hi[k], q[k]);
  };
  P la, ha, lb, hb, lp, hp;
  box(fitted.frames.front().points, la, ha);
  box(fitted.frames.back().points, lb, hb);
  box(plain.frames.back().points, lp, hp);
  double da = 0, db = 0, dp = 0;
  for (int k = 0; k < 3; ++k) {
    da += (ha[k] - la[k]) * (ha[k] - la[k]);
    db += (hb[k] - lb[k]) * (hb[k] - lb[k]);
    dp += (hp[k] - lp[k]) * (hp[k] - lp[k]);
  }
  for (int k = 0; k < 3; ++k) EXPECT_NEAR((la[k] + ha[k]) / 2, (lb[k] + hb[k]) / 2, 1e-9 * std::sqrt(da));
  EXPECT_NEAR(std::sqrt(db), std::sqrt(da), 1e-9 * std::sqrt(da));
  EXPECT_NEAR(fitted.alignment.scale, std::sqrt(da / dp), 1e-9 * fitted.alignment.scale);
  EXPECT_GT(fitted.alignment.scale, 10.0);  // the elk is about 150 times the unit sphere
  // Frame 0 is A either way; the fitted last frame is the plain one under the similarity.
  EXPECT_EQ(fitted.frames.front().points, plain.frames.front().points);
  const auto& q = fitted.frames.back().points;
  const auto& p = plain.frames.back().points;
  for (std::size_t v = 0; v < p.size(); v += 7)
    for (int k = 0; k < 3; ++k)
      EXPECT_NEAR(q[v][k], (p[v][k] - fitted.box_b[k]) * fitted.alignment.scale + fitted.box_a[k], 1e-9 * std::sqrt(da));
}
