# hsu_core unit tests (all test and ctest names start with HsuCore).
add_executable(hsu_core_tests
    test_parameters.cpp
    test_physics.cpp
    test_table.cpp
    test_model.cpp
    test_resources.cpp)
target_link_libraries(hsu_core_tests PRIVATE hsu::core GTest::gtest_main)
gtest_discover_tests(hsu_core_tests DISCOVERY_TIMEOUT 60)
