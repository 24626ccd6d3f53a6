add_library(uavmpc_sim lti_plant.cpp simulator.cpp trace.cpp trace_layout.cpp)
target_link_libraries(uavmpc_sim PUBLIC uavmpc_core uavmpc_models uavmpc_ode uavmpc_signals uavmpc_estimation uavmpc_control)
