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
# The Python writer module, into the prefix's Python package folder: the one the configured python3 has
# on sys.path under the prefix (Debian's python3: lib/python3.X/dist-packages under /usr/local), else
# lib/python3/dist-packages (then on PYTHONPATH). The installed copy knows the way from its folder to
# the installed libcramq_log_c, so it needs no CRAMQ_LOG_LIB.
if(TARGET cramq_log_c AND EXISTS "${PROJECT_SOURCE_DIR}/tools/python/cramq_log.py")
  set(_cramq_pythondir "")
  find_package(Python3 COMPONENTS Interpreter QUIET)
  if(Python3_Interpreter_FOUND)
    execute_process(
      COMMAND ${Python3_EXECUTABLE} -c
        "import sys; p = sys.argv[1].rstrip('/') + '/'; print(next((x[len(p):] for x in sys.path if x.startswith(p) and x.rstrip('/').endswith(('dist-packages', 'site-packages'))), ''))"
        "${CMAKE_INSTALL_PREFIX}"
      OUTPUT_VARIABLE _cramq_pythondir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  endif()
  if(_cramq_pythondir STREQUAL "")
    set(_cramq_pythondir "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
  endif()
  set(CRAMQ_INSTALL_PYTHONDIR "${_cramq_pythondir}" CACHE STRING
    "Where cmake --install puts the Python module cramq_log, relative to the prefix")
  file(RELATIVE_PATH CRAMQ_PYTHON_TO_LIBDIR "/prefix/${CRAMQ_INSTALL_PYTHONDIR}" "/prefix/${CMAKE_INSTALL_LIBDIR}")
  configure_file(tools/python/cramq_log.py ${CMAKE_CURRENT_BINARY_DIR}/python/cramq_log.py @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/python/cramq_log.py DESTINATION ${CRAMQ_INSTALL_PYTHONDIR})
endif()
