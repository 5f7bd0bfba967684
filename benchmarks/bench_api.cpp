// The C++ side of the Python overhead benchmark: what cutfold.texture does
// (arrays -> mesh_from_arrays -> unfold -> certificate_text), timed in C++
// on the same mesh and options, best of REPEATS. Prints milliseconds.
//
//   bench_api MESH [DRAWING [REPEATS]]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "cutfold/stages.hpp"
#include "cutfold/mesh/soup.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_api MESH [DRAWING [REPEATS]]\n");
    return 2;
  }
  const std::string drawing = argc > 2 ? argv[2] : "tutte";
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const cutfold::MeshArrays a = cutfold::mesh_arrays(cutfold::build_surface(cutfold::read_polygon_soup(argv[1])));
  cutfold::UnfoldOptions o;
  o.draw.method = drawing == "tutte" ? cutfold::DrawingMethod::Tutte : cutfold::DrawingMethod::Optimized;
  if (drawing == "tutte") o.draw.weights = cutfold::TutteWeights::Uniform;
  double best = 1e300;
  for (int i = 0; i < repeats; ++i) {
    const auto t = std::chrono::steady_clock::now();
    const cutfold::ConnectedMesh m = cutfold::mesh_from_arrays(a.V, a.F);
    const cutfold::UnfoldResult r = cutfold::unfold(m, o);
    cutfold::TextureOptions to;
    to.unfold = o;
    const std::string cert = cutfold::certificate_text(m, r, to);
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count());
    if (cert.empty() || !r.certificate.bijective) return 1;
  }
  std::printf("%.3f\n", best);
  return 0;
}
