// The cutfold command: parse, call the library, print, map errors to exit
// codes (docs/exit-codes.md lists them).
#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>

#include <cstdlib>
#include <cstring>
#endif

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <nlohmann/json.hpp>

#include "batch.hpp"
#include "cutfold/certify/gutter.hpp"
#include "cutfold/certify/uv_map.hpp"
#include "cutfold/certify/verdict_report.hpp"
#include "cutfold/stages.hpp"
#include "cutfold/io/output_set.hpp"
#include "cutfold/io/read_uv_map.hpp"
#include "cutfold/io/viewer.hpp"
#include "cutfold/io/write_texture.hpp"
#include "cutfold/error.hpp"
#include "cutfold/render/render.hpp"
#include "cutfold/io/write_cut.hpp"
#include "cutfold/mesh/generate.hpp"
#include "cutfold/mesh/surface.hpp"
#include "cutfold/morph/morph.hpp"
#include "cutfold/patch/patch.hpp"
#include "cutfold/texture/texture.hpp"
#include "cutfold/topology/topology.hpp"

namespace {

using namespace cutfold;

int run_info(const std::string& file, bool json) {
  Surface s = build_surface(read_polygon_soup(file));
  Topology t = topology_of(s);
  if (json) {
    nlohmann::json j;
    j["file"] = file;
    j["vertices"] = t.vertices;
    j["edges"] = t.edges;
    j["faces"] = t.faces;
    j["euler_characteristic"] = t.euler_characteristic;
    j["genus"] = t.genus;
    j["components"] = t.components;
    j["boundary_loops"] = t.boundary_loops;
    j["closed"] = t.boundary_loops == 0;
    j["notices"] = s.report().notices;
    nlohmann::json comps = nlohmann::json::array();
    for (const auto& c : t.per_component)
      comps.push_back({{"vertices", c.vertices}, {"edges", c.edges}, {"faces", c.faces},
                       {"euler_characteristic", c.euler_characteristic}, {"boundary_loops", c.boundary_loops},
                       {"genus", c.genus}});
    j["per_component"] = comps;
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << file << "\n"
              << "  vertices              " << t.vertices << "\n"
              << "  edges                 " << t.edges << "\n"
              << "  faces                 " << t.faces << "\n"
              << "  euler characteristic  " << t.euler_characteristic << "\n"
              << "  genus                 " << t.genus << (t.components > 1 ? " (sum over components)" : "") << "\n"
              << "  components            " << t.components << "\n"
              << "  boundary loops        " << t.boundary_loops << "\n";
    for (const auto& n : s.report().notices) std::cout << "  note: " << n << "\n";
  }
  return 0;
}

struct TextureArgs {
  std::string image, boundary = "square", weights, drawing, cut = "short-loops";
  int picture = 600;
  int optimizer_iterations = -1;  // -1: the library's default
  int augment = -1;               // -1: the library's default
  long long multilevel = -1;      // -1: the library's default
  int threads = DrawOptions{}.threads;
  std::string relax_start = "chiba";
  std::string chords = "corners";  // corners: chosen to leave chords alone where they can; split: the paper's Figure 7
  bool quality = false;  // texture: print the full quality report
  bool viewer = false;   // texture, patch, morph: also write NAME.html
  std::string projection;  // texture: a Figure 1 baseline instead of the map
  std::string charts;      // texture: "auto" or N, an atlas instead of one disc
  double max_stretch = AtlasOptions{}.max_stretch;
  double gutter = AtlasOptions{}.gutter;
  int texture_size = AtlasOptions{}.texture_size;
};

// The map's options as texture, patch and morph take them; the choices
// are the library's name tables.

UnfoldOptions unfold_options(const TextureArgs& a) {
  UnfoldOptions u;
  // (CLI11 checked every value against the tables below, so each parse holds.)
  u.boundary = parse_name(boundary_shape_names(), a.boundary).value_or(BoundaryShape::Square);
  // --weights alone asks for that Tutte drawing; --drawing optimized starts from it.
  const std::string drawing = !a.drawing.empty() ? a.drawing : a.weights.empty() ? "optimized" : "tutte";
  const std::string weights = !a.weights.empty() ? a.weights : drawing == "tutte" ? "uniform" : "stretch-once";
  u.draw.method = parse_drawing_method(drawing).value_or(DrawingMethod::Optimized);
  u.draw.weights = parse_name(tutte_weights_names(), weights).value_or(TutteWeights::Uniform);
  u.cut.method = parse_name(cut_method_names(), a.cut).value_or(CutMethod::ShortLoops);
  u.draw.relax_start = parse_name(relax_start_names(), a.relax_start).value_or(RelaxStart::Chiba);
  u.corners_for_chords = a.chords != "split";
  if (a.optimizer_iterations >= 0) u.draw.optimize.max_iterations = a.optimizer_iterations;
  if (a.multilevel >= 0) u.draw.multilevel.from_faces = static_cast<std::size_t>(a.multilevel);
  if (a.augment >= 0) {
    u.augment.max_paths = a.augment;
    u.augment.enabled = a.augment > 0;
  }
  u.draw.threads = a.threads;
  return u;
}

// Progress lines on a terminal, each over the last; none when stderr is
// not one.
Progress terminal_progress() {
  if (!isatty(STDERR_FILENO)) return {};
  return [](const std::string& line) { std::cerr << "\r\033[K" << line << std::flush; };
}

// Clears the last progress line, if any was written.
void end_progress(const Progress& progress) {
  if (progress) std::cerr << "\r\033[K" << std::flush;
}

// The outputs' notices (an earlier run's interrupted commit completed, or
// its staging folder removed) as "cutfold: note:" lines.
OutputSetOptions output_options() {
  OutputSetOptions o;
  o.notice = [](const std::string& line) { std::cerr << "cutfold: note: " << line << "\n"; };
  return o;
}

// The mesh named on the command line, or the built-in two-holed torus, as
// Mesh (ConnectedMesh; ClosedMesh for the paper's cut); its NAME (the
// file's stem); the load time in ms. The reader's notices are printed.
template <class Mesh = ConnectedMesh>
Mesh load_input(const std::string& file, std::string& name, double& load_ms) {
  auto t0 = std::chrono::steady_clock::now();
  Mesh mesh = Mesh::from(build_surface(file.empty() ? double_torus() : read_polygon_soup(file)));
  name = file.empty() ? "double-torus" : std::filesystem::path(file).stem().string();
  load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& n : mesh.surface().report().notices) std::cerr << "cutfold: note: " << n << "\n";
  return mesh;
}

// `texture --quality`: every measure of the quality stage, one per line,
// with what it means (the same numbers as the certificate's "quality").
void print_quality(const QualityReport& q, const std::string& what) {
  auto line = [](const char* name, double value, const char* meaning) {
    std::cout << "  " << std::left << std::setw(26) << name << std::setw(14) << value << meaning << "\n";
  };
  std::cout << "quality report (" << q.faces << " faces, " << what << "):\n";
  line("L2 stretch", q.l2_stretch, "Sander et al. 2001, uv scaled to the surface's area; 1 = isometric");
  line("Linf stretch", q.linf_stretch, "the largest singular value of any face's map to the surface");
  line("area distortion", q.area_distortion, "largest over smallest face area ratio (uv share / surface share)");
  line("area ratio min", q.area_ratio_min, "the smallest face's uv share over its surface share");
  line("area ratio max", q.area_ratio_max, "the largest");
  line("angle distortion mean", q.angle_distortion_mean, "singular value ratio, surface-area weighted; 1 = conformal");
  line("angle distortion max", q.angle_distortion_max, "");
  line("smallest face / mean", q.min_area_over_mean, "the smallest uv face area over the mean");
  line("starved faces", static_cast<double>(q.starved_faces), "area ratio below 1/100");
  line("starved share", q.starved_share, "");
  line("faces below one texel", static_cast<double>(q.faces_below_texel),
       ("uv area below one texel of a " + std::to_string(q.texel_size) + "^2 texture").c_str());
  line("below-texel share", q.faces ? static_cast<double>(q.faces_below_texel) / static_cast<double>(q.faces) : 0, "");
  line("degenerate faces", static_cast<double>(q.degenerate_faces), "uv area not positive in the written doubles");
  if (q.l2_floor > 0)
    line("L2 floor of the cut", q.l2_floor, "no drawing of this disc onto the same boundary shape has a lower L2 stretch");
}

