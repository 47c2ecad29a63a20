# Tests of fmu_src/common, through the C API of two small FMUs built on it (mass, spring).
# The FMUs also serve the master's tests: ${HSU_FMU_DIR}/mass.fmu, spring.fmu (and unpacked
# folders ${HSU_FMU_DIR}/mass/, spring/); test helper: fmi2_loader.hpp.
hsu_add_fmu(NAME fmu_test_mass IDENTIFIER mass
    SOURCES fmus/mass_model.cpp TABLE_SOURCES fmus/mass_table.cpp)
hsu_add_fmu(NAME fmu_test_spring IDENTIFIER spring
    SOURCES fmus/spring_model.cpp TABLE_SOURCES fmus/spring_table.cpp
    RESOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmus/spring.txt)

# in-process unit tests of the library
add_executable(fmu_common_unit_tests test_resource_uri.cpp test_variables.cpp test_cvode.cpp)
target_link_libraries(fmu_common_unit_tests PRIVATE fmu_modeldesc GTest::gtest_main)
gtest_discover_tests(fmu_common_unit_tests DISCOVERY_TIMEOUT 30)

# the FMUs through the C API (dlopen)
add_executable(fmu_common_api_tests test_fmi2_api.cpp test_fmi2_state.cpp test_call_order.cpp
    test_binary.cpp)
target_link_libraries(fmu_common_api_tests PRIVATE fmi2_api GTest::gtest_main ${CMAKE_DL_LIBS})
target_include_directories(fmu_common_api_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(fmu_common_api_tests PRIVATE
    HSU_TEST_MASS_DIR="$<TARGET_PROPERTY:fmu_test_mass,FMU_DIR>"
    HSU_TEST_SPRING_DIR="$<TARGET_PROPERTY:fmu_test_spring,FMU_DIR>")
add_dependencies(fmu_common_api_tests fmu_test_mass_fmu fmu_test_spring_fmu)
if(HSU_SANITIZE)
    # the sanitizer runtimes are shared libraries the FMUs then depend on
    target_compile_definitions(fmu_common_api_tests PRIVATE HSU_SANITIZE_BUILD=1)
endif()
find_package(Threads REQUIRED)
target_link_libraries(fmu_common_api_tests PRIVATE Threads::Threads)
gtest_discover_tests(fmu_common_api_tests DISCOVERY_TIMEOUT 30)

# fmpy's validation of the packaged archives (fmpy 0.3.32: fmpy.validation.validate_fmu)
foreach(id mass spring)
    add_test(NAME FmuCommonFmpyValidate.${id}
        COMMAND ${HSU_PYTHON} -c
            "import sys; from fmpy.validation import validate_fmu; p = validate_fmu(sys.argv[1]); print(chr(10).join(p) or 'valid'); sys.exit(1 if p else 0)"
            ${HSU_FMU_DIR}/${id}.fmu)
endforeach()
# fmpy simulates mass.fmu: x(2) = F t^2 / (2 m) = 2·4 / 8 = 1 (an independent importer)
add_test(NAME FmuCommonFmpySimulate.mass
    COMMAND ${HSU_PYTHON} -c
        "import sys, fmpy; r = fmpy.simulate_fmu(sys.argv[1], start_values={'force': 2.0, 'mass': 4.0}, stop_time=2.0, output_interval=0.5); x = r['x'][-1]; print('x(2) =', x); sys.exit(0 if abs(x - 1.0) < 1e-9 else 1)"
        ${HSU_FMU_DIR}/mass.fmu)
