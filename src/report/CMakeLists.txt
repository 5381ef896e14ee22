# cramq_report: check, diff and timeline over cramq databases (it never reads a log file itself).
add_library(cramq_report
  episode_loader.cpp
  diff_groups.cpp
  diff_compare.cpp
  diff_batch.cpp
  diff_format.cpp
  inputs.cpp
  timeline_svg.cpp
  timeline_model.cpp
  timeline_map.cpp
  timeline_page_assets.cpp
  timeline_html.cpp
  timeline_compare.cpp
  check_html.cpp
  stats.cpp
  stats_format.cpp
  stats_html.cpp
  check_run.cpp
  check_format.cpp)
add_library(cramq::report ALIAS cramq_report)
target_link_libraries(cramq_report
  PUBLIC cramq_core cramq_store cramq_datalog
  PRIVATE SQLite::SQLite3 nlohmann_json::nlohmann_json cramq_warnings)
# Logs given on the command line are imported through the store's importer, which exists once the log
# library does.
if(TARGET cramq_log)
  target_compile_definitions(cramq_report PRIVATE CRAMQ_REPORT_HAS_IMPORTER=1)
endif()
