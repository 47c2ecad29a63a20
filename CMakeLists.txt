cmake_minimum_required(VERSION 3.20)
project(hsu_vehicle VERSION 0.1.0 DESCRIPTION "Hydro-gas suspension unit and tracked-vehicle FMUs"
        LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)  # the cores are linked into the FMU shared objects
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HSU_BUILD_TESTS "Build the tests" ON)
option(HSU_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic -Werror)
if(HSU_SANITIZE)
    add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
    add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(LibXml2 REQUIRED)

# Python environment with the pinned test tools (created by tools/setup.sh).
set(HSU_PYTHON "${CMAKE_BINARY_DIR}/venv/bin/python" CACHE FILEPATH "Python with the pinned tools")

add_subdirectory(hsu_core)
add_subdirectory(vehicle_core)
add_subdirectory(fmu_src)
add_subdirectory(tools)

if(HSU_BUILD_TESTS)
    enable_testing()
    find_package(GTest REQUIRED)
    include(GoogleTest)
    add_subdirectory(tests)
endif()
