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

}  // namespace

std::string glb_textured(const TexturedGlb& m) {
  const std::size_t n = m.positions.size();
  if (m.uv.size() != n || n == 0 || m.texture_png.empty())
    throw Unsupported("glb_textured: one uv per position (and some), and a texture, are needed");
  for (const auto& t : m.triangles)
    for (auto v : t)
      if (v >= n) throw Unsupported("glb_textured: a triangle names vertex " + std::to_string(v) + " of " + std::to_string(n));
  std::string bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  std::array<float, 3> lo{}, hi{};
  lo.fill(std::numeric_limits<float>::max());
  hi.fill(std::numeric_limits<float>::lowest());
  for (const auto& p : m.positions)
    for (int k = 0; k < 3; ++k) {
      const float y = static_cast<float>(p[k]);
      put_f32(bin, y);
      lo[k] = std::min(lo[k], y);
      hi[k] = std::max(hi[k], y);
    }
  views.push_back({{"buffer", 0}, {"byteOffset", 0}, {"byteLength", bin.size()}, {"target", 34962}});
  accessors.push_back({{"bufferView", 0}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}, {"min", lo}, {"max", hi}});
  std::size_t at = bin.size();
  for (const auto& q : m.uv)
    for (int k = 0; k < 2; ++k) {
      const float y = static_cast<float>(q[k]);
      if (static_cast<double>(y) != q[k]) throw Unsupported("glb_textured: a uv coordinate is not a float32 value");
      put_f32(bin, y);
    }
  views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bin.size() - at}, {"target", 34962}});
  accessors.push_back({{"bufferView", 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
  at = bin.size();
  for (const auto& t : m.triangles)
    for (auto v : t) put_u32(bin, v);
  views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bin.size() - at}, {"target", 34963}});
  accessors.push_back({{"bufferView", 2}, {"componentType", 5125}, {"count", 3 * m.triangles.size()}, {"type", "SCALAR"}});
  at = bin.size();
  bin += m.texture_png;
  views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", m.texture_png.size()}});
  while (bin.size() % 4) bin += '\0';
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
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", views},
      {"accessors", accessors}};
  return glb_container(j.dump(), std::move(bin));
}

std::string glb_morph(const MorphMesh& m, double seconds) {
  const std::size_t n = m.positions_a.size();
  if (m.normals_a.size() != n || m.positions_b.size() != n || m.normals_b.size() != n || n == 0)
    throw Unsupported("glb_morph: the two ends have different vertex counts (or none)");
  for (const auto& t : m.triangles)
    for (auto v : t)
      if (v >= n) throw Unsupported("glb_morph: a triangle names vertex " + std::to_string(v) + " of " + std::to_string(n));
  std::string bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  // One float32 VEC3 attribute per vertex from f(v); min/max of the float32 values.
  auto vec3 = [&](auto f, bool bounds) {
    const std::size_t offset = bin.size();
    std::array<float, 3> lo{}, hi{};
    lo.fill(std::numeric_limits<float>::max());
    hi.fill(std::numeric_limits<float>::lowest());
    for (std::size_t v = 0; v < n; ++v) {
      const std::array<double, 3> x = f(v);
      for (int k = 0; k < 3; ++k) {
        const float y = static_cast<float>(x[k]);
        put_f32(bin, y);
        lo[k] = std::min(lo[k], y);
        hi[k] = std::max(hi[k], y);
      }
    }
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}, {"target", 34962}});
    nlohmann::json a{{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC3"}};
    if (bounds) a["min"] = lo, a["max"] = hi;
    accessors.push_back(a);
    return accessors.size() - 1;
  };
  const auto pos = vec3([&](std::size_t v) { return m.positions_a[v]; }, true);
  const auto nor = vec3([&](std::size_t v) { return m.normals_a[v]; }, false);
  // Targets hold displacements of the float32 values, so base + target is B's float32 point.
  const auto dpos = vec3(
      [&](std::size_t v) {
        std::array<double, 3> d{};
        for (int k = 0; k < 3; ++k)
          d[k] = static_cast<double>(static_cast<float>(m.positions_b[v][k])) - static_cast<float>(m.positions_a[v][k]);
        return d;
      },
      true);
  const auto dnor = vec3(
      [&](std::size_t v) {
        std::array<double, 3> d{};
        for (int k = 0; k < 3; ++k) d[k] = m.normals_b[v][k] - m.normals_a[v][k];
        return d;
      },
      false);
  const bool textured = !m.uv.empty();
  if (textured && (m.uv.size() != n || m.texture_png.empty()))
    throw Unsupported("glb_morph: uv needs one point per vertex and a texture");
  std::size_t texcoord = 0, image_view = 0;
  if (textured) {
    const std::size_t at = bin.size();
    for (const auto& q : m.uv) put_f32(bin, static_cast<float>(q[0])), put_f32(bin, static_cast<float>(1.0 - q[1]));
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bin.size() - at}, {"target", 34962}});
    accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
    texcoord = accessors.size() - 1;
  }
  std::size_t offset = bin.size();
  for (const auto& t : m.triangles)
    for (auto v : t) put_u32(bin, v);
  views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", bin.size() - offset}, {"target", 34963}});
  accessors.push_back({{"bufferView", views.size() - 1},
                       {"componentType", 5125},
                       {"count", 3 * m.triangles.size()},
                       {"type", "SCALAR"}});
  const auto idx = accessors.size() - 1;
  offset = bin.size();
  put_f32(bin, 0.0f);
  put_f32(bin, static_cast<float>(seconds));
  views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 8}});
  accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"},
                       {"min", {0.0}}, {"max", {static_cast<float>(seconds)}}});
  const auto times = accessors.size() - 1;
  offset = bin.size();
  put_f32(bin, 0.0f);
  put_f32(bin, 1.0f);
  views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", 8}});
  accessors.push_back({{"bufferView", views.size() - 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}});
  const auto weights = accessors.size() - 1;
  if (textured) {
    while (bin.size() % 4) bin += '\0';
    offset = bin.size();
    bin += m.texture_png;
    views.push_back({{"buffer", 0}, {"byteOffset", offset}, {"byteLength", m.texture_png.size()}});
    image_view = views.size() - 1;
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
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", views},
      {"accessors", accessors}};
  if (textured) {
    j["materials"] = {{{"name", "the square's checkerboard"},
                       {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"metallicFactor", 0.0},
                                                 {"roughnessFactor", 1.0}}},
                       {"doubleSided", true}}};
    j["textures"] = {{{"source", 0}, {"sampler", 0}}};
    j["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9987}, {"wrapS", 33071}, {"wrapT", 33071}}};
    j["images"] = {{{"bufferView", image_view}, {"mimeType", "image/png"}}};
  }
  return glb_container(j.dump(), std::move(bin));
}

}  // namespace cutfold
