// Maps a surface given as arrays (an octahedron) to the unit square, prints
// the certificate's verdict, then certifies a map given as arrays: the
// result's own uv, and the same uv with one triangle flipped. cutfold.hpp
// only: no CGAL header is compiled here.
#include <cutfold/cutfold.hpp>
#include <iostream>

int main() {
  cutfold::MeshArrays mesh{{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}},
                           {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}}};
  cutfold::Map m = cutfold::map_to_square(mesh, {}, "octahedron");
  std::cout << "cutfold " << cutfold::version() << ": bijective " << m.certificate.bijective << " ("
            << m.certificate.arithmetic << "), L2 stretch " << m.quality.l2_stretch << ", on the input mesh "
            << m.on_input_mesh << "\n";
  // Each face on the surface points under its uv rows (when on_input_mesh,
  // mesh.V and mesh.F themselves serve).
  std::vector<std::array<std::int64_t, 3>> FP;
  for (const auto& t : m.fuv) FP.push_back({m.point_of_uv[t[0]], m.point_of_uv[t[1]], m.point_of_uv[t[2]]});
  auto fuv = m.fuv;
  std::cout << "certify: injective "
            << cutfold::certify_uv_map(cutfold::uv_map_from_arrays(m.points, FP, m.uv, fuv)).injective;
  std::swap(fuv[0][1], fuv[0][2]);  // flip one triangle
  std::cout << ", flipped: injective "
            << cutfold::certify_uv_map(cutfold::uv_map_from_arrays(m.points, FP, m.uv, fuv)).injective << "\n";
}
