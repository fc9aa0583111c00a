# targets.cmake: the fuzz targets — each one's sources and libraries, for the libFuzzer build
# (fuzz/CMakeLists.txt) and the corpus replay of the ordinary build (tests/fuzz_replay/).
# spmscan_fuzz_sources(<target> <out-var-sources> <out-var-libs>) after including this file.

set(SPMSCAN_FUZZ_DIR ${CMAKE_CURRENT_LIST_DIR})
set(SPMSCAN_FUZZ_TARGETS request config tunables loop_params fit_input)
# The persisted-output page (issue 10 item 2) joins once its decoder exists.
if(EXISTS ${PROJECT_SOURCE_DIR}/daemon/engine/output_page.hpp)
  list(APPEND SPMSCAN_FUZZ_TARGETS output_page)
endif()

find_package(CLI11 2.1 CONFIG REQUIRED)

function(spmscan_fuzz_sources target sources_var libs_var)
  set(sources ${SPMSCAN_FUZZ_DIR}/${target}.cpp)
  if(target STREQUAL "fit_input")
    list(APPEND sources ${PROJECT_SOURCE_DIR}/cli/table.cpp)
    set(libs spmscan_schema spmscan_fit CLI11::CLI11)
  elseif(target STREQUAL "loop_params")
    set(libs spmscan_schema)
  elseif(target STREQUAL "output_page")
    set(libs spmscan_engine)
  else()  # request, config, tunables: the daemon's service layer
    set(libs spmscan_api)
  endif()
  set(${sources_var} ${sources} PARENT_SCOPE)
  set(${libs_var} ${libs} PARENT_SCOPE)
endfunction()

# spmscan_fuzz_includes(<cmake-target>): the headers the fuzz sources use.
function(spmscan_fuzz_includes tgt)
  target_include_directories(${tgt} PRIVATE ${SPMSCAN_FUZZ_DIR} ${PROJECT_SOURCE_DIR}/cli
                             ${PROJECT_SOURCE_DIR})
endfunction()
