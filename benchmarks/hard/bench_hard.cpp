// Hard inputs: for each generated case, CGAL's Barycentric_mapping_
// parameterizer_3 (same disc, same square boundary) checked exactly, and
// cutfold's precision ladder: the rung it ends on, the bits, the time.
// Prints a Markdown table. Run by benchmarks/run_hard.sh.
#include <chrono>
#include <iostream>

#include "../peer_cgal.hpp"
#include "cutfold/error.hpp"
#include "cutfold/pipeline.hpp"
#include "hard_inputs.hpp"

using namespace cutfold;

namespace {

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

struct Ladder {
  bool certified = false;
  bool double_certified = false;
  int bits = 0;
  double ms = 0;
  std::size_t chords = 0;
  bool rational = false;
};

Ladder run_ladder(const Disc& input, TutteWeights w, Disc* split_out = nullptr, BoundaryPlacement* place_out = nullptr) {
  auto t = std::chrono::steady_clock::now();
  ChordSplitResult split = split_chords(input);
  BoundaryPlacement place = place_boundary(split.disc, BoundaryShape::Square);
  TutteSolver solver(split.disc, place, w);
  Drawing d = solver.solve_double();
  Certificate c = certify_drawing(split.disc, d);
  Ladder l;
  l.double_certified = c.bijective;
  for (int b = 128; !c.bijective && b <= 8192; b *= 2) {
    d = solver.refine(d, b);
    c = certify_drawing(split.disc, d);
  }
  if (!c.bijective) {
    try {
      d = solver.exact_drawing();
      c = certify_drawing(split.disc, d);
      l.rational = true;
    } catch (const Error&) {
    }
  }
  l.certified = c.bijective;
  l.bits = d.bits;
  l.ms = ms_since(t);
  l.chords = split.chords_split;
  if (split_out) *split_out = split.disc;
  if (place_out) *place_out = place;
  return l;
}

void disc_row(const std::string& name, const Disc& disc) {
  std::optional<Disc> split;
  BoundaryPlacement place;
  Disc tmp = disc;
  Ladder l = run_ladder(disc, TutteWeights::Uniform, &tmp, &place);
  PeerMesh sm = peer_mesh(tmp);
  auto t = std::chrono::steady_clock::now();
  PeerResult p = peer_given_border(sm, tmp, place);
  double peer_ms = ms_since(t);
  std::cout << "| " << name << " | " << disc.vertex_count() << " | " << l.chords << " | " << p.flipped << " / " << p.zero
            << " | " << peer_ms << " | " << (l.double_certified ? "yes" : "no") << " | "
            << (l.certified ? (l.rational ? "rational" : l.bits == 53 ? "double" : "bigfloat") : "NOT CERTIFIED") << " | "
            << l.bits << " | "
            << l.ms << " |\n";
}

void closed_row(const std::string& name, const PolygonSoup& soup, TutteWeights w) {
  try {
    auto t = std::chrono::steady_clock::now();
    ClosedMesh m = ClosedMesh::from(build_surface(soup));
    UnfoldOptions o;
    o.draw.weights = w;
    UnfoldResult r = unfold(m, o);
    double ms = ms_since(t);
    std::cout << "| " << name << " | " << weights_name(w) << " | " << m.mesh().number_of_vertices() << " | "
              << (r.drawn.ladder.front().bijective ? "yes" : "no") << " | "
              << (r.certificate.bijective ? r.drawn.ladder.back().arithmetic : "NOT CERTIFIED") << " | " << r.drawing.bits
              << " | " << ms << " |\n";
  } catch (const Error& e) {
    std::cout << "| " << name << " | " << weights_name(w) << " | error: " << e.what() << " | | | | |\n";
  }
}

}  // namespace

