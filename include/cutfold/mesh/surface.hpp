// The validated surfaces: an oriented triangulated 2-manifold (Surface), the
// connected one every later stage needs (ConnectedMesh, closed or with
// boundary) and the closed one of the paper (ClosedMesh). Only the
// checking factories below make them, so a stage handed one need not check.
#pragma once

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>

#include <cstdint>
#include <string>
#include <vector>

#include "cutfold/mesh/soup.hpp"

namespace cutfold {

using Kernel = CGAL::Simple_cartesian<double>;
using Point3 = Kernel::Point_3;
// CGAL's halfedge mesh is cutfold's mesh; this is its one alias.
using SurfaceMesh = CGAL::Surface_mesh<Point3>;

// What building changed relative to the file.
struct BuildReport {
  std::size_t input_points = 0;
  std::size_t input_polygons = 0;
  std::size_t triangulated_polygons = 0;  // polygons with more than 3 corners, split by a fan
  std::size_t reoriented_faces = 0;       // faces flipped to make the orientation consistent
  std::size_t unreferenced_points = 0;    // points no face uses; dropped
  std::size_t welded_points = 0;          // STL corners merged into shared vertices
  std::vector<std::string> notices;       // one sentence per change above that happened
};

// An oriented, triangulated, 2-manifold simplicial surface, possibly with
// boundary and with several components. Invariants: every edge has one or
// two faces, two faces on an edge induce opposite directions on it, the
// faces around every vertex form one fan, no two faces have the same three
// vertices, all coordinates finite.
class Surface {
 public:
  const SurfaceMesh& mesh() const { return mesh_; }
  // mesh vertex index -> index of the point in the file
  const std::vector<std::uint32_t>& input_vertex() const { return input_vertex_; }
  // mesh face index -> index of the polygon in the file it came from
  const std::vector<std::uint32_t>& input_face() const { return input_face_; }
  // mesh face index -> 1-based line (or record) of that polygon in the file, -1 if none
  const std::vector<std::int64_t>& input_line() const { return input_line_; }
  const BuildReport& report() const { return report_; }
  const std::string& source() const { return source_; }
  std::size_t boundary_edges() const { return boundary_edges_; }
  std::size_t components() const { return components_; }

 private:
  friend Surface build_surface(const PolygonSoup& soup);
  SurfaceMesh mesh_;
  std::vector<std::uint32_t> input_vertex_;
  std::vector<std::uint32_t> input_face_;
  std::vector<std::int64_t> input_line_;
  BuildReport report_;
  std::string source_;
  std::size_t boundary_edges_ = 0;
  std::size_t components_ = 0;
};

// Checks a soup and builds the surface: polygons are fan-triangulated,
// orientation made consistent per component (keeping the orientation most
// faces have), unreferenced points dropped.
// Throws NonFinite (a coordinate, with vertex and line), DegenerateFace (a
// polygon with fewer than 3 distinct corners), NotManifold (an edge with
// more than two faces, two faces on the same three vertices, or a vertex
// whose faces form several fans), NonOrientable (the face where the
// orientation conflicts), EmptyMesh. Cost: O(n log n) in the corner count.
Surface build_surface(const PolygonSoup& soup);

// A connected, oriented triangulated 2-manifold, closed or with boundary:
// what the default cut can open into a disc.
class ConnectedMesh {
 public:
  // Throws NotConnected (naming a face of the second component).
  static ConnectedMesh from(Surface surface);

  const SurfaceMesh& mesh() const { return surface_.mesh(); }
  const Surface& surface() const { return surface_; }
  const std::string& source() const { return surface_.source(); }
  bool closed() const { return surface_.boundary_edges() == 0; }

 protected:
  explicit ConnectedMesh(Surface s) : surface_(std::move(s)) {}
  Surface surface_;
};

// A closed, connected, oriented triangulated 2-manifold: the paper's input
// (§2.1, footnote 3).
class ClosedMesh : public ConnectedMesh {
 public:
  // Throws HasBoundary (naming a boundary edge and the number of boundary
  // loops) or NotConnected (naming a face of the second component).
  static ClosedMesh from(Surface surface);

 private:
  explicit ClosedMesh(Surface s) : ConnectedMesh(std::move(s)) {}
};

// read_polygon_soup + build_surface + ClosedMesh::from.
ClosedMesh load_closed_mesh(const std::string& path);
// read_polygon_soup + build_surface + ConnectedMesh::from.
ConnectedMesh load_connected_mesh(const std::string& path);

}  // namespace cutfold
