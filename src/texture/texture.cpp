#include "cutfold/texture/texture.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <cmath>
#include <sstream>

#include "cutfold/certify/verdict_report.hpp"
#include "cutfold/error.hpp"
#include "cutfold/exact/dyadic.hpp"
#include "cutfold/io/output_set.hpp"
#include "cutfold/io/write_gltf.hpp"
#include "cutfold/io/viewer.hpp"
#include "cutfold/io/write_texture.hpp"
#include "cutfold/io/cut_json.hpp"
#include "cutfold/render/image.hpp"
#include "cutfold/quality/quality.hpp"
#include "cutfold/render/render.hpp"
#include "cutfold/topology/topology.hpp"

namespace cutfold {
namespace {

// JSON has no infinity: an infinite measure is written as null.
nlohmann::json json_number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

nlohmann::json quality_json(const QualityReport& q) {
  return {{"l2_stretch", json_number(q.l2_stretch)},
          {"linf_stretch", json_number(q.linf_stretch)},
          {"area_distortion", json_number(q.area_distortion)},
          {"area_ratio_min", q.area_ratio_min},
          {"area_ratio_max", q.area_ratio_max},
          {"angle_distortion_mean", json_number(q.angle_distortion_mean)},
          {"angle_distortion_max", json_number(q.angle_distortion_max)},
          {"min_area_over_mean", q.min_area_over_mean},
          {"starved_faces", q.starved_faces},
          {"starved_share", q.starved_share},
          {"faces_below_texel", q.faces_below_texel},
          {"texel_size", q.texel_size},
          {"degenerate_faces", q.degenerate_faces},
          {"l2_floor", q.l2_floor > 0 ? nlohmann::json(q.l2_floor) : nlohmann::json(nullptr)},
          {"definitions", "Sander et al. 2001 stretch with uv scaled to the surface area (1 = isometric); area ratio = "
                          "a face's share of the uv area over its share of the surface area; starved: ratio < 1/100; "
                          "angle distortion: ratio of singular values; l2_floor: the lowest L2 stretch any drawing of this disc onto "
                          "the same boundary shape can have (its boundary edges share the perimeter; proofs/l2_floor.md)"}};
}

// The verdict and how it was reached: the exact certificate, the precision
// ladder, the OBJ's doubles, the boundary.
void add_verdict(nlohmann::json& j, const UnfoldResult& r, const std::string& exact_uv_name) {
  const Certificate& c = r.certificate;
  j["bijective"] = c.bijective;
  j["arithmetic"] = c.arithmetic;
  j["bits"] = r.drawing.bits;
  nlohmann::json ladder = nlohmann::json::array();
  for (const auto& l : r.drawn.ladder)
    ladder.push_back({{"arithmetic", l.arithmetic}, {"bits", l.bits}, {"iterations", l.iterations},
                      {"bijective", l.bijective}, {"flipped", l.flipped}, {"zero_area", l.zero_area},
                      {"ms", l.ms}});
  j["ladder"] = ladder;
  const bool big = !r.drawing.exact_uv.empty();
  j["obj_doubles_bijective"] = r.double_certificate.bijective;
  j["obj_doubles"] = {{"flipped", r.double_certificate.flipped}, {"zero_area", r.double_certificate.zero_area}};
  j["exact_uv_file"] = big ? nlohmann::json(exact_uv_name) : nlohmann::json(nullptr);
  j["predicate"] = c.predicate;
  j["faces_checked"] = c.faces_checked;
  j["positive"] = c.positive;
  j["zero_area"] = c.zero_area;
  j["flipped"] = c.flipped;
  j["bad_faces"] = c.bad_faces;
  j["boundary"] = {{"vertices", c.boundary_vertices},
                   {"simple", c.boundary_simple},
                   {"counter_clockwise", c.boundary_ccw},
                   {"problem", c.boundary_problem},
                   {"shape", shape_name(r.placement.shape)}};
  if (r.placement.shape == BoundaryShape::Square)
    j["boundary"]["corners"] = {r.placement.corners[0], r.placement.corners[1], r.placement.corners[2],
                                r.placement.corners[3]};
}

// The quality report, the float32 verdict and the lattice grid.
void add_quality(nlohmann::json& j, const UnfoldResult& r) {
  const Certificate& c = r.certificate;
  j["float32_bijective"] = r.float32_bijective;
  j["float32_written"] = r.float32_written;
  j["boundary_on_placement"] = c.boundary_on_placement;
  j["quality"] = quality_json(r.quality);
  j["quality"]["faces_below_texel_share"] =
      r.quality.faces ? static_cast<double>(r.quality.faces_below_texel) / static_cast<double>(r.quality.faces) : 0.0;
  j["quality"]["lattice_grid"] = r.drawn.lattice.grid_width > 0 ? nlohmann::json{r.drawn.lattice.grid_width, r.drawn.lattice.grid_height}
                                 : r.drawn.btt.grid_width > 0   ? nlohmann::json{r.drawn.btt.grid_width, r.drawn.btt.grid_height}
                                                          : nlohmann::json(nullptr);
}

// The seam and the cut: its method, lengths, the augmentation's rounds.
void add_cut(nlohmann::json& j, const UnfoldResult& r, double sqrt_area) {
  j["seam"] = {{"edges", r.cut.final_cut.edges}, {"length_over_sqrt_area", r.cut.final_cut.length / sqrt_area}};
  nlohmann::json aug = nlohmann::json::array();
  for (const auto& a : r.augmentation)
    aug.push_back({{"from_vertex", a.from_vertex}, {"seam_edges", a.seam_edges},
                   {"seam_length_over_sqrt_area", a.seam_length / sqrt_area}, {"tutte_l2_stretch", json_number(a.l2_stretch)},
                   {"degenerate_faces", a.degenerate_faces}, {"starved_faces", a.starved_faces}, {"kept", a.kept}});
  j["cut"] = {{"method", cut_method_name(r.cut.method)},
              {"edges", r.cut.final_cut.edges},
              {"length", r.cut.final_cut.length},
              {"length_over_sqrt_area", r.cut.final_cut.length / sqrt_area},
              {"surface_boundary_edges", r.cut.surface_boundary.edges},
              {"augmented_paths", r.cut.augmented_paths},
              {"augmentation", aug},
              {"junction_ears", {{"corners_needed_before", r.ear_repair.corners_before},
                                 {"corners_needed_after", r.ear_repair.corners_after},
                                 {"junctions_moved", r.ear_repair.moved},
                                 {"cuts_tried", r.ear_repair.tried},
                                 {"ears_before", r.ear_repair.ears_before},
                                 {"ears_after", r.ear_repair.ears_after},
                                 {"surface_ears", r.ear_repair.surface_ears},
                                 {"local_moves_judged", r.ear_repair.judged},
                                 {"side_imbalance", json_number(r.ear_repair.side_imbalance)},
                                 {"seam_growth", json_number(r.ear_repair.seam_growth)},
                                 {"weighed_against_split", r.ear_repair.compared},
                                 {"l2_on_input_mesh", r.ear_repair.compared ? json_number(r.ear_repair.l2_on_mesh) : nullptr},
                                 {"l2_split", r.ear_repair.compared ? json_number(r.ear_repair.l2_split) : nullptr},
                                 {"repaired", r.ear_repair.repaired}}},
              {"after_growing", cut_length_json(r.cut.after_growing)},
              {"after_pruning", cut_length_json(r.cut.after_pruning)},
              {"after_switching", cut_length_json(r.cut.after_switching)},
              {"pruned_edges", r.cut.pruned_edges},
              {"switched_faces", r.cut.switched_faces},
              {"genus_zero_slit", r.cut.genus_zero_slit},
              {"loops", r.cut.tree_cotree.edges == 0  // set only where both systems of loops were compared
                            ? nlohmann::json(nullptr)
                            : nlohmann::json{{"kept", r.cut.loops_from_face_growing ? "face growing (section 2.1)" : "tree-cotree"},
                                             {"tree_cotree_over_sqrt_area", r.cut.tree_cotree.length / sqrt_area},
                                             {"face_growing_over_sqrt_area", r.cut.face_growing.length / sqrt_area}}}};
}

// The chords, and whether the map sits on the input mesh.
void add_chords(nlohmann::json& j, const UnfoldResult& r) {
  j["chords_split"] = r.chords_split;
  // Whether the map sits on the input mesh itself: no chord split (no new
  // surface point), the disc's faces the input's triangles.
  j["chords"] = {{"found", r.chords},
                 {"split", r.chords_split},
                 {"why_split", r.chords_split > 0 ? nlohmann::json(r.chords_note) : nlohmann::json(nullptr)},
                 {"on_input_mesh", r.disc.data().points.size() == r.disc.data().mesh_vertices}};
}

// §2.2's facts as checked on the skeleton.
void add_graph_checks(nlohmann::json& j, const UnfoldResult& r) {
  const GraphVerdict& g = r.graph;
  j["planar"] = g.planar;
  j["planar_method"] = g.planar_method;
  j["embedding_verified"] = g.embedding_verified;
  j["embedding_method"] = g.embedding_method;
  j["triconnected"] = g.triconnected;
  j["triconnected_method"] = g.triconnected_method;
  j["graph_problem"] = g.problem;
  j["graph_ms"] = {{"rotation_system", g.rotation_ms}, {"triconnected", g.triconnected_ms},
                   {"boyer_myrvold", g.boyer_myrvold_run ? nlohmann::json(g.boyer_myrvold_ms) : nlohmann::json(nullptr)},
                   {"drawing_order", g.drawing_order_ms}};
  j["cut_fallback"] = r.cut_fallback.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.cut_fallback);
}

// Each drawing stage's own section: null when it did not run.
nlohmann::json optimizer_json(const UnfoldResult& r, const OptimizeOptions& oo) {
  if (!r.drawn.optimized) return nullptr;
  const OptimizeResult& op = r.drawn.optimization;
  return {{"energy", "symmetric Dirichlet per unit area (4 = isometric)"},
          {"start_energy", json_number(op.start_energy)},
          {"energy_reached", json_number(op.energy)},
          {"iterations", op.iterations},
          {"newton_iterations", op.newton_iterations},
          {"newton_stopped_by_prediction", op.newton_stopped_by_prediction},
          {"newton_predicted_factor", oo.newton_predicted_factor},
          {"newton_switch", oo.newton_switch},
          {"newton_below", oo.newton_below},
          {"rejected_by_certificate", op.rejected},
          {"starved_rounds", op.starved_rounds},
          {"starved_faces_fed", op.starved_faces_fed},
          {"starved_boost", oo.starved_boost},
          {"ms",
           {{"assemble", op.assemble_ms},
            {"factor", op.factor_ms},
            {"solve", op.solve_ms},
            {"line_search_and_certify", op.certify_ms}}},
          {"factorization_on_two_threads", op.factor_share_first > 0
                                               ? nlohmann::json{{"first_thread_share", op.factor_share_first},
                                                                {"second_thread_share", op.factor_share_second},
                                                                {"after_both_share", op.factor_share_after}}
                                               : nlohmann::json(nullptr)},
          {"max_iterations", oo.max_iterations},
          {"tolerance", oo.tolerance},
          {"slide_boundary", oo.slide_boundary}};
}

nlohmann::json untangling_json(const UnfoldResult& r) {
  if (!r.drawn.untangle_ran) return nullptr;
  const UntangleResult& u = r.drawn.untangling;
  return {{"energy", "regularized barrier (Garanzha et al. 2021)"},
          {"start_nonpositive_faces", u.start_nonpositive},
          {"purpose", r.drawn.polished_first ? "polish: the Tutte start of a large disc was far above its faces' shares"
                      : r.drawn.retried      ? "polish: the optimizer stalled on the Tutte start"
                                             : "untangle: no Tutte solve certified in doubles"},
          {"untangled", u.untangled},
          {"polished_rounds", u.polished},
          {"polished_map_kept", r.drawn.retry_kept},
          {"rounds", u.rounds},
          {"steps", u.steps},
          {"evaluations", u.evaluations},
          {"ms", u.ms}};
}

// The optimizer's multilevel start (docs/multilevel.md); null when the
// disc was below multilevel.from_faces or its Tutte start not degenerate.
nlohmann::json multilevel_json(const UnfoldResult& r, const MultilevelOptions& o) {
  const MultilevelStats& m = r.drawn.multilevel;
  if (!m.ran) return nullptr;
  return {{"from_faces", o.from_faces},
          {"tutte_start_energy", json_number(m.start_energy)},
          {"carried", m.carried},
          {"why_not", m.carried ? nlohmann::json(nullptr) : nlohmann::json(m.why)},
          {"proxy_vertices", m.proxy_vertices},
          {"proxy_faces", m.proxy_faces},
          {"ring", m.ring},
          {"surface_delaunay_flips", m.flips},
          {"proxy_iterations", m.proxy_iterations},
          {"proxy_energy", json_number(m.proxy_energy)},
          {"carried_folded_faces", m.folded},
          {"fold_repair", m.fold_repair.empty() ? nlohmann::json(nullptr) : nlohmann::json(m.fold_repair)},
          {"tutte_repair_surface_rows", m.refolded_rows},
          {"local_repair_vertices", m.repaired_vertices},
          {"local_repair_newton_steps", m.repair_steps},
          {"carried_energy", m.carried_energy > 0 ? json_number(m.carried_energy) : nlohmann::json(nullptr)},
          {"ms", {{"proxy", m.proxy_ms}, {"carry_and_repair", m.carry_ms}}}};
}

nlohmann::json relaxation_json(const UnfoldResult& r, const DrawOptions& d) {
  if (!r.drawn.relaxed) return nullptr;
  return {{"springs", "zero rest length, stiffness proportional to 3D length (mean 1)"},
          {"first_guess", d.relax_start == RelaxStart::Chiba ? "chiba" : "tutte/uniform"},
          {"sweeps", r.drawn.relaxation.sweeps},
          {"checkpoints", r.drawn.relaxation.checkpoints},
          {"rejected_by_certificate", r.drawn.relaxation.rejected},
          {"last_move", r.drawn.relaxation.last_move},
          {"converged", r.drawn.relaxation.converged},
          {"tolerance", d.relax.tolerance},
          {"max_sweeps", d.relax.max_sweeps}};
}

nlohmann::json lattice_json(const UnfoldResult& r, DrawingMethod m) {
  if (m != DrawingMethod::Fpp && m != DrawingMethod::Schnyder && m != DrawingMethod::WeightedSchnyder) return nullptr;
  return {{"grid", {r.drawn.lattice.grid_width, r.drawn.lattice.grid_height}},
          {"face_weight_total", r.drawn.lattice.total_weight},
          {"u_scale_exponent", r.drawn.lattice.scale_exponent},
          {"v_scale_exponent", r.drawn.lattice.scale_exponent_y},
          {"mirrored", r.drawn.lattice.mirrored}};
}

nlohmann::json btt_json(const UnfoldResult& r, DrawingMethod m) {
  if (m != DrawingMethod::Btt) return nullptr;
  return {{"grid", {r.drawn.btt.grid_width, r.drawn.btt.grid_height}},
          {"bends", r.drawn.btt.bends},
          {"surface_points_added", r.drawn.btt.subdivision_points},
          {"disc_vertices_added", r.drawn.btt.vertices_added},
          {"triangles_added", r.drawn.btt.triangles_added},
          {"steiner_points", r.drawn.btt.steiner_points},
          {"u_scale_exponent", r.drawn.btt.scale_exponent},
          {"v_scale_exponent", r.drawn.btt.scale_exponent_y},
          {"mirrored", r.drawn.btt.mirrored},
          {"ms", r.drawn.btt.ms}};
}

nlohmann::json chiba_json(const UnfoldResult& r, const DrawOptions& d) {
  if (d.method != DrawingMethod::Chiba && !(d.method == DrawingMethod::Relax && d.relax_start == RelaxStart::Chiba))
    return nullptr;
  return {{"placement", "quadratic Bezier arc, control point the removed corner"},
          {"corners_removed", r.drawn.chiba.removed},
          {"depth", r.drawn.chiba.depth},
          {"max_mantissa_bits", r.drawn.chiba.max_bits},
          {"min_exponent", r.drawn.chiba.min_exponent},
          {"exact_doubles", r.drawn.chiba.exact_doubles},
          {"peel_ms", r.drawn.chiba.peel_ms},
          {"ms", r.drawn.chiba.ms}};
}

// The drawing: its method and the section of each stage that made it.
void add_drawing(nlohmann::json& j, const UnfoldResult& r, const DrawOptions& d) {
  j["drawing"] = {{"method", r.drawing.method},
                  {"kind", drawing_method_name(d.method)},
                  {"weights", weights_name(d.weights)},
                  {"optimizer", optimizer_json(r, d.optimize)},
                  {"untangling", untangling_json(r)},
                  {"multilevel", multilevel_json(r, d.multilevel)},
                  {"relaxation", relaxation_json(r, d)},
                  {"lattice", lattice_json(r, d.method)},
                  {"btt", btt_json(r, d.method)},
                  {"chiba", chiba_json(r, d)},
                  {"interior_vertices", r.drawn.stats.interior_vertices},
                  {"nonzeros", r.drawn.stats.nonzeros},
                  {"max_relative_residual", r.drawn.stats.max_residual}};
}

// The input as read, the output as written, the stages' times.
void add_input_output_times(nlohmann::json& j, const ConnectedMesh& mesh, const UnfoldResult& r, double load_ms,
                            double write_ms) {
  const Topology topo = topology_of(mesh.surface());
  const auto& rep = mesh.surface().report();
  j["input"] = {{"file", mesh.source()},
                {"vertices", topo.vertices},
                {"edges", topo.edges},
                {"faces", topo.faces},
                {"euler_characteristic", topo.euler_characteristic},
                {"genus", topo.genus},
                {"reoriented_faces", rep.reoriented_faces},
                {"triangulated_polygons", rep.triangulated_polygons},
                {"unreferenced_points", rep.unreferenced_points},
                {"notices", rep.notices}};
  j["output"] = {{"positions", r.disc.data().points.size()},
                 {"midpoints", r.disc.data().midpoint_of.size()},
                 {"uv", r.disc.vertex_count()},
                 {"faces", r.disc.triangles().size()},
                 {"digits", "shortest round-trip decimal (std::to_chars); re-read and compared bit for bit"}};
  const auto& t = r.times;
  j["timings_ms"] = {{"load", load_ms},     {"cut", t.cut},         {"open", t.open},
                     {"split", t.split},    {"place", t.place},     {"solve", t.solve},
                     {"certify", t.certify}, {"write", write_ms},
                     {"augment", t.augment}, {"untangle", t.untangle}, {"optimize", t.optimize},
                     {"quality", t.quality}};
}

// exact_uv_name: the side file's name ("" when none is written); load_ms,
// write_ms: the caller's and the writer's times.
nlohmann::json certificate_json(const ConnectedMesh& mesh, const UnfoldResult& r, const TextureOptions& o,
                                const std::string& exact_uv_name, double load_ms, double write_ms) {
  nlohmann::json j;
  add_verdict(j, r, exact_uv_name);
  const double sqrt_area = std::sqrt(std::max(r.quality.surface_area, 1e-300));
  add_quality(j, r);
  add_cut(j, r, sqrt_area);
  add_chords(j, r);
  add_graph_checks(j, r);
  add_drawing(j, r, o.unfold.draw);
  add_input_output_times(j, mesh, r, load_ms, write_ms);
  return j;
}

// Parses the vt lines back and checks each number is bit-identical to the
// certified double.
void check_round_trip(const std::string& obj_text, const Drawing& drawing, const std::string& path) {
  std::istringstream in(obj_text);
  std::string line;
  std::size_t k = 0;
  while (std::getline(in, line)) {
    if (line.rfind("vt ", 0) != 0) continue;
    std::istringstream ls(line.substr(3));
    std::string a, b;
    ls >> a >> b;
    double u = 0, v = 0;
    std::from_chars(a.data(), a.data() + a.size(), u);
    std::from_chars(b.data(), b.data() + b.size(), v);
    if (k >= drawing.uv.size() || u != drawing.uv[k][0] || v != drawing.uv[k][1])
      throw InternalError(path + ": vt " + std::to_string(k + 1) + " does not read back as the certified numbers");
    ++k;
  }
  if (k != drawing.uv.size()) throw InternalError(path + ": wrote " + std::to_string(k) + " vt lines, expected " +
                                                  std::to_string(drawing.uv.size()));
}

}  // namespace

