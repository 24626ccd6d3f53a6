# The only user of yaml-cpp.
add_library(uavmpc_scenario loader.cpp yaml_node.cpp emit.cpp build.cpp loader_signals.cpp loader_mission.cpp build_mission.cpp emit_mission.cpp
            loader_lq.cpp emit_lq.cpp build_lq.cpp schema.cpp schema_blocks.cpp reference.cpp
            controllers/common.cpp controllers/dmc.cpp controllers/laguerre.cpp controllers/mpc.cpp controllers/lq.cpp controllers/pid.cpp)
target_link_libraries(uavmpc_scenario PUBLIC uavmpc_core uavmpc_models uavmpc_control uavmpc_sim uavmpc_signals
                      uavmpc_ode PRIVATE uavmpc_dep_yaml uavmpc_dep_fmt)

# The generated key tables of docs/scenario-reference.md (docs/scenario-schema.md).
add_executable(scenario_reference tools/scenario_reference.cpp)
target_link_libraries(scenario_reference PRIVATE uavmpc_scenario)
set_target_properties(scenario_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Its sync test ("docs: scenario-reference.md matches the schema") is in tests/CMakeLists.txt.
