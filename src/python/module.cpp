// The Python module `cutfold` (pybind11): load, texture, certify and
// quality on NumPy arrays, cutfold's error kinds as exception classes, the
// long calls without the GIL.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <cstring>
#include <map>
#include <memory>
#include <optional>

#include "cutfold/stages.hpp"
#include "cutfold/mesh/soup.hpp"

namespace py = pybind11;
using namespace cutfold;

namespace {

// A NumPy array that owns `v` (moved to the heap, freed with the array): no copy.
template <typename T, std::size_t K>
py::array_t<T> owned(std::vector<std::array<T, K>>&& v) {
  auto* heap = new std::vector<std::array<T, K>>(std::move(v));
  py::capsule free(heap, [](void* p) { delete static_cast<std::vector<std::array<T, K>>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(heap->size()), static_cast<py::ssize_t>(K)},
                        {static_cast<py::ssize_t>(sizeof(T) * K), static_cast<py::ssize_t>(sizeof(T))},
                        reinterpret_cast<const T*>(heap->data()), free);
}

template <typename T>
py::array_t<T> owned(std::vector<T>&& v) {
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule free(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array_t<T>({static_cast<py::ssize_t>(heap->size())}, {static_cast<py::ssize_t>(sizeof(T))}, heap->data(), free);
}

// An (n, K) array of the given kind ('f' floating, 'i' integer) as rows;
// TypeError for another kind, ValueError for another shape.
template <typename T, std::size_t K>
std::vector<std::array<T, K>> rows(const py::handle& obj, const char* name, char kind) {
  py::array a = py::array::ensure(obj);
  if (!a) throw py::type_error(std::string(name) + " must be a NumPy array (or convertible to one)");
  const char k = a.dtype().kind();
  const bool ok = kind == 'f' ? (k == 'f' || k == 'i' || k == 'u') : (k == 'i' || k == 'u');
  if (!ok)
    throw py::type_error(std::string(name) + " must have " + (kind == 'f' ? "a floating" : "an integer") +
                         " dtype, not " + std::string(py::str(a.dtype())));
  if (a.ndim() != 2 || a.shape(1) != static_cast<py::ssize_t>(K))
    throw py::value_error(std::string(name) + " must have shape (n, " + std::to_string(K) + "), not " +
                          std::string(py::str(py::tuple(py::cast(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()))))));
  auto c = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<std::array<T, K>> out(static_cast<std::size_t>(c.shape(0)));
  if (!out.empty()) std::memcpy(out.data(), c.data(), out.size() * sizeof(std::array<T, K>));
  return out;
}

// Any tool's uv map as four arrays, checked (with the GIL held) and made
// into a UvMap (without it).
struct ArraysMap {
  std::vector<std::array<double, 3>> v;
  std::vector<std::array<std::int64_t, 3>> f;
  std::vector<std::array<double, 2>> uv;
  std::vector<std::array<std::int64_t, 3>> fuv;
  ArraysMap(const py::object& V, const py::object& F, const py::object& UV, const py::object& FUV)
      : v(rows<double, 3>(V, "V", 'f')), f(rows<std::int64_t, 3>(F, "F", 'i')), uv(rows<double, 2>(UV, "UV", 'f')),
        fuv(rows<std::int64_t, 3>(FUV, "FUV", 'i')) {}
  UvMap map() const { return uv_map_from_arrays(v, f, uv, fuv, "arrays"); }
};

// A path as Python code gives one: str, bytes or any os.PathLike
// (pathlib.Path), in the file system's encoding (os.fsencode). A NUL byte
// would silently cut the path short in the C library: ValueError.
std::string path_arg(const py::object& p, const char* what) {
  const py::bytes b = py::module_::import("os").attr("fsencode")(p);
  std::string s = b;
  if (s.find('\0') != std::string::npos) throw py::value_error(std::string(what) + " contains a NUL byte");
  if (s.empty()) throw py::value_error(std::string(what) + " is empty");
  return s;
}

py::object json_loads(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// What texture() returns: the map as arrays and its certificate.
struct PyMap {
  py::array_t<double> uv, points;
  py::array_t<std::int64_t> fuv, vertex_of_uv, point_of_uv, input_face;
  bool on_input_mesh = false;
  py::object certificate;
  bool exact_side = false;
  py::dict files;  // write_texture: what it wrote, by kind
};


// A certified map as arrays (moved out of cutfold.hpp's Map), with its
// certificate's text as a dict.
PyMap py_map(Map&& m) {
  PyMap out;
  out.input_face = owned(std::move(m.input_face));
  out.on_input_mesh = m.on_input_mesh;
  out.exact_side = m.needs_exact_side_file;
  out.uv = owned(std::move(m.uv));
  out.points = owned(std::move(m.points));
  out.fuv = owned(std::move(m.fuv));
  out.vertex_of_uv = owned(std::move(m.vertex_of_uv));
  out.point_of_uv = owned(std::move(m.point_of_uv));
  out.certificate = json_loads(m.certificate_json);
  for (const auto& [kind, path] : m.files) out.files[kind.c_str()] = path;
  return out;
}

PyMap py_map(const ConnectedMesh& mesh, const UnfoldResult& r, const std::string& cert) {
  return py_map(map_of(mesh, r, cert));
}

// What patch() returns: the net, the surface over it and the report.
struct PyPatch {
  int grid = 0;
  py::array_t<double> net, net_bary, points, normals;
  py::array_t<std::int64_t> net_face, faces;
  py::object report;
  PyMap map;
};

// What morph() returns: the common refinement (one connectivity, a point on
// A and on B per vertex), the frames and the verified correspondence.
struct PyMorph {
  py::array_t<double> uv, on_a, on_b, bary_a, bary_b;
  py::array_t<std::int64_t> triangles, face_a, face_b, frame_triangles;
  py::list frames;
  py::object report;
  PyMap a, b;
  std::shared_ptr<const Correspondence> correspondence;  // complete (its vertices too), for write_correspondence
};

std::vector<std::array<std::int64_t, 3>> index_rows(const std::vector<std::array<std::uint32_t, 3>>& t) {
  std::vector<std::array<std::int64_t, 3>> out(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) out[i] = {t[i][0], t[i][1], t[i][2]};
  return out;
}

// The error classes: one base, cutfold.Error, and a subclass per ErrorKind, which C++ errors are translated to.
void register_errors(py::module_& m) {
  // One base class, the kinds as subclasses (cutfold::ErrorKind).
  static py::exception<Error> base(m, "Error");
  static std::map<ErrorKind, py::object> kinds;
  const std::vector<std::pair<ErrorKind, const char*>> names{
      {ErrorKind::Io, "IoError"}, {ErrorKind::Parse, "ParseError"}, {ErrorKind::NonFinite, "NonFiniteError"},
      {ErrorKind::BadIndex, "BadIndexError"}, {ErrorKind::DegenerateFace, "DegenerateFaceError"},
      {ErrorKind::NotManifold, "NotManifoldError"}, {ErrorKind::NonOrientable, "NonOrientableError"},
      {ErrorKind::HasBoundary, "HasBoundaryError"}, {ErrorKind::NotConnected, "NotConnectedError"},
      {ErrorKind::Empty, "EmptyError"}, {ErrorKind::Unsupported, "UnsupportedError"},
      {ErrorKind::NotCertified, "NotCertifiedError"}, {ErrorKind::Internal, "InternalError"}};
  for (const auto& [k, n] : names) {
    // IoError is an OSError too, so `except OSError` catches it.
    py::object bases = k == ErrorKind::Io ? py::object(py::make_tuple(base, py::handle(PyExc_OSError)))
                                          : py::object(base);
    py::object cls = py::reinterpret_steal<py::object>(
        PyErr_NewException((std::string("cutfold.") + n).c_str(), bases.ptr(), nullptr));
    if (!cls) throw py::error_already_set();
    cls.attr("kind") = kind_name(k);
    m.attr(n) = cls;
    kinds[k] = cls;
  }
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      PyErr_SetString(kinds.at(e.kind()).ptr(), e.what());
    }
  });
}

