// build_surface: from a polygon soup to a validated oriented 2-manifold.
//
// Glossary:
//   tris      triangles after fan triangulation, corners as soup point indices
//   origin    tris[t] came from soup polygon origin[t]
//   sides     one record per triangle side (edge key, triangle, corner), sorted
//             by key so that the sides of one edge are adjacent
//   mate      for each triangle side, the other side on the same edge, or none
//   flip      whether triangle t must be reversed for a consistent orientation
// The checks run in the order of the error list in surface.hpp; each names
// the first offending element it meets in file order.
#include <CGAL/boost/graph/Euler_operations.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>

#include "cutfold/core/union_find.hpp"
#include "cutfold/error.hpp"
#include "cutfold/mesh/surface.hpp"

namespace cutfold {
namespace {

constexpr std::uint32_t kNone = UINT32_MAX;

std::string where(const std::string& source, std::int64_t line) {
  if (line < 0) return source;
  return source + ":" + std::to_string(line);
}
std::string where(const PolygonSoup& soup, std::int64_t line) { return where(soup.source, line); }

struct Side {
  std::uint64_t key;  // min * 2^32 + max of the two endpoints
  std::uint32_t tri;
  std::uint8_t corner;  // side from corner to corner+1
};

// The triangles of a soup, each with the polygon it came from, as the
// phases below check and orient them.
struct Triangles {
  const PolygonSoup& soup;
  std::vector<std::array<std::uint32_t, 3>> tris;
  std::vector<std::uint32_t> origin;  // per triangle: its polygon
  Location where_face(std::uint32_t t) const {
    return Location{soup.source, soup.polygon_line[origin[t]], static_cast<std::int64_t>(origin[t]), -1};
  }
};

// Throws NonFinite naming the first vertex with a non-finite coordinate.
void require_finite(const PolygonSoup& soup) {
  for (std::size_t v = 0; v < soup.points.size(); ++v)
    for (double c : soup.points[v])
      if (!std::isfinite(c)) {
        std::int64_t line = v < soup.point_line.size() ? soup.point_line[v] : -1;
        throw NonFinite(where(soup, line) + ": vertex " + std::to_string(v) + " has a non-finite coordinate",
                        Location{soup.source, line, -1, static_cast<std::int64_t>(v)});
      }

}

// Fan triangulation, rejecting degenerate polygons (DegenerateFace) and
// an empty soup (EmptyMesh).
Triangles triangulate(const PolygonSoup& soup, BuildReport& rep) {
  Triangles out{soup, {}, {}};
  std::vector<std::array<std::uint32_t, 3>>& tris = out.tris;
  std::vector<std::uint32_t>& origin = out.origin;
  std::vector<std::uint32_t> corners;
  for (std::size_t f = 0; f < soup.polygon_count(); ++f) {
    const std::int64_t line = soup.polygon_line[f];
    const std::size_t k = soup.polygon_size(f);
    corners.assign(soup.indices.begin() + soup.offsets[f], soup.indices.begin() + soup.offsets[f + 1]);
    std::vector<std::uint32_t> sorted = corners;
    std::sort(sorted.begin(), sorted.end());
    const std::size_t distinct = static_cast<std::size_t>(std::unique(sorted.begin(), sorted.end()) - sorted.begin());
    if (k < 3 || distinct < k) {
      // Say what is wrong: too few corners, or which vertex repeats.
      std::string what;
      if (k < 3) {
        what = "has " + std::to_string(k) + " corners; a face needs at least 3";
      } else {
        std::size_t first = 0, second = 0;
        for (std::size_t i = 0; i < k && second == 0; ++i)
          for (std::size_t j = i + 1; j < k; ++j)
            if (corners[i] == corners[j]) {
              first = i, second = j;
              break;
            }
        what = "repeats vertex " + std::to_string(corners[first]) + " (corners " + std::to_string(first + 1) +
               " and " + std::to_string(second + 1) + " of " + std::to_string(k) + "); a face must visit " +
               "each vertex once";
      }
      throw DegenerateFace(where(soup, line) + ": face " + std::to_string(f) + " " + what,
                           Location{soup.source, line, static_cast<std::int64_t>(f), -1});
    }
    if (k > 3) ++rep.triangulated_polygons;
    for (std::size_t i = 1; i + 1 < k; ++i) {
      tris.push_back({corners[0], corners[i], corners[i + 1]});
      origin.push_back(static_cast<std::uint32_t>(f));
    }
  }
  if (tris.empty())
    throw EmptyMesh(soup.source + ": the file has no faces", Location{soup.source, -1, -1, -1});
  return out;
}

// Two faces on the same three vertices: NotManifold.
void refuse_duplicate_faces(const Triangles& tr) {
  const PolygonSoup& soup = tr.soup;
  const auto& tris = tr.tris;
  const auto& origin = tr.origin;
  const std::size_t T = tris.size();
  auto face_loc = [&](std::uint32_t t) { return tr.where_face(t); };
  std::vector<std::pair<std::array<std::uint32_t, 3>, std::uint32_t>> keys(T);
  for (std::uint32_t t = 0; t < T; ++t) {
    auto k = tris[t];
    std::sort(k.begin(), k.end());
    keys[t] = {k, t};
  }
  std::sort(keys.begin(), keys.end());
  for (std::size_t i = 1; i < T; ++i)
    if (keys[i].first == keys[i - 1].first) {
      std::uint32_t a = std::min(keys[i].second, keys[i - 1].second), b = std::max(keys[i].second, keys[i - 1].second);
      const auto& k = keys[i].first;
      throw NotManifold(where(soup, soup.polygon_line[origin[b]]) + ": faces " + std::to_string(origin[a]) +
                            " and " + std::to_string(origin[b]) + " both span vertices " + std::to_string(k[0]) +
                            ", " + std::to_string(k[1]) + ", " + std::to_string(k[2]),
                        face_loc(b));
    }
}

// The triangles' sides, sorted by their undirected key, and each side's
// mate across its edge (kNone on the boundary). NotManifold for an edge of
// more than two faces.
struct Sides {
  std::vector<Side> sorted;
  std::vector<std::uint32_t> mate;  // side 3t + c -> its mate
  std::size_t boundary = 0;
};
Sides match_sides(const Triangles& tr) {
  const PolygonSoup& soup = tr.soup;
  const auto& tris = tr.tris;
  const auto& origin = tr.origin;
  const std::size_t T = tris.size();
  auto face_loc = [&](std::uint32_t t) { return tr.where_face(t); };
  Sides out;
  std::vector<Side>& sides = out.sorted;
  std::vector<std::uint32_t>& mate = out.mate;
  std::size_t& boundary_sides = out.boundary;
  sides.resize(3 * T);
  for (std::uint32_t t = 0; t < T; ++t)
    for (std::uint8_t c = 0; c < 3; ++c) {
      std::uint64_t a = tris[t][c], b = tris[t][(c + 1) % 3];
      sides[3 * t + c] = {std::min(a, b) << 32 | std::max(a, b), t, c};
    }
  std::sort(sides.begin(), sides.end(), [](const Side& x, const Side& y) {
    return x.key != y.key ? x.key < y.key : x.tri < y.tri;
  });
  mate.assign(3 * T, kNone);
  for (std::size_t i = 0; i < sides.size();) {
    std::size_t j = i;
    while (j < sides.size() && sides[j].key == sides[i].key) ++j;
    if (j - i > 2) {
      std::uint32_t a = static_cast<std::uint32_t>(sides[i].key >> 32), b = static_cast<std::uint32_t>(sides[i].key);
      std::string faces;
      for (std::size_t k = i; k < j; ++k) faces += (k > i ? ", " : "") + std::to_string(origin[sides[k].tri]);
      throw NotManifold(where(soup, soup.polygon_line[origin[sides[i + 2].tri]]) + ": edge (" + std::to_string(a) +
                            ", " + std::to_string(b) + ") is shared by " + std::to_string(j - i) +
                            " faces (" + faces + "); a 2-manifold allows at most 2",
                        face_loc(sides[i + 2].tri));
    }
    if (j - i == 2) {
      mate[3 * sides[i].tri + sides[i].corner] = 3 * sides[i + 1].tri + sides[i + 1].corner;
      mate[3 * sides[i + 1].tri + sides[i + 1].corner] = 3 * sides[i].tri + sides[i].corner;
    } else {
      ++boundary_sides;
    }
    i = j;
  }

  return out;
}

// Orientation: breadth-first over each component; a side and its mate
// must run in opposite directions once flips are applied (NonOrientable
// otherwise). Each component keeps the orientation of most of its faces.
// Returns the number of components.
std::size_t orient(Triangles& tr, const std::vector<std::uint32_t>& mate, BuildReport& rep) {
  const PolygonSoup& soup = tr.soup;
  auto& tris = tr.tris;
  const auto& origin = tr.origin;
  const std::size_t T = tris.size();
  auto face_loc = [&](std::uint32_t t) { return tr.where_face(t); };
  auto directed = [&](std::uint32_t side, bool flipped) {
    std::uint32_t t = side / 3, c = side % 3;
    std::uint32_t a = tris[t][c], b = tris[t][(c + 1) % 3];
    return flipped ? std::pair{b, a} : std::pair{a, b};
  };
  std::vector<std::int8_t> flip(T, -1);
  std::vector<std::uint32_t> component(T, kNone);
  std::size_t ncomp = 0;
  std::vector<std::uint32_t> comp_faces, comp_flipped;
  for (std::uint32_t seed = 0; seed < T; ++seed) {
    if (flip[seed] >= 0) continue;
    std::uint32_t cid = static_cast<std::uint32_t>(ncomp++);
    std::vector<std::uint32_t> members;
    std::queue<std::uint32_t> q;
    flip[seed] = 0;
    component[seed] = cid;
    q.push(seed);
    while (!q.empty()) {
      std::uint32_t t = q.front();
      q.pop();
      members.push_back(t);
      for (std::uint32_t c = 0; c < 3; ++c) {
        std::uint32_t m = mate[3 * t + c];
        if (m == kNone) continue;
        std::uint32_t u = m / 3;
        auto mine = directed(3 * t + c, flip[t]);
        if (flip[u] < 0) {
          auto theirs = directed(m, false);
          flip[u] = theirs == mine ? 1 : 0;
          component[u] = cid;
          q.push(u);
        } else if (directed(m, flip[u]) == mine) {
          throw NonOrientable(where(soup, soup.polygon_line[origin[u]]) + ": face " + std::to_string(origin[u]) +
                                  " cannot be oriented consistently with face " + std::to_string(origin[t]) +
                                  " across edge (" + std::to_string(mine.first) + ", " +
                                  std::to_string(mine.second) + "): the surface is not orientable",
                              face_loc(u));
        }
      }
    }
    std::size_t nflip = 0;
    for (auto t : members) nflip += flip[t];
    if (2 * nflip > members.size()) {
      for (auto t : members) flip[t] = !flip[t];
      nflip = members.size() - nflip;
    }
    rep.reoriented_faces += nflip;
  }
  for (std::uint32_t t = 0; t < T; ++t)
    if (flip[t]) std::swap(tris[t][1], tris[t][2]);

  return ncomp;
}

// Vertex manifoldness: the corners at a vertex, joined across shared
// edges, must form one fan (NotManifold: the vertex is pinched). Corner
// (t, c) is index 3t + c.
void refuse_pinched_vertices(const Triangles& tr, const std::vector<Side>& sides) {
  const PolygonSoup& soup = tr.soup;
  const auto& tris = tr.tris;
  const auto& origin = tr.origin;
  const std::size_t T = tris.size();
  UnionFind uf(3 * T);
  auto corner_of = [&](std::uint32_t t, std::uint32_t v) -> std::uint32_t {
    for (std::uint32_t c = 0; c < 3; ++c)
      if (tris[t][c] == v) return 3 * t + c;
    return kNone;
  };
  for (std::size_t i = 0; i + 1 < sides.size(); ++i) {
    if (sides[i].key != sides[i + 1].key) continue;
    std::uint32_t a = static_cast<std::uint32_t>(sides[i].key >> 32), b = static_cast<std::uint32_t>(sides[i].key);
    std::uint32_t t1 = sides[i].tri, t2 = sides[i + 1].tri;
    uf.unite(corner_of(t1, a), corner_of(t2, a));
    uf.unite(corner_of(t1, b), corner_of(t2, b));
  }
  std::vector<std::uint32_t> fan_of(soup.points.size(), kNone);
  for (std::uint32_t t = 0; t < T; ++t)
    for (std::uint32_t c = 0; c < 3; ++c) {
      std::uint32_t v = tris[t][c];
      std::uint32_t r = uf.find(3 * t + c);
      if (fan_of[v] == kNone) {
        fan_of[v] = r;
      } else if (fan_of[v] != r) {
        std::int64_t line = v < soup.point_line.size() ? soup.point_line[v] : -1;
        throw NotManifold(where(soup, line) + ": vertex " + std::to_string(v) +
                              " is pinched: its faces form more than one fan (one through face " +
                              std::to_string(origin[t]) + ")",
                          Location{soup.source, line, static_cast<std::int64_t>(origin[t]),
                                   static_cast<std::int64_t>(v)});
      }
    }
}

}  // namespace

Surface build_surface(const PolygonSoup& soup) {
  Surface s;
  s.source_ = soup.source;
  BuildReport& rep = s.report_;
  rep.input_points = soup.points.size();
  rep.input_polygons = soup.polygon_count();
  rep.welded_points = soup.welded_points;
  require_finite(soup);
  Triangles tr = triangulate(soup, rep);
  refuse_duplicate_faces(tr);
  const Sides sides = match_sides(tr);
  const std::size_t ncomp = orient(tr, sides.mate, rep);
  refuse_pinched_vertices(tr, sides.sorted);
  const auto& tris = tr.tris;
  const auto& origin = tr.origin;
  const std::size_t T = tris.size();
  const std::size_t boundary_sides = sides.boundary;
  auto face_loc = [&](std::uint32_t t) { return tr.where_face(t); };

  // Build the CGAL mesh on the referenced points, in file order.
  std::vector<std::uint32_t> new_index(soup.points.size(), kNone);
  for (const auto& t : tris)
    for (auto v : t) new_index[v] = 0;
  SurfaceMesh& m = s.mesh_;
  std::size_t nv = 0;
  for (std::size_t v = 0; v < soup.points.size(); ++v)
    if (new_index[v] != kNone) {
      new_index[v] = static_cast<std::uint32_t>(nv++);
      s.input_vertex_.push_back(static_cast<std::uint32_t>(v));
    }
  m.reserve(nv, 3 * T / 2 + boundary_sides, T);
  for (std::size_t v = 0; v < soup.points.size(); ++v)
    if (new_index[v] != kNone) m.add_vertex(Point3(soup.points[v][0], soup.points[v][1], soup.points[v][2]));
  for (std::uint32_t t = 0; t < T; ++t) {
    auto f = m.add_face(SurfaceMesh::Vertex_index(new_index[tris[t][0]]),
                        SurfaceMesh::Vertex_index(new_index[tris[t][1]]),
                        SurfaceMesh::Vertex_index(new_index[tris[t][2]]));
    if (f == SurfaceMesh::null_face())
      throw InternalError("build_surface: CGAL refused face " + std::to_string(origin[t]) +
                              " after it passed the manifold checks",
                          face_loc(t));
    s.input_face_.push_back(origin[t]);
    s.input_line_.push_back(soup.polygon_line[origin[t]]);
  }
  rep.unreferenced_points = soup.points.size() - nv;
  s.boundary_edges_ = boundary_sides;
  s.components_ = ncomp;

  rep.notices.insert(rep.notices.end(), soup.notices.begin(), soup.notices.end());
  if (rep.triangulated_polygons)
    rep.notices.push_back(std::to_string(rep.triangulated_polygons) + " polygons with more than 3 corners were triangulated");
  if (rep.reoriented_faces)
    rep.notices.push_back(std::to_string(rep.reoriented_faces) + " faces were re-oriented to agree with their neighbours");
  if (rep.unreferenced_points)
    rep.notices.push_back(std::to_string(rep.unreferenced_points) + " points used by no face were dropped");
  if (rep.welded_points)
    rep.notices.push_back(std::to_string(rep.welded_points) + " repeated STL corners were welded into shared vertices");
  return s;
}

namespace {
// Throws NotConnected when the surface has several components.
void require_connected(const Surface& surface) {
  const SurfaceMesh& m = surface.mesh();
  if (surface.components() > 1) {
    // Name a face outside the first face's component.
    std::vector<char> seen(m.number_of_faces(), 0);
    std::vector<SurfaceMesh::Face_index> stack{*m.faces().begin()};
    seen[stack.back().idx()] = 1;
    while (!stack.empty()) {
      auto f = stack.back();
      stack.pop_back();
      for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) {
        auto g = m.face(m.opposite(h));
        if (g != SurfaceMesh::null_face() && !seen[g.idx()]) {
          seen[g.idx()] = 1;
          stack.push_back(g);
        }
      }
    }
    std::size_t other = 0;
    while (seen[other]) ++other;
    auto f = surface.input_face()[other];
    const std::int64_t line = surface.input_line()[other];
    throw NotConnected(where(surface.source(), line) + ": expected a connected surface, found " +
                           std::to_string(surface.components()) + " components (face " + std::to_string(f) +
                           " is not in the component of face " + std::to_string(surface.input_face()[0]) + ")",
                       Location{surface.source(), line, static_cast<std::int64_t>(f), -1});
  }
}
}  // namespace