void print_quality(const UnfoldResult& r) {
  print_quality(r.quality, std::string("drawing ") + r.drawing.method);
  if (r.drawn.lattice.grid_width > 0 || r.drawn.btt.grid_width > 0)
    std::cout << "  " << std::left << std::setw(26) << "lattice grid"
              << std::max(r.drawn.lattice.grid_width, r.drawn.btt.grid_width) << " x "
              << std::max(r.drawn.lattice.grid_height, r.drawn.btt.grid_height) << " (integer units)\n";
}

// texture --projection's report: the baseline's exact verdict, what it
// reuses, its stretch.
int print_projection(const ProjectionResult& p, bool quality) {
  const UvMapVerdict& v = p.verdict;
  const char* at_least = v.pairs_capped ? "at least " : "";
  std::cout << name_in(projection_names(), p.projection) << " projection (a baseline of the paper's Figure 1): "
            << (v.injective ? "injective" : "NOT injective") << " (exact, " << v.arithmetic << "): " << v.flipped
            << " flipped and " << v.zero_area << " zero-area triangles, " << at_least << v.overlapping_pairs
            << " overlapping face pairs; " << 100 * p.reused_share << "% of the uv area lies over other faces\n"
            << "quality: L2 stretch " << p.quality.l2_stretch << ", Linf " << p.quality.linf_stretch << ", starved "
            << p.quality.starved_faces << " (" << 100 * p.quality.starved_share << "%)\n"
            << "wrote " << p.obj_path << ", " << p.mtl_path << ", " << p.texture_path << ", " << p.picture_path
            << ", " << p.drawing_picture_path << " (faults marked), "
            << (p.viewer_path.empty() ? "" : p.viewer_path + ", ") << p.certificate_path << "\n";
  if (quality) print_quality(p.quality, std::string(name_in(projection_names(), p.projection)) + " projection, in doubles");
  return 0;
}

// certify --gutter's verdict in words.
void print_gutter(const GutterVerdict& g) {
  std::cout.precision(4);
  std::cout << "atlas: " << g.charts << " chart" << (g.charts == 1 ? "" : "s") << ", gutter " << g.texels
            << " texels at " << g.texture_size << " pixels: ";
  if (g.ok) {
    std::cout << (g.texels > 0 ? "no two charts closer (exact)" : "no two charts overlap (exact; touching is allowed)");
  } else if (g.texels > 0) {
    std::cout << "NOT held: " << (g.pairs_capped ? "at least " : "") << g.close_pairs
              << " polygon pairs of different charts closer (polygons " << g.witnesses[0][0] << " and "
              << g.witnesses[0][1] << ", 0-based, first)";
  } else {
    std::cout << "NOT held: " << g.close_pairs << " pairs of charts overlap";
  }
  std::cout << "; ";
  if (std::isfinite(g.closest_texels))
    std::cout << "the closest charts are " << g.closest_texels << " texels apart (polygons " << g.closest[0] << " and "
              << g.closest[1] << ")\n";
  else
    std::cout << "no two charts within " << g.search_texels << " texels\n";
}

// texture --charts's report: the exact verdicts, the totals, the worst chart.
int print_atlas(const AtlasTextureResult& run, bool quality) {
  const Atlas& at = run.atlas;
  const double root = std::sqrt(std::max(at.surface_area, 1e-300));
  double worst = 0, median = 0;
  std::vector<double> l2;
  for (const auto& c : at.charts) worst = std::max(worst, c.l2_stretch), l2.push_back(c.l2_stretch);
  std::sort(l2.begin(), l2.end());
  if (!l2.empty()) median = l2[l2.size() / 2];
  std::cout << "atlas of " << at.charts.size() << (at.charts.size() == 1 ? " chart" : " charts")
            << ": certified injective (exact, doubles), every chart "
            << "positively oriented with a simple boundary; float32: "
            << (at.verdict_float32.injective ? "injective" : "NOT injective")
            << (at.float32_written ? " (the written uv are float32 values)" : "") << "\n";
  print_gutter(at.gutter);
  std::cout << "quality: L2 stretch " << at.quality.l2_stretch << " (charts: median " << median << ", worst " << worst
            << "), Linf " << at.quality.linf_stretch << ", starved " << at.quality.starved_faces << "\n"
            << "seams: length " << at.seam_length / root << " sqrt(area); coverage " << 100 * at.coverage
            << "% of the square; " << at.splits << " splits (" << at.disc_splits << " to make discs), " << at.merges
            << " merges (of " << at.merges_tried << " tried)\n"
            << "wrote " << run.obj_path << ", " << run.mtl_path << ", " << run.texture_path << ", " << run.picture_path
            << ", " << run.drawing_picture_path << ", " << (run.glb_path.empty() ? "" : run.glb_path + ", ")
            << (run.viewer_path.empty() ? "" : run.viewer_path + ", ")
            << run.certificate_path << "\n";
  if (quality) print_quality(at.quality, "atlas, in doubles");
  return 0;
}

