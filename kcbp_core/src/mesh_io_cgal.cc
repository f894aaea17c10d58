// Mesh and point-file reading through CGAL's I/O. With hull_cgal.cc, the only CGAL user.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/IO/read_xyz_points.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "kcbp/error.h"
#include "kcbp/mesh_io.h"

namespace kcbp {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

std::string extension_of(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// CGAL's reader stops at a coordinate it cannot read ("nan", "inf", garbage) without saying
// where: scan the vertex lines once more to name the first bad vertex. Diagnostics only.
void throw_first_bad_obj_vertex(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  size_t vertex = 0, number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.size() < 2 || line[0] != 'v' || (line[1] != ' ' && line[1] != '\t')) continue;
    std::istringstream fields(line.substr(2));
    std::string field;
    for (int c = 0; c < 3; ++c) {
      char* end = nullptr;
      const bool got = static_cast<bool>(fields >> field);
      const double v = got ? std::strtod(field.c_str(), &end) : 0.0;
      if (!got || *end || !std::isfinite(v))
        throw InputError(path + ": vertex " + std::to_string(vertex) + " (line " + std::to_string(number) +
                         ") is not finite or not a number: '" + line + "'");
    }
    ++vertex;
  }
  throw InputError(path + ": not a valid .obj file (CGAL could not parse it: a face index out of range or a bad line)");
}

// CGAL 5.5's PLY reader trusts its header: it indexes the last element when it meets a "property"
// line before any "element" line, and dereferences a null pointer when a vertex coordinate is not
// a float or a double (both undefined behaviour, found by fuzzing). Check those in the header
// first; everything else is left to CGAL.
void check_ply_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, element;
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (n == 1 && line != "ply") throw InputError(path + ": not a PLY file (the first line is not 'ply')");
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "element") words >> element;
    if (word == "property") {
      if (element.empty())
        throw InputError(path + ": bad PLY header: 'property' before any 'element' (line " + std::to_string(n) + ")");
      std::string type, name;
      words >> type >> name;
      const bool coordinate = element == "vertex" && (type == "x" || type == "y" || type == "z" || name == "x" || name == "y" || name == "z");
      const bool real = type == "float" || type == "float32" || type == "double" || type == "float64";
      if (coordinate && !real)
        throw InputError(path + ": PLY vertex coordinates must be float or double, line " + std::to_string(n) + " says '" + line + "'");
    }
    if (word == "end_header") return;
  }
  throw InputError(path + ": bad PLY header: no 'end_header'");
}

// CGAL 5.5's OFF reader trusts the header's counts too: it sizes halfedges as
// int(2.1 * (vertices + facets + 10)) (File_header_OFF_impl.h), undefined behaviour for counts past
// about 10^9 (found by fuzzing a binary header). Read the magic word and the counts here first:
// counts are refused beyond 2^28 (the mesh limits refuse far less later), and binary OFF, whose
// counts are raw integers, is refused with a clear message (it is rare; ASCII OFF and the other
// formats cover it).
void check_off_header(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  auto next = [&](std::string& word) {  // the next word, skipping '#' comments to the end of line
    while (in >> word) {
      if (word[0] != '#') return true;
      std::string rest;
      std::getline(in, rest);
    }
    return false;
  };
  std::string magic;
  if (!next(magic) || magic.size() < 3 || magic.compare(magic.size() - 3, 3, "OFF") != 0)
    throw InputError(path + ": not an OFF file (the first word is not OFF, COFF, NOFF, STOFF, 4OFF, nOFF or alike)");
  std::string word;
  std::vector<long long> counts;
  const bool dimension = magic.find('n') != std::string::npos;  // nOFF: the dimension comes first
  while (counts.size() < (dimension ? 4u : 3u)) {
    if (!next(word)) throw InputError(path + ": bad OFF header: the vertex, face and edge counts are missing");
    if (counts.empty() && word == "BINARY")
      throw InputError(path + ": binary OFF files are not supported (write it as ASCII OFF, OBJ, STL or PLY)");
    char* end = nullptr;
    errno = 0;
    const long long v = std::strtoll(word.c_str(), &end, 10);
    if (end == word.c_str() || *end != '\0' || errno != 0)
      throw InputError(path + ": bad OFF header: expected a count, got '" + word + "'");
    counts.push_back(v);
  }
  for (long long c : counts)
    if (c < 0 || c > (1ll << 28))
      throw InputError(path + ": bad OFF header: count " + std::to_string(c) + " is out of range [0, 2^28]");
}

}  // namespace

void check_finite(const std::vector<glm::dvec3>& points, const std::string& what) {
  for (size_t i = 0; i < points.size(); ++i) {
    const glm::dvec3& p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw InputError(what + ": vertex " + std::to_string(i) + " is not finite (" + fmt(p.x) + ", " + fmt(p.y) + ", " + fmt(p.z) + ")");
  }
}

TriMesh read_mesh(const std::string& path) {
  TriMesh mesh;
  mesh.name = path;
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path + ": cannot open the file (missing or unreadable)");
    if (probe.peek() == std::char_traits<char>::eof()) throw InputError(path + ": the file is empty");
  }
  const std::string ext = extension_of(path);
  if (ext == "xyz") {
    std::vector<Point> points;
    std::ifstream in(path);
    if (!CGAL::IO::read_XYZ(in, std::back_inserter(points)))
      throw InputError(path + ": not a valid XYZ point file (one \"x y z\" per line)");
    for (const auto& p : points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
  } else if (ext == "obj" || ext == "stl" || ext == "ply" || ext == "off") {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    if (ext == "ply") check_ply_header(path);
    if (ext == "off") check_off_header(path);
    bool ok = false;
    {
      // CGAL prints its own parse warnings to std::cerr; keep them, the error below names the file.
      ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
    }
    if (!ok) {
      if (ext == "obj") throw_first_bad_obj_vertex(path);
      throw InputError(path + ": not a valid ." + ext + " file (CGAL could not parse it: a bad number, a face index out of range, or a truncated file)");
    }
    for (const auto& p : points) mesh.vertices.emplace_back(p.x(), p.y(), p.z());
    for (size_t f = 0; f < polygons.size(); ++f) {
      const auto& poly = polygons[f];
      for (size_t v : poly)
        if (v >= points.size())
          throw InputError(path + ": face " + std::to_string(f) + " uses vertex " + std::to_string(v) + " but the file has " +
                           std::to_string(points.size()) + " vertices");
      // Polygons are fanned into triangles; faces of fewer than 3 vertices carry no area and are dropped.
      for (size_t i = 1; i + 1 < poly.size(); ++i)
        mesh.triangles.push_back({static_cast<uint32_t>(poly[0]), static_cast<uint32_t>(poly[i]), static_cast<uint32_t>(poly[i + 1])});
    }
  } else {
    throw InputError(path + ": unknown format '" + ext + "' (supported: .obj .stl .ply .off .xyz)");
  }
  if (mesh.vertices.empty()) throw InputError(path + ": the file holds no points");
  check_finite(mesh.vertices, path);
  return mesh;
}

void write_obj(const std::string& path, const std::vector<glm::dvec3>& vertices, const std::vector<std::vector<uint32_t>>& faces) {
  std::ofstream out(path);
  if (!out) throw InputError(path + ": cannot write the file");
  out.precision(17);
  for (const auto& v : vertices) out << "v " << v.x << ' ' << v.y << ' ' << v.z << '\n';
  for (const auto& f : faces) {
    out << 'f';
    for (uint32_t i : f) out << ' ' << i + 1;
    out << '\n';
  }
  if (!out) throw InputError(path + ": write failed");
}

}  // namespace kcbp
