# One GoogleTest executable per folder of tests/, each test registered with ctest.
include(GoogleTest)

file(GLOB SPMSCAN_MODEL_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
add_executable(test_model ${SPMSCAN_MODEL_TESTS})
target_link_libraries(test_model PRIVATE spmscan_model spmscan_schema GTest::gtest_main)
gtest_discover_tests(test_model DISCOVERY_TIMEOUT 60)

# spmscan_test_suite(folder libraries...): tests/<folder>/*.cpp as test_<folder>, if any.
function(spmscan_test_suite folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(sources)
    add_executable(test_${folder} ${sources})
    target_link_libraries(test_${folder} PRIVATE ${ARGN} GTest::gtest_main)
    # The source tree, for tests that read its config/ and docs/ (independent of how __FILE__
    # is spelled: ccache's base_dir makes it relative).
    target_compile_definitions(test_${folder} PRIVATE SPMSCAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    gtest_discover_tests(test_${folder} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# The counting operator new/delete of the tests' allocation checks (tests/common/alloc_counter.hpp).
add_library(spmscan_test_alloc OBJECT common/alloc_counter.cpp)
target_include_directories(spmscan_test_alloc PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

spmscan_test_suite(family spmscan_family spmscan_schema)
spmscan_test_suite(hce spmscan_hce)
spmscan_test_suite(sim spmscan_sim)
spmscan_test_suite(fit spmscan_fit spmscan_sim)
spmscan_test_suite(calib spmscan_calib spmscan_sim)
spmscan_test_suite(scan spmscan_scan)
spmscan_test_suite(schema spmscan_schema)

file(GLOB SPMSCAN_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(SPMSCAN_CLI_TESTS)
  add_executable(test_cli ${SPMSCAN_CLI_TESTS})
  target_link_libraries(test_cli PRIVATE spmscan_schema nlohmann_json::nlohmann_json Boost::headers
                        Threads::Threads GTest::gtest_main)
  target_compile_definitions(test_cli PRIVATE SPMSCAN_CLI="$<TARGET_FILE:spmscan>")
  add_dependencies(test_cli spmscan)
  gtest_discover_tests(test_cli DISCOVERY_TIMEOUT 60)
endif()

spmscan_test_suite(drivers spmscan_drivers spmscan_engine)
spmscan_test_suite(engine spmscan_engine spmscan_calib)
spmscan_test_suite(rpc spmscan_rpc)
spmscan_test_suite(service spmscan_api spmscan_sim)
spmscan_test_suite(service_shell spmscan_service)

foreach(suite test_sim test_drivers test_engine)
  target_link_libraries(${suite} PRIVATE spmscan_test_alloc)
endforeach()

add_subdirectory(e2e)
add_subdirectory(fuzz_replay)
