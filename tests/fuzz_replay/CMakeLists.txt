# The fuzz corpora replayed through the fuzz targets' entry points by the ordinary build:
# test_fuzz_<target>, with tests <target>.FuzzReplay.Corpus and <target>.FuzzReplay.Regressions.
include(${PROJECT_SOURCE_DIR}/fuzz/targets.cmake)

# The regression inputs too big to commit, written by the script into the build tree.
set(generated ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(OUTPUT ${generated}/stamp
                   COMMAND ${SPMSCAN_FUZZ_DIR}/gen_regressions.sh ${generated}
                   COMMAND ${CMAKE_COMMAND} -E touch ${generated}/stamp
                   DEPENDS ${SPMSCAN_FUZZ_DIR}/gen_regressions.sh
                   COMMENT "fuzz regression inputs (deep nesting)")
add_custom_target(fuzz_generated_regressions DEPENDS ${generated}/stamp)

foreach(t ${SPMSCAN_FUZZ_TARGETS})
  spmscan_fuzz_sources(${t} sources libs)
  add_executable(test_fuzz_${t} replay.cpp ${sources})
  target_link_libraries(test_fuzz_${t} PRIVATE ${libs} GTest::gtest_main)
  spmscan_fuzz_includes(test_fuzz_${t})
  target_compile_definitions(test_fuzz_${t} PRIVATE
                             SPMSCAN_FUZZ_CORPUS="${SPMSCAN_FUZZ_DIR}/corpus/${t}"
                             SPMSCAN_FUZZ_GENERATED="${generated}/${t}")
  add_dependencies(test_fuzz_${t} fuzz_generated_regressions)
  gtest_discover_tests(test_fuzz_${t} TEST_PREFIX "${t}." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 120)
endforeach()
