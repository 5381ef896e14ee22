# Installs the cramq binary, the public headers, the writer library and a CMake package,
# so that an executor can `find_package(cramq)` and link `cramq::log`.
include(CMakePackageConfigHelpers)
install(DIRECTORY include/cramq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(_cramq_export_targets cramq_core)
if(TARGET cramq_log)
  list(APPEND _cramq_export_targets cramq_log)
endif()
if(TARGET cramq_log_c)
  list(APPEND _cramq_export_targets cramq_log_c)
endif()
install(TARGETS ${_cramq_export_targets} cramq_warnings EXPORT cramqTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT cramqTargets NAMESPACE cramq:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cramq)
configure_package_config_file(cmake/cramqConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cramqConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cramq)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cramqConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cramqConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cramqConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cramq)
if(EXISTS "${PROJECT_SOURCE_DIR}/lib")
  install(DIRECTORY lib/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cramq/lib FILES_MATCHING PATTERN "*.dl")
endif()
# The example mapping of behaviour-tree nodes to goals and effects (docs/btcpp.md).
if(EXISTS "${PROJECT_SOURCE_DIR}/share/btcpp")
  install(DIRECTORY share/btcpp/ DESTINATION ${CMAKE_INSTALL_DATADIR}/cramq/btcpp FILES_MATCHING PATTERN "*.json")
endif()