std::string certificate_text(const ConnectedMesh& mesh, const UnfoldResult& result, const TextureOptions& options) {
  return certificate_json(mesh, result, options, "", 0, 0).dump(2) + "\n";
}

std::string quality_text(const QualityReport& quality) { return quality_json(quality).dump(2) + "\n"; }

std::string material_file_stem(const std::string& name) {
  std::string m = name;
  for (char& c : m) {
    const auto u = static_cast<unsigned char>(c);
    if (u <= 0x20 || u == 0x7f || c == '#') c = '_';
  }
  return m;
}

std::vector<std::string> texture_files(const std::string& name) {
  const std::string m = material_file_stem(name);
  return {name + ".obj",         m + ".mtl",             m + "_texture.png",         name + ".png",
          name + ".drawing.png", name + ".drawing.svg", name + ".exact-uv.txt", name + ".faces.txt", name + ".glb",
          name + ".html",        name + ".certificate.json"};
}

// NAME.obj: v, vt, f v/vt, every number the shortest round-trip decimal,
// read back and compared bit for bit with the certified doubles.
void stage_obj(OutputSet& out, TextureResult& run, const ConnectedMesh& mesh, const std::string& name,
               const TexturedMesh& tm, const std::string& material) {
  const UnfoldResult& res = run.result;
  const std::string cert_name = name + ".certificate.json";
  std::ostringstream s;
  write_obj(s, tm, material + ".mtl", "cutfold",
            "cutfold texture map of " + mesh.source() + "\nuv certified bijective onto the " +
                shape_name(res.placement.shape) + " (see " + cert_name + ")");
  std::string text = s.str();
  check_round_trip(text, res.drawing, name + ".obj");
  run.obj_path = out.final_path(name + ".obj");
  write_text_file(out.stage(name + ".obj"), text);
}

