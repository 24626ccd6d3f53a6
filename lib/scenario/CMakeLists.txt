# The only user of yaml-cpp.
add_library(uavmpc_scenario loader.cpp yaml_node.cpp emit.cpp build.cpp loader_signals.cpp loader_mission.cpp build_mission.cpp emit_mission.cpp
            loader_lq.cpp emit_lq.cpp build_lq.cpp schema.cpp schema_blocks.cpp
            controllers/dmc.cpp controllers/laguerre.cpp controllers/mpc.cpp controllers/lq.cpp controllers/pid.cpp)
target_link_libraries(uavmpc_scenario PUBLIC uavmpc_core uavmpc_models uavmpc_control uavmpc_sim uavmpc_signals
                      uavmpc_ode PRIVATE uavmpc_dep_yaml uavmpc_dep_fmt)
