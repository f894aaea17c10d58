# Scene tests: MuJoCo models from models/scenes, stepped and checked against geometric answers.
add_library(kcbp_scene_support STATIC scene_variants.cc reference.cc contact_sets.cc)
# The plugin's headers (its plugin_state layout) and the core's they include; nothing linked.
target_include_directories(kcbp_scene_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/plugin
                           $<TARGET_PROPERTY:kcbp_core,INTERFACE_INCLUDE_DIRECTORIES>)
target_compile_definitions(kcbp_scene_support PUBLIC $<TARGET_PROPERTY:kcbp_core,INTERFACE_COMPILE_DEFINITIONS>)
target_link_libraries(kcbp_scene_support PUBLIC kcbp_mujoco)
target_compile_definitions(kcbp_scene_support PRIVATE
  KCBP_DEFAULT_PLUGIN_DIR="${CMAKE_LIBRARY_OUTPUT_DIRECTORY}" KCBP_DEFAULT_MODELS="${PROJECT_SOURCE_DIR}/models")

if(KCBP_BUILD_TESTS)
  foreach(t cavities assembly coherence config contacts contact_sets lifecycle manipulation memory threads)
    kcbp_test(sim_test_${t} test_${t}.cc fixture.cc LIBS kcbp_scene_support GTest::gtest)
    set_target_properties(sim_test_${t} PROPERTIES BUILD_RPATH ${KCBP_MUJOCO_DIR})
    add_dependencies(sim_test_${t} kcbp_collision)
  endforeach()
  kcbp_test(sim_test_dispatch test_dispatch.cc LIBS kcbp_scene_support)
  set_target_properties(sim_test_dispatch PROPERTIES BUILD_RPATH ${KCBP_MUJOCO_DIR})
  add_dependencies(sim_test_dispatch kcbp_collision)
endif()

# Step and compile time per scene: kcbp vs MuJoCo's hull vs MuJoCo's octree SDF vs convex
# decomposition, printed as ratios in one run (make bench).
add_executable(kcbp_bench_scenes bench_scenes.cc)
target_link_libraries(kcbp_bench_scenes PRIVATE kcbp_scene_support)
set_target_properties(kcbp_bench_scenes PROPERTIES BUILD_RPATH ${KCBP_MUJOCO_DIR})
add_dependencies(kcbp_bench_scenes kcbp_collision)
