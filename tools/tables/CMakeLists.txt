find_package(CLI11 CONFIG REQUIRED)
add_executable(hsu-tables main.cpp)
target_link_libraries(hsu-tables PRIVATE hsu::core CLI11::CLI11)
