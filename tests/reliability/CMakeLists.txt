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

# valgrind memcheck: many instantiate / initialise / step / terminate / free cycles of each FMU;
# any definite or possible leak, invalid read/write or uninitialised use fails (exit code 1).
# The HSU loads its three look-up tables (20,000 rows) at every fmi2Instantiate, from their binary
# form beside the CSV files (about 0.1-0.2 s per cycle under valgrind): 1000 cycles each.
add_executable(reliability_memcheck memcheck_driver.cpp)
target_include_directories(reliability_memcheck PRIVATE ${PROJECT_SOURCE_DIR}/tests/fmu_common)
target_link_libraries(reliability_memcheck PRIVATE fmi2_api ${CMAKE_DL_LIBS})
add_dependencies(reliability_memcheck hsu_fmu_fmu hull_fmu_fmu)
find_program(HSU_VALGRIND valgrind)
if(HSU_VALGRIND AND NOT HSU_SANITIZE)
    set(memcheck ${HSU_VALGRIND} --error-exitcode=1 --leak-check=full
        --errors-for-leak-kinds=definite,possible
        --suppressions=${CMAKE_CURRENT_SOURCE_DIR}/valgrind.supp)
    add_test(NAME Reliability.MemcheckHull1000Cycles
        COMMAND ${memcheck} $<TARGET_FILE:reliability_memcheck>
            $<TARGET_PROPERTY:hull_fmu,FMU_DIR> hull 1000 3)
    add_test(NAME Reliability.MemcheckHsu1000Cycles
        COMMAND ${memcheck} $<TARGET_FILE:reliability_memcheck>
            $<TARGET_PROPERTY:hsu_fmu,FMU_DIR> hsu 1000 3)
    set_tests_properties(Reliability.MemcheckHull1000Cycles Reliability.MemcheckHsu1000Cycles
        PROPERTIES TIMEOUT 600)
elseif(NOT HSU_VALGRIND)
    message(STATUS "valgrind not found: the Reliability.Memcheck tests are not added")
endif()
