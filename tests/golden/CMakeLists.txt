# Golden end-to-end tests: every scenario in configs/ is run by the CLI and its trace compared
# with tests/golden/<name>.csv (and again from its --print-config output) by trace_compare (tolerances live in trace_compare.cpp, one place).
# Regenerate deliberately with tests/golden/regenerate.sh (see README), and say why in the commit.
add_executable(uavmpc_trace_compare trace_compare.cpp)
target_link_libraries(uavmpc_trace_compare PRIVATE uavmpc_io)
file(GLOB UAVMPC_CONFIGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/configs/*.yaml)
foreach(config ${UAVMPC_CONFIGS})
  get_filename_component(name ${config} NAME_WE)
  add_test(NAME "golden: ${name}"
           COMMAND ${CMAKE_COMMAND} -DUAVMPC=$<TARGET_FILE:uavmpc> -DCOMPARE=$<TARGET_FILE:uavmpc_trace_compare>
                   -DCONFIG=${config} -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/${name}.csv
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.cmake)
  # The effective scenario (--print-config) must give the same trace.
  add_test(NAME "golden (print-config round trip): ${name}"
           COMMAND ${CMAKE_COMMAND} -DUAVMPC=$<TARGET_FILE:uavmpc> -DCOMPARE=$<TARGET_FILE:uavmpc_trace_compare>
                   -DCONFIG=${config} -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/${name}.csv -DROUND_TRIP=1
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}.round_trip.csv -P ${CMAKE_CURRENT_SOURCE_DIR}/run_golden.cmake)
endforeach()
