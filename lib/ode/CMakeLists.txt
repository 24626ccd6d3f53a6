# ODE layer: the CVODE wrapper. The only target that links SUNDIALS (privately: no SUNDIALS type
# appears in the public header).
add_library(uavmpc_ode cvode_integrator.cpp)
target_link_libraries(uavmpc_ode
  PUBLIC uavmpc_core
  PRIVATE uavmpc_dep_sundials)
