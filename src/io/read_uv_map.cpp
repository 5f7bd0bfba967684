#include "cutfold/io/read_uv_map.hpp"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cutfold/error.hpp"
#include "cutfold/mesh/soup.hpp"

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
  if (!parse_number(t, v)) fail(file, line, "expected a number, found " + quote_input(t));
  return v;  // an overflow is an infinity: certify_uv_map names it as NonFinite
}

std::int64_t index(const std::string& file, std::int64_t line, std::string_view t, std::size_t count) {
  std::int64_t v = 0;
  if (!parse_integer(t, v) || v == 0) fail(file, line, "expected an index, found " + quote_input(t));
  if (v < 0 && static_cast<std::int64_t>(count) + v < 0)
    fail(file, line, "the index " + std::to_string(v) + " counts back past the first element: only " +
                         std::to_string(count) + " are read by this line");
  return v > 0 ? v - 1 : static_cast<std::int64_t>(count) + v;
}

}  // namespace

UvMap read_uv_map(const std::string& path) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading", Location{path});
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) throw IoError(path + ": read error", Location{path});
  const std::string text = ss.str();
  UvMap m;
  m.source = path;
  struct Pending {
    std::vector<std::int64_t> v, t;
    std::int64_t line;
  };
  std::vector<Pending> faces;
  ObjLines lines(text);
  std::string_view l;
  while (lines.next(l)) {
    const std::int64_t line = lines.line();
    if (auto c = l.find('#'); c != std::string_view::npos) l = l.substr(0, c);
    auto tk = tokens(l);
    if (tk.empty()) continue;
    if (tk[0] == "v") {
      if (tk.size() < 4) fail(path, line, "a vertex needs 3 coordinates");
      m.positions.push_back({number(path, line, tk[1]), number(path, line, tk[2]), number(path, line, tk[3])});
    } else if (tk[0] == "vt") {
      // vt u [v [w]]: a missing v is 0 (the OBJ specification's default).
      if (tk.size() < 2) fail(path, line, "a texture coordinate needs at least u");
      m.uv.push_back({number(path, line, tk[1]), tk.size() > 2 ? number(path, line, tk[2]) : 0.0});
      m.uv_line.push_back(line);
    } else if (tk[0] == "f") {
      Pending p;
      p.line = line;
      for (std::size_t i = 1; i < tk.size(); ++i) {
        auto s1 = tk[i].find('/');
        if (s1 == std::string_view::npos || s1 + 1 >= tk[i].size() || tk[i][s1 + 1] == '/')
          throw Unsupported(path + ":" + std::to_string(line) + ": face " + std::to_string(faces.size()) +
                                " has a corner without a texture coordinate (" + quote_input(tk[i]) +
                                "); certify needs f v/vt",
                            Location{path, line, static_cast<std::int64_t>(faces.size()), -1});
        auto rest = tk[i].substr(s1 + 1);
        auto s2 = rest.find('/');
        p.v.push_back(index(path, line, tk[i].substr(0, s1), m.positions.size()));
        p.t.push_back(index(path, line, rest.substr(0, s2), m.uv.size()));
      }
      if (p.v.size() < 3)
        fail(path, line, "a face needs at least 3 corners, found " + std::to_string(p.v.size()));
      faces.push_back(std::move(p));
    }
  }
  std::vector<std::uint32_t> v, t;
  for (std::size_t f = 0; f < faces.size(); ++f) {
    const auto& p = faces[f];
    v.clear();
    t.clear();
    for (std::size_t k = 0; k < p.v.size(); ++k) {
      const bool bad_v = p.v[k] < 0 || static_cast<std::size_t>(p.v[k]) >= m.positions.size();
      const bool bad_t = p.t[k] < 0 || static_cast<std::size_t>(p.t[k]) >= m.uv.size();
      if (bad_v || bad_t)
        throw BadIndex(path + ":" + std::to_string(p.line) + ": face " + std::to_string(f) + " corner " +
                           std::to_string(k + 1) + " refers to " +
                           (bad_v ? "v " + std::to_string(p.v[k] + 1) + " but there are " +
                                        std::to_string(m.positions.size()) + " v"
                                  : "vt " + std::to_string(p.t[k] + 1) + " but there are " +
                                        std::to_string(m.uv.size()) + " vt"),
                       Location{path, p.line, static_cast<std::int64_t>(f), -1});
      v.push_back(static_cast<std::uint32_t>(p.v[k]));
      t.push_back(static_cast<std::uint32_t>(p.t[k]));
    }
    m.add_polygon(v, t, p.line);
  }
  if (faces.empty()) throw EmptyMesh(path + ": the file has no f lines", Location{path});
  return m;
}

