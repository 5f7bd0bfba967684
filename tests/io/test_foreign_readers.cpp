// What cutfold writes, read back by a reader that is not cutfold's
// (tinyobjloader, Debian's build in doubles): an OBJ of a mesh whose name
// has spaces and '#' finds its material and its texture, and its
// positions and uv are the certificate's doubles (within the few ulps by
// which tinyobjloader's own decimal parser, not correctly rounded, misses
// the nearest double; cutfold's readers are exact).
#include <gtest/gtest.h>

#include <tiny_obj_loader.h>

#include <cfloat>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cutfold/io/read_uv_map.hpp"
#include "validate_glb.hpp"

namespace fs = std::filesystem;

namespace {
int run(const std::string& args) { return std::system((std::string(CUTFOLD_CLI) + " " + args + " > /dev/null 2>&1").c_str()); }
}  // namespace

TEST(ForeignReaders, TinyObjLoaderOpensTheMaterialOfANameWithSpaces) {
  const fs::path dir = fs::temp_directory_path() / "cutfold-foreign";
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  const fs::path input = dir / "my cow #1.off";
  fs::copy_file(fs::path(CUTFOLD_DATA_DIR) / "cow.off", input);
  ASSERT_EQ(run("texture '" + input.string() + "' --picture-size 64 --out " + (dir / "out").string()), 0);
  const fs::path obj = dir / "out" / "my cow #1.obj";
  ASSERT_TRUE(fs::exists(obj));
  EXPECT_TRUE(fs::exists(dir / "out" / "my_cow__1.mtl"));
  EXPECT_TRUE(fs::exists(dir / "out" / "my_cow__1_texture.png"));

  tinyobj::ObjReaderConfig config;
  config.mtl_search_path = (dir / "out").string();
  config.triangulate = false;
  tinyobj::ObjReader reader;
  ASSERT_TRUE(reader.ParseFromFile(obj.string(), config)) << reader.Error();
  EXPECT_TRUE(reader.Warning().empty()) << reader.Warning();
  ASSERT_EQ(reader.GetMaterials().size(), 1u) << "the material was found";
  const std::string texture = reader.GetMaterials()[0].diffuse_texname;
  EXPECT_EQ(texture, "my_cow__1_texture.png");
  EXPECT_TRUE(fs::exists(dir / "out" / texture)) << "map_Kd names a file that exists";

  // Positions and uv against cutfold's own reading of the same file (the
  // certificate's doubles: texture checks them bit for bit when writing).
  const cutfold::UvMap ours = cutfold::read_uv_map(obj.string());
  const tinyobj::attrib_t& a = reader.GetAttrib();
  ASSERT_EQ(a.texcoords.size(), 2 * ours.uv.size());
  auto close = [](double x, double y) { return std::fabs(x - y) <= 8 * DBL_EPSILON * std::max(std::fabs(y), 1e-300); };
  for (std::size_t i = 0; i < ours.uv.size(); ++i) {
    ASSERT_PRED2(close, a.texcoords[2 * i], ours.uv[i][0]) << "vt " << i + 1;
    ASSERT_PRED2(close, a.texcoords[2 * i + 1], ours.uv[i][1]) << "vt " << i + 1;
  }
  ASSERT_EQ(a.vertices.size(), 3 * ours.positions.size());
  for (std::size_t i = 0; i < ours.positions.size(); ++i)
    for (int k = 0; k < 3; ++k) ASSERT_PRED2(close, a.vertices[3 * i + k], ours.positions[i][k]) << "v " << i + 1;
  std::size_t faces = 0;
  for (const auto& shape : reader.GetShapes()) faces += shape.mesh.num_face_vertices.size();
  EXPECT_EQ(faces, ours.polygon_count());
  fs::remove_all(dir);
}

// texture's NAME.glb, read back here from its bytes (its own small reader:
// the header, the JSON chunk, the accessors' float32 data): TEXCOORD_0 is
// the OBJ's vt exactly (the certified float32 values, no flip), POSITION
// the OBJ's v rounded to float32; and the Khronos validator reports no
// error and no warning.
TEST(ForeignReaders, TheTextureGlbHoldsTheCertifiedFloat32UvAndValidates) {
  const fs::path dir = fs::temp_directory_path() / "cutfold-glb-texture";
  fs::remove_all(dir);
  ASSERT_EQ(run("texture " + std::string(CUTFOLD_DATA_DIR) + "/cow.off --picture-size 64 --out " + dir.string()), 0);
  std::ifstream in(dir / "cow.glb", std::ios::binary);
  ASSERT_TRUE(in);
  const std::string glb((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GE(glb.size(), 28u);
  ASSERT_EQ(glb.substr(0, 4), "glTF");
  std::uint32_t json_length = 0, bin_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  ASSERT_EQ(glb.substr(16, 4), "JSON");
  const nlohmann::json j = nlohmann::json::parse(glb.substr(20, json_length));
  std::memcpy(&bin_length, glb.data() + 20 + json_length, 4);
  ASSERT_EQ(glb.substr(24 + json_length, 4), std::string("BIN\0", 4));
  const char* bin = glb.data() + 28 + json_length;
  auto floats = [&](int accessor, int width) {
    const auto& a = j["accessors"][accessor];
    const auto& v = j["bufferViews"][a["bufferView"].get<int>()];
    const std::size_t count = a["count"], offset = v["byteOffset"];
    std::vector<float> out(count * static_cast<std::size_t>(width));
    EXPECT_LE(offset + 4 * out.size(), bin_length);
    std::memcpy(out.data(), bin + offset, 4 * out.size());
    return out;
  };
  const auto& attributes = j["meshes"][0]["primitives"][0]["attributes"];
  const std::vector<float> uv = floats(attributes["TEXCOORD_0"], 2), pos = floats(attributes["POSITION"], 3);
  EXPECT_TRUE(j["materials"][0]["pbrMetallicRoughness"].contains("baseColorTexture"));
  const cutfold::UvMap obj = cutfold::read_uv_map((dir / "cow.obj").string());
  ASSERT_EQ(uv.size(), 2 * obj.uv.size()) << "one glTF vertex per vt";
  for (std::size_t i = 0; i < obj.uv.size(); ++i) {
    ASSERT_EQ(static_cast<double>(uv[2 * i]), obj.uv[i][0]) << "vt " << i + 1;
    ASSERT_EQ(static_cast<double>(uv[2 * i + 1]), obj.uv[i][1]) << "vt " << i + 1;
  }
  // Each glTF vertex is the OBJ position of a corner using that vt.
  std::vector<int> v_of_vt(obj.uv.size(), -1);
  for (std::size_t c = 0; c < obj.corner_vt.size(); ++c) v_of_vt[obj.corner_vt[c]] = static_cast<int>(obj.corner_v[c]);
  for (std::size_t i = 0; i < obj.uv.size(); ++i)
    for (int k = 0; k < 3; ++k)
      ASSERT_EQ(pos[3 * i + k], static_cast<float>(obj.positions[static_cast<std::size_t>(v_of_vt[i])][k]));
  const auto report = gltf_validator_report((dir / "cow.glb").string(), CUTFOLD_NODE_MODULES, CUTFOLD_SOURCE_DIR);
  if (!report)
    GTEST_SKIP() << "Node or the npm package gltf-validator is missing (scripts/setup.sh installs it where npm is available)";
  const std::string& out = report->out;
  EXPECT_NE(out.find("\"errors\":0,\"warnings\":0"), std::string::npos) << out;
  fs::remove_all(dir);
}
