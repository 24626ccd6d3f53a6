# Riccati equations (SLICOT, Fortran: -lslicot -llapack -lblas -lgfortran) and the Kalman filter.
# The Fortran stack is linked from its static archives when Debian ships them (libslicot-dev,
# liblapack-dev, libblas-dev, gfortran's libgfortran.a): the dynamic loader's relocations of those
# four shared libraries cost ~2.5 ms at every start of `uavmpc` (measured: `uavmpc run
# configs/paper_fig4.yaml` 13.4 ms → 10.9 ms). Falls back to the shared libraries otherwise.
set(UAVMPC_FORTRAN_LIBS "")
foreach(lib slicot lapack blas gfortran quadmath)
  find_library(UAVMPC_STATIC_${lib} NAMES lib${lib}.a
               HINTS /usr/lib/gcc/x86_64-linux-gnu/12 /usr/lib/gcc/${CMAKE_LIBRARY_ARCHITECTURE}/${CMAKE_CXX_COMPILER_VERSION})
  if(UAVMPC_STATIC_${lib} AND lib STREQUAL "quadmath")  # with the shared stack libgfortran.so loads it
    list(APPEND UAVMPC_FORTRAN_LIBS "$<$<NOT:${UAVMPC_SHARED_HEAD}>:${UAVMPC_STATIC_${lib}}>")
  elseif(UAVMPC_STATIC_${lib})  # the shared library for a shared object (CMakeLists.txt: UAVMPC_SHARED_HEAD)
    list(APPEND UAVMPC_FORTRAN_LIBS "$<IF:${UAVMPC_SHARED_HEAD},${lib},${UAVMPC_STATIC_${lib}}>")
  elseif(NOT lib STREQUAL "quadmath")
    list(APPEND UAVMPC_FORTRAN_LIBS ${lib})
  endif()
endforeach()
add_library(uavmpc_estimation riccati.cpp kalman_filter.cpp kalman_bucy.cpp)
target_link_libraries(uavmpc_estimation PUBLIC uavmpc_core uavmpc_models PRIVATE ${UAVMPC_FORTRAN_LIBS} m)