int run_texture(const std::string& file, const std::string& out, const TextureArgs& a) {
  TextureOptions o;
  o.output = output_options();
  const std::string& image = a.image;
  const int picture = a.picture;
  o.unfold = unfold_options(a);
  o.image_path = image;
  o.picture_size = picture;
  o.viewer = a.viewer;
  std::string name;
  RunContext context{terminal_progress()};
  const ConnectedMesh mesh = load_input(file, name, context.load_ms);
  if (!a.projection.empty())
    return print_projection(texture_by_projection(
        mesh, name, out, parse_name(projection_names(), a.projection).value_or(Projection::Planar), o), a.quality);
  if (!a.charts.empty()) {
    AtlasOptions ao;
    ao.charts = a.charts == "auto" ? 0 : std::stoi(a.charts);
    ao.max_stretch = a.max_stretch;
    ao.gutter = a.gutter;
    ao.texture_size = a.texture_size;
    ao.threads = a.threads;
    const AtlasTextureResult run = texture_atlas(mesh, name, out, ao, o, context);
    end_progress(context.progress);
    return print_atlas(run, a.quality);
  }
  TextureResult run = texture(mesh, name, out, o, context);
  end_progress(context.progress);
  const auto& c = run.result.certificate;
  const auto& q = run.result.quality;
  std::cout << "certified bijective (" << c.arithmetic << ", " << run.result.drawing.bits << " bits): " << c.positive
            << " of " << c.faces_checked << " faces positively oriented (exact), boundary simple and counter-clockwise\n";
  if (!run.exact_uv_path.empty())
    std::cout << (run.result.double_certificate.bijective
                      ? "the map was certified in big floats; its nearest doubles, in the OBJ, certify as well; the "
                        "exact coordinates are also in "
                      : "doubles cannot hold the map: the OBJ has its nearest doubles, which do not certify; the "
                        "certified exact coordinates are in ")
              << run.exact_uv_path << "\n";
  if (!run.faces_path.empty())
    std::cout << "chords were split, so the OBJ refines the input; each face's input polygon is in " << run.faces_path
              << "\n";
  std::cout << "float32: " << (run.result.float32_bijective ? "certified bijective" : "NOT bijective")
            << (run.result.float32_written ? " (the written uv are float32 values)" : "") << "\n";
  std::cout << "quality: L2 stretch " << q.l2_stretch << ", Linf " << q.linf_stretch << ", area distortion "
            << q.area_distortion << ", angle distortion " << q.angle_distortion_mean << " (mean) "
            << q.angle_distortion_max << " (max), smallest face " << q.min_area_over_mean << " of the mean, starved "
            << q.starved_faces << " (" << 100 * q.starved_share << "%), below one texel of " << q.texel_size << "^2 "
            << q.faces_below_texel << "\n";
  if (a.quality) print_quality(run.result);
  if (!run.result.cut_fallback.empty()) std::cout << "cut fallback: " << run.result.cut_fallback << "\n";
  const double sqrt_area = std::sqrt(run.result.quality.surface_area);
  std::ostringstream loops;
  if (run.result.cut.loops_from_face_growing)
    loops << ", loops from the face growing of section 2.1, shorter than tree-cotree's "
          << run.result.cut.tree_cotree.length / sqrt_area;
  std::cout << "cut (" << cut_method_name(run.result.cut.method) << loops.str()
            << "): " << run.result.cut.final_cut.edges
            << " seam edges, length " << run.result.cut.final_cut.length / sqrt_area
            << " sqrt(area), " << run.result.cut.augmented_paths << " paths added; chords split: "
            << run.result.chords_split
            << (run.result.chords_split > 0 ? " (" + run.result.chords_note + "; the map is on the input refined there)"
                : run.result.chords > 0     ? " (" + std::to_string(run.result.chords) +
                                              " chords left alone by the corners: the map is on the input mesh)"
                                            : std::string())
            << "\n"
            << "drawing: " << run.result.drawing.method;
  if (run.result.drawn.optimized)
    std::cout << ", " << run.result.drawn.optimization.iterations << " certified iterations, energy "
              << run.result.drawn.optimization.start_energy << " -> " << run.result.drawn.optimization.energy;
  std::cout << "\n"
            << "wrote " << run.obj_path << ", " << run.mtl_path << ", " << run.texture_path << ", "
            << run.picture_path << ", " << run.drawing_picture_path << " (and .svg), "
            << (run.glb_path.empty() ? "" : run.glb_path + ", ")
            << (run.viewer_path.empty() ? "" : run.viewer_path + ", ") << run.certificate_path << "\n";
  if (material_file_stem(name) != name)
    std::cout << "note: the material files are named " << quote_input(material_file_stem(name))
              << " (spaces, control characters and # replaced by _): OBJ readers split mtllib and map_Kd at spaces\n";
  return 0;
}

int run_cut(const std::string& file, const std::string& out, int picture) {
  std::string name;
  double load_ms = 0;
  const ClosedMesh mesh = load_input<ClosedMesh>(file, name, load_ms);
  CutResult r = write_cut_report(mesh, name, out, {}, picture);
  auto line = [](const char* what, const CutLength& c) {
    std::cout << "  " << what << c.edges << " edges, surface length " << c.length << "\n";
  };
  std::cout << "cut of " << mesh.source() << ":\n";
  line("after growing    ", r.cut.after_growing);
  line("after pruning    ", r.cut.after_pruning);
  line("after switching  ", r.cut.after_switching);
  if (r.cut.genus_zero_slit) std::cout << "  genus 0: the paper's two-edge slit\n";
  line("final            ", r.cut.final_cut);
  std::cout << "wrote " << r.cut_obj_path << ", " << r.disc_obj_path << ", " << r.picture_path << ", " << r.json_path
            << "\n";
  return 0;
}

// certify's report in words.
void print_certify(const std::string& file, const UvMap& map, const UvMapVerdict& v) {
  std::size_t discs = 0;
  for (const auto& c : v.charts) discs += c.is_disc;
  std::cout << file << ": " << (v.injective ? "injective" : "NOT injective") << " (exact, " << v.arithmetic
            << ")\n"
            << "  faces " << map.polygon_count() << " (" << v.triangle_uv.size() << " triangles), charts "
            << v.charts.size() << " (" << discs << " discs)\n"
            << "  zero-area triangles " << v.zero_area << ", flipped " << v.flipped;
  if (v.not_simple_polygons) std::cout << ", polygons not simple in uv " << v.not_simple_polygons;
  const char* at_least = v.pairs_capped ? "at least " : "";
  std::cout << "\n  face pairs whose interiors overlap " << at_least << v.overlapping_pairs << " (" << at_least
            << v.overlapping_chart_pairs << " pairs of charts), that only touch " << at_least << v.touching_pairs;
  if (v.touching_pairs)
    std::cout << " (" << v.touching_same_point_pairs
              << " only where corners of one 3D position but distinct v meet: unwelded duplicates)";
  std::cout << "\n";
  if (v.pairs_capped)
    std::cout << "  (the pair search stopped after " << UvMapVerdict::kPairCap
              << " face pairs at fault: the counts are lower bounds, the verdict is not)\n";
  if (v.shared_uv_conflicts) std::cout << "  vt used by more than one v: " << v.shared_uv_conflicts << "\n";
  const std::size_t shown = std::min<std::size_t>(v.chart_overlaps.size(), 10);
  for (std::size_t i = 0; i < shown; ++i) std::cout << "  " << describe_overlap(v, v.chart_overlaps[i]) << "\n";
  if (v.chart_overlaps.size() > shown)
    std::cout << "  ... and " << v.chart_overlaps.size() - shown << " more chart pairs (see --json)\n";
  auto line_of = [&](std::uint32_t p) { return map.polygon_line[p]; };
  if (!v.bad_faces.empty()) {
    std::cout << "  bad faces (0-based, first " << v.bad_faces.size() << "):";
    for (auto f : v.bad_faces) std::cout << " " << f << " (line " << line_of(f) << ")";
    std::cout << "\n";
  }
  if (!v.overlap_witnesses.empty()) {
    std::cout << "  overlapping face pairs (first " << v.overlap_witnesses.size() << "):";
    for (const auto& w : v.overlap_witnesses) std::cout << " " << w[0] << "/" << w[1];
    std::cout << "\n";
  }
  if (!v.touch_witnesses.empty()) {
    std::cout << "  touching face pairs (first " << v.touch_witnesses.size() << "):";
    for (const auto& w : v.touch_witnesses) std::cout << " " << w[0] << "/" << w[1];
    std::cout << "\n";
  }
}

