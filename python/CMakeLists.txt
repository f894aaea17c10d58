# The kcbp Python extension (kcbp._ext), built by scikit-build-core from pyproject.toml.
# It compiles kcbp_core from the repository's sources (and gl_search, when present and wanted) so
# the extension never depends on the state of another build folder.
cmake_minimum_required(VERSION 3.22)
project(kcbp_python LANGUAGES C CXX)

set(KCBP_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. CACHE PATH "The kcbp repository (kcbp_core/, gl_search/, build/)")
get_filename_component(KCBP_REPO_ROOT ${KCBP_REPO_ROOT} ABSOLUTE)
option(KCBP_PY_GL "Link the OpenGL support search (gl_search/) into the extension" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # kcbp_core is static and ends up in a shared module
# The same rounding as the main build: the support search must match its reference bit for bit.
add_compile_options(-ffp-contract=off -Wall -Wextra -Wno-unused-parameter)
# AVX on x86-64, as the main build (../CMakeLists.txt, KCBP_AVX: what the mujoco wheel requires).
option(KCBP_AVX "Compile for AVX on x86-64" ON)
if(KCBP_AVX AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_compile_options(-mavx)
endif()

find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module OPTIONAL_COMPONENTS Development.SABIModule)
find_package(nanobind CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)

# kcbp_core's CMakeLists registers its tests through kcbp_test (top level); they are off here and
# EXCLUDE_FROM_ALL keeps its CLI and benchmarks out of this build.
set(KCBP_BUILD_TESTS OFF)
function(kcbp_test)
endfunction()
add_subdirectory(${KCBP_REPO_ROOT}/kcbp_core kcbp_core EXCLUDE_FROM_ALL)
if(KCBP_PY_GL AND EXISTS ${KCBP_REPO_ROOT}/gl_search/CMakeLists.txt)
  add_subdirectory(${KCBP_REPO_ROOT}/gl_search gl_search EXCLUDE_FROM_ALL)
endif()

nanobind_add_module(_ext STABLE_ABI NB_STATIC
  src/module.cc
  src/arrays.cc
  src/bind_build.cc
  src/bind_mesh.cc
  src/bind_collide.cc
  src/backend.cc)
target_link_libraries(_ext PRIVATE kcbp_core)
if(TARGET kcbp_gl)
  target_link_libraries(_ext PRIVATE kcbp_gl)
  target_compile_definitions(_ext PRIVATE KCBP_HAVE_GL)
endif()
# Where the package looks for the plugin (build/lib/libkcbp_collision.so) when KCBP_PLUGIN is unset.
configure_file(kcbp/_paths.py.in ${CMAKE_CURRENT_BINARY_DIR}/_paths.py @ONLY)
install(TARGETS _ext LIBRARY DESTINATION kcbp)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_paths.py DESTINATION kcbp)
