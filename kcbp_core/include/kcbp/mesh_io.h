// Reading meshes and point sets: OBJ, PLY (ASCII and binary) and ASCII OFF by kcbp itself
// (CGAL 5.5's readers of those hung, read out of bounds or dropped faces silently on hostile
// files: found by fuzzing), STL (binary and ASCII) and plain XYZ point files (one "x y z" per
// line) through CGAL's I/O.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

namespace kcbp {

struct TriMesh {
  std::vector<glm::dvec3> vertices;               // (V)
  std::vector<std::array<uint32_t, 3>> triangles; // (T) empty for a point set; polygons are fanned
  std::string name;                               // file name or caller-given name, used in messages
};

// Throws InputError naming the file on a missing or unreadable file, an unknown format, a file
// with no points, or an index out of range.
TriMesh read_mesh(const std::string& path);
// Writes vertices and faces (polygons) as OBJ.
void write_obj(const std::string& path, const std::vector<glm::dvec3>& vertices,
               const std::vector<std::vector<uint32_t>>& faces);

// Throws InputError naming `what` and the first vertex that is NaN or infinite.
void check_finite(const std::vector<glm::dvec3>& points, const std::string& what);

}  // namespace kcbp