// certify --viewer's page: the layout, its faults listed (each bad face,
// each witness pair), the verdict's counts as the legend.
std::string certify_page(const std::string& file, const UvMap& map, const UvMapVerdict& v) {
  CertifyView view;
  view.title = "certify " + file;
  const char* at_least = v.pairs_capped ? "at least " : "";
  view.legend = {{"verdict", std::string(v.injective ? "injective" : "NOT injective") + " (exact, " + v.arithmetic + ")"},
                 {"faces", std::to_string(map.polygon_count()) + " (" + std::to_string(v.triangle_uv.size()) + " triangles), " +
                               std::to_string(v.charts.size()) + " charts"},
                 {"flipped, zero-area", std::to_string(v.flipped) + ", " + std::to_string(v.zero_area)},
                 {"overlapping face pairs", at_least + std::to_string(v.overlapping_pairs)},
                 {"touching face pairs", at_least + std::to_string(v.touching_pairs)}};
  view.uv = &map.uv;
  view.triangles = &v.triangle_uv;
  view.colours = fault_colours(v, view.fault_triangles);
  std::vector<std::vector<std::uint32_t>> triangles_of(map.polygon_count());
  for (std::size_t t = 0; t < v.triangle_polygon.size(); ++t)
    triangles_of[v.triangle_polygon[t]].push_back(static_cast<std::uint32_t>(t));
  auto face = [&](std::uint32_t p) {
    return "face " + std::to_string(p) + (map.polygon_line[p] > 0 ? " (line " + std::to_string(map.polygon_line[p]) + ")" : "");
  };
  for (std::uint32_t p : v.bad_faces) view.faults.push_back({face(p) + ": a flipped or zero-area triangle, or not simple", triangles_of[p]});
  auto pairs = [&](const std::vector<std::array<std::uint32_t, 2>>& w, const char* what) {
    for (const auto& [a, b] : w) {
      std::vector<std::uint32_t> t = triangles_of[a];
      t.insert(t.end(), triangles_of[b].begin(), triangles_of[b].end());
      view.faults.push_back({face(a) + " and " + face(b) + " " + what, t});
    }
  };
  pairs(v.overlap_witnesses, "overlap");
  pairs(v.touch_witnesses, "touch");
  return viewer_page(view);
}


int run_certify(const std::string& file, const std::string& exact, const std::string& picture, bool json,
                bool quality, const std::string& viewer_dir, std::optional<double> gutter, int texture_size) {
  std::unique_ptr<OutputSet> page_out;
  const std::string page_name = std::filesystem::path(file).stem().string() + ".certify.html";
  if (!viewer_dir.empty()) {
    if (const std::string problem = viewer_library_problem(); !problem.empty()) throw Unsupported(problem);
    OutputSetOptions po = output_options();
    po.inputs = {file};
    if (!exact.empty()) po.inputs.push_back(exact);
    page_out = std::make_unique<OutputSet>(viewer_dir, page_name, std::vector<std::string>{page_name}, po);
  }
  // The picture goes through an output set like every other output: never
  // onto an input (the OBJ, the side file), staged, moved into place whole.
  std::unique_ptr<OutputSet> picture_out;
  if (!picture.empty()) {
    const std::filesystem::path p(picture);
    OutputSetOptions po = output_options();
    po.inputs = {file};
    if (!exact.empty()) po.inputs.push_back(exact);
    const std::string dir = p.has_parent_path() ? p.parent_path().string() : std::string(".");
    picture_out = std::make_unique<OutputSet>(dir, p.filename().string(),
                                              std::vector<std::string>{p.filename().string()}, po);
  }
  UvMap map = read_uv_map(file);
  if (!exact.empty()) read_exact_uv(exact, map);
  UvMapVerdict v = certify_uv_map(map);
  const QualityReport q = quality ? measure_quality(map) : QualityReport{};
  const std::optional<GutterVerdict> atlas =
      gutter ? std::optional<GutterVerdict>(check_gutter(map, v, *gutter, texture_size)) : std::nullopt;
  if (!picture.empty()) {
    std::vector<std::uint32_t> marked;
    auto colour = fault_colours(v, marked);
    if (atlas && !atlas->witnesses.empty()) {
      // The first polygon pairs closer than the gutter, yellow and ringed
      // (faults of the map itself keep their colours).
      std::vector<char> close(map.polygon_count(), 0);
      for (const auto& w : atlas->witnesses) close[w[0]] = close[w[1]] = 1;
      for (std::size_t t = 0; t < v.triangle_uv.size(); ++t)
        if (close[v.triangle_polygon[t]] && !v.face_faults[v.triangle_polygon[t]]) {
          colour[t] = {235, 205, 40};
          marked.push_back(static_cast<std::uint32_t>(t));
        }
    }
    const std::string name = std::filesystem::path(picture).filename().string();
    write_png(picture_out->stage(name), render_uv_layout(map.uv, v.triangle_uv, colour, marked));
    picture_out->commit(name);
  }
  if (page_out) {
    write_text_file(page_out->stage(page_name), certify_page(file, map, v));
    page_out->commit(page_name);
    if (!json) std::cout << "wrote " << page_out->final_path(page_name) << "\n";
  }
  if (json) {
    nlohmann::json j = nlohmann::json::parse(verdict_json(file, map, v));
    if (quality) j["quality"] = nlohmann::json::parse(quality_text(q));
    if (atlas) j["gutter"] = nlohmann::json::parse(gutter_json(*atlas));
    std::cout << j.dump(2) << "\n";
  } else {
    print_certify(file, map, v);
    if (quality) print_quality(q, "polygons split by a fan, in doubles");
    if (atlas) print_gutter(*atlas);
  }
  if (!v.injective) return 10;
  return atlas && !atlas->ok ? 11 : 0;
}

struct PatchArgs {
  int grid = 70, resolution = 0, picture = 500;
  std::string surface = "interpolating", move;
};

// --move I,J,DX,DY,DZ
PatchMove parse_move(const std::string& text) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) parts.push_back(item);
  PatchMove m;
  try {
    if (parts.size() != 5) throw std::invalid_argument("count");
    std::size_t used = 0;
    m.i = std::stoi(parts[0], &used);
    if (used != parts[0].size()) throw std::invalid_argument("i");
    m.j = std::stoi(parts[1], &used);
    if (used != parts[1].size()) throw std::invalid_argument("j");
    for (int k = 0; k < 3; ++k) {
      m.delta[k] = std::stod(parts[2 + k], &used);
      if (used != parts[2 + k].size() || !std::isfinite(m.delta[k])) throw std::invalid_argument("d");
    }
  } catch (const std::exception&) {
    throw Unsupported("--move " + quote_input(text) + " is not I,J,DX,DY,DZ (two integers, three finite numbers)");
  }
  return m;
}

int run_patch(const std::string& file, const std::string& out, const TextureArgs& ta, const PatchArgs& pa) {
  PatchOptions o;
  o.output = output_options();
  o.unfold = unfold_options(ta);
  o.grid = pa.grid;
  o.resolution = pa.resolution;
  o.surface = pa.surface == "bezier"   ? PatchSurface::Bezier
              : pa.surface == "bspline" ? PatchSurface::BSpline
                                        : PatchSurface::Interpolating;
  o.picture_size = pa.picture;
  o.viewer = ta.viewer;
  if (!pa.move.empty()) o.move = parse_move(pa.move);
  std::string name;
  RunContext context{terminal_progress()};
  const ConnectedMesh mesh = load_input(file, name, context.load_ms);
  PatchResult run = patch(mesh, name, out, o, context);
  end_progress(context.progress);
  const PatchReport& r = run.report;
  std::cout << "map: certified bijective (" << run.result.drawing.arithmetic << "), " << run.result.drawing.method
            << ", L2 stretch " << run.result.quality.l2_stretch << "\n"
            << "control net: " << o.grid << " x " << o.grid << " points located exactly in " << run.net.locate_ms
            << " ms (" << run.net.locate.exact_tests << " exact face tests)\n"
            << "patch (" << patch_surface_name(o.surface) << "): Hausdorff over the diagonal " << r.two_sided
            << " (patch to surface " << r.patch_to_surface << ", surface to patch " << r.surface_to_patch << ")\n"
            << "spread: neighbour distances " << r.spacing_min << " .. " << r.spacing_median << " .. " << r.spacing_max
            << " of the diagonal; " << 100 * r.far_area_share << "% of the area farther than two spacings; gap along the cut "
            << r.cut_gap << "\n"
            << "target: " << target_text(r) << "\n"
            << "wrote " << run.net_path << ", " << run.patch_path << (run.moved_path.empty() ? "" : ", " + run.moved_path)
            << ", " << run.picture_path << (run.viewer_path.empty() ? "" : ", " + run.viewer_path) << ", "
            << run.json_path << "\n";
  return 0;
}

