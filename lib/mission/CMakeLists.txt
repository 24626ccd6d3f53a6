# Flight-path missions (issue 11): the mission plant (lateral LTI model + coordinated-turn
# kinematics) and the sample hooks of the L1 cascade and the separation recorder.
add_library(uavmpc_mission flight_plant.cpp hooks.cpp path_mpc_loop.cpp)
target_link_libraries(uavmpc_mission PUBLIC uavmpc_core uavmpc_models uavmpc_guidance uavmpc_sim uavmpc_control_path)
