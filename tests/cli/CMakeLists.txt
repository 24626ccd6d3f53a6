# Command-line tests: exit codes, messages, overrides, and one test per malformed scenario.
add_test(NAME "cli: commands and exit codes" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
file(GLOB UAVMPC_BAD_SCENARIOS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.yaml)
foreach(file ${UAVMPC_BAD_SCENARIOS})
  get_filename_component(name ${file} NAME_WE)
  add_test(NAME "cli: malformed ${name}" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_bad_scenario.sh $<TARGET_FILE:uavmpc> ${file})
endforeach()
# The workflow: sweep, resume, emit-jobs + collect, compare, plot (needs gnuplot), configs/sweeps/*.sh.
add_test(NAME "cli: workflow (sweep, collect, compare, plot)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/workflow_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
# Analysis (issue 6): analyze (tables, JSON, flying qualities), metrics on any CSV, the summary's indices.
add_test(NAME "cli: analysis (analyze, metrics)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/analysis_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
# Octave cross-check of the loop analysis, rerun live when octave-control is installed (else skipped).
add_test(NAME "octave: live cross-check of margins and modes" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/octave_live.sh $<TARGET_FILE_DIR:uavmpc> $<TARGET_FILE:uavmpc_unit_tests> ${PROJECT_SOURCE_DIR})
set_tests_properties("octave: live cross-check of margins and modes" PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600)
# Controller tuning (uavmpc tune): usage errors, feasible and infeasible problems, the tuned scenario.
add_test(NAME "cli: tune" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tune_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR}
         "$<TARGET_EXISTS:uavmpc-tune>")
# The top view of a mission (uavmpc plot --top-view, needs gnuplot): a hand-built mission and its
# geometry sidecar, equal scales, errors, and an L1 demo flight written by the unit test [.topview-demo].
add_test(NAME "cli: top view (plot --top-view)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/topview_tests.sh $<TARGET_FILE:uavmpc> $<TARGET_FILE:uavmpc_unit_tests> ${PROJECT_SOURCE_DIR})
# Flight-path missions (issue 11): the L1 missions, their sidecars and metrics, loiter radius, 60 m capture.
add_test(NAME "cli: flight-path missions (L1)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mission_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
# The MPC path follower (controller type path_mpc): the path-MPC missions, keep-out, compare with L1.
add_test(NAME "cli: flight-path missions (path MPC)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/path_mpc_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
# Reliability (issue 18): special files and inputs never overwritten, hostile inputs a clear error.
add_test(NAME "cli: reliability (outputs, hostile inputs)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/reliability_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
add_test(NAME "cli: Monte Carlo campaigns (seeds, uncertain parameters, statistics)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/montecarlo_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
add_test(NAME "cli: faults mid-run (compare, sweep, trace columns, --set)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fault_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
# Hostile option values of sweep, compare, metrics, plot, collect and tune (issue 18 item 3): no
# internal error, crash or hang.
add_test(NAME "cli: hostile options (no exit 70, crash or hang)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_options_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
# The HTML sign-off report (uavmpc report, issue 14 item 6), rendered and printed by headless Chromium.
add_test(NAME "cli: report (HTML in a headless browser)" COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/report_tests.sh $<TARGET_FILE:uavmpc> ${PROJECT_SOURCE_DIR})
set_tests_properties("cli: report (HTML in a headless browser)" PROPERTIES TIMEOUT 600)
# The static-PIE tool: no shared library, position-independent, its functions in link_order.txt's
# order when lld linked it (apps/uavmpc/CMakeLists.txt).
if(TARGET uavmpc-tune)
  add_test(NAME "cli: static-PIE layout (no shared library, link order)"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/link_layout_test.sh $<TARGET_FILE:uavmpc>
                   ${PROJECT_SOURCE_DIR}/apps/uavmpc/link_order.txt "$<BOOL:$<TARGET_PROPERTY:uavmpc,UAVMPC_ORDERED>>")
endif()
