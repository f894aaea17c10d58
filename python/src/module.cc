// kcbp._ext: the compiled half of the kcbp package (kcbp/__init__.py re-exports it).
#include <nanobind/nanobind.h>

#include "backend.h"
#include "bindings.h"
#include "kcbp/error.h"

namespace nb = nanobind;

NB_MODULE(_ext, m) {
  m.doc() = "kcbp native core: k-CBP construction, k-CBP BVH meshes and contact queries";
  // InputError derives from std::invalid_argument and so already maps to ValueError; a backend
  // that cannot run on this machine is a RuntimeError.
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const kcbp::BackendError& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
  m.def("backends", [] { return kcbp::py::backend_names(); }, "Names accepted by backend=, comma-separated.");
  kcbp::py::bind_build(m);
  kcbp::py::bind_mesh(m);
  kcbp::py::bind_collide(m);
}
