// Conversions between numpy arrays and kcbp's C++ containers. Inputs are typed in the
// signatures (nanobind then rejects a wrong shape with TypeError and converts dtypes); outputs are
// either copies owned by numpy or read-only views kept alive by their owner (reference_internal).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>

namespace kcbp::py {

namespace nb = nanobind;

// (N, 3) float64 on the CPU, C order: what vertex and point arguments accept.
using Points = nb::ndarray<const double, nb::shape<-1, 3>, nb::c_contig, nb::device::cpu>;
// (T, 3) triangle indices of any integer dtype and layout; a float array is refused (TypeError)
// rather than silently truncated, which a dtype-typed signature would allow.
using Triangles = nb::ndarray<nb::shape<-1, 3>, nb::device::cpu>;
// Indices as int64, row-major; TypeError (nb::type_error) for a non-integer dtype.
std::vector<int64_t> to_indices(const Triangles& a, const std::string& what);
using Vec3 = nb::ndarray<const double, nb::shape<3>, nb::c_contig, nb::device::cpu>;
using Mat3 = nb::ndarray<const double, nb::shape<3, 3>, nb::c_contig, nb::device::cpu>;

std::vector<glm::dvec3> to_points(const Points& a);
glm::dvec3 to_vec3(const Vec3& a);

// Read-only numpy views of memory owned by `owner` (a bound C++ object); numpy keeps the owner
// alive, so the view outlives a `del` of the Python object that returned it.
nb::ndarray<nb::numpy, const double, nb::ndim<2>> view_points(const std::vector<glm::dvec3>& v, nb::handle owner = nb::handle());
nb::ndarray<nb::numpy, const double, nb::ndim<1>> view_doubles(const std::vector<double>& v, nb::handle owner = nb::handle());
nb::ndarray<nb::numpy, const uint32_t, nb::ndim<1>> view_u32(const std::vector<uint32_t>& v, nb::handle owner = nb::handle());

// numpy arrays that own a copy (for results with no long-lived C++ owner).
nb::object own_points(std::vector<glm::dvec3> v);
nb::object own_doubles(std::vector<double> v);
nb::object own_i32(std::vector<int32_t> v);
nb::object own_u32(std::vector<uint32_t> v);
// (size / cols, cols) tables, e.g. triangles or index pairs.
nb::object own_u32_rows(std::vector<uint32_t> v, size_t cols);
nb::object own_i32_rows(std::vector<int32_t> v, size_t cols);

}  // namespace kcbp::py
