add_library(uavmpc_models continuous_lti.cpp transfer_function.cpp transfer_matrix.cpp discretize.cpp)
target_link_libraries(uavmpc_models PUBLIC uavmpc_core PRIVATE ${UAVMPC_FORTRAN_LIBS} m)
