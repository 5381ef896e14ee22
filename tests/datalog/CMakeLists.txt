add_library(cramq_datalog_testing STATIC kitchen_db.cpp docs_examples.cpp random_programs.cpp)
target_include_directories(cramq_datalog_testing PUBLIC ${PROJECT_SOURCE_DIR}/src/datalog)
target_link_libraries(cramq_datalog_testing PUBLIC cramq_datalog cramq_fixture_db SQLite::SQLite3 GTest::gtest PRIVATE cramq_warnings)
target_compile_definitions(cramq_datalog_testing PRIVATE
  CRAMQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" CRAMQ_BINARY_DIR="${PROJECT_BINARY_DIR}")

cramq_add_test(NAME datalog_answer_tests SOURCES answer_test.cpp LIBS cramq_datalog_testing GTest::gmock LABELS datalog)

# Golden cases: one folder each under syntax/, semantic/, sql/ (query.dl + expected.err|.sql|.out),
# one line each below; `ctest -L semantic` runs a category. CRAMQ_UPDATE_GOLDEN=1 rewrites them.
add_executable(datalog_golden golden_main.cpp)
target_link_libraries(datalog_golden PRIVATE cramq_datalog_testing cramq_warnings)
target_compile_definitions(datalog_golden PRIVATE CRAMQ_BINARY_DIR="${PROJECT_BINARY_DIR}")
function(datalog_golden category name)
  add_test(NAME datalog.${category}.${name}
    COMMAND datalog_golden ${CMAKE_CURRENT_SOURCE_DIR}/${category}/${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(datalog.${category}.${name} PROPERTIES LABELS "datalog;${category}")
endfunction()
datalog_golden(syntax bad_wall_clock_time)
datalog_golden(syntax errors_in_several_clauses)
datalog_golden(syntax lowercase_predicate)
datalog_golden(syntax missing_dot)
datalog_golden(syntax paper_unicode_operators)
datalog_golden(syntax unexpected_character)
datalog_golden(syntax unknown_time_unit)
datalog_golden(syntax unterminated_string)
datalog_golden(semantic aggregate_inside_recursion)
datalog_golden(semantic arity_mismatch)
datalog_golden(semantic builtin_cannot_be_redefined)
datalog_golden(semantic head_builds_a_term)
datalog_golden(semantic holds_needs_a_bound_time)
datalog_golden(semantic mutual_negation_cycle)
datalog_golden(semantic negation_cycle_not_stratifiable)
datalog_golden(semantic several_errors_in_one_run)
datalog_golden(semantic task_used_as_time)
datalog_golden(semantic time_compared_with_term)
datalog_golden(semantic two_queries)
datalog_golden(semantic unknown_predicate_did_you_mean)
datalog_golden(semantic unsafe_head_variable)
datalog_golden(semantic unsafe_negation)
datalog_golden(semantic user_arity_mismatch)
datalog_golden(sql aggregate_groups)
datalog_golden(sql closure_of_a_user_predicate)
datalog_golden(sql linear_recursion_is_a_recursive_cte)
datalog_golden(sql mutual_recursion_uses_the_iteration_driver)
datalog_golden(sql paper_q1_navigated_to_grasp)
datalog_golden(sql paper_q2_grasped_green)
datalog_golden(sql paper_q3_unachieved_goal_error)
datalog_golden(sql paper_q4_robot_at_failure)
cramq_add_test(NAME datalog_docs_tests SOURCES docs_test.cpp LIBS cramq_datalog_testing LABELS datalog)
cramq_add_test(NAME datalog_differential_tests SOURCES differential_test.cpp LIBS cramq_datalog_testing LABELS datalog)
cramq_add_test(NAME datalog_plan_tests SOURCES plan_test.cpp LIBS cramq_datalog_testing LABELS datalog)
cramq_add_test(NAME datalog_permutation_tests SOURCES permutation_test.cpp
  LIBS cramq_datalog_testing cramq_store cramq_log LABELS datalog)
cramq_add_test(NAME datalog_compile_cost_tests SOURCES compile_cost_test.cpp LIBS cramq_datalog_testing GTest::gmock
  LABELS datalog)
cramq_add_test(NAME datalog_engine_tests SOURCES engine_test.cpp LIBS cramq_datalog_testing GTest::gmock LABELS datalog)
# #19: explanations (--why), each checked by proof_checker.cpp with its own SQL.
cramq_add_test(NAME datalog_why_tests SOURCES provenance_test.cpp proof_checker.cpp
  LIBS cramq_datalog_testing nlohmann_json::nlohmann_json LABELS datalog)
cramq_add_test(NAME datalog_cli_tests SOURCES query_cli_test.cpp LIBS cramq_datalog_testing cramq_cli GTest::gmock LABELS datalog cli)
add_dependencies(datalog_cli_tests cramq)

# The paper's four queries on sample_logs/ through the real CLI, against the README's reference answers.
cramq_add_test(NAME datalog_sample_log_tests SOURCES sample_logs_test.cpp LIBS GTest::gmock LABELS datalog)
add_dependencies(datalog_sample_log_tests cramq)

# #13 item 5: the work of every library rule and docs example grows with the corpus, not faster, on
# two corpora of bench/corpus's generator.
if(TARGET cramq_exec AND TARGET cramq_store)
  include(${PROJECT_SOURCE_DIR}/bench/corpus/library.cmake)
  cramq_add_test(NAME datalog_growth_tests SOURCES growth_test.cpp
    LIBS cramq_datalog_testing cramq_corpus cramq_store LABELS datalog)
endif()

# #15, #14 item 2: quoted atoms, unknown constants, documented examples on `cramq record` output.
cramq_add_test(NAME datalog_names_tests SOURCES names_test.cpp LIBS GTest::gmock LABELS datalog cli)
add_dependencies(datalog_names_tests cramq)

# #20 item 5: one timeline across episodes (wall-clock literals, WallClock, RunningAt, --facts) on
# `cramq record` episodes, through the engine and the CLI.
cramq_add_test(NAME datalog_wall_clock_tests SOURCES wall_clock_test.cpp
  LIBS cramq_datalog cramq_store GTest::gmock LABELS datalog cli)
add_dependencies(datalog_wall_clock_tests cramq)
