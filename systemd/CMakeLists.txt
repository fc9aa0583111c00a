# The systemd unit and account of spmscand, configured with the install paths.
include(GNUInstallDirs)
configure_file(spmscand.service.in ${CMAKE_CURRENT_BINARY_DIR}/spmscand.service @ONLY)
set(SPMSCAN_SYSTEMD_UNITDIR "lib/systemd/system" CACHE STRING "Where the unit is installed")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/spmscand.service DESTINATION ${SPMSCAN_SYSTEMD_UNITDIR})
install(FILES spmscan.sysusers DESTINATION lib/sysusers.d RENAME spmscan.conf)