// NAME.exact-uv.txt, when the certified drawing is big-float.
void stage_exact_uv(OutputSet& out, TextureResult& run, const std::string& name) {
  const UnfoldResult& res = run.result;
  std::string text = "cutfold exact-uv 1\n# one line per vt of " + name +
                     ".obj, in order: U_MANTISSA U_EXPONENT V_MANTISSA V_EXPONENT,\n"
                     "# each coordinate exactly MANTISSA * 2^EXPONENT\nvertices " +
                     std::to_string(res.drawing.exact_uv.size()) + "\n";
  for (const auto& uv : res.drawing.exact_uv) text += dyadic_text(uv[0]) + " " + dyadic_text(uv[1]) + "\n";
  run.exact_uv_path = out.final_path(name + ".exact-uv.txt");
  write_text_file(out.stage(name + ".exact-uv.txt"), text);
}

// NAME.faces.txt, when chords were split: the OBJ's faces refine the
// input's, and this says which input polygon each lies in (the map per
// input face).
void stage_input_faces(OutputSet& out, TextureResult& run, const ConnectedMesh& mesh, const std::string& name) {
  const UnfoldResult& res = run.result;
  std::string text = "cutfold faces 1\n# one line per f of " + name + ".obj, in order: the 0-based polygon of " +
                     mesh.source() + " it lies in (chords were split: " + res.chords_note + ")\nfaces " +
                     std::to_string(res.disc.data().triangles.size()) + "\n";
  for (std::uint32_t f : input_faces(mesh, res)) text += std::to_string(f) + "\n";
  run.faces_path = out.final_path(name + ".faces.txt");
  write_text_file(out.stage(name + ".faces.txt"), text);
}