// Reading a mesh file into arrays.
void def_load(py::module_& m) {
  m.def(
      "load",
      [](const py::object& path_object) {
        const std::string path = path_arg(path_object, "path");
        MeshArrays a;
        {
          py::gil_scoped_release nogil;
          a = load_mesh(path);
        }
        return py::make_tuple(owned(std::move(a.V)), owned(std::move(a.F)));
      },
      py::arg("path"),
      "Reads OFF, OBJ, PLY or STL: (V, F), float64 (n, 3) positions and int64 (m, 3) triangles, validated "
      "(cutfold.Error subclasses name the problem and where).");
}

// The certified map (Map) and texture().
void def_texture(py::module_& m) {
  py::class_<PyMap>(m, "Map", "A certified map: uv per disc vertex, fuv per face, and the certificate")
      .def_readonly("uv", &PyMap::uv, "float64 (N, 2): the written doubles, one row per disc vertex")
      .def_readonly("fuv", &PyMap::fuv,
                    "int64 (M, 3): each face's rows of uv, counter-clockwise; when on_input_mesh, row k is the input "
                    "F's face k, corner for corner (vertex_of_uv[fuv] == F), so certify(V, F, uv, fuv) judges it")
      .def_readonly("input_face", &PyMap::input_face,
                    "int64 (M,): the row of the input F each face lies in (a split chord's faces share their face's)")
      .def_readonly("on_input_mesh", &PyMap::on_input_mesh,
                    "bool: no chord was split, so the map is on the input mesh itself (uv per corner of F)")
      .def_readonly("vertex_of_uv", &PyMap::vertex_of_uv,
                    "int64 (N,): the row of the input V each uv row sits on, -1 for points cutfold added")
      .def_readonly("points", &PyMap::points, "float64 (P, 3): the surface points (V's used rows, then added ones)")
      .def_readonly("point_of_uv", &PyMap::point_of_uv, "int64 (N,): the row of points each uv row sits on")
      .def_readonly("certificate", &PyMap::certificate, "dict: what NAME.certificate.json holds")
      .def_readonly("needs_exact_side_file", &PyMap::exact_side,
                    "True when only exact coordinates certify (uv are their nearest doubles)")
      .def_readonly("files", &PyMap::files,
                    "dict: the files write_texture wrote, by kind ('obj', 'mtl', 'texture', 'certificate', "
                    "'picture', 'drawing_picture', and 'glb', 'exact_uv', 'faces' when written); empty from texture()");

  m.def(
      "texture",
      [](const py::object& V, const py::object& F, const std::string& drawing, const std::string& boundary,
         const std::string& cut, const std::string& weights) {
        const MeshArrays mesh{rows<double, 3>(V, "V", 'f'), rows<std::int64_t, 3>(F, "F", 'i')};
        const MapOptions o{drawing, boundary, cut, weights};
        unfold_options(o);  // bad names raise ValueError before any work
        Map m;
        {
          py::gil_scoped_release nogil;
          m = map_to_square(mesh, o);
        }
        return py_map(std::move(m));
      },
      py::arg("V"), py::arg("F"), py::arg("drawing") = "optimized", py::arg("boundary") = "square",
      py::arg("cut") = "short-loops", py::arg("weights") = "",
      "Maps the surface (V, F) onto the unit square, certified (as `cutfold texture`, writing nothing).");

  m.def(
      "write_texture",
      [](const py::object& V, const py::object& F, const py::object& out_dir, const std::string& name,
         const std::string& drawing, const std::string& boundary, const std::string& cut, const std::string& weights,
         const py::object& image, int picture_size) {
        const MeshArrays mesh{rows<double, 3>(V, "V", 'f'), rows<std::int64_t, 3>(F, "F", 'i')};
        const std::string dir = path_arg(out_dir, "out_dir");
        TextureFiles files{MapOptions{drawing, boundary, cut, weights}, name,
                           image.is_none() ? std::string() : path_arg(image, "image"), picture_size};
        Map m;
        {
          py::gil_scoped_release nogil;
          m = write_texture(mesh, dir, files);
        }
        return py_map(std::move(m));
      },
      py::arg("V"), py::arg("F"), py::arg("out_dir"), py::arg("name") = "mesh", py::arg("drawing") = "optimized",
      py::arg("boundary") = "square", py::arg("cut") = "short-loops", py::arg("weights") = "",
      py::arg("image") = py::none(), py::arg("picture_size") = 600,
      "Maps the surface (V, F) as texture() does and writes what `cutfold texture` writes into out_dir (a str or "
      "path-like, created): NAME.obj, its MTL and texture image, NAME.certificate.json, NAME.png, NAME.drawing.png "
      "and .svg, NAME.glb when the float32 uv certify, the exact side file or the faces file when needed; all "
      "together or nothing. image: a PNG to map (default the checkerboard). Returns the Map, its `files` the paths "
      "written. Raises NotCertifiedError (only the certificate is written), IoError for an unwritable folder or a "
      "target that is an input, ValueError for bad options.");
}

