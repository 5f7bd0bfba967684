// glb_morph. Layout of the binary chunk, each part 4-byte aligned:
//   positions A (float32 x 3 per vertex), normals A, position deltas,
//   normal deltas, with uv: texture coordinates (float32 x 2), then indices
//   (uint32 x 3 per triangle), animation times (2 float32), animation
//   weights (2 float32), with uv: the texture's PNG bytes.
#include "cutfold/io/write_gltf.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "cutfold/error.hpp"

namespace cutfold {
namespace {

void put_u32(std::string& s, std::uint32_t x) {
  char b[4];
  std::memcpy(b, &x, 4);  // glTF is little-endian, as this machine
  s.append(b, 4);
}

void put_f32(std::string& s, float x) {
  char b[4];
  std::memcpy(b, &x, 4);
  s.append(b, 4);
}

// The .glb container: header, the JSON chunk padded with spaces, the
// binary chunk padded with zeros.
std::string glb_container(std::string json, std::string bin) {
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string out;
  out += "glTF";
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  put_u32(out, static_cast<std::uint32_t>(json.size()));
  out += "JSON";
  out += json;
  put_u32(out, static_cast<std::uint32_t>(bin.size()));
  out.append("BIN\0", 4);
  out += bin;
  return out;
}

// The binary chunk being filled, with its buffer views and accessors: each
// add_* appends one part (4-byte aligned: every part is 4-byte items) and
// returns its accessor's (or, for raw bytes, its view's) index.
class GlbBuffer {
 public:
  std::string bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();

  // float32 VEC3 per point; with `bounds`, min and max of the float32 values.
  std::size_t add_vec3(const std::vector<std::array<double, 3>>& points, bool bounds) {
    const std::size_t at = bin.size();
    std::array<float, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<float>::max());
    hi.fill(std::numeric_limits<float>::lowest());
    for (const auto& x : points)
      for (int k = 0; k < 3; ++k) {
        const float y = static_cast<float>(x[k]);
        put_f32(bin, y);
        lo[k] = std::min(lo[k], y);
        hi[k] = std::max(hi[k], y);
      }
    nlohmann::json a = attribute(at, points.size(), "VEC3");
    if (bounds) a["min"] = lo, a["max"] = hi;
    accessors.push_back(a);
    return accessors.size() - 1;
  }
  // float32 VEC2 per point.
  std::size_t add_vec2(const std::vector<std::array<float, 2>>& points) {
    const std::size_t at = bin.size();
    for (const auto& q : points) put_f32(bin, q[0]), put_f32(bin, q[1]);
    accessors.push_back(attribute(at, points.size(), "VEC2"));
    return accessors.size() - 1;
  }
  // uint32 triangle indices.
  std::size_t add_indices(const std::vector<std::array<std::uint32_t, 3>>& triangles) {
    const std::size_t at = bin.size();
    for (const auto& t : triangles)
      for (auto v : t) put_u32(bin, v);
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bin.size() - at}, {"target", 34963}});
    accessors.push_back({{"bufferView", views.size() - 1},
                         {"componentType", 5125},
                         {"count", 3 * triangles.size()},
                         {"type", "SCALAR"}});
    return accessors.size() - 1;
  }
  // Two float32 scalars (an animation's times or weights).
  std::size_t add_scalars(float a, float b) {
    const std::size_t at = bin.size();
    put_f32(bin, a);
    put_f32(bin, b);
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", 8}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}});
    return accessors.size() - 1;
  }
  // Raw bytes (an image) in a view of their own; returns the view's index.
  std::size_t add_bytes(const std::string& bytes) {
    const std::size_t at = bin.size();
    bin += bytes;
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bytes.size()}});
    return views.size() - 1;
  }
  void align() {
    while (bin.size() % 4) bin += '\0';
  }

 private:
  // The view of the floats from `at` on, and an accessor on it.
  nlohmann::json attribute(std::size_t at, std::size_t count, const char* type) {
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bin.size() - at}, {"target", 34962}});
    return {{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", count}, {"type", type}};
  }
};

}  // namespace

