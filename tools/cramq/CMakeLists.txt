# cramq_cli: every subcommand as a library, so tests can run them in-process; cramq: main() only.
add_library(cramq_cli STATIC
  cli.cpp
  output.cpp
  version_command.cpp
  # -- command sources: one line each --
  check_command.cpp
  repl_command.cpp
  query_command.cpp
  timeline_command.cpp
  stats_command.cpp
  record_command.cpp
  info_command.cpp
  verify_command.cpp
  dump_command.cpp
  convert_command.cpp
  diff_command.cpp
  import_command.cpp
  export_command.cpp
)
target_include_directories(cramq_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(cramq_cli PRIVATE CRAMQ_VERSION="${PROJECT_VERSION}")
target_link_libraries(cramq_cli PUBLIC cramq_core CLI11::CLI11 nlohmann_json::nlohmann_json PRIVATE cramq_warnings)
foreach(component log btcpp source exec store datalog prolog report)
  if(TARGET cramq_${component})
    target_link_libraries(cramq_cli PUBLIC cramq_${component})
  endif()
endforeach()

# cramq repl: line editing and history (Debian libreadline-dev).
target_link_libraries(cramq_cli PRIVATE readline)

add_executable(cramq main.cpp)
target_link_libraries(cramq PRIVATE cramq_cli cramq_warnings)
install(TARGETS cramq RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
