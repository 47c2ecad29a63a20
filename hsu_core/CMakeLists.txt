# hsu_core: HSU physics (parameters, equations, tables, HsuModel). No FMI, no solver.
add_library(hsu_core STATIC
    src/parameters.cpp
    src/physics.cpp
    src/table.cpp
    src/tables.cpp
    src/model.cpp)
add_library(hsu::core ALIAS hsu_core)
target_include_directories(hsu_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(hsu_core PUBLIC cxx_std_20)