std::string glb_textured(const TexturedGlb& m) {
  const std::size_t n = m.positions.size();
  if (m.uv.size() != n || n == 0 || m.texture_png.empty())
    throw Unsupported("glb_textured: one uv per position (and some), and a texture, are needed");
  for (const auto& t : m.triangles)
    for (auto v : t)
      if (v >= n) throw Unsupported("glb_textured: a triangle names vertex " + std::to_string(v) + " of " + std::to_string(n));
  GlbBuffer buf;
  buf.add_vec3(m.positions, true);  // accessor 0
  std::vector<std::array<float, 2>> uv;
  for (const auto& q : m.uv) {
    const std::array<float, 2> y{static_cast<float>(q[0]), static_cast<float>(q[1])};
    for (int k = 0; k < 2; ++k)
      if (static_cast<double>(y[k]) != q[k]) throw Unsupported("glb_textured: a uv coordinate is not a float32 value");
    uv.push_back(y);
  }
  buf.add_vec2(uv);                 // accessor 1
  buf.add_indices(m.triangles);     // accessor 2
  buf.add_bytes(m.texture_png);     // view 3
  buf.align();
  nlohmann::json j{
      {"asset", {{"version", "2.0"}, {"generator", m.generator}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "map"}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}, {"TEXCOORD_0", 1}}}, {"indices", 2}, {"mode", 4},
                                    {"material", 0}}}}}}},
      {"materials", {{{"name", "texture"},
                      {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0},
                                                {"roughnessFactor", 1.0}}},
                      {"doubleSided", true}}}},
      {"textures", {{{"source", 0}, {"sampler", 0}}}},
      {"samplers", {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}}},
      {"images", {{{"bufferView", 3}, {"mimeType", "image/png"}}}},
      {"buffers", {{{"byteLength", buf.bin.size()}}}},
      {"bufferViews", buf.views},
      {"accessors", buf.accessors}};
  return glb_container(j.dump(), std::move(buf.bin));
}

std::string glb_morph(const MorphMesh& m, double seconds) {
  const std::size_t n = m.positions_a.size();
  if (m.normals_a.size() != n || m.positions_b.size() != n || m.normals_b.size() != n || n == 0)
    throw Unsupported("glb_morph: the two ends have different vertex counts (or none)");
  for (const auto& t : m.triangles)
    for (auto v : t)
      if (v >= n) throw Unsupported("glb_morph: a triangle names vertex " + std::to_string(v) + " of " + std::to_string(n));
  GlbBuffer buf;
  const auto pos = buf.add_vec3(m.positions_a, true);
  const auto nor = buf.add_vec3(m.normals_a, false);
  // Targets hold displacements of the float32 values, so base + target is B's float32 point.
  std::vector<std::array<double, 3>> dp(n), dn(n);
  for (std::size_t v = 0; v < n; ++v)
    for (int k = 0; k < 3; ++k) {
      dp[v][k] = static_cast<double>(static_cast<float>(m.positions_b[v][k])) - static_cast<float>(m.positions_a[v][k]);
      dn[v][k] = m.normals_b[v][k] - m.normals_a[v][k];
    }
  const auto dpos = buf.add_vec3(dp, true);
  const auto dnor = buf.add_vec3(dn, false);
  const bool textured = !m.uv.empty();
  if (textured && (m.uv.size() != n || m.texture_png.empty()))
    throw Unsupported("glb_morph: uv needs one point per vertex and a texture");
  std::size_t texcoord = 0, image_view = 0;
  if (textured) {
    std::vector<std::array<float, 2>> uv;
    for (const auto& q : m.uv) uv.push_back({static_cast<float>(q[0]), static_cast<float>(1.0 - q[1])});
    texcoord = buf.add_vec2(uv);
  }
  const auto idx = buf.add_indices(m.triangles);
  const auto times = buf.add_scalars(0.0f, static_cast<float>(seconds));
  buf.accessors[times]["min"] = {0.0};
  buf.accessors[times]["max"] = {static_cast<float>(seconds)};
  const auto weights = buf.add_scalars(0.0f, 1.0f);
  if (textured) {
    buf.align();
    image_view = buf.add_bytes(m.texture_png);
  }
  nlohmann::json attributes{{"POSITION", pos}, {"NORMAL", nor}};
  if (textured) attributes["TEXCOORD_0"] = texcoord;
  nlohmann::json primitive{{"attributes", attributes},
                           {"indices", idx},
                           {"mode", 4},
                           {"targets", {{{"POSITION", dpos}, {"NORMAL", dnor}}}}};
  if (textured) primitive["material"] = 0;

  nlohmann::json j{
      {"asset", {{"version", "2.0"}, {"generator", "cutfold morph"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"name", "morph"}}}},
      {"meshes",
       {{{"primitives", {primitive}},
         {"weights", {0.0}},
         {"extras", {{"targetNames", {"B"}}}}}}},
      {"animations",
       {{{"name", "A to B"},
         {"samplers", {{{"input", times}, {"output", weights}, {"interpolation", "LINEAR"}}}},
         {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}}},
      {"buffers", {{{"byteLength", buf.bin.size()}}}},
      {"bufferViews", buf.views},
      {"accessors", buf.accessors}};
  if (textured) {
    j["materials"] = {{{"name", "the square's checkerboard"},
                       {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0},
                                                 {"roughnessFactor", 1.0}}},
                       {"doubleSided", true}}};
    j["textures"] = {{{"source", 0}, {"sampler", 0}}};
    j["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}};
    j["images"] = {{{"bufferView", image_view}, {"mimeType", "image/png"}}};
  }
  return glb_container(j.dump(), std::move(buf.bin));
}

}  // namespace cutfold
