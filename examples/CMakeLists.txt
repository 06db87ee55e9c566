# One small program per environment; each drives a scene with the shipped TD3 policy behind a
# global plan of the default planner (RRT-Connect guided by A*), prints its table and writes a PNG.
set(HYBRIDNAV_EXAMPLES office warehouse maze barn crowd explore)
foreach(example ${HYBRIDNAV_EXAMPLES})
  add_executable(example_${example} ${example}.cpp)
  set_target_properties(example_${example} PROPERTIES OUTPUT_NAME ${example})
  target_link_libraries(example_${example} PRIVATE hybridnav::learning hybridnav::bench)
  target_compile_definitions(example_${example} PRIVATE
    HYBRIDNAV_EXAMPLES_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    HYBRIDNAV_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
  hybridnav_warnings(example_${example})
  hybridnav_sanitizer_defaults(example_${example})
endforeach()
