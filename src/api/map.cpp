// cutfold.hpp's maps as arrays, on the pipeline of stages.hpp.
#include <stdexcept>
#include <utility>

#include "cutfold/mesh/soup.hpp"
#include "cutfold/stages.hpp"

namespace cutfold {
namespace {

// "'a', 'b' or 'c'": a name table's names, for messages.
std::string choices(const std::vector<std::string>& names) {
  std::string out;
  for (std::size_t k = 0; k < names.size(); ++k)
    out += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + ("'" + names[k] + "'");
  return out;
}

template <class T>
T parsed(const NameTable<T>& table, const std::string& name, const char* what, const char* how) {
  const auto v = parse_name(table, name);
  if (!v) throw std::invalid_argument(std::string(what) + how + choices(names_of(table)));
  return *v;
}

}  // namespace

UnfoldOptions unfold_options(const MapOptions& options) {
  UnfoldOptions o;
  const auto d = parse_drawing_method(options.drawing);
  if (!d) throw std::invalid_argument("drawing must be one of " + choices(drawing_method_names()));
  o.draw.method = *d;
  o.boundary = parsed(boundary_shape_names(), options.boundary, "boundary", " must be ");
  o.cut.method = parsed(cut_method_names(), options.cut, "cut", " must be ");
  if (!options.weights.empty())
    o.draw.weights = parsed(tutte_weights_names(), options.weights, "weights", " must be one of ");
  else if (o.draw.method == DrawingMethod::Tutte)
    o.draw.weights = TutteWeights::Uniform;  // as the command: the paper's weights
  return o;
}

MeshArrays load_mesh(const std::string& path) { return mesh_arrays(build_surface(read_polygon_soup(path))); }

Map map_of(const ConnectedMesh& mesh, const UnfoldResult& r, std::string certificate_json) {
  const auto& d = r.disc.data();
  Map out;
  for (std::uint32_t f : input_faces(mesh, r)) out.input_face.push_back(f);
  out.on_input_mesh = d.points.size() == d.mesh_vertices;
  out.fuv.reserve(d.triangles.size());
  for (const auto& t : d.triangles) out.fuv.push_back({t[0], t[1], t[2]});
  out.point_of_uv.reserve(d.surface_vertex.size());
  out.vertex_of_uv.reserve(d.surface_vertex.size());
  for (std::uint32_t s : d.surface_vertex) {
    out.point_of_uv.push_back(s);
    out.vertex_of_uv.push_back(d.input_vertex[s]);
  }
  out.needs_exact_side_file = !r.drawing.exact_uv.empty();
  out.uv = r.drawing.uv;
  out.points = d.points;
  out.certificate = r.certificate;
  out.float32_bijective = r.float32_bijective;
  out.quality = r.quality;
  out.certificate_json = std::move(certificate_json);
  return out;
}

Map map_to_square(const MeshArrays& arrays, const MapOptions& options, const std::string& name) {
  TextureOptions to;
  to.unfold = unfold_options(options);
  const ConnectedMesh mesh = mesh_from_arrays(arrays.V, arrays.F, name);
  const UnfoldResult r = unfold(mesh, to.unfold);
  if (!r.certificate.bijective)
    throw NotCertified(name + ": the map is not a certified bijection; none is returned", Location{name});
  return map_of(mesh, r, certificate_text(mesh, r, to));
}

Map write_texture(const MeshArrays& arrays, const std::string& out_dir, const TextureFiles& files) {
  const std::string& name = files.name;
  if (name.empty() || name.find('/') != std::string::npos || name.find('\0') != std::string::npos || name == "." ||
      name == "..")
    throw std::invalid_argument("name must be a file name stem (no '/', not empty)");
  if (files.picture_size < 64 || files.picture_size > 4096)
    throw std::invalid_argument("picture_size must be in 64 .. 4096");
  TextureOptions to;
  to.unfold = unfold_options(files.map);
  to.image_path = files.image;
  to.picture_size = files.picture_size;
  const ConnectedMesh mesh = mesh_from_arrays(arrays.V, arrays.F, name);
  const TextureResult run = texture(mesh, name, out_dir, to);
  Map out = map_of(mesh, run.result, run.certificate_json);
  const std::pair<const char*, const std::string*> written[] = {
      {"obj", &run.obj_path},
      {"mtl", &run.mtl_path},
      {"texture", &run.texture_path},
      {"certificate", &run.certificate_path},
      {"picture", &run.picture_path},
      {"drawing_picture", &run.drawing_picture_path},
      {"glb", &run.glb_path},
      {"exact_uv", &run.exact_uv_path},
      {"faces", &run.faces_path}};
  for (const auto& [kind, path] : written)
    if (!path->empty()) out.files[kind] = *path;
  return out;
}

}  // namespace cutfold
