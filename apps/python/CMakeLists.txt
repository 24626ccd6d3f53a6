# The Python package uavmpc (issue 17 items 3-5; docs/python.md): the pybind11 module _uavmpc and
# the package's Python layer, laid out in build/python/uavmpc so that PYTHONPATH=build/python
# imports it (the tests do). The module links the shared libraries of the dependencies
# (UAVMPC_SHARED_DEPS, CMakeLists.txt) and the project's own static libraries, built -fPIC.
pybind11_add_module(uavmpc_python MODULE NO_EXTRAS module.cpp)
set_target_properties(uavmpc_python PROPERTIES OUTPUT_NAME _uavmpc UAVMPC_SHARED_DEPS ON
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/uavmpc)
target_link_libraries(uavmpc_python PRIVATE uavmpc_api uavmpc_io uavmpc_scenario uavmpc_dep_fmt)
configure_file(uavmpc/__init__.py ${PROJECT_BINARY_DIR}/python/uavmpc/__init__.py COPYONLY)

set(UAVMPC_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the Python package (relative to the prefix; Debian's layout by default)")
install(TARGETS uavmpc_python LIBRARY DESTINATION ${UAVMPC_PYTHON_INSTALL_DIR}/uavmpc)
install(FILES uavmpc/__init__.py DESTINATION ${UAVMPC_PYTHON_INSTALL_DIR}/uavmpc)
