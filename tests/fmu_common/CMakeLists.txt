# Tests of fmu_src/common, through the C API of two small FMUs built on it (mass, spring).
hsu_add_fmu(NAME fmu_test_mass IDENTIFIER mass
    SOURCES fmus/mass_model.cpp TABLE_SOURCES fmus/mass_table.cpp)
hsu_add_fmu(NAME fmu_test_spring IDENTIFIER spring
    SOURCES fmus/spring_model.cpp TABLE_SOURCES fmus/spring_table.cpp
    RESOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fmus/spring.txt)
