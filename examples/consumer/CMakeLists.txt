# A program of a user's own, built against an installed bfsim:
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-consumer && build-consumer/consumer scenarios/paper_square.yaml
cmake_minimum_required(VERSION 3.25)
project(bfsim_consumer LANGUAGES CXX)

find_package(bfsim 0.2 REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bfsim::core)
