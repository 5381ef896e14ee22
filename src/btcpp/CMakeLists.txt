# cramq_btcpp: BehaviorTree.CPP 4's log files (.btlog, .btdb) as episode sources (docs/btcpp.md).
# The tree XML is read with expat (Debian libexpat1-dev): the loggers write plain element/attribute
# XML, for which a streaming C parser is all that is needed.
find_package(EXPAT REQUIRED)
add_library(cramq_btcpp
  episode_builder.cpp
  files.cpp
  mapping.cpp
  tree_xml.cpp)
add_library(cramq::btcpp ALIAS cramq_btcpp)
target_link_libraries(cramq_btcpp
  PUBLIC cramq_core cramq_log
  PRIVATE EXPAT::EXPAT SQLite::SQLite3 nlohmann_json::nlohmann_json cramq_warnings)
