#include <cutfold/cutfold.hpp>
#include <iostream>

int main() {
  cutfold::Map m = cutfold::map_to_square(cutfold::load_mesh("elk.off"));
  std::cout << "bijective " << m.certificate.bijective << " (" << m.certificate.arithmetic << "), L2 stretch "
            << m.quality.l2_stretch << ", on the input mesh " << m.on_input_mesh << "\n";
  // uv row i: m.uv[i], on the surface point m.points[m.point_of_uv[i]]; face k: m.fuv[k]
}