// The exact verdict on any tool's map.
void def_certify(py::module_& m) {
  m.def(
      "certify",
      [](const py::object& V, const py::object& F, const py::object& UV, const py::object& FUV,
         const std::optional<double>& gutter, int texture_size) {
        if (gutter && (!std::isfinite(*gutter) || *gutter < 0))
          throw py::value_error("certify: gutter must be a number of texels >= 0");
        if (texture_size < 1) throw py::value_error("certify: texture_size must be at least 1");
        ArraysMap a(V, F, UV, FUV);
        UvMapVerdict verdict;
        std::optional<GutterVerdict> atlas;
        {
          py::gil_scoped_release nogil;
          verdict = certify_uv_map(a.map());
          if (gutter) atlas = check_gutter(a.map(), verdict, *gutter, texture_size);
        }
        py::dict d;
        d["injective"] = verdict.injective;
        d["arithmetic"] = verdict.arithmetic;
        d["faces"] = a.f.size();
        d["flipped"] = verdict.flipped;
        d["zero_area"] = verdict.zero_area;
        d["overlapping_pairs"] = verdict.overlapping_pairs;
        d["pairs_capped"] = verdict.pairs_capped;
        d["charts"] = verdict.charts.size();
        if (atlas) {
          py::dict g;
          g["held"] = atlas->ok;
          g["texels"] = atlas->texels;
          g["texture_size"] = atlas->texture_size;
          g["close_pairs"] = atlas->close_pairs;
          g["pairs_capped"] = atlas->pairs_capped;
          g["closest_texels"] = atlas->closest_texels;  // inf: no two charts within search_texels
          g["search_texels"] = atlas->search_texels;
          py::list w;
          for (const auto& p : atlas->witnesses) w.append(py::make_tuple(p[0], p[1]));
          g["witnesses"] = w;
          d["gutter"] = g;
        }
        return d;
      },
      py::arg("V"), py::arg("F"), py::arg("UV"), py::arg("FUV"), py::arg("gutter") = py::none(),
      py::arg("texture_size") = 1024,
      "The exact injectivity verdict on any tool's uv map (as `cutfold certify`); with gutter (texels at "
      "texture_size pixels), also the atlas verdict of `cutfold certify --gutter` under 'gutter'. Raises "
      "ValueError for a negative gutter or a texture size below 1.");
}

