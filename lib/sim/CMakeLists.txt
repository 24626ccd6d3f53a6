# Public headers: lib/sim/*.hpp. The loop's pieces (input schedule, actuator and sensor banks,
# dense recorder, the ODE) are private headers in src/, on the target's private include path only.
add_library(uavmpc_sim lti_plant.cpp control_path.cpp simulator.cpp trace.cpp trace_layout.cpp src/input_schedule.cpp
            src/actuator_bank.cpp)
target_include_directories(uavmpc_sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(uavmpc_sim PUBLIC uavmpc_core uavmpc_models uavmpc_ode uavmpc_signals uavmpc_estimation uavmpc_control
                      PRIVATE uavmpc_dep_fmt)
