// Wavefront OBJ, read here rather than by CGAL 5.5, whose reader dropped a face with an index it
// could not read without a word (a mesh then silently lost a triangle) and took "4x" for 4.
//
// Read: "v x y z [w | r g b]" (the first three numbers), and "f" faces of vertex references
// "i", "i/t", "i//n", "i/t/n", with negative i counting back from the last vertex so far.
// Every coordinate must be a finite number and every reference an integer naming a vertex of
// the file; an error names the line. Texture and normal references, and every other statement
// (vt, vn, g, o, s, usemtl, mtllib, l, p, comments), are ignored.
#include "mesh_readers.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kcbp/error.h"

namespace kcbp::detail {

void read_obj(const std::string& path, TriMesh& mesh) {
  std::ifstream in(path, std::ios::binary);
  struct Face {
    std::vector<long long> refs;  // 0-based, resolved once every vertex is read
    size_t line;
  };
  std::vector<Face> faces;
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string kind;
    if (!(words >> kind)) continue;
    auto fail = [&](const std::string& why) {
      throw InputError(path + ": line " + std::to_string(number) + " " + why + ": '" + line + "'");
    };
    if (kind == "v") {
      auto bad_vertex = [&](const std::string& why) {
        throw InputError(path + ": vertex " + std::to_string(mesh.vertices.size()) + " (line " + std::to_string(number) + ") " + why +
                         ": '" + line + "'");
      };
      double c[3];
      for (double& x : c) {
        std::string w;
        if (!(words >> w)) bad_vertex("has fewer than 3 coordinates");
        char* end = nullptr;
        x = std::strtod(w.c_str(), &end);
        if (end == w.c_str() || *end != '\0' || !std::isfinite(x)) bad_vertex("is not finite or not a number");
      }
      mesh.vertices.push_back({c[0], c[1], c[2]});
    } else if (kind == "f") {
      Face face{{}, number};
      for (std::string ref; words >> ref;) {
        const std::string index = ref.substr(0, ref.find('/'));
        char* end = nullptr;
        errno = 0;
        const long long i = std::strtoll(index.c_str(), &end, 10);
        if (end == index.c_str() || *end != '\0' || errno != 0 || i == 0)
          fail("has a vertex reference '" + ref + "' that is not a nonzero integer");
        const long long known = static_cast<long long>(mesh.vertices.size());
        face.refs.push_back(i > 0 ? i - 1 : known + i);  // negative: relative to the vertices so far
        if (i < 0 && known + i < 0) fail("refers back " + std::to_string(-i) + " vertices with " + std::to_string(known) + " read");
      }
      faces.push_back(std::move(face));
    }
  }
  const long long nv = static_cast<long long>(mesh.vertices.size());
  for (const Face& face : faces) {
    for (long long r : face.refs)
      if (r >= nv)
        throw InputError(path + ": line " + std::to_string(face.line) + ": face uses vertex " + std::to_string(r + 1) +
                         " but the file has " + std::to_string(nv) + " vertices");
    append_fan(mesh, face.refs);
  }
}

}  // namespace kcbp::detail
