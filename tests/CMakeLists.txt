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
  hybridnav_sanitizer_defaults(${target})
  target_compile_definitions(${target} PRIVATE
    HYBRIDNAV_SHARED_DATA="${HYBRIDNAV_SHARED_DATA}"
    HYBRIDNAV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  hybridnav_warnings(${target})
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${module})
endfunction()

hybridnav_add_test_suite(world LIBS hybridnav::world)

# An outside project builds against the installed package (find_package(hybridnav)).
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 300)
hybridnav_add_test_suite(mapping LIBS hybridnav::mapping)
hybridnav_add_test_suite(planning LIBS hybridnav::planning)
hybridnav_add_test_suite(bench LIBS hybridnav::bench SQLite::SQLite3 PkgConfig::CAIRO)

# The command line end to end: real runs and bad input (exit code 2, one line on stderr).
if(TARGET hybridnav)
  add_test(NAME cli.end_to_end
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.sh $<TARGET_FILE:hybridnav>
            ${PROJECT_SOURCE_DIR} ${HYBRIDNAV_SHARED_DATA})
  set_tests_properties(cli.end_to_end PROPERTIES LABELS cli TIMEOUT 300)
  # Rollouts on MPI ranks give the same run as threads (when OpenMPI is built in).
  if(HYBRIDNAV_WITH_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
    add_test(NAME cli.mpi_rollouts
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/mpi_test.sh $<TARGET_FILE:hybridnav>
              ${MPIEXEC_EXECUTABLE})
    set_tests_properties(cli.mpi_rollouts PROPERTIES LABELS cli TIMEOUT 300 RUN_SERIAL TRUE)
  endif()
  # plan-bench --jobs 2 (and mpirun -n 2 when OpenMPI is built in) and navigate --jobs 2 give
  # the serial rows.
  set(HYBRIDNAV_TEST_MPIEXEC "")
  if(HYBRIDNAV_WITH_MPI AND MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE)
    set(HYBRIDNAV_TEST_MPIEXEC ${MPIEXEC_EXECUTABLE})
  endif()
  add_test(NAME cli.plan_bench_jobs
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/plan_bench_jobs_test.sh $<TARGET_FILE:hybridnav>
            ${PROJECT_SOURCE_DIR} ${HYBRIDNAV_TEST_MPIEXEC})
  set_tests_properties(cli.plan_bench_jobs PROPERTIES LABELS cli TIMEOUT 300 RUN_SERIAL TRUE)
  # kill -9 at random moments: resumed training, plan-bench --db, explore --out.
  hybridnav_add_test_suite(cli LIBS hybridnav::learning hybridnav::mapping SQLite::SQLite3)
  target_compile_definitions(test_cli PRIVATE HYBRIDNAV_CLI_BINARY="$<TARGET_FILE:hybridnav>")
  add_dependencies(test_cli hybridnav)
endif()
hybridnav_add_test_suite(learning LIBS hybridnav::learning)
