# cramq_exec: the plan runtime and the simulated kitchen; writes episodes through cramq_log only.
add_library(cramq_exec
  concurrency.cpp
  episode.cpp
  plans.cpp
  runtime.cpp
  scenario.cpp
  task_scope.cpp
  world.cpp)
add_library(cramq::exec ALIAS cramq_exec)
target_link_libraries(cramq_exec PUBLIC cramq_core cramq_log PRIVATE nlohmann_json::nlohmann_json cramq_warnings)
