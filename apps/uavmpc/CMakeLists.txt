# The command-line tool: one file per subcommand (cmd_*.cpp), registered in main.cpp.
file(GLOB UAVMPC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(uavmpc ${UAVMPC_APP_SOURCES})
target_link_libraries(uavmpc PRIVATE uavmpc_all CLI11::CLI11 nlohmann_json::nlohmann_json uavmpc_dep_fmt)
set_target_properties(uavmpc PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
uavmpc_unity_batches(uavmpc 6)  # CLI11 and nlohmann-json in every file
