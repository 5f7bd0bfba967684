// The drawings' running time against size: Tutte (uniform weights, one
// sparse Cholesky solve), Chiba, Yamanouchi and Nishizeki (its combinatorial
// peeling and all of it, with the exact dyadic placements), de Fraysseix-
// Pach-Pollack (Boost's canonical ordering and Chrobak-Payne shift drawing,
// fed the mesh's rotation system), Schnyder's vertex counting and the
// area-weighted Schnyder drawing and Battista-Tamassia-Tollis (with its
// refinement of the disc; certified on the refined disc), on generated genus-2 plates opened along
// the paper's cut (chords split), from about 1k to about 1M faces; every
// drawing certified (certify_drawing, not timed: on its own exact numbers);
// the fitted log-log slope of time against faces per algorithm (1 =
// linear). FPP here is Boost's code, so its time is Boost's Chrobak-Payne
// on the same graph plus the closing and the scaling.
//
//   bench_scaling [MAX_RESOLUTION [CSV]]   (resolutions 2, 4, ... up to it; default 64: about 1M faces)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cutfold/boundary/place_boundary.hpp"
#include "cutfold/boundary/split_chords.hpp"
#include "cutfold/certify/certify.hpp"
#include "cutfold/cut/find_cut.hpp"
#include "cutfold/cut/open_along_cut.hpp"
#include "cutfold/draw/btt.hpp"
#include "cutfold/draw/chiba.hpp"
#include "cutfold/draw/lattice.hpp"
#include "cutfold/draw/tutte.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/mesh/surface.hpp"

using namespace cutfold;
using Clock = std::chrono::steady_clock;
namespace {
double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

// Least-squares slope of log(ms) against log(faces).
double slope(const std::vector<double>& faces, const std::vector<double>& ms) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(faces.size());
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const double x = std::log(faces[i]), y = std::log(ms[i]);
    sx += x, sy += y, sxx += x * x, sxy += x * y;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
}  // namespace

struct Drawn {
  Drawing drawing;
  std::optional<Disc> refined;  // btt: the disc the drawing is of
  Drawn(Drawing d) : drawing(std::move(d)) {}  // NOLINT: every drawing but btt's is of the given disc
  Drawn(BttDrawing b) : drawing(std::move(b.drawing)), refined(std::move(b.disc)) {}  // NOLINT
};

struct Algorithm {
  const char* name;
  std::function<Drawn(const Disc&, const BoundaryPlacement&, double* part_ms)> draw;
  const char* part = nullptr;  // the name of a part timed within (Chiba's peeling)
};

int main(int argc, char** argv) {
  const int max_res = argc > 1 ? std::atoi(argv[1]) : 64;
  std::FILE* csv = argc > 2 ? std::fopen(argv[2], "w") : nullptr;
  const std::vector<Algorithm> algorithms{
      {"tutte", [](const Disc& d, const BoundaryPlacement& p, double*) -> Drawn { return tutte_drawing(d, p, TutteWeights::Uniform); }},
      {"chiba",
       [](const Disc& d, const BoundaryPlacement& p, double* part) -> Drawn {
         ChibaStats st;
         Drawing r = chiba_drawing(d, p, &st);
         *part = st.peel_ms;
         return r;
       },
       "chiba peeling"},
      {"fpp", [](const Disc& d, const BoundaryPlacement&, double*) -> Drawn { return fpp_drawing(d); }},
      {"schnyder", [](const Disc& d, const BoundaryPlacement&, double*) -> Drawn { return schnyder_drawing(d, SchnyderWeights::Vertices); }},
      {"weighted-schnyder", [](const Disc& d, const BoundaryPlacement&, double*) -> Drawn { return schnyder_drawing(d, SchnyderWeights::Area); }},
      {"btt", [](const Disc& d, const BoundaryPlacement&, double*) -> Drawn { return btt_drawing(d); }},
  };
  std::printf("| faces | vertices |");
  for (const auto& a : algorithms) std::printf(" %s ms |%s", a.name, a.part ? (std::string(" ") + a.part + " ms |").c_str() : "");
  std::printf(" certified |\n|---|---|");
  for (const auto& a : algorithms) std::printf("---|%s", a.part ? "---|" : "");
  std::printf("---|\n");
  if (csv) std::fprintf(csv, "faces,vertices,algorithm,ms,part,part_ms,certified,arithmetic,bits\n");
  std::vector<double> F;
  std::vector<std::vector<double>> T(algorithms.size()), P(algorithms.size());
  for (int res = 2; res <= max_res; res *= 2) {
    PlateOptions o;
    o.genus = 2;
    o.resolution = res;
    o.smoothing = 5;
    const ClosedMesh m = ClosedMesh::from(build_surface(generate_plate_surface(o)));
    CutOptions co;
    co.method = CutMethod::Paper;
    const Disc disc = split_chords(open_along_cut(m, find_cut(m, co))).disc;
    const BoundaryPlacement placement = place_boundary(disc, BoundaryShape::Square);
    const double faces = static_cast<double>(disc.triangles().size());
    F.push_back(faces);
    std::printf("| %.0f | %zu |", faces, disc.vertex_count());
    std::string verdicts;
    for (std::size_t k = 0; k < algorithms.size(); ++k) {
      double best = 1e300, best_part = 1e300;
      bool ok = false;
      std::string arithmetic;
      int bits = 0;
      // The best of three runs, or the one run when it took over 2 s (Tutte
      // and BTT at 1M faces): the first run also pays for the memory's
      // first touch, which the later ones find in the allocator.
      for (int rep = 0; rep < 3 && (rep == 0 || best < 2000); ++rep) {
        double part = 0;
        const auto t = Clock::now();
        const Drawn drawn = algorithms[k].draw(disc, placement, &part);
        const Drawing& d = drawn.drawing;
        best = std::min(best, ms_since(t));
        best_part = std::min(best_part, part);
        if (rep == 0) {
          ok = certify_drawing(drawn.refined ? *drawn.refined : disc, d,
                               algorithms[k].part || k == 0 ? &placement : nullptr).bijective;
          arithmetic = d.arithmetic;
          bits = d.bits;
        }
      }
      T[k].push_back(best);
      P[k].push_back(best_part);
      std::printf(" %.1f |", best);
      if (algorithms[k].part) std::printf(" %.1f |", best_part);
      verdicts += ok ? " yes" : " NO";
      if (csv)
        std::fprintf(csv, "%.0f,%zu,%s,%.3f,%s,%.3f,%s,%s,%d\n", faces, disc.vertex_count(), algorithms[k].name, best,
                     algorithms[k].part ? algorithms[k].part : "", algorithms[k].part ? best_part : 0.0,
                     ok ? "true" : "false", arithmetic.c_str(), bits);
    }
    std::printf("%s |\n", verdicts.c_str());
    std::fflush(stdout);
    if (csv) std::fflush(csv);
  }
  std::printf("\nlog-log slope of time against faces:");
  for (std::size_t k = 0; k < algorithms.size(); ++k) {
    std::printf(" %s %.3f,", algorithms[k].name, slope(F, T[k]));
    if (algorithms[k].part) std::printf(" %s %.3f,", algorithms[k].part, slope(F, P[k]));
  }
  std::printf("\n");
  if (csv) std::fclose(csv);
  return 0;
}
