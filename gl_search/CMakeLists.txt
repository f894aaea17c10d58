# gl_search: the support search on OpenGL (depth buffer, ping-pong, compute), headless over EGL or
# OSMesa. Links no GL library: libEGL / libOSMesa are opened with dlopen and every GL entry point
# comes through the committed glad2 loader (third_party/glad).
find_path(KCBP_EGL_INCLUDE_DIR EGL/egl.h)
find_path(KCBP_OSMESA_INCLUDE_DIR GL/osmesa.h)
if(NOT KCBP_EGL_INCLUDE_DIR OR NOT KCBP_OSMESA_INCLUDE_DIR)
  message(FATAL_ERROR "gl_search needs the EGL and OSMesa headers: apt-get install libegl-dev libosmesa6-dev "
                      "(or configure with -DKCBP_BUILD_GL=OFF)")
endif()

add_library(kcbp_glad STATIC third_party/glad/src/gl.c)
target_include_directories(kcbp_glad PUBLIC third_party/glad/include)

# Shaders are files in shaders/; embed_shaders.cmake turns them into one .cc at build time so the
# binaries do not need the source tree at run time.
set(KCBP_SHADER_FILES
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/gpu_layout.h
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/zbuffer.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/zbuffer.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/fullscreen.vert
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/pingpong.frag
  ${CMAKE_CURRENT_SOURCE_DIR}/shaders/support_reduce.comp)
set(KCBP_SHADER_CC ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cc)
string(REPLACE ";" "|" KCBP_SHADER_LIST "${KCBP_SHADER_FILES}")  # one shell word
add_custom_command(
  OUTPUT ${KCBP_SHADER_CC}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${KCBP_SHADER_CC} "-DINPUTS=${KCBP_SHADER_LIST}"
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  DEPENDS ${KCBP_SHADER_FILES} ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_shaders.cmake
  COMMENT "Embedding gl_search shaders" VERBATIM)

add_library(kcbp_gl STATIC
  src/backends.cc
  src/gl/faults.cc
  src/gl/dynamic_library.cc
  src/gl/gl_loader.cc
  src/gl/context_factory.cc
  src/gl/gl_worker.cc
  src/gl/shader_program.cc
  src/egl/egl_context.cc
  src/osmesa/osmesa_context.cc
  src/search/packed_problem.cc
  src/search/exact_resolve.cc
  src/search/gl_support_search.cc
  src/search/zbuffer_technique.cc
  src/search/pingpong_technique.cc
  src/search/compute_technique.cc
  ${KCBP_SHADER_CC})
target_include_directories(kcbp_gl PUBLIC include PRIVATE src shaders ${KCBP_EGL_INCLUDE_DIR} ${KCBP_OSMESA_INCLUDE_DIR})
target_link_libraries(kcbp_gl PUBLIC kcbp_core PRIVATE kcbp_glad ${CMAKE_DL_LIBS} Threads::Threads)
# EGL headers must not pull in X11.
target_compile_definitions(kcbp_gl PRIVATE EGL_NO_X11 MESA_EGL_NO_X11_HEADERS)

add_executable(kcbp_bench_gl bench/bench_gl.cc)
target_link_libraries(kcbp_bench_gl PRIVATE kcbp_gl)

if(KCBP_BUILD_TESTS)
  # Tests of internals (layout, resolution) see src/ and the loader.
  set(KCBP_GL_TEST_INTERNALS ${CMAKE_CURRENT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR}/shaders)
  kcbp_test(test_gl_resolve tests/test_gl_resolve.cc LIBS kcbp_gl)
  kcbp_test(test_gl_layout tests/test_gl_layout.cc tests/gl_test_contexts.cc LIBS kcbp_gl kcbp_glad)
  kcbp_test(test_gl_search tests/test_gl_search.cc tests/gl_test_contexts.cc LIBS kcbp_gl)
  kcbp_test(test_gl_faults tests/test_gl_faults.cc tests/gl_test_contexts.cc LIBS kcbp_gl)
  kcbp_test(test_gl_isolation tests/test_gl_isolation.cc tests/gl_test_contexts.cc LIBS kcbp_gl kcbp_glad)
  foreach(t test_gl_resolve test_gl_layout test_gl_search test_gl_faults test_gl_isolation)
    target_include_directories(${t} PRIVATE ${KCBP_GL_TEST_INTERNALS})
  endforeach()
endif()
