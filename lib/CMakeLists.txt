# spmscan_model: the loop model of both papers — pure: no I/O, logging, threads or globals.
add_library(spmscan_model STATIC
  model/approximation.cpp
  model/characteristic.cpp
  model/composite.cpp
  model/fourier.cpp
  model/loop.cpp
  model/loop_params.cpp
  model/properties.cpp
)
target_include_directories(spmscan_model PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(spmscan_model PUBLIC cxx_std_20)

# spmscan_schema: the loop parameter object as JSON (parsing, printing; no I/O), and the one safe
# parse of every JSON text (json_guard).
add_library(spmscan_schema STATIC schema/family_json.cpp schema/json_guard.cpp schema/loop_json.cpp)
target_link_libraries(spmscan_schema PUBLIC spmscan_family spmscan_model
                      nlohmann_json::nlohmann_json)

# spmscan_family: the loop families of the 2020 paper by name — pulses, piecewise-linear,
# hybrid, double and triple loops (pure).
file(GLOB SPMSCAN_FAMILY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/family/*.cpp)
add_library(spmscan_family STATIC ${SPMSCAN_FAMILY_SOURCES})
target_link_libraries(spmscan_family PUBLIC spmscan_model Eigen3::Eigen)

# spmscan_hce: the hysteresis compensation element — inverse, minor-loop memory (pure, no
# allocation per sample).
# -fno-math-errno lets sqrt vectorize (nothing here reads errno).
add_library(spmscan_hce STATIC
  hce/axis.cpp
  hce/branch_table.cpp
  hce/correction.cpp
  hce/creep.cpp
  hce/inverse.cpp
  hce/memory.cpp
  hce/minor_law.cpp
  hce/forward.cpp
)
target_link_libraries(spmscan_hce PUBLIC spmscan_family spmscan_model)
target_compile_options(spmscan_hce PRIVATE -fno-math-errno)

# spmscan_sim: the simulated piezo — a physically different model from the compensator.
file(GLOB SPMSCAN_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sim/*.cpp)
add_library(spmscan_sim STATIC ${SPMSCAN_SIM_SOURCES})
target_link_libraries(spmscan_sim PUBLIC spmscan_model)

# spmscan_fit: identification of loop parameters from measured points (Eigen least squares).
file(GLOB SPMSCAN_FIT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fit/*.cpp)
add_library(spmscan_fit STATIC ${SPMSCAN_FIT_SOURCES})
target_link_libraries(spmscan_fit PUBLIC spmscan_hce spmscan_family spmscan_model spmscan_scan
                      Eigen3::Eigen)

# spmscan_scan: scan trajectories, the window transform and drift (pure).
file(GLOB SPMSCAN_SCAN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scan/*.cpp)
add_library(spmscan_scan STATIC ${SPMSCAN_SCAN_SOURCES})
target_link_libraries(spmscan_scan PUBLIC spmscan_model)

# spmscan_rt: wait-free handoffs between the RT thread and the others (atomics only, header-only).
add_library(spmscan_rt INTERFACE)
target_include_directories(spmscan_rt INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(spmscan_rt INTERFACE cxx_std_20)


# spmscan_calib: the calibration run's drive sequences and the identification pipeline (pure).
file(GLOB SPMSCAN_CALIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/calib/*.cpp)
add_library(spmscan_calib STATIC ${SPMSCAN_CALIB_SOURCES})
target_link_libraries(spmscan_calib PUBLIC spmscan_fit spmscan_hce spmscan_model)
