#include "cutfold/topology/topology.hpp"

#include <algorithm>

namespace cutfold {

Topology topology_of(const Surface& surface) {
  const SurfaceMesh& m = surface.mesh();
  Topology t;
  t.vertices = m.number_of_vertices();
  t.edges = m.number_of_edges();
  t.faces = m.number_of_faces();
  t.euler_characteristic = static_cast<std::int64_t>(t.vertices) - static_cast<std::int64_t>(t.edges) +
                           static_cast<std::int64_t>(t.faces);

  // Components by a depth-first walk over faces; every vertex of a surface
  // built by build_surface has a face, so faces reach everything.
  constexpr std::uint32_t kNone = UINT32_MAX;
  std::vector<std::uint32_t> comp_of_face(m.number_of_faces(), kNone);
  std::vector<SurfaceMesh::Face_index> stack;
  for (auto f0 : m.faces()) {
    if (comp_of_face[f0.idx()] != kNone) continue;
    auto c = static_cast<std::uint32_t>(t.per_component.size());
    t.per_component.emplace_back();
    comp_of_face[f0.idx()] = c;
    stack.push_back(f0);
    while (!stack.empty()) {
      auto f = stack.back();
      stack.pop_back();
      ++t.per_component[c].faces;
      for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) {
        auto g = m.face(m.opposite(h));
        if (g != SurfaceMesh::null_face() && comp_of_face[g.idx()] == kNone) {
          comp_of_face[g.idx()] = c;
          stack.push_back(g);
        }
      }
    }
  }
  auto comp_of_halfedge = [&](SurfaceMesh::Halfedge_index h) {
    auto f = m.face(h);
    if (f == SurfaceMesh::null_face()) f = m.face(m.opposite(h));
    return comp_of_face[f.idx()];
  };
  for (auto v : m.vertices()) ++t.per_component[comp_of_halfedge(m.halfedge(v))].vertices;
  for (auto e : m.edges()) ++t.per_component[comp_of_halfedge(m.halfedge(e))].edges;
  std::vector<char> seen(m.number_of_halfedges(), 0);
  for (auto h : m.halfedges()) {
    if (!m.is_border(h) || seen[h.idx()]) continue;
    ++t.boundary_loops;
    ++t.per_component[comp_of_halfedge(h)].boundary_loops;
    auto g = h;
    do {
      seen[g.idx()] = 1;
      g = m.next(g);
    } while (g != h);
  }
  t.components = t.per_component.size();
  for (auto& c : t.per_component) {
    c.euler_characteristic = static_cast<std::int64_t>(c.vertices) - static_cast<std::int64_t>(c.edges) +
                             static_cast<std::int64_t>(c.faces);
    c.genus = (2 - c.euler_characteristic - static_cast<std::int64_t>(c.boundary_loops)) / 2;
    t.genus += c.genus;
  }
  return t;
}

}  // namespace cutfold
