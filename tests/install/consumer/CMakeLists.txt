# A tiny outside project that uses an installed hybridnav through find_package: a program on
# the world library, and a command line of its own with a planner and a controller added.
cmake_minimum_required(VERSION 3.25)
project(hybridnav_consumer LANGUAGES CXX)
find_package(hybridnav REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hybridnav::world)
add_executable(consumer_cli cli_main.cpp)
target_link_libraries(consumer_cli PRIVATE hybridnav::cli)
# The neural-net library alone: no OMPL, FCL, OctoMap or NLopt on its link line.
add_executable(nn_consumer nn_main.cpp)
target_link_libraries(nn_consumer PRIVATE hybridnav::nn)
# The README's C++ quick start on the composition module.
add_executable(compose_consumer compose_main.cpp)
target_link_libraries(compose_consumer PRIVATE hybridnav::compose)
