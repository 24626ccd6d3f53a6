# One target per layer; each depends only on the layers beneath it:
#   core <- models <- qp, ode, signals, estimation <- control <- sim <- mission, analysis <- scenario <- io <- api, batch <- apps
# SLICOT (Fortran: -lslicot -llapack -lblas -lgfortran), for the Riccati equations (estimation) and the
# minimal realisation (models).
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

# The fuzzer's coverage instrumentation on the libraries only: the tests and the tool that link them
# under UAVMPC_FUZZ run uninstrumented code of their own (the sanitizer run-time provides the hooks).
if(UAVMPC_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(core)
add_subdirectory(models)
add_subdirectory(qp)
add_subdirectory(ode)
add_subdirectory(signals)
add_subdirectory(guidance)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(sim)
add_subdirectory(mission)
add_subdirectory(analysis)
add_subdirectory(scenario)
add_subdirectory(io)
add_subdirectory(batch)
add_subdirectory(api)

# Everything but the search of `uavmpc tune` (uavmpc_tune, the one user of NLopt): the static-PIE
# tool (apps/uavmpc). uavmpc_all: everything, for the tests and the benchmarks.
add_library(uavmpc_all_but_tune INTERFACE)
target_link_libraries(uavmpc_all_but_tune INTERFACE uavmpc_core uavmpc_models uavmpc_qp uavmpc_ode uavmpc_signals uavmpc_guidance
                      uavmpc_estimation uavmpc_control uavmpc_control_path uavmpc_sim uavmpc_mission uavmpc_analysis uavmpc_scenario
                      uavmpc_io uavmpc_batch uavmpc_api)
add_library(uavmpc_all INTERFACE)
target_link_libraries(uavmpc_all INTERFACE uavmpc_all_but_tune uavmpc_tune)