int main() {
  std::cout.setf(std::ios::fixed);
  std::cout.precision(1);
  std::cout << "| disc | vertices | chords split | CGAL flipped / zero-area | CGAL ms | doubles certify | cutfold rung | bits | cutfold ms |\n"
            << "|---|---|---|---|---|---|---|---|---|\n";
  for (int k : {5, 10, 15, 20, 25, 30, 35, 40, 45, 50, 60, 80, 100, 150, 200})
    disc_row("nested squares k=" + std::to_string(k), hard::nested_squares_disc(k));
  std::cout << "\n| exact rung alone (refinement skipped) | weights | vertices | bits | certified | ms |\n|---|---|---|---|---|---|\n";
  for (int k : {50, 100, 200})
    for (auto w : {TutteWeights::Uniform, TutteWeights::MeanValue}) {
      Disc d = split_chords(hard::nested_squares_disc(k)).disc;
      BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
      TutteSolver solver(d, p, w);
      auto t = std::chrono::steady_clock::now();
      Drawing x = solver.exact_drawing();
      bool ok = certify_drawing(d, x).bijective;
      std::cout << "| nested squares k=" << k << " | " << weights_name(w) << " | " << d.vertex_count() << " | " << x.bits
                << " | " << (ok ? "yes" : "no") << " | " << ms_since(t) << " |\n";
    }
  std::cout << "\n| disc | vertices | chords split | CGAL flipped / zero-area | CGAL ms | doubles certify | cutfold rung | bits | cutfold ms |\n"
            << "|---|---|---|---|---|---|---|---|---|\n";
  for (int m : {10, 1000, 100000}) disc_row("chord strip m=" + std::to_string(m), hard::chord_strip_disc(m));
  std::cout << "\n| closed mesh | weights | vertices | doubles certify | cutfold rung | bits | cutfold ms (all stages) |\n"
            << "|---|---|---|---|---|---|---|\n";
  for (int k : {10, 50, 200})
    for (auto w : {TutteWeights::Uniform, TutteWeights::MeanValue})
      closed_row("nested-squares sphere k=" + std::to_string(k), hard::nested_squares_sphere(k), w);
  for (int m : {1000, 20000}) closed_row("bipyramid m=" + std::to_string(m), hard::bipyramid(m), TutteWeights::Uniform);
  for (auto w : {TutteWeights::Uniform, TutteWeights::Length, TutteWeights::MeanValue}) {
    closed_row("plate offset by 1e9", hard::transformed_plate(1, 1, 1, 1e9, "offset"), w);
    closed_row("plate scaled by 1e-12", hard::transformed_plate(1e-12, 1e-12, 1e-12, 0, "scaled"), w);
    closed_row("plate slivers (z x 1e-6)", hard::transformed_plate(1, 1, 1e-6, 0, "slivers"), w);
  }
  std::cout << "\n| closed tube (6 per ring, spacing 0.5) | method | faces | rung | doubles certify | float32 | L2 stretch | starved | ms (all stages) |\n"
            << "|---|---|---|---|---|---|---|---|---|\n";
  for (int rings : {1000, 5000})
    for (bool paper : {true, false}) {
      UnfoldOptions o;
      if (paper) {
        o.cut.method = CutMethod::Paper;
        o.draw.method = DrawingMethod::Tutte;
        o.draw.weights = TutteWeights::Uniform;
      }
      auto t = std::chrono::steady_clock::now();
      std::cout << "| rings=" << rings << " | " << (paper ? "paper (slit, uniform Tutte)" : "default") << " | ";
      try {
        UnfoldResult r = unfold(ClosedMesh::from(build_surface(hard::closed_tube(rings, 6, 0.5))), o);
        const double ms = ms_since(t);
        std::cout << r.disc.data().triangles.size() << " | " << r.drawing.arithmetic << " " << r.drawing.bits << " | "
                  << (r.double_certificate.bijective ? "yes" : "no") << " | " << (r.float32_bijective ? "yes" : "no")
                  << " | " << r.quality.l2_stretch << " | " << 100 * r.quality.starved_share << "% | " << ms << " |\n";
      } catch (const Error& e) {
        std::cout << "- | " << kind_name(e.kind()) << " | no | no | - | - | " << ms_since(t) << " |\n";
      }
    }
  return 0;
}
