cmake_minimum_required(VERSION 3.20)
project(uavmpc VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(UAVMPC_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(UAVMPC_BUILD_TESTS "Build the Catch2 tests" ON)
option(UAVMPC_BUILD_BENCHMARKS "Build the Google Benchmark target (never run as a test)" ON)
# The fuzzer build (clang, issue 18): every library instrumented for libFuzzer (lib/CMakeLists.txt),
# ASan and UBSan everywhere, and the fuzz targets of tests/fuzz beside the tests and the tool, so that
# CI's one sanitizer build serves both (tests/fuzz/run_fuzzer.sh).
option(UAVMPC_FUZZ "Build the libFuzzer targets (tests/fuzz; needs clang)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(UAVMPC_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "UAVMPC_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  set(UAVMPC_SANITIZE ON)
endif()
if(UAVMPC_SANITIZE)
  # UBSan without its alignment, null and vptr checks: they double the compile time of the Eigen-heavy
  # files (measured: 35 s vs 17 s CPU for lib/control/mpc/discrete_mpc_design.cpp at -O1), and ASan
  # reports null dereferences anyway; signed overflow, shifts, bounds, float casts etc. stay on.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=alignment,null,vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(SUNDIALS REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# NLopt's C library only (libnlopt, Debian libnlopt-dev; not libnlopt_cxx, which would need the shared
# libstdc++): the derivative-free optimisers of `uavmpc tune` (lib/batch/optimize.cpp).
find_package(NLopt REQUIRED)

# Static linking of the run-time dependencies. Starting `uavmpc` is most of a small run's cost (issue 2:
# `uavmpc run configs/paper_fig4.yaml` as a whole process); the dynamic loader's symbol relocations for
# libstdc++, yaml-cpp, SUNDIALS and fmt are most of that. With this option (default on, off under the
# sanitizers, which need the shared libstdc++) the executables link yaml-cpp and SUNDIALS from the
# static archives Debian ships, fmt compiled in-tree (Debian ships no libfmt.a) and libstdc++ /
# libgcc statically; only glibc (and NLopt) stay shared. The Fortran stack is static whenever its
# archives are found (lib/CMakeLists.txt). The tool itself goes further: a static PIE with glibc
# linked in, its tune command in the dynamic uavmpc-tune (apps/uavmpc, UAVMPC_STATIC_PIE).
#
# A target with the property UAVMPC_SHARED_DEPS (the Python module, apps/python) links the shared
# libraries instead, whatever this option: Debian's static archives of yaml-cpp, SLICOT, BLAS and
# libgfortran are not position-independent and cannot go into a shared object. The choice is made
# per linked target by the generator expression UAVMPC_SHARED_HEAD (true for such a target).
option(UAVMPC_STATIC_DEPS "Link yaml-cpp, SUNDIALS, fmt and libstdc++ statically (faster process start)" ON)
if(UAVMPC_SANITIZE)
  set(UAVMPC_STATIC_DEPS OFF)
endif()
set(UAVMPC_SHARED_HEAD "$<BOOL:$<TARGET_PROPERTY:UAVMPC_SHARED_DEPS>>")

# The Python bindings (issue 17; apps/python, docs/python.md): a pybind11 module built by this build
# and tested by ctest. A shared module needs position-independent code in every library it links,
# so with the bindings the whole build is -fPIC (with -fno-semantic-interposition, which keeps
# calls inside the project as direct and inlinable as in a -fPIE executable). Off under the
# sanitizers and the fuzzer (an instrumented module would need the sanitizer run-time preloaded).
option(UAVMPC_PYTHON "Build the Python bindings (needs python3-dev, python3-pybind11, python3-numpy)" ON)
if(UAVMPC_SANITIZE OR UAVMPC_FUZZ)
  set(UAVMPC_PYTHON OFF)
endif()
if(UAVMPC_PYTHON)
  # Debian's interpreter, the one python3-numpy and python3-pytest are installed for (not a pyenv or
  # virtualenv shim first on PATH); -DPython3_EXECUTABLE=… chooses another.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 2.6 CONFIG)
  if(NOT Python3_FOUND OR NOT pybind11_FOUND)
    message(WARNING "UAVMPC_PYTHON: pybind11 or the Python headers not found: the Python bindings are not built "
                    "(apt-get install python3-dev python3-pybind11 python3-numpy, or -DUAVMPC_PYTHON=OFF)")
    set(UAVMPC_PYTHON OFF)
    set(UAVMPC_PYTHON_MISSING ON)  # a failing test says so (tests/CMakeLists.txt)
  else()
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
    add_compile_options(-fno-semantic-interposition)
  endif()
endif()
add_library(uavmpc_dep_fmt INTERFACE)
add_library(uavmpc_dep_yaml INTERFACE)
add_library(uavmpc_dep_sundials INTERFACE)
set(UAVMPC_SUNDIALS_PARTS cvode nvecserial sunmatrixdense sunlinsoldense sunnonlinsolfixedpoint)
if(UAVMPC_STATIC_DEPS)
  find_library(UAVMPC_YAML_CPP_STATIC NAMES libyaml-cpp.a)
  if(NOT UAVMPC_YAML_CPP_STATIC)
    message(FATAL_ERROR "UAVMPC_STATIC_DEPS: libyaml-cpp.a not found (libyaml-cpp-dev); configure with -DUAVMPC_STATIC_DEPS=OFF")
  endif()
  # One section per function, so that --gc-sections drops unused functions rather than whole files
  # and the tool's link can order the functions a run executes together (apps/uavmpc/CMakeLists.txt).
  add_compile_options(-ffunction-sections)
  # fmt: its compiled part built once (lib/core/src/fmt_library.cpp) rather than header-only in
  # every file that formats.
  add_library(uavmpc_fmt STATIC lib/core/src/fmt_library.cpp)
  target_include_directories(uavmpc_fmt PUBLIC $<BUILD_INTERFACE:$<TARGET_PROPERTY:fmt::fmt-header-only,INTERFACE_INCLUDE_DIRECTORIES>>)
  target_link_libraries(uavmpc_dep_fmt INTERFACE uavmpc_fmt)
  target_include_directories(uavmpc_dep_yaml INTERFACE $<BUILD_INTERFACE:$<TARGET_PROPERTY:yaml-cpp,INTERFACE_INCLUDE_DIRECTORIES>>)
  target_link_libraries(uavmpc_dep_yaml INTERFACE "$<IF:${UAVMPC_SHARED_HEAD},yaml-cpp,${UAVMPC_YAML_CPP_STATIC}>")
  foreach(part ${UAVMPC_SUNDIALS_PARTS})
    target_link_libraries(uavmpc_dep_sundials INTERFACE "$<IF:${UAVMPC_SHARED_HEAD},SUNDIALS::${part},SUNDIALS::${part}_static>")
  endforeach()
  # Debian's SUNDIALS package makes its static dense linear solver depend on the *shared* dense
  # matrix; the static-PIE tool (apps/uavmpc) needs the archive, which the dynamic executables
  # resolved first anyway.
  set_property(TARGET SUNDIALS::sunlinsoldense_static PROPERTY INTERFACE_LINK_LIBRARIES
               "$<LINK_ONLY:-lm>;SUNDIALS::sunmatrixdense_static")
  # Applies to every executable (the tool, the tests, the benchmarks). --gc-sections drops the
  # unreferenced sections of the static archives: the tool 8.28 -> 7.46 MB, `uavmpc --version`
  # 139 -> 127 page faults and 1.53 -> 1.43 ms (perf stat -r 100, 2026-12-20).
  # Not for a static PIE (UAVMPC_STATIC_PIE_TARGET, apps/uavmpc), where GCC's driver would then put
  # libm.a out of reach of libc.a's CPU-feature symbols.
  set(UAVMPC_PARTLY_STATIC "$<NOT:$<OR:${UAVMPC_SHARED_HEAD},$<BOOL:$<TARGET_PROPERTY:UAVMPC_STATIC_PIE_TARGET>>>>")
  add_link_options("$<${UAVMPC_PARTLY_STATIC}:-static-libstdc++>" "$<${UAVMPC_PARTLY_STATIC}:-static-libgcc>"
                   -Wl,--gc-sections)
else()
  target_link_libraries(uavmpc_dep_fmt INTERFACE fmt::fmt)
  target_link_libraries(uavmpc_dep_yaml INTERFACE yaml-cpp)
  foreach(part ${UAVMPC_SUNDIALS_PARTS})
    target_link_libraries(uavmpc_dep_sundials INTERFACE SUNDIALS::${part})
  endforeach()
endif()

# Unity batches (CMake's UNITY_BUILD) for the targets whose files share heavy headers: CLI11,
# nlohmann-json, yaml-cpp and fmt cost 10–40 s of -O3 compile time per file that includes them
# (CLI11's validator objects and the JSON and YAML templates are compiled again in every file).
# Batches of a few files pay that once per batch; the batch sizes keep two batches per target so
# that both cores of the CI machine stay busy. OFF: one object per file (faster edit-compile
# cycles on one file).
option(UAVMPC_UNITY_BUILD "Compile apps, lib/io, lib/batch and lib/scenario in unity batches" ON)
function(uavmpc_unity_batches target size)
  if(UAVMPC_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${size})
  endif()
endfunction()

# CMAKE_INSTALL_INCLUDEDIR etc., before lib/api uses them (installation: the end of this file).
include(GNUInstallDirs)

# The git revision for provenance (--version, summary JSON) is read at build time: apps/uavmpc.
find_package(Git QUIET)

add_subdirectory(lib)
add_subdirectory(apps)

if(UAVMPC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAVMPC_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Installation (issue 17; docs/api.md): `cmake --install build --prefix P` installs the tool, its
# man page and bash completion, the stepping API's headers (lib/api/uavmpc: Eigen and the standard
# library only), the static libraries behind it and an exported CMake package, so that
# find_package(uavmpc) and target_link_libraries(app uavmpc::uavmpc) work; `cpack -G DEB` in the
# build tree makes a Debian package of the same files. Not for the sanitizer builds (their archives
# need the sanitizer run-time in every consumer).
include(CMakePackageConfigHelpers)
install(TARGETS uavmpc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(TARGET uavmpc-tune)  # the static-PIE tool's tune command (apps/uavmpc/tune_helper.cpp), beside it
  install(TARGETS uavmpc-tune RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(FILES docs/man/uavmpc.1 DESTINATION ${CMAKE_INSTALL_MANDIR}/man1)
install(FILES apps/uavmpc/completion.bash DESTINATION ${CMAKE_INSTALL_DATADIR}/bash-completion/completions
        RENAME uavmpc)
install(DIRECTORY lib/api/uavmpc DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(DIRECTORY configs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/uavmpc/configs FILES_MATCHING PATTERN "*.yaml")
# uavmpc::uavmpc is the API; the layers beneath it are exported as link-only dependencies.
set_target_properties(uavmpc_api PROPERTIES EXPORT_NAME uavmpc)
set(UAVMPC_EXPORTED_TARGETS uavmpc_api uavmpc_core uavmpc_linalg uavmpc_models uavmpc_qp uavmpc_ode uavmpc_signals
    uavmpc_guidance uavmpc_estimation uavmpc_control uavmpc_control_path uavmpc_sim uavmpc_mission uavmpc_analysis
    uavmpc_scenario uavmpc_io uavmpc_dep_fmt uavmpc_dep_yaml uavmpc_dep_sundials)
if(UAVMPC_STATIC_DEPS)
  list(APPEND UAVMPC_EXPORTED_TARGETS uavmpc_fmt)
endif()
install(TARGETS ${UAVMPC_EXPORTED_TARGETS} EXPORT uavmpcTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/uavmpc
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/uavmpc)
set(UAVMPC_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/uavmpc)
install(EXPORT uavmpcTargets NAMESPACE uavmpc:: DESTINATION ${UAVMPC_CMAKE_DIR})
configure_package_config_file(lib/api/uavmpcConfig.cmake.in ${PROJECT_BINARY_DIR}/uavmpcConfig.cmake
                              INSTALL_DESTINATION ${UAVMPC_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/uavmpcConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/uavmpcConfig.cmake ${PROJECT_BINARY_DIR}/uavmpcConfigVersion.cmake
        DESTINATION ${UAVMPC_CMAKE_DIR})

set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME uavmpc)
set(CPACK_PACKAGE_VENDOR "uavmpc")
set(CPACK_PACKAGE_CONTACT "uavmpc maintainers <uavmpc@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Model predictive control of small fixed-wing UAVs: design and simulation")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# uavmpc is a static PIE (UAVMPC_STATIC_PIE) and uavmpc-tune links everything but glibc and NLopt
# statically (UAVMPC_STATIC_DEPS); tests/install checks that Depends names the package of every
# shared library they load. The C++ package's consumers
# need the headers and archives of the libraries the static libraries were built against.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "libc6 (>= 2.36), libnlopt0")
if(UAVMPC_PYTHON)  # the module links the shared libraries (UAVMPC_SHARED_DEPS) for this Python
  string(APPEND CPACK_DEBIAN_PACKAGE_DEPENDS ", python3 (>= ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}), "
         "python3 (<< ${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}.99), python3-numpy, libyaml-cpp0.7, "
         "libsundials-cvode6, libslicot0, libstdc++6, libgcc-s1")
endif()
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "gnuplot-nox")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "libeigen3-dev, libyaml-cpp-dev, libsundials-dev, libfmt-dev, nlohmann-json3-dev, libslicot-dev, liblapack-dev, libblas-dev, gfortran")
include(CPack)
