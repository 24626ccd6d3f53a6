# The command-line tool: one file per subcommand (cmd_*.cpp), registered in main.cpp. Every file but
# the tune command's is compiled once (uavmpc_app) and linked into the executables below.
file(GLOB UAVMPC_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM UAVMPC_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cmd_tune.cpp ${CMAKE_CURRENT_SOURCE_DIR}/tune_helper.cpp)
add_library(uavmpc_app OBJECT ${UAVMPC_APP_SOURCES})
target_link_libraries(uavmpc_app PUBLIC uavmpc_all_but_tune CLI11::CLI11 nlohmann_json::nlohmann_json uavmpc_dep_fmt)
uavmpc_unity_batches(uavmpc_app 6)  # CLI11 and nlohmann-json in every file

# Static PIE (issue 16, process start; docs/performance.md "Whole process"): with glibc linked in as
# well, starting the tool maps one object instead of four and runs no symbol lookup, which takes
# about 1 ms off every `uavmpc` process on the 2-core VM. Position-independent, so the address-space
# randomisation of a shared-glibc PIE is kept. NLopt exists only as a shared library, so this
# `uavmpc` hands `tune` to uavmpc-tune (tune_helper.cpp): the same tool linked dynamically, with the
# real tune command. Off: one dynamic `uavmpc` with every command. Needs UAVMPC_STATIC_DEPS.
option(UAVMPC_STATIC_PIE "Link uavmpc as a static PIE (tune runs in the dynamic uavmpc-tune)" ON)
if(UAVMPC_STATIC_PIE AND NOT UAVMPC_STATIC_DEPS)
  message(STATUS "UAVMPC_STATIC_PIE: off, as UAVMPC_STATIC_DEPS is (the sanitizers turn that off)")
  set(UAVMPC_STATIC_PIE OFF)
endif()
# Every library must come as an archive: the Fortran stack's (lib/CMakeLists.txt finds them).
foreach(lib slicot lapack blas gfortran quadmath)
  if(UAVMPC_STATIC_PIE AND NOT UAVMPC_STATIC_${lib})
    message(WARNING "UAVMPC_STATIC_PIE: lib${lib}.a not found; uavmpc is linked dynamically")
    set(UAVMPC_STATIC_PIE OFF)
  endif()
endforeach()
# The probe program uses libm as the tool does (libm.a's references into libc.a are what fail with
# the wrong driver flags, CMakeLists.txt). Checked at every configure, not cached: installing the
# toolchain later must take effect.
set(UAVMPC_LINK_PROBE "#include <cmath>\n#include <cstdio>\nint main(int c, char**) { return std::printf(\"%g\", std::atan2(std::sin(c), 2.0)) < 0; }")
if(UAVMPC_STATIC_PIE)
  include(CheckCXXSourceCompiles)
  unset(UAVMPC_HAVE_STATIC_PIE CACHE)
  set(CMAKE_REQUIRED_LINK_OPTIONS -static-pie)
  check_cxx_source_compiles("${UAVMPC_LINK_PROBE}" UAVMPC_HAVE_STATIC_PIE)
  unset(CMAKE_REQUIRED_LINK_OPTIONS)
  if(NOT UAVMPC_HAVE_STATIC_PIE)
    message(WARNING "UAVMPC_STATIC_PIE: the toolchain cannot link a static PIE (libc6-dev's libc.a?); "
                    "uavmpc is linked dynamically")
    set(UAVMPC_STATIC_PIE OFF)
  endif()
endif()

if(UAVMPC_STATIC_PIE)
  add_executable(uavmpc tune_helper.cpp)
  target_link_libraries(uavmpc PRIVATE uavmpc_app)
  # libgfortran (under SLICOT) and libstdc++ call the POSIX thread functions through weak
  # references, which a static link leaves null unless something else pulls those functions out
  # of libc.a: libgfortran's unit table is then unlocked through a null pointer at exit. -u pulls
  # each one in (glibc 2.34 and later have them in libc.a itself).
  foreach(fn pthread_cond_broadcast pthread_cond_destroy pthread_cond_init pthread_cond_signal pthread_cond_wait
             pthread_create pthread_getspecific pthread_join pthread_key_create pthread_key_delete pthread_mutex_destroy
             pthread_mutex_init pthread_mutex_lock pthread_mutex_trylock pthread_mutex_unlock pthread_once pthread_self
             pthread_setspecific)
    target_link_options(uavmpc PRIVATE "LINKER:-u,${fn}")
  endforeach()
  target_link_options(uavmpc PRIVATE -static-pie)
  set_target_properties(uavmpc PROPERTIES UAVMPC_STATIC_PIE_TARGET ON)
  # Function order: the functions a run of the paper's example executes first and together
  # (link_order.txt, written by link_order.sh from callgrind; each 64 KiB block of code a process
  # first touches costs a page fault of about 20 µs on the VM). lld reads such a list; GNU ld
  # 2.40 cannot, and links in archive order instead.
  option(UAVMPC_LINK_ORDER "Lay out uavmpc's functions by apps/uavmpc/link_order.txt (needs lld)" ON)
  if(UAVMPC_LINK_ORDER)
    unset(UAVMPC_HAVE_LLD CACHE)
    set(CMAKE_REQUIRED_LINK_OPTIONS -static-pie -fuse-ld=lld)
    check_cxx_source_compiles("${UAVMPC_LINK_PROBE}" UAVMPC_HAVE_LLD)
    unset(CMAKE_REQUIRED_LINK_OPTIONS)
    if(UAVMPC_HAVE_LLD)
      set(order ${CMAKE_CURRENT_SOURCE_DIR}/link_order.txt)
      target_link_options(uavmpc PRIVATE -fuse-ld=lld "LINKER:--symbol-ordering-file=${order}"
                          LINKER:--no-warn-symbol-ordering)
      set_property(TARGET uavmpc APPEND PROPERTY LINK_DEPENDS ${order})
      set_target_properties(uavmpc PROPERTIES UAVMPC_ORDERED 1)  # tests/cli/link_layout_test.sh
    else()
      message(WARNING "UAVMPC_LINK_ORDER: lld not found (apt-get install lld); uavmpc's functions are not ordered")
    endif()
  endif()
  set(UAVMPC_TUNE_TARGET uavmpc-tune)
  add_executable(uavmpc-tune cmd_tune.cpp)
  # Built with the tool: `uavmpc tune` needs it.
  add_dependencies(uavmpc uavmpc-tune)
else()
  add_executable(uavmpc cmd_tune.cpp)
  set(UAVMPC_TUNE_TARGET uavmpc)
endif()
target_link_libraries(${UAVMPC_TUNE_TARGET} PRIVATE uavmpc_app uavmpc_tune)
set_target_properties(uavmpc ${UAVMPC_TUNE_TARGET} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
