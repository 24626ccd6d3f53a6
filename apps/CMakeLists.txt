add_subdirectory(uavmpc)
add_subdirectory(examples)
