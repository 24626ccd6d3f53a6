add_library(uavmpc_control controller.cpp constrained_step.cpp conditioning.cpp steady_state_target.cpp dmc/dmc_controller.cpp laguerre/laguerre_design.cpp laguerre/laguerre_controller.cpp laguerre/laguerre_report.cpp
            lq/lq_design.cpp lq/lq_controller.cpp pid/pid_controller.cpp
            mpc/discrete_mpc_design.cpp mpc/discrete_mpc_controller.cpp mpc/discrete_mpc_report.cpp)
target_link_libraries(uavmpc_control PUBLIC uavmpc_core uavmpc_models uavmpc_qp uavmpc_ode uavmpc_estimation PRIVATE uavmpc_dep_fmt)
add_subdirectory(path)
