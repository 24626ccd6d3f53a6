# The libFuzzer target (UAVMPC_FUZZ=ON, clang only): tests/fuzz/fuzz_scenario.cpp.
add_executable(uavmpc_fuzz_scenario fuzz_scenario.cpp)
target_link_libraries(uavmpc_fuzz_scenario PRIVATE uavmpc_scenario uavmpc_io)
target_link_options(uavmpc_fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_compile_options(uavmpc_fuzz_scenario PRIVATE -fsanitize=fuzzer-no-link)
