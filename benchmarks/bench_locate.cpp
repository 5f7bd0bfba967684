// Exact point location of an N x N grid in the default map's drawing
// (PointLocator: bucket grid, double filter, exact rationals) against
// brute force (every face tested, the same exact test) in the same run,
// and a whole patch run (map, net, bicubic surface, Hausdorff) per mesh.
// Brute force is timed on a sample of the grid (every k-th point) and
// scaled: its cost per point does not depend on the point.
//
//   bench_locate DATA_DIR [MESH ...]     (default: bunny00.off refined_elephant.off)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "cutfold/locate/locate.hpp"
#include "cutfold/patch/patch.hpp"
#include "cutfold/pipeline.hpp"

using namespace cutfold;
using Clock = std::chrono::steady_clock;

static double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_locate DATA_DIR [MESH ...]\n";
    return 2;
  }
  std::vector<std::string> meshes;
  for (int i = 2; i < argc; ++i) meshes.push_back(argv[i]);
  if (meshes.empty()) meshes = {"bunny00.off", "refined_elephant.off"};
  std::cout << "| mesh | faces | N | build ms | locate ms (all N^2) | us per point | brute force us per point | "
               "brute force / located |\n|---|---|---|---|---|---|---|---|\n";
  std::vector<std::string> patch_rows;
  for (const auto& m : meshes) {
    const std::string path = std::string(argv[1]) + "/" + m;
    ConnectedMesh mesh = load_connected_mesh(path);
    UnfoldResult u = unfold(mesh);
    for (int n : {70, 200, 1000}) {
      auto t0 = Clock::now();
      PointLocator loc(u.disc, u.drawing);
      const double build = ms_since(t0);
      t0 = Clock::now();
      std::size_t sum = 0;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) sum += loc.locate(mpq_class(i, n - 1), mpq_class(j, n - 1)).face;
      const double all = ms_since(t0);
      // Brute force on about 200 points of the grid.
      const int step = std::max(1, n * n / 200);
      std::size_t sampled = 0, agree = 0;
      t0 = Clock::now();
      for (int k = 0; k < n * n; k += step, ++sampled) {
        const int i = k % n, j = k / n;
        agree += loc.locate_brute_force(mpq_class(i, n - 1), mpq_class(j, n - 1)).face ==
                 loc.locate(mpq_class(i, n - 1), mpq_class(j, n - 1)).face;
      }
      const double brute = ms_since(t0) * 1000 / sampled;
      const double per = all * 1000 / (static_cast<double>(n) * n);
      std::printf("| %s | %zu | %d | %.1f | %.1f | %.2f | %.0f | %.0f |%s\n", m.c_str(), u.disc.triangles().size(), n,
                  build, all, per, brute, brute / per, agree == sampled ? "" : " (DISAGREE)");
      if (sum == 42) std::printf("\n");  // keep the loop
    }
    auto t0 = Clock::now();
    PatchOptions o;
    o.picture_size = 64;
    const auto dir = std::filesystem::temp_directory_path() / "cutfold-bench-patch";
    PatchResult run = patch(mesh, "bench", dir.string(), o);
    const double total = ms_since(t0);
    std::filesystem::remove_all(dir);
    char line[400];
    std::snprintf(line, sizeof line, "| %s | %.0f | %.1f | %.0f | %.4f | %.4f |", m.c_str(), total,
                  run.net.locate_ms, run.report.hausdorff_ms, run.report.two_sided, run.report.cut_gap);
    patch_rows.push_back(line);
  }
  std::cout << "\n| mesh | patch run ms (N = 70, bicubic, map included) | locate ms | Hausdorff ms | two-sided "
               "Hausdorff / diagonal | cut gap / diagonal |\n|---|---|---|---|---|---|\n";
  for (const auto& r : patch_rows) std::cout << r << "\n";
  return 0;
}
