// Per-stage timings of the texture pipeline, with CGAL's
// Barycentric_mapping_parameterizer_3 as the peer on the same disc with the
// same boundary, in the same run. Peak memory per stage: --stage-memory.
//
//   bench_pipeline DATA_DIR [google-benchmark flags]
//   bench_pipeline --stage-memory FILE
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

#include "cutfold/io/write_texture.hpp"
#include "cutfold/pipeline.hpp"
#include "peer_cgal.hpp"

using namespace cutfold;

namespace {

struct Prepared {
  std::string path;
  std::optional<ClosedMesh> mesh;
  std::optional<CutGraph> cut;
  std::optional<Disc> opened, disc;
  BoundaryPlacement place;
  Drawing drawing;
  PeerMesh peer;
};

}  // namespace

// Peak resident memory of this process so far, in MB.
double peak_mb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_maxrss / 1024.0;
}

// `bench_pipeline --stage-memory FILE`: the texture stages once, in order,
// printing the peak memory after each (peaks only grow, so each line is the
// peak of all stages up to it).
int stage_memory(const std::string& path) {
  std::cout << "start " << peak_mb() << "\n";
  ClosedMesh m = load_closed_mesh(path);
  std::cout << "load " << peak_mb() << "\n";
  CutGraph c = find_cut(m);
  Disc opened = open_along_cut(m, c);
  std::cout << "cut " << peak_mb() << "\n";
  Disc d = split_chords(opened).disc;
  std::cout << "split " << peak_mb() << "\n";
  BoundaryPlacement p = place_boundary(d, BoundaryShape::Square);
  std::cout << "place " << peak_mb() << "\n";
  TutteSolver solver(d, p, TutteWeights::Uniform);
  Drawing dr = solver.solve_double();
  std::cout << "solve " << peak_mb() << "\n";
  Certificate cert = certify_drawing(d, dr);
  for (int b = 128; !cert.bijective && b <= 8192; b *= 2) {
    dr = solver.refine(dr, b);
    cert = certify_drawing(d, dr);
  }
  std::cout << "certify " << peak_mb() << "\n";
  std::ostringstream obj;
  write_obj(obj, textured_mesh(d, dr), "x.mtl", "m", "bench");
  std::cout << "write " << peak_mb() << "\n";
  return cert.bijective ? 0 : 1;
}

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--stage-memory") return stage_memory(argv[2]);
  if (argc < 2) {
    std::cerr << "usage: bench_pipeline DATA_DIR [benchmark flags] | bench_pipeline --stage-memory FILE\n";
    return 2;
  }
  const std::string dir = argv[1];
  std::vector<std::unique_ptr<Prepared>> all;
  for (const char* name : {"bunny00.off", "refined_elephant.off", "cheese.off"}) {
    auto p = std::make_unique<Prepared>();
    p->path = dir + "/" + name;
    if (!std::filesystem::exists(p->path)) continue;
    p->mesh.emplace(load_closed_mesh(p->path));
    p->cut.emplace(find_cut(*p->mesh));
    p->opened.emplace(open_along_cut(*p->mesh, *p->cut));
    p->disc.emplace(split_chords(*p->opened).disc);
    p->place = place_boundary(*p->disc, BoundaryShape::Square);
    p->drawing = tutte_drawing(*p->disc, p->place, TutteWeights::Uniform);
    p->peer = peer_mesh(*p->disc);
    Prepared* q = p.get();
    std::string n = std::filesystem::path(name).stem().string();
    auto reg = [&](const std::string& stage, auto fn) {
      benchmark::RegisterBenchmark((n + "/" + stage).c_str(), fn)->Unit(benchmark::kMillisecond)->MinTime(1.0);
    };
    reg("load", [q](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(load_closed_mesh(q->path));
    });
    reg("cut", [q](benchmark::State& s) {
      for (auto _ : s) {
        CutGraph c = find_cut(*q->mesh);
        benchmark::DoNotOptimize(open_along_cut(*q->mesh, c));
      }
    });
    reg("split", [q](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(split_chords(*q->opened));
    });
    reg("place", [q](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(place_boundary(*q->disc, BoundaryShape::Square));
    });
    reg("solve", [q](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(tutte_drawing(*q->disc, q->place, TutteWeights::Uniform));
    });
    reg("certify", [q](benchmark::State& s) {
      for (auto _ : s) benchmark::DoNotOptimize(certify_drawing(*q->disc, q->drawing));
    });
    // What a user waits for: solve, certify, and the precision ladder's
    // rungs while the certificate fails.
    reg("certified_drawing", [q](benchmark::State& s) {
      int bits = 53;
      for (auto _ : s) {
        TutteSolver solver(*q->disc, q->place, TutteWeights::Uniform);
        Drawing d = solver.solve_double();
        Certificate c = certify_drawing(*q->disc, d);
        for (int b = 128; !c.bijective && b <= 8192; b *= 2) {
          d = solver.refine(d, b);
          c = certify_drawing(*q->disc, d);
        }
        bits = d.bits;
        if (!c.bijective) s.SkipWithError("not certified");
      }
      s.counters["bits"] = bits;
    });
    // §2.2's checks as the pipeline runs them: skeleton, face tracing,
    // chord test, exact drawing order. Boost's traversal and Boyer-Myrvold
    // are the cross-checks, measured separately.
    reg("graph_checks", [q](benchmark::State& s) {
      for (auto _ : s) {
        Skeleton sk = skeleton_of(*q->disc);
        benchmark::DoNotOptimize(verify_rotation_system(sk));
        benchmark::DoNotOptimize(triconnected_disc(*q->disc));
        benchmark::DoNotOptimize(drawing_realizes_rotation(sk, q->drawing));
      }
    });
    reg("boost_face_traversal", [q](benchmark::State& s) {
      Skeleton sk = skeleton_of(*q->disc);
      for (auto _ : s) benchmark::DoNotOptimize(verify_rotation_system_boost(sk));
    });
    reg("boyer_myrvold", [q](benchmark::State& s) {
      Skeleton sk = skeleton_of(*q->disc);
      for (auto _ : s) benchmark::DoNotOptimize(boyer_myrvold(sk.vertices, sk.edges, false));
    });
    reg("write", [q](benchmark::State& s) {
      TexturedMesh tm = textured_mesh(*q->disc, q->drawing);
      std::string out = (std::filesystem::temp_directory_path() / "cutfold-bench.obj").string();
      for (auto _ : s) {
        std::ofstream f(out);
        write_obj(f, tm, "x.mtl", "m", "bench");
      }
      std::filesystem::remove(out);
    });
    reg("peer_cgal_tutte", [q](benchmark::State& s) {
      PeerResult r;
      for (auto _ : s) r = peer_given_border(q->peer, *q->disc, q->place);
      s.counters["flipped"] = static_cast<double>(r.flipped);
      s.counters["zero_area"] = static_cast<double>(r.zero);
      if (!r.ok) s.SkipWithError("CGAL reported an error");
    });
    all.push_back(std::move(p));
  }
  // CGAL's own square border on the data set's open discs: its zero-area
  // triangles, counted exactly, against cutfold's stages on the same disc.
  for (const char* name : {"mesh_with_border.off", "three_peaks.off", "mannequin-devil.off"}) {
    std::string path = dir + "/" + name;
    if (!std::filesystem::exists(path)) continue;
    std::ifstream in(path);
    PeerMesh sm;
    if (!CGAL::IO::read_OFF(in, sm)) continue;
    auto uv = sm.add_property_map<PeerV, Epick::Point_2>("v:uv").first;
    PeerH bhd = border_halfedge(sm);
    using Square = SMP::Square_border_arc_length_parameterizer_3<PeerMesh>;
    SMP::Barycentric_mapping_parameterizer_3<PeerMesh, Square> param;
    SMP::parameterize(sm, param, bhd, uv);
    PeerResult r = count_peer(sm, uv);
    // cutfold on the same disc: split chords, square, Tutte, certificate.
    DiscData dd;
    dd.mesh_vertices = sm.number_of_vertices();
    for (auto v : sm.vertices()) {
      const auto& p = sm.point(v);
      dd.points.push_back({p.x(), p.y(), p.z()});
      dd.input_vertex.push_back(v.idx());
      dd.surface_vertex.push_back(v.idx());
    }
    for (auto f : sm.faces()) {
      std::array<std::uint32_t, 3> t{};
      int k = 0;
      for (auto v : CGAL::vertices_around_face(sm.halfedge(f), sm)) t[k++] = v.idx();
      dd.triangles.push_back(t);
    }
    for (auto h : CGAL::halfedges_around_face(bhd, sm)) dd.boundary.push_back(sm.target(sm.opposite(h)).idx());
    std::reverse(dd.boundary.begin(), dd.boundary.end());
    std::string verdict;
    try {
      Disc d = Disc::make(std::move(dd), "bench");
      ChordSplitResult sp = split_chords(d);
      BoundaryPlacement pl = place_boundary(sp.disc, BoundaryShape::Square);
      Certificate c = certify_drawing(sp.disc, tutte_drawing(sp.disc, pl, TutteWeights::Uniform));
      verdict = "cutfold: " + std::to_string(sp.chords_split) + " chords split, " + std::to_string(c.flipped) +
                " flipped, " + std::to_string(c.zero_area) + " zero-area, certified " + (c.bijective ? "yes" : "no");
    } catch (const std::exception& e) {
      verdict = std::string("cutfold: ") + e.what();
    }
    std::cout << "open-disc " << name << " peer_square_tutte flipped " << r.flipped << " zero_area " << r.zero
              << " faces " << sm.number_of_faces() << " | " << verdict << "\n";
  }
  int bargc = argc - 1;
  argv[1] = argv[0];
  benchmark::Initialize(&bargc, argv + 1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