struct MorphArgs {
  int frames = 10, picture = 240, threads = 2, composed_iterations = ComposedOptions{}.iterations;
  std::size_t max_overlay_bits = MorphOptions{}.max_overlay_bits;
  double max_refinement_growth = MorphOptions{}.max_refinement_growth;
  std::string normals = "frames", landmarks, align = "auto", seams = "consistent";
  bool fit_b = false;  // --fit-b: --align box
};

int run_morph(const std::string& file_a, const std::string& file_b, const std::string& out, const TextureArgs& ta,
              const MorphArgs& ma) {
  MorphOptions o;
  o.output = output_options();
  const bool fit_b = ma.fit_b || ma.align == "box";
  o.align = fit_b ? Alignment::Box
            : ma.align == "landmarks" ? Alignment::Landmarks
            : ma.align == "none"      ? Alignment::None
                                      : Alignment::Auto;
  o.seams = ma.seams == "independent" ? SeamMode::Independent : SeamMode::Consistent;
  if (!ma.landmarks.empty()) o.landmarks = read_landmarks(ma.landmarks);
  const int frames = ma.frames, picture = ma.picture;
  const std::string& normals = ma.normals;
  o.threads = ma.threads;
  o.composed.iterations = ma.composed_iterations;
  o.max_overlay_bits = ma.max_overlay_bits;
  o.max_refinement_growth = ma.max_refinement_growth;
  o.unfold = unfold_options(ta);
  o.frames = frames;
  o.normals = normals == "linear" ? NormalInterpolation::Linear : NormalInterpolation::Frames;
  o.picture_size = picture;
  o.viewer = ta.viewer;
  std::string name_a, name_b;
  double ms = 0;
  const ConnectedMesh a = load_input(file_a, name_a, ms);
  const ConnectedMesh b = load_input(file_b, name_b, ms);
  const Progress progress = terminal_progress();
  MorphResult run = morph(a, b, name_a + "-" + name_b, out, o, progress);
  end_progress(progress);
  std::cout << "maps: both certified bijective (" << run.a.drawing.arithmetic << ", " << run.b.drawing.arithmetic
            << ")\n"
            << "overlay: " << run.overlay.faces.size() << " faces, " << run.overlay.uv.size() << " points, "
            << run.overlay.crossings << " crossings (exact, at most " << run.overlay.max_weight_bits
            << " bits per crossing parameter) in " << run.overlay.ms << " ms\n"
            << "common refinement: " << run.refinement.triangles.size() << " triangles, one connectivity for A and B\n"
            << "wrote " << o.frames << " frames (" << run.frame_paths.front() << " .. " << run.frame_paths.back()
            << "), " << run.strip_path << ", " << run.correspondence_path << " (verified: "
            << run.correspondence.claims.size() << " claims hold), "
            << (run.viewer_path.empty() ? "" : run.viewer_path + ", ") << run.json_path << "\n";
  if (run.seamless)
    std::cout << "seams: seamless (consistent cuts through " << run.landmarks.size()
              << (run.automatic_landmarks ? " automatic" : "") << " landmarks; every frame closed, "
              << run.open_edges << " open edges)\n";
  else
    std::cout << "seams: seamed (" << (o.seams == SeamMode::Independent ? std::string("--seams independent") : run.seamed_because)
              << "; " << run.open_edges << " open edges per frame)\n";
  std::cout << "landmarks: " << run.landmarks.size() << " pairs, error " << run.landmark_error
            << " of B's diagonal; alignment: " << alignment_name(run.aligned_by);
  if (run.aligned_by == Alignment::Landmarks)
    std::cout << " (landmark rms " << run.alignment.rms_before << " -> " << run.alignment.rms_after << ")";
  std::cout << "\ncomposed map A -> B: L2 stretch " << run.composed_l2 << ", symmetric Dirichlet "
            << run.composed_dirichlet;
  if (const ComposedOptimization& c = run.composed_optimization; c.ran)
  {
    if (c.kept)
      std::cout << " (B's drawing optimized against A's metric: " << c.iterations
                << " certified Newton steps, sampled energy " << c.start_energy << " -> " << c.energy << ")";
    else
      std::cout << " (B's drawing kept as drawn: optimizing against A's metric did not lower it)";
  }
  std::cout << "\n";
  if (run.middle_self_intersections >= 0)
    std::cout << "middle frame: " << (run.self_intersections_capped ? "at least " : "") << run.middle_self_intersections
              << " self-intersecting face pairs (information: the objects' poses, not the correspondence)\n";
  if (!fit_b && run.aligned_by == Alignment::None) {
    // Objects of very different sizes morph mostly in size: say so.
    const double da = run.diagonal_a, db = run.diagonal_b;
    const double ratio = std::max(da, db) / std::max(std::min(da, db), 1e-300);
    if (ratio > 10)
      std::cerr << "cutfold: note: the bounding boxes of " << name_a << " and " << name_b << " differ " << std::setprecision(3)
                << ratio << "x in size, so the frames mostly " << (da > db ? "shrink" : "grow")
                << "; --fit-b scales " << name_b << " onto " << name_a << "'s box\n";
  }
  return 0;
}

int run_verify_correspondence(const std::string& file_a, const std::string& file_b, const std::string& file,
                              bool json, bool areas) {
  std::string name_a, name_b;
  double ms = 0;
  const ConnectedMesh a = load_input(file_a, name_a, ms);
  const ConnectedMesh b = load_input(file_b, name_b, ms);
  const Correspondence c = read_correspondence(file);
  const CorrespondenceVerdict v = verify_correspondence(a, b, c, areas);
  if (json) {
    nlohmann::json claims = nlohmann::json::object();
    for (const auto& [what, held] : v.claims) claims[what] = held;
    std::cout << nlohmann::json{{"holds", v.holds}, {"problem", v.problem}, {"claims", claims}, {"derived", v.derived},
                                {"vertices", v.vertices}, {"triangles", v.triangles}, {"ms", v.ms}}
                     .dump(2)
              << "\n";
  } else {
    for (std::size_t i = 0; i < v.claims.size(); ++i) {
      const bool derived = std::find(v.derived.begin(), v.derived.end(), v.claims[i].first) != v.derived.end();
      std::cout << (v.claims[i].second ? "holds: " : "FAILS: ") << v.claims[i].first
                << (derived ? " (follows from the claims above; --areas sums them)" : "") << " (" << v.claim_ms[i]
                << " ms)\n";
    }
    std::cout << (v.holds ? "the correspondence holds: " : "the correspondence does not hold: ") << v.vertices
              << " vertices, " << v.triangles << " triangles, checked exactly in " << v.ms << " ms\n";
    if (!v.holds) std::cout << v.problem << "\n";
  }
  return v.holds ? 0 : exit_code(ErrorKind::NotCertified);
}

