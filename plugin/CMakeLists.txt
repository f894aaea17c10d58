# libkcbp_collision.so: the MuJoCo plugin, linked against the pinned mujoco 4.0.0 wheel.
set(KCBP_MUJOCO_LIB ${KCBP_MUJOCO_DIR}/libmujoco.so.4.0.0)
if(NOT EXISTS ${KCBP_MUJOCO_LIB})
  message(FATAL_ERROR "${KCBP_MUJOCO_LIB} not found: KCBP_MUJOCO_DIR must be the mujoco 4.0.0 wheel's folder")
endif()
# Imported once here; sim_tests links the same target.
add_library(kcbp_mujoco SHARED IMPORTED GLOBAL)
set_target_properties(kcbp_mujoco PROPERTIES
  IMPORTED_LOCATION ${KCBP_MUJOCO_LIB}
  IMPORTED_NO_SONAME FALSE
  INTERFACE_INCLUDE_DIRECTORIES ${KCBP_MUJOCO_DIR}/include)

add_library(kcbp_collision SHARED
  register.cc
  kcbp_collision.cc
  config.cc
  model_build.cc
  mesh_cache.cc
  support_backend.cc
  collision_table.cc
  contact_memory_state.cc
  visualize.cc
)
target_link_libraries(kcbp_collision PRIVATE kcbp_core kcbp_mujoco)
if(TARGET kcbp_gl)
  target_link_libraries(kcbp_collision PRIVATE kcbp_gl)
  target_compile_definitions(kcbp_collision PRIVATE KCBP_HAVE_GL)
endif()
# Hidden symbols: two plugin libraries (or kcbp_core linked elsewhere) never interpose each other.
set_target_properties(kcbp_collision PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  BUILD_RPATH ${KCBP_MUJOCO_DIR} INSTALL_RPATH ${KCBP_MUJOCO_DIR})
# Missing symbols fail at link time, not at load. Not under sanitizers: a sanitized shared library
# takes the sanitizer runtime from the executable that loads it.
if(NOT KCBP_SANITIZE)
  target_link_options(kcbp_collision PRIVATE -Wl,--no-undefined)
endif()
