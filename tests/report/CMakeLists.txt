add_library(cramq_report_testing STATIC fetch_episodes.cpp)
target_link_libraries(cramq_report_testing PUBLIC cramq_fixture_db cramq_core SQLite::SQLite3 GTest::gtest PRIVATE cramq_warnings)
target_compile_definitions(cramq_report_testing PRIVATE CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

cramq_add_test(NAME report_tests
  SOURCES episode_test.cpp diff_test.cpp timeline_test.cpp check_html_test.cpp
  LIBS cramq_report cramq_report_testing nlohmann_json::nlohmann_json SQLite::SQLite3
  LABELS report)

cramq_add_test(NAME report_cli_tests
  SOURCES diff_cli_test.cpp check_cli_test.cpp stats_cli_test.cpp
  LIBS cramq_cli cramq_report_testing nlohmann_json::nlohmann_json SQLite::SQLite3
  LABELS report)

cramq_add_test(NAME report_recorded_tests
  SOURCES diff_recorded_test.cpp check_identity_test.cpp
  LIBS nlohmann_json::nlohmann_json SQLite::SQLite3
  LABELS report)
add_dependencies(report_recorded_tests cramq)

# Headless Chromium on the page the real CLI writes (#16 item 6): chromium must be installed.
cramq_add_test(NAME report_browser_tests
  SOURCES timeline_browser_test.cpp
  LIBS nlohmann_json::nlohmann_json SQLite::SQLite3
  LABELS report browser)
