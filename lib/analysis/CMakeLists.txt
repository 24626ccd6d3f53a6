# Performance indices (time domain), linear loop analysis (margins, modes), flying qualities.
add_library(uavmpc_analysis step_metrics.cpp maneuvers.cpp time_domain.cpp linear_loop.cpp flying_qualities.cpp estimated_loop.cpp)
target_link_libraries(uavmpc_analysis PUBLIC uavmpc_core uavmpc_models uavmpc_control uavmpc_estimation uavmpc_sim
                      PRIVATE uavmpc_dep_fmt)
