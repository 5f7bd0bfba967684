// A deterministic mutation fuzzer over every reader: seeds from
// tests/fuzz/corpus (and binary PLY/STL/OFF made here), mutated with a fixed
// seed; each mutant must end in a result or in one clean cutfold::Error
// (fuzz_one.hpp). CUTFOLD_FUZZ_RUNS sets the mutants per seed (default 150;
// scripts/sanitize.sh runs many more under the sanitizers).
#include <gtest/gtest.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>

#include "fuzz_one.hpp"

namespace {

struct Seed {
  std::string name;
  fuzz::Kind kind;
  std::string bytes;
};

std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <class T>
void put(std::string& s, T v, bool big = false) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof v);
  if (big) std::reverse(b, b + sizeof v);
  s.append(b, sizeof v);
}

std::vector<Seed> seeds() {
  std::vector<Seed> out;
  for (const auto& e : std::filesystem::directory_iterator(CUTFOLD_FUZZ_CORPUS)) {
    const std::string n = e.path().filename().string();
    fuzz::Kind k = n.ends_with(".uv.obj")            ? fuzz::Kind::UvObj
                   : n.ends_with(".exact-uv.txt")      ? fuzz::Kind::SideFile
                   : n.ends_with(".correspondence")    ? fuzz::Kind::Correspondence
                   : n.ends_with(".landmarks.txt")     ? fuzz::Kind::Landmarks
                   : n.ends_with(".list")              ? fuzz::Kind::BatchList
                   : n.ends_with(".jsonl")             ? fuzz::Kind::BatchResults
                   : n.ends_with(".off")          ? fuzz::Kind::Off
                   : n.ends_with(".obj")          ? fuzz::Kind::Obj
                   : n.ends_with(".ply")          ? fuzz::Kind::Ply
                                                  : fuzz::Kind::Stl;
    out.push_back({n, k, read(e.path())});
  }
  std::sort(out.begin(), out.end(), [](const Seed& a, const Seed& b) { return a.name < b.name; });
  // Binary seeds: a tetrahedron as little-endian PLY, binary STL and OFF BINARY.
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const int f[4][3] = {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}};
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  for (auto& q : p)
    for (float c : q) put(ply, c);
  for (auto& t : f) {
    ply.push_back(3);
    for (int i : t) put(ply, static_cast<std::int32_t>(i));
  }
  out.push_back({"binary.ply", fuzz::Kind::Ply, ply});
  std::string stl(80, ' ');
  put(stl, std::uint32_t{4});
  for (auto& t : f) {
    for (int k = 0; k < 3; ++k) put(stl, 0.0f);
    for (int i : t)
      for (float c : p[i]) put(stl, c);
    put(stl, std::uint16_t{0});
  }
  out.push_back({"binary.stl", fuzz::Kind::Stl, stl});
  std::string off = "OFF BINARY\n";
  put(off, std::int32_t{4}, true);
  put(off, std::int32_t{4}, true);
  put(off, std::int32_t{0}, true);
  for (auto& q : p)
    for (float c : q) put(off, c, true);
  for (auto& t : f) {
    put(off, std::int32_t{3}, true);
    for (int i : t) put(off, static_cast<std::int32_t>(i), true);
    put(off, std::int32_t{0}, true);
  }
  out.push_back({"binary.off", fuzz::Kind::Off, off});
  return out;
}

// Tokens worth planting: extremes of every number type the readers parse.
const char* kTokens[] = {"0", "-1", "1e308", "-1e308", "1e-320", "nan", "inf", "-inf", "4294967296", "2147483648",
                         "9223372036854775807", "-9223372036854775808", "99999999999999999999999", "0x10", "+",
                         "-", "1/", "/1", "//", "1//1", "\\", "#", "\r", "\t", "\x1b[2J", "\xff\xfe",
                         "3 0 1 2 3 4 5 6 7", "element face 1000000000", "property list float float vertex_indices",
                         "vertices 1000000000", "1 -9223372036854775800 1 0"};

std::string mutate(const std::string& s, std::mt19937_64& rng) {
  std::string m = s;
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    const std::size_t at = m.empty() ? 0 : rng() % (m.size() + 1);
    switch (rng() % 8) {
      case 0:  // flip a bit
        if (!m.empty()) m[at % m.size()] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1:  // insert a random byte
        m.insert(m.begin() + static_cast<std::ptrdiff_t>(at), static_cast<char>(rng() % 256));
        break;
      case 2:  // delete a run
        if (!m.empty()) m.erase(at % m.size(), 1 + rng() % 8);
        break;
      case 3:  // truncate
        m.resize(at);
        break;
      case 4: {  // replace a token with an extreme one
        std::size_t b = m.find_first_of(" \n", at);
        if (b == std::string::npos) break;
        std::size_t end = m.find_first_of(" \n", b + 1);
        if (end == std::string::npos) end = m.size();
        m.replace(b + 1, end - b - 1, kTokens[rng() % std::size(kTokens)]);
        break;
      }
      case 5: {  // duplicate a line
        std::size_t b = m.rfind('\n', at);
        b = b == std::string::npos ? 0 : b + 1;
        std::size_t end = m.find('\n', b);
        if (end == std::string::npos) end = m.size();
        m.insert(b, m.substr(b, end - b + 1));
        break;
      }
      case 6:  // insert a planted token
        m.insert(at, std::string(" ") + kTokens[rng() % std::size(kTokens)] + " ");
        break;
      case 7:  // a long run of one byte
        m.insert(at, std::string(1 + rng() % 5000, "9 \n\\/#-"[rng() % 7]));
        break;
    }
  }
  return m;
}

}  // namespace

TEST(Fuzz, EveryReaderEndsInAResultOrOneCleanError) {
  const char* env = std::getenv("CUTFOLD_FUZZ_RUNS");
  const long runs = env ? std::max(1L, std::atol(env)) : 150;
  std::mt19937_64 rng(20261214);
  long total = 0;
  for (const Seed& s : seeds()) {
    ASSERT_EQ(fuzz::run_one(s.kind, s.bytes), "") << "the seed " << s.name << " itself fails";
    for (long i = 0; i < runs; ++i) {
      const std::string m = mutate(s.bytes, rng);
      const std::string fault = fuzz::run_one(s.kind, m);
      ++total;
      if (!fault.empty()) {
        const std::filesystem::path keep =
            std::filesystem::temp_directory_path() / ("cutfold-fuzz-crash-" + s.name + "-" + std::to_string(i));
        std::ofstream(keep, std::ios::binary) << m;
        ADD_FAILURE() << s.name << " mutant " << i << ": " << fault << " (input kept in " << keep << ")";
      }
    }
  }
  RecordProperty("mutants", static_cast<int>(total));
}
