#include "arrays.h"

#include <cstring>

namespace kcbp::py {

std::vector<glm::dvec3> to_points(const Points& a) {
  std::vector<glm::dvec3> out(a.shape(0));
  // glm::dvec3 is three packed doubles, the layout of a C-contiguous (N, 3) float64 array.
  static_assert(sizeof(glm::dvec3) == 3 * sizeof(double));
  if (!out.empty()) std::memcpy(out.data(), a.data(), out.size() * sizeof(glm::dvec3));
  return out;
}

namespace {
template <typename T>
void copy_indices(const Triangles& a, std::vector<int64_t>& out) {
  const T* base = static_cast<const T*>(a.data());
  for (size_t i = 0; i < a.shape(0); ++i)
    for (size_t j = 0; j < 3; ++j) out[3 * i + j] = static_cast<int64_t>(base[i * a.stride(0) + j * a.stride(1)]);
}
}  // namespace

std::vector<int64_t> to_indices(const Triangles& a, const std::string& what) {
  std::vector<int64_t> out(a.shape(0) * 3);
  const nb::dlpack::dtype t = a.dtype();
  const bool is_int = t.code == uint8_t(nb::dlpack::dtype_code::Int), is_uint = t.code == uint8_t(nb::dlpack::dtype_code::UInt);
  if (t.lanes == 1 && is_int && t.bits == 64) copy_indices<int64_t>(a, out);
  else if (t.lanes == 1 && is_int && t.bits == 32) copy_indices<int32_t>(a, out);
  else if (t.lanes == 1 && is_int && t.bits == 16) copy_indices<int16_t>(a, out);
  else if (t.lanes == 1 && is_int && t.bits == 8) copy_indices<int8_t>(a, out);
  else if (t.lanes == 1 && is_uint && t.bits == 64) copy_indices<uint64_t>(a, out);  // > int64 max wraps negative: rejected as out of range
  else if (t.lanes == 1 && is_uint && t.bits == 32) copy_indices<uint32_t>(a, out);
  else if (t.lanes == 1 && is_uint && t.bits == 16) copy_indices<uint16_t>(a, out);
  else if (t.lanes == 1 && is_uint && t.bits == 8) copy_indices<uint8_t>(a, out);
  else throw nb::type_error((what + ": faces must be an integer array (int8-64 or uint8-64)").c_str());
  return out;
}

glm::dvec3 to_vec3(const Vec3& a) { return {a(0), a(1), a(2)}; }

nb::ndarray<nb::numpy, const double, nb::ndim<2>> view_points(const std::vector<glm::dvec3>& v, nb::handle owner) {
  const size_t shape[2] = {v.size(), 3};
  return {reinterpret_cast<const double*>(v.data()), 2, shape, owner};
}
nb::ndarray<nb::numpy, const double, nb::ndim<1>> view_doubles(const std::vector<double>& v, nb::handle owner) {
  const size_t shape[1] = {v.size()};
  return {v.data(), 1, shape, owner};
}
nb::ndarray<nb::numpy, const uint32_t, nb::ndim<1>> view_u32(const std::vector<uint32_t>& v, nb::handle owner) {
  const size_t shape[1] = {v.size()};
  return {v.data(), 1, shape, owner};
}

namespace {
// Moves a vector to the heap; a capsule frees it when numpy drops the array.
// Returned as a Python object already, so no return-value policy (reference_internal of a
// property) is applied to an array that has its owner.
template <typename T, typename Elem, size_t N>
nb::object own(std::vector<T> v, const size_t (&shape)[N]) {
  auto* heap = new std::vector<T>(std::move(v));
  nb::capsule owner(heap, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, Elem, nb::ndim<N>>(reinterpret_cast<Elem*>(heap->data()), N, shape, owner),
                  nb::rv_policy::reference);
}
}  // namespace

nb::object own_points(std::vector<glm::dvec3> v) {
  const size_t shape[2] = {v.size(), 3};
  return own<glm::dvec3, double, 2>(std::move(v), shape);
}
nb::object own_doubles(std::vector<double> v) {
  const size_t shape[1] = {v.size()};
  return own<double, double, 1>(std::move(v), shape);
}
nb::object own_i32(std::vector<int32_t> v) {
  const size_t shape[1] = {v.size()};
  return own<int32_t, int32_t, 1>(std::move(v), shape);
}
nb::object own_u32(std::vector<uint32_t> v) {
  const size_t shape[1] = {v.size()};
  return own<uint32_t, uint32_t, 1>(std::move(v), shape);
}

nb::object own_u32_rows(std::vector<uint32_t> v, size_t cols) {
  const size_t shape[2] = {v.size() / cols, cols};
  return own<uint32_t, uint32_t, 2>(std::move(v), shape);
}
nb::object own_i32_rows(std::vector<int32_t> v, size_t cols) {
  const size_t shape[2] = {v.size() / cols, cols};
  return own<int32_t, int32_t, 2>(std::move(v), shape);
}

}  // namespace kcbp::py
