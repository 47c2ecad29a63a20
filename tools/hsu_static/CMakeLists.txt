find_package(CLI11 CONFIG REQUIRED)
add_executable(hsu-static main.cpp)
target_link_libraries(hsu-static PRIVATE hsu::core CLI11::CLI11)
