# The version header (git revision read at build time, for provenance).
set(UAVMPC_VERSION_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/uavmpc_version.hpp)
add_custom_target(uavmpc_version
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
          -DVERSION=${PROJECT_VERSION} -DOUTPUT=${UAVMPC_VERSION_HEADER} -P ${CMAKE_CURRENT_SOURCE_DIR}/version.cmake
  BYPRODUCTS ${UAVMPC_VERSION_HEADER}
  COMMENT "uavmpc version header")

add_library(uavmpc_io staged_file.cpp csv.cpp summary.cpp src/index_text.cpp trace_meta.cpp runner.cpp analyze.cpp design_report.cpp geometry.cpp src/mission_summary.cpp
            src/record_source.cpp)
add_dependencies(uavmpc_io uavmpc_version)
uavmpc_unity_batches(uavmpc_io 3)
target_include_directories(uavmpc_io PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)
# nlohmann-json is private: no public header of io carries a JSON type (docs/architecture.md).
target_link_libraries(uavmpc_io PUBLIC uavmpc_core uavmpc_guidance uavmpc_sim uavmpc_scenario uavmpc_analysis
                      PRIVATE nlohmann_json::nlohmann_json uavmpc_dep_fmt)
