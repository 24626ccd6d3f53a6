find_package(Catch2 2 REQUIRED)
include(Catch)

# Test support code (readers for data files used only by tests and benchmarks).
add_library(uavmpc_test_support INTERFACE)
target_include_directories(uavmpc_test_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
target_compile_definitions(uavmpc_test_support INTERFACE UAVMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# All unit tests (tests/unit mirrors lib/) form one Catch2 executable; each TEST_CASE is a ctest test.
file(GLOB_RECURSE UAVMPC_UNIT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp)
# support/allocation_counter.cpp replaces the global allocation functions of this executable.
add_executable(uavmpc_unit_tests ${UAVMPC_UNIT_TEST_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/support/allocation_counter.cpp)
target_link_libraries(uavmpc_unit_tests PRIVATE uavmpc_all uavmpc_test_support Catch2::Catch2 nlohmann_json::nlohmann_json)
if(UAVMPC_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # The Catch2 main instantiates std::regex: GCC 12's -Wmaybe-uninitialized false positive inside
  # libstdc++ under the sanitizers (as for lib/scenario/loader.cpp).
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/unit/main.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
# Unity batches of 8 test files (Catch2, Eigen and the library headers parsed once per batch). On
# their own: the Catch2 main, the allocation counter (it replaces the global operator new) and the
# files whose file-scope helpers or using-directives would clash with a neighbour's in one batch.
set(UAVMPC_TESTS_OUTSIDE_UNITY unit/main.cpp support/allocation_counter.cpp unit/api/test_stepper.cpp unit/estimation/test_kalman_bucy.cpp unit/analysis/test_step_metrics.cpp unit/analysis/test_maneuvers.cpp unit/analysis/test_loop_response.cpp
    unit/batch/test_grid.cpp unit/batch/test_tune.cpp unit/control/test_dmc.cpp unit/control/test_laguerre.cpp unit/control/test_lq.cpp unit/guidance/test_path.cpp
    unit/io/test_geometry.cpp unit/sim/test_plant.cpp unit/sim/test_simulator.cpp)
list(TRANSFORM UAVMPC_TESTS_OUTSIDE_UNITY PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/)
set_source_files_properties(${UAVMPC_TESTS_OUTSIDE_UNITY} PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
uavmpc_unity_batches(uavmpc_unit_tests 8)
catch_discover_tests(uavmpc_unit_tests TEST_PREFIX "unit: ")
# CMake's list handling drops or merges discovered tests whose names contain [ ] or ; : forbid them.
add_test(NAME "unit: every test case name is discoverable"
         COMMAND sh -c "! $<TARGET_FILE:uavmpc_unit_tests> --list-test-names-only | grep -n '[][;]'")

add_subdirectory(cli)
add_subdirectory(golden)

if(UAVMPC_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# Style: every tracked C++ file is as clang-format-14 leaves it (.clang-format at the top level).
# Apply with: git ls-files '*.cpp' '*.hpp' | xargs clang-format-14 -i
find_program(UAVMPC_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME "format: clang-format-14 finds nothing to change"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_check.sh "${UAVMPC_CLANG_FORMAT}" ${PROJECT_SOURCE_DIR})
# The generated key tables of docs/scenario-reference.md are those of the schema (lib/scenario).
add_test(NAME "docs: scenario-reference.md matches the schema"
         COMMAND scenario_reference --check ${PROJECT_SOURCE_DIR}/docs/scenario-reference.md)
# Installation and packaging (issue 17): cmake --install into a temporary prefix, a consumer built
# with find_package(uavmpc) reproducing `uavmpc run`, the man page, bash completion and cpack -G DEB.
# Not in the sanitizer builds (their archives need the sanitizer run-time in every consumer).
if(NOT UAVMPC_SANITIZE)
  add_test(NAME "install: find_package consumer, man page, completion, Debian package"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   $<$<BOOL:${UAVMPC_PYTHON}>:${Python3_EXECUTABLE}>)
  set_tests_properties("install: find_package consumer, man page, completion, Debian package" PROPERTIES TIMEOUT 600)
endif()

# The Python package (issue 17): pytest on the module in build/python (tests/python). Asked for but
# not buildable (pybind11 or the Python headers missing): a failing test says what to install.
if(UAVMPC_PYTHON)
  add_test(NAME "python: the uavmpc package (pytest)"
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties("python: the uavmpc package (pytest)" PROPERTIES
                       ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;UAVMPC_SOURCE_DIR=${PROJECT_SOURCE_DIR};UAVMPC_TOOL=$<TARGET_FILE:uavmpc>"
                       TIMEOUT 600)
elseif(UAVMPC_PYTHON_MISSING)
  add_test(NAME "python: the bindings are built"
           COMMAND sh -c "echo 'pybind11 or the Python headers were not found at configure time: apt-get install python3-dev python3-pybind11 python3-numpy python3-pytest (README command 2), or configure with -DUAVMPC_PYTHON=OFF'; exit 1")
endif()
