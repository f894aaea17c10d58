// kcbp's own mesh readers behind read_mesh (mesh_io_cgal.cc), for the formats whose CGAL 5.5
// readers trusted their files (found by fuzzing): each appends the file's vertices and fanned
// faces to mesh and throws InputError naming the file and what is wrong with it. Not installed.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "kcbp/mesh_io.h"

namespace kcbp::detail {

void read_obj(const std::string& path, TriMesh& mesh);  // mesh_io_obj.cc
void read_ply(const std::string& path, TriMesh& mesh);  // mesh_io_ply.cc
void read_off(const std::string& path, TriMesh& mesh);  // mesh_io_off.cc

// A polygon of checked vertex indices as the triangles of a fan from its first vertex; one of
// fewer than 3 vertices carries no area and adds none.
template <class Index>
void append_fan(TriMesh& mesh, const std::vector<Index>& polygon) {
  for (size_t i = 1; i + 1 < polygon.size(); ++i)
    mesh.triangles.push_back({static_cast<uint32_t>(polygon[0]), static_cast<uint32_t>(polygon[i]), static_cast<uint32_t>(polygon[i + 1])});
}

}  // namespace kcbp::detail
