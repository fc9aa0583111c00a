# One GoogleTest executable per folder of tests/, each test registered with ctest.
include(GoogleTest)

file(GLOB SPMSCAN_MODEL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
add_executable(test_model ${SPMSCAN_MODEL_TESTS})
target_link_libraries(test_model PRIVATE spmscan_model spmscan_schema GTest::gtest_main)
gtest_discover_tests(test_model DISCOVERY_TIMEOUT 60)

file(GLOB SPMSCAN_HCE_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/hce/*.cpp)
add_executable(test_hce ${SPMSCAN_HCE_TESTS})
target_link_libraries(test_hce PRIVATE spmscan_hce GTest::gtest_main)
gtest_discover_tests(test_hce DISCOVERY_TIMEOUT 60)

file(GLOB SPMSCAN_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(SPMSCAN_CLI_TESTS)
  add_executable(test_cli ${SPMSCAN_CLI_TESTS})
  target_link_libraries(test_cli PRIVATE spmscan_schema nlohmann_json::nlohmann_json GTest::gtest_main)
  target_compile_definitions(test_cli PRIVATE SPMSCAN_CLI="$<TARGET_FILE:spmscan>")
  add_dependencies(test_cli spmscan)
  gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
endif()
