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

hybridnav_add_test_suite(core LIBS hybridnav::core)
hybridnav_add_test_suite(nn LIBS hybridnav::nn)
hybridnav_add_test_suite(world LIBS hybridnav::world)

# An outside project builds against the installed package (find_package(hybridnav)).
add_test(NAME install.find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DGENERATOR=${CMAKE_GENERATOR}
          -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install.find_package_consumer PROPERTIES LABELS install TIMEOUT 300)
# The installed command line from an empty folder, its data from <prefix>/share/hybridnav.
string(MD5 HYBRIDNAV_BUILD_HASH "${PROJECT_BINARY_DIR}")
add_test(NAME install.cli_from_anywhere
  COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
          -DWORK_DIR=/tmp/hybridnav_installed_cli_${HYBRIDNAV_BUILD_HASH}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/install/installed_cli_test.cmake)
set_tests_properties(install.cli_from_anywhere PROPERTIES LABELS install TIMEOUT 300)
hybridnav_add_test_suite(mapping LIBS hybridnav::mapping)
hybridnav_add_test_suite(planning LIBS hybridnav::planning)
hybridnav_add_test_suite(compose LIBS hybridnav::compose)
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

# The Python module (python/): python3 -m unittest, one ctest per tests/python/test_*.py, run
# from the source folder. Without the module (no pybind11, a sanitizer build) they skip.
if(HYBRIDNAV_PYTHON_EXECUTABLE)
  set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python"
      "HYBRIDNAV_SHARED_DATA=${HYBRIDNAV_SHARED_DATA}" "OPENBLAS_NUM_THREADS=1")
  if(TARGET hybridnav_python)
    # The C++ side the Python results are checked against (the library's own env and policy).
    add_executable(nav_env_reference python/nav_env_reference.cpp)
    target_link_libraries(nav_env_reference PRIVATE hybridnav::learning)
    hybridnav_warnings(nav_env_reference)
    list(APPEND python_env "HYBRIDNAV_REFERENCE=$<TARGET_FILE:nav_env_reference>")
    add_test(NAME python.install
      COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
              -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/python_install_test
              -DPYTHON=${HYBRIDNAV_PYTHON_EXECUTABLE}
              -DPACKAGE_DIR=${HYBRIDNAV_PYTHON_INSTALL_DIR}
              -P ${CMAKE_CURRENT_SOURCE_DIR}/python/install_test.cmake)
    set_tests_properties(python.install PROPERTIES LABELS python TIMEOUT 120)
  endif()
  if(TARGET hybridnav)
    list(APPEND python_env "HYBRIDNAV_CLI=$<TARGET_FILE:hybridnav>")
  endif()
  if(TARGET example_office)
    list(APPEND python_env "HYBRIDNAV_EXAMPLE_OFFICE=$<TARGET_FILE:example_office>")
  endif()
  file(GLOB python_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(test ${python_tests})
    get_filename_component(name ${test} NAME)
    get_filename_component(stem ${test} NAME_WE)
    add_test(NAME python.${stem}
      COMMAND ${HYBRIDNAV_PYTHON_EXECUTABLE} -m unittest discover -v -s tests/python -p ${name}
      WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${stem} PROPERTIES LABELS python TIMEOUT 300
                         ENVIRONMENT "${python_env}")
  endforeach()
endif()
