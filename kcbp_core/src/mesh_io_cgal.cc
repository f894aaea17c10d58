// read_mesh: STL and XYZ through CGAL's I/O, OBJ, PLY and OFF by kcbp's own readers
// (mesh_readers.h: CGAL 5.5's readers of those trusted their files). With hull_cgal.cc, the only
// CGAL user.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/IO/read_xyz_points.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "kcbp/error.h"
#include "kcbp/mesh_io.h"
#include "mesh_readers.h"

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
    detail::read_off(path, mesh);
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
      detail::append_fan(mesh, poly);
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
