#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <limits>

#include "cutfold/error.hpp"
#include "cutfold/mesh/soup.hpp"

using namespace cutfold;

namespace {
template <class E>
E expect_throw(const std::string& name, const std::string& bytes) {
  try {
    parse_polygon_soup(name, bytes);
  } catch (const E& e) {
    return e;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception: " << e.what();
    throw;
  }
  ADD_FAILURE() << "no exception for " << name;
  throw std::runtime_error("no exception");
}
}  // namespace

TEST(Readers, OffWithCommentsAndColours) {
  auto s = parse_polygon_soup("a.off",
                              "# comment\nCOFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 1 1 1 1\n0 1 0 1 1 1 1\n"
                              "0 0 1 1 1 1 1\n3 0 1 2 255 0 0\n4 0 1 2 3\n");
  ASSERT_EQ(s.points.size(), 4u);
  ASSERT_EQ(s.polygon_count(), 2u);
  EXPECT_EQ(s.polygon_size(1), 4u);
  EXPECT_EQ(s.polygon_line[0], 8);
  EXPECT_EQ(s.points[1][0], 1.0);
}

TEST(Readers, OffCountsOnHeaderLine) {
  auto s = parse_polygon_soup("a.off", "OFF 3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(s.polygon_count(), 1u);
}

TEST(Readers, HugeHeaderCountIsAnErrorNotAnAllocation) {
  auto e = expect_throw<ParseError>("big.off", "OFF\n4000000000 1 0\n0 0 0\n");
  EXPECT_EQ(e.where().line, 2);
  EXPECT_NE(std::string(e.what()).find("4000000000"), std::string::npos);
}

TEST(Readers, TruncatedOffNamesTheLine) {
  auto e = expect_throw<ParseError>("t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1\n");
  EXPECT_EQ(e.where().line, 5);
  EXPECT_NE(std::string(e.what()).find("vertex 2 has 2 values"), std::string::npos) << e.what();
  auto f = expect_throw<ParseError>("t.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_NE(std::string(f.what()).find("ends after 0 of 1 faces"), std::string::npos) << f.what();
}

TEST(Readers, BadIndexNamesFaceAndLine) {
  auto e = expect_throw<BadIndex>("i.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_EQ(e.where().line, 6);
  EXPECT_EQ(e.where().face, 0);
  EXPECT_EQ(e.where().vertex, 7);
}

TEST(Readers, GarbageNumber) {
  auto e = expect_throw<ParseError>("g.off", "OFF\n3 1 0\n0 0 0\n1 x 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(e.where().line, 4);
}

TEST(Readers, ObjWithSlashesAndNegativeIndices) {
  auto s = parse_polygon_soup("a.obj", "v 0 0 0\nv 1 0 0\nvt 0 0\nv 0 1 0\nf 1/1 2/1/3 -1\n# c\nl 1 2\n");
  ASSERT_EQ(s.polygon_count(), 1u);
  EXPECT_EQ(s.indices[2], 2u);
  EXPECT_EQ(s.polygon_line[0], 5);
}

TEST(Readers, ObjIndexZeroIsAnError) {
  auto e = expect_throw<ParseError>("z.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n");
  EXPECT_EQ(e.where().line, 4);
}

TEST(Readers, PlyAsciiAndBinaryAgree) {
  std::string header_tail =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  auto a = parse_polygon_soup("a.ply", "ply\nformat ascii 1.0\n" + header_tail + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  std::string bin = "ply\nformat binary_little_endian 1.0\n" + header_tail;
  float coords[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  bin.append(reinterpret_cast<const char*>(coords), sizeof coords);
  bin.push_back(3);
  std::int32_t idx[3] = {0, 1, 2};
  bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
  auto b = parse_polygon_soup("b.ply", bin);
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.indices, b.indices);
}

TEST(Readers, PlyBinaryCountBeyondFileIsAnError) {
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  expect_throw<ParseError>("c.ply", bin + std::string(12, '\0'));
}

TEST(Readers, StlBinaryWeldsCorners) {
  std::string s(80, ' ');
  std::uint32_t n = 2;
  s.append(reinterpret_cast<const char*>(&n), 4);
  float tri[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 0}};
  for (auto& t : tri) {
    s.append(reinterpret_cast<const char*>(t), sizeof t);
    s.append(2, '\0');
  }
  auto soup = parse_polygon_soup("a.stl", s);
  EXPECT_EQ(soup.points.size(), 4u);
  EXPECT_EQ(soup.welded_points, 2u);
}

TEST(Readers, StlBinarySizeMismatch) {
  std::string s(80, ' ');
  std::uint32_t n = 1000;
  s.append(reinterpret_cast<const char*>(&n), 4);
  s.append(50, '\0');
  expect_throw<ParseError>("m.stl", s);
}

TEST(Readers, StlAscii) {
  auto soup = parse_polygon_soup("a.stl",
                                 "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                 "endloop\nendfacet\nendsolid x\n");
  EXPECT_EQ(soup.polygon_count(), 1u);
}

TEST(Readers, UnknownExtension) { expect_throw<Unsupported>("a.xyz", "1 2 3"); }

TEST(Readers, MissingFileIsIoError) {
  EXPECT_THROW(read_polygon_soup("/nonexistent/file.off"), IoError);
}

TEST(Readers, BinaryOffAgreesWithAscii) {
  std::string bin = "OFF BINARY\n";
  auto put_i = [&](std::int32_t v) {
    unsigned char b[4];
    std::memcpy(b, &v, 4);
    std::reverse(b, b + 4);  // big endian on a little-endian machine
    bin.append(reinterpret_cast<char*>(b), 4);
  };
  auto put_f = [&](float v) {
    std::int32_t i;
    std::memcpy(&i, &v, 4);
    put_i(i);
  };
  put_i(3);
  put_i(1);
  put_i(0);
  for (float c : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put_f(c);
  put_i(3);
  put_i(0);
  put_i(1);
  put_i(2);
  put_i(0);  // no colour
  auto b = parse_polygon_soup("b.off", bin);
  auto a = parse_polygon_soup("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(a.points, b.points);
  EXPECT_EQ(a.indices, b.indices);
  // Truncated: the face is cut short.
  EXPECT_THROW(parse_polygon_soup("t.off", bin.substr(0, bin.size() - 6)), ParseError);
}

// Issue: plain OFF with colours on vertex lines but no C prefix was read
// token by token, so the colour values became the next vertices' coordinates.
TEST(Readers, OffExtraValuesOnVertexLinesAreIgnoredWithOneNotice) {
  auto s = parse_polygon_soup("c.off",
                              "OFF\n4 4 0\n0 0 0 255 0 0\n1 0 0 0 255 0\n0 1 0 0 0 255\n0 0 1 9 9 9\n"
                              "3 0 2 1\n3 0 1 3\n3 1 2 3 200 10 10\n3 0 3 2\n");
  ASSERT_EQ(s.points.size(), 4u);
  EXPECT_EQ(s.points[3], (std::array<double, 3>{0, 0, 1}));
  ASSERT_EQ(s.polygon_count(), 4u);
  EXPECT_EQ(s.indices[6], 1u);  // the face with a colour keeps its indices
  ASSERT_EQ(s.notices.size(), 1u);
  EXPECT_NE(s.notices[0].find("4 vertex lines"), std::string::npos) << s.notices[0];
  EXPECT_NE(s.notices[0].find("line 3"), std::string::npos) << s.notices[0];
}

TEST(Readers, OffFaceLineWithTooFewIndicesNamesItsLine) {
  auto e = expect_throw<ParseError>("f.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n");
  EXPECT_EQ(e.where().line, 6);
  EXPECT_NE(std::string(e.what()).find("says 4 vertices but its line has 3"), std::string::npos) << e.what();
}

// Rhino writes long f lines continued with a trailing backslash.
TEST(Readers, ObjBackslashContinuesTheLine) {
  auto s = parse_polygon_soup("r.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 \\\r\n  4 3\n");
  ASSERT_EQ(s.polygon_count(), 1u);
  EXPECT_EQ(s.polygon_size(0), 4u);
  EXPECT_EQ(s.polygon_line[0], 5);
}

// Float-typed PLY indices holding NaN or 1e30 were cast with undefined
// behaviour; a float-typed list count is outside the PLY specification.
TEST(Readers, PlyFloatIndicesAndCountsAreCheckedBeforeConversion) {
  const std::string vertices =
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  float coords[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), 1e30f, 1.5f}) {
    std::string bin = "ply\nformat binary_little_endian 1.0\n" + vertices +
                      "element face 1\nproperty list uchar float vertex_indices\nend_header\n";
    bin.append(reinterpret_cast<const char*>(coords), sizeof coords);
    bin.push_back(3);
    float idx[3] = {0, 1, bad};
    bin.append(reinterpret_cast<const char*>(idx), sizeof idx);
    auto e = expect_throw<ParseError>("f.ply", bin);
    EXPECT_NE(std::string(e.what()).find("is not an integer"), std::string::npos) << e.what();
  }
  std::string counted = "ply\nformat binary_little_endian 1.0\n" + vertices +
                        "element face 1\nproperty list float int vertex_indices\nend_header\n";
  auto e = expect_throw<ParseError>("g.ply", counted);
  EXPECT_EQ(e.where().line, 8);
}

// One huge token, or control bytes, must not be echoed whole.
TEST(Readers, ErrorsQuoteAndTruncateWhatTheyShow) {
  std::string token(1 << 20, 'x');
  token[5] = '\x1b';
  auto e = expect_throw<ParseError>("h.obj", "v 0 0 " + token + "\n");
  const std::string msg = e.what();
  EXPECT_LT(msg.size(), 200u) << msg.substr(0, 300);
  EXPECT_EQ(msg.find('\x1b'), std::string::npos);
  EXPECT_NE(msg.find("\\x1b"), std::string::npos) << msg;
  EXPECT_NE(msg.find("..."), std::string::npos) << msg;
  EXPECT_EQ(quote_input("ab"), "'ab'");
  EXPECT_EQ(quote_input(std::string(100, 'a'), 80), "'" + std::string(80, 'a') + "'... (100 bytes)");
}

TEST(Readers, AFolderIsAnIoError) {
  for (const char* ext : {".off", ".obj"}) {
    std::string dir = ::testing::TempDir() + "cutfold-folder-input" + ext;
    std::filesystem::create_directories(dir);
    try {
      read_polygon_soup(dir);
      ADD_FAILURE() << "no error for a folder";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find("is a folder"), std::string::npos) << e.what();
    }
    std::filesystem::remove(dir);
  }
}

// Found by the fuzzer: a header ending at end_header without a newline read
// past the end of the text (std::out_of_range, not a cutfold::Error).
TEST(Readers, PlyHeaderEndingAtEndOfFile) {
  expect_throw<ParseError>("e.ply",
                           "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                           "property float z\nend_header");
}

// Found by libFuzzer: a PLY property name with raw bytes was echoed
// unquoted in "expected property NAME".
TEST(Readers, PlyPropertyNamesAreQuotedInMessages) {
  auto e = expect_throw<ParseError>("q.ply",
                                    "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\x16\xff\n"
                                    "property float y\nproperty float z\nend_header\nzz 0 0\n");
  for (unsigned char c : std::string(e.what())) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << e.what();
}

// A closed tetrahedron whose header counts 2 of its 4 faces: the extra
// faces are ignored as other readers do (CGAL's prim.off relies on it), but
// the soup says so, naming the line.
TEST(Readers, OffFacesBeyondTheHeaderCountAreNamed) {
  const std::string tet = "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n";
  const auto s = parse_polygon_soup("tet.off", tet);
  EXPECT_EQ(s.polygon_count(), 2u);
  ASSERT_EQ(s.notices.size(), 1u);
  EXPECT_NE(s.notices[0].find("line 9 and after"), std::string::npos) << s.notices[0];
  EXPECT_NE(s.notices[0].find("after the 2 faces the header declares"), std::string::npos) << s.notices[0];
  // Declared exactly: no notice.
  const auto exact = parse_polygon_soup("tet.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 1 2 3\n3 0 3 2\n\n# end\n");
  EXPECT_EQ(exact.polygon_count(), 4u);
  EXPECT_TRUE(exact.notices.empty());
}

// A link to a device is refused before anything is read (a link to
// /dev/zero once read 2 GB before running out of memory).
TEST(Readers, DevicesAndPipesAreRefusedBeforeReading) {
  const auto link = std::filesystem::temp_directory_path() / "cutfold-zero.off";
  std::filesystem::remove(link);
  std::filesystem::create_symlink("/dev/zero", link);
  try {
    read_polygon_soup(link.string());
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(link);
  EXPECT_THROW(read_polygon_soup("/dev/null"), IoError);
}

// OBJ indices are named as the file numbers them (from 1), and a negative
// index that counts back past the first vertex is an error naming it.
TEST(Readers, ObjIndicesAreNamedAsTheFileNumbersThem) {
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  const BadIndex e = expect_throw<BadIndex>("a.obj", v3 + "f 1 2 4\n");
  EXPECT_NE(std::string(e.what()).find("refers to vertex 4 (numbered from 1) but there are 3 vertices"), std::string::npos)
      << e.what();
  EXPECT_EQ(e.where().line, 4);
  const ParseError n = expect_throw<ParseError>("a.obj", v3 + "f 1 2 -4\n");
  EXPECT_NE(std::string(n.what()).find("-4 counts back past the first vertex: only 3"), std::string::npos) << n.what();
  EXPECT_EQ(n.where().line, 4);
  // Negative indices within range resolve to what they count back to.
  const auto s = parse_polygon_soup("a.obj", v3 + "f -3 -2 -1\n");
  ASSERT_EQ(s.polygon_count(), 1u);
  EXPECT_EQ(s.indices, (std::vector<std::uint32_t>{0, 1, 2}));
  // OFF numbers from 0, as its message says.
  const BadIndex o = expect_throw<BadIndex>("a.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n");
  EXPECT_NE(std::string(o.what()).find("refers to vertex 3 but there are 3 vertices"), std::string::npos) << o.what();
}
