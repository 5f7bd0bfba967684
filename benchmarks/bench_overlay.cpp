// The exact overlay of two maps: overlay_drawings (the traversal) against
// CGAL's Arrangement_2 overlay on the exact kernel, in the same run, on the
// same two certified drawings: time, peak memory, faces, crossings, bits
// per crossing coordinate, and whether the two overlays are the same
// (faces by their pair of triangles, vertices exactly). "ours" holds every
// point exactly by its origin (a vertex, or an edge pair with rational
// parameters), as CGAL's lazy exact kernel holds its constructions; "with
// exact points" also makes every point's rational coordinates. Each measured run
// is a forked child that resets its peak-memory mark first
// (/proc/self/clear_refs), so "peak MB" is what that run added.
//
//   bench_overlay DATA_DIR [A:B ...]      (default: the pairs below)
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "cutfold/overlay/overlay.hpp"
#include "cutfold/pipeline.hpp"
#include "peer_overlay.hpp"

using namespace cutfold;
using Clock = std::chrono::steady_clock;

namespace {

double ms_since(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

long status_kb(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(std::string(key).size()));
  return -1;
}

struct Measure {
  double ms = 0, peak_mb = 0;
  double a = 0, b = 0, c = 0, d = 0;  // what the run reports
};

// Runs `work` in a forked child; returns its time, added peak memory and numbers.
template <typename F>
Measure in_child_once(F work) {
  int fd[2];
  if (pipe(fd) != 0) return {};
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    { std::ofstream("/proc/self/clear_refs") << "5"; }
    const long rss0 = status_kb("VmRSS:");
    const auto t0 = Clock::now();
    Measure m = work();
    m.ms = ms_since(t0);
    m.peak_mb = (status_kb("VmHWM:") - rss0) / 1024.0;
    if (write(fd[1], &m, sizeof m) != sizeof m) _exit(1);
    _exit(0);
  }
  close(fd[1]);
  Measure m;
  const bool ok = read(fd[0], &m, sizeof m) == sizeof m;
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!ok) m.ms = -1;
  return m;
}

// The fastest of three runs (this machine's timings vary by tens of
// percent from run to run), with the first run's memory.
template <typename F>
Measure in_child(F work) {
  Measure best = in_child_once(work);
  for (int r = 0; r < 2; ++r) {
    const Measure m = in_child_once(work);
    if (m.ms >= 0 && m.ms < best.ms) best.ms = m.ms, best.b = m.b, best.c = m.c;
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: bench_overlay DATA_DIR [A:B ...]\n";
    return 2;
  }
  std::vector<std::pair<std::string, std::string>> pairs;
  for (int i = 2; i < argc; ++i) {
    const std::string s = argv[i];
    const auto colon = s.find(':');
    pairs.emplace_back(s.substr(0, colon), s.substr(colon + 1));
  }
  if (pairs.empty())
    pairs = {{"eight.off", "cow.off"},
             {"elk.off", "homer.off"},
             {"bull.off", "camel.off"},
             {"armadillo.off", "bunny00.off"},
             {"refined_elephant.off", "knot1.off"}};
  std::cout << "| A | B | faces A | faces B | overlay faces | crossings | bits (parameter / point) | ours ms | ours MB | "
               "ours with exact points ms / MB | CGAL ms (build + overlay) | CGAL MB | CGAL / ours time | "
               "CGAL / ours memory | same overlay | refinement ms |\n"
               "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& [fa, fb] : pairs) {
    const std::string dir = argv[1];
    const UnfoldResult a = unfold(load_connected_mesh(dir + "/" + fa));
    const UnfoldResult b = unfold(load_connected_mesh(dir + "/" + fb));
    const Measure ours = in_child([&] {
      const Overlay o = overlay_drawings(a.disc, a.drawing, b.disc, b.drawing, false);
      return Measure{0, 0, double(o.faces.size()), double(o.crossings), double(o.max_weight_bits), 0};
    });
    const Measure ours_points = in_child([&] {
      const Overlay o = overlay_drawings(a.disc, a.drawing, b.disc, b.drawing, true);
      return Measure{0, 0, double(o.max_bits), 0, 0, 0};
    });
    const Measure refine = in_child([&] {
      const Overlay o = overlay_drawings(a.disc, a.drawing, b.disc, b.drawing, false);
      const auto t0 = Clock::now();
      const CommonRefinement r = common_refinement(o, a.disc, a.drawing, b.disc, b.drawing);
      return Measure{0, 0, ms_since(t0), double(r.triangles.size()), 0, 0};
    });
    const Measure cgal = in_child([&] {
      const peer::CgalOverlay c = peer::cgal_overlay(a.disc, a.drawing, b.disc, b.drawing, false);
      return Measure{0, 0, double(c.faces), c.build_ms, c.overlay_ms, 0};
    });
    // The same overlay, compared in this process.
    const Overlay o = overlay_drawings(a.disc, a.drawing, b.disc, b.drawing, true);
    const peer::CgalOverlay c = peer::cgal_overlay(a.disc, a.drawing, b.disc, b.drawing, true);
    std::vector<std::array<std::uint32_t, 2>> face_pairs;
    for (const auto& f : o.faces) face_pairs.push_back({f.face_a, f.face_b});
    std::sort(face_pairs.begin(), face_pairs.end());
    auto points = o.points;
    std::sort(points.begin(), points.end());
    const bool same = face_pairs == c.face_pairs && points == c.points;
    std::printf("| %s | %s | %zu | %zu | %.0f | %.0f | %.0f / %.0f | %.0f | %.0f | %.0f / %.0f | %.0f (%.0f + %.0f) | %.0f | "
                "%.2f | %.2f | %s | %.0f |\n",
                fa.c_str(), fb.c_str(), a.disc.triangles().size(), b.disc.triangles().size(), ours.a, ours.b, ours.c,
                ours_points.a, ours.ms, ours.peak_mb, ours_points.ms, ours_points.peak_mb, cgal.ms, cgal.b, cgal.c,
                cgal.peak_mb, cgal.ms / ours.ms,
                cgal.peak_mb / std::max(ours.peak_mb, 1.0), same ? "yes" : "NO", refine.a);
    std::fflush(stdout);
  }
  return 0;
}
