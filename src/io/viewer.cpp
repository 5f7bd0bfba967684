// The viewer pages (viewer.hpp): an HTML skeleton, three.js and the page's
// script inlined, the result's data as JSON.
#include "cutfold/io/viewer.hpp"

#include <cstdlib>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cutfold/error.hpp"

#ifndef CUTFOLD_THREE_DIR
#define CUTFOLD_THREE_DIR "/usr/share/javascript/three"
#endif

namespace cutfold {
namespace {

const char* const kViewerScript =
#include "viewer_js.inc"
    ;

const char* const kThreeFiles[] = {"build/three.min.js", "examples/js/controls/OrbitControls.js"};

std::string three_dir() {
  const char* env = std::getenv("CUTFOLD_THREE_DIR");
  return env && *env ? std::string(env) : std::string(CUTFOLD_THREE_DIR);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Base64 (RFC 4648, with padding) of raw bytes.
std::string base64(const void* data, std::size_t size) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* p = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned a = p[i], b = i + 1 < size ? p[i + 1] : 0, c = i + 2 < size ? p[i + 2] : 0;
    const unsigned n = (a << 16) | (b << 8) | c;
    out += table[(n >> 18) & 63];
    out += table[(n >> 12) & 63];
    out += i + 1 < size ? table[(n >> 6) & 63] : '=';
    out += i + 2 < size ? table[n & 63] : '=';
  }
  return out;
}

// Arrays as the page decodes them (little-endian, as x86 and ARM hold them).
template <std::size_t N>
std::string floats(const std::vector<std::array<double, N>>& a) {
  std::vector<float> f;
  f.reserve(N * a.size());
  for (const auto& x : a)
    for (double c : x) f.push_back(static_cast<float>(c));
  return base64(f.data(), f.size() * sizeof(float));
}

std::string indices(const std::vector<std::array<std::uint32_t, 3>>& a) {
  return base64(a.data(), a.size() * sizeof(a[0]));
}

std::string html_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// JSON safe inside a <script> element: no '<' (so no "</script>"); JSON
// has '<' only inside strings, where \u003c means the same.
std::string script_json(const nlohmann::json& j) {
  const std::string text = j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    if (c == '<') out += "\\u003c";
    else out += c;
  }
  return out;
}

// Script text safe inside a <script> element.
std::string script_text(const std::string& js, const std::string& what) {
  if (js.find("</script") != std::string::npos)
    throw Unsupported(what + " holds \"</script\": it cannot be inlined in a page");
  return js;
}

nlohmann::json camera_json(const PictureView& c) {
  return {{"centre", c.centre}, {"from", c.from}, {"up", c.up}, {"radius", c.radius}};
}

nlohmann::json common(const std::string& kind, const std::string& title, const ViewerLegend& legend) {
  nlohmann::json j;
  j["kind"] = kind;
  j["title"] = title;
  nlohmann::json rows = nlohmann::json::array();
  for (const auto& [label, value] : legend) rows.push_back({label, value});
  j["legend"] = rows;
  return j;
}

