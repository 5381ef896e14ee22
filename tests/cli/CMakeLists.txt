cramq_add_test(NAME cli_tests SOURCES cli_test.cpp LIBS cramq_cli LABELS cli)

# #14 item 11: lost writes through the real CLI (/dev/full, a full tmpfs when run as root).
cramq_add_test(NAME cli_output_tests SOURCES output_errors_test.cpp LABELS cli)

# #14 items 14 and 20: rule, query, facts and baseline files that are not regular files.
cramq_add_test(NAME cli_input_tests SOURCES input_files_test.cpp LABELS cli)

# #14 items 13 and 9: escapes and invalid UTF-8 from logs in the CLI's output.
cramq_add_test(NAME cli_display_tests SOURCES display_text_test.cpp
  LIBS cramq_fixture_db nlohmann_json::nlohmann_json LABELS cli)

# #16 item 1: the conventions of docs/cli.md in every subcommand, through the real binary.
cramq_add_test(NAME cli_conventions_tests SOURCES conventions_test.cpp
  LIBS nlohmann_json::nlohmann_json LABELS cli)

# #16 item 5: bash completion driven in a real bash, man pages rendered by man.
cramq_add_test(NAME cli_completion_tests SOURCES completion_test.cpp LABELS cli)
add_dependencies(cli_completion_tests cramq_man)

# #16 item 2: readable values in tables, exact ones in CSV/JSON, through the real binary and run_query.
cramq_add_test(NAME cli_readable_values_tests SOURCES readable_values_test.cpp
  LIBS cramq_cli nlohmann_json::nlohmann_json LABELS cli)

# #14 item 15: no scratch database or spooled input left in $TMPDIR after SIGINT, SIGTERM or SIGHUP.
cramq_add_test(NAME cli_signal_cleanup_tests SOURCES signal_cleanup_test.cpp LABELS cli)
