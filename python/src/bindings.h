// One function per bound concept, each in its own file.
#pragma once
#include <nanobind/nanobind.h>

namespace kcbp::py {
void bind_build(nanobind::module_& m);    // Polytope, build, build_kdop, build_equal_area, exact_hull, read_mesh
void bind_mesh(nanobind::module_& m);     // Mesh (the k-CBP BVH)
void bind_collide(nanobind::module_& m);  // Primitive, Contacts, collide
}  // namespace kcbp::py
