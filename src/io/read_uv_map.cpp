#include "cutfold/io/read_uv_map.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

[[noreturn]] void fail(const std::string& file, std::int64_t line, const std::string& msg) {
  throw ParseError(file + ":" + std::to_string(line) + ": " + msg, Location{file, line, -1, -1});
}

std::vector<std::string_view> tokens(std::string_view l) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < l.size()) {
    while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r')) ++i;
    std::size_t b = i;
    while (i < l.size() && l[i] != ' ' && l[i] != '\t' && l[i] != '\r') ++i;
    if (i > b) out.push_back(l.substr(b, i - b));
  }
  return out;
}

double number(const std::string& file, std::int64_t line, std::string_view t) {
  double v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size()) fail(file, line, "expected a number, found '" + std::string(t) + "'");
  return v;
}

std::int64_t index(const std::string& file, std::int64_t line, std::string_view t, std::size_t count) {
  std::int64_t v = 0;
  const char* b = t.data();
  if (!t.empty() && *b == '+') ++b;
  auto [p, ec] = std::from_chars(b, t.data() + t.size(), v);
  if (ec != std::errc() || p != t.data() + t.size() || v == 0)
    fail(file, line, "expected an index, found '" + std::string(t) + "'");
  return v > 0 ? v - 1 : static_cast<std::int64_t>(count) + v;
}

}  // namespace

UvMap read_uv_map(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading", Location{path});
  UvMap m;
  m.source = path;
  struct Pending {
    std::vector<std::int64_t> v, t;
    std::int64_t line;
  };
  std::vector<Pending> faces;
  std::string l;
  std::int64_t line = 0;
  while (std::getline(in, l)) {
    ++line;
    if (auto c = l.find('#'); c != std::string::npos) l.resize(c);
    auto tk = tokens(l);
    if (tk.empty()) continue;
    if (tk[0] == "v") {
      if (tk.size() < 4) fail(path, line, "a vertex needs 3 coordinates");
      m.positions.push_back({number(path, line, tk[1]), number(path, line, tk[2]), number(path, line, tk[3])});
    } else if (tk[0] == "vt") {
      if (tk.size() < 3) fail(path, line, "a texture coordinate needs u and v");
      m.uv.push_back({number(path, line, tk[1]), number(path, line, tk[2])});
    } else if (tk[0] == "f") {
      Pending p;
      p.line = line;
      for (std::size_t i = 1; i < tk.size(); ++i) {
        auto s1 = tk[i].find('/');
        if (s1 == std::string_view::npos || s1 + 1 >= tk[i].size() || tk[i][s1 + 1] == '/')
          throw Unsupported(path + ":" + std::to_string(line) + ": face " + std::to_string(faces.size()) +
                                " has no texture coordinates; certify needs f v/vt",
                            Location{path, line, static_cast<std::int64_t>(faces.size()), -1});
        auto rest = tk[i].substr(s1 + 1);
        auto s2 = rest.find('/');
        p.v.push_back(index(path, line, tk[i].substr(0, s1), m.positions.size()));
        p.t.push_back(index(path, line, rest.substr(0, s2), m.uv.size()));
      }
      if (p.v.size() < 3) fail(path, line, "a face needs at least 3 corners");
      faces.push_back(std::move(p));
    }
  }
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& p = faces[f];
    for (std::size_t k = 0; k < p.v.size(); ++k) {
      if (p.v[k] < 0 || static_cast<std::size_t>(p.v[k]) >= m.positions.size() || p.t[k] < 0 ||
          static_cast<std::size_t>(p.t[k]) >= m.uv.size())
        throw BadIndex(path + ":" + std::to_string(p.line) + ": face " + std::to_string(f) +
                           " refers to a missing v or vt",
                       Location{path, p.line, static_cast<std::int64_t>(f), -1});
    }
    if (p.v.size() > 3) ++m.triangulated_polygons;
    for (std::size_t k = 1; k + 1 < p.v.size(); ++k) {
      m.position_faces.push_back({static_cast<std::uint32_t>(p.v[0]), static_cast<std::uint32_t>(p.v[k]),
                                  static_cast<std::uint32_t>(p.v[k + 1])});
      m.uv_faces.push_back({static_cast<std::uint32_t>(p.t[0]), static_cast<std::uint32_t>(p.t[k]),
                            static_cast<std::uint32_t>(p.t[k + 1])});
      m.face_polygon.push_back(static_cast<std::uint32_t>(f));
    }
    m.polygon_line.push_back(p.line);
  }
  if (m.uv_faces.empty()) throw EmptyMesh(path + ": the file has no faces", Location{path});
  return m;
}

void read_exact_uv(const std::string& path, UvMap& map) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open for reading", Location{path});
  std::string l;
  std::int64_t line = 0;
  auto next = [&]() {
    while (std::getline(in, l)) {
      ++line;
      if (!l.empty() && l[0] != '#') return true;
    }
    return false;
  };
  if (!next() || l != "cutfold exact-uv 1") fail(path, line, "expected the header 'cutfold exact-uv 1'");
  if (!next()) fail(path, line, "expected 'vertices N'");
  std::istringstream hs(l);
  std::string word;
  std::size_t n = 0;
  if (!(hs >> word >> n) || word != "vertices") fail(path, line, "expected 'vertices N'");
  if (n != map.uv.size())
    fail(path, line, "the side file has " + std::to_string(n) + " vertices but the map has " +
                         std::to_string(map.uv.size()) + " vt");
  map.exact_uv.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    if (!next()) fail(path, line, "the file ends after " + std::to_string(i) + " of " + std::to_string(n) + " vertices");
    auto tk = tokens(l);
    if (tk.size() != 4) fail(path, line, "expected 4 integers");
    for (int k = 0; k < 2; ++k) {
      Dyadic d;
      if (d.mantissa.set_str(std::string(tk[2 * k]), 10) != 0) fail(path, line, "bad mantissa");
      std::int64_t e = 0;
      auto t = tk[2 * k + 1];
      auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), e);
      if (ec != std::errc() || p != t.data() + t.size()) fail(path, line, "bad exponent");
      d.exponent = static_cast<long>(e);
      map.exact_uv[i][k] = d;
    }
  }
}

}  // namespace cutfold
