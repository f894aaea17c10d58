// kcbp's own OBJ reader (mesh_io_obj.cc), behind read_mesh. Not installed.
#pragma once
#include <string>

#include "kcbp/mesh_io.h"

namespace kcbp::detail {

// Appends the file's vertices and fanned faces to mesh; throws InputError naming the file, the
// line and what is wrong with it.
void read_obj(const std::string& path, TriMesh& mesh);

}  // namespace kcbp::detail