// Everything the command line sets, and the subcommand it names.
struct CommandLine {
  std::string file, file_b, out = "out", corr_file, exact, uv_picture;
  TextureArgs ta;
  PatchArgs pa;
  MorphArgs ma;
  cli::BatchArgs ba;
  std::string shard = "1/1", batch_args;
  bool json = false, areas = false, certify_quality = false;
  std::optional<double> gutter;  // certify --gutter (texels)
  int texture_size = 1024;       // certify --texture-size
  bool parse_only = false;  // hidden: parse the options, do nothing (batch's check of --args)
  int picture = 600;
  CLI::App *info = nullptr, *tex = nullptr, *cut = nullptr, *pat = nullptr, *mor = nullptr, *ver = nullptr,
           *cert = nullptr, *bat = nullptr;
};

void add_info(CLI::App& app, CommandLine& c) {
  c.info = app.add_subcommand("info", "V, E, F, Euler characteristic, genus, components, boundary loops");
  c.info->add_option("FILE", c.file, "mesh file (.off .obj .ply .stl)")->required();
  c.info->add_flag("--json", c.json, "print JSON");
}

void add_texture(CLI::App& app, CommandLine& c) {
  c.tex = app.add_subcommand("texture", "certified texture map: OBJ + MTL + image + certificate + picture");
  c.tex->add_option("FILE", c.file, "connected mesh file (closed or with boundary); omitted: the built-in two-holed torus");
  c.tex->add_option("--out", c.out, "output folder (created)")->capture_default_str();
  c.tex->add_option("--image", c.ta.image, "PNG texture; default: a checkerboard with a colour gradient");
  c.tex->add_option("--boundary", c.ta.boundary, "boundary shape")->check(CLI::IsMember(names_of(boundary_shape_names())))->capture_default_str();
  c.tex->add_option("--chords", c.ta.chords,
                  "corners: the square's corners chosen so that no chord (an interior edge joining two boundary "
                  "points) lies along a side, so none is split and the map sits on the input mesh, where such "
                  "corners exist; split: every chord split at its midpoint (the paper's Figure 7)")
      ->check(CLI::IsMember({"corners", "split"}))->capture_default_str();
  c.tex->add_option("--cut", c.ta.cut, "short-loops (augmented, default) or paper (section 2.1)")
      ->check(CLI::IsMember(names_of(cut_method_names())))->capture_default_str();
  c.tex->add_option("--drawing", c.ta.drawing,
                  "optimized (default: certified low-distortion), tutte (default when --weights is given), chiba (section 2.2's "
                  "convex drawing of Chiba, Yamanouchi and Nishizeki, exact), relax (section 2.2's springs, stiffness "
                  "proportional to 3D length, relaxed from --relax-start), or fpp "
                  "(de Fraysseix-Pach-Pollack on the integer lattice: the disc's own boundary inside the square), or schnyder "
                  "(Schnyder's face-counting drawing on the integer lattice), or weighted-schnyder (the same with faces "
                  "weighted by 3D area, so drawn area follows surface area), or btt (Battista-Tamassia-Tollis: a visibility "
                  "representation's polyline drawing on the lattice, its bends made vertices of the refined disc)")
      ->check(CLI::IsMember(drawing_method_names()));
  c.tex->add_flag("--quality", c.ta.quality, "print the full quality report (also in the certificate's \"quality\")");
  c.tex->add_option("--relax-start", c.ta.relax_start, "relax: the first guess, chiba (the paper's) or tutte (uniform)")
      ->check(CLI::IsMember(names_of(relax_start_names())))->capture_default_str();
  c.tex->add_option("--weights", c.ta.weights,
                  "Tutte weights (tutte: default uniform, the paper's; optimized: the start, default stretch-once: mean value "
                  "weights reweighted once by stretch; stretch: up to six rounds)")
      ->check(CLI::IsMember(names_of(tutte_weights_names())));
  c.tex->add_option("--max-iterations", c.ta.optimizer_iterations,
                  "optimized: the most certified optimizer iterations (default " +
                      std::to_string(OptimizeOptions{}.max_iterations) + ")")
      ->check(CLI::Range(0, 100000));
  c.tex->add_option("--multilevel", c.ta.multilevel,
                  "optimized: discs of at least this many faces whose Tutte start is far from the optimum (energy above " +
                      std::to_string(static_cast<int>(MultilevelOptions{}.from_energy)) +
                      ") start the optimizer from a proxy of about " +
                      std::to_string(MultilevelOptions{}.proxy_vertices) + " interior vertices (at most " +
                      std::to_string(static_cast<int>(100 * MultilevelOptions{}.proxy_share)) +
                      "% of the disc's), drawn, optimized and carried back (0: never; default " +
                      std::to_string(MultilevelOptions{}.from_faces) + ")")
      ->check(CLI::Range(0LL, 1000000000LL));
  c.tex->add_option("--augment", c.ta.augment,
                  "short-loops: the most paths added from the vertex of worst stretch to the cut (0: the loops alone; "
                  "default " + std::to_string(AugmentOptions{}.max_paths) + ")")
      ->check(CLI::Range(0, 1000));
  c.tex->add_option("--threads", c.ta.threads,
                  "2: a second thread searches each augmentation round's paths to its cut and prepares the optimizer's system while its start is drawn (the same map as 1)")
      ->check(CLI::Range(1, 2))
      ->capture_default_str();
  c.tex->add_option("--picture-size", c.ta.picture, "pixels per view in NAME.png")->check(CLI::Range(64, 4096))->capture_default_str();
  c.tex->add_flag("--viewer", c.ta.viewer, "also write NAME.html: the textured model and its uv layout in a browser page");
  c.tex->add_option("--charts", c.ta.charts,
                  "auto or N: an atlas of discs instead of one, each drawn with a free boundary and packed into the "
                  "square with a gutter, certified exactly (auto: split until every chart's L2 stretch is at most "
                  "--max-stretch; N: at most N charts, unless the surface's discs need more)")
      ->check([](const std::string& v) {
        if (v == "auto") return std::string();
        try {
          std::size_t used = 0;
          const long n = std::stol(v, &used);
          if (used == v.size() && n >= 1 && n <= 100000) return std::string();
        } catch (const std::exception&) {
        }
        return std::string("--charts: auto or a count from 1 to 100000, not '") + v + "'";
      });
  c.tex->add_option("--max-stretch", c.ta.max_stretch, "--charts auto: each chart's L2 stretch target")
      ->check(CLI::Range(1.0, 100.0))->capture_default_str();
  c.tex->add_option("--gutter", c.ta.gutter, "--charts: texels kept between any two charts, at --texture-size (0: charts may touch)")
      ->check(CLI::Range(0.0, 256.0))->capture_default_str();
  c.tex->add_option("--texture-size", c.ta.texture_size, "--charts: the texture's size in pixels, for --gutter")
      ->check(CLI::Range(8, 65536))->capture_default_str();
  c.tex->add_option("--projection", c.ta.projection,
                  "a baseline of the paper's Figure 1 instead of cutfold's map: planar, sphere or cube (Bier and "
                  "Sloan's two-part mappings); written with its exact verdict, generally not injective")
      ->check(CLI::IsMember(names_of(projection_names())));
}

void add_cut(CLI::App& app, CommandLine& c) {
  c.cut = app.add_subcommand("cut", "the cut of §2.1: OBJ polylines, the opened disc, a picture, lengths");
  c.cut->add_option("FILE", c.file, "closed mesh file; omitted: the built-in two-holed torus");
  c.cut->add_option("--out", c.out, "output folder (created)")->capture_default_str();
  c.cut->add_option("--picture-size", c.picture, "pixels per view in NAME.cut.png")->check(CLI::Range(64, 4096))->capture_default_str();
}

