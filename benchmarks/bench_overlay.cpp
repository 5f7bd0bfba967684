// The exact overlay of two maps: overlay_drawings (the traversal) against
// CGAL's Arrangement_2 overlay on the exact kernel, in the same run, on the
// same two certified drawings: time, peak memory, faces, crossings, bits
// per crossing parameter and coordinate, and whether the two overlays are the same
// (faces by their pair of triangles, vertices exactly). Each measured run
// is this program again (--run MODE A B) in a fresh process. "ours" holds every
// point exactly by its origin (a vertex, or an edge pair with rational
// parameters), as CGAL's lazy exact kernel holds its constructions; "with
// exact points" also makes every point's rational coordinates. Each run
// resets its peak-memory mark
// (/proc/self/clear_refs) after reading the drawings, so "peak MB" is what
// that run added.
//
//   bench_overlay DATA_DIR [A:B ...]      (default: the pairs below)
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <exception>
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

// The two drawings, written once per pair so each measured run is a fresh
// process that only reads them (its memory and page faults are its own).
void dump(const UnfoldResult& u, const std::string& path) {
  std::ofstream o(path, std::ios::binary);
  auto put = [&](const auto& v) {
    const std::uint64_t n = v.size();
    o.write(reinterpret_cast<const char*>(&n), 8);
    o.write(reinterpret_cast<const char*>(v.data()), static_cast<std::streamsize>(n * sizeof(v[0])));
  };
  put(u.disc.triangles());
  put(u.disc.boundary());
  put(u.drawing.uv);
}

std::pair<Disc, Drawing> load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  auto get = [&](auto& v) {
    std::uint64_t n = 0;
    in.read(reinterpret_cast<char*>(&n), 8);
    v.resize(n);
    in.read(reinterpret_cast<char*>(v.data()), static_cast<std::streamsize>(n * sizeof(v[0])));
  };
  DiscData d;
  Drawing dr;
  get(d.triangles);
  get(d.boundary);
  get(dr.uv);
  for (std::uint32_t i = 0; i < dr.uv.size(); ++i) {
    d.points.push_back({dr.uv[i][0], dr.uv[i][1], 0});
    d.surface_vertex.push_back(i);
    d.input_vertex.push_back(i);
  }
  d.mesh_vertices = dr.uv.size();
  return {Disc::make(std::move(d), "bench_overlay"), dr};
}

// One measured run (the child): prints "ms peak_mb a b c".
int run_one(const std::string& mode, const std::string& fa, const std::string& fb) {
  auto [a, da] = load(fa);
  auto [b, db] = load(fb);
  { std::ofstream("/proc/self/clear_refs") << "5"; }
  const long rss0 = status_kb("VmRSS:");
  const auto t0 = Clock::now();
  double x = 0, y = 0, z = 0;
  if (mode == "ours" || mode == "points") {
    const Overlay o = overlay_drawings(a, da, b, db, mode == "points");
    x = double(o.faces.size()), y = double(o.crossings), z = double(mode == "points" ? o.max_bits : o.max_weight_bits);
  } else if (mode == "refine") {
    const Overlay o = overlay_drawings(a, da, b, db, false);
    const auto t1 = Clock::now();
    const CommonRefinement r = common_refinement(o, a, da, b, db);
    x = ms_since(t1), y = double(r.triangles.size());
  } else {
    const peer::CgalOverlay c = peer::cgal_overlay(a, da, b, db, false);
    x = double(c.faces), y = c.build_ms, z = c.overlay_ms;
  }
  const double ms = ms_since(t0);
  std::printf("%.3f %.3f %.3f %.3f %.3f\n", ms, (status_kb("VmHWM:") - rss0) / 1024.0, x, y, z);
  return 0;
}

// Runs this program as `--run MODE A B` in a fresh process, three times;
// the fastest (this machine's timings vary by tens of percent) with the
// first run's memory.
Measure measure(const char* self, const std::string& mode, const std::string& fa, const std::string& fb) {
  Measure best;
  best.ms = -1;
  for (int r = 0; r < 3; ++r) {
    const std::string cmd = std::string(self) + " --run " + mode + " " + fa + " " + fb;
    FILE* p = popen(cmd.c_str(), "r");
    Measure m;
    const bool ok = p && std::fscanf(p, "%lf %lf %lf %lf %lf", &m.ms, &m.peak_mb, &m.a, &m.b, &m.c) == 5;
    if (p) pclose(p);
    if (!ok) continue;
    if (best.ms < 0) best = m;
    else if (m.ms < best.ms) best.ms = m.ms, best.a = m.a, best.b = m.b, best.c = m.c;
  }
  return best;
}

}  // namespace

int run(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--run") return run_one(argv[2], argv[3], argv[4]);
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
    const std::string tmp = "/tmp/cutfold-bench-overlay-" + std::to_string(::getpid());
    dump(a, tmp + "-a.bin");
    dump(b, tmp + "-b.bin");
    const Measure ours = measure(argv[0], "ours", tmp + "-a.bin", tmp + "-b.bin");
    const Measure ours_points = measure(argv[0], "points", tmp + "-a.bin", tmp + "-b.bin");
    Measure refine = measure(argv[0], "refine", tmp + "-a.bin", tmp + "-b.bin");
    const Measure cgal = measure(argv[0], "cgal", tmp + "-a.bin", tmp + "-b.bin");
    std::remove((tmp + "-a.bin").c_str());
    std::remove((tmp + "-b.bin").c_str());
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
                ours_points.c, ours.ms, ours.peak_mb, ours_points.ms, ours_points.peak_mb, cgal.ms, cgal.b, cgal.c,
                cgal.peak_mb, cgal.ms / ours.ms,
                cgal.peak_mb / std::max(ours.peak_mb, 1.0), same ? "yes" : "NO", refine.a);
    std::fflush(stdout);
  }
  return 0;
}

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // a missing or bad mesh file (cutfold::Error): said, not a crash
    std::cerr << "bench_overlay: " << e.what() << "\n";
    return 1;
  }
}
