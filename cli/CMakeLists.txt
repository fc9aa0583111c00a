# spmscan: the command-line program (offline model tools; later a client of the daemon).
add_executable(spmscan main.cpp)
target_link_libraries(spmscan PRIVATE spmscan_schema)