// glTF, when the written uv are float32 values that certify: they go into
// TEXCOORD_0 unchanged (the texture embedded upside down instead of v
// flipped), so the GLB's numbers are the certified ones.
// NAME.glb: the surface with its certified float32 uv and the texture
// embedded (rows flipped: glTF's uv origin is the image's top left).
std::string stage_glb(OutputSet& out, const std::string& name, TexturedGlb g, const Image& tex) {
  Image flipped = tex;
  const std::size_t row = 3 * static_cast<std::size_t>(tex.width);
  for (int y = 0; y < tex.height; ++y)
    std::copy_n(tex.rgb.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(tex.height - 1 - y)), row,
                flipped.rgb.begin() + static_cast<std::ptrdiff_t>(row * static_cast<std::size_t>(y)));
  g.texture_png = png_bytes(flipped);
  const std::string bytes = glb_textured(g);
  const std::string path = out.final_path(name + ".glb");
  std::ofstream glb(out.stage(name + ".glb"), std::ios::binary);
  glb.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!glb) throw IoError(path + ": cannot write", Location{path});
  return path;
}

void stage_glb(OutputSet& out, TextureResult& run, const std::string& name, const Image& tex) {
  const UnfoldResult& res = run.result;
  TexturedGlb g;
  const auto& dd = res.disc.data();
  for (auto sv : dd.surface_vertex) g.positions.push_back(dd.points[sv]);
  g.uv = res.drawing.uv;
  g.triangles = dd.triangles;
  run.glb_path = stage_glb(out, name, std::move(g), tex);
}

