// The correspondence file: writer, reader and the independent check.
//
// Glossary (verify_correspondence):
//   pts        every point of the square the check talks about, exactly
//              (RationalPoints): A's disc vertices, then B's, then the
//              refinement's vertices (their uv through A's triangle)
//   face_of    per mesh, the sorted file-point triple of each face -> the face
//   pieces     per mesh face, the disc triangles inside it, in the face's
//              doubled barycentric plane (corners (0,0) (2,0) (0,2),
//              midpoints (1,0) (1,1) (0,1)): small integers, exact in doubles
#include "cutfold/morph/correspondence.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <unordered_map>

#include "cutfold/cut/disc.hpp"
#include "cutfold/error.hpp"
#include "cutfold/exact/rational_points.hpp"
#include "cutfold/io/write_texture.hpp"
#include "cutfold/locate/locate.hpp"

namespace cutfold {
namespace {

constexpr std::size_t kMaxRationalChars = 4096;

CorrespondenceMap map_of(const Disc& disc, const Drawing& drawing, std::size_t mesh_vertices) {
  const DiscData& d = disc.data();
  CorrespondenceMap m;
  m.mesh_vertices = mesh_vertices;
  m.mesh_faces = 0;
  m.uv = exact_drawing_points(drawing);
  m.triangles = d.triangles;
  m.vertex.reserve(d.surface_vertex.size());
  for (auto p : d.surface_vertex) {
    if (p < d.mesh_vertices) {
      m.vertex.push_back({d.input_vertex[p], -1});
      continue;
    }
    const auto& e = d.midpoint_of[p - d.mesh_vertices];
    if (e[0] >= d.mesh_vertices || e[1] >= d.mesh_vertices)
      throw InternalError("make_correspondence: a midpoint splits an edge that is not an input edge");
    m.vertex.push_back({d.input_vertex[e[0]], d.input_vertex[e[1]]});
  }
  return m;
}

void map_text(TextWriter& o, const char* name, const CorrespondenceMap& m) {
  o.text("map ").text(name).put(' ').integer(m.mesh_vertices).put(' ').integer(m.mesh_faces).put(' ');
  o.integer(m.vertex.size()).put(' ').integer(m.triangles.size()).put('\n');
  for (std::size_t v = 0; v < m.vertex.size(); ++v) {
    if (m.vertex[v][1] < 0)
      o.text("p ").integer(static_cast<std::uint64_t>(m.vertex[v][0]));
    else
      o.text("m ").integer(static_cast<std::uint64_t>(m.vertex[v][0])).put(' ').integer(
          static_cast<std::uint64_t>(m.vertex[v][1]));
    o.put(' ').rational(m.uv[v][0]).put(' ').rational(m.uv[v][1]).put('\n');
  }
  for (const auto& t : m.triangles)
    o.text("t ").integer(t[0]).put(' ').integer(t[1]).put(' ').integer(t[2]).put('\n');
}

void records(TextWriter& o, const Correspondence& c) {
  const bool v2 = c.seamless || !c.landmarks.empty();
  o.text(v2 ? "cutfold-correspondence 2\n" : "cutfold-correspondence 1\n");
  map_text(o, "a", c.a);
  map_text(o, "b", c.b);
  o.text("refinement ").integer(c.vertices.size()).put(' ').integer(c.triangles.size()).put('\n');
  for (const auto& v : c.vertices) {
    o.text("r ").integer(v.face_a);
    for (const auto& x : v.bary_a) o.put(' ').rational(x);
    o.put(' ').integer(v.face_b);
    for (const auto& y : v.bary_b) o.put(' ').rational(y);
    o.put('\n');
  }
  for (std::size_t t = 0; t < c.triangles.size(); ++t)
    o.text("t ").integer(c.triangles[t][0]).put(' ').integer(c.triangles[t][1]).put(' ').integer(c.triangles[t][2])
        .put(' ').integer(c.triangle_faces[t][0]).put(' ').integer(c.triangle_faces[t][1]).put('\n');
  if (c.seamless) {
    o.text("seams ").integer(c.seams.size()).put('\n');
    for (const auto& x : c.seams) o.text("s ").rational(x[0]).put(' ').rational(x[1]).put(' ').rational(x[2]).put('\n');
  }
  if (v2) {
    o.text("landmarks ").integer(c.landmarks.size()).put('\n');
    for (const auto& l : c.landmarks)
      o.text("l ").integer(static_cast<std::uint64_t>(l[0])).put(' ').integer(static_cast<std::uint64_t>(l[1])).put('\n');
  }
  o.text("end\n");
}

// ---- reading ----------------------------------------------------------------

class Reader {
 public:
  explicit Reader(const std::string& path) : path_((require_regular_file(path), path)), in_(path, std::ios::binary) {
    if (!in_) throw IoError("read_correspondence: cannot open " + quote_input(path), {path});
  }
  // The next line's tokens; false at the end of the file.
  bool next() {
    if (!std::getline(in_, line_)) return false;
    ++number_;
    tokens_.clear();
    std::size_t i = 0;
    while (i < line_.size()) {
      while (i < line_.size() && (line_[i] == ' ' || line_[i] == '\t' || line_[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < line_.size() && line_[j] != ' ' && line_[j] != '\t' && line_[j] != '\r') ++j;
      if (j > i) tokens_.emplace_back(line_.data() + i, j - i);
      i = j;
    }
    return true;
  }
  void expect_line(const char* what) {
    if (!next()) fail(std::string("the file ends where ") + what + " was expected");
  }
  std::size_t size() const { return tokens_.size(); }
  std::string_view token(std::size_t i) const { return tokens_[i]; }
  void want(std::string_view keyword, std::size_t n) {
    if (tokens_.empty() || tokens_[0] != keyword || tokens_.size() != n)
      fail("expected a '" + std::string(keyword) + "' record of " + std::to_string(n - 1) + " fields, found " +
           quote_input(line_));
  }
  std::uint64_t index(std::size_t i, std::uint64_t max = UINT32_MAX) const {
    std::uint64_t x = 0;
    const auto t = tokens_[i];
    const auto r = std::from_chars(t.data(), t.data() + t.size(), x);
    if (r.ec != std::errc() || r.ptr != t.data() + t.size() || x > max)
      fail("expected an index up to " + std::to_string(max) + ", found " + quote_input(t));
    return x;
  }
  mpq_class rational(std::size_t i) const {
    const auto t = tokens_[i];
    if (t.size() > kMaxRationalChars)
      fail("a rational of " + std::to_string(t.size()) + " characters (at most " + std::to_string(kMaxRationalChars) +
           ")");
    std::size_t slash = std::string_view::npos;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const char c = t[k];
      const bool ok = (c >= '0' && c <= '9') || (c == '-' && k == 0) || (c == '/' && slash == std::string_view::npos);
      if (!ok) fail("expected a rational n or n/d, found " + quote_input(t));
      if (c == '/') slash = k;
    }
    const std::string s(t);
    const std::string num = s.substr(0, slash), den = slash == std::string::npos ? "1" : s.substr(slash + 1);
    if (num.empty() || num == "-" || den.empty()) fail("expected a rational n or n/d, found " + quote_input(t));
    mpq_class q;
    mpz_class n(num, 10), d(den, 10);
    if (d == 0) fail("a rational with denominator 0: " + quote_input(t));
    q = mpq_class(n, d);
    q.canonicalize();
    return q;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw ParseError("read_correspondence: " + quote_input(path_) + " line " + std::to_string(number_) + ": " + what,
                     Location{path_, number_, -1, -1});
  }

 private:
  std::string path_;
  std::ifstream in_;
  std::string line_;
  std::vector<std::string_view> tokens_;
  std::int64_t number_ = 0;
};

CorrespondenceMap read_map(Reader& r, const char* name) {
  r.expect_line("a map");
  r.want("map", 6);
  if (r.token(1) != name) r.fail(std::string("expected map ") + name);
  CorrespondenceMap m;
  m.mesh_vertices = r.index(2);
  m.mesh_faces = r.index(3);
  const std::uint64_t V = r.index(4), T = r.index(5);
  for (std::uint64_t v = 0; v < V; ++v) {
    r.expect_line("a disc vertex");
    if (r.size() == 4 && r.token(0) == "p") {
      m.vertex.push_back({static_cast<std::int64_t>(r.index(1)), -1});
      m.uv.push_back({r.rational(2), r.rational(3)});
    } else {
      r.want("m", 5);
      m.vertex.push_back({static_cast<std::int64_t>(r.index(1)), static_cast<std::int64_t>(r.index(2))});
      m.uv.push_back({r.rational(3), r.rational(4)});
    }
  }
  for (std::uint64_t t = 0; t < T; ++t) {
    r.expect_line("a disc triangle");
    r.want("t", 4);
    m.triangles.push_back({static_cast<std::uint32_t>(r.index(1)), static_cast<std::uint32_t>(r.index(2)),
                           static_cast<std::uint32_t>(r.index(3))});
  }
  return m;
}

// ---- checking ---------------------------------------------------------------

using Tri = std::array<std::uint32_t, 3>;
using I2 = std::array<int, 2>;

int orient_small(const I2& a, const I2& b, const I2& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

// Two positive triangles' interiors are disjoint iff one side of one of
// them has the other triangle entirely in its closed outer half-plane.
bool interiors_disjoint(const std::array<I2, 3>& s, const std::array<I2, 3>& t) {
  auto separates = [](const std::array<I2, 3>& x, const std::array<I2, 3>& y) {
    for (int k = 0; k < 3; ++k) {
      bool all_out = true;
      for (int j = 0; j < 3; ++j)
        if (orient_small(x[k], x[(k + 1) % 3], y[j]) > 0) all_out = false;
      if (all_out) return true;
    }
    return false;
  };
  return separates(s, t) || separates(t, s);
}

// Claim 1 for one map: "" or the first problem.
std::string refines_surface(const ConnectedMesh& mesh, const CorrespondenceMap& m) {
  const SurfaceMesh& sm = mesh.mesh();
  const auto& input_vertex = mesh.surface().input_vertex();
  if (m.mesh_vertices != sm.number_of_vertices() || m.mesh_faces != sm.number_of_faces())
    return "the file was made for a mesh of " + std::to_string(m.mesh_vertices) + " vertices and " +
           std::to_string(m.mesh_faces) + " faces; this one has " + std::to_string(sm.number_of_vertices()) + " and " +
           std::to_string(sm.number_of_faces());
  std::unordered_map<std::int64_t, std::uint32_t> mesh_vertex;  // file point -> mesh vertex
  for (std::uint32_t v = 0; v < input_vertex.size(); ++v) mesh_vertex.emplace(input_vertex[v], v);
  std::map<std::array<std::int64_t, 3>, std::uint32_t> face_of;
  std::vector<std::array<std::int64_t, 3>> corners;  // per face, file points in the face's order
  for (auto f : sm.faces()) {
    std::array<std::int64_t, 3> c{};
    int k = 0;
    for (auto h : CGAL::halfedges_around_face(sm.halfedge(f), sm)) {
      if (k < 3) c[k] = input_vertex[sm.target(h).idx()];
      ++k;
    }
    auto key = c;
    std::sort(key.begin(), key.end());
    face_of.emplace(key, static_cast<std::uint32_t>(corners.size()));
    corners.push_back(c);
  }
  for (std::size_t v = 0; v < m.vertex.size(); ++v)
    for (int k = 0; k < 2; ++k)
      if ((k == 0 || m.vertex[v][1] >= 0) && !mesh_vertex.count(m.vertex[v][k]))
        return "disc vertex " + std::to_string(v) + " names point " + std::to_string(m.vertex[v][k]) +
               ", which is not a vertex of the mesh";
  std::vector<std::vector<std::array<I2, 3>>> pieces(corners.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    std::vector<std::int64_t> pts;
    for (auto v : m.triangles[t]) {
      if (v >= m.vertex.size()) return "disc triangle " + std::to_string(t) + " names a missing disc vertex";
      pts.push_back(m.vertex[v][0]);
      if (m.vertex[v][1] >= 0) pts.push_back(m.vertex[v][1]);
    }
    std::sort(pts.begin(), pts.end());
    pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
    auto it = pts.size() == 3 ? face_of.find({pts[0], pts[1], pts[2]}) : face_of.end();
    if (it == face_of.end()) return "disc triangle " + std::to_string(t) + " does not lie in one face of the mesh";
    const auto& c = corners[it->second];
    auto at = [&](std::int64_t p) {
      static const I2 corner[3] = {{0, 0}, {2, 0}, {0, 2}};
      for (int k = 0; k < 3; ++k)
        if (c[k] == p) return corner[k];
      return I2{0, 0};
    };
    std::array<I2, 3> piece;
    for (int k = 0; k < 3; ++k) {
      const auto& ref = m.vertex[m.triangles[t][k]];
      if (ref[1] < 0) {
        piece[k] = at(ref[0]);
      } else {
        const I2 x = at(ref[0]), y = at(ref[1]);
        if (ref[0] == ref[1]) return "disc vertex " + std::to_string(m.triangles[t][k]) + " is the midpoint of a point";
        piece[k] = {(x[0] + y[0]) / 2, (x[1] + y[1]) / 2};
      }
    }
    if (orient_small(piece[0], piece[1], piece[2]) <= 0)
      return "disc triangle " + std::to_string(t) + " is not positively oriented in mesh face " +
             std::to_string(it->second);
    pieces[it->second].push_back(piece);
  }
  for (std::size_t f = 0; f < pieces.size(); ++f) {
    const auto& P = pieces[f];
    int area = 0;
    for (const auto& p : P) area += orient_small(p[0], p[1], p[2]);
    if (P.size() > 4 || area != 4)
      return "the disc triangles in mesh face " + std::to_string(f) + " do not tile it (" + std::to_string(P.size()) +
             " triangles, " + std::to_string(area) + "/4 of its area)";
    for (std::size_t i = 0; i < P.size(); ++i)
      for (std::size_t j = i + 1; j < P.size(); ++j)
        if (!interiors_disjoint(P[i], P[j]))
          return "two disc triangles in mesh face " + std::to_string(f) + " overlap";
  }
  return {};
}

// Claim 3's arithmetic: the affine combination sum_k w_k p_k of rational
// points, for the non-zero weights w_k = n_k / d_k, as integer fractions
// with no gcd taken (a rational's canonical form costs two gcds per
// product): coordinate j is N[j] / D[j] with D[j] = prod_k d_k b_kj, where
// p_kj = a_kj / b_kj, and the weights' sum is S / E, E = prod_k d_k.
// Denominators are non-zero (GMP's rationals), so two such fractions are
// equal iff their cross products are. The members are reused from one
// vertex to the next, so nothing is allocated once they have grown.
struct Combination {
  mpz_class N[2], D[2], S, E, t, u;
  void of(const std::array<mpq_class, 3>& w, const std::array<const std::array<mpq_class, 2>*, 3>& p) {
    S = 0;
    E = 1;
    for (int j = 0; j < 2; ++j) N[j] = 0, D[j] = 1;
    for (int k = 0; k < 3; ++k) {
      if (sgn(w[k]) == 0) continue;
      const mpz_srcptr n = w[k].get_num_mpz_t(), d = w[k].get_den_mpz_t();
      mpz_mul(S.get_mpz_t(), S.get_mpz_t(), d);  // S/E += n/d
      mpz_addmul(S.get_mpz_t(), n, E.get_mpz_t());
      mpz_mul(E.get_mpz_t(), E.get_mpz_t(), d);
      for (int j = 0; j < 2; ++j) {  // N/D += (n a) / (d b)
        mpz_mul(t.get_mpz_t(), n, (*p[k])[j].get_num_mpz_t());
        mpz_mul(u.get_mpz_t(), d, (*p[k])[j].get_den_mpz_t());
        mpz_mul(N[j].get_mpz_t(), N[j].get_mpz_t(), u.get_mpz_t());
        mpz_addmul(N[j].get_mpz_t(), t.get_mpz_t(), D[j].get_mpz_t());
        mpz_mul(D[j].get_mpz_t(), D[j].get_mpz_t(), u.get_mpz_t());
      }
    }
  }
  // Coordinate j in doubles, and a bound on its error
  // (proofs/filtered_orientation.md, "Affine combinations").
  double approx(int j, double& error) const {
    long en = 0, ed = 0;
    const double fn = mpz_get_d_2exp(&en, N[j].get_mpz_t()), fd = mpz_get_d_2exp(&ed, D[j].get_mpz_t());
    const double x = std::ldexp(fn / fd, static_cast<int>(en - ed));
    error = std::max(error, std::ldexp(std::fabs(x), -49) + 0x1p-1073);
    return x;
  }
};

// Whether combinations a and b give the same point, exactly.
bool same_point(Combination& a, Combination& b) {
  for (int j = 0; j < 2; ++j) {
    mpz_mul(a.t.get_mpz_t(), a.N[j].get_mpz_t(), b.D[j].get_mpz_t());
    mpz_mul(b.t.get_mpz_t(), b.N[j].get_mpz_t(), a.D[j].get_mpz_t());
    if (a.t != b.t) return false;
  }
  return true;
}

// Claims 2 and 4: triangles on points first .. first + V - 1 of pts form a
// closed disc drawn as a homeomorphism onto the unit square.
std::string onto_square(const std::vector<Tri>& tris, std::size_t V, const RationalPoints& pts, std::uint32_t first,
                        const char* what, std::vector<std::uint32_t>* loop_out = nullptr) {
  std::vector<std::uint32_t> local;
  std::vector<std::uint32_t>& loop = loop_out ? *loop_out : local;
  if (std::string p = disc_problem(tris, V, &loop); !p.empty()) return std::string(what) + " is not a disc: " + p;
  for (std::size_t t = 0; t < tris.size(); ++t)
    if (pts.orient(first + tris[t][0], first + tris[t][1], first + tris[t][2]) <= 0)
      return std::string(what) + " triangle " + std::to_string(t) + " is not positively oriented";
  mpq_class twice_area = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const auto& p = pts.exact(first + loop[i]);
    const auto& q = pts.exact(first + loop[(i + 1) % loop.size()]);
    bool side = false;
    for (int k = 0; k < 2; ++k)
      for (int s = 0; s < 2; ++s)
        if (p[k] == s && q[k] == s) side = true;
    if (!side)
      return std::string(what) + " boundary edge " + std::to_string(loop[i]) + "-" +
             std::to_string(loop[(i + 1) % loop.size()]) + " does not lie on a side of the unit square";
    twice_area += p[0] * q[1] - p[1] * q[0];
  }
  if (twice_area != 2)
    return std::string(what) + " boundary encloses signed area " + mpq_class(twice_area / 2).get_str() + ", not 1";
  return {};
}

using Q2 = std::array<mpq_class, 2>;
struct Q2Less {
  bool operator()(const Q2& x, const Q2& y) const { return x[0] != y[0] ? x[0] < y[0] : x[1] < y[1]; }
};
bool on_square_boundary(const Q2& p) { return p[0] == 0 || p[0] == 1 || p[1] == 0 || p[1] == 1; }

// The perimeter parameter of a point on the square's boundary: 0 at
// (0, 0), counter-clockwise, 1 per side, in [0, 4).
mpq_class perimeter(const Q2& p) {
  if (p[1] == 0) return p[0];
  if (p[0] == 1) return 1 + p[1];
  if (p[1] == 1) return 3 - p[0];
  return p[1] == 0 ? mpq_class(0) : mpq_class(4 - p[1]);
}

// The seam map's images of perimeter point t (one per interval holding it,
// its two ends included; t = 0 is also 4).
std::vector<mpq_class> glued_to(const std::vector<std::array<mpq_class, 3>>& seams, const mpq_class& t) {
  std::vector<mpq_class> out;
  for (const auto& s : seams)
    for (int side = 0; side < 2; ++side) {
      const mpq_class& from = s[side];
      const mpq_class& to = s[1 - side];
      for (const mpq_class& u : {t, t == 0 ? mpq_class(4) : t}) {
        const mpq_class x = u - from;
        if (sgn(x) < 0 || x > s[2]) continue;
        mpq_class g = to + s[2] - x;
        if (g >= 4) g -= 4;
        out.push_back(g);
        break;
      }
    }
  return out;
}

// Claim 7, first part: the intervals tile [0, 4].
std::string seams_tile(const std::vector<std::array<mpq_class, 3>>& seams) {
  std::vector<std::pair<mpq_class, mpq_class>> iv;
  for (const auto& s : seams) {
    if (sgn(s[2]) <= 0) return "a seam interval has no length";
    iv.emplace_back(s[0], s[0] + s[2]);
    iv.emplace_back(s[1], s[1] + s[2]);
  }
  std::sort(iv.begin(), iv.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  mpq_class at = 0;
  for (const auto& [lo, hi] : iv) {
    if (lo != at) return "the seam intervals do not tile the perimeter at " + at.get_str();
    at = hi;
  }
  if (at != 4) return "the seam intervals end at " + at.get_str() + ", not 4";
  return {};
}

// Claim 7 for one map.
std::string glued_by_seams(const CorrespondenceMap& m, const std::vector<std::uint32_t>& loop,
                           const std::vector<std::array<mpq_class, 3>>& seams, const char* what) {
  const std::size_t V = m.vertex.size();
  std::vector<char> on_loop(V, 0);
  for (auto v : loop) on_loop[v] = 1;
  std::map<mpq_class, std::uint32_t> at;  // perimeter -> loop vertex
  std::vector<mpq_class> P(V);
  for (auto v : loop) {
    P[v] = perimeter(m.uv[v]);
    if (!at.emplace(P[v], v).second) return std::string(what) + " has two boundary vertices at one point";
  }
  std::map<std::array<std::int64_t, 2>, std::vector<std::uint32_t>> copies;
  for (std::uint32_t v = 0; v < V; ++v) {
    auto key = m.vertex[v];
    if (key[1] >= 0 && key[1] < key[0]) std::swap(key[0], key[1]);
    copies[key].push_back(v);
  }
  for (const auto& [point, vs] : copies) {
    const std::string where = std::string(what) + " point " + std::to_string(point[0]) +
                              (point[1] >= 0 ? "/" + std::to_string(point[1]) : "");
    if (!on_loop[vs[0]]) {
      if (vs.size() > 1) return where + " has " + std::to_string(vs.size()) + " disc copies, not all on the boundary";
      continue;
    }
    // The orbit of the first copy under the seam map must be the copies.
    std::set<std::uint32_t> orbit{vs[0]};
    std::vector<std::uint32_t> todo{vs[0]};
    while (!todo.empty()) {
      const std::uint32_t v = todo.back();
      todo.pop_back();
      for (const mpq_class& g : glued_to(seams, P[v])) {
        const auto it = at.find(g);
        if (it == at.end()) return where + " is glued to perimeter " + g.get_str() + ", where the boundary has no vertex";
        const auto& wk = m.vertex[it->second];
        auto key = wk;
        if (key[1] >= 0 && key[1] < key[0]) std::swap(key[0], key[1]);
        if (key != point)
          return where + " at perimeter " + P[v].get_str() + " is glued to a copy of another point, at " + g.get_str();
        if (orbit.insert(it->second).second) todo.push_back(it->second);
      }
    }
    if (orbit.size() != vs.size()) return where + " has copies the seam map does not join";
  }
  // Every loop edge within one interval, its image a loop edge.
  const std::size_t n = loop.size();
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t i = 0; i < n; ++i) edges.emplace(loop[i], loop[(i + 1) % n]);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t x = loop[i], y = loop[(i + 1) % n];
    const mpq_class px = P[x], py = P[y] == 0 ? mpq_class(4) : P[y];
    bool found = false;
    for (const auto& s : seams)
      for (int side = 0; side < 2 && !found; ++side) {
        const mpq_class &from = s[side], &to = s[1 - side];
        if (px < from || py > from + s[2]) continue;
        mpq_class gx = to + s[2] - (px - from), gy = to + s[2] - (py - from);
        if (gx >= 4) gx -= 4;
        if (gy >= 4) gy -= 4;
        const auto ix = at.find(gx), iy = at.find(gy);
        if (ix == at.end() || iy == at.end() || !edges.count({iy->second, ix->second}))
          return std::string(what) + " boundary edge " + std::to_string(x) + "-" + std::to_string(y) +
                 " has no twin edge where the seam map sends it";
        found = true;
      }
    if (!found)
      return std::string(what) + " boundary edge " + std::to_string(x) + "-" + std::to_string(y) +
             " lies in no single seam interval";
  }
  return {};
}

// The exact 3D point of a map's disc vertex (an input point, or the
// midpoint of two) and of a barycentric combination of a disc triangle's.
struct ExactSurface {
  std::unordered_map<std::int64_t, std::array<mpq_class, 3>> point;  // file point -> coordinates
  explicit ExactSurface(const ConnectedMesh& mesh) {
    const SurfaceMesh& sm = mesh.mesh();
    const auto& iv = mesh.surface().input_vertex();
    for (auto v : sm.vertices()) {
      const auto& p = sm.point(v);
      point[iv[v.idx()]] = {mpq_class(p.x()), mpq_class(p.y()), mpq_class(p.z())};
    }
  }
  std::array<mpq_class, 3> of(const CorrespondenceMap& m, std::uint32_t f, const std::array<mpq_class, 3>& w) const {
    std::array<mpq_class, 3> q{0, 0, 0};
    for (int k = 0; k < 3; ++k) {
      if (sgn(w[k]) == 0) continue;
      const auto& ref = m.vertex[m.triangles[f][k]];
      for (int j = 0; j < 3; ++j) {
        mpq_class x = point.at(ref[0])[j];
        if (ref[1] >= 0) x = (x + point.at(ref[1])[j]) / 2;
        q[j] += w[k] * x;
      }
    }
    return q;
  }
};

// Claim 8. A refinement vertex lies on the square's boundary only where at
// most two coordinates in A's triangle are non-zero, on boundary corners of
// it (three non-zero: strictly inside a positive triangle, so inside the
// square); only those are located exactly.
std::string twins_on_seams(const ConnectedMesh& ma, const ConnectedMesh& mb, const Correspondence& c,
                           const std::vector<std::uint32_t>& loop_a) {
  std::vector<char> on_loop(c.a.vertex.size(), 0);
  for (auto v : loop_a) on_loop[v] = 1;
  std::map<Q2, std::uint32_t, Q2Less> at;
  std::vector<std::pair<std::uint32_t, Q2>> boundary;
  for (std::uint32_t v = 0; v < c.vertices.size(); ++v) {
    const RefinementVertex& x = c.vertices[v];
    const Tri& t = c.a.triangles[x.face_a];
    int nonzero = 0;
    bool corners_on_loop = true;
    for (int k = 0; k < 3; ++k)
      if (sgn(x.bary_a[k]) != 0) ++nonzero, corners_on_loop = corners_on_loop && on_loop[t[k]];
    if (nonzero == 3 || !corners_on_loop) continue;
    Q2 p{0, 0};
    for (int k = 0; k < 3; ++k)
      if (sgn(x.bary_a[k]) != 0)
        for (int j = 0; j < 2; ++j) p[j] += x.bary_a[k] * c.a.uv[t[k]][j];
    if (!on_square_boundary(p)) continue;
    if (!at.emplace(p, v).second) return "vertices " + std::to_string(at[p]) + " and " + std::to_string(v) + " coincide";
    boundary.emplace_back(v, p);
  }
  const ExactSurface sa(ma), sb(mb);
  std::map<mpq_class, std::uint32_t> by_perimeter;
  for (const auto& [v, p] : boundary) by_perimeter.emplace(perimeter(p), v);
  for (const auto& [v, p] : boundary)
    for (const mpq_class& g : glued_to(c.seams, perimeter(p))) {
      const auto it = by_perimeter.find(g);
      if (it == by_perimeter.end())
        return "vertex " + std::to_string(v) + " at (" + p[0].get_str() + ", " + p[1].get_str() +
               ") is glued to perimeter " + g.get_str() + ", where the refinement has no vertex";
      const RefinementVertex &x = c.vertices[v], &y = c.vertices[it->second];
      if (sa.of(c.a, x.face_a, x.bary_a) != sa.of(c.a, y.face_a, y.bary_a))
        return "vertex " + std::to_string(v) + " and its twin " + std::to_string(it->second) + " are different points of A";
      if (sb.of(c.b, x.face_b, x.bary_b) != sb.of(c.b, y.face_b, y.bary_b))
        return "vertex " + std::to_string(v) + " and its twin " + std::to_string(it->second) + " are different points of B";
    }
  return {};
}

// Claim 9.
std::string landmarks_coincide(const Correspondence& c) {
  auto drawn_at = [](const CorrespondenceMap& m, std::int64_t point) {
    std::set<Q2, Q2Less> s;
    for (std::size_t v = 0; v < m.vertex.size(); ++v)
      if (m.vertex[v][0] == point && m.vertex[v][1] < 0) s.insert(m.uv[v]);
    return s;
  };
  for (std::size_t k = 0; k < c.landmarks.size(); ++k) {
    const auto pa = drawn_at(c.a, c.landmarks[k][0]), pb = drawn_at(c.b, c.landmarks[k][1]);
    if (pa.empty() || pb.empty())
      return "landmark " + std::to_string(k) + " names a point that is not a vertex of " + (pa.empty() ? "A" : "B") +
             "'s disc";
    if (pa != pb)
      return "landmark " + std::to_string(k) + " (A's point " + std::to_string(c.landmarks[k][0]) + ", B's point " +
             std::to_string(c.landmarks[k][1]) + ") is drawn at different points of the square";
  }
  return {};
}

}  // namespace

Correspondence make_correspondence(const UnfoldResult& a, std::size_t faces_a, const UnfoldResult& b,
                                   std::size_t faces_b, const Overlay& overlay, const CommonRefinement& refinement) {
  Correspondence c;
  c.a = map_of(a.disc, a.drawing, a.disc.data().mesh_vertices);
  c.b = map_of(b.disc, b.drawing, b.disc.data().mesh_vertices);
  c.a.mesh_faces = faces_a;
  c.b.mesh_faces = faces_b;
  c.vertices = refinement.vertices;
  c.triangles = refinement.triangles;
  c.triangle_faces.reserve(c.triangles.size());
  for (auto f : refinement.triangle_face) c.triangle_faces.push_back({overlay.faces[f].face_a, overlay.faces[f].face_b});
  return c;
}

std::string correspondence_text(const Correspondence& c) {
  TextWriter o;
  records(o, c);
  return o.str();
}

void write_correspondence(const std::string& path, const Correspondence& c) {
  TextWriter o(path);
  records(o, c);
  o.close();
}

Correspondence read_correspondence(const std::string& path) {
  Reader r(path);
  r.expect_line("the header");
  r.want("cutfold-correspondence", 2);
  if (r.token(1) != "1" && r.token(1) != "2")
    r.fail("unknown version " + quote_input(r.token(1)) + " (this reader knows 1 and 2)");
  const bool v2 = r.token(1) == "2";
  Correspondence c;
  c.a = read_map(r, "a");
  c.b = read_map(r, "b");
  r.expect_line("the refinement");
  r.want("refinement", 3);
  const std::uint64_t V = r.index(1), T = r.index(2);
  for (std::uint64_t v = 0; v < V; ++v) {
    r.expect_line("a refinement vertex");
    r.want("r", 9);
    RefinementVertex x;
    x.face_a = static_cast<std::uint32_t>(r.index(1));
    for (int k = 0; k < 3; ++k) x.bary_a[k] = r.rational(2 + k);
    x.face_b = static_cast<std::uint32_t>(r.index(5));
    for (int k = 0; k < 3; ++k) x.bary_b[k] = r.rational(6 + k);
    c.vertices.push_back(std::move(x));
  }
  for (std::uint64_t t = 0; t < T; ++t) {
    r.expect_line("a refinement triangle");
    r.want("t", 6);
    c.triangles.push_back({static_cast<std::uint32_t>(r.index(1)), static_cast<std::uint32_t>(r.index(2)),
                           static_cast<std::uint32_t>(r.index(3))});
    c.triangle_faces.push_back({static_cast<std::uint32_t>(r.index(4)), static_cast<std::uint32_t>(r.index(5))});
  }
  if (v2) {
    r.expect_line("the seams or the landmarks");
    if (r.size() == 2 && r.token(0) == "seams") {
      c.seamless = true;
      const std::uint64_t n = r.index(1);
      for (std::uint64_t k = 0; k < n; ++k) {
        r.expect_line("a seam interval pair");
        r.want("s", 4);
        c.seams.push_back({r.rational(1), r.rational(2), r.rational(3)});
      }
      r.expect_line("the landmarks");
    }
    r.want("landmarks", 2);
    const std::uint64_t n = r.index(1);
    for (std::uint64_t k = 0; k < n; ++k) {
      r.expect_line("a landmark pair");
      r.want("l", 3);
      c.landmarks.push_back({static_cast<std::int64_t>(r.index(1)), static_cast<std::int64_t>(r.index(2))});
    }
  }
  r.expect_line("end");
  r.want("end", 1);
  while (r.next())
    if (r.size() != 0) r.fail("text after 'end'");
  return c;
}

namespace {

// Claim 3: each vertex's point of the square, through A and through B, in
// integers (Combination); the point is added to pts by its doubles and a
// bound, its rationals made by the resolver only if a sign needs them.
// Returns the first problem, or "".
std::string place_vertices(const Correspondence& c, RationalPoints& pts, std::uint32_t first) {
  std::string problem;
  auto through = [](const CorrespondenceMap& m, std::uint32_t f, const std::array<mpq_class, 3>& w) {
    std::array<mpq_class, 2> q{0, 0};
    for (int k = 0; k < 3; ++k)
      if (sgn(w[k]) != 0)
        for (int j = 0; j < 2; ++j) q[j] += w[k] * m.uv[m.triangles[f][k]][j];
    return q;
  };
  pts.set_resolver([&c, through, first](std::uint32_t i) {  // outlives this call: `through` by value
    const RefinementVertex& x = c.vertices[i - first];
    return through(c.a, x.face_a, x.bary_a);
  });
  Combination ca, cb;
  for (std::size_t v = 0; v < c.vertices.size() && problem.empty(); ++v) {
    const RefinementVertex& x = c.vertices[v];
    if (x.face_a >= c.a.triangles.size() || x.face_b >= c.b.triangles.size()) {
      problem = "vertex " + std::to_string(v) + " names a missing triangle";
      break;
    }
    for (int k = 0; k < 3; ++k)
      if (sgn(x.bary_a[k]) < 0 || sgn(x.bary_b[k]) < 0) problem = "vertex " + std::to_string(v) + " has a negative coordinate";
    if (!problem.empty()) break;
    const Tri &ta = c.a.triangles[x.face_a], &tb = c.b.triangles[x.face_b];
    ca.of(x.bary_a, {&c.a.uv[ta[0]], &c.a.uv[ta[1]], &c.a.uv[ta[2]]});
    cb.of(x.bary_b, {&c.b.uv[tb[0]], &c.b.uv[tb[1]], &c.b.uv[tb[2]]});
    if (ca.S != ca.E || cb.S != cb.E) {
      problem = "the coordinates of vertex " + std::to_string(v) + " do not sum to 1";
      break;
    }
    if (!same_point(ca, cb)) {
      const auto pa = through(c.a, x.face_a, x.bary_a), pb = through(c.b, x.face_b, x.bary_b);
      problem = "vertex " + std::to_string(v) + " is at (" + pa[0].get_str() + ", " + pa[1].get_str() +
                ") through A's triangle " + std::to_string(x.face_a) + " but at (" + pb[0].get_str() + ", " +
                pb[1].get_str() + ") through B's triangle " + std::to_string(x.face_b);
      break;
    }
    double error = 0;
    const double dx = ca.approx(0, error), dy = ca.approx(1, error);
    pts.add_pending(dx, dy, error);
  }
  return problem;
}

// Claim 5: containment. A vertex is in the closed triangle f when the corners
// its coordinates use (the non-zero ones, in its own triangle) are all
// corners of f: it is then a convex combination of f's corners. Otherwise
// one exact orientation per side of f.
// Returns the first problem, or "".
std::string triangles_in_faces(const Correspondence& c, RationalPoints& pts, std::uint32_t nA, std::uint32_t first) {
  std::string problem;
  auto uses_only_corners_of = [](const Tri& own, const std::array<mpq_class, 3>& w, const Tri& f) {
    for (int k = 0; k < 3; ++k)
      if (sgn(w[k]) != 0 && own[k] != f[0] && own[k] != f[1] && own[k] != f[2]) return false;
    return true;
  };
  for (std::size_t t = 0; t < c.triangles.size() && problem.empty(); ++t) {
    const auto [fa, fb] = c.triangle_faces[t];
    if (fa >= c.a.triangles.size() || fb >= c.b.triangles.size()) {
      problem = "triangle " + std::to_string(t) + " names a missing triangle of A or B";
      break;
    }
    const Tri& ta = c.a.triangles[fa];
    const Tri& tb = c.b.triangles[fb];
    for (auto v : c.triangles[t]) {
      const RefinementVertex& x = c.vertices[v];
      const bool in_a = uses_only_corners_of(c.a.triangles[x.face_a], x.bary_a, ta);
      const bool in_b = uses_only_corners_of(c.b.triangles[x.face_b], x.bary_b, tb);
      for (int k = 0; k < 3 && problem.empty(); ++k) {
        if (!in_a && pts.orient(ta[k], ta[(k + 1) % 3], first + v) < 0)
          problem = "triangle " + std::to_string(t) + " leaves A's triangle " + std::to_string(fa);
        else if (!in_b && pts.orient(nA + tb[k], nA + tb[(k + 1) % 3], first + v) < 0)
          problem = "triangle " + std::to_string(t) + " leaves B's triangle " + std::to_string(fb);
      }
    }
  }
  return problem;
}

// Claim 6 summed exactly: the refinement triangles claiming each triangle
// of A and of B have its area, and the whole the square's. Returns the
// first problem, or "".
std::string areas_cover(const Correspondence& c, RationalPoints& pts, std::uint32_t nA, std::uint32_t first) {
  std::string problem;
  std::vector<mpq_class> area_a(c.a.triangles.size()), area_b(c.b.triangles.size());
  mpq_class total = 0;
  for (std::size_t t = 0; t < c.triangles.size(); ++t) {
    const mpq_class s = pts.orient_value(first + c.triangles[t][0], first + c.triangles[t][1], first + c.triangles[t][2]);
    area_a[c.triangle_faces[t][0]] += s;
    area_b[c.triangle_faces[t][1]] += s;
    total += s;
  }
  for (std::size_t f = 0; f < area_a.size() && problem.empty(); ++f)
    if (area_a[f] != pts.orient_value(c.a.triangles[f][0], c.a.triangles[f][1], c.a.triangles[f][2]))
      problem = "the triangles claiming A's triangle " + std::to_string(f) + " do not have its area";
  for (std::size_t f = 0; f < area_b.size() && problem.empty(); ++f)
    if (area_b[f] != pts.orient_value(nA + c.b.triangles[f][0], nA + c.b.triangles[f][1], nA + c.b.triangles[f][2]))
      problem = "the triangles claiming B's triangle " + std::to_string(f) + " do not have its area";
  if (problem.empty() && total != 2) problem = "the refinement's area is " + mpq_class(total / 2).get_str() + ", not 1";
  return problem;
}

}  // namespace

CorrespondenceVerdict verify_correspondence(const ConnectedMesh& a, const ConnectedMesh& b, const Correspondence& c,
                                            bool recompute_areas) {
  const auto t0 = std::chrono::steady_clock::now();
  CorrespondenceVerdict out;
  out.vertices = c.vertices.size();
  out.triangles = c.triangles.size();
  RationalPoints pts;
  auto finish = [&]() -> CorrespondenceVerdict {
    out.exact_orientations = pts.exact_calls();
    out.filtered_orientations = pts.filtered();
    out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
  };
  auto since = std::chrono::steady_clock::now();
  auto claim = [&](const std::string& name, const std::string& problem) {
    out.claims.emplace_back(name, problem.empty());
    const auto now = std::chrono::steady_clock::now();
    out.claim_ms.push_back(std::chrono::duration<double, std::milli>(now - since).count());
    since = now;
    if (!problem.empty() && out.problem.empty()) out.problem = name + ": " + problem;
    return problem.empty();
  };
  if (!claim("A's disc refines A's surface", refines_surface(a, c.a))) return finish();
  if (!claim("B's disc refines B's surface", refines_surface(b, c.b))) return finish();

  const std::uint32_t nA = static_cast<std::uint32_t>(c.a.uv.size()), nB = static_cast<std::uint32_t>(c.b.uv.size());
  pts.reserve(nA + nB + c.vertices.size());
  for (const auto& p : c.a.uv) pts.add(p[0], p[1]);
  for (const auto& p : c.b.uv) pts.add(p[0], p[1]);
  std::vector<std::uint32_t> loop_a, loop_b;
  if (!claim("A's drawing is a homeomorphism onto the unit square",
             onto_square(c.a.triangles, nA, pts, 0, "A's map", &loop_a)))
    return finish();
  if (!claim("B's drawing is a homeomorphism onto the unit square",
             onto_square(c.b.triangles, nB, pts, nA, "B's map", &loop_b)))
    return finish();

  const std::uint32_t first = nA + nB;
  std::string problem = place_vertices(c, pts, first);
  if (!claim("every refinement vertex is one point of the square through A and through B", problem))
    return finish();
  if (c.triangle_faces.size() != c.triangles.size()) {
    claim("the refinement is a homeomorphism onto the unit square", "the triangles and their faces differ in number");
    return finish();
  }
  if (!claim("the refinement is a homeomorphism onto the unit square",
             onto_square(c.triangles, c.vertices.size(), pts, first, "the refinement")))
    return finish();

  problem = triangles_in_faces(c, pts, nA, first);
  if (!claim("every refinement triangle lies in its triangle of A and of B", problem)) return finish();

  // 6: areas. Implied by 2, 4 and 5 (proofs/correspondence.md §6); summed
  // exactly when asked.
  static const char* kAreas = "the triangles claiming each triangle of A and of B cover its area exactly";
  // 7 to 9, for a seamless file: the seams and the landmarks.
  auto seamless_claims = [&](const ConnectedMesh& ma, const ConnectedMesh& mb, const Correspondence& cc,
                             const std::vector<std::uint32_t>& la, const std::vector<std::uint32_t>& lb) {
    if (!cc.seamless) {
      if (!cc.landmarks.empty())
        claim("landmarks are claimed only by a seamless correspondence", "the file lists landmarks but no seams record");
      else
        out.holds = true;
      return finish();
    }
    if (!claim("the seam intervals tile the square's boundary", seams_tile(cc.seams))) return finish();
    if (!claim("A's boundary is glued by the seam map", glued_by_seams(cc.a, la, cc.seams, "A's map")))
      return finish();
    if (!claim("B's boundary is glued by the seam map", glued_by_seams(cc.b, lb, cc.seams, "B's map")))
      return finish();
    if (!claim("every refinement vertex on a seam has one twin, the same point of A and of B",
               twins_on_seams(ma, mb, cc, la)))
      return finish();
    if (!claim("every landmark is drawn where its partner is", landmarks_coincide(cc))) return finish();
    out.holds = true;
    return finish();
  };
  if (!recompute_areas) {
    claim(kAreas, "");
    out.derived.push_back(kAreas);
    return seamless_claims(a, b, c, loop_a, loop_b);
  }
  problem = areas_cover(c, pts, nA, first);
  if (!claim(kAreas, problem)) return finish();
  return seamless_claims(a, b, c, loop_a, loop_b);
}

}  // namespace cutfold
