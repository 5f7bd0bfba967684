#include "independent_checker.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace checker {
namespace {

mpq_class decimal_to_mpq(const std::string& s) {
  // [-]digits[.digits][e[-]digits]
  std::size_t i = 0;
  bool neg = false;
  if (s[i] == '-' || s[i] == '+') neg = s[i++] == '-';
  std::string digits;
  long exp10 = 0;
  bool frac = false;
  for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
    if (s[i] == '.') frac = true;
    else {
      digits += s[i];
      if (frac) --exp10;
    }
  }
  if (i < s.size()) exp10 += std::stol(s.substr(i + 1));
  mpz_class m(digits.empty() ? "0" : digits, 10);
  mpz_class p;
  mpz_ui_pow_ui(p.get_mpz_t(), 10, static_cast<unsigned long>(std::labs(exp10)));
  mpq_class q = exp10 >= 0 ? mpq_class(m * p) : mpq_class(m, p);
  q.canonicalize();
  return neg ? mpq_class(-q) : q;
}

int orient(const std::array<mpq_class, 2>& a, const std::array<mpq_class, 2>& b, const std::array<mpq_class, 2>& c) {
  mpq_class d = (b[0] - a[0]) * (c[1] - a[1]) - (c[0] - a[0]) * (b[1] - a[1]);
  return sgn(d);
}

bool on_segment(const std::array<mpq_class, 2>& a, const std::array<mpq_class, 2>& b, const std::array<mpq_class, 2>& p) {
  return std::min(a[0], b[0]) <= p[0] && p[0] <= std::max(a[0], b[0]) && std::min(a[1], b[1]) <= p[1] &&
         p[1] <= std::max(a[1], b[1]);
}

bool segments_meet(const std::array<mpq_class, 2>& p1, const std::array<mpq_class, 2>& p2,
                   const std::array<mpq_class, 2>& q1, const std::array<mpq_class, 2>& q2) {
  int o1 = orient(p1, p2, q1), o2 = orient(p1, p2, q2), o3 = orient(q1, q2, p1), o4 = orient(q1, q2, p2);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  if (o1 == 0 && on_segment(p1, p2, q1)) return true;
  if (o2 == 0 && on_segment(p1, p2, q2)) return true;
  if (o3 == 0 && on_segment(q1, q2, p1)) return true;
  if (o4 == 0 && on_segment(q1, q2, p2)) return true;
  return false;
}

}  // namespace

ObjMap read_obj_map(const std::string& path, const std::string& exact_side_file) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("checker: cannot open " + path);
  ObjMap m;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      std::array<double, 3> p{};
      ls >> p[0] >> p[1] >> p[2];
      m.v.push_back(p);
    } else if (key == "vt") {
      std::string a, b;
      ls >> a >> b;
      m.vt.push_back({decimal_to_mpq(a), decimal_to_mpq(b)});
    } else if (key == "f") {
      std::array<int, 3> fv{}, ft{};
      for (int k = 0; k < 3; ++k) {
        std::string c;
        ls >> c;
        auto slash = c.find('/');
        if (slash == std::string::npos) throw std::runtime_error("checker: face without vt in " + path);
        fv[k] = std::stoi(c.substr(0, slash)) - 1;
        ft[k] = std::stoi(c.substr(slash + 1)) - 1;
      }
      std::string extra;
      if (ls >> extra) throw std::runtime_error("checker: a face with more than 3 corners in " + path);
      m.fv.push_back(fv);
      m.ft.push_back(ft);
    }
  }
  if (!exact_side_file.empty()) {
    std::ifstream ex(exact_side_file);
    if (!ex) throw std::runtime_error("checker: cannot open " + exact_side_file);
    std::string header;
    std::getline(ex, header);
    if (header != "cutfold exact-uv 1") throw std::runtime_error("checker: bad side file header");
    std::size_t n = 0;
    while (std::getline(ex, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream ls(line);
      std::string w;
      ls >> w;
      if (w == "vertices") {
        ls >> n;
        break;
      }
    }
    if (n != m.vt.size()) throw std::runtime_error("checker: side file count differs from the vt count");
    for (std::size_t i = 0; i < n; ++i) {
      for (int k = 0; k < 2; ++k) {
        std::string mant;
        long e = 0;
        ex >> mant >> e;
        mpq_class q{mpz_class(mant, 10)};
        if (e >= 0) q *= mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(e));
        else q /= mpq_class(mpz_class(1) << static_cast<mp_bitcnt_t>(-e));
        m.vt[i][k] = q;
      }
    }
    if (!ex) throw std::runtime_error("checker: side file ends early");
  }
  return m;
}

