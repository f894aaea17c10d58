#include "kcbp/mesh_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdint>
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

// Reads `contents` as a file called `name`: the error must name the file and say `says`.
void expect_read_error(const std::string& name, const std::string& contents, const std::string& says) {
  test::TempFile file(name, contents);
  const std::string error = error_of(file.path);
  EXPECT_NE(error.find(says), std::string::npos) << error;
  EXPECT_NE(error.find(file.path), std::string::npos) << error;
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
  const auto expect_error = [](const std::string& contents, const std::string& says) { expect_read_error("bad.off", contents, says); };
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

// PLY in all three formats, with the properties exporters add (normals, colours, an extra
// element), integer coordinates and a quad: read by kcbp's own reader.
TEST(MeshIo, ReadsPlyInEveryFormat) {
  const std::string header_tail =
      "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\n"
      "element face 1\nproperty list uchar int vertex_indices\nelement material 1\nproperty double shine\nend_header\n";
  test::TempFile ascii("a.ply", "ply\nformat ascii 1.0\ncomment made by hand\n" + header_tail + "0 0 0 1\n1 0 0 2\n1 1 0 3\n0 1 0.5 4\n4 0 1 2 3\n0.5\n");
  const TriMesh a = read_mesh(ascii.path);
  ASSERT_EQ(a.vertices.size(), 4u);
  EXPECT_EQ(a.vertices[3], glm::dvec3(0, 1, 0.5));
  EXPECT_EQ(a.triangles.size(), 2u);  // the quad, fanned
  for (bool big : {false, true}) {
    std::string bin = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") + " 1.0\n" + header_tail;
    auto put = [&](const void* p, int n) {
      std::string b(static_cast<const char*>(p), n);
      if (big) std::reverse(b.begin(), b.end());
      bin += b;
    };
    const float v[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0.5f}};
    for (int i = 0; i < 4; ++i) {
      for (float c : v[i]) put(&c, 4);
      const uint8_t red = uint8_t(i);
      put(&red, 1);
    }
    const uint8_t four = 4;
    put(&four, 1);
    for (int32_t i = 0; i < 4; ++i) put(&i, 4);
    const double shine = 0.5;
    put(&shine, 8);
    test::TempFile binary(big ? "b.ply" : "l.ply", bin);
    const TriMesh b = read_mesh(binary.path);
    ASSERT_EQ(b.vertices.size(), 4u) << (big ? "big" : "little");
    EXPECT_EQ(b.vertices[3], glm::dvec3(0, 1, 0.5));
    EXPECT_EQ(b.triangles, a.triangles);
  }
  test::TempFile integer("i.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty int x\nproperty short y\nproperty char z\n"
                                  "element face 1\nproperty list uchar uint vertex_index\nend_header\n0 0 0\n1 0 -1\n0 1 0\n3 0 1 2\n");
  const TriMesh i = read_mesh(integer.path);
  ASSERT_EQ(i.vertices.size(), 3u);
  EXPECT_EQ(i.vertices[1], glm::dvec3(1, 0, -1));
  EXPECT_EQ(i.triangles.size(), 1u);
}