// NAME.png (front and back views of the textured model) and NAME.drawing.png
// and .svg (the planar drawing, faces coloured by area distortion).
void stage_pictures(OutputSet& out, TextureResult& run, const std::string& name, const TexturedMesh& tm,
                    const Image& tex, int picture_size) {
  const UnfoldResult& res = run.result;
  RenderOptions ro;
  ro.view_size = picture_size;
  run.picture_path = out.final_path(name + ".png");
  write_png(out.stage(name + ".png"), render_front_back(tm, tex, ro));
  const auto colours = area_ratio_colours(face_area_ratios(res.disc, res.drawing.uv));
  std::vector<std::uint32_t> corners;
  if (res.certificate.placement_checked && res.placement.shape == BoundaryShape::Square)
    for (auto c : res.placement.corners) corners.push_back(res.disc.boundary()[c]);
  run.drawing_picture_path = out.final_path(name + ".drawing.png");
  write_png(out.stage(name + ".drawing.png"),
            render_drawing(res.drawing.uv, res.disc.triangles(), colours, res.disc.boundary(), corners,
                           std::max(400, picture_size)));
  write_text_file(out.stage(name + ".drawing.svg"),
                  drawing_svg(res.drawing.uv, res.disc.triangles(), colours, res.disc.boundary(), corners,
                              res.drawing.method));
}

namespace {

std::string figure(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

// NAME.html: the viewer page of the textured model.
std::string stage_viewer(OutputSet& out, const std::string& name, const TexturedMesh& tm, const Image& tex,
                         ViewerLegend legend, std::vector<std::uint32_t> faults = {}) {
  TextureView v;
  v.title = name;
  v.legend = std::move(legend);
  v.mesh = &tm;
  v.camera = picture_view(tm.positions);
  v.texture_png = png_bytes(tex);
  v.fault_triangles = std::move(faults);
  write_text_file(out.stage(name + ".html"), viewer_page(v));
  return out.final_path(name + ".html");
}

ViewerLegend map_legend(const UnfoldResult& r) {
  const QualityReport& q = r.quality;
  return {{"map", std::string("certified bijective (") + r.certificate.arithmetic + "), drawing " + r.drawing.method},
          {"L2 stretch", figure(q.l2_stretch)},
          {"Linf stretch", figure(q.linf_stretch)},
          {"starved faces", std::to_string(q.starved_faces) + " of " + std::to_string(q.faces)},
          {"seam length", figure(r.cut.final_cut.length / std::sqrt(q.surface_area)) + " sqrt(area), " +
                              std::to_string(r.cut.final_cut.edges) + " edges"},
          {"chords split", std::to_string(r.chords_split)}};
}

// The share of the uv area drawn over other faces (ProjectionResult).
double reused_share(const UvMap& map, const UvMapVerdict& v, int n) {
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  for (const auto& p : map.uv)
    for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], p[k]), hi[k] = std::max(hi[k], p[k]);
  const double span = std::max({hi[0] - lo[0], hi[1] - lo[1], 1e-300});
  std::vector<std::uint16_t> count(static_cast<std::size_t>(n) * n, 0);
  for (const auto& t : v.triangle_uv) {
    std::array<std::array<double, 2>, 3> p{};
    for (int c = 0; c < 3; ++c)
      for (int k = 0; k < 2; ++k) p[c][k] = (map.uv[t[c]][k] - lo[k]) / span * n;
    const double area = (p[1][0] - p[0][0]) * (p[2][1] - p[0][1]) - (p[1][1] - p[0][1]) * (p[2][0] - p[0][0]);
    if (area == 0) continue;
    const int x0 = std::max(0, static_cast<int>(std::floor(std::min({p[0][0], p[1][0], p[2][0]}))));
    const int x1 = std::min(n - 1, static_cast<int>(std::ceil(std::max({p[0][0], p[1][0], p[2][0]}))));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::min({p[0][1], p[1][1], p[2][1]}))));
    const int y1 = std::min(n - 1, static_cast<int>(std::ceil(std::max({p[0][1], p[1][1], p[2][1]}))));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double cx = x + 0.5, cy = y + 0.5;
        bool inside = true;
        for (int c = 0; c < 3 && inside; ++c) {
          const auto& a = p[c];
          const auto& b = p[(c + 1) % 3];
          const double s = (b[0] - a[0]) * (cy - a[1]) - (b[1] - a[1]) * (cx - a[0]);
          inside = area > 0 ? s >= 0 : s <= 0;
        }
        auto& k = count[static_cast<std::size_t>(y) * n + x];
        if (inside && k < 65535) ++k;
      }
  }
  double drawn = 0, over = 0;
  for (auto k : count) drawn += k, over += k > 1 ? k - 1 : 0;
  return drawn > 0 ? over / drawn : 0;
}

