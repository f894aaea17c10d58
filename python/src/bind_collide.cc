// kcbp._ext.collide: contacts between a Mesh and a Mesh or Primitive at given poses.
// The pure-Python kcbp.collide parses poses (4x4, (pos, quat) or (pos, 3x3)) and calls this.
#include <cmath>
#include <mutex>
#include <string>
#include <variant>

#include <nanobind/stl/string.h>
#include <nanobind/stl/variant.h>
#include <nanobind/stl/vector.h>

#include "arrays.h"
#include "bindings.h"
#include "kcbp/error.h"
#include "mesh.h"

namespace kcbp::py {
namespace {

struct PyContacts {
  CollideResult r;
};

// One index field of every contact (a triangle or a vertex, -1 for none) as an (n,) int32 array.
nb::object index_column(const PyContacts& c, int32_t Contact::*field) {
  std::vector<int32_t> v;
  for (const auto& x : c.r.contacts) v.push_back(x.*field);
  return own_i32(std::move(v));
}

// A CandidateCache for one pair of shapes along a trajectory, held from Python. It keeps the
// pair's meshes alive (the core cache checks their addresses, which a freed mesh's successor
// could reuse) and is reset when handed another pair; one query uses it at a time.
struct PyCache {
  CandidateCache cache;
  std::shared_ptr<const MeshBvh> a, b;  // the pair it holds candidates for (b null: a primitive)
  std::mutex busy;
  CandidateCache* for_pair(const std::shared_ptr<const MeshBvh>& pa, const std::shared_ptr<const MeshBvh>& pb) {
    if (pa != a || pb != b) cache = CandidateCache{}, a = pa, b = pb;
    return &cache;
  }
};

// A ContactMemory held from Python (kcbp.ContactMemory): one query uses it at a time.
struct PyMemory {
  ContactMemory memory;
  std::mutex busy;
};

PrimitiveType primitive_type(const std::string& name) {
  if (name == "sphere") return PrimitiveType::kSphere;
  if (name == "capsule") return PrimitiveType::kCapsule;
  if (name == "ellipsoid") return PrimitiveType::kEllipsoid;
  if (name == "cylinder") return PrimitiveType::kCylinder;
  if (name == "box") return PrimitiveType::kBox;
  throw InputError("primitive type must be sphere, capsule, ellipsoid, cylinder or box, got '" + name + "'");
}
const char* primitive_name(PrimitiveType t) {
  switch (t) {
    case PrimitiveType::kSphere: return "sphere";
    case PrimitiveType::kCapsule: return "capsule";
    case PrimitiveType::kEllipsoid: return "ellipsoid";
    case PrimitiveType::kCylinder: return "cylinder";
    case PrimitiveType::kBox: return "box";
  }
  return "?";
}

// A rotation that is not orthonormal would make every contact wrong without any error: refuse it.
Pose to_pose(const Mat3& rotation, const Vec3& translation, const char* which) {
  double err = 0.0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      double dot = 0.0;
      for (int c = 0; c < 3; ++c) dot += rotation(i, c) * rotation(j, c);
      err = std::fmax(err, std::fabs(dot - (i == j ? 1.0 : 0.0)));
    }
  double det = rotation(0, 0) * (rotation(1, 1) * rotation(2, 2) - rotation(1, 2) * rotation(2, 1)) -
               rotation(0, 1) * (rotation(1, 0) * rotation(2, 2) - rotation(1, 2) * rotation(2, 0)) +
               rotation(0, 2) * (rotation(1, 0) * rotation(2, 1) - rotation(1, 1) * rotation(2, 0));
  if (!(err < 1e-6) || !(det > 0))
    throw InputError(std::string(which) + ": rotation is not a proper rotation matrix (|R R^T - I| = " +
                     std::to_string(err) + ", det = " + std::to_string(det) + ")");
  return Pose::from_mujoco(translation.data(), rotation.data());  // row-major 3x3, as MuJoCo's xmat
}

CollideOptions options_of(double margin, int max_contacts, double persist) {
  CollideOptions o;
  o.margin = margin;
  o.max_contacts = max_contacts;
  o.persist = persist;
  return o;
}

// A lock on `busy` where there is one (a cache or a memory shared between Python threads).
std::unique_lock<std::mutex> hold(std::mutex* busy) { return busy ? std::unique_lock<std::mutex>(*busy) : std::unique_lock<std::mutex>(); }

}  // namespace

