// The array entry points of cutfold.hpp: arrays become the polygon soup a
// reader would have produced, after the checks a reader makes.
#include <cmath>

#include "cutfold/stages.hpp"

#ifndef CUTFOLD_VERSION
#define CUTFOLD_VERSION "unknown"
#endif

namespace cutfold {
namespace {

void check_points(const std::string& name, const std::vector<std::array<double, 3>>& V) {
  for (std::size_t v = 0; v < V.size(); ++v)
    for (double c : V[v])
      if (!std::isfinite(c)) {
        Location at{name};
        at.vertex = static_cast<std::int64_t>(v);
        throw NonFinite(name + ": vertex " + std::to_string(v) + " has a coordinate that is not finite", at);
      }
}

std::array<std::uint32_t, 3> checked_face(const std::string& name, const char* what, std::size_t f,
                                          const std::array<std::int64_t, 3>& t, std::size_t n) {
  std::array<std::uint32_t, 3> out{};
  for (int k = 0; k < 3; ++k) {
    if (t[k] < 0 || static_cast<std::uint64_t>(t[k]) >= n) {
      Location at{name};
      at.face = static_cast<std::int64_t>(f);
      throw BadIndex(name + ": face " + std::to_string(f) + " refers to " + what + " " + std::to_string(t[k]) +
                         ", outside 0 .. " + std::to_string(n) + " - 1",
                     at);
    }
    out[k] = static_cast<std::uint32_t>(t[k]);
  }
  return out;
}

}  // namespace

ConnectedMesh mesh_from_arrays(const std::vector<std::array<double, 3>>& V,
                               const std::vector<std::array<std::int64_t, 3>>& F, const std::string& name) {
  if (V.size() >= (std::size_t{1} << 32) || F.size() >= (std::size_t{1} << 31))
    throw Unsupported(name + ": more vertices or faces than cutfold's 32-bit indices hold");
  check_points(name, V);
  PolygonSoup soup;
  soup.source = name;
  soup.points = V;
  soup.point_line.assign(V.size(), -1);
  for (std::size_t f = 0; f < F.size(); ++f) {
    const auto t = checked_face(name, "vertex", f, F[f], V.size());
    soup.indices.insert(soup.indices.end(), t.begin(), t.end());
    soup.offsets.push_back(static_cast<std::uint32_t>(soup.indices.size()));
    soup.polygon_line.push_back(-1);
  }
  return ConnectedMesh::from(build_surface(soup));
}

UvMap uv_map_from_arrays(const std::vector<std::array<double, 3>>& V, const std::vector<std::array<std::int64_t, 3>>& F,
                         const std::vector<std::array<double, 2>>& UV,
                         const std::vector<std::array<std::int64_t, 3>>& FUV, const std::string& name) {
  if (F.size() != FUV.size())
    throw Unsupported(name + ": " + std::to_string(F.size()) + " faces on the vertices but " +
                      std::to_string(FUV.size()) + " on the uv coordinates");
  // As an OBJ without f lines: no map to judge (the command's verdict too).
  if (F.empty()) throw EmptyMesh(name + ": the map has no faces", Location{name});
  check_points(name, V);
  for (std::size_t v = 0; v < UV.size(); ++v)
    if (!std::isfinite(UV[v][0]) || !std::isfinite(UV[v][1])) {
      Location at{name};
      at.vertex = static_cast<std::int64_t>(v);
      throw NonFinite(name + ": uv coordinate " + std::to_string(v) + " is not finite", at);
    }
  UvMap m;
  m.source = name;
  m.positions = V;
  m.uv = UV;
  m.uv_line.assign(UV.size(), -1);
  for (std::size_t f = 0; f < F.size(); ++f) {
    const auto v = checked_face(name, "vertex", f, F[f], V.size());
    const auto t = checked_face(name, "uv coordinate", f, FUV[f], UV.size());
    m.add_polygon({v[0], v[1], v[2]}, {t[0], t[1], t[2]}, -1);
  }
  return m;
}

MeshArrays mesh_arrays(const Surface& surface) {
  const SurfaceMesh& m = surface.mesh();
  MeshArrays a;
  a.V.reserve(m.number_of_vertices());
  for (auto v : m.vertices()) {
    const auto& p = m.point(v);
    a.V.push_back({CGAL::to_double(p.x()), CGAL::to_double(p.y()), CGAL::to_double(p.z())});
  }
  a.F.reserve(m.number_of_faces());
  for (auto f : m.faces()) {
    std::array<std::int64_t, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(m.halfedge(f), m)) {
      if (k == 3) throw InternalError("mesh_arrays: a face of more than three corners");
      t[k++] = static_cast<std::int64_t>(v.idx());
    }
    a.F.push_back(t);
  }
  return a;
}

const char* version() { return CUTFOLD_VERSION; }

}  // namespace cutfold
