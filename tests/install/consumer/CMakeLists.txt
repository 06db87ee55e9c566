# A tiny outside project that uses an installed hybridnav through find_package.
cmake_minimum_required(VERSION 3.25)
project(hybridnav_consumer LANGUAGES CXX)
find_package(hybridnav REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE hybridnav::world)