TexturedMesh textured_mesh_of(const UvMap& map) {
  TexturedMesh tm;
  tm.positions = map.positions;
  tm.uv = map.uv;
  for (std::size_t p = 0; p < map.polygon_count(); ++p) {
    const std::uint32_t o = map.polygon_offsets[p];
    tm.position_faces.push_back({map.corner_v[o], map.corner_v[o + 1], map.corner_v[o + 2]});
    tm.uv_faces.push_back({map.corner_vt[o], map.corner_vt[o + 1], map.corner_vt[o + 2]});
  }
  return tm;
}

// What a texture run for NAME protects: the mesh and the image, besides
// the caller's inputs.
OutputSetOptions texture_output_options(const ConnectedMesh& mesh, const TextureOptions& o) {
  OutputSetOptions so = o.output;
  so.inputs.push_back(mesh.source());
  if (!o.image_path.empty()) so.inputs.push_back(o.image_path);
  return so;
}

// What a texture run reads before any work, so that a bad --image or a
// missing three.js fails before any output: the image to map.
Image texture_image(const TextureOptions& o) {
  if (o.viewer)
    if (const std::string problem = viewer_library_problem(); !problem.empty()) throw Unsupported(problem);
  return o.image_path.empty() ? default_texture() : read_png(o.image_path);
}

// M.mtl and M_texture.png (M = material_file_stem(NAME)).
void stage_material(OutputSet& out, const std::string& material, const Image& tex, std::string& mtl_path,
                    std::string& texture_path) {
  const std::string tex_name = material + "_texture.png";
  mtl_path = out.final_path(material + ".mtl");
  write_text_file(out.stage(material + ".mtl"),
                  "newmtl cutfold\nKa 1 1 1\nKd 1 1 1\nKs 0 0 0\nillum 1\nmap_Kd " + tex_name + "\n");
  texture_path = out.final_path(tex_name);
  write_png(out.stage(tex_name), tex);
}

// NAME.obj (the text given), M.mtl, M_texture.png and NAME.png (the
// textured surface from front and back): what a map given as a UvMap
// writes (a Figure 1 baseline, an atlas).
void stage_uv_map_files(OutputSet& out, const std::string& name, const std::string& obj_text, const TexturedMesh& tm,
                        const Image& tex, const std::string& material, int picture_size, std::string& obj_path,
                        std::string& mtl_path, std::string& texture_path, std::string& picture_path) {
  obj_path = out.final_path(name + ".obj");
  write_text_file(out.stage(name + ".obj"), obj_text);
  stage_material(out, material, tex, mtl_path, texture_path);
  RenderOptions ro;
  ro.view_size = picture_size;
  picture_path = out.final_path(name + ".png");
  write_png(out.stage(name + ".png"), render_front_back(tm, tex, ro));
}

}  // namespace

ProjectionResult texture_by_projection(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                                       Projection projection, const TextureOptions& o) {
  OutputSet out(out_dir, name, texture_files(name), texture_output_options(mesh, o));
  const Image tex = texture_image(o);
  const auto t0 = std::chrono::steady_clock::now();
  ProjectionResult run;
  run.projection = projection;
  run.map = project(mesh.surface(), run.projection);
  run.verdict = certify_uv_map(run.map);
  run.quality = measure_quality(run.map);
  run.reused_share = reused_share(run.map, run.verdict, run.reuse_raster);
  const std::string what = std::string(name_in(projection_names(), run.projection)) + " projection";
  const TexturedMesh tm = textured_mesh_of(run.map);
  const std::string material = material_file_stem(name);
  const std::string cert_name = name + ".certificate.json";
  std::ostringstream obj;
  write_obj(obj, tm, material + ".mtl", "cutfold",
            "uv of " + mesh.source() + " by the " + what + " (a baseline of the paper's Figure 1): " +
                (run.verdict.injective ? "injective" : "NOT injective") + " (see " + cert_name + ")");
  stage_uv_map_files(out, name, obj.str(), tm, tex, material, o.picture_size, run.obj_path, run.mtl_path,
                     run.texture_path, run.picture_path);
  std::vector<std::uint32_t> marked;
  const auto colours = fault_colours(run.verdict, marked);
  run.drawing_picture_path = out.final_path(name + ".drawing.png");
  write_png(out.stage(name + ".drawing.png"),
            render_uv_layout(run.map.uv, run.verdict.triangle_uv, colours, marked, std::max(400, o.picture_size)));
  if (o.viewer) {
    const UvMapVerdict& v = run.verdict;
    ViewerLegend legend{{"map", what + ": " + (v.injective ? "injective" : "NOT injective") + " (exact)"},
                        {"flipped, zero-area", std::to_string(v.flipped) + ", " + std::to_string(v.zero_area)},
                        {"overlapping face pairs", (v.pairs_capped ? "at least " : "") + std::to_string(v.overlapping_pairs)},
                        {"uv area reused", figure(100 * run.reused_share) + "%"},
                        {"L2 stretch", figure(run.quality.l2_stretch)},
                        {"starved faces", std::to_string(run.quality.starved_faces) + " of " + std::to_string(run.quality.faces)}};
    // The faces at fault, as faces of the OBJ (its triangles are the map's polygons).
    std::vector<std::uint32_t> faults;
    for (std::size_t p = 0; p < v.face_faults.size() && faults.size() < 2000; ++p)
      if (v.face_faults[p]) faults.push_back(static_cast<std::uint32_t>(p));
    run.viewer_path = stage_viewer(out, name, tm, tex, std::move(legend), std::move(faults));
  }
  nlohmann::json j = nlohmann::json::parse(verdict_json(mesh.source(), run.map, run.verdict));
  j["format"] = "cutfold-certificate 1";
  j["projection"] = name_in(projection_names(), run.projection);
  j["baseline"] = "the paper's Figure 1: a simpler mapping cutfold's is compared with, written whatever its verdict";
  j["reused_share"] = run.reused_share;
  j["reused_share_definition"] = "of the uv area counted with multiplicity, the share lying over other faces, at the pixel "
                                 "centres of a " + std::to_string(run.reuse_raster) + "^2 raster of the uv bounding box";
  j["quality"] = quality_json(run.quality);
  j["timings_ms"] = {{"project_certify_write", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}};
  run.certificate_path = out.final_path(cert_name);
  run.certificate_json = j.dump(2) + "\n";
  write_text_file(out.stage(cert_name), run.certificate_json);
  out.commit(cert_name);
  return run;
}


