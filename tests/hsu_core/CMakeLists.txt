# hsu_core unit tests (all test and ctest names start with HsuCore).
add_executable(hsu_core_tests
    test_parameters.cpp
    test_physics.cpp
    test_table.cpp
    test_model.cpp
    test_resources.cpp)
target_link_libraries(hsu_core_tests PRIVATE hsu::core GTest::gtest_main)
gtest_discover_tests(hsu_core_tests DISCOVERY_TIMEOUT 60)

# Smoke tests of the two tools (exit codes; the numbers are checked by the gtests above).
add_test(NAME HsuCoreToolTables
         COMMAND hsu-tables ${CMAKE_CURRENT_BINARY_DIR}/tables --floating-piston-points 500)
add_test(NAME HsuCoreToolTablesRejectsBadParameter
         COMMAND hsu-tables ${CMAKE_CURRENT_BINARY_DIR}/bad-tables --set gasLength=-1)
set_tests_properties(HsuCoreToolTablesRejectsBadParameter PROPERTIES WILL_FAIL TRUE)
add_test(NAME HsuCoreToolStatic COMMAND hsu-static)
set_tests_properties(HsuCoreToolStatic PROPERTIES PASS_REGULAR_EXPRESSION "Table 1")
