# The stepping API's example (docs/api.md). In-tree it links the uavmpc_api target; the same file
# builds against an installed package with apps/examples/consumer/CMakeLists.txt (CI: tests/install).
add_executable(closed_loop closed_loop.cpp)
target_link_libraries(closed_loop PRIVATE uavmpc_api)
set_target_properties(closed_loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