ConnectedMesh ConnectedMesh::from(Surface surface) {
  require_connected(surface);
  return ConnectedMesh(std::move(surface));
}

ClosedMesh ClosedMesh::from(Surface surface) {
  const SurfaceMesh& m = surface.mesh();
  if (surface.boundary_edges() > 0) {
    // Count boundary loops and name the first boundary edge.
    std::vector<char> seen(m.number_of_halfedges(), 0);
    std::size_t loops = 0;
    SurfaceMesh::Halfedge_index first;
    for (auto h : m.halfedges()) {
      if (!m.is_border(h) || seen[h.idx()]) continue;
      if (loops == 0) first = h;
      ++loops;
      auto g = h;
      do {
        seen[g.idx()] = 1;
        g = m.next(g);
      } while (g != h);
    }
    auto a = surface.input_vertex()[m.source(first).idx()], b = surface.input_vertex()[m.target(first).idx()];
    auto f = surface.input_face()[m.face(m.opposite(first)).idx()];
    const std::int64_t line = surface.input_line()[m.face(m.opposite(first)).idx()];
    throw HasBoundary(where(surface.source(), line) + ": expected a closed surface, found " + std::to_string(loops) +
                          " boundary loop" + (loops == 1 ? "" : "s") + " (first along edge " + std::to_string(a) +
                          "-" + std::to_string(b) + " of face " + std::to_string(f) + ")",
                      Location{surface.source(), line, static_cast<std::int64_t>(f), static_cast<std::int64_t>(a)});
  }
  require_connected(surface);
  return ClosedMesh(std::move(surface));
}

ClosedMesh load_closed_mesh(const std::string& path) {
  return ClosedMesh::from(build_surface(read_polygon_soup(path)));
}

ConnectedMesh load_connected_mesh(const std::string& path) {
  return ConnectedMesh::from(build_surface(read_polygon_soup(path)));
}

}  // namespace cutfold
