cmake_minimum_required(VERSION 3.22)
project(kcbp VERSION 0.1.0 LANGUAGES C CXX)

# Options live here and nowhere else.
option(KCBP_BUILD_TESTS "Build the GoogleTest programs" ON)
option(KCBP_BUILD_PLUGIN "Build the MuJoCo plugin and its scene tests" ON)
option(KCBP_BUILD_GL "Build the OpenGL support search" ON)
set(KCBP_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address,undefined")
option(KCBP_FUZZ "Build the libFuzzer targets (clang only)" OFF)
option(KCBP_AVX "Compile for AVX on x86-64: the instruction set MuJoCo's own 4.0.0 wheel already requires" ON)
set(KCBP_MUJOCO_DIR "" CACHE PATH "Folder of the mujoco wheel (include/ and libmujoco.so.4.0.0)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# The support-search reference and every backend must round identically: no FMA contraction.
add_compile_options(-ffp-contract=off -Wall -Wextra -Wno-unused-parameter)
# AVX (not AVX2, not FMA) is what the mujoco wheel's libmujoco is compiled for (its mju_dot runs
# ymm instructions unconditionally), so a CPU that runs MuJoCo runs this too. AVX's three-operand
# encoding and eight float lanes take 12-18% off the collision queries' instructions (kcbp collide
# over kcbp_bench_collide's poses, k 26); without FMA the float results stay bit for bit the same.
if(KCBP_AVX AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  add_compile_options(-mavx)
endif()
if(KCBP_SANITIZE)
  add_compile_options(-fsanitize=${KCBP_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${KCBP_SANITIZE})
endif()

if(KCBP_FUZZ)
  # Coverage instrumentation everywhere; only the fuzz binaries link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Threads REQUIRED)
find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
set(CGAL_DO_NOT_WARN_ABOUT_CMAKE_BUILD_TYPE TRUE)
find_package(CGAL REQUIRED)
if(KCBP_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

# kcbp_test(name source... LIBS lib...): one GoogleTest program registered with ctest,
# run from the repository root so tests find models/ the way a user's clone has it.
function(kcbp_test name)
  cmake_parse_arguments(T "" "" "LIBS;ENV" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT
    "KCBP_MODELS=${PROJECT_SOURCE_DIR}/models;KCBP_PLUGIN_DIR=${CMAKE_LIBRARY_OUTPUT_DIRECTORY};${T_ENV}")
endfunction()

add_subdirectory(kcbp_core)
if(KCBP_BUILD_GL AND EXISTS ${PROJECT_SOURCE_DIR}/gl_search/CMakeLists.txt)
  add_subdirectory(gl_search)
endif()
# The CLI offers the GL backends when gl_search is built.
if(TARGET kcbp_gl)
  target_link_libraries(kcbp PRIVATE kcbp_gl)
  target_compile_definitions(kcbp PRIVATE KCBP_HAVE_GL)
endif()
if(KCBP_BUILD_PLUGIN)
  if(NOT KCBP_MUJOCO_DIR)
    message(FATAL_ERROR "KCBP_MUJOCO_DIR is not set: point it at the mujoco 4.0.0 wheel's folder (make build does this)")
  endif()
  foreach(dir plugin sim_tests)
    if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
      add_subdirectory(${dir})
    endif()
  endforeach()
endif()
if(KCBP_BUILD_TESTS)
  add_subdirectory(fuzz)
endif()
