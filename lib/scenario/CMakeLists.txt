# The only user of yaml-cpp.
add_library(uavmpc_scenario loader.cpp yaml_node.cpp emit.cpp build.cpp loader_signals.cpp loader_mission.cpp build_mission.cpp emit_mission.cpp
            loader_lq.cpp emit_lq.cpp build_lq.cpp
            controllers/dmc.cpp controllers/laguerre.cpp controllers/mpc.cpp controllers/lq.cpp controllers/pid.cpp)
target_link_libraries(uavmpc_scenario PUBLIC uavmpc_core uavmpc_models uavmpc_control uavmpc_sim uavmpc_signals
                      uavmpc_ode PRIVATE uavmpc_dep_yaml uavmpc_dep_fmt)
if(UAVMPC_SANITIZE)
  # GCC 12 at -O1 with the sanitizers reports -Wmaybe-uninitialized inside libstdc++'s std::regex
  # (std_function.h), a known false positive of the instrumented code; the Release build is clean.
  set_source_files_properties(loader.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
