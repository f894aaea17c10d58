# kcbp_core: the geometry library, free of MuJoCo and GL.
# CGAL is confined to hull_cgal.cc and mesh_io_cgal.cc (each takes ~20 s to compile).
add_library(kcbp_core STATIC
  src/approx_hull.cc
  src/convexity.cc
  src/build.cc
  src/halfspace.cc
  src/hull_cgal.cc
  src/kdop.cc
  src/mesh_io_cgal.cc
  src/mesh_io_obj.cc
  src/mesh_io_off.cc
  src/mesh_io_ply.cc
  src/mesh_limits.cc
  src/normals.cc
  src/sphere_partition.cc
  src/support_search.cc
  # collision
  src/bvh_build.cc
  src/bvh_ray.cc
  src/orient.cc
  src/clip_polytope.cc
  src/collide_common.cc
  src/collide_mesh.cc
  src/collide_primitive.cc
  src/collide_plane.cc
  src/contact_reduce.cc
  src/contact_memory.cc
  src/convex_patch.cc
  src/mesh_contacts.cc
  src/obb.cc
  src/patch_normal.cc
  src/primitive_sdf.cc
  src/triangle_tests.cc
)
target_include_directories(kcbp_core PUBLIC include)
target_link_libraries(kcbp_core PUBLIC glm::glm Threads::Threads PRIVATE CGAL::CGAL embree)
target_compile_definitions(kcbp_core PUBLIC GLM_FORCE_XYZW_ONLY GLM_ENABLE_EXPERIMENTAL)

add_executable(kcbp tools/kcbp_main.cc tools/cmd_build.cc)
target_link_libraries(kcbp PRIVATE kcbp_core)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/cmd_collide.cc)
  target_sources(kcbp PRIVATE tools/cmd_collide.cc)
  target_compile_definitions(kcbp PRIVATE KCBP_HAVE_COLLIDE_CLI)
endif()

# An OBB tree on the same BVH topology: the benchmark's comparison of node volumes (tested too).
add_library(kcbp_bench_obb STATIC bench/obb_tree.cc)
target_link_libraries(kcbp_bench_obb PUBLIC kcbp_core)

add_executable(kcbp_bench_collide bench/bench_collide.cc)
target_link_libraries(kcbp_bench_collide PRIVATE kcbp_core kcbp_bench_obb)

add_executable(kcbp_bench_build bench/bench_build.cc)
target_link_libraries(kcbp_bench_build PRIVATE kcbp_core)

set(KCBP_CORE_TESTS approx_hull build convexity halfspace mesh_io normals sphere_partition support_search)
# collision core
list(APPEND KCBP_CORE_TESTS collide_pairs collide_contacts candidate_cache ray_cast orient)
if(KCBP_BUILD_TESTS)
  foreach(t ${KCBP_CORE_TESTS})
    kcbp_test(test_${t} tests/test_${t}.cc LIBS kcbp_core)
  endforeach()
  kcbp_test(test_obb_tree tests/test_obb_tree.cc LIBS kcbp_bench_obb kcbp_core)
endif()
