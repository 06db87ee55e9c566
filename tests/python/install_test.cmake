# ctest driver: installs the Python component into a scratch prefix and imports the package
# from there (outside the build tree). Inputs: BUILD_DIR, WORK_DIR, PYTHON, PACKAGE_DIR (the
# package folder under the prefix).
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
                        --component python RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "install failed: ${err}")
endif()
foreach(file __init__.py _core.pyi py.typed)
  if(NOT EXISTS ${WORK_DIR}/prefix/${PACKAGE_DIR}/hybridnav/${file})
    message(FATAL_ERROR "not installed: ${PACKAGE_DIR}/hybridnav/${file}")
  endif()
endforeach()
execute_process(
  COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${WORK_DIR}/prefix/${PACKAGE_DIR}
          ${PYTHON} -c "import hybridnav, os; print(hybridnav.__file__); assert hybridnav.__file__.startswith(os.environ['PYTHONPATH']); print(len(hybridnav.planner_names()), 'planners')"
  WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "import from the prefix failed: ${out}${err}")
endif()
message(STATUS "${out}")