// The quality report, of a Map or of any tool's map.
void def_quality(py::module_& m) {
  m.def(
      "quality", [](const PyMap& map) { return map.certificate["quality"]; }, py::arg("map"),
      "The quality report of a map texture() returned (Sander's L2 and Linf stretch, area and angle distortion, ...).");
  m.def(
      "quality",
      [](const py::object& V, const py::object& F, const py::object& UV, const py::object& FUV) {
        ArraysMap a(V, F, UV, FUV);
        QualityReport q;
        {
          py::gil_scoped_release nogil;
          q = measure_quality(a.map());
        }
        return json_loads(quality_text(q));
      },
      py::arg("V"), py::arg("F"), py::arg("UV"), py::arg("FUV"),
      "The quality report of any tool's uv map (as `cutfold certify --quality`): the same measures, in doubles.");
}

// Section 4: Patch and patch().
void def_patch(py::module_& m) {
  py::class_<PyPatch>(m, "Patch", "A control net placed through the certified map, and the surface over it")
      .def_readonly("grid", &PyPatch::grid, "N: control points per side")
      .def_readonly("net", &PyPatch::net, "float64 (N*N, 3): control point (i, j) at row j*N + i, grid point (i, j)/(N-1)")
      .def_readonly("net_face", &PyPatch::net_face, "int64 (N*N,): the map's face (row of map.fuv) holding each grid point")
      .def_readonly("net_bary", &PyPatch::net_bary, "float64 (N*N, 3): its barycentric coordinates there (rounded)")
      .def_readonly("points", &PyPatch::points, "float64 (R*R, 3): the tessellated surface's samples")
      .def_readonly("normals", &PyPatch::normals, "float64 (R*R, 3): their unit normals")
      .def_readonly("faces", &PyPatch::faces, "int64 (T, 3): the tessellation's triangles on points")
      .def_readonly("report", &PyPatch::report, "dict: what NAME.patch.json holds (Hausdorff distances, spread, cut gap)")
      .def_readonly("map", &PyPatch::map, "the certified map the net was placed through");

  m.def(
      "patch",
      [](const py::object& V, const py::object& F, int grid, const std::string& surface, int resolution,
         const std::string& drawing, const std::string& cut, const std::string& weights) {
        auto v = rows<double, 3>(V, "V", 'f');
        auto f = rows<std::int64_t, 3>(F, "F", 'i');
        PatchOptions o;
        o.unfold = unfold_options(MapOptions{drawing, "square", cut, weights});
        o.grid = grid;
        o.resolution = resolution;
        static const std::map<std::string, PatchSurface> surfaces{
            {"interpolating", PatchSurface::Interpolating}, {"bspline", PatchSurface::BSpline},
            {"bezier", PatchSurface::Bezier}};
        const auto k = surfaces.find(surface);
        if (k == surfaces.end()) throw py::value_error("surface must be one of interpolating, bspline, bezier");
        o.surface = k->second;
        std::unique_ptr<ConnectedMesh> mesh;
        std::unique_ptr<PatchResult> run;
        std::string cert;
        {
          py::gil_scoped_release nogil;
          mesh = std::make_unique<ConnectedMesh>(mesh_from_arrays(v, f, "arrays"));
          run = std::make_unique<PatchResult>(make_patch(*mesh, o, "arrays"));
          TextureOptions to;
          to.unfold = o.unfold;
          cert = certificate_text(*mesh, run->result, to);
        }
        PyPatch out;
        out.grid = grid;
        std::vector<std::int64_t> face(run->net.face.begin(), run->net.face.end());
        out.net = owned(std::move(run->net.points));
        out.net_face = owned(std::move(face));
        out.net_bary = owned(std::move(run->net.bary));
        out.points = owned(std::move(run->surface.points));
        out.normals = owned(std::move(run->surface.normals));
        out.faces = owned(index_rows(run->surface.faces));
        out.report = json_loads(run->json);
        out.map = py_map(*mesh, run->result, cert);
        return out;
      },
      py::arg("V"), py::arg("F"), py::arg("grid") = 70, py::arg("surface") = "interpolating", py::arg("resolution") = 0,
      py::arg("drawing") = "optimized", py::arg("cut") = "short-loops", py::arg("weights") = "",
      "Section 4: an N x N control net through the certified map and the surface over it (as `cutfold patch`, "
      "writing nothing). resolution 0: 3 (N - 1) + 1 samples per side.");
}

