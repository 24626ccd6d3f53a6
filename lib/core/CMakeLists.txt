# Header-only basics (types, errors, constants, text) and the dense linear-algebra kernels that
# are compiled once (core/linalg.hpp).
add_library(uavmpc_linalg STATIC src/linalg.cpp)
target_include_directories(uavmpc_linalg PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>)
target_link_libraries(uavmpc_linalg PUBLIC Eigen3::Eigen)
add_library(uavmpc_core INTERFACE)
target_include_directories(uavmpc_core INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/lib>)
target_link_libraries(uavmpc_core INTERFACE Eigen3::Eigen uavmpc_linalg)