namespace {

// Per triangle of the verdict, its chart's colour: hues a golden angle
// apart, so neighbouring chart ids differ.
std::vector<std::array<std::uint8_t, 3>> chart_colours(const Atlas& a) {
  std::vector<std::array<std::uint8_t, 3>> out;
  out.reserve(a.verdict.triangle_polygon.size());
  for (std::uint32_t p : a.verdict.triangle_polygon) {
    const double h = std::fmod(a.chart_of_face[p] * 0.618033988749895, 1.0) * 6;
    const int i = static_cast<int>(h);
    const double x = h - i;
    const double rgb[6][3] = {{1, x, 0}, {1 - x, 1, 0}, {0, 1, x}, {0, 1 - x, 1}, {x, 0, 1}, {1, 0, 1 - x}};
    std::array<std::uint8_t, 3> c{};
    for (int k = 0; k < 3; ++k) c[k] = static_cast<std::uint8_t>(90 + 150 * rgb[i % 6][k]);
    out.push_back(c);
  }
  return out;
}

nlohmann::json atlas_json(const Atlas& a, const AtlasOptions& ao) {
  const double root = std::sqrt(std::max(a.surface_area, 1e-300));
  nlohmann::json charts = nlohmann::json::array();
  for (const auto& c : a.charts)
    charts.push_back({{"faces", c.faces}, {"l2_stretch", json_number(c.l2_stretch)},
                      {"linf_stretch", json_number(c.linf_stretch)}, {"area_share", c.area_share},
                      {"uv_share", c.uv_share}, {"seam_length_over_sqrt_area", c.seam_length / root},
                      {"optimizer_iterations", c.iterations}, {"quarter_turns", c.rotation}});
  double worst = 0;
  for (const auto& c : a.charts) worst = std::max(worst, c.l2_stretch);
  return {{"certified", a.certified},
          {"charts_asked", ao.charts > 0 ? nlohmann::json(ao.charts) : nlohmann::json("auto")},
          {"max_stretch", ao.max_stretch},
          {"charts", a.charts.size()},
          {"segmentation", "recursive bisection of regions that are not discs or stretch above the target: two-proxy "
                           "Lloyd iterations of Variational Shape Approximation (Cohen-Steiner, Alliez and Desbrun "
                           "2004), stretch-driven as in Iso-charts (Zhou, Snyder, Guo and Shum 2004)"},
          {"chart_drawing", "Tutte onto a circle, then the optimizer with a free boundary, every iterate certified "
                            "(faces positive, boundary simple)"},
          {"packing", "bottom-left fill (Chazelle 1983) on a texel raster, each chart at one texel density turned "
                      "to its least bounding rectangle and its quarter turns tried, footprints conservative and "
                      "dilated by the gutter; the largest scale that fits"},
          {"splits", a.splits},
          {"splits_to_make_discs", a.disc_splits},
          {"merges", a.merges},
          {"merges_tried", a.merges_tried},
          {"packing_splits", a.packing_splits},
          {"packing_splits_along_a_line", a.line_splits},
          {"worst_chart_l2_stretch", json_number(worst)},
          {"seam_length_over_sqrt_area", a.seam_length / root},
          {"coverage", a.coverage},
          {"gutter_texels", ao.gutter},
          {"gutter_texels_packed", a.gutter_texels_packed},
          {"texture_size", ao.texture_size},
          {"pack_attempts", a.pack_attempts},
          {"per_chart", charts}};
}

}  // namespace

