# Reliability and security tests of both FMUs through the FMI 2.0 C API (names start with
# Reliability): bad parameters, bad calls, impossible inputs, broken resources; valgrind memcheck.
find_package(Threads REQUIRED)
add_executable(reliability_tests test_parameters.cpp test_calls.cpp test_resources.cpp)
target_include_directories(reliability_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/fmu_common)
target_link_libraries(reliability_tests PRIVATE fmi2_api LibXml2::LibXml2 GTest::gtest_main
    Threads::Threads ${CMAKE_DL_LIBS})
target_compile_definitions(reliability_tests PRIVATE
    HSU_FMU_DIR="$<TARGET_PROPERTY:hsu_fmu,FMU_DIR>"
    HULL_FMU_DIR="$<TARGET_PROPERTY:hull_fmu,FMU_DIR>")
add_dependencies(reliability_tests hsu_fmu_fmu hull_fmu_fmu)
gtest_discover_tests(reliability_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 120)
