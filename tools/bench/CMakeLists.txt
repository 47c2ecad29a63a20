# Performance (issue 7):
#   hsu-bench        the ratios (co-simulation vs monolithic, master overhead, threads, FMPy,
#                    libcosim, memory, scaling), printed with the absolute times
#   hsu-microbench   Google Benchmark micro-benchmarks of the hot paths
find_package(fmt REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
# cosim (tools/cosim) and monolithic (tools/monolithic) are siblings configured after this
# folder; target names resolve at generate time.

add_executable(hsu-bench src/bench_main.cpp src/bench_coupling.cpp src/call_timer.cpp)
target_link_libraries(hsu-bench PRIVATE hsuco monolithic CLI11::CLI11 fmt::fmt)
target_compile_definitions(hsu-bench PRIVATE
    HSU_BENCH_FMU_DIR="${HSU_FMU_DIR}"
    HSU_BENCH_RIDE_SSD="${PROJECT_SOURCE_DIR}/tools/cosim/ride.ssd"
    HSU_BENCH_COSIM_EXE="$<TARGET_FILE:hsu-cosim>"
    HSU_BENCH_MONOLITHIC_EXE="$<TARGET_FILE:hsu-monolithic>"
    HSU_BENCH_PYTHON="${HSU_PYTHON}"
    HSU_BENCH_CROSSCHECK_DIR="${PROJECT_SOURCE_DIR}/tests/crosscheck")

find_package(benchmark REQUIRED)
add_executable(hsu-microbench src/microbench.cpp)
target_link_libraries(hsu-microbench PRIVATE hsuco hsu_core vehicle_core benchmark::benchmark)
target_compile_definitions(hsu-microbench PRIVATE HSU_BENCH_FMU_DIR="${HSU_FMU_DIR}")
