# The libFuzzer targets (configure with -DSPMSCAN_FUZZ=ON and clang++; fuzz/run.sh does).
include(${CMAKE_CURRENT_SOURCE_DIR}/targets.cmake)

foreach(t ${SPMSCAN_FUZZ_TARGETS})
  spmscan_fuzz_sources(${t} sources libs)
  add_executable(fuzz_${t} ${sources})
  target_link_libraries(fuzz_${t} PRIVATE ${libs})
  spmscan_fuzz_includes(fuzz_${t})
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
add_custom_target(fuzz_all)
foreach(t ${SPMSCAN_FUZZ_TARGETS})
  add_dependencies(fuzz_all fuzz_${t})
endforeach()
