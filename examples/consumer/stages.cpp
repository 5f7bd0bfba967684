// The same as main.cpp through the stage-level API (cutfold/stages.hpp):
// the surface type, unfold's full result, its disc.
#include <cutfold/stages.hpp>
#include <iostream>

int main() {
  std::vector<std::array<double, 3>> V{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<std::int64_t, 3>> F{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                             {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  cutfold::UnfoldResult r = cutfold::unfold(cutfold::mesh_from_arrays(V, F, "octahedron"));
  std::cout << "stages: bijective " << r.certificate.bijective << " ("
            << r.certificate.arithmetic << "), L2 stretch " << r.quality.l2_stretch << "\n";
  // The map as arrays: disc vertex i has uv r.drawing.uv[i] and surface point surface_vertex[i].
  const auto& d = r.disc.data();
  std::vector<std::array<std::int64_t, 3>> FV, FUV;
  for (const auto& t : d.triangles) {
    FUV.push_back({t[0], t[1], t[2]});
    FV.push_back({d.surface_vertex[t[0]], d.surface_vertex[t[1]], d.surface_vertex[t[2]]});
  }
  auto uv = r.drawing.uv;
  std::cout << "certify: injective " << cutfold::certify_uv_map(cutfold::uv_map_from_arrays(d.points, FV, uv, FUV)).injective;
  std::swap(FUV[0][1], FUV[0][2]);  // flip one triangle
  std::cout << ", flipped: injective " << cutfold::certify_uv_map(cutfold::uv_map_from_arrays(d.points, FV, uv, FUV)).injective << "\n";
}
