// open_along_cut.
//
// Glossary:
//   corner[h]  disc vertex of the corner of face(h) at target(h), indexed by
//              the halfedge h that points into the corner's vertex.
// A vertex off the cut gets one disc vertex for all its corners. At walk
// position i (halfedge walk[i] into v), the wedge of v between walk[i] and
// walk[i+1] gets a new disc vertex: turning from walk[i] through next and
// opposite visits the corners of that wedge and meets the cut again exactly
// at walk[i+1], which is checked.
#include "cutfold/cut/open_along_cut.hpp"

#include <string>

#include "cutfold/error.hpp"

namespace cutfold {

Disc open_along_cut(const ConnectedMesh& mesh, const CutGraph& cut) {
  using H = SurfaceMesh::Halfedge_index;
  const SurfaceMesh& m = mesh.mesh();
  constexpr std::uint32_t kNone = UINT32_MAX;
  const std::size_t nw = cut.walk.size();
  if (nw < 3) throw InternalError("open_along_cut: the cut's walk has " + std::to_string(nw) + " halfedges");

  DiscData d;
  d.mesh_vertices = m.number_of_vertices();
  d.points.reserve(d.mesh_vertices);
  d.input_vertex.reserve(d.mesh_vertices);
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    d.points.push_back({p.x(), p.y(), p.z()});
    d.input_vertex.push_back(mesh.surface().input_vertex()[v.idx()]);
  }

  std::vector<std::uint32_t> corner(m.number_of_halfedges(), kNone);
  std::vector<char> on_cut_vertex(m.number_of_vertices(), 0);
  for (auto h : cut.walk) on_cut_vertex[m.target(H(h)).idx()] = 1;

  // Wedges on the cut, one disc vertex per walk position.
  d.boundary.resize(nw);
  for (std::size_t i = 0; i < nw; ++i) {
    const std::uint32_t id = static_cast<std::uint32_t>(d.surface_vertex.size());
    const H start(cut.walk[i]);
    const auto v = m.target(start);
    d.surface_vertex.push_back(static_cast<std::uint32_t>(v.idx()));
    d.boundary[i] = id;
    const H stop(cut.walk[(i + 1) % nw]);
    H g = start;
    for (std::size_t guard = 0;; ++guard) {
      if (corner[g.idx()] != kNone || guard > m.number_of_halfedges())
        throw InternalError("open_along_cut: the wedge at walk position " + std::to_string(i) + " overlaps another");
      corner[g.idx()] = id;
      H out = m.next(g);
      if (cut.in_cut[m.edge(out).idx()]) {
        if (out != stop)
          throw InternalError("open_along_cut: turning round vertex " + std::to_string(v.idx()) + " from walk position " +
                              std::to_string(i) + " meets the cut away from the next walk halfedge");
        break;
      }
      g = m.opposite(out);
    }
  }
  // Vertices off the cut.
  std::vector<std::uint32_t> single(m.number_of_vertices(), kNone);
  for (auto v : m.vertices()) {
    if (on_cut_vertex[v.idx()]) continue;
    single[v.idx()] = static_cast<std::uint32_t>(d.surface_vertex.size());
    d.surface_vertex.push_back(static_cast<std::uint32_t>(v.idx()));
  }
  d.triangles.reserve(m.number_of_faces());
  for (auto f : m.faces()) {
    std::array<std::uint32_t, 3> t{};
    int k = 0;
    for (auto h : CGAL::halfedges_around_face(m.halfedge(f), m)) {
      auto v = m.target(h);
      std::uint32_t c = on_cut_vertex[v.idx()] ? corner[h.idx()] : single[v.idx()];
      if (c == kNone)
        throw InternalError("open_along_cut: the corner of face " + std::to_string(f.idx()) + " at vertex " +
                            std::to_string(v.idx()) + " lies in no wedge");
      t[k++] = c;
    }
    d.triangles.push_back(t);
  }
  return Disc::make(std::move(d), "open_along_cut");
}

}  // namespace cutfold
