# spmscan: the command-line program (offline model tools; later a client of the daemon).
find_package(CLI11 2.1 CONFIG REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_executable(spmscan
  main.cpp
  loop_args.cpp
  loop_compensate.cpp
  loop_fit.cpp
  loop_plot.cpp
  loop_props.cpp
  loop_sample.cpp
  plot.cpp
  table.cpp
)
target_link_libraries(spmscan PRIVATE spmscan_schema spmscan_fit spmscan_hce CLI11::CLI11
                      PkgConfig::CAIRO)
install(TARGETS spmscan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
