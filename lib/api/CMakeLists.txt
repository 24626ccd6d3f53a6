# The C++ stepping API (issue 17; docs/api.md): uavmpc::Stepper, the one public header set that is
# installed (uavmpc/*.hpp: Eigen and the standard library only; everything else is behind a pimpl).
add_library(uavmpc_api stepper.cpp)
target_include_directories(uavmpc_api PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(uavmpc_api PUBLIC Eigen3::Eigen PRIVATE uavmpc_scenario uavmpc_sim uavmpc_io uavmpc_dep_fmt)