void read_exact_uv(const std::string& path, UvMap& map) {
  require_regular_file(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading", Location{path});
  std::string l;
  std::int64_t line = 0;
  std::uint64_t bytes = 0;
  auto next = [&]() {
    while (std::getline(in, l)) {
      ++line;
      bytes += l.size() + 1;
      if (!l.empty() && l.back() == '\r') l.pop_back();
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
  std::vector<std::array<Dyadic, 2>> exact(n);
  // The span of the fixed-point form certify builds: from the lowest
  // exponent to the highest top bit (bits of the mantissa + exponent).
  long lowest = 0, highest = 0;
  std::int64_t lowest_line = 0, highest_line = 0;
  bool any = false;
  for (std::size_t i = 0; i < n; ++i) {
    if (!next()) fail(path, line, "the file ends after " + std::to_string(i) + " of " + std::to_string(n) + " vertices");
    auto tk = tokens(l);
    if (tk.size() != 4) fail(path, line, "expected 4 integers, found " + std::to_string(tk.size()) + " fields");
    for (int k = 0; k < 2; ++k) {
      Dyadic d;
      std::string_view m = tk[2 * k];
      std::string_view digits = !m.empty() && m[0] == '-' ? m.substr(1) : m;
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos)
        fail(path, line, "expected a decimal mantissa, found " + quote_input(m));
      if (digits.size() > kMaxSideFileMantissaDigits)
        fail(path, line, "a mantissa of " + std::to_string(digits.size()) + " digits, beyond the " +
                             std::to_string(kMaxSideFileMantissaDigits) + " cutfold ever writes");
      if (d.mantissa.set_str(std::string(m), 10) != 0) fail(path, line, "bad mantissa " + quote_input(m));
      std::int64_t e = 0;
      auto t = tk[2 * k + 1];
      auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), e);
      if (ec != std::errc() || p != t.data() + t.size() || e < -kMaxSideFileExponent || e > kMaxSideFileExponent)
        fail(path, line, "expected an exponent between " + std::to_string(-kMaxSideFileExponent) + " and " +
                             std::to_string(kMaxSideFileExponent) + ", found " + quote_input(t));
      d.exponent = static_cast<long>(e);
      if (sgn(d.mantissa) != 0) {
        const long top = static_cast<long>(mpz_sizeinbase(d.mantissa.get_mpz_t(), 2)) + d.exponent;
        if (!any || d.exponent < lowest) lowest = d.exponent, lowest_line = line;
        if (!any || top > highest) highest = top, highest_line = line;
        any = true;
      }
      exact[i][k] = std::move(d);
    }
  }
  // Every coordinate is held with (highest - lowest) bits in the check:
  // cap that memory by the file's size (64 bytes per byte read, at least
  // 16 MB), so the work stays proportional to the file.
  if (any) {
    const double span = static_cast<double>(highest) - static_cast<double>(lowest);
    const double total_bits = 2.0 * static_cast<double>(n) * span;
    const double allowed_bits = std::max(double(1 << 27), 512.0 * static_cast<double>(bytes));
    if (total_bits > allowed_bits)
      fail(path, lowest_line,
           "the coordinates span 2^" + std::to_string(lowest) + " (line " + std::to_string(lowest_line) +
               ") to 2^" + std::to_string(highest) + " (line " + std::to_string(highest_line) + "): " +
               std::to_string(static_cast<long long>(span)) + " bits per coordinate, " +
               std::to_string(static_cast<long long>(total_bits / 8e6)) + " MB to check a file of " +
               std::to_string(bytes) + " bytes; not a side file cutfold writes");
  }
  map.exact_uv = std::move(exact);
}

}  // namespace cutfold