// morph()'s keyword arguments as MorphOptions; ValueError for a bad one.
MorphOptions morph_options(int frames, const std::string& normals, const std::string& drawing, const std::string& cut,
                           const std::string& weights, bool fit_b, int threads, const py::object& landmarks,
                           const std::string& seams, const std::string& align, int composed_iterations,
                           double max_refinement_growth) {
  MorphOptions o;
  o.unfold = unfold_options(MapOptions{drawing, "square", cut, weights});
  o.frames = frames;
  if (seams != "consistent" && seams != "independent")
    throw py::value_error("seams must be 'consistent' or 'independent'");
  o.seams = seams == "independent" ? SeamMode::Independent : SeamMode::Consistent;
  if (align != "auto" && align != "landmarks" && align != "box" && align != "none")
    throw py::value_error("align must be 'auto', 'landmarks', 'box' or 'none'");
  o.align = fit_b || align == "box" ? Alignment::Box
            : align == "landmarks"  ? Alignment::Landmarks
            : align == "none"       ? Alignment::None
                                    : Alignment::Auto;
  if (!landmarks.is_none())
    for (const auto& p : rows<std::int64_t, 2>(landmarks, "landmarks", 'i')) o.landmarks.pairs.push_back({p[0], p[1]});
  o.threads = threads;
  if (composed_iterations < 0) throw py::value_error("composed_iterations must be 0 or more");
  o.composed.iterations = composed_iterations;
  if (!(max_refinement_growth >= 0)) throw py::value_error("max_refinement_growth must be 0 or more");
  o.max_refinement_growth = max_refinement_growth;
  if (normals != "frames" && normals != "linear") throw py::value_error("normals must be 'frames' or 'linear'");
  o.normals = normals == "linear" ? NormalInterpolation::Linear : NormalInterpolation::Frames;
  return o;
}

