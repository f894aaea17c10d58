// kcbp.Mesh: a triangle mesh and its bounding-volume hierarchy of k-CBPs.
#include <optional>
#include <string>

#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>

#include "arrays.h"
#include "backend.h"
#include "bindings.h"
#include "kcbp/error.h"
#include "kcbp/mesh_limits.h"
#include "mesh.h"

namespace kcbp::py {
namespace {

TriMesh to_mesh(const Points& vertices, const Triangles& faces, const std::string& name) {
  TriMesh mesh;
  mesh.name = name;
  mesh.vertices = to_points(vertices);
  const int64_t nv = static_cast<int64_t>(mesh.vertices.size());
  mesh.triangles.resize(faces.shape(0));
  const std::vector<int64_t> f = to_indices(faces, name);
  // Indices are checked here, not only in the core: a negative int64 would wrap to a valid-looking uint32.
  for (size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int c = 0; c < 3; ++c) {
      const int64_t v = f[3 * t + c];
      if (v < 0 || v >= nv)
        throw InputError(name + ": faces[" + std::to_string(t) + "] uses vertex " + std::to_string(v) +
                         ", outside [0, " + std::to_string(nv) + ")");
      mesh.triangles[t][c] = static_cast<uint32_t>(v);
    }
  }
  return mesh;
}

nb::object stats_dict(const BvhStats& s) {
  nb::dict d;
  d["nodes"] = s.nodes;
  d["leaves"] = s.leaves;
  d["depth"] = s.depth;
  d["bytes_per_node"] = s.bytes_per_node;
  d["build_ms"] = s.build_ms;
  d["mean_node_vertices"] = s.mean_node_vertices;
  d["turned_faces"] = s.turned_faces;
  d["inside_out"] = s.inside_out;
  d["inconsistent_pieces"] = s.inconsistent_pieces;
  d["non_orientable_pieces"] = s.non_orientable_pieces;
  d["open_pieces_turned"] = s.open_pieces_turned;
  return d;
}

}  // namespace

void bind_mesh(nb::module_& m) {
  nb::class_<PyMesh>(m, "Mesh",
                     "A triangle mesh with its BVH of k-CBP node volumes, built once and read-only after.\n"
                     "vertices: (V, 3) float64; faces: (T, 3) integer indices into vertices.")
      .def("__init__",
           [](PyMesh* self, const Points& vertices, const Triangles& faces, int k, std::optional<int> keep, int grid,
              int leaf, const std::string& normals, const std::string& backend, const std::string& name) {
             TriMesh mesh = to_mesh(vertices, faces, name);
             check_mesh_limits(mesh, name);
             MeshBvhOptions o;
             o.k = k;
             o.keep = keep.value_or(-1);
             o.grid = grid;
             o.leaf = leaf;
             if (normals == "kcbp") o.normals = NodeNormals::kMeshKcbp;
             else if (normals == "equal_area") o.normals = NodeNormals::kEqualArea;
             else throw InputError(name + ": normals must be 'kcbp' or 'equal_area', got '" + normals + "'");
             std::shared_ptr<const MeshBvh> bvh;
             {
               nb::gil_scoped_release release;
               auto search = make_search(backend, mesh.vertices.size() * size_t(k > 0 ? k : 1));
               o.search = search.get();
               bvh = build_mesh_bvh(mesh, o);
             }
             new (self) PyMesh{std::move(bvh)};
           },
           nb::arg("vertices"), nb::arg("faces"), nb::arg("k") = 26, nb::arg("keep") = nb::none(),
           nb::arg("grid") = 10, nb::arg("leaf") = 8, nb::arg("normals") = "kcbp", nb::arg("backend") = "auto",
           nb::arg("name") = "mesh")
      .def_prop_ro("name", [](const PyMesh& s) { return s.bvh->name; })
      .def_prop_ro("k", [](const PyMesh& s) { return s.bvh->k(); })
      .def_prop_ro("vertices", [](const PyMesh& s) { return view_points(s.bvh->vertices); },
                   "(V, 3) read-only, the mesh frame")
      .def_prop_ro("faces", [](const PyMesh& s) {
          const auto& t = s.bvh->triangles;
          const size_t shape[2] = {t.size(), 3};
          return nb::ndarray<nb::numpy, const uint32_t, nb::ndim<2>>(reinterpret_cast<const uint32_t*>(t.data()), 2, shape);
        }, "(T, 3) uint32, read-only; as given, but for faces the build turned to wind them outward "
           "(stats['turned_faces'])")
      .def_prop_ro("normals", [](const PyMesh& s) { return view_points(s.bvh->normals); },
                   "(k, 3) the normal set shared by every node volume")
      .def_prop_ro("length_scale", [](const PyMesh& s) { return s.bvh->length_scale; }, "diagonal of the mesh's bounding box")
      .def_prop_ro("stats", [](const PyMesh& s) { return stats_dict(bvh_stats(*s.bvh)); },
                   "nodes, leaves, depth, bytes_per_node, build_ms, mean_node_vertices, and the faces the build turned to wind "
                   "them outward: turned_faces, inside_out, inconsistent_pieces, non_orientable_pieces, open_pieces_turned")
      .def("__repr__", [](const PyMesh& s) {
        return "<kcbp.Mesh '" + s.bvh->name + "' triangles=" + std::to_string(s.bvh->triangles.size()) +
               " k=" + std::to_string(s.bvh->k()) + " nodes=" + std::to_string(s.bvh->stats.nodes) + ">";
      });
}

}  // namespace kcbp::py
