# A program outside uavmpc's build that uses an installed uavmpc (cmake --install build --prefix P):
#   cmake -S apps/examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=P && cmake --build build-consumer
cmake_minimum_required(VERSION 3.20)
project(uavmpc_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(uavmpc 0.1 REQUIRED)
add_executable(closed_loop ../closed_loop.cpp)
target_link_libraries(closed_loop PRIVATE uavmpc::uavmpc)