void add_patch(CLI::App& app, CommandLine& c) {
  c.pat = app.add_subcommand("patch", "section 4: an N x N control net through the certified map, a patch surface, "
                                          "its distance to the object, a picture");
  c.pat->add_option("FILE", c.file, "connected mesh file; omitted: the built-in two-holed torus");
  c.pat->add_option("--out", c.out, "output folder (created)")->capture_default_str();
  c.pat->add_option("--grid", c.pa.grid, "control points per side")->check(CLI::Range(4, 4096))->capture_default_str();
  c.pat->add_option("--surface", c.pa.surface,
                  "interpolating (bicubic B-spline through every net point), bspline (bicubic, the net as its control "
                  "points) or bezier (one patch of degree N-1)")
      ->check(CLI::IsMember({"interpolating", "bspline", "bezier"}))->capture_default_str();
  c.pat->add_option("--resolution", c.pa.resolution, "tessellation samples per side (default 3 (N-1) + 1)")
      ->check(CLI::Range(2, 4096));
  c.pat->add_option("--move", c.pa.move, "I,J,DX,DY,DZ: also write the patch with control point (I, J) displaced");
  c.pat->add_option("--boundary", c.ta.boundary, "boundary shape")->check(CLI::IsMember(names_of(boundary_shape_names())))->capture_default_str();
  c.pat->add_option("--cut", c.ta.cut, "short-loops (default) or paper")->check(CLI::IsMember(names_of(cut_method_names())))
      ->capture_default_str();
  c.pat->add_option("--drawing", c.ta.drawing, "as for texture")->check(CLI::IsMember(drawing_method_names()));
  c.pat->add_option("--relax-start", c.ta.relax_start, "as for texture")->check(CLI::IsMember(names_of(relax_start_names())));
  c.pat->add_option("--weights", c.ta.weights, "as for texture")
      ->check(CLI::IsMember(names_of(tutte_weights_names())));
  c.pat->add_option("--picture-size", c.pa.picture, "pixels per view in NAME.patch.png")->check(CLI::Range(64, 4096))
      ->capture_default_str();
  c.pat->add_flag("--viewer", c.ta.viewer, "also write NAME.patch.html: the object, the control net and the patch in a browser page");
}

void add_morph(CLI::App& app, CommandLine& c) {
  c.mor = app.add_subcommand("morph", "section 5: the exact overlay of two maps, the common refinement, frames");
  c.mor->add_option("A", c.file, "first connected mesh file")->required();
  c.mor->add_option("B", c.file_b, "second connected mesh file")->required();
  c.mor->add_option("--out", c.out, "output folder (created)")->capture_default_str();
  c.mor->add_option("--frames", c.ma.frames, "frames, A first and B last")->check(CLI::Range(2, 200))->capture_default_str();
  c.mor->add_option("--landmarks", c.ma.landmarks,
                  "PAIRS.txt: one 'IA IB' per line (0-based vertex indices of A's and B's files; # comments): the "
                  "correspondence sends each onto its partner (at least 2; none: an automatic set)");
  c.mor->add_option("--seams", c.ma.seams,
                  "consistent: cuts through the landmarks glued alike on both, a seamless map and closed frames "
                  "(closed genus-0 surfaces; others fall back, and the report says why); independent: section 5's "
                  "own cuts")
      ->check(CLI::IsMember({"consistent", "independent"}))->capture_default_str();
  c.mor->add_option("--align", c.ma.align,
                  "what moves B before interpolating: landmarks (the best similarity onto A's landmarks, Umeyama), box "
                  "(bounding box onto A's), none; auto: landmarks when there are any")
      ->check(CLI::IsMember({"auto", "landmarks", "box", "none"}))->capture_default_str();
  c.mor->add_option("--composed-iterations", c.ma.composed_iterations,
                  "seamless morphs: Newton steps at most of B's drawing against A's metric, lowering the composed "
                  "map's distortion (every kept iterate certified); 0: off")
      ->check(CLI::Range(0, 1000))->capture_default_str();
  c.mor->add_option("--max-refinement-growth", c.ma.max_refinement_growth,
                  "refuse (before the overlay; error unsupported, exit 7) a common refinement estimated above this many times the two "
                  "maps' faces plus 100000 triangles: every frame has its size; 0: no bound")
      ->check(CLI::Range(0.0, 1e9))->capture_default_str();
  c.mor->add_option("--max-overlay-bits", c.ma.max_overlay_bits,
                  "refuse (before the overlay) a map that holds only in big floats of more bits; 0: no bound")
      ->capture_default_str();
  c.mor->add_option("--normals", c.ma.normals, "frames (section 5.2: in local bases) or linear")
      ->check(CLI::IsMember({"frames", "linear"}))->capture_default_str();
  c.mor->add_option("--cut", c.ta.cut, "short-loops (default) or paper")->check(CLI::IsMember(names_of(cut_method_names())))
      ->capture_default_str();
  c.mor->add_option("--drawing", c.ta.drawing, "as for texture")->check(CLI::IsMember(drawing_method_names()));
  c.mor->add_option("--relax-start", c.ta.relax_start, "as for texture")->check(CLI::IsMember(names_of(relax_start_names())));
  c.mor->add_option("--weights", c.ta.weights, "as for texture")
      ->check(CLI::IsMember(names_of(tutte_weights_names())));
  c.mor->add_flag("--fit-b", c.ma.fit_b, "the same as --align box");
  c.mor->add_option("--threads", c.ma.threads,
                  "2: both maps at once, the check beside the frames and pictures (faster, more peak memory); 1: in turn")
      ->check(CLI::Range(1, 2))->capture_default_str();
  c.mor->add_option("--picture-size", c.ma.picture, "pixels per frame in NAME.frames.png")->check(CLI::Range(64, 4096))
      ->capture_default_str();
  c.mor->add_flag("--viewer", c.ta.viewer, "also write NAME.html: a slider from A to B, both normal modes, the landmarks");
}

void add_verify_correspondence(CLI::App& app, CommandLine& c) {
  c.ver = app.add_subcommand("verify-correspondence",
                                 "re-check a morph's correspondence file against both meshes (exit 0 iff it holds)");
  c.ver->add_option("A", c.file, "first mesh file, as given to morph")->required();
  c.ver->add_option("B", c.file_b, "second mesh file, as given to morph")->required();
  c.ver->add_option("FILE", c.corr_file, "the correspondence file (cutfold-correspondence 1)")->required();
  c.ver->add_flag("--json", c.json, "print JSON");
  c.ver->add_flag("--areas", c.areas, "also sum every triangle's area exactly (implied by the other claims)");
}