void bind_collide(nb::module_& m) {
  nb::class_<Primitive>(m, "Primitive",
                        "A MuJoCo primitive with MuJoCo's geom_size conventions: sphere (r), capsule (r, half-length),\n"
                        "ellipsoid (rx, ry, rz), cylinder (r, half-height), box (half-sizes); unused sizes are ignored.")
      .def("__init__",
           [](Primitive* self, const std::string& type, const std::vector<double>& size) {
             const PrimitiveType t = primitive_type(type);
             if (size.empty() || size.size() > 3)
               throw InputError(std::string(primitive_name(t)) + ": size must have 1 to 3 values, got " + std::to_string(size.size()));
             glm::dvec3 s(0.0);
             for (size_t i = 0; i < size.size(); ++i) s[i] = size[i];
             const int used = t == PrimitiveType::kSphere ? 1 : (t == PrimitiveType::kCapsule || t == PrimitiveType::kCylinder) ? 2 : 3;
             if (int(size.size()) < used)
               throw InputError(std::string(primitive_name(t)) + ": needs " + std::to_string(used) + " size values, got " + std::to_string(size.size()));
             for (int i = 0; i < used; ++i)
               if (!(s[i] > 0) || !std::isfinite(s[i]))
                 throw InputError(std::string(primitive_name(t)) + ": size[" + std::to_string(i) + "] must be finite and > 0, got " + std::to_string(s[i]));
             new (self) Primitive{t, s};
           },
           nb::arg("type"), nb::arg("size"))
      .def_prop_ro("type", [](const Primitive& p) { return std::string(primitive_name(p.type)); })
      .def_prop_ro("size", [](const Primitive& p) { return own_doubles({p.size.x, p.size.y, p.size.z}); })
      .def("__repr__", [](const Primitive& p) {
        return std::string("<kcbp.Primitive ") + primitive_name(p.type) + " " + std::to_string(p.size.x) + " " +
               std::to_string(p.size.y) + " " + std::to_string(p.size.z) + ">";
      });

  nb::class_<PyContacts>(m, "Contacts", "The answer of kcbp.collide; arrays are copies owned by numpy.")
      .def("__len__", [](const PyContacts& c) { return c.r.contacts.size(); })
      .def_prop_ro("intersect", [](const PyContacts& c) { return c.r.intersect; }, "whether some triangle pair touches")
      .def_prop_ro("pos", [](const PyContacts& c) {
          std::vector<glm::dvec3> v;
          for (const auto& x : c.r.contacts) v.push_back(x.pos);
          return own_points(std::move(v));
        }, "(n, 3) world positions, midway between the surfaces")
      .def_prop_ro("normal", [](const PyContacts& c) {
          std::vector<glm::dvec3> v;
          for (const auto& x : c.r.contacts) v.push_back(x.normal);
          return own_points(std::move(v));
        }, "(n, 3) unit normals from A to B")
      .def_prop_ro("dist", [](const PyContacts& c) {
          std::vector<double> v;
          for (const auto& x : c.r.contacts) v.push_back(x.dist);
          return own_doubles(std::move(v));
        }, "(n,) signed distances, negative when penetrating; deepest first")
      .def_prop_ro("tri_a", [](const PyContacts& c) { return index_column(c, &Contact::tri_a); }, "(n,) triangle of A")
      .def_prop_ro("tri_b", [](const PyContacts& c) { return index_column(c, &Contact::tri_b); }, "(n,) triangle of B, -1 for a primitive")
      .def_prop_ro("vert_a", [](const PyContacts& c) { return index_column(c, &Contact::vert_a); },
                   "(n,) vertex of A inside B whose depth the contact measured, else -1")
      .def_prop_ro("vert_b", [](const PyContacts& c) { return index_column(c, &Contact::vert_b); },
                   "(n,) vertex of B inside A whose depth the contact measured, else -1")
      .def_prop_ro("pairs", [](const PyContacts& c) {
          std::vector<int32_t> v;
          for (const auto& p : c.r.pairs) { v.push_back(p.first); v.push_back(p.second); }
          return own_i32_rows(std::move(v), 2);
        }, "(P, 2) intersecting triangle pairs (only with pairs=True)")
      .def_prop_ro("stats", [](const PyContacts& c) {
          nb::dict d;
          d["node_tests"] = c.r.stats.node_tests;
          d["triangle_tests"] = c.r.stats.triangle_tests;
          d["gjk_calls"] = c.r.stats.gjk_calls;
          d["from_cache"] = c.r.stats.from_candidate_cache;
          d["from_memory"] = c.r.stats.from_contact_memory;
          d["tracked"] = c.r.stats.tracked;
          d["certified"] = c.r.stats.certified;
          return d;
        })
      .def("__repr__", [](const PyContacts& c) { return "<kcbp.Contacts n=" + std::to_string(c.r.contacts.size()) + ">"; });

  nb::class_<PyCache>(m, "Cache",
                      "Temporal coherence for one pair of shapes queried along a trajectory (kcbp.collide(..., cache=c)):\n"
                      "the candidates a query reached with a small skin, re-tested alone while the pair moves less than the\n"
                      "skin, and the separation of a pair apart, which answers while the motion stays below it. Answers are\n"
                      "those of the plain query, bit for bit. One cache per pair (handed another pair, it starts over).")
      .def(nb::init<>())
      .def("__repr__", [](PyCache& c) {
        std::lock_guard<std::mutex> lock(c.busy);
        return "<kcbp.Cache " + std::to_string(c.cache.candidates.size()) + " candidates" + (c.cache.apart ? ", apart>" : ">");
      });

  nb::class_<PyMemory>(m, "ContactMemory",
                       "The contact set a pair's last query kept (kcbp.collide(..., memory=mem)), for its next query along\n"
                       "the same motion: a resting contact with many nearly equally deep points (a ball on a ring) then keeps\n"
                       "its contacts instead of re-choosing them at every query. Unlike a Cache it changes answers: they\n"
                       "depend on the memory as well as the pose (kcbp_core/include/kcbp/collide.h, ContactMemory). One\n"
                       "memory per pair of shapes.")
      .def(nb::init<>())
      .def_prop_ro("count", [](PyMemory& mem) {
        std::lock_guard<std::mutex> lock(mem.busy);
        return mem.memory.count;
      }, "contacts remembered")
      .def("clear", [](PyMemory& mem) {
        std::lock_guard<std::mutex> lock(mem.busy);
        mem.memory.count = 0;
      })
      .def("__repr__", [](PyMemory& mem) {
        std::lock_guard<std::mutex> lock(mem.busy);
        return "<kcbp.ContactMemory " + std::to_string(mem.memory.count) + " contacts>";
      });

  m.def("_collide",
        [](const PyMesh& a, const Mat3& rot_a, const Vec3& pos_a, std::variant<const PyMesh*, const Primitive*> b,
           const Mat3& rot_b, const Vec3& pos_b, double margin, int max_contacts, bool pairs, bool boolean_only, PyCache* cache,
           PyMemory* memory, double persist, double track) {
          const Pose pa = to_pose(rot_a, pos_a, "pose_a");
          const Pose pb = to_pose(rot_b, pos_b, "pose_b");
          CollideOptions o = options_of(margin, max_contacts, persist);
          o.track = track;
          o.want_pairs = pairs;
          o.boolean_only = boolean_only;
          auto out = std::make_unique<PyContacts>();
          // The meshes are held by shared_ptr copies, so they stay valid without the GIL.
          std::shared_ptr<const MeshBvh> keep_a = a.bvh;
          if (const PyMesh* const* mb = std::get_if<const PyMesh*>(&b); mb && !*mb)
            throw InputError("collide: b must be a kcbp.Mesh or kcbp.Primitive, got None");
          if (const Primitive* const* pb = std::get_if<const Primitive*>(&b); pb && !*pb)
            throw InputError("collide: b must be a kcbp.Mesh or kcbp.Primitive, got None");
          // Taken after the GIL is released: a thread waiting for the cache never holds up its holder.
          std::mutex* cache_busy = cache ? &cache->busy : nullptr;
          std::mutex* memory_busy = memory ? &memory->busy : nullptr;
          ContactMemory* mem = memory ? &memory->memory : nullptr;
          if (const PyMesh* const* mb = std::get_if<const PyMesh*>(&b)) {
            std::shared_ptr<const MeshBvh> keep_b = (*mb)->bvh;
            nb::gil_scoped_release release;
            const auto lock = hold(cache_busy);
            const auto lock_memory = hold(memory_busy);
            collide(*keep_a, pa, *keep_b, pb, o, out->r, cache ? cache->for_pair(keep_a, keep_b) : nullptr, mem);
          } else {
            const Primitive prim = *std::get<const Primitive*>(b);
            nb::gil_scoped_release release;
            const auto lock = hold(cache_busy);
            const auto lock_memory = hold(memory_busy);
            collide(*keep_a, pa, prim, pb, o, out->r, cache ? cache->for_pair(keep_a, nullptr) : nullptr, mem);
          }
          return out.release();
        },
        nb::arg("mesh_a"), nb::arg("rot_a"), nb::arg("pos_a"), nb::arg("b"), nb::arg("rot_b"), nb::arg("pos_b"),
        nb::arg("margin") = 0.0, nb::arg("max_contacts") = 4, nb::arg("pairs") = false, nb::arg("boolean_only") = false,
        nb::arg("cache").none() = nb::none(), nb::arg("memory").none() = nb::none(), nb::arg("persist") = 0.0,
        nb::arg("track") = 0.0, nb::rv_policy::take_ownership);

  m.def("_collide_plane",
        [](const PyMesh& a, const Mat3& rot_a, const Vec3& pos_a, const Mat3& rot_p, const Vec3& pos_p, double margin,
           int max_contacts, PyMemory* memory, double persist) {
          const Pose pa = to_pose(rot_a, pos_a, "pose_a");
          const Pose pp = to_pose(rot_p, pos_p, "pose_plane");
          const CollideOptions o = options_of(margin, max_contacts, persist);
          auto out = std::make_unique<PyContacts>();
          std::shared_ptr<const MeshBvh> keep_a = a.bvh;
          nb::gil_scoped_release release;
          const auto lock_memory = hold(memory ? &memory->busy : nullptr);
          collide_plane(*keep_a, pa, pp, o, out->r, memory ? &memory->memory : nullptr);
          return out.release();
        },
        nb::arg("mesh_a"), nb::arg("rot_a"), nb::arg("pos_a"), nb::arg("rot_p"), nb::arg("pos_p"), nb::arg("margin") = 0.0,
        nb::arg("max_contacts") = 4, nb::arg("memory").none() = nb::none(), nb::arg("persist") = 0.0,
        nb::rv_policy::take_ownership);
}

}  // namespace kcbp::py