AtlasTextureResult texture_atlas(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                                 const AtlasOptions& ao, const TextureOptions& o, const RunContext& context) {
  OutputSet out(out_dir, name, texture_files(name), texture_output_options(mesh, o));
  const Image tex = texture_image(o);
  AtlasTextureResult run;
  run.atlas = make_atlas(mesh, ao, context.progress);
  const Atlas& a = run.atlas;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string cert_name = name + ".certificate.json";
  nlohmann::json j = nlohmann::json::parse(verdict_json(mesh.source(), a.map, a.verdict));
  j["format"] = "cutfold-certificate 1";
  j["atlas"] = atlas_json(a, ao);
  j["gutter"] = nlohmann::json::parse(gutter_json(a.gutter));
  j["float32"] = {{"injective", a.verdict_float32.injective}, {"gutter_held", a.gutter_float32.ok},
                  {"written", a.float32_written}};
  j["quality"] = quality_json(a.quality);
  run.certificate_path = out.final_path(cert_name);
  if (!a.certified) {
    j["timings_ms"] = {{"split_and_draw", a.draw_ms}, {"merge", a.merge_ms}, {"pack", a.pack_ms}, {"certify", a.certify_ms}};
    run.certificate_json = j.dump(2) + "\n";
    write_text_file(out.stage(cert_name), run.certificate_json);
    out.commit(cert_name);
    throw NotCertified("texture --charts: the atlas of " + mesh.source() + " did not certify (" +
                           (a.verdict.injective ? "the gutter does not hold" : "not injective") +
                           "); no map was written (see " + run.certificate_path + ")",
                       Location{mesh.source()});
  }
  const TexturedMesh tm = textured_mesh_of(a.map);
  const std::string material = material_file_stem(name);
  std::ostringstream obj;
  write_obj(obj, tm, material + ".mtl", "cutfold",
            "cutfold atlas of " + mesh.source() + ": " + std::to_string(a.charts.size()) +
                " charts, certified injective with a gutter of " + figure(ao.gutter) + " texels at " +
                std::to_string(ao.texture_size) + " (see " + cert_name + ")");
  Drawing written;
  written.uv = a.map.uv;
  check_round_trip(obj.str(), written, name + ".obj");
  stage_uv_map_files(out, name, obj.str(), tm, tex, material, o.picture_size, run.obj_path, run.mtl_path,
                     run.texture_path, run.picture_path);
  if (a.float32_written) {
    // One glTF vertex per vt, at its v's position.
    TexturedGlb g;
    g.positions.resize(a.map.uv.size());
    for (std::size_t k = 0; k < a.map.corner_vt.size(); ++k) g.positions[a.map.corner_vt[k]] = a.map.positions[a.map.corner_v[k]];
    g.uv = a.map.uv;
    for (std::size_t p = 0; p < a.map.polygon_count(); ++p) {
      const std::uint32_t* vt = &a.map.corner_vt[a.map.polygon_offsets[p]];
      g.triangles.push_back({vt[0], vt[1], vt[2]});
    }
    run.glb_path = stage_glb(out, name, std::move(g), tex);
  }
  run.drawing_picture_path = out.final_path(name + ".drawing.png");
  write_png(out.stage(name + ".drawing.png"),
            render_uv_layout(a.map.uv, a.verdict.triangle_uv, chart_colours(a), {}, std::max(400, o.picture_size)));
  if (o.viewer) {
    ViewerLegend legend{{"map", "atlas of " + std::to_string(a.charts.size()) + " charts: certified injective (exact)"},
                        {"gutter", figure(ao.gutter) + " texels at " + std::to_string(ao.texture_size) + ": held (exact)"},
                        {"coverage", figure(100 * a.coverage) + "%"},
                        {"L2 stretch", figure(a.quality.l2_stretch)},
                        {"seam length", figure(a.seam_length / std::sqrt(std::max(a.surface_area, 1e-300))) + " sqrt(area)"}};
    run.viewer_path = stage_viewer(out, name, tm, tex, std::move(legend));
  }
  j["timings_ms"] = {{"split_and_draw", a.draw_ms}, {"merge", a.merge_ms}, {"pack", a.pack_ms}, {"certify", a.certify_ms},
                     {"write", std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count()}};
  run.certificate_json = j.dump(2) + "\n";
  write_text_file(out.stage(cert_name), run.certificate_json);
  out.commit(cert_name);
  return run;
}

TextureResult texture(const ConnectedMesh& mesh, const std::string& name, const std::string& out_dir,
                   const TextureOptions& o, const RunContext& context) {
  // Every target is checked before any work: a run that would overwrite its
  // input, or a folder in the way of a file, fails at once.
  OutputSet out(out_dir, name, texture_files(name), texture_output_options(mesh, o));
  const std::string cert_name = name + ".certificate.json";
  const Image tex = texture_image(o);
  UnfoldResult r = unfold(mesh, o.unfold, context.progress);
  auto t0 = std::chrono::steady_clock::now();
  TextureResult run{std::move(r)};
  const std::string exact_uv_name = name + ".exact-uv.txt";
  const UnfoldResult& res = run.result;
  run.certificate_path = out.final_path(cert_name);
  if (!res.certificate.bijective) {
    // The certificate alone, and every earlier file of NAME removed: the
    // folder never holds a map beside a certificate that disowns it.
    run.certificate_json = certificate_json(mesh, res, o, exact_uv_name, context.load_ms, 0).dump(2) + "\n";
    write_text_file(out.stage(cert_name), run.certificate_json);
    out.commit(cert_name);
    const auto& c = res.certificate;
    throw NotCertified("texture: the drawing of " + mesh.source() + " is not a certified bijection: " +
                           std::to_string(c.flipped) + " flipped and " + std::to_string(c.zero_area) +
                           " zero-area faces" + (c.boundary_problem.empty() ? "" : ", " + c.boundary_problem) +
                           "; no map was written (see " + run.certificate_path + ")",
                       Location{mesh.source()});
  }
  TexturedMesh tm = textured_mesh(res.disc, res.drawing);
  const std::string material = material_file_stem(name);
  stage_obj(out, run, mesh, name, tm, material);
  if (!res.drawing.exact_uv.empty()) stage_exact_uv(out, run, name);
  if (res.chords_split > 0) stage_input_faces(out, run, mesh, name);
  stage_material(out, material, tex, run.mtl_path, run.texture_path);
  if (res.float32_written && res.float32_bijective && res.drawing.exact_uv.empty()) stage_glb(out, run, name, tex);
  stage_pictures(out, run, name, tm, tex, o.picture_size);
  if (o.viewer) run.viewer_path = stage_viewer(out, name, tm, tex, map_legend(res));
  run.write_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  run.certificate_json = certificate_json(mesh, res, o, exact_uv_name, context.load_ms, run.write_ms).dump(2) + "\n";
  write_text_file(out.stage(cert_name), run.certificate_json);
  out.commit(cert_name);
  return run;
}

}  // namespace cutfold
