# Guidance numerics (issue 11): coordinated-turn kinematics and path-relative error dynamics, flight
# paths and their tracker, L1 nonlinear guidance, keep-out regions and intruders. Eigen only.
add_library(uavmpc_guidance kinematics.cpp path.cpp l1.cpp keep_out.cpp)
target_link_libraries(uavmpc_guidance PUBLIC uavmpc_core)
