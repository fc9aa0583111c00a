# test_e2e: spmscand started on the sim driver in a temp directory, judged by the simulated piezo's
# recorded true displacement. Included from tests/CMakeLists.txt by add_subdirectory(e2e).
include(GoogleTest)

file(GLOB SPMSCAN_E2E_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/*.cpp)
if(SPMSCAN_E2E_TESTS AND TARGET spmscand)
  add_executable(test_e2e ${SPMSCAN_E2E_TESTS})
  target_link_libraries(test_e2e PRIVATE spmscan_drivers spmscan_scan nlohmann_json::nlohmann_json
                                         GTest::gtest_main)
  target_compile_definitions(test_e2e PRIVATE SPMSCAND="$<TARGET_FILE:spmscand>"
                             SPMSCAND_UNIT="${PROJECT_BINARY_DIR}/systemd/spmscand.service"
                             SPMSCAND_CONFIG="${PROJECT_SOURCE_DIR}/config/spmscand.json")
  add_dependencies(test_e2e spmscand)
  # Each test starts its own daemon; 300 s caps one that hangs (the suite takes ~2 minutes).
  gtest_discover_tests(test_e2e DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 LABELS e2e)
endif()