// A morph run as Python arrays: the refinement, the frames, both maps, the
// report; only the correspondence outlives the run (the maps, the overlay
// and the refinement's other tables are freed with it).
PyMorph py_morph(const ConnectedMesh& a, const ConnectedMesh& b, MorphResult& run, const std::string& cert_a,
                 const std::string& cert_b) {
  PyMorph out;
  const auto& rv = run.refinement.vertices;
  std::vector<std::int64_t> face_a(rv.size()), face_b(rv.size());
  std::vector<std::array<double, 3>> bary_a(rv.size()), bary_b(rv.size());
  for (std::size_t i = 0; i < rv.size(); ++i) {
    face_a[i] = rv[i].face_a;
    face_b[i] = rv[i].face_b;
    for (int k = 0; k < 3; ++k) bary_a[i][k] = rv[i].bary_a[k].get_d(), bary_b[i][k] = rv[i].bary_b[k].get_d();
  }
  out.uv = owned(std::vector<std::array<double, 2>>(run.overlay.uv));
  out.on_a = owned(std::vector<std::array<double, 3>>(run.refinement.on_a));
  out.on_b = owned(std::vector<std::array<double, 3>>(run.refinement.on_b));
  out.triangles = owned(index_rows(run.refinement.triangles));
  out.frame_triangles = owned(index_rows(run.closed.triangles));
  out.face_a = owned(std::move(face_a));
  out.face_b = owned(std::move(face_b));
  out.bary_a = owned(std::move(bary_a));
  out.bary_b = owned(std::move(bary_b));
  for (MorphFrame& f : run.frames) out.frames.append(py::make_tuple(owned(std::move(f.points)), owned(std::move(f.normals))));
  run.frames.clear();
  out.report = json_loads(run.json);
  out.a = py_map(a, run.a, cert_a);
  out.b = py_map(b, run.b, cert_b);
  // Only the correspondence outlives the call (the maps, the overlay
  // and the refinement's other tables are freed with the run).
  auto corr = std::make_shared<Correspondence>(std::move(run.correspondence_file));
  corr->vertices = std::move(run.refinement.vertices);
  out.correspondence = std::move(corr);
  return out;
}

