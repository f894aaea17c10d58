#include "kcbp/mesh_io.h"

#include <gtest/gtest.h>

#include <cstring>

#include "kcbp/error.h"
#include "test_support.h"

namespace kcbp {
namespace {

const char* kTetraObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";

std::string error_of(const std::string& path) {
  try {
    read_mesh(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(MeshIo, ReadsObjOffPlyAndXyz) {
  test::TempFile obj("t.obj", kTetraObj);
  const TriMesh m = read_mesh(obj.path);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.vertices[1], glm::dvec3(1, 0, 0));
  test::TempFile off("t.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 1\n4 0 1 2 3\n3 0 1 3\n");
  const TriMesh o = read_mesh(off.path);
  EXPECT_EQ(o.vertices.size(), 4u);
  EXPECT_EQ(o.triangles.size(), 3u);  // the quad is fanned into two triangles
  test::TempFile ply("t.ply",
                     "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                     "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(ply.path).triangles.size(), 1u);
  test::TempFile xyz("t.xyz", "0 0 0\n1 0 0\n0 1 0\n0 0 1\n0.5 0.5 0.5\n");
  const TriMesh x = read_mesh(xyz.path);
  EXPECT_EQ(x.vertices.size(), 5u);
  EXPECT_TRUE(x.triangles.empty());
}

TEST(MeshIo, ReadsAsciiAndBinaryStl) {
  test::TempFile ascii("t.stl",
                       "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  EXPECT_EQ(read_mesh(ascii.path).triangles.size(), 1u);
  std::string bin(80, ' ');
  const uint32_t n = 2;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  const float tris[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 1}};
  for (const auto& t : tris) bin.append(reinterpret_cast<const char*>(t), 48), bin.append(2, '\0');
  test::TempFile binary("b.stl", bin);
  const TriMesh b = read_mesh(binary.path);
  EXPECT_EQ(b.triangles.size(), 2u);
}

TEST(MeshIo, ErrorsNameTheFileAndTheProblem) {
  EXPECT_NE(error_of("/nonexistent/file.obj").find("/nonexistent/file.obj: cannot open"), std::string::npos);
  test::TempFile unknown("t.abc", "whatever");
  EXPECT_NE(error_of(unknown.path).find("unknown format 'abc'"), std::string::npos);
  test::TempFile empty("empty.obj", "");
  EXPECT_NE(error_of(empty.path).find("empty.obj"), std::string::npos);
  test::TempFile garbage("g.off", "this is not an OFF file\n");
  EXPECT_NE(error_of(garbage.path).find("g.off"), std::string::npos);
  test::TempFile nan("nan.obj", "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 0 1\nf 1 2 3\n");
  const std::string e = error_of(nan.path);
  EXPECT_TRUE(e.find("vertex 2 is not finite") != std::string::npos || e.find("nan.obj") != std::string::npos) << e;
  test::TempFile range("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_NE(error_of(range.path).find("range.off"), std::string::npos);
}

// OFF files are read and checked by kcbp (CGAL's reader overflows on huge counts and indices).
TEST(MeshIo, OffHeadersAreCheckedFirst) {
  test::TempFile commented("c.off", "# a comment\nOFF # more\n# counts next\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n");
  EXPECT_EQ(read_mesh(commented.path).triangles.size(), 1u);
  // Each bad file's error names the file and says what is wrong.
  auto expect_error = [](const std::string& contents, const std::string& says) {
    test::TempFile file("bad.off", contents);
    const std::string error = error_of(file.path);
    EXPECT_NE(error.find(says), std::string::npos) << error;
    EXPECT_NE(error.find(file.path), std::string::npos) << error;
  };
  expect_error(std::string("OFF BINARY\n") + std::string(12, '\xff'), "binary OFF files are not supported");
  expect_error("OFF\n4000000000 1 0\n", "count 4000000000 is out of range");
  expect_error("OFF\n-4 1 0\n", "out of range");
  expect_error("OFF\nfour 1 0\n", "expected an integer count, got 'four'");
  // Face indices are checked as integers below the vertex count (CGAL cast huge ones to size_t).
  expect_error("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 66666666666666666666\n",
               "expected an integer vertex index of face 0, got '66666666666666666666'");
  expect_error("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 4\n", "vertex index of face 0 4 is out of range [0, 3]");
  expect_error("OFF\n4 1 0\n0 0 0\n1 0 0\n", "has fewer lines");
  expect_error("PLY\n4 1 0\n", "not an OFF file");
}

// CGAL reads line 2 of a PLY header as its format line, whatever it says: an element declared
// there was never declared, and the properties after it made CGAL index an empty list (found by
// the CI fuzz run). The header is checked as CGAL reads it.
TEST(MeshIo, PlyHeadersAreCheckedAsCgalReadsThem) {
  auto expect_error = [](const std::string& contents, const std::string& says) {
    test::TempFile file("bad.ply", contents);
    const std::string error = error_of(file.path);
    EXPECT_NE(error.find(says), std::string::npos) << error;
    EXPECT_NE(error.find(file.path), std::string::npos) << error;
  };
  expect_error("ply\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n",
               "line 2 must be 'format ascii|binary_little_endian|binary_big_endian 1.0', got 'element vertex 3'");
  expect_error("ply\nformat utf8 1.0\nend_header\n", "line 2 must be");
  expect_error("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "'property' before any 'element'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1\nproperty int x\nend_header\n1\n", "must be float or double");
}

TEST(MeshIo, WritesObjThatReadsBack) {
  test::TempFile out("w.obj", "");
  write_obj(out.path, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
  const TriMesh m = read_mesh(out.path);
  EXPECT_EQ(m.vertices.size(), 4u);
  EXPECT_EQ(m.triangles.size(), 4u);
}

}  // namespace
}  // namespace kcbp
