# cramq_source: which reader a file of episodes needs (cramq log, BehaviorTree.CPP .btlog/.btdb).
add_library(cramq_source episode_source.cpp)
add_library(cramq::source ALIAS cramq_source)
target_link_libraries(cramq_source PUBLIC cramq_core cramq_log PRIVATE cramq_btcpp cramq_warnings)
