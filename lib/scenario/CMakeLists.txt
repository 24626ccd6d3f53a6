# The only user of yaml-cpp.
# Public headers: lib/scenario/*.hpp, controllers/*.hpp (no yaml-cpp type in them). Sources and the
# private headers (yaml_node.hpp, loader_detail.hpp, the schema) are in src/, on the target's
# private include path only.
add_library(uavmpc_scenario src/loader.cpp src/yaml_node.cpp src/yaml_checks.cpp src/emit.cpp src/build.cpp src/loader_signals.cpp
            src/schema_mission.cpp src/build_mission.cpp src/build_faults.cpp src/schema_estimator.cpp src/build_lq.cpp src/schema.cpp src/schema_blocks.cpp src/schema_model.cpp src/schema_signals.cpp src/reference.cpp src/controllers/common.cpp
            src/controllers/dmc.cpp src/controllers/laguerre.cpp src/controllers/mpc.cpp src/controllers/lq.cpp
            src/controllers/pid.cpp src/controllers/path_mpc.cpp src/loader_flight_mission.cpp
            src/build_flight_mission.cpp)
target_include_directories(uavmpc_scenario PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
uavmpc_unity_batches(uavmpc_scenario 6)  # yaml-cpp, fmt and the schema templates in every file
target_link_libraries(uavmpc_scenario PUBLIC uavmpc_core uavmpc_models uavmpc_control uavmpc_sim uavmpc_mission uavmpc_guidance uavmpc_signals
                      uavmpc_ode PRIVATE uavmpc_dep_yaml uavmpc_dep_fmt)

# The generated key tables of docs/scenario-reference.md (docs/scenario-schema.md).
add_executable(scenario_reference tools/scenario_reference.cpp)
target_link_libraries(scenario_reference PRIVATE uavmpc_scenario)
set_target_properties(scenario_reference PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
# Its sync test ("docs: scenario-reference.md matches the schema") is in tests/CMakeLists.txt.
