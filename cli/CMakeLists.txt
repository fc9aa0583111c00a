# spmscan: the command-line program (offline model tools, and the client of spmscand).
find_package(CLI11 2.1 CONFIG REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

add_executable(spmscan
  main.cpp
  client_calibrate.cpp
  client_command.cpp
  client_commands.cpp
  client_connection.cpp
  client_model.cpp
  client_params.cpp
  client_print.cpp
  client_scan.cpp
  client_settings.cpp
  client_wait.cpp
  loop_args.cpp
  loop_compensate.cpp
  loop_families.cpp
  loop_fit.cpp
  loop_predict.cpp
  loop_plot.cpp
  loop_props.cpp
  loop_sample.cpp
  plot.cpp
  table.cpp
)
target_link_libraries(spmscan PRIVATE spmscan_schema spmscan_fit spmscan_hce CLI11::CLI11
                      PkgConfig::CAIRO Boost::headers nlohmann_json::nlohmann_json
                      Threads::Threads)
install(TARGETS spmscan RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