void add_certify(CLI::App& app, CommandLine& c) {
  c.cert = app.add_subcommand("certify", "exact injectivity verdict on any mesh with uv (exit 0 iff injective)");
  c.cert->add_option("FILE", c.file, "OBJ with vt and f v/vt")->required();
  c.cert->add_option("--exact", c.exact, "exact side file (cutfold exact-uv 1)");
  c.cert->add_option("--picture", c.uv_picture, "write the uv layout with the faces at fault marked to this PNG");
  c.cert->add_flag("--viewer", c.ta.viewer, "also write NAME.certify.html in --out: the uv layout, every fault marked and listed");
  c.cert->add_option("--out", c.out, "the folder of --viewer's page (created)")->capture_default_str();
  c.cert->add_flag("--json", c.json, "print JSON");
  c.cert->add_flag("--quality", c.certify_quality,
                 "also measure the map's distortion (L2 stretch, area and angle distortion, starved faces; in doubles, "
                 "polygons split by a fan)");
  auto* gutter = c.cert->add_option("--gutter", c.gutter,
                                    "also judge the charts as an atlas: no two charts closer than this many texels "
                                    "(0: touching allowed, overlapping not); exact; exit 11 when not held")
                     ->check(CLI::NonNegativeNumber);
  c.cert->add_option("--texture-size", c.texture_size, "the texture's size in pixels, for --gutter")
      ->check(CLI::Range(1, 1 << 30))
      ->needs(gutter)
      ->capture_default_str();
}

void add_batch(CLI::App& app, CommandLine& c) {
  c.bat = app.add_subcommand("batch", "run texture, certify or info over every file of a list, N at a time, "
                                          "one JSON line per input in DIR/results.jsonl (resumable, shardable)");
  cli::BatchArgs ba;
  std::string shard = "1/1", batch_args;
  c.bat->add_option("LIST", c.ba.list, "a text file, one input path a line (# comments and blank lines skipped)")->required();
  c.bat->add_option("--out", c.ba.out, "output folder: results.jsonl and runs/INDEX-NAME/ per input")->required();
  c.bat->add_option("--jobs", c.ba.jobs, "inputs run at a time")->check(CLI::Range(1, 256))->capture_default_str();
  c.bat->add_option("--shard", c.shard, "K/N: inputs K, K+N, K+2N, ... of the list (1 <= K <= N), for job arrays")
      ->capture_default_str();
  c.bat->add_option("--command", c.ba.command, "what runs on each input")
      ->check(CLI::IsMember({"texture", "certify", "info"}))->capture_default_str();
  c.bat->add_option("--args", c.batch_args, "options passed to each run, as one string (e.g. \"--drawing tutte\")");
  c.bat->add_option("--timeout", c.ba.timeout, "seconds per input (0: none); a run past it is killed and recorded as timeout")
      ->check(CLI::Range(0.0, 1e7))->capture_default_str();
  for (CLI::App* sub : {c.tex, c.cert, c.info})
    sub->add_flag("--parse-only", c.parse_only, "parse the options and exit")->group("");
}

// The subcommand named, run; a batch's shard and arguments checked first.
int dispatch(const CLI::App& app, CommandLine& c) {
  if (*c.bat) {
    if (!cli::parse_shard(c.shard, c.ba.shard, c.ba.shards)) {
      std::cerr << "cutfold: error (usage): batch: --shard " << cutfold::quote_input(c.shard)
                << " is not K/N with whole numbers 1 <= K <= N; see cutfold batch --help\n";
      return 2;
    }
    std::istringstream words(c.batch_args);
    for (std::string w; words >> w;) c.ba.args.push_back(w);
    c.ba.self = std::filesystem::read_symlink("/proc/self/exe").string();
    return cli::run_batch(c.ba);
  }
  if (app.get_subcommands().empty()) {  // a bare `cutfold`: what it can do
    std::cout << app.help();
    return 0;
  }
  if (c.parse_only) return 0;  // batch checks its --args with it
  if (*c.info) return run_info(c.file, c.json);
  if (*c.cut) return run_cut(c.file, c.out, c.picture);
  if (*c.cert)
    return run_certify(c.file, c.exact, c.uv_picture, c.json, c.certify_quality, c.ta.viewer ? c.out : "",
                       c.gutter, c.texture_size);
  if (*c.pat) return run_patch(c.file, c.out, c.ta, c.pa);
  if (*c.ver) return run_verify_correspondence(c.file, c.file_b, c.corr_file, c.json, c.areas);
  if (*c.mor) return run_morph(c.file, c.file_b, c.out, c.ta, c.ma);
  return run_texture(c.file, c.out, c.ta);
}

}  // namespace

#ifdef __GLIBC__
// Transparent huge pages for every block malloc takes from the system
// (glibc's tunable glibc.malloc.hugetlb=1: madvise(MADV_HUGEPAGE) on the
// heap and on mmap'd blocks). A map of a million faces touches gigabytes of
// fresh pages (the Tutte LU alone is 0.7 GB at 600k unknowns), and a page
// fault per 4 KB page was a fifth of `texture`'s time on bunny00.off
// subdivided twice: 45.6 s against 59.2 s (docs/decisions.md, "Memory
// and pages"). glibc reads its tunables when a process starts, so the command
// starts itself again once with the tunable added; a GLIBC_TUNABLES that
// already names glibc.malloc.hugetlb (=0 to turn this off) is left alone,
// and where the new start fails the command goes on as it is.
void start_again_with_huge_pages(char** argv) {
  const char* tunables = std::getenv("GLIBC_TUNABLES");
  if (tunables && std::strstr(tunables, "glibc.malloc.hugetlb")) return;
  const std::string value = tunables && *tunables ? std::string(tunables) + ":glibc.malloc.hugetlb=1"
                                                  : std::string("glibc.malloc.hugetlb=1");
  // The executable's own path, not /proc/self/exe: the kernel names the
  // process after the file started (ps, top and pkill see "cutfold").
  char self[4096];
  const ssize_t length = readlink("/proc/self/exe", self, sizeof self - 1);
  if (length <= 0) return;
  self[length] = '\0';
  if (setenv("GLIBC_TUNABLES", value.c_str(), 1) != 0) return;
  execv(self, argv);
}
#endif

int main(int argc, char** argv) {
#ifdef __GLIBC__
  start_again_with_huge_pages(argv);
  // Freed blocks up to 32 MB stay in the heap for the next allocation rather
  // than going back to the system: the stages allocate and free tables of
  // many megabytes in turn (the cut's augmentation draws a disc per round),
  // and each page handed back and touched again costs a page fault. The
  // same peak memory; a morph of two 50k-face objects 0.8x the time
  // (docs/decisions.md). A process owns its allocator, so the command
  // sets this, not the library.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  CLI::App app{"cutfold: certified bijective maps of surfaces (closed or with boundary) onto the unit square"};
  app.require_subcommand(0, 1);  // none: the help, listing the subcommands
  app.set_version_flag("--version", std::string("cutfold ") + cutfold::version());
  CommandLine c;
  add_info(app, c);
  add_texture(app, c);
  add_cut(app, c);
  add_patch(app, c);
  add_morph(app, c);
  add_verify_correspondence(app, c);
  add_certify(app, c);
  add_batch(app, c);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line, as every error (docs/exit-codes.md): a usage error, code 2.
    std::string what = e.what();
    for (char& ch : what)
      if (ch == '\n' || ch == '\r') ch = ' ';
    std::cerr << "cutfold: error (usage): " << cutfold::quote_input(what, 300) << "; see cutfold --help\n";
    return 2;
  }
  try {
    return dispatch(app, c);
  } catch (const cli::UsageError& e) {
    std::cerr << "cutfold: error (usage): " << e.what() << "\n";
    return 2;
  } catch (const cutfold::Error& e) {
    std::cerr << "cutfold: error (" << cutfold::kind_name(e.kind()) << "): " << e.what() << "\n";
    return cutfold::exit_code(e.kind());
  } catch (const std::bad_alloc&) {
    std::cerr << "cutfold: error (out-of-memory): the input is too large for this machine\n";
    return 9;
  } catch (const std::exception& e) {
    std::cerr << "cutfold: error (internal): " << e.what() << "\n";
    return 70;
  }
}
