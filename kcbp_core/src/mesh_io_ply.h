// kcbp's own PLY reader (mesh_io_ply.cc), behind read_mesh. Not installed.
#pragma once
#include <string>

#include "kcbp/mesh_io.h"

namespace kcbp::detail {

// Appends the file's vertices and fanned faces to mesh; throws InputError naming the file and
// what is wrong with it.
void read_ply(const std::string& path, TriMesh& mesh);

}  // namespace kcbp::detail
