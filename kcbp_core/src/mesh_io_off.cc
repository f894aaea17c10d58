// ASCII OFF, read by kcbp rather than by CGAL 5.5, whose reader trusts the file: it sizes halfedges
// as int(2.1 * (vertices + facets + 10)) and casts face indices parsed as doubles to size_t, both
// undefined behaviour on huge values (found by the CI fuzz runs). Every number is checked: the
// counts within [0, 2^28], each vertex's first three coordinates, each face's vertex count and
// indices (integers below the vertex count). Colours, normals and texture coordinates after
// them on a line are ignored. Binary, homogeneous (4OFF) and n-dimensional (nOFF) files are
// refused by name.
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "kcbp/error.h"
#include "mesh_readers.h"

namespace kcbp::detail {

void read_off(const std::string& path, TriMesh& mesh) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::string> lines;  // the data lines: comments and blank lines dropped
  for (std::string line; std::getline(in, line);) {
    const size_t hash = line.find('#');
    if (hash != std::string::npos) line.erase(hash);
    if (line.find_first_not_of(" \t\r\f\v") != std::string::npos) lines.push_back(line);
  }
  auto fail = [&](const std::string& why) { throw InputError(path + ": bad OFF file: " + why); };
  if (lines.empty()) fail("no data");
  std::istringstream first(lines[0]);
  std::string magic;
  first >> magic;
  if (magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0)
    throw InputError(path + ": not an OFF file (the first word is not OFF, COFF, NOFF, STOFF or alike)");
  if (magic.find('4') != std::string::npos || magic.find('n') != std::string::npos)
    throw InputError(path + ": homogeneous (4OFF) and n-dimensional (nOFF) OFF files are not supported");
  std::string rest;
  if (first >> rest && rest == "BINARY")
    throw InputError(path + ": binary OFF files are not supported (write it as ASCII OFF, OBJ, STL or PLY)");
  // The counts follow the magic word, on its line or the next.
  std::vector<std::string> words;
  size_t line_no = 0;
  {
    std::istringstream after(lines[0]);
    after >> magic;
    for (std::string w; after >> w;) words.push_back(w);
    while (words.size() < 3 && ++line_no < lines.size()) {
      std::istringstream next(lines[line_no]);
      for (std::string w; next >> w;) words.push_back(w);
    }
  }
  auto integer = [&](const std::string& w, long long lo, long long hi, const std::string& what) {
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(w.c_str(), &end, 10);
    if (end == w.c_str() || *end != '\0' || errno != 0) fail("expected an integer " + what + ", got '" + w + "'");
    if (v < lo || v > hi) fail(what + " " + std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return v;
  };
  if (words.size() < 3) fail("the vertex, face and edge counts are missing");
  constexpr long long kMaxCount = 1ll << 28;
  const long long nv = integer(words[0], 0, kMaxCount, "count");
  const long long nf = integer(words[1], 0, kMaxCount, "count");
  integer(words[2], 0, kMaxCount, "count");
  size_t at = line_no + 1;
  if (lines.size() < at + static_cast<size_t>(nv) + static_cast<size_t>(nf))
    fail("it declares " + std::to_string(nv) + " vertices and " + std::to_string(nf) + " faces but has fewer lines");
  mesh.vertices.reserve(static_cast<size_t>(nv));
  for (long long v = 0; v < nv; ++v, ++at) {
    std::istringstream line(lines[at]);
    double c[3];
    for (double& x : c) {
      std::string w;
      if (!(line >> w)) fail("vertex " + std::to_string(v) + " has fewer than 3 coordinates");
      char* end = nullptr;
      x = std::strtod(w.c_str(), &end);
      if (end == w.c_str() || *end != '\0') fail("vertex " + std::to_string(v) + ": expected a number, got '" + w + "'");
    }
    mesh.vertices.emplace_back(c[0], c[1], c[2]);
  }
  for (long long f = 0; f < nf; ++f, ++at) {
    std::istringstream line(lines[at]);
    std::string w;
    line >> w;
    const long long n = integer(w, 0, 1 << 16, "vertex count of face " + std::to_string(f));
    std::vector<uint32_t> poly(static_cast<size_t>(n));
    for (auto& index : poly) {
      if (!(line >> w)) fail("face " + std::to_string(f) + " has fewer indices than its count");
      index = static_cast<uint32_t>(integer(w, 0, nv - 1, "vertex index of face " + std::to_string(f)));
    }
    append_fan(mesh, poly);
  }
}

}  // namespace kcbp::detail
