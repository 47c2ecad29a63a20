# The co-simulation master: library `cosim` (for tests) and executable `hsu-cosim`.
# It links no physics library: only the FMI header, libzip, libxml2, CLI11, fmt, pthread, dl.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBZIP REQUIRED IMPORTED_TARGET libzip)
find_package(fmt REQUIRED)
find_package(Threads REQUIRED)

add_library(cosim STATIC
    src/archive.cpp
    src/xml.cpp
    src/model_description.cpp
    src/fmu.cpp
    src/ssd.cpp
    src/thread_pool.cpp
    src/system.cpp
)
target_include_directories(cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(cosim
    PUBLIC fmi2_api fmt::fmt Threads::Threads ${CMAKE_DL_LIBS}
    PRIVATE PkgConfig::LIBZIP LibXml2::LibXml2)
