find_package(GTest REQUIRED)
include(GoogleTest)

# Folder with the external benchmark data (BARN, MovingAI, ROS maps); tests skip without it.
set(HYBRIDNAV_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder with the external benchmark data")

# hybridnav_add_test_suite(<module> LIBS ...): one executable per module from tests/<module>/*.cpp
function(hybridnav_add_test_suite module)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/*.cpp)
  set(target test_${module})
  add_executable(${target} ${sources})
  target_link_libraries(${target} PRIVATE ${ARG_LIBS} GTest::gtest_main GTest::gmock)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    HYBRIDNAV_SHARED_DATA="${HYBRIDNAV_SHARED_DATA}"
    HYBRIDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  hybridnav_warnings(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()

hybridnav_add_test_suite(world LIBS hybridnav::world)
hybridnav_add_test_suite(learning LIBS hybridnav::learning)
