// Mesh and point-file reading: STL and XYZ through CGAL's I/O, OFF here, OBJ and PLY in
// mesh_io_obj.cc and mesh_io_ply.cc (CGAL 5.5's readers of those trusted their files). With hull_cgal.cc, the only CGAL user.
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
#include "mesh_io_obj.h"
#include "mesh_io_ply.h"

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

// ASCII OFF, read here rather than by CGAL 5.5, whose reader trusts the file: it sizes halfedges
// as int(2.1 * (vertices + facets + 10)) and casts face indices parsed as doubles to size_t, both
// undefined behaviour on huge values (found by the CI fuzz runs). Every number is checked: the
// counts within [0, 2^28], each vertex's first three coordinates, each face's vertex count and
// indices (integers below the vertex count). Colours, normals and texture coordinates after
// them on a line are ignored. Binary, homogeneous (4OFF) and n-dimensional (nOFF) files are
// refused by name.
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
    // Polygons are fanned into triangles; faces of fewer than 3 vertices carry no area and are dropped.
    for (size_t i = 1; i + 1 < poly.size(); ++i) mesh.triangles.push_back({poly[0], poly[i], poly[i + 1]});
  }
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
  } else if (ext == "off") {
    read_off(path, mesh);
  } else if (ext == "ply") {
    detail::read_ply(path, mesh);
  } else if (ext == "obj") {
    detail::read_obj(path, mesh);
  } else if (ext == "stl") {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> polygons;
    bool ok = false;
    {
      // CGAL prints its own parse warnings to std::cerr; keep them, the error below names the file.
      ok = CGAL::IO::read_polygon_soup(path, points, polygons, CGAL::parameters::verbose(false));
    }
    if (!ok) {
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
