# ctest driver: installs the build tree into a scratch prefix outside the build tree, then
# runs the installed `hybridnav` from an empty folder: the shipped scenes and the default
# policy must come from <prefix>/share/hybridnav (README, "Installed data").
# Inputs: BUILD_DIR, WORK_DIR (outside BUILD_DIR, so that nothing falls back to the sources).
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/empty)
function(run)
  execute_process(COMMAND ${ARGN} WORKING_DIRECTORY ${WORK_DIR}/empty RESULT_VARIABLE rc
                  OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(out "${out}" PARENT_SCOPE)
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix)
foreach(f policies/td3_clean.safetensors policies/ppo_jackal_conv.safetensors
          policies/td3_jackal.safetensors
          configs/td3_clean.yaml scenes/office_01.yaml)
  if(NOT EXISTS ${WORK_DIR}/prefix/share/hybridnav/${f})
    message(FATAL_ERROR "not installed: share/hybridnav/${f}")
  endif()
endforeach()
set(hn ${WORK_DIR}/prefix/bin/hybridnav)
# A shipped scene by its data path and the default policy, from a folder holding nothing.
run(${hn} navigate --scene scenes/office_01.yaml --json)
if(NOT out MATCHES "\"success_rate\":1")
  message(FATAL_ERROR "installed navigate did not succeed: ${out}")
endif()
run(${hn} navigate --scene data/scenes/explore_01.yaml --json)
run(${hn} eval --policy policies/td3_clean.safetensors --config configs/td3_clean.yaml
        --episodes 2 --json)
file(REMOVE_RECURSE ${WORK_DIR})
message(STATUS "installed hybridnav ran from an empty folder")