Verdict check_map(const ObjMap& m) {
  Verdict r;
  auto fail = [&](const std::string& why) {
    if (r.why.empty()) r.why = why;
  };
  for (std::size_t f = 0; f < m.ft.size(); ++f) {
    for (int k = 0; k < 3; ++k)
      if (m.ft[f][k] < 0 || static_cast<std::size_t>(m.ft[f][k]) >= m.vt.size()) throw std::runtime_error("checker: bad vt index");
    if (orient(m.vt[m.ft[f][0]], m.vt[m.ft[f][1]], m.vt[m.ft[f][2]]) > 0) ++r.positive;
    else {
      ++r.nonpositive;
      fail("face " + std::to_string(f) + " is not counter-clockwise in uv");
    }
  }
  // The uv complex: directed edges by vt index.
  std::map<std::pair<int, int>, int> directed;
  for (const auto& t : m.ft)
    for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
  std::map<int, int> boundary_next;
  std::size_t undirected = 0;
  for (const auto& [e, c] : directed) {
    if (c != 1) fail("a uv edge is used twice in the same direction");
    auto back = directed.find({e.second, e.first});
    if (back == directed.end()) {
      if (!boundary_next.emplace(e.first, e.second).second) fail("a uv vertex starts two boundary edges");
      ++undirected;
    } else if (e.first < e.second) {
      ++undirected;
    }
  }
  std::set<int> used;
  for (const auto& t : m.ft) used.insert(t.begin(), t.end());
  r.uv_euler = static_cast<long>(used.size()) - static_cast<long>(undirected) + static_cast<long>(m.ft.size());
  if (r.uv_euler != 1) fail("the uv complex has Euler characteristic " + std::to_string(r.uv_euler));
  // Connected (union-find over vt indices).
  std::vector<int> parent(m.vt.size());
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int>(i);
  auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : m.ft) {
    parent[find(t[0])] = find(t[1]);
    parent[find(t[1])] = find(t[2]);
  }
  std::set<int> roots;
  for (int v : used) roots.insert(find(v));
  if (roots.size() != 1) fail("the uv complex is not connected");
  // One boundary cycle.
  std::vector<int> cycle;
  if (boundary_next.empty()) fail("the uv complex has no boundary");
  else {
    int start = boundary_next.begin()->first, v = start;
    do {
      cycle.push_back(v);
      auto it = boundary_next.find(v);
      if (it == boundary_next.end()) {
        fail("the uv boundary does not close");
        break;
      }
      v = it->second;
    } while (v != start && cycle.size() <= boundary_next.size());
    if (cycle.size() != boundary_next.size()) fail("the uv boundary is not a single cycle");
  }
  r.uv_boundary_edges = cycle.size();
  // Simplicity: sweep over x; neighbours must not fold back.
  const std::size_t n = cycle.size();
  if (n >= 3 && r.why.empty()) {
    struct Seg {
      double xlo, xhi, ylo, yhi;
      std::size_t i;
    };
    std::vector<Seg> segs;
    for (std::size_t i = 0; i < n; ++i) {
      const auto &a = m.vt[cycle[i]], &b = m.vt[cycle[(i + 1) % n]];
      double ax = a[0].get_d(), bx = b[0].get_d(), ay = a[1].get_d(), by = b[1].get_d();
      const double pad = 1e-9;  // conservative: get_d rounds
      segs.push_back({std::min(ax, bx) - pad, std::max(ax, bx) + pad, std::min(ay, by) - pad, std::max(ay, by) + pad, i});
    }
    std::sort(segs.begin(), segs.end(), [](const Seg& x, const Seg& y) { return x.xlo < y.xlo; });
    for (std::size_t a = 0; a < n && r.why.empty(); ++a)
      for (std::size_t b = a + 1; b < n && segs[b].xlo <= segs[a].xhi; ++b) {
        if (segs[b].ylo > segs[a].yhi || segs[a].ylo > segs[b].yhi) continue;
        std::size_t i = std::min(segs[a].i, segs[b].i), j = std::max(segs[a].i, segs[b].i);
        const auto &p1 = m.vt[cycle[i]], &p2 = m.vt[cycle[(i + 1) % n]];
        const auto &q1 = m.vt[cycle[j]], &q2 = m.vt[cycle[(j + 1) % n]];
        if (j == i + 1 || (i == 0 && j == n - 1)) {
          // Shared vertex only: not collinear with overlap.
          const auto& shared = j == i + 1 ? p2 : p1;
          const auto& pa = j == i + 1 ? p1 : p2;
          const auto& qb = j == i + 1 ? q2 : q1;
          if (orient(pa, shared, qb) == 0 && on_segment(pa, qb, shared) == false) {
            fail("boundary edges " + std::to_string(i) + " and " + std::to_string(j) + " fold back");
            break;
          }
          continue;
        }
        if (segments_meet(p1, p2, q1, q2)) {
          fail("boundary edges " + std::to_string(i) + " and " + std::to_string(j) + " meet");
          break;
        }
      }
  }
  // Surface side.
  std::map<std::pair<int, int>, int> sedges;
  std::set<int> sused;
  for (const auto& t : m.fv)
    for (int k = 0; k < 3; ++k) {
      sused.insert(t[k]);
      ++sedges[{std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3])}];
    }
  r.surface_closed = std::all_of(sedges.begin(), sedges.end(), [](const auto& e) { return e.second == 2; });
  r.surface_euler = static_cast<long>(sused.size()) - static_cast<long>(sedges.size()) + static_cast<long>(m.fv.size());
  r.bijective = r.why.empty();
  return r;
}

}  // namespace checker
