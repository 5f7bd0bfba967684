// CGAL's Barycentric_mapping_parameterizer_3 as the peer, on a cutfold
// disc with cutfold's boundary placement, and its faces counted exactly.
#pragma once

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_parameterization/Barycentric_mapping_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/Square_border_parameterizer_3.h>
#include <CGAL/Surface_mesh_parameterization/parameterize.h>

#include <algorithm>
#include <map>
#include <memory>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/cut/disc.hpp"

namespace SMP = CGAL::Surface_mesh_parameterization;
using Epick = CGAL::Exact_predicates_inexact_constructions_kernel;
using PeerMesh = CGAL::Surface_mesh<Epick::Point_3>;
using PeerV = PeerMesh::Vertex_index;
using PeerH = PeerMesh::Halfedge_index;

namespace {

// Puts the border vertices where cutfold's placement put them, so the peer
// solves the same Dirichlet problem.
class GivenBorder {
 public:
  explicit GivenBorder(std::shared_ptr<const std::map<std::uint32_t, Epick::Point_2>> uv) : uv_(std::move(uv)) {}
  template <typename VertexUVmap, typename VertexIndexMap, typename VertexParameterizedMap>
  SMP::Error_code parameterize(const PeerMesh& mesh, PeerH bhd, VertexUVmap uvmap, VertexIndexMap,
                               VertexParameterizedMap vpmap) {
    for (PeerH h : CGAL::halfedges_around_face(bhd, mesh)) {
      PeerV v = CGAL::source(h, mesh);
      put(uvmap, v, uv_->at(static_cast<std::uint32_t>(v.idx())));
      put(vpmap, v, true);
    }
    return SMP::OK;
  }
  bool is_border_convex() const { return true; }

 private:
  std::shared_ptr<const std::map<std::uint32_t, Epick::Point_2>> uv_;
};

// A border halfedge (face-less) of a mesh with one boundary loop.
inline PeerH border_halfedge(const PeerMesh& sm) {
  for (auto h : sm.halfedges())
    if (sm.is_border(h)) return h;
  return PeerH();
}

struct PeerResult {
  std::size_t flipped = 0, zero = 0;
  bool ok = false;
};

inline PeerMesh peer_mesh(const cutfold::Disc& disc) {
  PeerMesh sm;
  const auto& d = disc.data();
  for (std::size_t v = 0; v < disc.vertex_count(); ++v) {
    const auto& p = d.points[d.surface_vertex[v]];
    sm.add_vertex(Epick::Point_3(p[0], p[1], p[2]));
  }
  for (const auto& t : d.triangles) sm.add_face(PeerV(t[0]), PeerV(t[1]), PeerV(t[2]));
  return sm;
}

// Exact orientation count of a uv map on the peer mesh.
template <class UVMap>
inline PeerResult count_peer(const PeerMesh& sm, const UVMap& uv) {
  PeerResult r;
  r.ok = true;
  for (auto f : sm.faces()) {
    auto h = sm.halfedge(f);
    auto o = CGAL::orientation(uv[sm.target(h)], uv[sm.target(sm.next(h))], uv[sm.target(sm.next(sm.next(h)))]);
    r.flipped += o == CGAL::RIGHT_TURN;
    r.zero += o == CGAL::COLLINEAR;
  }
  // A map that is mirrored as a whole is still one-to-one: flipped means
  // the faces against the majority orientation.
  std::size_t positive = sm.number_of_faces() - r.flipped - r.zero;
  r.flipped = std::min(r.flipped, positive);
  return r;
}

// CGAL's Tutte with the given border; returns its exact verdict.
inline PeerResult peer_given_border(PeerMesh& sm, const cutfold::Disc& disc, const cutfold::BoundaryPlacement& place) {
  auto uv_of = std::make_shared<std::map<std::uint32_t, Epick::Point_2>>();
  for (std::size_t i = 0; i < disc.boundary().size(); ++i)
    (*uv_of)[disc.boundary()[i]] = Epick::Point_2(place.uv[i][0], place.uv[i][1]);
  auto uvmap = sm.add_property_map<PeerV, Epick::Point_2>("v:uv").first;
  PeerH bhd = border_halfedge(sm);
  SMP::Barycentric_mapping_parameterizer_3<PeerMesh, GivenBorder> param{GivenBorder(uv_of)};
  SMP::Error_code err = SMP::parameterize(sm, param, bhd, uvmap);
  PeerResult r = count_peer(sm, uvmap);
  r.ok = err == SMP::OK;
  sm.remove_property_map(uvmap);
  return r;
}

}  // namespace
