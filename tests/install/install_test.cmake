# ctest driver: installs the build tree into a scratch prefix, then configures, builds and
# runs the consumer project against it with find_package(hybridnav). Its command line
# (consumer_cli: the installed command set with a planner and a controller of its own) must
# list them and benchmark the planner in plan-bench rows like a built-in one.
# Inputs: BUILD_DIR, SOURCE_DIR, WORK_DIR, GENERATOR, CXX_COMPILER (the one the package was
# built with: a sanitized package needs the same sanitizer runtimes).
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
function(expect_equal what actual expected)
  if(NOT "${actual}" STREQUAL "${expected}")
    message(FATAL_ERROR "${what}: expected '${expected}', got '${actual}'")
  endif()
endfunction()
# expect_about(WHAT ACTUAL N): ACTUAL is the whole number N to 5 decimals (CMake has no
# floating-point comparison: N, N.00000..., or (N-1).99999... as JSON writes them).
function(expect_about what actual n)
  math(EXPR below "${n} - 1")
  if(NOT "${actual}" MATCHES "^(${n}(\\.00000[0-9]*)?|${below}\\.99999[0-9]*)$")
    message(FATAL_ERROR "${what}: expected ${n} to 5 decimals, got '${actual}'")
  endif()
endfunction()

run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_CXX_COMPILER=${CXX_COMPILER})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer)
run(${WORK_DIR}/build/nn_consumer)
# The README's quick start drives office_01 (the installed policy found from the prefix).
run(${WORK_DIR}/build/compose_consumer ${SOURCE_DIR}/data/scenes/office_01.yaml)
if(NOT out MATCHES "^success [01], [0-9]+\\.[0-9][0-9] m driven\n$")
  message(FATAL_ERROR "compose_consumer printed: ${out}")
endif()
# The link line of the program on hybridnav::nn alone names no navigation library.
file(REMOVE ${WORK_DIR}/build/nn_consumer)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build --target nn_consumer --verbose)
string(REGEX MATCH "[^\n]*-o nn_consumer[^\n]*" nn_link "${out}")
if(nn_link STREQUAL "")
  message(FATAL_ERROR "no link line of nn_consumer in the verbose build:\n${out}")
endif()
foreach(lib ompl fcl octomap nlopt hybridnav_world hybridnav_planning)
  string(FIND "${nn_link}" "${lib}" at)
  if(NOT at EQUAL -1)
    message(FATAL_ERROR "nn_consumer links ${lib}: ${nn_link}")
  endif()
endforeach()
set(cli ${WORK_DIR}/build/consumer_cli)

# A 10 x 6 MovingAI map (y down) with a wall at x = 5, rows 2-4. Scenario 0 runs along the
# free top row (optimal 7); scenario 1 crosses the wall's rows, so the straight line is
# blocked and the octile optimum goes round an end of the wall: 3 + 4 sqrt(2).
file(WRITE ${WORK_DIR}/wall.map
  "type octile\nheight 6\nwidth 10\nmap\n..........\n..........\n.....@....\n.....@....\n"
  ".....@....\n..........\n")
file(WRITE ${WORK_DIR}/wall.map.scen
  "version 1\n0\twall.map\t10\t6\t1\t0\t8\t0\t7.00000000\n"
  "0\twall.map\t10\t6\t1\t3\t8\t3\t8.65685425\n")

run(${cli} plan-bench --help)
string(FIND "${out}" "straight" at)
if(at EQUAL -1)
  message(FATAL_ERROR "plan-bench --help does not list the outside planner:\n${out}")
endif()
run(${cli} plan-bench --movingai ${WORK_DIR}/wall.map --planners straight,astar --jobs 2
    --quiet --json --db ${WORK_DIR}/wall.db)
set(json "${out}")
string(JSON n LENGTH "${json}" queries)
expect_equal("query rows" ${n} 4)
foreach(k 0 1 2 3)
  string(JSON planner GET "${json}" queries ${k} planner)
  string(JSON scenario GET "${json}" queries ${k} scenario)
  string(JSON status GET "${json}" queries ${k} status)
  string(JSON valid GET "${json}" queries ${k} valid)
  set(row_${planner}_${scenario} "${status} ${valid}")
  if(status STREQUAL "exact")
    string(JSON ratio_${planner}_${scenario} GET "${json}" queries ${k} ratio)
  endif()
endforeach()
expect_equal("straight on the free row" "${row_straight_0}" "exact ON")
expect_about("straight's ratio on the free row" "${ratio_straight_0}" 1)
expect_equal("straight into the wall" "${row_straight_1}" "no_path OFF")
expect_equal("astar round the wall" "${row_astar_1}" "exact ON")
expect_about("astar's ratio round the wall" "${ratio_astar_1}" 1)
string(JSON summary GET "${json}" planners 0 planner)
expect_equal("first summary" "${summary}" "straight")
if(NOT EXISTS ${WORK_DIR}/wall.db)
  message(FATAL_ERROR "plan-bench --db wrote no database")
endif()

run(${cli} plan --map ${WORK_DIR}/wall.map --start 1.5,5.5 --goal 8.5,5.5 --planner straight
    --json)
string(JSON status GET "${out}" status)
string(JSON length GET "${out}" length)
expect_equal("plan --planner straight" "${status}" "exact")
expect_about("its length" "${length}" 7)

run(${cli} navigate --help)
string(FIND "${out}" "turn-and-go" at)
if(at EQUAL -1)
  message(FATAL_ERROR "navigate --help does not list the outside controller:\n${out}")
endif()
# Two runs: a single failed run would exit 1 (the straight line meets the office's walls).
run(${cli} navigate --scene ${SOURCE_DIR}/data/scenes/office_01.yaml --planner straight
    --controller turn-and-go --runs 2 --json)
string(JSON controller GET "${out}" controller)
string(JSON planner GET "${out}" planner)
string(JSON runs LENGTH "${out}" runs)
expect_equal("navigate's controller" "${controller}" "turn-and-go")
expect_equal("navigate's planner" "${planner}" "straight")
expect_equal("navigate's runs" "${runs}" 2)
message(STATUS "consumer built and ran against ${WORK_DIR}/prefix; its planner and controller "
               "ran in plan-bench, plan and navigate")
