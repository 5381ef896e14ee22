# BehaviorTree.CPP log import (label `btcpp`), on the real files of ../shared/real-logs/btcpp.
cramq_add_test(NAME btcpp_tests
  SOURCES btcpp_test.cpp btcpp_cli_test.cpp
  LIBS cramq_btcpp cramq_store cramq_log SQLite::SQLite3
  LABELS btcpp)
target_include_directories(btcpp_tests PRIVATE ${PROJECT_SOURCE_DIR}/src/btcpp)
add_dependencies(btcpp_tests cramq)
