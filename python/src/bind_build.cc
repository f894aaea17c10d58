// kcbp.build and friends: a k-CBP (or a baseline) of a point set, as a read-only Polytope.
#include <algorithm>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <nanobind/stl/string.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/vector.h>

#include "arrays.h"
#include "backend.h"
#include "bindings.h"
#include "kcbp/build.h"
#include "kcbp/hull.h"
#include "kcbp/mesh_io.h"

namespace kcbp::py {
namespace {

// A built polytope plus what is needed to measure its tightness later: the exact hull is as
// expensive as the build itself, so it is computed on first use and the points dropped then.
struct PyPolytope {
  Polytope p;
  BuildTimings timings;
  std::string method;
  std::vector<glm::dvec3> points;
  std::mutex hull_mutex;
  double hull_volume = -1.0;

  double exact_hull_volume() {
    std::lock_guard<std::mutex> lock(hull_mutex);
    if (hull_volume < 0) {
      hull_volume = exact_hull(points).volume;
      points.clear();
      points.shrink_to_fit();
    }
    return hull_volume;
  }
};

// Runs a build with the GIL released (the input is copied first, so Python may touch the array).
PyPolytope* run(const Points& points, const std::string& backend, int k, const char* method,
                const std::function<BuildResult(const std::vector<glm::dvec3>&, const SupportSearch*)>& f) {
  auto out = std::make_unique<PyPolytope>();
  out->points = to_points(points);
  out->method = method;
  {
    nb::gil_scoped_release release;
    auto search = make_search(backend, out->points.size() * size_t(std::max(k, 1)));
    BuildResult r = f(out->points, search.get());
    out->p = std::move(r.polytope);
    out->timings = r.timings;
  }
  return out.release();
}

nb::dict timings_dict(const BuildTimings& t) {
  nb::dict d;
  d["approx_hull_ms"] = t.approx_hull_ms;
  d["kmeans_ms"] = t.kmeans_ms;
  d["refine_ms"] = t.refine_ms;
  d["search_ms"] = t.search_ms;
  d["intersect_ms"] = t.intersect_ms;
  d["total_ms"] = t.total_ms();
  return d;
}

}  // namespace

void bind_build(nb::module_& m) {
  nb::class_<PyPolytope>(m, "Polytope",
                         "A convex polytope as k half-spaces normals @ x <= offsets and as vertices and faces.\n"
                         "Arrays are read-only views that keep the polytope alive.")
      .def_prop_ro("k", [](const PyPolytope& s) { return s.p.k(); })
      .def_prop_ro("method", [](const PyPolytope& s) { return s.method; }, "kcbp, kdop or equal_area")
      .def_prop_ro("normals", [](const PyPolytope& s) { return view_points(s.p.normals); },
                   "(k, 3) unit outward normals")
      .def_prop_ro("offsets", [](const PyPolytope& s) { return view_doubles(s.p.offsets); },
                   "(k,) offsets d_i = max over the input of normals[i] @ p")
      .def_prop_ro("support_index", [](const PyPolytope& s) { return view_u32(s.p.support_index); },
                   "(k,) index of the input point attaining each offset (lowest on ties)")
      .def_prop_ro("vertices", [](const PyPolytope& s) { return view_points(s.p.vertices); },
                   "(V, 3) vertices of the half-space intersection")
      .def_prop_ro("faces", [](nb::handle self) {
          nb::list out;
          for (const auto& f : nb::cast<PyPolytope&>(self).p.faces)
            out.append(nb::cast(view_u32(f.vertices, self), nb::rv_policy::reference));
          return out;
        }, "list of (n_i,) vertex indices per face, counter-clockwise seen from outside")
      .def_prop_ro("face_planes", [](const PyPolytope& s) {
          std::vector<uint32_t> planes;
          for (const auto& f : s.p.faces) planes.push_back(f.plane);
          return own_u32(std::move(planes));
        }, "(F,) the plane index of each face")
      .def_prop_ro("redundant_planes", [](const PyPolytope& s) { return view_u32(s.p.redundant_planes); },
                   "planes that touch the polytope in no face")
      .def_prop_ro("volume", [](const PyPolytope& s) { return s.p.volume; })
      .def_prop_ro("hull_volume", [](PyPolytope& s) {
          nb::gil_scoped_release release;
          return s.exact_hull_volume();
        }, "volume of the input's exact convex hull (computed on first use)")
      .def_prop_ro("tightness", [](PyPolytope& s) {
          double hv;
          {
            nb::gil_scoped_release release;
            hv = s.exact_hull_volume();
          }
          return hv / s.p.volume;
        }, "tau = hull volume / polytope volume, in (0, 1]; 1 is the hull itself")
      .def_prop_ro("timings", [](const PyPolytope& s) { return timings_dict(s.timings); }, "build stage times in ms")
      .def("__repr__", [](const PyPolytope& s) {
        return "<kcbp.Polytope " + s.method + " k=" + std::to_string(s.p.k()) + " vertices=" +
               std::to_string(s.p.vertices.size()) + " faces=" + std::to_string(s.p.faces.size()) + ">";
      });

  m.def("build",
        [](const Points& points, int k, std::optional<int> keep, int grid, const std::string& backend, int refine_iterations) {
          BuildOptions o;
          o.k = k;
          o.keep = keep.value_or(-1);
          o.grid = grid;
          o.refine_iterations = refine_iterations;
          check_build_options(o);  // before the copy, so bad options fail fast
          return run(points, backend, k, "kcbp", [&](const std::vector<glm::dvec3>& p, const SupportSearch* s) {
            BuildOptions with = o;
            with.search = s;
            return build_kcbp(p, with, "points");
          });
        },
        nb::arg("points"), nb::arg("k") = 26, nb::arg("keep") = nb::none(), nb::arg("grid") = 10,
        nb::arg("backend") = "auto", nb::arg("refine_iterations") = 40, nb::rv_policy::take_ownership,
        "The k-CBP of an (N, 3) float64 point set. keep: largest hull faces kept as normals (None: min(6, k/4));\n"
        "grid: approximate-hull cells per side; refine_iterations: volume-descent steps (0: the thesis's method).");
  m.def("build_kdop",
        [](const Points& points, int k, const std::string& backend) {
          return run(points, backend, k, "kdop", [&](const std::vector<glm::dvec3>& p, const SupportSearch* s) {
            return build_kdop(p, k, "points", s);
          });
        },
        nb::arg("points"), nb::arg("k") = 26, nb::arg("backend") = "auto", nb::rv_policy::take_ownership,
        "The k-DOP baseline, k in {6, 14, 18, 26}.");
  m.def("build_equal_area",
        [](const Points& points, int k, const std::string& backend) {
          return run(points, backend, k, "equal_area", [&](const std::vector<glm::dvec3>& p, const SupportSearch* s) {
            return build_equal_area(p, k, "points", s);
          });
        },
        nb::arg("points"), nb::arg("k") = 26, nb::arg("backend") = "auto", nb::rv_policy::take_ownership,
        "The baseline with equal-area sphere-partition normals (no clustering).");
  m.def("exact_hull",
        [](const Points& points) {
          auto pts = to_points(points);
          ConvexHull h;
          {
            nb::gil_scoped_release release;
            h = exact_hull(pts, "points");
          }
          std::vector<uint32_t> tris;
          tris.reserve(h.triangles.size() * 3);
          for (const auto& t : h.triangles) tris.insert(tris.end(), t.begin(), t.end());
          return nb::make_tuple(own_points(std::move(h.points)), own_u32_rows(std::move(tris), 3), h.volume);
        },
        nb::arg("points"), "CGAL's exact convex hull: (vertices (H, 3), triangles (T, 3) uint32, volume).");
  m.def("read_mesh",
        [](const std::string& path) {
          TriMesh mesh;
          {
            nb::gil_scoped_release release;
            mesh = read_mesh(path);
          }
          std::vector<uint32_t> tris;
          for (const auto& t : mesh.triangles) tris.insert(tris.end(), t.begin(), t.end());
          return nb::make_tuple(own_points(std::move(mesh.vertices)), own_u32_rows(std::move(tris), 3));
        },
        nb::arg("path"), "Reads OBJ, STL, PLY, OFF or XYZ: (vertices (V, 3) float64, triangles (T, 3) uint32).");
}

}  // namespace kcbp::py