// CGAL 5.5's PLY reader trusted its header (an empty element list indexed, a null pointer on
// integer coordinates, any line 2 taken for the format, and a hang on a face claiming 4e9
// indices: found by the CI fuzz runs). Each bad file's error names the file and the problem.
TEST(MeshIo, PlyFilesAreCheckedBeforeTheyAreTrusted) {
  const auto expect_error = [](const std::string& contents, const std::string& says) { expect_read_error("bad.ply", contents, says); };
  const std::string vertices = "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string data = "0 0 0\n1 0 0\n0 1 0\n";
  expect_error("ply\n" + vertices + "end_header\n" + data,
               "line 2 must be 'format ascii|binary_little_endian|binary_big_endian 1.0', got 'element vertex 3'");
  expect_error("ply\nformat utf8 1.0\nend_header\n", "line 2 must be");
  expect_error("ply\nformat ascii 1.0\nproperty float x\nend_header\n", "'property' before any 'element'");
  expect_error("ply\nformat ascii 1.0\nelement junk 66666666666\nproperty float a\nend_header\n",
               "element 'junk' count must be an integer in [0, 2^28], got '66666666666'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 1RRR\nend_header\n", "got '1RRR'");
  expect_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nend_header\n0 0\n1 0\n0 1\n",
               "lacks an x, y or z property");
  expect_error("ply\nformat ascii 1.0\n" + vertices + "element face 1\nproperty list uint int vertex_indices\nend_header\n" + data +
                   "4000000000 0 1 2\n",
               "has length 4000000000, outside [0, 2^20]");
  expect_error("ply\nformat ascii 1.0\n" + vertices + "element face 1\nproperty list uchar int vertex_indices\nend_header\n" + data +
                   "3 0 1 7\n",
               "face 0 uses vertex 7");
  expect_error("ply\nformat ascii 1.0\n" + vertices + "element face 1\nproperty list uchar float vertex_indices\nend_header\n" + data +
                   "3 0 1 2\n",
               "must be of an integer type");
  expect_error("ply\nformat ascii 1.0\n" + vertices + "end_header\n0 0 0\n1 0 zero\n0 1 0\n", "expected a number for a property value, got 'zero'");
  expect_error("ply\nformat ascii 1.0\n" + vertices + "end_header\n0 0 0\n1 0 0\n0 1          \n", "the file ends before a property value");
  expect_error("ply\nformat ascii 1.0\n" + vertices + "end_header\n0 0 0\n1 0 0\n", "declares 3 items, more than the rest of the file holds");
  expect_error("ply\nformat binary_little_endian 1.0\nelement vertex 200000\nproperty float x\nproperty float y\nproperty float z\n"
               "end_header\n" + std::string(36, '\0'),
               "declares 200000 items, more than the rest of the file holds");
  expect_error("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n", "no 'end_header'");
  expect_error("ply\nformat ascii 1.0\nbogus line\nend_header\n", "unknown header line 'bogus line'");
}

// OBJ statements kcbp reads (v, f with i, i/t, i//n, i/t/n and negative references) and the
// faults it names. CGAL 5.5 dropped a face with an unreadable index without a word (the mesh
// silently lost a triangle) and read "4x" as 4.
TEST(MeshIo, ObjFacesAreCheckedReferenceByReference) {
  test::TempFile forms("forms.obj",
                       "# a comment\no tet\nv 0 0 0\nv 1 0 0 1.0\nv 0 1 0 0.5 0.5 0.5\nvt 0 0\nvn 0 0 1\nv 0 0 1\ng side\ns off\n"
                       "f 1/1 3/1 2/1\nf 1//1 2//1 4//1\nf 1/1/1 4/1/1 3/1/1\nf -3 -2 -1\nl 1 2\n");
  const TriMesh m = read_mesh(forms.path);
  ASSERT_EQ(m.vertices.size(), 4u);
  ASSERT_EQ(m.triangles.size(), 4u);
  EXPECT_EQ(m.triangles[3], (std::array<uint32_t, 3>{1, 2, 3}));  // -3 -2 -1 of four vertices
  const auto expect_error = [](const std::string& contents, const std::string& says) { expect_read_error("bad.obj", contents, says); };
  const std::string tet = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n";
  expect_error(tet + "f 1 2 3\nf 1 2 99999999999999999999999\n",
               "line 6 has a vertex reference '99999999999999999999999' that is not a nonzero integer");
  expect_error(tet + "f 1 2 4x\n", "reference '4x' that is not a nonzero integer");
  expect_error(tet + "f 0 1 2\n", "reference '0' that is not a nonzero integer");
  expect_error(tet + "f 1 2 5\n", "line 5: face uses vertex 5 but the file has 4 vertices");
  expect_error(tet + "f -1 -2 -5\n", "refers back 5 vertices with 4 read");
  expect_error("v 0 0\n", "vertex 0 (line 1) has fewer than 3 coordinates");
  expect_error("v 0 0 1e400\n", "vertex 0 (line 1) is not finite or not a number");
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
