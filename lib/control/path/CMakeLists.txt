# MPC path follower with keep-out constraints (issue 11, items 3a and 4; docs/path-mpc.md): Wang's
# discrete MPC design (control/mpc) on the path-relative model of lib/guidance, solved by lib/qp.
add_library(uavmpc_control_path path_mpc_controller.cpp)
target_link_libraries(uavmpc_control_path PUBLIC uavmpc_control uavmpc_guidance uavmpc_qp uavmpc_models)
