# The daemon's libraries and spmscand. Each library globs its own folder.

# spmscan_daemon_lib(name folders... LINK libs...): a static library of daemon/<folder>/*.cpp.
function(spmscan_daemon_lib name)
  cmake_parse_arguments(ARG "" "" "FOLDERS;LINK" ${ARGN})
  set(sources "")
  foreach(folder ${ARG_FOLDERS})
    file(GLOB found CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
    list(APPEND sources ${found})
  endforeach()
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_LINK})
endfunction()

# spmscan_engine: the real-time engine (RT thread, snapshots, pipeline, faults).
spmscan_daemon_lib(spmscan_engine FOLDERS engine
                   LINK spmscan_drivers spmscan_hce spmscan_scan spmscan_rt Threads::Threads)
# GCC's -O2 vectorizes only loops of a known trip count; the RT stages run over spans.
target_compile_options(spmscan_engine PRIVATE -fno-math-errno
                       $<$<CXX_COMPILER_ID:GNU>:-fvect-cost-model=dynamic>)

# spmscan_rpc: JSON-RPC 2.0 server on Boost.Asio (Unix socket, optional TCP).
spmscan_daemon_lib(spmscan_rpc FOLDERS rpc
                   LINK spmscan_model spmscan_schema Boost::headers nlohmann_json::nlohmann_json
                        Threads::Threads)

# spmscan_codec: the JSON codec of the settings (field reader with JSON paths, section forms),
# below both the config and the API.
spmscan_daemon_lib(spmscan_codec FOLDERS codec
                   LINK spmscan_engine spmscan_schema nlohmann_json::nlohmann_json)

# spmscan_config: the configuration file (parsed, validated, embedded default).
spmscan_daemon_lib(spmscan_config FOLDERS config
                   LINK spmscan_codec spmscan_rpc spmscan_drivers spmscan_schema)

# spmscan_api: persistence and the API methods on the engine.
spmscan_daemon_lib(spmscan_api FOLDERS api
                   LINK spmscan_config spmscan_codec spmscan_engine spmscan_rpc spmscan_schema
                        spmscan_fit spmscan_calib)

# spmscan_service: the service shell (signals, systemd notify, logging, the app that wires it).
spmscan_daemon_lib(spmscan_service FOLDERS service
                   LINK spmscan_api spdlog::spdlog PkgConfig::SYSTEMD)
target_compile_definitions(spmscan_service PRIVATE SPMSCAN_VERSION="${PROJECT_VERSION}")

# spmscand: the system service.
add_executable(spmscand main.cpp)
target_link_libraries(spmscand PRIVATE spmscan_service)
install(TARGETS spmscand RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
