# Google Benchmark target: built with the project, never run as a test.
#   ./build/tests/benchmarks/uavmpc_bench --benchmark_filter=...
find_package(benchmark REQUIRED)
file(GLOB UAVMPC_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(uavmpc_bench ${UAVMPC_BENCH_SOURCES})
target_link_libraries(uavmpc_bench PRIVATE uavmpc_all uavmpc_test_support benchmark::benchmark benchmark::benchmark_main)
# bench_process.cpp spawns the built tool.
target_compile_definitions(uavmpc_bench PRIVATE UAVMPC_BINARY="$<TARGET_FILE:uavmpc>")
add_dependencies(uavmpc_bench uavmpc)
