# Riccati equations (SLICOT; the Fortran stack: lib/CMakeLists.txt) and the Kalman filter.
add_library(uavmpc_estimation riccati.cpp kalman_filter.cpp kalman_bucy.cpp)
target_link_libraries(uavmpc_estimation PUBLIC uavmpc_core uavmpc_models PRIVATE ${UAVMPC_FORTRAN_LIBS} m)