// The page: the views its kind has, then the data, three.js and the script.
std::string page(const nlohmann::json& data, const std::string& body) {
  if (const std::string problem = viewer_library_problem(); !problem.empty()) throw Unsupported(problem);
  std::string out;
  out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" +
         html_escaped(data["title"].get<std::string>()) + "</title>\n<style>\n"
         "html, body { margin: 0; height: 100%; font: 13px sans-serif; color: #222; }\n"
         "body { display: flex; flex-direction: column; }\n"
         "header { padding: 6px 10px; border-bottom: 1px solid #ccc; display: flex; gap: 24px; align-items: flex-start; }\n"
         "h1 { font-size: 15px; margin: 2px 0; }\n"
         "#legend th { text-align: left; font-weight: normal; color: #555; padding-right: 8px; }\n"
         "#legend { border-collapse: collapse; font-size: 12px; }\n"
         "main { flex: 1; display: flex; min-height: 0; }\n"
         "#view3d, #view2d { flex: 1; min-width: 0; position: relative; overflow: hidden; }\n"
         "#view2d { border-left: 1px solid #ccc; }\n"
         "#view2d canvas { display: block; }\n"
         "aside { width: 260px; padding: 8px; border-left: 1px solid #ccc; overflow: auto; }\n"
         "aside label { display: block; margin: 4px 0; }\n"
         "#slider { width: 100%; }\n"
         "#faults li { cursor: pointer; margin: 3px 0; }\n"
         "#faults li:hover { color: #c00; }\n"
         "</style>\n</head>\n<body>\n<header><h1 id=\"title\"></h1><table id=\"legend\"></table></header>\n<main>\n" +
         body +
         "</main>\n<pre id=\"cutfold-state\" hidden>{}</pre>\n"
         "<script id=\"cutfold-data\" type=\"application/json\">" +
         script_json(data) + "</script>\n";
  for (const char* f : kThreeFiles) {
    const std::string path = three_dir() + "/" + f;
    out += "<script>\n" + script_text(read_file(path), path) + "\n</script>\n";
  }
  out += "<script>\n" + script_text(kViewerScript, "the viewer script") + "\n</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace

std::string viewer_library_problem() {
  for (const char* f : kThreeFiles) {
    const std::string path = three_dir() + "/" + f;
    std::ifstream in(path, std::ios::binary);
    if (!in)
      return "--viewer needs three.js (Debian's libjs-three): " + path +
             " cannot be read (set CUTFOLD_THREE_DIR to the folder holding build/three.min.js)";
  }
  return {};
}

std::string viewer_page(const TextureView& v) {
  nlohmann::json j = common("texture", v.title, v.legend);
  j["positions"] = floats(v.mesh->positions);
  j["faces"] = indices(v.mesh->position_faces);
  j["uv"] = floats(v.mesh->uv);
  j["uv_faces"] = indices(v.mesh->uv_faces);
  j["texture_png"] = base64(v.texture_png.data(), v.texture_png.size());
  j["fault_triangles"] = v.fault_triangles;
  j["square"] = true;
  j["camera"] = camera_json(v.camera);
  return page(j, "<div id=\"view3d\"></div>\n<div id=\"view2d\"></div>\n");
}

std::string viewer_page(const CertifyView& v) {
  nlohmann::json j = common("certify", v.title, v.legend);
  j["uv"] = floats(*v.uv);
  j["triangles"] = indices(*v.triangles);
  j["colours"] = base64(v.colours.data(), v.colours.size() * 3);
  nlohmann::json faults = nlohmann::json::array();
  for (const auto& f : v.faults) faults.push_back({{"text", f.text}, {"triangles", f.triangles}});
  j["faults"] = faults;
  j["fault_triangles"] = v.fault_triangles;
  j["square"] = false;
  return page(j, "<div id=\"view2d\"></div>\n<aside><b>faults</b> (click one to zoom to it)<ol id=\"faults\"></ol></aside>\n");
}

std::string viewer_page(const PatchView& v) {
  nlohmann::json j = common("patch", v.title, v.legend);
  j["positions"] = floats(v.object->positions);
  j["faces"] = indices(v.object->position_faces);
  j["patch_positions"] = floats(v.patch->positions);
  j["patch_faces"] = indices(v.patch->position_faces);
  j["grid"] = v.grid;
  j["net"] = floats(v.net);
  j["worst"] = v.worst;
  j["camera"] = camera_json(v.camera);
  return page(j, "<div id=\"view3d\"></div>\n<aside><div id=\"controls\"></div></aside>\n");
}

std::string viewer_page(const MorphView& v) {
  nlohmann::json j = common("morph", v.title, v.legend);
  j["positions_a"] = floats(*v.a);
  j["positions_b"] = floats(*v.b);
  j["triangles"] = indices(*v.triangles);
  j["normal_times"] = v.normal_times;
  nlohmann::json normals = nlohmann::json::object();
  for (const auto& [mode, frames] : v.normals) {
    nlohmann::json per_time = nlohmann::json::array();
    for (const auto& n : frames) per_time.push_back(floats(n));
    normals[mode] = per_time;
  }
  j["normals"] = normals;
  j["normal_mode"] = v.normal_mode;
  j["landmarks"] = v.landmarks;
  j["camera"] = camera_json(v.camera);
  return page(j, "<div id=\"view3d\"></div>\n<aside><b>A to B</b> <span id=\"t\"></span>"
                 "<input id=\"slider\" type=\"range\" min=\"0\" max=\"1\" step=\"0.001\" value=\"0\">"
                 "<div id=\"modes\"></div></aside>\n");
}

}  // namespace cutfold
