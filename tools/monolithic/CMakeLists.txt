# The monolithic reference (issue 7): hull, six HSUs and the Wk filter as one ODE under one
# CVODE instance, from the same hsu_core and vehicle_core code as the FMUs.
#   monolithic       static library (include/monolithic/ride_model.hpp)
#   hsu-monolithic   command line: one CSV row per sweep point
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)

add_library(monolithic STATIC src/ride_model.cpp)
target_include_directories(monolithic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# fmu_common only for its CVODE wrapper (fmu::CvodeIntegrator), no FMI here.
target_link_libraries(monolithic PUBLIC hsu_core vehicle_core PRIVATE fmu_common)

add_executable(hsu-monolithic src/main.cpp)
target_link_libraries(hsu-monolithic PRIVATE monolithic CLI11::CLI11 fmt::fmt)
install(TARGETS hsu-monolithic RUNTIME DESTINATION bin)
