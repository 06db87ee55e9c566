cmake_minimum_required(VERSION 3.25)
project(hybridnav VERSION 0.1.0 DESCRIPTION "Planning plus learning hybrid robot navigation"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HYBRIDNAV_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HYBRIDNAV_BUILD_APPS "Build the hybridnav command line" ON)
option(HYBRIDNAV_BUILD_EXAMPLES "Build the example programs" ON)
option(HYBRIDNAV_WERROR "Treat warnings in project code as errors" OFF)
option(HYBRIDNAV_BUILD_PYTHON "Build the Python module when pybind11 and Python are found" ON)

find_program(HYBRIDNAV_CCACHE ccache)
if(HYBRIDNAV_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${HYBRIDNAV_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HybridnavDependencies)
include(HybridnavSanitizers)
include(HybridnavModule)
include(GNUInstallDirs)

# Modules, in dependency order: core -> nn, core -> world -> mapping -> planning -> learning
# -> compose -> bench -> apps.
foreach(module core nn world mapping planning learning compose bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
include(HybridnavPython)
if(HYBRIDNAV_PYTHON_FOUND)
  add_subdirectory(python)
endif()
if(HYBRIDNAV_BUILD_APPS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
  add_subdirectory(apps)
endif()
if(HYBRIDNAV_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(HYBRIDNAV_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HYBRIDNAV_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

# Package: find_package(hybridnav) from an outside project.
include(CMakePackageConfigHelpers)
set(HYBRIDNAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hybridnav)
# The shipped policies, training configs and scenes, found by the CLI from any folder.
install(DIRECTORY data/policies data/configs data/scenes
        DESTINATION ${CMAKE_INSTALL_DATADIR}/hybridnav)
install(EXPORT hybridnavTargets NAMESPACE hybridnav:: DESTINATION ${HYBRIDNAV_CMAKE_DIR})
configure_package_config_file(cmake/hybridnavConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/hybridnavConfig.cmake INSTALL_DESTINATION ${HYBRIDNAV_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/hybridnavConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/hybridnavConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/hybridnavConfigVersion.cmake
  cmake/HybridnavDependencies.cmake DESTINATION ${HYBRIDNAV_CMAKE_DIR})