// Section 5: Morph and morph().
void def_morph(py::module_& m) {
  py::class_<PyMorph>(m, "Morph", "Two certified maps, their common refinement, frames and the verified correspondence")
      .def_readonly("uv", &PyMorph::uv, "float64 (P, 2): the overlay's points in the square (doubles near the exact ones)")
      .def_readonly("on_a", &PyMorph::on_a, "float64 (P, 3): each refinement vertex on A (modified-A)")
      .def_readonly("on_b", &PyMorph::on_b, "float64 (P, 3): the same vertex on B (modified-B)")
      .def_readonly("triangles", &PyMorph::triangles, "int64 (T, 3): the refinement's triangles, shared by A and B")
      .def_readonly("frame_triangles", &PyMorph::frame_triangles,
                    "int64 (T, 3): the frames' triangles, on the frames' vertices (a seamless morph welds each seam "
                    "vertex with its twin, so the frames are closed; otherwise the same as triangles)")
      .def_readonly("face_a", &PyMorph::face_a, "int64 (P,): the face of A's map (row of a.fuv) holding each vertex")
      .def_readonly("bary_a", &PyMorph::bary_a, "float64 (P, 3): its barycentric coordinates there (rounded)")
      .def_readonly("face_b", &PyMorph::face_b, "int64 (P,): the same in B's map")
      .def_readonly("bary_b", &PyMorph::bary_b, "float64 (P, 3)")
      .def_readonly("frames", &PyMorph::frames,
                    "list of (points, normals), float64 (N, 3) each, on frame_triangles' vertices: A first, B last")
      .def_readonly("report", &PyMorph::report, "dict: what NAME.morph.json holds (verdicts, overlay counts, claims)")
      .def_readonly("a", &PyMorph::a, "A's certified map")
      .def_readonly("b", &PyMorph::b, "B's certified map")
      .def(
          "write_correspondence",
          [](const PyMorph& self, const py::object& path_object) {
            const std::string path = path_arg(path_object, "path");
            py::gil_scoped_release nogil;
            write_correspondence(path, *self.correspondence);
          },
          py::arg("path"),
          "Writes the verified correspondence (exact rationals) for `cutfold verify-correspondence` to re-check.");

  m.def(
      "morph",
      [](const py::object& VA, const py::object& FA, const py::object& VB, const py::object& FB, int frames,
         const std::string& normals, const std::string& drawing, const std::string& cut, const std::string& weights,
         bool fit_b, int threads, const py::object& landmarks, const std::string& seams, const std::string& align,
         int composed_iterations, double max_refinement_growth) {
        auto va = rows<double, 3>(VA, "VA", 'f');
        auto fa = rows<std::int64_t, 3>(FA, "FA", 'i');
        auto vb = rows<double, 3>(VB, "VB", 'f');
        auto fb = rows<std::int64_t, 3>(FB, "FB", 'i');
        const MorphOptions o = morph_options(frames, normals, drawing, cut, weights, fit_b, threads, landmarks, seams,
                                             align, composed_iterations, max_refinement_growth);
        std::unique_ptr<ConnectedMesh> a, b;
        std::shared_ptr<MorphResult> run;
        std::string cert_a, cert_b;
        {
          py::gil_scoped_release nogil;
          a = std::make_unique<ConnectedMesh>(mesh_from_arrays(va, fa, "A"));
          b = std::make_unique<ConnectedMesh>(mesh_from_arrays(vb, fb, "B"));
          run = std::make_shared<MorphResult>(make_morph(*a, *b, o, "A-B"));
          TextureOptions to;
          to.unfold = o.unfold;
          cert_a = certificate_text(*a, run->a, to);
          cert_b = certificate_text(*b, run->b, to);
        }
        return py_morph(*a, *b, *run, cert_a, cert_b);
      },
      py::arg("VA"), py::arg("FA"), py::arg("VB"), py::arg("FB"), py::arg("frames") = 10, py::arg("normals") = "frames",
      py::arg("drawing") = "optimized", py::arg("cut") = "short-loops", py::arg("weights") = "", py::arg("fit_b") = false,
      py::arg("threads") = 2, py::arg("landmarks") = py::none(), py::arg("seams") = "consistent",
      py::arg("align") = "auto", py::arg("composed_iterations") = ComposedOptions{}.iterations,
      py::arg("max_refinement_growth") = MorphOptions{}.max_refinement_growth,
      "Section 5: both surfaces mapped to the square, the exact overlay, the common refinement and frames A to B, "
      "the correspondence verified independently (as `cutfold morph`, writing nothing). landmarks: int64 (n, 2), "
      "pairs of vertex indices of VA and VB the correspondence sends onto each other (none: an automatic set); "
      "seams: 'consistent' (closed genus-0 surfaces: cuts through the landmarks glued alike, a seamless map, closed "
      "frames on frame_triangles) or 'independent' (section 5's seamed map); align: 'auto', 'landmarks', 'box' or "
      "'none' (what moves B before interpolating); composed_iterations: seamless morphs, Newton steps at most of B's "
      "drawing against A's metric (lowers the composed map's distortion, every kept iterate certified; 0: off; "
      "report['composed_map']['optimization'] says what ran); max_refinement_growth: refuse (Unsupported) a common "
      "refinement estimated above this many times the maps' faces plus 100000 triangles (0: no bound). Raises ParseError for bad landmarks, ValueError for "
      "bad options.");
}

}  // namespace

PYBIND11_MODULE(cutfold, m) {
  m.doc() = "cutfold: certified bijective maps of triangulated surfaces onto the unit square";
  m.attr("__version__") = version();
  register_errors(m);
  def_load(m);
  def_texture(m);
  def_certify(m);
  def_quality(m);
  def_patch(m);
  def_morph(m);
}
