# `cmake --install` into a temporary prefix, then an external project built with find_package(cramq).
find_package(Python3 COMPONENTS Interpreter REQUIRED)
add_test(NAME Install.ExternalProjectBuildsAgainstInstalledPackage
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_install_test.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work
    ${Python3_EXECUTABLE})
set_tests_properties(Install.ExternalProjectBuildsAgainstInstalledPackage PROPERTIES LABELS "install" TIMEOUT 600)
