# One target per layer; each depends only on the layers beneath it:
#   core <- models <- qp, ode, signals, estimation <- control <- sim <- mission, analysis <- scenario <- io <- api, batch <- apps
add_subdirectory(core)
add_subdirectory(models)
add_subdirectory(qp)
add_subdirectory(ode)
add_subdirectory(signals)
add_subdirectory(guidance)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(mission)
add_subdirectory(analysis)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(batch)
add_subdirectory(api)

# Everything, for the app, the tests and the benchmarks.
add_library(uavmpc_all INTERFACE)
target_link_libraries(uavmpc_all INTERFACE uavmpc_core uavmpc_models uavmpc_qp uavmpc_ode uavmpc_signals uavmpc_guidance uavmpc_estimation
                      uavmpc_control uavmpc_control_path uavmpc_sim uavmpc_mission uavmpc_analysis uavmpc_scenario uavmpc_io uavmpc_batch uavmpc_api)
