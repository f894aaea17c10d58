# Fuzz targets (issue: hardening). Always: a replay test per target that runs every committed
# corpus input (seeds and past crashes) through the same entry point. With KCBP_FUZZ (clang):
# the libFuzzer binaries themselves, run by scripts/fuzz.sh.
set(KCBP_FUZZ_TARGETS mesh_file points)
foreach(t ${KCBP_FUZZ_TARGETS})
  add_executable(replay_${t} fuzz_${t}.cc replay_main.cc)
  target_link_libraries(replay_${t} PRIVATE kcbp_core)
  add_test(NAME fuzz_replay_${t} COMMAND replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(KCBP_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cc)
    target_link_libraries(fuzz_${t} PRIVATE kcbp_core)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  endif()
endforeach()
