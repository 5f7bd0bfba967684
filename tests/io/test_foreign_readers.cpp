// What cutfold writes, read back by a reader that is not cutfold's
// (tinyobjloader, Debian's build in doubles): an OBJ of a mesh whose name
// has spaces and '#' finds its material and its texture, and its
// positions and uv are the certificate's doubles (within the few ulps by
// which tinyobjloader's own decimal parser, not correctly rounded, misses
// the nearest double; cutfold's readers are exact).
#include <gtest/gtest.h>

#include <tiny_obj_loader.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "cutfold/io/read_uv_map.hpp"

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
