# libFuzzer harnesses, one per parser (HYBRIDNAV_FUZZ=ON, clang; see scripts/fuzz.sh).
# The project's code carries ASan, UBSan and the fuzzer's coverage instrumentation
# (cmake/HybridnavSanitizers.cmake); the harnesses link libFuzzer's main.
set(HYBRIDNAV_FUZZ_HARNESSES)
function(hybridnav_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  hybridnav_warnings(fuzz_${name})
  set(HYBRIDNAV_FUZZ_HARNESSES ${HYBRIDNAV_FUZZ_HARNESSES} fuzz_${name} PARENT_SCOPE)
endfunction()

hybridnav_add_fuzzer(map_server LIBS hybridnav::world)
hybridnav_add_fuzzer(movingai LIBS hybridnav::world)
hybridnav_add_fuzzer(npy_barn LIBS hybridnav::world)
hybridnav_add_fuzzer(scene LIBS hybridnav::world)
hybridnav_add_fuzzer(corruption LIBS hybridnav::world)
hybridnav_add_fuzzer(trajectory LIBS hybridnav::world)
hybridnav_add_fuzzer(bt LIBS hybridnav::mapping)
hybridnav_add_fuzzer(safetensors LIBS hybridnav::nn)
hybridnav_add_fuzzer(train_config LIBS hybridnav::learning)
add_custom_target(fuzzers DEPENDS ${HYBRIDNAV_FUZZ_HARNESSES})
